//! The XML tree xacro works on: elements with their qualified names as written
//! (`xacro:macro`), attributes in order, text, and where each element is in which file;
//! read from text with roxmltree (no DTD, bounded) and written back as URDF text.

use std::fmt::Write as _;
use std::rc::Rc;

use super::Fail;
use crate::urdf::{MAX_DEPTH, MAX_ELEMENTS};

/// Where an element is written: the file as messages name it, and the line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Loc {
    pub file: Rc<str>,
    pub line: u32,
}

/// An element.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Element {
    /// The qualified name as written (`xacro:property`, `link`).
    pub name: String,
    /// The attributes as written (qualified names), in order; namespace declarations are
    /// kept as `xmlns:...` attributes.
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Node>,
    pub loc: Loc,
}

/// A node of the tree (comments and processing instructions are not kept).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Node {
    Element(Element),
    Text(String),
}

impl Element {
    /// The value of the attribute `name`.
    pub(crate) fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// The child elements.
    pub(crate) fn elements(&self) -> impl Iterator<Item = &Element> {
        self.children.iter().filter_map(|n| match n {
            Node::Element(e) => Some(e),
            Node::Text(_) => None,
        })
    }
}

/// Parses `text` (from `file`, as messages name it) into its root element.
pub(crate) fn parse(text: &str, file: &Rc<str>) -> Result<Element, Fail> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: u32::try_from(MAX_ELEMENTS * 4).unwrap_or(u32::MAX),
    };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        Fail {
            construct: "XML".to_owned(),
            reason: e.to_string(),
            loc: Some(Loc {
                file: file.clone(),
                line: pos.row,
            }),
        }
    })?;
    convert(&doc, doc.root_element(), text, file, 0)
}

/// The qualified name of an element or attribute as written at `range` of `text`.
fn qname(text: &str, range: std::ops::Range<usize>) -> String {
    text.get(range).unwrap_or("").to_owned()
}

fn convert(
    doc: &roxmltree::Document<'_>,
    node: roxmltree::Node<'_, '_>,
    text: &str,
    file: &Rc<str>,
    depth: usize,
) -> Result<Element, Fail> {
    let start = node.range().start;
    let loc = Loc {
        file: file.clone(),
        line: doc.text_pos_at(start).row,
    };
    if depth > MAX_DEPTH {
        return Err(Fail::at(
            "XML",
            format!("elements nest deeper than {MAX_DEPTH}"),
            loc,
        ));
    }
    // The name as written: after '<', up to a space, '/' or '>'.
    let name_end = text[start..]
        .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .map_or(text.len(), |k| start + k);
    let name = qname(text, start + 1..name_end);
    let parent_ns: Vec<_> = node
        .parent_element()
        .map(|p| p.namespaces().map(|n| (n.name(), n.uri())).collect())
        .unwrap_or_default();
    let mut attrs = Vec::new();
    for ns in node.namespaces() {
        if !parent_ns.contains(&(ns.name(), ns.uri())) && ns.name() != Some("xml") {
            let key = ns
                .name()
                .map_or("xmlns".to_owned(), |p| format!("xmlns:{p}"));
            attrs.push((key, ns.uri().to_owned()));
        }
    }
    for a in node.attributes() {
        attrs.push((qname(text, a.range_qname()), a.value().to_owned()));
    }
    let mut children = Vec::new();
    for c in node.children() {
        if c.is_element() {
            children.push(Node::Element(convert(doc, c, text, file, depth + 1)?));
        } else if c.is_text() {
            children.push(Node::Text(c.text().unwrap_or("").to_owned()));
        }
    }
    Ok(Element {
        name,
        attrs,
        children,
        loc,
    })
}

fn escape(out: &mut String, s: &str, attribute: bool) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' if attribute => out.push_str("&quot;"),
            '\n' if attribute => out.push_str("&#10;"),
            '\t' if attribute => out.push_str("&#9;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
}

/// Writes `e` as XML text, stopping (with `Err`) once past `max` bytes.
pub(crate) fn write(out: &mut String, e: &Element, max: usize) -> Result<(), usize> {
    if out.len() > max {
        return Err(out.len());
    }
    out.push('<');
    out.push_str(&e.name);
    for (k, v) in &e.attrs {
        let _ = write!(out, " {k}=\"");
        escape(out, v, true);
        out.push('"');
    }
    if e.children.is_empty() {
        out.push_str("/>");
        return Ok(());
    }
    out.push('>');
    for c in &e.children {
        match c {
            Node::Element(child) => write(out, child, max)?,
            Node::Text(t) => escape(out, t, false),
        }
    }
    let _ = write!(out, "</{}>", e.name);
    Ok(())
}
