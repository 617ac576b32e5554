//! The kinematic tree of `<worldbody>` written as URDF text for the URDF loader: `world` is
//! the root link, each body a link, a body's hinge (slide) joint a revolute or continuous
//! (prismatic) joint, a body without joint a fixed one, each named `<site>` a link fixed to
//! its body (a candidate tool frame), geoms visuals and collisions, `<inertial>` the link's.
//!
//! A URDF joint turns about its own origin, an MJCF hinge about its `pos` in the body: the
//! link of a body with a joint at `pos` has its frame there (`link_from_body` =
//! `Translation(-pos)`), and everything of the body is written in it.

use std::collections::HashSet;
use std::fmt::Write as _;

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use super::defaults::{Attrs, Defaults, get};
use super::frames::{Angles, frame, numbers};
use super::xml::{El, Fail};

/// What `<compiler>` and `<asset>` say.
pub(crate) struct Context {
    pub angles: Angles,
    pub autolimits: bool,
    pub meshdir: String,
    /// Mesh assets: name → (file, scale).
    pub meshes: Vec<(String, String, String)>,
    pub defaults: Defaults,
}

/// The URDF being written.
pub(crate) struct Out {
    pub text: String,
    names: HashSet<String>,
    bodies: usize,
}

fn num(x: f64) -> String {
    format!("{x:?}")
}

fn origin(t: &Isometry3<f64>) -> String {
    let v = t.translation.vector;
    let (r, p, y) = t.rotation.euler_angles();
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(v.x),
        num(v.y),
        num(v.z),
        num(r),
        num(p),
        num(y)
    )
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

impl Out {
    pub(crate) fn new() -> Self {
        let mut names = HashSet::new();
        names.insert("world".to_owned());
        Out {
            text: "<?xml version=\"1.0\"?>\n".to_owned(),
            names,
            bodies: 0,
        }
    }

    /// A link name not used yet, from `wanted` (or a number).
    fn unique(&mut self, wanted: Option<&str>) -> String {
        self.bodies += 1;
        let base = wanted.map_or_else(|| format!("body{}", self.bodies), str::to_owned);
        let mut name = base.clone();
        let mut k = 1;
        while !self.names.insert(name.clone()) {
            k += 1;
            name = format!("{base}_{k}");
        }
        name
    }
}

/// Attributes of `el` resolved through the classes, read as a closure for [`frame`].
fn getter(attrs: &Attrs) -> impl Fn(&str) -> Option<String> + '_ {
    move |k| get(attrs, k).map(str::to_owned)
}

impl Context {
    fn frame_of(&self, el: &El, attrs: &Attrs) -> Result<Isometry3<f64>, Fail> {
        frame(&getter(attrs), &self.angles).map_err(|r| el.fail(r))
    }

    /// Writes the body `el` below the link `parent` (whose frame is `parent_from_body` of
    /// the parent body), and its descendants.
    pub(crate) fn body(
        &self,
        el: &El,
        parent: &str,
        parent_link_from_body: &Isometry3<f64>,
        childclass: &str,
        out: &mut Out,
        depth: usize,
    ) -> Result<(), Fail> {
        if depth > crate::urdf::MAX_DEPTH {
            return Err(el.fail("bodies nest too deep"));
        }
        let class = el.attr("childclass").unwrap_or(childclass);
        if !self.defaults.has(class) {
            return Err(el.fail(format!("no default class {class:?}")));
        }
        let name = out.unique(el.attr("name"));
        let placement = self.frame_of(el, &el.attrs)?;
        let joints: Vec<&El> = el
            .children
            .iter()
            .filter(|c| matches!(c.name.as_str(), "joint" | "freejoint"))
            .collect();
        if joints.len() > 1 {
            return Err(el.fail(format!(
                "body {name:?} has {} joints; one per body is read",
                joints.len()
            )));
        }
        let (joint_xml, jpos) = match joints.first() {
            Some(j) => self.joint(j, class, &name)?,
            None => (
                format!("<joint name=\"{}_fixed\" type=\"fixed\">", esc(&name)),
                Vector3::zeros(),
            ),
        };
        let link_from_body = Isometry3::from(Translation3::from(-jpos));
        let joint_origin = parent_link_from_body * placement * Translation3::from(jpos);
        let _ = write!(
            out.text,
            "{joint_xml}{}<parent link=\"{}\"/><child link=\"{}\"/></joint>\n<link name=\"{}\">",
            origin(&joint_origin),
            esc(parent),
            esc(&name),
            esc(&name)
        );
        self.body_parts(el, class, &link_from_body, out)?;
        out.text.push_str("</link>\n");
        self.sites(el, class, &name, &link_from_body, out)?;
        for c in el.children.iter().filter(|c| c.name == "body") {
            self.body(c, &name, &link_from_body, class, out, depth + 1)?;
        }
        Ok(())
    }

