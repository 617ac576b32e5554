//! Shared pieces of the fuzz targets: value generators that mix edge cases with raw bit
//! patterns, the arms under test, and the invariant checks (by the reference DH product).

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::OnceLock;

use arbitrary::Arbitrary;
use lv5150_kin::{
    Arm, ArmSpec, CandidateStatus, Candidates, DhParams, Direction, Joint, Joints, MotionLimits,
    POSITION_TOLERANCE, ROTATION_TOLERANCE, Solution, reference, urdf,
};
use nalgebra::{
    Isometry3, IsometryMatrix3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3,
};

/// Values the solver and the validators treat specially.
pub const NICE: [f64; 28] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    0.19025,
    0.115,
    0.2554,
    PI,
    -PI,
    FRAC_PI_2,
    -FRAC_PI_2,
    TAU,
    1e-9,
    -1e-9,
    1e-12,
    1e-15,
    1e-300,
    5e-324,
    1e3,
    1_000.000_000_000_1,
    1e4,
    1e6,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN_POSITIVE,
];

/// A number: an edge case, a small decimal, or any bit pattern.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Num {
    /// One of [`NICE`].
    Nice(u8),
    /// `i / 1000`.
    Small(i16),
    /// Any f64.
    Raw(u64),
}

impl Num {
    /// The value.
    #[must_use]
    pub fn get(self) -> f64 {
        match self {
            Num::Nice(i) => NICE[usize::from(i) % NICE.len()],
            Num::Small(i) => f64::from(i) / 1000.0,
            Num::Raw(b) => f64::from_bits(b),
        }
    }
}

/// How to pick one joint value of a configuration within the limits.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum JointPick {
    /// Exactly at the lower limit.
    Lower,
    /// Exactly at the upper limit.
    Upper,
    /// One of 0, ±π/2, ±π (a singular or wrap-around value), when within the limits.
    Special(u8),
    /// A special value moved by `10^-(6 + k % 7)` (1e-6 to 1e-12), signed.
    NearSpecial(u8, u8, bool),
    /// Uniform within the limits (wide limits clipped to ±3π).
    Uniform(u64),
}

const SPECIAL: [f64; 5] = [0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI];

/// The limits of joint `i`, infinite ones replaced so that the range spans at most 3 turns
/// (and always lies within the limits, however far from zero they are).
fn clip(arm: &Arm, i: usize) -> (f64, f64) {
    let j = &arm.joints()[i];
    let lo = if j.lower.is_finite() {
        j.lower
    } else {
        (-3.0 * PI).min(j.upper - 2.0 * PI)
    };
    (lo, j.upper.min(lo + 6.0 * PI))
}

/// A configuration within the limits of `arm`.
#[must_use]
pub fn config_within(arm: &Arm, picks: &[JointPick; 5]) -> Joints {
    Joints::from_fn(|i, _| {
        let (lo, hi) = clip(arm, i);
        let v = match picks[i] {
            JointPick::Lower => lo,
            JointPick::Upper => hi,
            JointPick::Special(k) => SPECIAL[usize::from(k) % SPECIAL.len()],
            JointPick::NearSpecial(k, e, neg) => {
                let d = 10f64.powi(-(6 + i32::from(e % 7)));
                SPECIAL[usize::from(k) % SPECIAL.len()] + if neg { -d } else { d }
            }
            #[allow(clippy::cast_precision_loss)]
            JointPick::Uniform(b) => lo + (hi - lo) * (b as f64 / u64::MAX as f64),
        };
        if v >= lo && v <= hi {
            v
        } else {
            lo + 0.5 * (hi - lo)
        }
    })
}

/// A "current" configuration: any bit pattern (raw), or one within the limits.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Current {
    /// Any five f64 (most are refused as invalid; that path is fuzzed too).
    Raw([u64; 5]),
    /// Within the limits.
    Within([JointPick; 5]),
}

