//! The state of a group of four poses on lanes: the poses gathered, a branch's shared
//! terms, and the choice among the candidates (the least weighted displacement, and which
//! lanes are sure or must go to the scalar path).

#![allow(
    clippy::inline_always,
    reason = "the lanes are compiled into the AVX2 wrapper of `dispatch` only when inlined"
)]

use super::closed_form::{PitchLanes, ShoulderLanes, WristLanes};
use super::{Found, Lane, V, splat};
use crate::batch::simd::{LANES, M3, V3};

/// A group's poses on lanes: the flange in the DH base frame, the tool point (with a tool),
/// and `current`.
pub(super) struct Poses {
    pub(super) r: M3,
    pub(super) p: V3,
    pub(super) p_tool: Option<V3>,
    pub(super) current: [V; 5],
}

impl Poses {
    /// The lanes of a group (a lane without a pose is zeros: its result is not used).
    #[inline(always)]
    pub(super) fn gather(lanes: &[Option<Lane>; LANES], tool: Option<&V3>) -> Poses {
        let (mut rs, mut ps, mut cs) =
            ([[[0.0; LANES]; 3]; 3], [[0.0; LANES]; 3], [[0.0; LANES]; 5]);
        for (l, lane) in lanes.iter().enumerate() {
            let Some(lane) = lane else { continue };
            let m = lane.flange.rotation.matrix();
            for i in 0..3 {
                for j in 0..3 {
                    rs[i][j][l] = m[(i, j)];
                }
                ps[i][l] = lane.flange.translation.vector[i];
            }
            for (c, &v) in cs.iter_mut().zip(lane.current.iter()) {
                c[l] = v;
            }
        }
        let r: M3 = rs.map(|row| row.map(V::new));
        let p: V3 = ps.map(V::new);
        let p_tool = tool.map(|t| {
            std::array::from_fn::<V, 3, _>(|i| {
                p[i] + (r[i][0] * t[0] + r[i][1] * t[1] + r[i][2] * t[2])
            })
        });
        Poses {
            r,
            p,
            p_tool,
            current: cs.map(V::new),
        }
    }
}

/// The terms a branch's two elbow candidates share, and the lanes where the branch is live.
pub(super) struct BranchLanes {
    pub(super) shoulder: ShoulderLanes,
    pub(super) pitch: PitchLanes,
    pub(super) wrist: WristLanes,
    pub(super) live: V,
}

/// The choice so far: the least weighted displacement and its joints, the lanes with a sure
/// solution (with `any`) and the lanes the scalar path must decide.
pub(super) struct Choice {
    best_d: V,
    best_q: [V; 5],
    pub(super) sure: V,
    pub(super) uncertain: V,
}

impl Choice {
    #[inline(always)]
    pub(super) fn new() -> Choice {
        Choice {
            best_d: splat(f64::INFINITY),
            best_q: [splat(f64::NAN); 5],
            sure: splat(0.0),
            uncertain: splat(0.0),
        }
    }

    /// A candidate's joints `q` and displacement `d`, a solution in the lanes of `solution`.
    /// With `any`, a solution no uncertainty touches is sure (a solution of the scalar path
    /// too); otherwise a near tie with the best so far is uncertain.
    #[inline(always)]
    pub(super) fn offer(&mut self, solution: V, q: [V; 5], d: V, any: bool) {
        if any {
            self.sure |= solution & !self.uncertain;
        } else {
            self.uncertain |= solution & (d - self.best_d).abs().simd_lt(splat(1e-12));
        }
        let better = solution & d.simd_lt(self.best_d);
        self.best_d = better.select(d, self.best_d);
        for (b, &x) in self.best_q.iter_mut().zip(&q) {
            *b = better.select(x, *b);
        }
    }

    /// What each lane found.
    #[inline(always)]
    pub(super) fn found(&self, lanes: &[Option<Lane>; LANES]) -> [Found; LANES] {
        let unsure = self.uncertain.to_array();
        let sure = self.sure.to_array();
        let found = self.best_d.simd_lt(splat(f64::INFINITY)).to_array();
        let q = self.best_q.map(V::to_array);
        std::array::from_fn(|l| {
            if lanes[l].is_none() {
                Found::Scalar
            } else if sure[l].to_bits() != 0 {
                // Only with `any`: a solution exists (not necessarily the one chosen).
                Found::Solved(std::array::from_fn(|j| q[j][l]))
            } else if unsure[l].to_bits() != 0 {
                Found::Scalar
            } else if found[l].to_bits() != 0 {
                Found::Solved(std::array::from_fn(|j| q[j][l]))
            } else {
                Found::NoSolution
            }
        })
    }
}
