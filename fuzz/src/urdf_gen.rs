//! A structure-aware generator of near-valid URDF.

use std::fmt::Write as _;

use arbitrary::Arbitrary;

use crate::Num;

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