impl Current {
    /// The configuration.
    #[must_use]
    pub fn get(&self, arm: &Arm) -> Joints {
        match self {
            Current::Raw(b) => Joints::from_fn(|i, _| f64::from_bits(b[i])),
            Current::Within(p) => config_within(arm, p),
        }
    }
}

fn unlimited(arm: &Arm) -> Arm {
    let mut spec = arm.spec().clone();
    for j in &mut spec.joints {
        j.lower = f64::NEG_INFINITY;
        j.upper = f64::INFINITY;
    }
    Arm::new(spec).unwrap_or_else(|_| arm.clone())
}

/// A family member with every generalisation: shoulder and wrist offsets, unequal links,
/// joint offsets and negative directions, a mount and a tool transform.
fn general() -> Arm {
    let names = ["j1", "j2", "j3", "j4", "j5"];
    let offsets = [0.3, -0.2, 0.1, 1.0, -2.0];
    let joints = std::array::from_fn(|i| Joint {
        name: names[i].into(),
        offset: offsets[i],
        direction: if i % 2 == 0 {
            Direction::Positive
        } else {
            Direction::Negative
        },
        lower: -4.0,
        upper: 4.0,
        weight: 1.0 + 0.25 * i as f64,
    });
    let spec = ArmSpec {
        name: "general".into(),
        dh: DhParams {
            d1: 0.3,
            a1: 0.05,
            a2: 0.25,
            a3: 0.18,
            a4: 0.02,
            d5: 0.1,
        },
        joints,
        mount: Isometry3::from_parts(
            Translation3::new(0.1, -0.2, 0.05),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.2, 0.7)),
        ),
        tool: Isometry3::from_parts(
            Translation3::new(0.01, 0.0, 0.03),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.3, 0.5)),
        ),
        symmetric_tool: false,
        home: [0.0; 5],
        motion: MotionLimits::default(),
        chain: None,
    };
    Arm::new(spec).unwrap_or_else(|_| Arm::lab_volt_5150())
}

fn urdf_arm() -> Arm {
    let xml = include_str!("../../assets/lv5150/lv5150.urdf");
    let options = urdf::UrdfOptions {
        use_ros_package_path: false,
        base_dir: Some(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/lv5150").into()),
        ..urdf::UrdfOptions::default()
    };
    Arm::from_urdf_str(xml, &options).unwrap_or_else(|_| Arm::lab_volt_5150())
}

/// The arms under test: the Lab-Volt preset, it unlimited, with a symmetric tool, the
/// Lab-Volt URDF, and a general family member.
pub fn arms() -> &'static [Arm] {
    static ARMS: OnceLock<Vec<Arm>> = OnceLock::new();
    ARMS.get_or_init(|| {
        let lv = Arm::lab_volt_5150();
        vec![
            lv.clone(),
            unlimited(&lv),
            lv.with_symmetric_tool(true).unwrap_or_else(|_| lv.clone()),
            urdf_arm(),
            general(),
            unlimited(&general()),
        ]
    })
}

/// An arm by index.
#[must_use]
pub fn arm(i: u8) -> &'static Arm {
    let a = arms();
    &a[usize::from(i) % a.len()]
}

/// Angle between two rotation matrices, precise for small angles.
#[must_use]
pub fn rotation_angle(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let x = (a - b).norm() / (2.0 * std::f64::consts::SQRT_2);
    2.0 * x.min(1.0).asin()
}

/// Position and rotation residual of `q` against `target` by the plain DH product.
#[must_use]
pub fn residual(arm: &Arm, q: &Joints, target: &IsometryMatrix3<f64>) -> (f64, f64) {
    let m = reference::fk_dh_product(arm, q);
    let p = m.fixed_view::<3, 1>(0, 3).into_owned();
    let r = m.fixed_view::<3, 3>(0, 0).into_owned();
    (
        (p - target.translation.vector).norm(),
        rotation_angle(&r, target.rotation.matrix()),
    )
}

