//! Reading the `.npz` that `lv5150 reach` ([`super::reach`]'s writer) and Python's
//! `ReachabilityMap.save_npz` write: `fractions` (float32 or float64, nx × ny × nz, C order),
//! `origin` (float64, 3, m), `resolution` (float64, m), `pitches` (an integer); stored or
//! deflated (`np.savez_compressed`). Shared by the window and the page.

use std::io::Read as _;
use std::path::Path;

use lv5150_kin::ReachabilityMap;
use nalgebra::Vector3;

use super::AppError;

/// The largest `.npz` read (bytes): a map of 2.5·10⁸ float32 voxels.
pub const MAX_NPZ_BYTES: u64 = 1 << 30;

/// One `.npy` array: its type (`descr`), shape and little-endian data.
struct Npy {
    descr: String,
    shape: Vec<usize>,
    data: Vec<u8>,
}

/// The text between the quotes after `'key':` in a `.npy` header, or the raw value up to the
/// next `,` / `)` for the shape.
fn header_value<'h>(header: &'h str, key: &str) -> Option<&'h str> {
    let rest = &header[header.find(&format!("'{key}'"))? + key.len() + 2..];
    let rest = rest.trim_start().strip_prefix(':')?.trim_start();
    if let Some(quoted) = rest.strip_prefix('\'') {
        return quoted.split('\'').next();
    }
    if let Some(tuple) = rest.strip_prefix('(') {
        return tuple.split(')').next();
    }
    rest.split([',', '}']).next().map(str::trim)
}

fn parse_npy(name: &str, bytes: &[u8]) -> Result<Npy, String> {
    let bad = |what: &str| format!("{name}: {what}");
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("not a .npy array"));
    }
    let (header_len, start) = match bytes[6] {
        1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
        2 | 3 if bytes.len() >= 12 => {
            let n = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
            (
                usize::try_from(n).map_err(|_| bad("a header too long"))?,
                12,
            )
        }
        v => return Err(bad(&format!(".npy version {v} is not known"))),
    };
    let header = bytes
        .get(start..start + header_len)
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or_else(|| bad("a header that is cut short or not text"))?;
    if header_value(header, "fortran_order") != Some("False") {
        return Err(bad("Fortran order is not supported (save it in C order)"));
    }
    let descr = header_value(header, "descr")
        .ok_or_else(|| bad("no descr in the header"))?
        .to_owned();
    let shape = header_value(header, "shape")
        .ok_or_else(|| bad("no shape in the header"))?
        .split(',')
        .map(str::trim)
        .filter(|d| !d.is_empty())
        .map(|d| {
            d.parse::<usize>()
                .map_err(|_| bad("a shape that is not whole numbers"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Npy {
        descr,
        shape,
        data: bytes[start + header_len..].to_vec(),
    })
}

/// The array's values as `f64` (`<f4`, `<f8`, `<i4`, `<i8`), checked against its shape.
fn values(name: &str, npy: &Npy) -> Result<Vec<f64>, String> {
    let count: usize = npy.shape.iter().product();
    let width = match npy.descr.as_str() {
        "<f4" | "<i4" => 4,
        "<f8" | "<i8" => 8,
        d => return Err(format!("{name}: type {d} is not float32/64 or int32/64")),
    };
    if count.checked_mul(width) != Some(npy.data.len()) {
        return Err(format!(
            "{name}: {} bytes of data for shape {:?}",
            npy.data.len(),
            npy.shape
        ));
    }
    let chunks = npy.data.chunks_exact(width);
    #[allow(
        clippy::cast_precision_loss,
        reason = "pitch counts are small integers"
    )]
    Ok(match npy.descr.as_str() {
        "<f4" => chunks
            .map(|c| f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]])))
            .collect(),
        "<i4" => chunks
            .map(|c| f64::from(i32::from_le_bytes([c[0], c[1], c[2], c[3]])))
            .collect(),
        "<f8" => chunks
            .map(|c| f64::from_le_bytes(std::array::from_fn(|i| c[i])))
            .collect(),
        _ => chunks
            .map(|c| i64::from_le_bytes(std::array::from_fn(|i| c[i])) as f64)
            .collect(),
    })
}

