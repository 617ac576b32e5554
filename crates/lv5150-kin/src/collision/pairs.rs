//! The pair search: which link pairs are worth checking, found once by sampling the joint
//! limits.

use nalgebra::Point3;

use super::{CollisionModel, PairSet};
use crate::arm::Arm;
use crate::arm::Joints;
use crate::error::ModelError;
use crate::interrupt::interrupted;

/// How many configurations the pair search samples, and the distance above which a pair
/// that never came closer is taken as never touching.
const PAIR_SAMPLES: usize = 4000;
const NEVER_TOUCH_M: f64 = 0.01;

impl CollisionModel {
    /// Samples the joint limits (a fixed seed, so the result is reproducible) and keeps the
    /// pairs that touch in some samples but not all, and come within 1 cm at least once.
    ///
    /// # Errors
    /// [`ModelError::Interrupted`] when the hook of [`crate::interrupt`] asks to stop.
    pub(super) fn find_pairs(&self, arm: &Arm) -> Result<PairSet, ModelError> {
        let n = self.bodies.len();
        let candidates: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| self.bodies[i].frame.abs_diff(self.bodies[j].frame) > 1)
            .collect();
        let mut min_link = vec![f64::INFINITY; candidates.len()];
        let mut hits_link = vec![0usize; candidates.len()];
        let mut min_table = vec![f64::INFINITY; n];
        let mut hits_table = vec![0usize; n];
        let (lo, hi) = (arm.lower_limits(), arm.upper_limits());
        let mut state: u64 = 0x1234_5678_9abc_def0;
        let mut next = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..PAIR_SAMPLES {
            if interrupted() {
                return Err(ModelError::Interrupted);
            }
            let q = Joints::from_fn(|i, _| {
                let (l, h) = (
                    lo[i].max(-std::f64::consts::PI),
                    hi[i].min(std::f64::consts::PI),
                );
                l + (h - l) * next()
            });
            let poses = Self::poses(arm, &q);
            let frames = arm.root_from_links(&q);
            for (k, &(i, j)) in candidates.iter().enumerate() {
                // Bounding spheres first: farther apart than "never touching", the exact
                // distance cannot change what is kept.
                let (bi, bj) = (&self.bodies[i], &self.bodies[j]);
                let ci = frames[bi.frame] * Point3::from(bi.sphere_center);
                let cj = frames[bj.frame] * Point3::from(bj.sphere_center);
                let bound = (ci - cj).norm() - bi.sphere_radius - bj.sphere_radius;
                if bound > NEVER_TOUCH_M {
                    min_link[k] = min_link[k].min(bound);
                    continue;
                }
                let d = self.body_distance(
                    (i, &poses[bi.frame], &frames[bi.frame]),
                    (j, &poses[bj.frame], &frames[bj.frame]),
                );
                min_link[k] = min_link[k].min(d);
                if d <= 0.0 {
                    hits_link[k] += 1;
                }
            }
            if let Some(t) = &self.table {
                for i in 0..n {
                    let d = self.fixed_distance(i, &poses[self.bodies[i].frame], t);
                    min_table[i] = min_table[i].min(d);
                    if d <= 0.0 {
                        hits_table[i] += 1;
                    }
                }
            }
        }
        let keep = |min: f64, hits: usize| hits < PAIR_SAMPLES && min <= NEVER_TOUCH_M;
        Ok(PairSet {
            links: candidates
                .iter()
                .enumerate()
                .filter(|&(k, _)| keep(min_link[k], hits_link[k]))
                .map(|(_, &p)| p)
                .collect(),
            table: if self.table.is_some() {
                (0..n)
                    .filter(|&i| keep(min_table[i], hits_table[i]))
                    .collect()
            } else {
                Vec::new()
            },
        })
    }
}