/// What a solution of `target` must reach: the target, or for a half-turned roll of a
/// symmetric tool the target turned by π about its approach.
fn reached_target(target: &IsometryMatrix3<f64>, roll_flipped: bool) -> IsometryMatrix3<f64> {
    if roll_flipped {
        target * Rotation3::from_axis_angle(&Vector3::z_axis(), PI)
    } else {
        *target
    }
}

/// Tolerance of the reference check: the solver's tolerance plus the rounding of two
/// different FK evaluations (closed form against the DH product) at the arm's scale.
fn tolerances(arm: &Arm, target: &IsometryMatrix3<f64>) -> (f64, f64) {
    let size = arm.scale() + target.translation.vector.norm() + 1.0;
    (
        POSITION_TOLERANCE + 1e-13 * size,
        ROTATION_TOLERANCE + 1e-13,
    )
}

/// The pose the solver solves for `target`: itself, or, when its approach is off the arm's
/// plane by more than the rotation tolerance but no more than `PLANE_TOLERANCE` (rounding at
/// the door), the pose turned into the plane (the solver reports the angle).
fn solved_target(arm: &Arm, target: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
    match arm.nearest_reachable(target) {
        Ok((reachable, angle))
            if angle > lv5150_kin::ROTATION_TOLERANCE && angle <= lv5150_kin::PLANE_TOLERANCE =>
        {
            IsometryMatrix3::from_parts(
                reachable.translation,
                reachable.rotation.to_rotation_matrix(),
            )
        }
        _ => *target,
    }
}

/// Every candidate marked `Solution` reproduces `target` (validated; turned into the arm's
/// plane when rounding left it just off) within the tolerance.
pub fn check_candidates(arm: &Arm, all: &Candidates, target: &IsometryMatrix3<f64>) {
    let target = &solved_target(arm, target);
    let (tp, tr) = tolerances(arm, target);
    for c in &all.candidates {
        if c.status == CandidateStatus::Solution {
            let Some(q) = c.q else {
                panic!("solution without joints: {c:?}");
            };
            assert!(q.iter().all(|v| v.is_finite()), "{c:?}");
            assert!(arm.limit_violations(&q).is_empty(), "outside limits: {c:?}");
            let (dp, dr) = residual(arm, &q, &reached_target(target, c.roll_flipped));
            assert!(
                dp <= tp && dr <= tr,
                "candidate {} residual {dp:e} m, {dr:e} rad for {target:?}: {c:?}",
                c.index
            );
        }
    }
}

/// The chosen solution reproduces `target`.
pub fn check_solution(arm: &Arm, s: &Solution, target: &IsometryMatrix3<f64>) {
    let target = &solved_target(arm, target);
    let (tp, tr) = tolerances(arm, target);
    let (dp, dr) = residual(arm, &s.q, &reached_target(target, s.roll_flipped));
    assert!(
        dp <= tp && dr <= tr,
        "solution residual {dp:e} m, {dr:e} rad for {target:?}: {s:?}"
    );
    assert!(arm.limit_violations(&s.q).is_empty(), "{s:?}");
}

/// FK of a configuration within the limits, then IK from `current`: never unreachable, and
/// every solution exact. With `must_solve` false only exactness is checked.
pub fn round_trip(arm: &Arm, q: &Joints, current: &Joints, must_solve: bool) {
    let target = arm.fk_frame(q);
    let Ok(all) = arm.ik_candidates(&target, current) else {
        return; // an invalid current
    };
    check_candidates(arm, &all, &target);
    match arm.ik(&target, current) {
        Ok(s) => check_solution(arm, &s, &target),
        Err(e) => assert!(
            !must_solve,
            "FK of {q:?} (within the limits) reported unreachable from {current:?}: {e}\n{:#?}",
            all.candidates
        ),
    }
}