/// One array of the archive, by name (`fractions` for `fractions.npy`).
fn array(
    archive: &mut zip::ZipArchive<std::io::Cursor<&[u8]>>,
    name: &str,
) -> Result<(Vec<usize>, Vec<f64>), String> {
    let file_name = format!("{name}.npy");
    let mut entry = archive
        .by_name(&file_name)
        .map_err(|_| format!("no `{name}` array in the file"))?;
    if entry.size() > MAX_NPZ_BYTES {
        return Err(format!("{file_name}: larger than {MAX_NPZ_BYTES} bytes"));
    }
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{file_name}: {e}"))?;
    let npy = parse_npy(&file_name, &bytes)?;
    let v = values(&file_name, &npy)?;
    Ok((npy.shape, v))
}

/// The map in an `.npz` file's bytes.
///
/// # Errors
/// A sentence naming what is missing or wrong (not a zip, an array missing, a wrong type
/// or shape, fractions outside 0..1, a resolution that is not positive).
pub fn map_from_npz_bytes(bytes: &[u8]) -> Result<ReachabilityMap, String> {
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not an .npz (zip) file: {e}"))?;
    let (shape, fractions) = array(&mut archive, "fractions")?;
    let (_, origin) = array(&mut archive, "origin")?;
    let (_, resolution) = array(&mut archive, "resolution")?;
    let (_, pitches) = array(&mut archive, "pitches")?;
    let [nx, ny, nz] = shape[..] else {
        return Err(format!("fractions has shape {shape:?}, not nx × ny × nz"));
    };
    let (&[ox, oy, oz], &[resolution], &[pitches]) = (&origin[..], &resolution[..], &pitches[..])
    else {
        return Err("origin must hold 3 values, resolution and pitches one each".into());
    };
    if !(resolution.is_finite() && resolution > 0.0 && [ox, oy, oz].iter().all(|v| v.is_finite())) {
        return Err(format!(
            "resolution {resolution} m or origin {origin:?} is not usable"
        ));
    }
    if !(1.0..=f64::from(u32::MAX)).contains(&pitches) || pitches.fract() != 0.0 {
        return Err(format!("pitches {pitches} is not a whole number from 1"));
    }
    if let Some(bad) = fractions.iter().find(|f| !(0.0..=1.0).contains(*f)) {
        return Err(format!("a fraction {bad} is outside 0..1"));
    }
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "checked above: a whole number from 1 to u32::MAX; fractions within 0..1"
    )]
    Ok(ReachabilityMap {
        fractions: fractions.iter().map(|&f| f as f32).collect(),
        shape: [nx, ny, nz],
        origin: Vector3::new(ox, oy, oz),
        resolution,
        pitches: pitches as usize,
    })
}

/// The map in an `.npz` file (`lv5150 view --reach FILE`, the panel's load button).
///
/// # Errors
/// [`AppError::Io`] when the file cannot be read, [`AppError::ReachMap`] when it is not a
/// map (see [`map_from_npz_bytes`]).
pub fn load_npz(path: &Path) -> Result<ReachabilityMap, AppError> {
    let bytes = std::fs::read(path).map_err(|source| AppError::Io {
        action: "read",
        path: path.to_path_buf(),
        source,
    })?;
    map_from_npz_bytes(&bytes).map_err(|reason| AppError::ReachMap {
        path: path.to_path_buf(),
        reason,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_values_are_found() {
        let h = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 4), }";
        assert_eq!(header_value(h, "descr"), Some("<f4"));
        assert_eq!(header_value(h, "fortran_order"), Some("False"));
        assert_eq!(header_value(h, "shape"), Some("2, 3, 4"));
        assert_eq!(header_value("{'shape': (), }", "shape"), Some(""));
    }

    #[cfg(all(feature = "native", not(target_arch = "wasm32")))]
    #[test]
    fn the_writer_s_file_reads_back_exactly() {
        let map = lv5150_kin::Arm::lab_volt_5150()
            .reachability_map(0.1, 4, false, None)
            .unwrap();
        let bytes = super::super::reach::npz_bytes(&map);
        let back = map_from_npz_bytes(&bytes).unwrap();
        assert_eq!(back, map);
        assert!(map_from_npz_bytes(b"not a zip").is_err());
        // A fraction of 2 is refused, naming it.
        let mut broken = map.clone();
        broken.fractions[0] = 2.0;
        let e = map_from_npz_bytes(&super::super::reach::npz_bytes(&broken)).unwrap_err();
        assert!(e.contains("outside 0..1"), "{e}");
    }
}
