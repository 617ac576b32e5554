//! The document's elements by id, its number lists and the accessors of `<source>`s: every
//! count, stride and offset checked against the data it describes, no allocation by a count
//! the file claims (lists grow by what their text holds).

use std::collections::HashMap;
use std::rc::Rc;
use std::str::FromStr;

use roxmltree::{Node, NodeId};

/// A Collada document: its elements by id and the float arrays read so far.
pub(super) struct Doc<'a, 'input> {
    /// The root `<COLLADA>` element.
    pub root: Node<'a, 'input>,
    ids: HashMap<&'a str, Node<'a, 'input>>,
    floats: HashMap<NodeId, Rc<[f32]>>,
}

/// Positions or normals read through an `<accessor>`: `count` triples of `data` from
/// `offset`, `stride` apart (checked to lie inside `data`).
#[derive(Clone)]
pub(super) struct Accessor {
    data: Rc<[f32]>,
    pub count: usize,
    stride: usize,
    offset: usize,
}

impl Accessor {
    /// The `i`-th triple, `None` when `i` is not below `count`.
    pub fn get(&self, i: usize) -> Option<[f32; 3]> {
        if i >= self.count {
            return None;
        }
        let at = self.offset + i * self.stride;
        Some([self.data[at], self.data[at + 1], self.data[at + 2]])
    }
}

/// The first child element named `name`.
pub(super) fn child<'a, 'input>(node: Node<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

/// The child elements named `name`.
pub(super) fn children<'a, 'input: 'a>(
    node: Node<'a, 'input>,
    name: &'a str,
) -> impl Iterator<Item = Node<'a, 'input>> + 'a {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// The whitespace-separated numbers of `text` (a decimal comma read as a point, as some
/// exporters write them); `what` names the list in the error.
pub(super) fn numbers<T: FromStr>(text: &str, what: &str) -> Result<Vec<T>, String> {
    let mut out = Vec::new();
    for token in text.split_ascii_whitespace() {
        let value = token
            .parse()
            .or_else(|_| token.replace(',', ".").parse())
            .map_err(|_| {
                let shown: String = token.chars().take(24).collect();
                format!("{shown:?} in {what} is not a number")
            })?;
        out.push(value);
    }
    Ok(out)
}

/// The text of `node` (empty when it has none).
pub(super) fn text<'a>(node: Node<'a, '_>) -> &'a str {
    node.text().unwrap_or("")
}

/// An unsigned attribute (`default` when absent).
pub(super) fn attr_usize(node: Node<'_, '_>, name: &str, default: usize) -> Result<usize, String> {
    match node.attribute(name) {
        None => Ok(default),
        Some(v) => v.trim().parse().map_err(|_| {
            format!(
                "{name}={v:?} on <{}> is not a count",
                node.tag_name().name()
            )
        }),
    }
}

impl<'a, 'input> Doc<'a, 'input> {
    /// Indexes the elements of `xml` by id (the first of a repeated id wins).
    pub fn new(xml: &'a roxmltree::Document<'input>) -> Result<Self, String> {
        let root = xml.root_element();
        if root.tag_name().name() != "COLLADA" {
            return Err(format!(
                "the root element is <{}>, not <COLLADA>",
                root.tag_name().name()
            ));
        }
        let mut ids = HashMap::new();
        for node in xml.descendants().filter(Node::is_element) {
            if let Some(id) = node.attribute("id") {
                ids.entry(id).or_insert(node);
            }
        }
        Ok(Doc {
            root,
            ids,
            floats: HashMap::new(),
        })
    }

    /// The element a `#id` URL names, if any.
    pub fn by_url(&self, url: &str) -> Option<Node<'a, 'input>> {
        self.ids.get(url.trim().strip_prefix('#')?).copied()
    }

    /// The values of a `<float_array>` (read once).
    fn floats(&mut self, array: Node<'a, 'input>) -> Result<Rc<[f32]>, String> {
        if let Some(data) = self.floats.get(&array.id()) {
            return Ok(Rc::clone(data));
        }
        let what = format!("<float_array id={:?}>", array.attribute("id").unwrap_or(""));
        let data: Rc<[f32]> = numbers::<f32>(text(array), &what)?.into();
        self.floats.insert(array.id(), Rc::clone(&data));
        Ok(data)
    }

    /// The triples a `<source>` holds through its accessor, checked against its array.
    pub fn accessor(&mut self, source: Node<'a, 'input>) -> Result<Accessor, String> {
        let id = source.attribute("id").unwrap_or("");
        let acc = child(source, "technique_common")
            .and_then(|t| child(t, "accessor"))
            .ok_or_else(|| format!("<source id={id:?}> has no accessor"))?;
        let array = acc
            .attribute("source")
            .and_then(|url| self.by_url(url))
            .filter(|a| a.tag_name().name() == "float_array")
            .ok_or_else(|| format!("the accessor of <source id={id:?}> names no float array"))?;
        let data = self.floats(array)?;
        let count = attr_usize(acc, "count", 0)?;
        let stride = attr_usize(acc, "stride", 1)?;
        let offset = attr_usize(acc, "offset", 0)?;
        let end = count.checked_sub(1).map_or(Some(0), |last| {
            last.checked_mul(stride)?
                .checked_add(offset)?
                .checked_add(3)
        });
        match end {
            Some(end) if stride >= 3 && end <= data.len() => Ok(Accessor {
                data,
                count,
                stride,
                offset,
            }),
            _ => Err(format!(
                "<source id={id:?}>: {count} triples of stride {stride} from offset {offset} \
                 do not fit its {} values (a stride below 3, or absurd or truncated)",
                data.len()
            )),
        }
    }
}
