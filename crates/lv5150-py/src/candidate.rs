//! `lv5150.Candidate`: one of the paper's eight IK candidates, read-only.

// The doc comments of the #[pymethods] are the Python docstrings `help()` shows, written in
// Python's conventions (names without backticks, doctest output such as ['a', 'b']).
#![allow(clippy::doc_markdown, clippy::doc_link_with_quotes)]

use lv5150_kin::{Candidate, CandidateStatus};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::joints_to_py;

/// One of the eight IK candidates of `Arm.ik_candidates`, in the core's fixed order
/// (`index = 4*shoulder + 2*wrist + elbow`): its joints (rad), branch labels, status, FK
/// residuals (m, rad) and weighted displacement from the current configuration (rad).
/// Read-only.
///
/// >>> arm = lv5150.Arm.lab_volt_5150()
/// >>> best = min((c for c in arm.ik_candidates(arm.fk(arm.home)) if c.is_solution),
/// ...            key=lambda c: c.displacement)
/// >>> best.shoulder, best.status, bool(np.allclose(best.q, arm.home))
/// ('front', 'solution', True)
#[pyclass(name = "Candidate", module = "lv5150", frozen)]
pub(crate) struct PyCandidate {
    candidate: Candidate,
}

impl From<Candidate> for PyCandidate {
    fn from(candidate: Candidate) -> Self {
        PyCandidate { candidate }
    }
}

#[pymethods]
impl PyCandidate {
    /// Position among the eight (int, 0 to 7): `4*shoulder + 2*wrist + elbow`.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.index
    /// 1
    #[getter]
    fn index(&self) -> usize {
        self.candidate.index
    }

    /// Joint values (rad), a float64 array of shape (5,); None when the branch is out of reach.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.q.shape
    /// (5,)
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.candidate.q.as_ref().map(|q| joints_to_py(py, q))
    }

    /// `"front"` (the waist points at the tool point) or `"back"` (a half turn from it).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.shoulder
    /// 'front'
    #[getter]
    fn shoulder(&self) -> &'static str {
        self.candidate.branch.shoulder.name()
    }

    /// Sign taken for S234 (the paper's eq. 35): `"negative"` or `"positive"`.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.wrist
    /// 'negative'
    #[getter]
    fn wrist(&self) -> &'static str {
        self.candidate.branch.wrist.name()
    }

    /// `"up"` or `"down"`: the elbow above or below the shoulder-wrist line.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.elbow
    /// 'down'
    #[getter]
    fn elbow(&self) -> &'static str {
        self.candidate.branch.elbow().name()
    }

    /// Sign taken for S3 (the paper's eq. 40): `"negative"` or `"positive"`.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.elbow_sign
    /// 'positive'
    #[getter]
    fn elbow_sign(&self) -> &'static str {
        self.candidate.branch.elbow_sign.name()
    }

    /// `"solution"`, `"not_a_solution"`, `"out_of_reach"`, `"outside_limits"`,
    /// `"collision"` or, for a URDF arm the family fits only within its tolerance,
    /// `"not_converged"` (the refinement on the file's chain missed the target; the errors say
    /// by how much).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.status, c.joints_outside_limits  # its wrist pitch is past the limit
    /// ('outside_limits', [3])
    #[getter]
    fn status(&self) -> &'static str {
        self.candidate.status.name()
    }

    /// Whether this candidate is a feasible solution (bool): exact and within the limits.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.is_solution
    /// False
    #[getter]
    fn is_solution(&self) -> bool {
        self.candidate.is_solution()
    }

    /// Distance from FK's tool point to the target's (m); NaN when `q` is None.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.position_error < 1e-12
    /// True
    #[getter]
    fn position_error(&self) -> f64 {
        self.candidate.position_error
    }

    /// Angle from FK's orientation to the target's (rad); NaN when `q` is None.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.rotation_error < 1e-12
    /// True
    #[getter]
    fn rotation_error(&self) -> f64 {
        self.candidate.rotation_error
    }

    /// Weighted sum of absolute joint displacements from the current configuration (rad);
    /// NaN when `q` is None. The choice of `Arm.ik` is the solution with the least.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> round(c.displacement, 6)  # a full turn of the wrist pitch
    /// 6.283185
    #[getter]
    fn displacement(&self) -> f64 {
        self.candidate.displacement
    }

    /// For `"out_of_reach"`: how far the wrist point is from the reachable region (m); else
    /// None.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> T = arm.fk(arm.home); T[0, 3] += 1.0  # a metre further
    /// >>> round(arm.ik_candidates(T)[0].reach_gap, 3)
    /// 0.825
    #[getter]
    fn reach_gap(&self) -> Option<f64> {
        match self.candidate.status {
            CandidateStatus::OutOfReach { distance } => Some(distance),
            _ => None,
        }
    }

    /// For `"outside_limits"`: the joints (0 to 4) outside their limits (list of int); else [].
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.joints_outside_limits
    /// [3]
    #[getter]
    fn joints_outside_limits(&self) -> Vec<usize> {
        match self.candidate.status {
            CandidateStatus::OutsideLimits { joints } => joints.iter().collect(),
            _ => Vec::new(),
        }
    }

    /// Whether the roll was turned by a half turn (a symmetric tool): the same grasp (bool).
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> c = arm.ik_candidates(arm.fk(arm.home))[1]  # the elbow-down branch at home
    /// >>> c.roll_flipped
    /// False
    #[getter]
    fn roll_flipped(&self) -> bool {
        self.candidate.roll_flipped
    }

    /// The joints (0 to 4) of a solution clamped onto a limit they overshot by at most
    /// 1e-4 rad (a file's ±3.14158 limits, a zero pose on a limit): `position_error` and
    /// `rotation_error` are then the clamped joints' residual. Empty for an exact solution.
    ///
    /// >>> arm = lv5150.Arm.lab_volt_5150()
    /// >>> arm.ik_candidates(arm.fk(arm.home))[0].clamped
    /// []
    #[getter]
    fn clamped(&self) -> Vec<usize> {
        self.candidate.clamped.iter().collect()
    }

    fn __repr__(&self) -> String {
        let c = &self.candidate;
        let q = c.q.map_or_else(
            || "None".to_string(),
            |q| {
                let v: Vec<String> = q.iter().map(|x| format!("{x:.6}")).collect();
                format!("[{}]", v.join(", "))
            },
        );
        format!(
            "Candidate(index={}, shoulder='{}', wrist='{}', elbow='{}', status='{}', q={q}, \
             position_error={:.3e}, rotation_error={:.3e}, displacement={:.6})",
            c.index,
            self.shoulder(),
            self.wrist(),
            self.elbow(),
            self.status(),
            c.position_error,
            c.rotation_error,
            c.displacement,
        )
    }
}
