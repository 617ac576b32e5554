//! What is checked of an STL file's bytes before mesh-loader sees them: the triangle count
//! it declares.

use super::mesh_error;
use crate::error::ModelError;

/// The bytes of an STL for mesh-loader, checked: a binary STL whose header claims more
/// triangles than its bytes hold is truncated (the parser would read what is there and say
/// nothing). A file is binary when its size is exactly what its header's count makes (some
/// binary headers begin with `solid`); else it is ASCII when it begins with `solid` after
/// white space, its UTF-8 byte-order mark dropped (the name after `solid` may be any text).
pub(super) fn stl_body<'a>(
    bytes: &'a [u8],
    file: &str,
) -> Result<std::borrow::Cow<'a, [u8]>, ModelError> {
    let count = bytes
        .get(80..84)
        .map(|c| u64::from(u32::from_le_bytes([c[0], c[1], c[2], c[3]])));
    let exact_binary = count.is_some_and(|n| bytes.len() as u64 == 84 + 50 * n);
    let text = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let start = text
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(text.len());
    if !exact_binary && text[start..].starts_with(b"solid") {
        // mesh-loader reads only an ASCII name: a name in other UTF-8 is dropped (unused).
        let line_end = text[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(text.len(), |e| start + e);
        if text[start..line_end].is_ascii() {
            return Ok(std::borrow::Cow::Borrowed(text));
        }
        let mut owned = b"solid mesh".to_vec();
        owned.extend_from_slice(&text[line_end..]);
        return Ok(std::borrow::Cow::Owned(owned));
    }
    let Some(claimed) = count else {
        return Err(mesh_error(
            file,
            format!(
                "not a readable STL: {} bytes, shorter than a binary STL's header",
                bytes.len()
            ),
        ));
    };
    let held = (bytes.len() as u64 - 84) / 50;
    if claimed > held {
        return Err(mesh_error(
            file,
            format!(
                "not a readable STL: the header claims {claimed} triangles, the file holds {held} (truncated)"
            ),
        ));
    }
    Ok(std::borrow::Cow::Borrowed(bytes))
}
