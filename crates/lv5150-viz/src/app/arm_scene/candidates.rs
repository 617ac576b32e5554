//! Which IK candidates the 3D view draws as ghosts besides the solid arm, and in which
//! colour.

use lv5150_kin::{CandidateStatus, Candidates, Joints};

use crate::color::Rgba;

/// The ghost colour of a candidate by its status: green for a solution, orange outside the
/// limits, red for a spurious candidate; translucent.
#[must_use]
pub fn status_color(status: &CandidateStatus) -> Rgba {
    match status {
        CandidateStatus::Solution => Rgba::new(0.1, 0.75, 0.25, 0.28),
        CandidateStatus::OutsideLimits { .. } => Rgba::new(1.0, 0.55, 0.0, 0.28),
        _ => Rgba::new(0.9, 0.1, 0.1, 0.22),
    }
}

/// Which IK candidates the 3D view draws as ghosts besides the chosen (solid) one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShownCandidates {
    /// Only the chosen solution, solid.
    Chosen,
    /// Also the other exact solutions within the limits (green).
    #[default]
    Solutions,
    /// Every candidate with joint values: solutions, outside the limits (orange), not a
    /// solution (red).
    All,
}

impl ShownCandidates {
    /// Whether a candidate of `status` is drawn.
    #[must_use]
    pub fn shows(self, status: &CandidateStatus) -> bool {
        match self {
            ShownCandidates::Chosen => false,
            ShownCandidates::Solutions => matches!(status, CandidateStatus::Solution),
            ShownCandidates::All => true,
        }
    }

    /// A short name for a control.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ShownCandidates::Chosen => "chosen",
            ShownCandidates::Solutions => "solutions",
            ShownCandidates::All => "all candidates",
        }
    }
}

/// Two configurations closer than this in every joint (rad) are drawn once.
pub const SAME_CONFIGURATION_RAD: f64 = 1e-6;

/// The candidates drawn as ghosts: those `shown` lets through with joint values, not the
/// solid arm's configuration `solid_q`, each configuration once (the first, in candidate
/// order, of a set of identical ones: a vertical approach gives pairs).
#[must_use]
pub fn ghost_candidates<'a>(
    candidates: &'a Candidates,
    shown: ShownCandidates,
    chosen: Option<usize>,
    solid_q: &Joints,
) -> Vec<(&'a Joints, &'a CandidateStatus)> {
    let mut out: Vec<(&Joints, &CandidateStatus)> = Vec::new();
    for c in &candidates.candidates {
        let Some(q) = &c.q else { continue };
        let same = |other: &Joints| (q - other).amax() < SAME_CONFIGURATION_RAD;
        if Some(c.index) == chosen
            || !shown.shows(&c.status)
            || same(solid_q)
            || out.iter().any(|(other, _)| same(other))
        {
            continue;
        }
        out.push((q, &c.status));
    }
    out
}
