//! Reading the `.npz` that `lv5150 reach` ([`super::write`]) and Python's
//! `ReachabilityMap.save_npz` write: `fractions` (float32 or float64, nx × ny × nz, C order),
//! `origin` (float64, 3, m), `resolution` (float64, m), `pitches` (an integer) and, since
//! issue 25, `robot` (a unicode string, the arm's name); stored or deflated
//! (`np.savez_compressed`). Shared by the window and the page.
//!
//! Bounded: only a regular file of at most [`MAX_NPZ_BYTES`] is read (no FIFO, no device);
//! each array's header is read first and its shape multiplied with checked products, then
//! exactly the bytes it announces are read (whatever the zip entry claims, so a zip bomb
//! stops there), at most [`MAX_NPZ_BYTES`] for all arrays together, straight into the map's
//! one buffer (no copy of the archive or of the data). The same checks as Python's reader:
//! fractions in 0..=1 (no NaN), a 3-D shape of at least one voxel, a positive finite
//! resolution, a finite origin, whole pitches from 1.

use std::io::{Read, Seek};
use std::path::Path;

use lv5150_kin::ReachabilityMap;
use nalgebra::Vector3;

use crate::app::AppError;

/// The largest `.npz` read (bytes), and the most data its arrays may hold together: a map
/// of 2.5·10⁸ float32 voxels.
pub const MAX_NPZ_BYTES: u64 = 1 << 30;

/// The longest `.npy` header read (numpy writes 64 to a few hundred bytes).
const MAX_HEADER_BYTES: usize = 1 << 16;

/// The longest robot name read (characters).
const MAX_NAME_CHARS: usize = 1024;

/// A map read from a file, with the name of the robot it was computed for (`None` in files
/// written before the name was stored).
#[derive(Debug, Clone, PartialEq)]
pub struct NpzMap {
    /// The map.
    pub map: ReachabilityMap,
    /// The arm's name as `Arm::name` gave it when the map was computed.
    pub robot: Option<String>,
}

impl NpzMap {
    /// The map, if it was computed for `arm_name` (or names no robot).
    ///
    /// # Errors
    /// A sentence naming both robots when the file was computed for another arm.
    pub fn for_arm(self, arm_name: &str) -> Result<ReachabilityMap, String> {
        match &self.robot {
            Some(robot) if robot != arm_name => Err(format!(
                "the map was computed for the robot {robot:?}, not for {arm_name:?}"
            )),
            _ => Ok(self.map),
        }
    }
}

