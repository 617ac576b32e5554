//! A structure-aware generator of near-valid Collada: geometries with sources (float arrays
//! and the other array kinds), `<vertices>`, primitives of every kind with inputs, index
//! lists, `<vcount>`s and counts that are right, small, huge or not numbers, attributes in
//! any quoting; nested nodes with transforms and instances; a unit, maybe in a comment.

use std::fmt::Write as _;

use arbitrary::Arbitrary;

/// A number written into the file.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum F {
    /// A small integer.
    Small(i8),
    /// Any f32 (NaN and infinities included).
    Raw(f32),
    /// 0, 1, -1, 1e30, 1e-30, "inf", a decimal comma, "x".
    Edge(u8),
}

impl F {
    fn text(self) -> String {
        match self {
            F::Small(v) => v.to_string(),
            F::Raw(v) => v.to_string(),
            F::Edge(k) => ["0", "1", "-1", "1e30", "1e-30", "inf", "0,5", "x"][usize::from(k % 8)]
                .to_owned(),
        }
    }
}

/// A count, offset or stride attribute.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Count {
    /// What the generator thinks is right.
    Right,
    /// A small number.
    Small(u8),
    /// Any u32.
    Huge(u32),
    /// 2^64 and more, or not a number.
    Absurd(bool),
    /// Left out.
    Absent,
}

/// How an attribute is written.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Quote {
    /// `a="v"`
    Double,
    /// `a='v'`
    Single,
    /// `a = "v"`
    Spaced,
}

/// One attribute, written as `q` says; `None` writes nothing.
fn attr(out: &mut String, q: Quote, name: &str, value: Option<String>) {
    let Some(v) = value else { return };
    let _ = match q {
        Quote::Double => write!(out, " {name}=\"{v}\""),
        Quote::Single => write!(out, " {name}='{v}'"),
        Quote::Spaced => write!(out, " {name} = \"{v}\""),
    };
}

fn count(c: Count, right: usize) -> Option<String> {
    match c {
        Count::Right => Some(right.to_string()),
        Count::Small(v) => Some(v.to_string()),
        Count::Huge(v) => Some(v.to_string()),
        Count::Absurd(true) => Some("99999999999999999999999".into()),
        Count::Absurd(false) => Some("-3".into()),
        Count::Absent => None,
    }
}

/// What an input or accessor refers to.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Ref {
    /// The geometry's `<vertices>`.
    Vertices,
    /// A source of the geometry (by number).
    Source(u8),
    /// An array of the geometry (by number).
    Array(u8),
    /// Another geometry.
    Geometry(u8),
    /// Nothing in the file, or not a `#` URL.
    Missing(bool),
}

/// The element holding a source's values.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum ArrayKind {
    /// `<float_array>`
    Float,
    /// `<Name_array>`
    Name,
    /// `<int_array>`
    Int,
    /// `<IDREF_array>`
    Idref,
}

/// A `<source>`.
#[derive(Arbitrary, Debug)]
pub struct Source {
    kind: ArrayKind,
    values: Vec<F>,
    array_count: Count,
    acc_count: Count,
    stride: Count,
    offset: Count,
    target: Option<Ref>,
    q: Quote,
}

/// One `<input>`.
#[derive(Arbitrary, Debug)]
pub struct Input {
    semantic: u8,
    target: Ref,
    offset: Count,
    q: Quote,
}

/// A primitive.
#[derive(Arbitrary, Debug)]
pub struct Prim {
    kind: u8,
    inputs: Vec<Input>,
    p: Vec<Vec<u8>>,
    vcount: Vec<u8>,
    count: Count,
    material: bool,
    q: Quote,
}

/// A `<geometry>`.
#[derive(Arbitrary, Debug)]
pub struct Geometry {
    sources: Vec<Source>,
    position: Ref,
    normal: Option<Ref>,
    prims: Vec<Prim>,
}

