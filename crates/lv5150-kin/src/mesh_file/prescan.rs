//! What is checked of a mesh file's bytes before a parser sees them: the triangle count an
//! STL declares, the counts a Collada file declares, and its unit.

use super::mesh_error;
use crate::error::ModelError;

/// The Collada text with its `<unit meter="…">` set to 1, and that unit (1 when none):
/// the caller scales the loaded vertices by it.
pub(super) fn collada_in_file_units<'a>(
    bytes: &'a [u8],
    file: &str,
) -> Result<(std::borrow::Cow<'a, [u8]>, f32), ModelError> {
    const KEY: &[u8] = b"meter=\"";
    let Some(unit_at) = bytes.windows(5).position(|w| w == b"<unit") else {
        return Ok((std::borrow::Cow::Borrowed(bytes), 1.0));
    };
    let tag_end = bytes[unit_at..]
        .iter()
        .position(|&b| b == b'>')
        .map_or(bytes.len(), |e| unit_at + e);
    let tag = &bytes[unit_at..tag_end];
    let Some(key_at) = tag.windows(KEY.len()).position(|w| w == KEY) else {
        return Ok((std::borrow::Cow::Borrowed(bytes), 1.0));
    };
    let start = unit_at + key_at + KEY.len();
    let len = bytes[start..tag_end]
        .iter()
        .position(|&b| b == b'"')
        .unwrap_or(0);
    let text = std::str::from_utf8(&bytes[start..start + len]).unwrap_or("");
    let unit: f32 = text
        .trim()
        .parse()
        .ok()
        .filter(|u: &f32| u.is_finite() && *u > 0.0)
        .ok_or_else(|| {
            mesh_error(
                file,
                format!("a unit of {text:?} metres is not a positive number"),
            )
        })?;
    let mut out = Vec::with_capacity(bytes.len());
    out.extend_from_slice(&bytes[..start]);
    out.push(b'1');
    out.extend_from_slice(&bytes[start + len..]);
    Ok((std::borrow::Cow::Owned(out), unit))
}

/// A binary STL whose header claims more triangles than its bytes hold is truncated (the
/// parser would read what is there and say nothing).
pub(super) fn check_stl_count(bytes: &[u8], file: &str) -> Result<(), ModelError> {
    let ascii = bytes.starts_with(b"solid")
        && bytes
            .get(..bytes.len().min(512))
            .is_some_and(|head| head.iter().all(u8::is_ascii));
    if ascii {
        return Ok(());
    }
    let Some(count) = bytes.get(80..84) else {
        return Err(mesh_error(
            file,
            format!(
                "not a readable STL: {} bytes, shorter than a binary STL's header",
                bytes.len()
            ),
        ));
    };
    let claimed = u64::from(u32::from_le_bytes([count[0], count[1], count[2], count[3]]));
    let held = (bytes.len() as u64 - 84) / 50;
    if claimed > held {
        return Err(mesh_error(
            file,
            format!(
                "not a readable STL: the header claims {claimed} triangles, the file holds {held} (truncated)"
            ),
        ));
    }
    Ok(())
}

/// Every `count="N"` attribute of a Collada file must fit its bytes: each value takes at
/// least two characters (a digit and a separator), so no count can exceed half the file.
pub(super) fn check_collada_counts(bytes: &[u8], file: &str) -> Result<(), ModelError> {
    const KEY: &[u8] = b"count=\"";
    let limit = bytes.len() / 2;
    let mut rest = bytes;
    while let Some(at) = rest.windows(KEY.len()).position(|w| w == KEY) {
        rest = &rest[at + KEY.len()..];
        let digits = rest.iter().take_while(|b| b.is_ascii_digit()).count();
        let value = std::str::from_utf8(&rest[..digits])
            .ok()
            .and_then(|s| s.parse::<u64>().ok());
        match value {
            Some(v) if v <= limit as u64 => {}
            Some(v) => {
                return Err(mesh_error(
                    file,
                    format!(
                        "a count of {v} values in a file of {} bytes (absurd or truncated)",
                        bytes.len()
                    ),
                ));
            }
            None if digits > 0 => {
                return Err(mesh_error(file, "a count too large to read"));
            }
            None => {}
        }
    }
    Ok(())
}