/// One `.npy` header: its type, shape and number of values.
struct Header {
    descr: String,
    shape: Vec<usize>,
    count: usize,
    width: usize,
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

fn read_exact(r: &mut impl Read, buf: &mut [u8], what: &str) -> Result<(), String> {
    r.read_exact(buf)
        .map_err(|e| format!("{what}: cut short or unreadable ({e})"))
}

/// Reads and checks a `.npy` header (the shape's product checked, not wrapped).
fn read_header(r: &mut impl Read, name: &str) -> Result<Header, String> {
    let bad = |what: &str| format!("{name}: {what}");
    let mut magic = [0_u8; 10];
    read_exact(r, &mut magic, name)?;
    if &magic[..6] != b"\x93NUMPY" {
        return Err(bad("not a .npy array"));
    }
    let header_len = match magic[6] {
        1 => usize::from(u16::from_le_bytes([magic[8], magic[9]])),
        2 | 3 => {
            let mut more = [0_u8; 2];
            read_exact(r, &mut more, name)?;
            let n = u32::from_le_bytes([magic[8], magic[9], more[0], more[1]]);
            usize::try_from(n).unwrap_or(usize::MAX)
        }
        v => return Err(bad(&format!(".npy version {v} is not known"))),
    };
    if header_len > MAX_HEADER_BYTES {
        return Err(bad(&format!("a header of {header_len} bytes")));
    }
    let mut header = vec![0_u8; header_len];
    read_exact(r, &mut header, name)?;
    let header = std::str::from_utf8(&header).map_err(|_| bad("a header that is not text"))?;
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
    let width = match descr.as_str() {
        "<f4" | "<i4" => 4,
        "<f8" | "<i8" => 8,
        d => match d.strip_prefix("<U").and_then(|n| n.parse::<usize>().ok()) {
            Some(n) if n <= MAX_NAME_CHARS => 4 * n,
            _ => {
                return Err(bad(&format!(
                    "type {d} is not float32/64, int32/64 or text"
                )));
            }
        },
    };
    let count = shape
        .iter()
        .try_fold(1_usize, |n, &d| n.checked_mul(d))
        .filter(|n| n.checked_mul(width).is_some())
        .ok_or_else(|| bad(&format!("a shape {shape:?} too large to hold")))?;
    Ok(Header {
        descr,
        shape,
        count,
        width,
    })
}

/// The bytes of data `header` announces, if `budget` holds them.
fn within_budget(name: &str, header: &Header, budget: u64) -> Result<u64, String> {
    let bytes = (header.count as u64).saturating_mul(header.width as u64);
    if bytes > budget {
        return Err(format!(
            "{name}: shape {:?} needs {bytes} bytes, more than the {MAX_NPZ_BYTES} read",
            header.shape
        ));
    }
    Ok(bytes)
}

/// Reads the values of `header` from `r`, `each` taking them as `f64` one at a time (in
/// chunks, no buffer of the whole array); `budget` is what may still be read.
fn read_values(
    r: &mut impl Read,
    name: &str,
    header: &Header,
    budget: &mut u64,
    mut each: impl FnMut(f64) -> Result<(), String>,
) -> Result<(), String> {
    *budget -= within_budget(name, header, *budget)?;
    let width = header.width;
    let mut chunk = vec![0_u8; width * 8192];
    let mut left = header.count;
    while left > 0 {
        let n = left.min(8192);
        read_exact(r, &mut chunk[..n * width], name)?;
        for c in chunk[..n * width].chunks_exact(width) {
            #[allow(
                clippy::cast_precision_loss,
                reason = "pitch counts are small integers"
            )]
            let v = match header.descr.as_str() {
                "<f4" => f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                "<i4" => f64::from(i32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                "<f8" => f64::from_le_bytes(std::array::from_fn(|i| c[i])),
                "<i8" => i64::from_le_bytes(std::array::from_fn(|i| c[i])) as f64,
                _ => return Err(format!("{name}: text where numbers are wanted")),
            };
            each(v)?;
        }
        left -= n;
    }
    let mut extra = [0_u8; 1];
    match r.read(&mut extra) {
        Ok(0) => Ok(()),
        _ => Err(format!(
            "{name}: more data than its shape {:?}",
            header.shape
        )),
    }
}

type Archive<R> = zip::ZipArchive<R>;

/// A small array (origin, resolution, pitches) as `f64`s.
fn small_array<R: Read + Seek>(
    archive: &mut Archive<R>,
    name: &str,
    budget: &mut u64,
) -> Result<Vec<f64>, String> {
    let file = format!("{name}.npy");
    let mut entry = archive
        .by_name(&file)
        .map_err(|_| format!("no `{name}` array in the file"))?;
    let header = read_header(&mut entry, &file)?;
    if header.count > 16 {
        return Err(format!(
            "{file}: shape {:?}, not a few values",
            header.shape
        ));
    }
    let mut out = Vec::new();
    read_values(&mut entry, &file, &header, budget, |v| {
        out.push(v);
        Ok(())
    })?;
    Ok(out)
}

/// The robot's name, if the file has one.
fn robot_name<R: Read + Seek>(archive: &mut Archive<R>) -> Result<Option<String>, String> {
    let Ok(mut entry) = archive.by_name("robot.npy") else {
        return Ok(None);
    };
    let header = read_header(&mut entry, "robot.npy")?;
    if !header.descr.starts_with("<U") || header.count != 1 {
        return Err("robot.npy: not one unicode string".into());
    }
    let mut data = vec![0_u8; header.width];
    read_exact(&mut entry, &mut data, "robot.npy")?;
    let name: String = data
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .take_while(|&c| c != 0)
        .map(|c| char::from_u32(c).unwrap_or(char::REPLACEMENT_CHARACTER))
        .collect();
    Ok(Some(name))
}

