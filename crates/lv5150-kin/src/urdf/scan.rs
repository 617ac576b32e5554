//! A bounded pre-scan of the XML text before urdf-rs sees it.
//!
//! urdf-rs builds a full DOM (recursively), re-prints it and parses it again; it has no limits
//! of its own. This scanner walks the text once, without recursion or allocation per element
//! beyond a stack of names, and refuses what could make the parser slow, deep or large:
//! document type declarations (so no entity can expand), nesting deeper than
//! [`MAX_DEPTH`], more than [`MAX_ELEMENTS`] elements. It also gives precise errors for what
//! urdf-rs would report vaguely: unclosed or mismatched tags, a root that is not `<robot>`, a
//! `<link>` or `<joint>` without a name, a joint of an unknown type.

use crate::error::ModelError;
use crate::error::UrdfError;

/// Largest URDF accepted (bytes).
pub const MAX_BYTES: u64 = 16 * 1024 * 1024;
/// Deepest XML nesting accepted (a URDF needs about 6).
pub const MAX_DEPTH: usize = 32;
/// Most XML elements accepted.
pub const MAX_ELEMENTS: u64 = 200_000;

/// The joint types URDF defines.
pub(crate) const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

fn syntax(reason: String) -> ModelError {
    ModelError::from(UrdfError::Syntax { reason })
}

fn find(bytes: &[u8], from: usize, pat: &[u8]) -> Option<usize> {
    bytes
        .get(from..)?
        .windows(pat.len())
        .position(|w| w == pat)
        .map(|p| p + from)
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r')
}

/// Scans `text`; `Ok` when urdf-rs may parse it.
pub(crate) fn prescan(text: &str) -> Result<(), ModelError> {
    if text.len() as u64 > MAX_BYTES {
        return Err(ModelError::from(UrdfError::TooLarge {
            what: "bytes",
            size: text.len() as u64,
            max: MAX_BYTES,
        }));
    }
    let mut scanner = Scanner {
        text,
        b: text.as_bytes(),
        stack: Vec::new(),
        elements: 0,
        seen_root: false,
    };
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let lt = b[i..].iter().position(|&c| c == b'<').map(|p| p + i);
        if scanner.seen_root && scanner.stack.is_empty() {
            // After </robot>: comments and white space only.
            let end = lt.unwrap_or(b.len());
            if let Some(k) = b[i..end].iter().position(|&c| !is_space(c)) {
                return Err(syntax(format!(
                    "text after the closing </robot> at byte {}",
                    i + k
                )));
            }
        }
        let Some(lt) = lt else {
            break;
        };
        i = scanner.markup(lt)?;
    }
    if let Some(open) = scanner.stack.last() {
        return Err(syntax(format!("element <{open}> is never closed")));
    }
    if !scanner.seen_root {
        return Err(syntax("no <robot> element: not XML, or empty".into()));
    }
    Ok(())
}

/// The scanner's state: the open elements, how many were seen, whether `<robot>` was.
struct Scanner<'t> {
    text: &'t str,
    b: &'t [u8],
    stack: Vec<&'t str>,
    elements: u64,
    seen_root: bool,
}

/// The attributes of a start tag that matter here, and how it ends.
struct StartTag<'t> {
    name: Option<&'t str>,
    kind: Option<&'t str>,
    self_closing: bool,
    /// The byte after the tag.
    end: usize,
}

impl<'t> Scanner<'t> {
    /// The markup starting with the `<` at `lt`, checked; the byte after it.
    fn markup(&mut self, lt: usize) -> Result<usize, ModelError> {
        let b = self.b;
        let rest = &b[lt..];
        if rest.starts_with(b"<?") {
            return Ok(find(b, lt, b"?>")
                .ok_or_else(|| syntax(format!("unterminated <? at byte {lt}")))?
                + 2);
        }
        if rest.starts_with(b"<!--") {
            return Ok(find(b, lt + 4, b"-->")
                .ok_or_else(|| syntax(format!("unterminated comment at byte {lt}")))?
                + 3);
        }
        if rest.starts_with(b"<![CDATA[") {
            return Ok(find(b, lt, b"]]>")
                .ok_or_else(|| syntax(format!("unterminated CDATA at byte {lt}")))?
                + 3);
        }
        if rest.starts_with(b"<!") {
            return Err(ModelError::from(UrdfError::Doctype { offset: lt }));
        }
        if rest.starts_with(b"</") {
            return self.closing_tag(lt);
        }
        self.start_tag(lt)
    }