/// Everything a loaded URDF model offers, with the invariants that must hold: the arm's FK
/// agrees with the URDF chain's at the tool link, and FK of home is solved exactly.
pub fn exercise_model(model: &urdf::UrdfModel) {
    let arm = &model.arm;
    let home = arm.home();
    let values = model.joint_values(&home, &[]);
    let _ = model.chain_fk(&values);
    let links = model.world_from_links(&home, &values);
    let tool = arm.fk(&home);
    if let Some(t) = links.get(model.tool_link) {
        let d = (t.translation.vector - tool.translation.vector).norm();
        let size = arm.scale() + tool.translation.vector.norm() + 1.0;
        assert!(
            d <= 1e-6 * size,
            "URDF chain and arm FK disagree by {d:e} m at the tool link"
        );
    }
    let sane = arm.scale() > 1e-3 && arm.scale() < 1e2;
    round_trip(arm, &home, &home, sane);
}

/// A structure-aware generator of near-valid URDF.
pub mod urdf_gen {
    use std::fmt::Write as _;

    use arbitrary::Arbitrary;

    use super::Num;

    /// A joint type, or an unknown one.
    #[derive(Arbitrary, Debug, Clone, Copy)]
    pub enum Kind {
        /// revolute
        Revolute,
        /// continuous
        Continuous,
        /// prismatic
        Prismatic,
        /// fixed
        Fixed,
        /// floating
        Floating,
        /// planar
        Planar,
        /// not a URDF type
        Unknown,
    }

