//! A `<geometry>`'s triangles in its own frame, one vertex per corner (as mesh-loader gave
//! them): `<triangles>`, `<polylist>` and `<polygons>` (fans), `<tristrips>`, `<trifans>`;
//! lines are not surfaces and are skipped. Every index is checked against its source, and
//! the triangles are counted against the budget before any vertex is stored.

use roxmltree::Node;

use super::sources::{Accessor, Doc, attr_usize, child, children, numbers, text};

/// Largest input `offset` read (a primitive interleaves a handful of inputs).
const MAX_INPUT_OFFSET: usize = 63;

/// A geometry's triangles: three vertices each, normals for every vertex or none, and the
/// material symbol of each primitive in order.
#[derive(Default)]
pub(super) struct Built<'a> {
    pub positions: Vec<[f32; 3]>,
    pub normals: Option<Vec<[f32; 3]>>,
    pub materials: Vec<&'a str>,
}

impl Built<'_> {
    pub fn triangle_count(&self) -> usize {
        self.positions.len() / 3
    }
}

/// How a primitive's polygons become triangles.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Triangles,
    Fans,
    Strips,
}

/// One primitive read: its index tuples and how they group into polygons.
struct Primitive<'a> {
    kind: Kind,
    stride: usize,
    p: Vec<u32>,
    /// (first vertex, number of vertices) of each `<p>` of a primitive that has several
    /// (`<polygons>`, strips, fans).
    groups: Vec<(usize, usize)>,
    /// A `<polylist>`'s vertex counts (read again when emitting, never stored).
    vcount: Option<&'a str>,
    triangles: usize,
}

fn kind_of(name: &str) -> Option<Kind> {
    match name {
        "triangles" => Some(Kind::Triangles),
        "polylist" | "polygons" | "trifans" => Some(Kind::Fans),
        "tristrips" => Some(Kind::Strips),
        _ => None,
    }
}

/// Builds `geometry` with at most `budget` triangles.
pub(super) fn build<'a>(
    doc: &mut Doc<'a, '_>,
    geometry: Node<'a, '_>,
    budget: usize,
) -> Result<Built<'a>, String> {
    let mut built = Built {
        normals: Some(Vec::new()),
        ..Built::default()
    };
    let Some(mesh) = child(geometry, "mesh") else {
        return Ok(Built::default());
    };
    for prim in mesh.children().filter(Node::is_element) {
        let Some(kind) = kind_of(prim.tag_name().name()) else {
            continue;
        };
        let what = format!(
            "<{}> of <geometry id={:?}>",
            prim.tag_name().name(),
            geometry.attribute("id").unwrap_or("")
        );
        built
            .materials
            .push(prim.attribute("material").unwrap_or(""));
        let Some(inputs) = Inputs::read(doc, prim).map_err(|e| format!("{what}: {e}"))? else {
            continue;
        };
        let read = read_primitive(prim, kind, inputs.stride).map_err(|e| format!("{what}: {e}"))?;
        if read.triangles > budget.saturating_sub(built.triangle_count()) {
            return Err(format!(
                "more than the {} triangles accepted",
                super::super::MAX_MESH_TRIANGLES
            ));
        }
        emit(&read, &inputs, &mut built).map_err(|e| format!("{what}: {e}"))?;
    }
    if built
        .normals
        .as_ref()
        .is_some_and(|n| n.len() != built.positions.len())
    {
        built.normals = None;
    }
    Ok(built)
}

/// A primitive's inputs: where positions and normals are, at which offsets.
struct Inputs {
    stride: usize,
    positions: Accessor,
    position_offset: usize,
    normals: Option<(Accessor, usize)>,
}

impl Inputs {
    /// `None` for a primitive without a VERTEX input (nothing to draw).
    fn read<'a>(doc: &mut Doc<'a, '_>, prim: Node<'a, '_>) -> Result<Option<Inputs>, String> {
        let mut stride = 0;
        let mut vertex = None;
        let mut normal = None;
        for input in children(prim, "input") {
            let offset = attr_usize(input, "offset", 0)?;
            if offset > MAX_INPUT_OFFSET {
                return Err(format!(
                    "an input offset of {offset} (at most {MAX_INPUT_OFFSET} read)"
                ));
            }
            stride = stride.max(offset + 1);
            let target = || {
                let url = input.attribute("source").unwrap_or("");
                doc.by_url(url)
                    .ok_or_else(|| format!("an input names {url:?}, which is not in the file"))
            };
            match input.attribute("semantic") {
                Some("VERTEX") if vertex.is_none() => vertex = Some((target()?, offset)),
                Some("NORMAL") if normal.is_none() => normal = Some((target()?, offset)),
                _ => {}
            }
        }
        let Some((vertices, position_offset)) = vertex else {
            return Ok(None);
        };
        let (positions, mut normals) = match vertices.tag_name().name() {
            // The VERTEX input should name <vertices>; a <source> named directly is read
            // as the positions.
            "source" => (doc.accessor(vertices)?, None),
            "vertices" => vertex_inputs(doc, vertices, position_offset)?,
            other => return Err(format!("the VERTEX input names a <{other}>")),
        };
        if let Some((source, offset)) = normal {
            if source.tag_name().name() != "source" {
                return Err("the NORMAL input does not name a <source>".into());
            }
            normals = Some((doc.accessor(source)?, offset));
        }
        Ok(Some(Inputs {
            stride,
            positions,
            position_offset,
            normals,
        }))
    }
}