    /// A closing tag: it must close the innermost open element.
    fn closing_tag(&mut self, lt: usize) -> Result<usize, ModelError> {
        let gt = find(self.b, lt, b">")
            .ok_or_else(|| syntax(format!("unterminated closing tag at byte {lt}")))?;
        let name = self.text[lt + 2..gt].trim();
        match self.stack.pop() {
            Some(open) if open == name => Ok(gt + 1),
            Some(open) => Err(syntax(format!(
                "closing tag </{name}> at byte {lt} does not match <{open}>"
            ))),
            None => Err(syntax(format!(
                "closing tag </{name}> at byte {lt} without an open element"
            ))),
        }
    }

    /// A start tag: name, attributes, `>` or `/>`, within the bounds, one `<robot>` at the
    /// top, and links and joints that urdf-rs can name.
    fn start_tag(&mut self, lt: usize) -> Result<usize, ModelError> {
        let b = self.b;
        let mut j = lt + 1;
        while j < b.len() && !is_space(b[j]) && b[j] != b'>' && b[j] != b'/' {
            j += 1;
        }
        let name = &self.text[lt + 1..j];
        if name.is_empty() {
            return Err(syntax(format!(
                "a '<' without an element name at byte {lt}"
            )));
        }
        self.elements += 1;
        if self.elements > MAX_ELEMENTS {
            return Err(ModelError::from(UrdfError::TooLarge {
                what: "elements",
                size: self.elements,
                max: MAX_ELEMENTS,
            }));
        }
        if self.stack.len() + 1 > MAX_DEPTH {
            return Err(ModelError::from(UrdfError::TooDeep {
                depth: self.stack.len() + 1,
                max: MAX_DEPTH,
                offset: lt,
            }));
        }
        if self.stack.is_empty() {
            if self.seen_root {
                return Err(syntax(format!(
                    "a second top-level element <{name}> at byte {lt}"
                )));
            }
            if name != "robot" {
                return Err(syntax(format!(
                    "the top-level element is <{name}>, not <robot>"
                )));
            }
            self.seen_root = true;
        }
        let tag = self.attributes(name, lt, j)?;
        // Direct children of <robot>: links and joints need names, joints a known type.
        if self.stack.len() == 1 && (name == "link" || name == "joint") {
            check_named(name, &tag, lt)?;
        }
        if !tag.self_closing {
            self.stack.push(name);
        }
        Ok(tag.end)
    }