    impl Kind {
        fn name(self) -> &'static str {
            match self {
                Kind::Revolute => "revolute",
                Kind::Continuous => "continuous",
                Kind::Prismatic => "prismatic",
                Kind::Fixed => "fixed",
                Kind::Floating => "floating",
                Kind::Planar => "planar",
                Kind::Unknown => "hinge",
            }
        }
    }

    /// A joint axis.
    #[derive(Arbitrary, Debug, Clone, Copy)]
    pub enum Axis {
        /// ±x, ±y, ±z.
        Unit(u8),
        /// Any three numbers.
        Raw([Num; 3]),
        /// No `<axis>` element.
        Absent,
    }

    /// A `<limit>` element.
    #[derive(Arbitrary, Debug, Clone, Copy)]
    pub struct Limit {
        lower: Option<Num>,
        upper: Option<Num>,
        velocity: Option<Num>,
        effort: Num,
    }

    /// Changes to one joint of the template (or a new joint): `None` keeps the template.
    #[derive(Arbitrary, Debug, Clone)]
    pub struct JointGen {
        kind: Option<Kind>,
        xyz: Option<[Num; 3]>,
        rpy: Option<[Num; 3]>,
        /// Multiples of π/2 for the rpy, near-valid rotations.
        rpy_quarter: Option<[i8; 3]>,
        axis: Option<Axis>,
        limit: Option<Option<Limit>>,
        /// Parent link by index (rewires the tree).
        parent: Option<u8>,
        mimic: Option<(u8, Num, Num)>,
    }

    /// Geometry on a link.
    #[derive(Arbitrary, Debug, Clone)]
    pub enum Geom {
        /// A box.
        Box([Num; 3]),
        /// A cylinder.
        Cylinder(Num, Num),
        /// A sphere.
        Sphere(Num),
        /// A capsule.
        Capsule(Num, Num),
        /// A mesh reference.
        Mesh(u8, Option<[Num; 3]>),
    }

    /// A robot: the Lab-Volt-like template chain with changes.
    #[derive(Arbitrary, Debug, Clone)]
    pub struct Robot {
        changes: Vec<JointGen>,
        extra: Vec<JointGen>,
        drop: Option<u8>,
        tool: Option<u8>,
        geometry: Vec<(u8, bool, Geom)>,
        duplicate_link: Option<u8>,
    }

    const LINKS: [&str; 7] = ["base", "l1", "l2", "l3", "l4", "l5", "tool"];
    const AXES: [&str; 6] = ["1 0 0", "-1 0 0", "0 1 0", "0 -1 0", "0 0 1", "0 0 -1"];
    const MESHES: [&str; 8] = [
        "package://lv5150/meshes/a.stl",
        "package://../x.stl",
        "meshes/../../x.stl",
        "/etc/passwd",
        "file:///dev/zero",
        "http://example.invalid/a.stl",
        "a\\b.stl",
        "",
    ];

    struct TJoint {
        kind: &'static str,
        xyz: String,
        rpy: String,
        axis: Option<String>,
        limit: Option<String>,
        parent: usize,
        child: usize,
        mimic: Option<String>,
    }

    fn f(v: f64) -> String {
        format!("{v:?}")
    }

    fn template() -> Vec<TJoint> {
        let lim = Some(r#"<limit lower="-3" upper="3" effort="1" velocity="1"/>"#.to_string());
        let j = |xyz: &str, axis: &str, p: usize| TJoint {
            kind: "revolute",
            xyz: xyz.into(),
            rpy: "0 0 0".into(),
            axis: Some(axis.into()),
            limit: lim.clone(),
            parent: p,
            child: p + 1,
            mimic: None,
        };
        let mut v = vec![
            j("0 0 0.1", "0 0 1", 0),
            j("0 0 0.1", "0 -1 0", 1),
            j("0.2 0 0", "0 -1 0", 2),
            j("0.2 0 0", "0 -1 0", 3),
            j("0 0 -0.05", "0 0 -1", 4),
        ];
        v.push(TJoint {
            kind: "fixed",
            xyz: "0 0 -0.06".into(),
            rpy: "3.141592653589793 0 0".into(),
            axis: None,
            limit: None,
            parent: 5,
            child: 6,
            mimic: None,
        });
        v
    }

    fn apply(t: &mut TJoint, g: &JointGen, n_links: usize) {
        if let Some(k) = g.kind {
            t.kind = k.name();
        }
        if let Some(x) = g.xyz {
            t.xyz = format!("{} {} {}", f(x[0].get()), f(x[1].get()), f(x[2].get()));
        }
        if let Some(r) = g.rpy {
            t.rpy = format!("{} {} {}", f(r[0].get()), f(r[1].get()), f(r[2].get()));
        }
        if let Some(q) = g.rpy_quarter {
            let h = std::f64::consts::FRAC_PI_2;
            t.rpy = format!(
                "{} {} {}",
                f(f64::from(q[0] % 5) * h),
                f(f64::from(q[1] % 5) * h),
                f(f64::from(q[2] % 5) * h)
            );
        }
        match g.axis {
            Some(Axis::Unit(i)) => t.axis = Some(AXES[usize::from(i) % 6].into()),
            Some(Axis::Raw(a)) => {
                t.axis = Some(format!(
                    "{} {} {}",
                    f(a[0].get()),
                    f(a[1].get()),
                    f(a[2].get())
                ));
            }
            Some(Axis::Absent) => t.axis = None,
            None => {}
        }
        if let Some(l) = g.limit {
            t.limit = l.map(|l| {
                let mut s = String::from("<limit");
                if let Some(v) = l.lower {
                    let _ = write!(s, r#" lower="{}""#, f(v.get()));
                }
                if let Some(v) = l.upper {
                    let _ = write!(s, r#" upper="{}""#, f(v.get()));
                }
                if let Some(v) = l.velocity {
                    let _ = write!(s, r#" velocity="{}""#, f(v.get()));
                }
                let _ = write!(s, r#" effort="{}"/>"#, f(l.effort.get()));
                s
            });
        }
        if let Some(p) = g.parent {
            t.parent = usize::from(p) % n_links.max(1);
        }
        if let Some((j, m, o)) = g.mimic {
            t.mimic = Some(format!(
                r#"<mimic joint="j{}" multiplier="{}" offset="{}"/>"#,
                j % 8,
                f(m.get()),
                f(o.get())
            ));
        }
    }

    impl Robot {
        /// The tool link option, when the generator names one.
        #[must_use]
        pub fn tool_link(&self) -> Option<String> {
            self.tool.map(|t| link_name(usize::from(t) % 9))
        }

        /// The URDF text.
        #[must_use]
        pub fn to_xml(&self) -> String {
            let mut joints = template();
            let mut n_links = LINKS.len();
            for e in self.extra.iter().take(4) {
                let mut t = TJoint {
                    kind: "fixed",
                    xyz: "0 0 0.01".into(),
                    rpy: "0 0 0".into(),
                    axis: None,
                    limit: None,
                    parent: n_links - 1,
                    child: n_links,
                    mimic: None,
                };
                apply(&mut t, e, n_links);
                joints.push(t);
                n_links += 1;
            }
            for (i, c) in self.changes.iter().take(8).enumerate() {
                if let Some(t) = joints.get_mut(i % (6 + self.extra.len().min(4))) {
                    apply(t, c, n_links);
                }
            }
            if let Some(d) = self.drop {
                let i = usize::from(d) % joints.len();
                joints.remove(i);
            }
            let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"fuzz\">\n");
            for l in 0..n_links {
                let _ = writeln!(s, "  <link name=\"{}\">", link_name(l));
                for (_, collision, g) in self
                    .geometry
                    .iter()
                    .take(6)
                    .filter(|(k, _, _)| usize::from(*k) % n_links == l)
                {
                    let tag = if *collision { "collision" } else { "visual" };
                    let geom = match g {
                        Geom::Box(v) => format!(
                            r#"<box size="{} {} {}"/>"#,
                            f(v[0].get()),
                            f(v[1].get()),
                            f(v[2].get())
                        ),
                        Geom::Cylinder(r, h) => format!(
                            r#"<cylinder radius="{}" length="{}"/>"#,
                            f(r.get()),
                            f(h.get())
                        ),
                        Geom::Sphere(r) => format!(r#"<sphere radius="{}"/>"#, f(r.get())),
                        Geom::Capsule(r, h) => format!(
                            r#"<capsule radius="{}" length="{}"/>"#,
                            f(r.get()),
                            f(h.get())
                        ),
                        Geom::Mesh(m, scale) => {
                            let mut g = format!(
                                r#"<mesh filename="{}""#,
                                MESHES[usize::from(*m) % MESHES.len()]
                            );
                            if let Some(v) = scale {
                                let _ = write!(
                                    g,
                                    r#" scale="{} {} {}""#,
                                    f(v[0].get()),
                                    f(v[1].get()),
                                    f(v[2].get())
                                );
                            }
                            g + "/>"
                        }
                    };
                    let _ = writeln!(s, "    <{tag}><geometry>{geom}</geometry></{tag}>");
                }
                s.push_str("  </link>\n");
            }
            if let Some(d) = self.duplicate_link {
                let _ = writeln!(
                    s,
                    "  <link name=\"{}\"/>",
                    link_name(usize::from(d) % n_links)
                );
            }
            for (i, j) in joints.iter().enumerate() {
                let _ = writeln!(s, "  <joint name=\"j{i}\" type=\"{}\">", j.kind);
                let _ = writeln!(
                    s,
                    "    <parent link=\"{}\"/><child link=\"{}\"/>",
                    link_name(j.parent),
                    link_name(j.child)
                );
                let _ = writeln!(s, "    <origin xyz=\"{}\" rpy=\"{}\"/>", j.xyz, j.rpy);
                if let Some(a) = &j.axis {
                    let _ = writeln!(s, "    <axis xyz=\"{a}\"/>");
                }
                if let Some(l) = &j.limit {
                    let _ = writeln!(s, "    {l}");
                }
                if let Some(m) = &j.mimic {
                    let _ = writeln!(s, "    {m}");
                }
                s.push_str("  </joint>\n");
            }
            s.push_str("</robot>\n");
            s
        }
    }

    fn link_name(i: usize) -> String {
        LINKS
            .get(i)
            .map_or_else(|| format!("extra{i}"), |s| (*s).to_string())
    }
}
