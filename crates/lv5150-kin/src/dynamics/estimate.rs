//! An estimate of the Lab-Volt 5150's masses, which the paper does not give.
//!
//! No published mass of the arm's links was found. Each body is a few primitives, the shapes
//! and places of the project's own model (`assets/lv5150/lv5150.urdf`: plates, hubs,
//! gripper), with plausible densities: aluminium (2700 kg/m³) for the plates and the gripper,
//! 3500 kg/m³ for a hub holding a motor and its gearing (steel, copper and air). The numbers
//! are an estimate, to be replaced by weighed ones: build a [`Dynamics`] with
//! [`Dynamics::new`] and attach it with [`crate::Arm::with_dynamics`].

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::{Dynamics, RigidBody};
use crate::chain::SerialChain;

/// Where each number of the Lab-Volt estimate comes from, sentences for a person.
pub const LAB_VOLT_MASS_SOURCES: &[&str] = &[
    "ESTIMATE: the paper gives no masses and no published link masses of the Lab-Volt 5150 were found",
    "shapes and places: the primitives of assets/lv5150/lv5150.urdf, on the DH lengths of the paper",
    "aluminium plates and gripper: 2700 kg/m³ (turntable 1.19 kg, each arm plate 0.44 kg, gripper 0.15 kg, fingers 0.02 kg each)",
    "joint hubs (motor and gearing in a housing): 3500 kg/m³, an assumed mean density (shoulder 0.37 kg, elbow 0.29 kg, wrist 0.21 kg, roll housing 0.22 kg)",
];

const ALUMINIUM: f64 = 2700.0;
const HUB: f64 = 3500.0;

/// A solid box of `size` (m) and `density`, centred at `at`.
fn solid_box(density: f64, size: [f64; 3], at: Vector3<f64>) -> RigidBody {
    let [x, y, z] = size;
    let mass = density * x * y * z;
    let k = mass / 12.0;
    RigidBody {
        mass,
        com: at,
        inertia: Matrix3::from_diagonal(&Vector3::new(
            k * (y * y + z * z),
            k * (x * x + z * z),
            k * (x * x + y * y),
        )),
    }
}

/// A solid cylinder along z of radius `r` and length `l` (m), centred at `at`.
fn solid_cylinder(density: f64, r: f64, l: f64, at: Vector3<f64>) -> RigidBody {
    let mass = density * std::f64::consts::PI * r * r * l;
    let across = mass * (3.0 * r * r + l * l) / 12.0;
    RigidBody {
        mass,
        com: at,
        inertia: Matrix3::from_diagonal(&Vector3::new(across, across, mass * r * r / 2.0)),
    }
}

fn lumped(parts: &[RigidBody]) -> RigidBody {
    parts
        .iter()
        .fold(RigidBody::massless(), |acc, p| acc.lumped(p))
}

/// The estimated bodies of the Lab-Volt 5150 on its DH chain (see the module documentation).
pub(crate) fn lab_volt_bodies(chain: &SerialChain) -> [RigidBody; 5] {
    let v = Vector3::new;
    // The arm's pitch bodies: x along the link, z the joint axis (thickness), y its height.
    let plate = solid_box(ALUMINIUM, [0.230_25, 0.05, 0.014], v(0.095_125, 0.0, 0.0));
    // Body 0 turns about z; the shoulder axis at d1 = 0.2554 m, the turntable 0.1354 m below.
    let (table, side) = (0.12, 0.045);
    let y_axis = Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2);
    let body0 = lumped(&[
        solid_cylinder(ALUMINIUM, 0.075, 0.025, v(0.0, 0.0, table + 0.0125)),
        solid_box(
            ALUMINIUM,
            [0.07, 0.012, 0.135],
            v(0.0, side, table + 0.0925),
        ),
        solid_box(
            ALUMINIUM,
            [0.07, 0.012, 0.135],
            v(0.0, -side, table + 0.0925),
        ),
        solid_cylinder(HUB, 0.02, 0.11, Vector3::zeros())
            .transformed(&(Isometry3::translation(0.0, 0.0, table + 0.1354) * y_axis)),
    ]);
    let body1 = lumped(&[
        plate.clone(),
        solid_cylinder(HUB, 0.022, 0.07, Vector3::zeros()),
    ]);
    let body2 = lumped(&[plate, solid_cylinder(HUB, 0.02, 0.065, Vector3::zeros())]);
    // The roll housing rides on the wrist pitch, along the roll axis (z of the next frame).
    let roll_housing = solid_cylinder(HUB, 0.02, 0.05, v(0.0, 0.0, 0.025));
    let body3 = lumped(&[
        solid_cylinder(HUB, 0.018, 0.06, Vector3::zeros()),
        roll_housing.transformed(&chain.frames[4]),
    ]);
    // The gripper along the roll axis towards the tool point (d5 = 0.115 m).
    let body4 = lumped(&[
        solid_box(ALUMINIUM, [0.03, 0.09, 0.02], v(0.0, 0.0, 0.06)),
        solid_box(ALUMINIUM, [0.02, 0.008, 0.05], v(0.0, 0.012, 0.095)),
        solid_box(ALUMINIUM, [0.02, 0.008, 0.05], v(0.0, -0.012, 0.095)),
    ]);
    [body0, body1, body2, body3, body4]
}

impl Dynamics {
    /// The Lab-Volt 5150 estimate on `chain` (the preset's, [`crate::Arm::chain`]), no
    /// effort limits (the paper gives none): see [`LAB_VOLT_MASS_SOURCES`].
    #[must_use]
    pub fn lab_volt_estimate(chain: SerialChain) -> Dynamics {
        let mut d = Dynamics::massless(chain);
        d.links = lab_volt_bodies(&d.chain);
        d.sources = LAB_VOLT_MASS_SOURCES
            .iter()
            .map(|s| (*s).to_owned())
            .collect();
        d.refresh();
        d
    }
}