    /// The attributes of the tag `<name` (at `lt`) from byte `j`, to its end.
    fn attributes(&self, name: &str, lt: usize, mut j: usize) -> Result<StartTag<'t>, ModelError> {
        let (b, text) = (self.b, self.text);
        let mut tag = StartTag {
            name: None,
            kind: None,
            self_closing: false,
            end: j,
        };
        loop {
            while j < b.len() && is_space(b[j]) {
                j += 1;
            }
            match b.get(j) {
                None => {
                    return Err(syntax(format!("unterminated tag <{name}> at byte {lt}")));
                }
                Some(b'>') => {
                    tag.end = j + 1;
                    return Ok(tag);
                }
                Some(b'/') => {
                    if b.get(j + 1) != Some(&b'>') {
                        return Err(syntax(format!("stray '/' in <{name}> at byte {j}")));
                    }
                    tag.self_closing = true;
                    tag.end = j + 2;
                    return Ok(tag);
                }
                Some(_) => {}
            }
            let start = j;
            while j < b.len() && !is_space(b[j]) && b[j] != b'=' && b[j] != b'>' && b[j] != b'/' {
                j += 1;
            }
            let key = &text[start..j];
            while j < b.len() && is_space(b[j]) {
                j += 1;
            }
            if key.is_empty() || b.get(j) != Some(&b'=') {
                return Err(syntax(format!(
                    "malformed attribute {key:?} in <{name}> at byte {start}"
                )));
            }
            j += 1;
            while j < b.len() && is_space(b[j]) {
                j += 1;
            }
            let Some(&quote @ (b'"' | b'\'')) = b.get(j) else {
                return Err(syntax(format!(
                    "attribute {key:?} in <{name}> at byte {start} is not quoted"
                )));
            };
            let vstart = j + 1;
            let vend = b[vstart..]
                .iter()
                .position(|&c| c == quote)
                .map(|p| p + vstart)
                .ok_or_else(|| {
                    syntax(format!(
                        "unterminated value of {key:?} in <{name}> at byte {start}"
                    ))
                })?;
            let value = &text[vstart..vend];
            if value.contains('<') {
                return Err(syntax(format!(
                    "'<' in the value of {key:?} in <{name}> at byte {start}"
                )));
            }
            match key {
                "name" => tag.name = Some(value),
                "type" => tag.kind = Some(value),
                _ => {}
            }
            j = vend + 1;
        }
    }
}

/// A `<link>` or `<joint>` of `<robot>` (at `lt`) has a name; a joint a type URDF defines.
fn check_named(element: &str, tag: &StartTag<'_>, lt: usize) -> Result<(), ModelError> {
    let Some(n) = tag.name.filter(|n| !n.trim().is_empty()) else {
        return Err(ModelError::from(UrdfError::MissingAttribute {
            element: element.to_owned(),
            attribute: "name",
            offset: lt,
        }));
    };
    if element == "joint" {
        let Some(t) = tag.kind else {
            return Err(ModelError::from(UrdfError::MissingAttribute {
                element: element.to_owned(),
                attribute: "type",
                offset: lt,
            }));
        };
        if !JOINT_TYPES.contains(&t) {
            return Err(ModelError::from(UrdfError::UnknownJointType {
                joint: n.to_owned(),
                value: t.to_owned(),
            }));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_a_small_urdf_and_refuses_what_it_should() {
        let ok = r#"<?xml version="1.0"?><!-- c --><robot name="r"><link name="a"><visual><geometry><box size="1 1 1"/></geometry></visual></link></robot>"#;
        prescan(ok).unwrap();
        let e = prescan("<robot name='r'><link name='a'></robot>").unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::Urdf {
                    error: UrdfError::Syntax { .. },
                    ..
                }
            ),
            "{e}"
        );
        let e = prescan("<!DOCTYPE r [<!ENTITY a 'b'>]><robot/>").unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::Urdf {
                    error: UrdfError::Doctype { offset: 0, .. },
                    ..
                }
            ),
            "{e}"
        );
        let deep = format!("<robot>{}{}</robot>", "<a>".repeat(40), "</a>".repeat(40));
        assert!(matches!(
            prescan(&deep),
            Err(ModelError::Urdf {
                error: UrdfError::TooDeep { .. },
                ..
            })
        ));
        let e = prescan("<robot name='r'><joint type='revolute'/></robot>").unwrap_err();
        assert!(matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::MissingAttribute {
                    attribute: "name",
                    ..
                },
                ..
            }
        ));
        let e = prescan("<robot name='r'><joint name='j' type='hinge'/></robot>").unwrap_err();
        assert!(matches!(
            e,
            ModelError::Urdf {
                error: UrdfError::UnknownJointType { .. },
                ..
            }
        ));
        assert!(prescan("hello").is_err());
        assert!(prescan("").is_err());
        assert!(prescan("<robot a=>").is_err());
        assert!(prescan("<").is_err());
        assert!(prescan("<robot x='1").is_err());
    }
}