    /// The `<joint ...>` start tag (with axis and limit) and the joint's `pos`.
    fn joint(&self, j: &El, class: &str, body: &str) -> Result<(String, Vector3<f64>), Fail> {
        if j.name == "freejoint" {
            return Err(j.fail("free joints are not read (an arm is fixed to the world)"));
        }
        let a = self.defaults.resolve(j, class)?;
        let kind = get(&a, "type").unwrap_or("hinge");
        if !matches!(kind, "hinge" | "slide") {
            return Err(j.fail(format!(
                "joint type {kind:?} is not read (hinge and slide are)"
            )));
        }
        let v3 = |k: &str, d: [f64; 3]| -> Result<Vector3<f64>, Fail> {
            get(&a, k).map_or(Ok(Vector3::from(d)), |t| {
                numbers(t, 3, k)
                    .map(|v| Vector3::new(v[0], v[1], v[2]))
                    .map_err(|r| j.fail(r))
            })
        };
        let pos = v3("pos", [0.0; 3])?;
        let axis = v3("axis", [0.0, 0.0, 1.0])?;
        if get(&a, "ref")
            .and_then(|r| r.trim().parse::<f64>().ok())
            .is_some_and(|r| r != 0.0)
        {
            return Err(j.fail("a joint ref other than 0 is not read"));
        }
        let range = get(&a, "range")
            .map(|r| numbers(r, 2, "range").map_err(|e| j.fail(e)))
            .transpose()?;
        let limited = match get(&a, "limited").unwrap_or("auto") {
            "true" => true,
            "false" => false,
            _ => self.autolimits && range.is_some(),
        };
        let name = j
            .attr("name")
            .map_or_else(|| format!("{body}_joint"), str::to_owned);
        let unit = |x: f64| {
            if kind == "hinge" {
                self.angles.rad(x)
            } else {
                x
            }
        };
        let (ty, limit) = match (limited, range) {
            (true, Some(r)) => (
                if kind == "hinge" {
                    "revolute"
                } else {
                    "prismatic"
                },
                format!(
                    "<limit lower=\"{}\" upper=\"{}\" effort=\"0\" velocity=\"0\"/>",
                    num(unit(r[0])),
                    num(unit(r[1]))
                ),
            ),
            (true, None) => return Err(j.fail("limited=\"true\" needs a range")),
            (false, _) if kind == "slide" => return Err(j.fail("a slide joint needs a range")),
            (false, _) => ("continuous", String::new()),
        };
        let tag = format!(
            "<joint name=\"{}\" type=\"{ty}\"><axis xyz=\"{} {} {}\"/>{limit}",
            esc(&name),
            num(axis.x),
            num(axis.y),
            num(axis.z)
        );
        Ok((tag, pos))
    }

    /// The body's geoms and inertial, written in its link's frame.
    fn body_parts(
        &self,
        el: &El,
        class: &str,
        link_from_body: &Isometry3<f64>,
        out: &mut Out,
    ) -> Result<(), Fail> {
        for g in el.children.iter().filter(|c| c.name == "geom") {
            let a = self.defaults.resolve(g, class)?;
            if let Some((shape, placement)) = self.geom(g, &a)? {
                let o = origin(&(link_from_body * placement));
                let material = get(&a, "rgba").map_or(String::new(), |c| {
                    format!(
                        "<material name=\"\"><color rgba=\"{}\"/></material>",
                        esc(c)
                    )
                });
                let group = get(&a, "group").unwrap_or("0");
                let contact = get(&a, "contype").unwrap_or("1") != "0"
                    || get(&a, "conaffinity").unwrap_or("1") != "0";
                if group != "3" {
                    let _ = write!(
                        out.text,
                        "<visual>{o}<geometry>{shape}</geometry>{material}</visual>"
                    );
                }
                if contact {
                    let _ = write!(
                        out.text,
                        "<collision>{o}<geometry>{shape}</geometry></collision>"
                    );
                }
            }
        }
        if let Some(i) = el.children.iter().find(|c| c.name == "inertial") {
            out.text.push_str(&self.inertial(i, link_from_body)?);
        }
        Ok(())
    }

