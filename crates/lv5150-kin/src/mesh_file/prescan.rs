//! What is checked of an STL file's bytes before mesh-loader sees them: the triangle count
//! it declares.

use super::mesh_error;
use crate::error::ModelError;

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