/// A node transform (numbers maybe too few or too many).
#[derive(Arbitrary, Debug)]
pub enum Transform {
    /// `<matrix>`, 16 numbers wanted.
    Matrix(Vec<F>),
    /// `<translate>`, 3.
    Translate([F; 3]),
    /// `<rotate>`, 4.
    Rotate([F; 4]),
    /// `<scale>`, 3.
    Scale([F; 3]),
    /// `<lookat>` or `<skew>`.
    Other(bool),
}

/// A node: its transforms, the geometries it draws, how many levels it opens.
#[derive(Arbitrary, Debug)]
pub struct Node {
    transforms: Vec<Transform>,
    instances: Vec<Ref>,
    /// Nodes opened inside it (so, with `close`, deep trees).
    open: u8,
    close: u8,
}

/// A whole file.
#[derive(Arbitrary, Debug)]
pub struct Dae {
    unit: Option<(F, Quote, bool)>,
    geometries: Vec<Geometry>,
    nodes: Vec<Node>,
    /// A chain of this many nested nodes around everything (×16).
    deep: u8,
    scene_named: bool,
    bom: bool,
}

fn url(r: Ref, g: usize, ng: usize) -> String {
    match r {
        Ref::Vertices => format!("#g{g}-v"),
        Ref::Source(s) => format!("#g{g}-s{}", s % 4),
        Ref::Array(s) => format!("#g{g}-a{}", s % 4),
        Ref::Geometry(k) => format!("#g{}", usize::from(k) % ng.max(1)),
        Ref::Missing(true) => "#nothing".into(),
        Ref::Missing(false) => "g0".into(),
    }
}

impl Source {
    fn write(&self, out: &mut String, g: usize, i: usize, ng: usize) {
        let tag = match self.kind {
            ArrayKind::Float => "float_array",
            ArrayKind::Name => "Name_array",
            ArrayKind::Int => "int_array",
            ArrayKind::Idref => "IDREF_array",
        };
        let _ = write!(out, "<source id=\"g{g}-s{i}\"><{tag} id=\"g{g}-a{i}\"");
        attr(out, self.q, "count", count(self.array_count, self.values.len()));
        out.push('>');
        for v in &self.values {
            let _ = write!(out, "{} ", v.text());
        }
        let _ = write!(out, "</{tag}><technique_common><accessor");
        let target = self.target.map_or(format!("#g{g}-a{i}"), |r| url(r, g, ng));
        attr(out, self.q, "source", Some(target));
        attr(out, self.q, "count", count(self.acc_count, self.values.len() / 3));
        attr(out, self.q, "stride", count(self.stride, 3));
        attr(out, self.q, "offset", count(self.offset, 0));
        out.push_str("><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>");
        out.push_str("<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>");
    }
}

impl Prim {
    fn write(&self, out: &mut String, g: usize, ng: usize) {
        let tag = [
            "triangles",
            "polylist",
            "polygons",
            "tristrips",
            "trifans",
            "lines",
        ][usize::from(self.kind % 6)];
        let _ = write!(out, "<{tag}");
        let indices: usize = self.p.iter().map(Vec::len).sum();
        attr(out, self.q, "count", count(self.count, indices / 3));
        if self.material {
            out.push_str(" material=\"mat\"");
        }
        out.push('>');
        for input in &self.inputs {
            let semantic = ["VERTEX", "NORMAL", "TEXCOORD", "COLOR", "POSITION"]
                [usize::from(input.semantic % 5)];
            let _ = write!(out, "<input semantic=\"{semantic}\"");
            attr(out, input.q, "source", Some(url(input.target, g, ng)));
            attr(out, input.q, "offset", count(input.offset, 0));
            out.push_str("/>");
        }
        if tag == "polylist" {
            out.push_str("<vcount>");
            for v in &self.vcount {
                let _ = write!(out, "{v} ");
            }
            out.push_str("</vcount>");
        }
        for p in &self.p {
            out.push_str("<p>");
            for v in p {
                let _ = write!(out, "{v} ");
            }
            out.push_str("</p>");
        }
        let _ = write!(out, "</{tag}>");
    }
}