    /// A geom's URDF shape and its frame in the body; `None` for planes and the shapes URDF
    /// has not.
    fn geom(&self, g: &El, a: &Attrs) -> Result<Option<(String, Isometry3<f64>)>, Fail> {
        let kind = get(a, "type").unwrap_or("sphere");
        let size: Vec<f64> = get(a, "size")
            .unwrap_or("")
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| g.fail("size is not numbers"))?;
        let s = |k: usize| size.get(k).copied().filter(|x| x.is_finite() && *x > 0.0);
        let mut placement = self.frame_of(g, a)?;
        let mut half = s(1);
        if let Some(ft) = get(a, "fromto") {
            let v = numbers(ft, 6, "fromto").map_err(|r| g.fail(r))?;
            let (p0, p1) = (
                Vector3::new(v[0], v[1], v[2]),
                Vector3::new(v[3], v[4], v[5]),
            );
            let d = p1 - p0;
            let rot = UnitQuaternion::rotation_between(&Vector3::z(), &d)
                .unwrap_or_else(UnitQuaternion::identity);
            placement = Isometry3::from_parts(Translation3::from((p0 + p1) / 2.0), rot);
            half = Some(d.norm() / 2.0).filter(|h| *h > 0.0);
        }
        let bad = || g.fail(format!("a {kind} geom needs positive sizes, got {size:?}"));
        let shape = match kind {
            "plane" | "hfield" | "ellipsoid" | "sdf" => return Ok(None),
            "sphere" => format!("<sphere radius=\"{}\"/>", num(s(0).ok_or_else(bad)?)),
            "capsule" | "cylinder" => format!(
                "<{kind} radius=\"{}\" length=\"{}\"/>",
                num(s(0).ok_or_else(bad)?),
                num(2.0 * half.ok_or_else(bad)?)
            ),
            "box" => {
                let (x, y, z) = (
                    s(0).ok_or_else(bad)?,
                    s(1).ok_or_else(bad)?,
                    s(2).ok_or_else(bad)?,
                );
                format!(
                    "<box size=\"{} {} {}\"/>",
                    num(2.0 * x),
                    num(2.0 * y),
                    num(2.0 * z)
                )
            }
            "mesh" => {
                let name = get(a, "mesh").ok_or_else(|| g.fail("a mesh geom needs a mesh"))?;
                let Some((_, file, scale)) = self.meshes.iter().find(|m| m.0 == name) else {
                    return Err(g.fail(format!("no mesh asset {name:?}")));
                };
                let path = if self.meshdir.is_empty() {
                    file.clone()
                } else {
                    format!("{}/{file}", self.meshdir)
                };
                format!(
                    "<mesh filename=\"{}\" scale=\"{}\"/>",
                    esc(&path),
                    esc(scale)
                )
            }
            other => return Err(g.fail(format!("geom type {other:?} is not read"))),
        };
        Ok(Some((shape, placement)))
    }

    /// `<inertial pos quat mass diaginertia|fullinertia>` as URDF's.
    fn inertial(&self, i: &El, link_from_body: &Isometry3<f64>) -> Result<String, Fail> {
        let f = self.frame_of(i, &i.attrs)?;
        let mass = i
            .attr("mass")
            .and_then(|m| m.trim().parse::<f64>().ok())
            .ok_or_else(|| i.fail("needs a mass"))?;
        let m = match (i.attr("diaginertia"), i.attr("fullinertia")) {
            (Some(d), None) => {
                let d = numbers(d, 3, "diaginertia").map_err(|r| i.fail(r))?;
                Matrix3::from_diagonal(&Vector3::new(d[0], d[1], d[2]))
            }
            (None, Some(fi)) => {
                let v = numbers(fi, 6, "fullinertia").map_err(|r| i.fail(r))?;
                Matrix3::new(v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2])
            }
            _ => return Err(i.fail("needs one of diaginertia and fullinertia")),
        };
        let o = origin(&(link_from_body * f));
        Ok(format!(
            "<inertial>{o}<mass value=\"{}\"/><inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>",
            num(mass),
            num(m[(0, 0)]),
            num(m[(0, 1)]),
            num(m[(0, 2)]),
            num(m[(1, 1)]),
            num(m[(1, 2)]),
            num(m[(2, 2)])
        ))
    }

    /// Each named `<site>` of the body as a link fixed to it.
    fn sites(
        &self,
        el: &El,
        class: &str,
        body: &str,
        link_from_body: &Isometry3<f64>,
        out: &mut Out,
    ) -> Result<(), Fail> {
        for s in el.children.iter().filter(|c| c.name == "site") {
            let Some(wanted) = s.attr("name") else {
                continue;
            };
            let a = self.defaults.resolve(s, class)?;
            let f = self.frame_of(s, &a)?;
            let name = out.unique(Some(wanted));
            let _ = writeln!(
                out.text,
                "<joint name=\"{}_site\" type=\"fixed\">{}<parent link=\"{}\"/><child link=\"{}\"/></joint><link name=\"{}\"/>",
                esc(&name),
                origin(&(link_from_body * f)),
                esc(body),
                esc(&name),
                esc(&name)
            );
        }
        Ok(())
    }
}
