//! The XML under a Collada file, bounded before roxmltree builds its tree: the text decoded
//! (UTF-8, or UTF-16 with a byte-order mark), then one pass over its bytes that refuses a
//! document type declaration (so no entity can expand), nesting deeper than [`MAX_DEPTH`],
//! more than [`MAX_ELEMENTS`] elements, an element with more than [`MAX_ATTRIBUTES`]
//! attributes (roxmltree compares each attribute with the others of its element) and more
//! than [`MAX_NAMESPACES`] namespace declarations. roxmltree itself does not recurse.

use std::borrow::Cow;

use super::super::mesh_error;
use crate::error::ModelError;

/// Deepest XML nesting accepted (a robot's Collada file needs about 10).
pub const MAX_DEPTH: usize = 256;
/// Most XML elements in one Collada file.
pub const MAX_ELEMENTS: usize = 500_000;
/// Most attributes on one element (Collada's have at most about six).
pub const MAX_ATTRIBUTES: usize = 32;
/// Most namespace declarations (`xmlns…=`) in one file.
pub const MAX_NAMESPACES: usize = 64;

/// The text of the file: UTF-8 (a byte-order mark dropped) or UTF-16 with its mark.
pub(super) fn decode<'a>(bytes: &'a [u8], file: &str) -> Result<Cow<'a, str>, ModelError> {
    let utf16 = |big: bool| -> Result<Cow<'a, str>, ModelError> {
        let units = bytes[2..].chunks_exact(2).map(|c| {
            if big {
                u16::from_be_bytes([c[0], c[1]])
            } else {
                u16::from_le_bytes([c[0], c[1]])
            }
        });
        char::decode_utf16(units)
            .collect::<Result<String, _>>()
            .map(Cow::Owned)
            .map_err(|e| mesh_error(file, format!("not a readable Collada file: {e}")))
    };
    match bytes {
        [0xFF, 0xFE, ..] => utf16(false),
        [0xFE, 0xFF, ..] => utf16(true),
        _ => {
            let body = bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]).unwrap_or(bytes);
            std::str::from_utf8(body).map(Cow::Borrowed).map_err(|e| {
                mesh_error(
                    file,
                    format!("not a readable Collada file: not UTF-8 text ({e})"),
                )
            })
        }
    }
}

fn find(b: &[u8], from: usize, pat: &[u8]) -> Option<usize> {
    b.get(from..)?
        .windows(pat.len())
        .position(|w| w == pat)
        .map(|p| p + from)
}

/// What the pass counts.
#[derive(Default)]
struct Counts {
    depth: usize,
    elements: usize,
    namespaces: usize,
}

/// Checks the bounds of the module on `text` in one pass, before any tree is built.
pub(super) fn check_bounds(text: &str, file: &str) -> Result<(), ModelError> {
    let b = text.as_bytes();
    let refuse = |why: String| mesh_error(file, format!("not a readable Collada file: {why}"));
    let mut c = Counts::default();
    let mut i = 0;
    while let Some(lt) = b
        .get(i..)
        .unwrap_or_default()
        .iter()
        .position(|&x| x == b'<')
        .map(|p| p + i)
    {
        let rest = &b[lt..];
        i = if rest.starts_with(b"<!--") {
            find(b, lt + 4, b"-->").map_or(b.len(), |e| e + 3)
        } else if rest.starts_with(b"<![CDATA[") {
            find(b, lt + 9, b"]]>").map_or(b.len(), |e| e + 3)
        } else if rest.starts_with(b"<?") {
            find(b, lt + 2, b"?>").map_or(b.len(), |e| e + 2)
        } else if rest.starts_with(b"<!") {
            return Err(refuse(
                "a document type declaration (not read, so that no entity expands)".into(),
            ));
        } else if rest.starts_with(b"</") {
            c.depth = c.depth.saturating_sub(1);
            b[lt..]
                .iter()
                .position(|&x| x == b'>')
                .map_or(b.len(), |e| lt + e + 1)
        } else {
            start_tag(b, lt, &mut c).map_err(refuse)?
        };
    }
    Ok(())
}

/// Reads the start tag at `lt` (quotes respected), counts it; returns the index after it.
fn start_tag(b: &[u8], lt: usize, c: &mut Counts) -> Result<usize, String> {
    let mut attributes = 0_usize;
    let mut quote = None;
    let mut j = lt + 1;
    while j < b.len() {
        let x = b[j];
        match quote {
            Some(q) if x == q => quote = None,
            None if x == b'"' || x == b'\'' => quote = Some(x),
            None if x == b'=' => {
                attributes += 1;
                if attributes > MAX_ATTRIBUTES {
                    return Err(format!(
                        "an element with more than {MAX_ATTRIBUTES} attributes at byte {lt}"
                    ));
                }
            }
            None if x == b'x' && b[j..].starts_with(b"xmlns") => {
                c.namespaces += 1;
                if c.namespaces > MAX_NAMESPACES {
                    return Err(format!("more than {MAX_NAMESPACES} namespace declarations"));
                }
            }
            None if x == b'>' => break,
            Some(_) | None => {}
        }
        j += 1;
    }
    c.elements += 1;
    if c.elements > MAX_ELEMENTS {
        return Err(format!("more than {MAX_ELEMENTS} elements"));
    }
    if !(j > lt && b.get(j - 1) == Some(&b'/')) {
        c.depth += 1;
        if c.depth > MAX_DEPTH {
            return Err(format!(
                "elements nested more than {MAX_DEPTH} deep (at byte {lt})"
            ));
        }
    }
    Ok((j + 1).min(b.len()))
}

/// The tree of `text`, within the bounds (checked first). Every text or comment node is
/// counted by roxmltree too: at most about three nodes per element.
pub(super) fn parse<'t>(text: &'t str, file: &str) -> Result<roxmltree::Document<'t>, ModelError> {
    check_bounds(text, file)?;
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: u32::try_from(4 * MAX_ELEMENTS).unwrap_or(u32::MAX),
    };
    roxmltree::Document::parse_with_options(text, options)
        .map_err(|e| mesh_error(file, format!("not a readable Collada file: {e}")))
}