fn transform(out: &mut String, t: &Transform) {
    let (tag, values): (&str, Vec<F>) = match t {
        Transform::Matrix(v) => ("matrix", v.clone()),
        Transform::Translate(v) => ("translate", v.to_vec()),
        Transform::Rotate(v) => ("rotate", v.to_vec()),
        Transform::Scale(v) => ("scale", v.to_vec()),
        Transform::Other(true) => ("lookat", vec![F::Small(1); 9]),
        Transform::Other(false) => ("skew", vec![F::Small(1); 7]),
    };
    let _ = write!(out, "<{tag}>");
    for v in values {
        let _ = write!(out, "{} ", v.text());
    }
    let _ = write!(out, "</{tag}>");
}

impl Dae {
    /// The file's bytes (UTF-8, with a byte-order mark if asked).
    #[must_use]
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = String::new();
        out.push_str("<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\"><asset>");
        if let Some((u, q, in_comment)) = self.unit {
            out.push_str(if in_comment { "<!-- <unit" } else { "<unit" });
            attr(&mut out, q, "meter", Some(u.text()));
            out.push_str(if in_comment { "/> -->" } else { "/>" });
        }
        out.push_str("</asset><library_effects><effect id=\"fx\"><profile_COMMON><technique sid=\"t\"><phong><diffuse><color>0.5 0.2 0.1 1</color></diffuse></phong></technique></profile_COMMON></effect></library_effects>");
        out.push_str("<library_materials><material id=\"m\"><instance_effect url=\"#fx\"/></material></library_materials><library_geometries>");
        let ng = self.geometries.len();
        for (g, geometry) in self.geometries.iter().take(4).enumerate() {
            let _ = write!(out, "<geometry id=\"g{g}\"><mesh>");
            for (i, s) in geometry.sources.iter().take(4).enumerate() {
                s.write(&mut out, g, i, ng);
            }
            let _ = write!(
                out,
                "<vertices id=\"g{g}-v\"><input semantic=\"POSITION\" source=\"{}\"/>",
                url(geometry.position, g, ng)
            );
            if let Some(n) = geometry.normal {
                let _ = write!(out, "<input semantic=\"NORMAL\" source=\"{}\"/>", url(n, g, ng));
            }
            out.push_str("</vertices>");
            for prim in geometry.prims.iter().take(4) {
                prim.write(&mut out, g, ng);
            }
            out.push_str("</mesh></geometry>");
        }
        out.push_str("</library_geometries><library_visual_scenes><visual_scene id=\"vs\">");
        let deep = usize::from(self.deep) * 16;
        out.push_str(&"<node>".repeat(deep));
        let mut open = 0_usize;
        for node in self.nodes.iter().take(64) {
            out.push_str("<node>");
            for t in node.transforms.iter().take(8) {
                transform(&mut out, t);
            }
            for r in node.instances.iter().take(4) {
                let _ = write!(out, "<instance_geometry url=\"{}\"><bind_material><technique_common><instance_material symbol=\"mat\" target=\"#m\"/></technique_common></bind_material></instance_geometry>", url(*r, 0, ng));
            }
            let opened = usize::from(node.open % 8);
            out.push_str(&"<node>".repeat(opened));
            open += opened + 1;
            let closed = (usize::from(node.close % 8) + 1).min(open);
            out.push_str(&"</node>".repeat(closed));
            open -= closed;
        }
        out.push_str(&"</node>".repeat(open + deep));
        out.push_str("</visual_scene></library_visual_scenes>");
        if self.scene_named {
            out.push_str("<scene><instance_visual_scene url=\"#vs\"/></scene>");
        }
        out.push_str("</COLLADA>");
        let mut bytes = if self.bom { vec![0xEF, 0xBB, 0xBF] } else { Vec::new() };
        bytes.extend_from_slice(out.as_bytes());
        bytes
    }
}