/// The POSITION (and NORMAL) sources of a `<vertices>`.
fn vertex_inputs<'a>(
    doc: &mut Doc<'a, '_>,
    vertices: Node<'a, '_>,
    offset: usize,
) -> Result<(Accessor, Option<(Accessor, usize)>), String> {
    let mut positions = None;
    let mut normals = None;
    for input in children(vertices, "input") {
        let source = input
            .attribute("source")
            .and_then(|url| doc.by_url(url))
            .filter(|s| s.tag_name().name() == "source");
        match (input.attribute("semantic"), source) {
            (Some("POSITION"), Some(s)) if positions.is_none() => {
                positions = Some(doc.accessor(s)?);
            }
            (Some("NORMAL"), Some(s)) if normals.is_none() => {
                normals = Some((doc.accessor(s)?, offset));
            }
            (Some("POSITION" | "NORMAL"), None) => {
                return Err("a <vertices> input names no <source> of the file".into());
            }
            _ => {}
        }
    }
    let positions = positions.ok_or("the <vertices> has no POSITION input")?;
    Ok((positions, normals))
}

/// Reads the index lists of `prim` and counts its triangles (checked against the indices).
fn read_primitive<'a>(
    prim: Node<'a, '_>,
    kind: Kind,
    stride: usize,
) -> Result<Primitive<'a>, String> {
    let name = prim.tag_name().name();
    let mut read = Primitive {
        kind,
        stride,
        p: Vec::new(),
        groups: Vec::new(),
        vcount: None,
        triangles: 0,
    };
    if matches!(name, "triangles" | "polylist") {
        read.p = numbers(child(prim, "p").map_or("", text), "<p>")?;
    } else {
        // A polygon with holes (<ph>): its outline only.
        for list in prim.children().filter(Node::is_element) {
            let list = match list.tag_name().name() {
                "p" => list,
                "ph" => match child(list, "p") {
                    Some(p) => p,
                    None => continue,
                },
                _ => continue,
            };
            let start = read.p.len() / stride;
            read.p.extend(numbers::<u32>(text(list), "<p>")?);
            if !read.p.len().is_multiple_of(stride) {
                return Err(format!(
                    "a <p> that is not a whole number of {stride}-index vertices"
                ));
            }
            read.groups.push((start, read.p.len() / stride - start));
        }
    }
    let held = read.p.len() / stride;
    read.triangles = match name {
        "triangles" => {
            let count = attr_usize(prim, "count", held / 3)?;
            if count > held / 3 {
                return Err(format!(
                    "count=\"{count}\" triangles, its <p> holds {} (absurd or truncated)",
                    held / 3
                ));
            }
            count
        }
        "polylist" => {
            let vcount = child(prim, "vcount").map_or("", text);
            let (mut vertices, mut triangles) = (0_usize, 0_usize);
            for n in vcounts(vcount) {
                let n = n?;
                vertices = vertices.saturating_add(n);
                triangles += n.saturating_sub(2).min(held);
                if vertices > held {
                    return Err(format!(
                        "<vcount> sums to more than the {held} vertices of its <p> (absurd or truncated)"
                    ));
                }
            }
            read.vcount = Some(vcount);
            triangles
        }
        _ => read.groups.iter().map(|&(_, n)| n.saturating_sub(2)).sum(),
    };
    Ok(read)
}

/// The numbers of a `<vcount>`, one at a time.
fn vcounts(text: &str) -> impl Iterator<Item = Result<usize, String>> + '_ {
    text.split_ascii_whitespace().map(|t| {
        t.parse().map_err(|_| {
            format!(
                "{:?} in <vcount> is not a count",
                t.chars().take(24).collect::<String>()
            )
        })
    })
}

/// Appends the triangles of `read` to `built` (positions and normals by corner).
fn emit(read: &Primitive<'_>, inputs: &Inputs, built: &mut Built<'_>) -> Result<(), String> {
    let mut corner = |v: usize| -> Result<(), String> {
        let fetch = |acc: &Accessor, offset: usize, what: &str| {
            let i = read.p[v * read.stride + offset] as usize;
            acc.get(i)
                .ok_or_else(|| format!("a {what} index {i} of {}", acc.count))
        };
        built
            .positions
            .push(fetch(&inputs.positions, inputs.position_offset, "vertex")?);
        match (&inputs.normals, &mut built.normals) {
            (Some((acc, offset)), Some(normals)) => normals.push(fetch(acc, *offset, "normal")?),
            (None, normals) => *normals = None,
            (Some(_), None) => {}
        }
        Ok(())
    };
    let mut polygon = |s: usize, n: usize, strip: bool| -> Result<(), String> {
        for k in 0..n.saturating_sub(2) {
            let (a, b) = if strip && k % 2 == 1 {
                (s + k + 1, s + k)
            } else if strip {
                (s + k, s + k + 1)
            } else {
                (s, s + k + 1)
            };
            corner(a)?;
            corner(b)?;
            corner(s + k + 2)?;
        }
        Ok(())
    };
    match (read.kind, read.vcount) {
        (Kind::Triangles, _) => {
            for t in 0..read.triangles {
                polygon(3 * t, 3, false)?;
            }
        }
        (_, Some(vcount)) => {
            let mut s = 0;
            for n in vcounts(vcount) {
                let n = n?;
                polygon(s, n, false)?;
                s += n;
            }
        }
        (kind, None) => {
            for &(s, n) in &read.groups {
                polygon(s, n, kind == Kind::Strips)?;
            }
        }
    }
    Ok(())
}
