//! The checks: the model posed at a configuration, distances between links, the table and
//! obstacles, with bounding spheres first.

use nalgebra::{IsometryMatrix3, Point3};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use super::{Body, CollisionModel, CollisionReport, Fixed, to_pose};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::vocabulary::CollidingPair;

/// A pair waiting for its exact distance in [`CollisionModel::check`].
#[derive(Debug, Clone, Copy)]
enum Pending {
    Link(usize, usize),
    Table(usize),
    Obstacle(usize, usize),
}

impl CollisionModel {
    pub(super) fn poses(arm: &Arm, q: &Joints) -> [Pose; 7] {
        let frames = arm.root_from_links(q);
        std::array::from_fn(|i| to_pose(&frames[i]))
    }

    /// Distance between two links (m), each given as (index, frame pose for parry, frame):
    /// part pairs whose bounding spheres are farther apart than the best so far are skipped.
    pub(super) fn body_distance(
        &self,
        (i, pi, fi): (usize, &Pose, &IsometryMatrix3<f64>),
        (j, pj, fj): (usize, &Pose, &IsometryMatrix3<f64>),
    ) -> f64 {
        let (bi, bj) = (&self.bodies[i], &self.bodies[j]);
        let exact = |(oi, si): &(Pose, SharedShape), (oj, sj): &(Pose, SharedShape)| {
            query::distance(&(*pi * *oi), si.as_ref(), &(*pj * *oj), sj.as_ref())
                .map_or(f64::INFINITY, |d| d.distance)
        };
        if bi.parts.len() == 1 && bj.parts.len() == 1 {
            return exact(&bi.parts[0], &bj.parts[0]);
        }
        // Several parts: the world centres of the second link's spheres once, then every
        // pair whose spheres could be nearer than the best so far.
        let centres: Vec<Point3<f64>> = bj
            .part_spheres
            .iter()
            .map(|(c, _)| fj * Point3::from(*c))
            .collect();
        let mut best = f64::INFINITY;
        for (part_i, (c, r)) in bi.parts.iter().zip(&bi.part_spheres) {
            let ci = fi * Point3::from(*c);
            for ((part_j, (_, rj)), cj) in bj.parts.iter().zip(&bj.part_spheres).zip(&centres) {
                if (ci - cj).norm() - r - rj < best {
                    best = best.min(exact(part_i, part_j));
                }
            }
        }
        best
    }

    pub(super) fn fixed_distance(&self, i: usize, pi: &Pose, f: &Fixed) -> f64 {
        let mut best = f64::INFINITY;
        for (oi, si) in &self.bodies[i].parts {
            let wi = *pi * *oi;
            if let Ok(d) = query::distance(&wi, si.as_ref(), &f.pose, f.shape.as_ref()) {
                best = best.min(d.distance);
            }
        }
        best
    }

    /// Every checked pair at or below the margin, and the smallest distance with its pair.
    #[must_use]
    pub fn check(&self, arm: &Arm, q: &Joints) -> CollisionReport {
        let mut report = CollisionReport {
            colliding: Vec::new(),
            min_distance: f64::INFINITY,
            closest: None,
        };
        self.visit(arm, q, false, &mut |a, b, d, min| {
            if d <= self.margin {
                report.colliding.push(CollidingPair {
                    a: a.to_string(),
                    b: b.to_string(),
                    distance: d,
                });
            }
            if min {
                report.min_distance = d;
                report.closest = Some((a.to_string(), b.to_string()));
            }
        });
        report
    }

    /// The smallest distance over all checked pairs (m): [`CollisionModel::check`] without
    /// the list of pairs.
    #[must_use]
    pub fn clearance(&self, arm: &Arm, q: &Joints) -> f64 {
        let mut best = f64::INFINITY;
        self.visit(arm, q, false, &mut |_, _, d, _| best = best.min(d));
        best
    }

    /// Whether any checked pair is at or below the margin; stops at the first one.
    #[must_use]
    pub fn collides(&self, arm: &Arm, q: &Joints) -> bool {
        let mut hit = false;
        self.visit(arm, q, true, &mut |_, _, d, _| hit |= d <= self.margin);
        hit
    }

    /// Calls `f(a, b, distance, is_new_minimum)` for every pair that may be at or below the
    /// margin or below the smallest distance so far; pairs whose bounding spheres are farther
    /// apart than both are skipped (their exact distance cannot matter).
    fn visit(
        &self,
        arm: &Arm,
        q: &Joints,
        stop_at_hit: bool,
        f: &mut dyn FnMut(&str, &str, f64, bool),
    ) {
        let frames = arm.root_from_links(q);
        let centre = |b: &Body| frames[b.frame] * Point3::from(b.sphere_center);
        // Every pair with a lower bound from the bounding spheres, nearest first: once a
        // bound exceeds both the margin and the best distance so far, nothing after it can
        // matter, so most pairs never reach the exact (GJK) distance.
        let centres: Vec<Point3<f64>> = self.bodies.iter().map(centre).collect();
        let mut pending: Vec<(f64, Pending)> = Vec::with_capacity(
            self.pairs.links.len()
                + self.pairs.table.len()
                + self.obstacles.len() * self.bodies.len(),
        );
        for &(i, j) in &self.pairs.links {
            let lb = (centres[i] - centres[j]).norm()
                - self.bodies[i].sphere_radius
                - self.bodies[j].sphere_radius;
            pending.push((lb, Pending::Link(i, j)));
        }
        if self.table.is_some() {
            for &i in &self.pairs.table {
                pending.push((
                    centres[i].z - self.bodies[i].sphere_radius,
                    Pending::Table(i),
                ));
            }
        }
        for (k, o) in self.obstacles.iter().enumerate() {
            for (i, b) in self.bodies.iter().enumerate() {
                let lb = match o.sphere {
                    Some((c, r)) => (centres[i].coords - c).norm() - b.sphere_radius - r,
                    None => f64::NEG_INFINITY,
                };
                pending.push((lb, Pending::Obstacle(k, i)));
            }
        }
        pending.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut poses: [Option<Pose>; 7] = [None; 7];
        let mut pose_of =
            |i: usize| -> Pose { *poses[i].get_or_insert_with(|| to_pose(&frames[i])) };
        let mut best = f64::INFINITY;
        for (lb, pair) in pending {
            if lb > self.margin && lb >= best {
                break;
            }
            let (a, b, d) = match pair {
                Pending::Link(i, j) => {
                    let (fi, fj) = (self.bodies[i].frame, self.bodies[j].frame);
                    let (pi, pj) = (pose_of(fi), pose_of(fj));
                    let d = self.body_distance((i, &pi, &frames[fi]), (j, &pj, &frames[fj]));
                    (
                        self.bodies[i].name.as_str(),
                        self.bodies[j].name.as_str(),
                        d,
                    )
                }
                Pending::Table(i) => {
                    let Some(t) = &self.table else { continue };
                    let p = pose_of(self.bodies[i].frame);
                    (
                        self.bodies[i].name.as_str(),
                        t.name.as_str(),
                        self.fixed_distance(i, &p, t),
                    )
                }
                Pending::Obstacle(k, i) => {
                    let o = &self.obstacles[k];
                    let p = pose_of(self.bodies[i].frame);
                    (
                        self.bodies[i].name.as_str(),
                        o.name.as_str(),
                        self.fixed_distance(i, &p, o),
                    )
                }
            };
            let new_min = d < best;
            if new_min {
                best = d;
            }
            f(a, b, d, new_min);
            if d <= self.margin && stop_at_hit {
                return;
            }
        }
    }
}
