//! What a file says that does not stop it from loading but that a user must be told:
//! [`UrdfWarning`], carried by [`UrdfModel::warnings`](super::UrdfModel::warnings).

use crate::dynamics::Inertial;
use crate::dynamics::inertial::physical_problem;
use crate::error::Sig;

use super::UrdfLink;

/// Something a URDF says that loads but is doubtful. Each names the element and the defect;
/// `Display` writes a sentence for a person (the viewer's status line, the CLI's stderr).
///
/// ```
/// use lv5150_kin::urdf::{UrdfOptions, UrdfWarning, load_urdf_str};
///
/// // A 5-joint chain whose link `l3` has principal moments 1.2, 1.3 and 3.1 g·m²: 3.1 > 1.2 + 1.3.
/// let xml = include_str!("../../data/inertia_triangle.urdf");
/// let model = load_urdf_str(xml, &UrdfOptions::default())?;
/// let UrdfWarning::Inertia { link, in_dynamics, .. } = &model.warnings[0] else { panic!() };
/// assert_eq!((link.as_str(), *in_dynamics), ("l3", true));
/// assert!(model.warnings[0].to_string().contains("triangle inequality"));
/// // The dynamics say that they rest on it.
/// assert_eq!(model.arm.dynamics().unwrap().doubtful_links(), ["l3"]);
/// # Ok::<(), lv5150_kin::ModelError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
#[non_exhaustive]
pub enum UrdfWarning {
    /// A link's `<inertial>` is not a rigid body's: a tensor that is not positive definite,
    /// principal moments that break the triangle inequality, a mass that is not positive
    /// with a tensor. Real files carry such numbers (CAD exports, hand edits); kinematics
    /// does not need them. A link on a moving joint enters the dynamics with its numbers as
    /// the file gives them (as Pinocchio does), and the dynamics model says it rests on
    /// them ([`Dynamics::doubtful_links`](crate::dynamics::Dynamics::doubtful_links)); a link fixed to
    /// the base carries no torque and is left out. [`UrdfOptions::strict_inertia`](super::UrdfOptions::strict_inertia) refuses
    /// such files instead.
    Inertia {
        /// The link.
        link: String,
        /// Its mass (kg).
        mass: f64,
        /// The six numbers as given: ixx, ixy, ixz, iyy, iyz, izz (kg·m²).
        inertia: [f64; 6],
        /// The condition it fails, a sentence.
        condition: String,
        /// Whether a joint of the arm carries the link, so that its numbers enter the
        /// dynamics; `false` for a link fixed to the base.
        in_dynamics: bool,
    },
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfWarning::Inertia {
                link,
                mass,
                inertia,
                condition,
                in_dynamics,
            } => {
                let numbers: Vec<String> = inertia.iter().map(|v| Sig(*v).to_string()).collect();
                write!(
                    f,
                    "link {link:?}: inertial (mass {} kg, ixx ixy ixz iyy iyz izz = {}) is not a rigid body's: {condition}; ",
                    Sig(*mass),
                    numbers.join(" ")
                )?;
                if *in_dynamics {
                    f.write_str("its dynamics are used as the file gives them, so torques that involve it are doubtful")
                } else {
                    f.write_str("it is fixed to the base, so the dynamics leave it out")
                }
            }
        }
    }
}

/// The six URDF numbers of a tensor.
pub(crate) fn six(i: &Inertial) -> [f64; 6] {
    let t = &i.inertia;
    [
        t[(0, 0)],
        t[(0, 1)],
        t[(0, 2)],
        t[(1, 1)],
        t[(1, 2)],
        t[(2, 2)],
    ]
}

/// Why a link's inertial is not a rigid body's, or `None` (a massless link and a point mass
/// are fine).
pub(crate) fn inertia_problem(i: &Inertial) -> Option<String> {
    if i.is_massless() || (i.mass > 0.0 && i.inertia.iter().all(|&v| v == 0.0)) {
        return None;
    }
    physical_problem(i.mass, &i.inertia)
}

/// A warning for every link whose inertial is not a rigid body's, in link order.
pub(crate) fn inertia_warnings(links: &[UrdfLink]) -> Vec<UrdfWarning> {
    links
        .iter()
        .filter_map(|l| {
            let condition = inertia_problem(&l.inertial)?;
            Some(UrdfWarning::Inertia {
                link: l.name.clone(),
                mass: l.inertial.mass,
                inertia: six(&l.inertial),
                condition,
                in_dynamics: l.dh_frame != 0,
            })
        })
        .collect()
}