/// The fractions, read into the map's buffer (allocated once, fallibly, after the checks).
fn fractions<R: Read + Seek>(
    archive: &mut Archive<R>,
    budget: &mut u64,
) -> Result<([usize; 3], Vec<f32>), String> {
    let file = "fractions.npy";
    let mut entry = archive
        .by_name(file)
        .map_err(|_| "no `fractions` array in the file".to_owned())?;
    let header = read_header(&mut entry, file)?;
    let [nx, ny, nz] = header.shape[..] else {
        return Err(format!(
            "fractions has shape {:?}, not nx × ny × nz",
            header.shape
        ));
    };
    if header.count == 0 {
        return Err(format!("fractions has shape {:?}: no voxel", header.shape));
    }
    within_budget(file, &header, *budget)?;
    let mut out: Vec<f32> = Vec::new();
    out.try_reserve_exact(header.count)
        .map_err(|_| format!("no memory for {} voxels", header.count))?;
    read_values(&mut entry, file, &header, budget, |f| {
        if !(0.0..=1.0).contains(&f) {
            return Err(format!("a fraction {f} is outside 0..1"));
        }
        #[allow(clippy::cast_possible_truncation, reason = "within 0..=1")]
        out.push(f as f32);
        Ok(())
    })?;
    Ok(([nx, ny, nz], out))
}

/// The map in an `.npz` archive (any reader that can seek: a file, bytes in memory).
///
/// # Errors
/// A sentence naming what is missing or wrong (not a zip, an array missing, a wrong type
/// or shape, fractions outside 0..1 or NaN, a resolution that is not positive, more data
/// than the bound).
pub fn map_from_npz<R: Read + Seek>(reader: R) -> Result<NpzMap, String> {
    let mut archive =
        zip::ZipArchive::new(reader).map_err(|e| format!("not an .npz (zip) file: {e}"))?;
    let mut budget = MAX_NPZ_BYTES;
    let (shape, fractions) = fractions(&mut archive, &mut budget)?;
    let origin = small_array(&mut archive, "origin", &mut budget)?;
    let resolution = small_array(&mut archive, "resolution", &mut budget)?;
    let pitches = small_array(&mut archive, "pitches", &mut budget)?;
    let robot = robot_name(&mut archive)?;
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
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "checked above: a whole number from 1 to u32::MAX"
    )]
    let map = ReachabilityMap {
        fractions,
        shape,
        origin: Vector3::new(ox, oy, oz),
        resolution,
        pitches: pitches as usize,
    };
    Ok(NpzMap { map, robot })
}

/// The map in an `.npz` file's bytes (the page's files).
///
/// # Errors
/// As [`map_from_npz`].
pub fn map_from_npz_bytes(bytes: &[u8]) -> Result<NpzMap, String> {
    if bytes.len() as u64 > MAX_NPZ_BYTES {
        return Err(format!("larger than the {MAX_NPZ_BYTES} bytes read"));
    }
    map_from_npz(std::io::Cursor::new(bytes))
}

/// The map in an `.npz` file (`lv5150 view --reach FILE`, the panel's load button): a
/// regular file only (a FIFO or a device such as `/dev/zero` is refused unread).
///
/// # Errors
/// [`AppError::Io`] when the file cannot be read, [`AppError::ReachMap`] when it is not a
/// regular file of at most [`MAX_NPZ_BYTES`] or not a map (see [`map_from_npz`]).
pub fn load_npz(path: &Path) -> Result<NpzMap, AppError> {
    let io = |source| AppError::Io {
        action: "read",
        path: path.to_path_buf(),
        source,
    };
    let refuse = |reason: String| AppError::ReachMap {
        path: path.to_path_buf(),
        reason,
    };
    let regular = |meta: &std::fs::Metadata| -> Result<(), AppError> {
        if !meta.is_file() {
            return Err(refuse(
                "not a regular file (a FIFO, a device or a folder)".into(),
            ));
        }
        if meta.len() > MAX_NPZ_BYTES {
            return Err(refuse(format!(
                "{} bytes, larger than the {MAX_NPZ_BYTES} read",
                meta.len()
            )));
        }
        Ok(())
    };
    // Checked before opening (opening a FIFO blocks) and again on the file opened.
    regular(&std::fs::metadata(path).map_err(io)?)?;
    let file = std::fs::File::open(path).map_err(io)?;
    regular(&file.metadata().map_err(io)?)?;
    map_from_npz(std::io::BufReader::new(file)).map_err(refuse)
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
}
