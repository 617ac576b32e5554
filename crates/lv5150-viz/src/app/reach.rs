//! `lv5150 reach`: the reachability map of an arm, written as numpy's `.npz` or a PLY point
//! cloud coloured by fraction, with a progress bar.
//!
//! The `.npz` holds `fractions` (float32, nx × ny × nz), `origin` (float64, 3, m),
//! `resolution` (float64, m) and `pitches` (int64), as Python's `ReachabilityMap.save_npz`
//! writes it: a ZIP of `.npy` files, stored without compression.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use lv5150_kin::{Arm, ReachGrid, ReachabilityMap};

use super::AppError;

/// `lv5150 reach`.
#[derive(Debug, Args)]
pub struct ReachArgs {
    /// A robot description instead of the built-in Lab-Volt.
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// The voxel edge (mm).
    #[arg(long, default_value_t = 10.0)]
    pub resolution_mm: f64,
    /// Approach angles tried per voxel, evenly spaced over a turn.
    #[arg(long, default_value_t = 36)]
    pub pitches: usize,
    /// Where to write the map: `.npz` (numpy) or `.ply` (a point cloud).
    #[arg(long, value_name = "MAP.npz|MAP.ply")]
    pub out: PathBuf,
}

/// Runs `lv5150 reach`.
///
/// # Errors
/// [`AppError::InvalidArgument`] for a resolution or an output name that will not do,
/// [`AppError::Urdf`] for a file that does not load, [`AppError::Io`] when writing fails.
pub fn run_reach(args: &ReachArgs, out: &mut dyn Write) -> Result<(), AppError> {
    let ply = writes_ply(&args.out)?;
    let arm = load_arm(args.urdf.as_deref())?;
    let map = compute_map(&arm, args)?;
    let bytes = if ply {
        ply_bytes(&map)
    } else {
        npz_bytes(&map)
    };
    std::fs::write(&args.out, bytes).map_err(|source| AppError::Io {
        action: "write",
        path: args.out.clone(),
        source,
    })?;
    let reached = map.fractions.iter().filter(|&&f| f > 0.0).count();
    writeln!(
        out,
        "{} voxels of {} mm ({} x {} x {}), {} pitches: {} reached; wrote {}",
        map.fractions.len(),
        args.resolution_mm,
        map.shape[0],
        map.shape[1],
        map.shape[2],
        map.pitches,
        reached,
        args.out.display()
    )
    .map_err(|source| AppError::Io {
        action: "write",
        path: PathBuf::from("<stdout>"),
        source,
    })
}

/// Whether the map goes out as a PLY point cloud (`.ply`) rather than numpy's `.npz`.
///
/// # Errors
/// [`AppError::InvalidArgument`] naming `--out` for another extension.
fn writes_ply(out: &Path) -> Result<bool, AppError> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("npz") => Ok(false),
        Some("ply") => Ok(true),
        _ => Err(AppError::InvalidArgument {
            what: "--out",
            value: out.display().to_string(),
            reason: "the name must end in .npz or .ply".into(),
        }),
    }
}

/// The arm of `urdf`, else the built-in Lab-Volt.
///
/// # Errors
/// [`AppError::Urdf`] for a file that does not load.
fn load_arm(urdf: Option<&Path>) -> Result<Arm, AppError> {
    match urdf {
        Some(path) => Ok(lv5150_kin::urdf::load_urdf(
            path,
            &lv5150_kin::urdf::UrdfOptions::default(),
        )
        .map_err(|e| AppError::Urdf {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?
        .arm),
        None => Ok(Arm::lab_volt_5150()),
    }
}

/// The reachability map of `arm` on the grid `args` asks for, with a progress bar on the
/// terminal while it is computed.
///
/// # Errors
/// [`AppError::InvalidArgument`] naming `--resolution-mm` when the grid will not do.
fn compute_map(arm: &Arm, args: &ReachArgs) -> Result<ReachabilityMap, AppError> {
    let invalid_resolution = |reason: String| AppError::InvalidArgument {
        what: "--resolution-mm",
        value: args.resolution_mm.to_string(),
        reason,
    };
    let (lower, upper) = arm.reach_bounds();
    let grid = ReachGrid::new(lower, upper, args.resolution_mm * 1e-3, args.pitches, false)
        .map_err(|e| invalid_resolution(e.to_string()))?;
    let bar = indicatif::ProgressBar::new(grid.len() as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} voxels, {per_sec}, eta {eta}")
    {
        bar.set_style(style);
    }
    let fractions = arm
        .reachability_block(&grid, [0; 3], grid.shape, &|n| bar.inc(n as u64))
        .map_err(|e| invalid_resolution(e.to_string()))?;
    bar.finish_and_clear();
    Ok(grid.with_fractions(fractions))
}

/// The colour of a fraction: dark blue (few angles) through teal to yellow (all), as
/// Python's `lv5150.reach.fraction_colours`.
#[must_use]
pub fn fraction_colour(fraction: f32) -> [u8; 3] {
    let f = f64::from(fraction.clamp(0.0, 1.0));
    let (low, mid, high) = (
        [48.0, 18.0, 120.0],
        [32.0, 150.0, 140.0],
        [250.0, 230.0, 40.0],
    );
    std::array::from_fn(|c| {
        let v: f64 = if f < 0.5 {
            low[c] + (mid[c] - low[c]) * (2.0 * f)
        } else {
            mid[c] + (high[c] - mid[c]) * (2.0 * f - 1.0)
        };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 0..=255
        {
            v.round_ties_even().clamp(0.0, 255.0) as u8
        }
    })
}

/// A binary PLY of the reached voxel centres: x, y, z (float, m), colour, fraction.
#[must_use]
pub fn ply_bytes(map: &ReachabilityMap) -> Vec<u8> {
    let [_, ny, nz] = map.shape;
    let reached: Vec<(usize, f32)> = map
        .fractions
        .iter()
        .copied()
        .enumerate()
        .filter(|&(_, f)| f > 0.0)
        .collect();
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\n\
         comment lv5150 reachability map: resolution {} m, {} pitches\n\
         element vertex {}\n\
         property float x\nproperty float y\nproperty float z\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\n\
         property float fraction\nend_header\n",
        map.resolution,
        map.pitches,
        reached.len()
    )
    .into_bytes();
    for (index, f) in reached {
        let ijk = [index / (ny * nz), index / nz % ny, index % nz];
        for (a, i) in ijk.iter().enumerate() {
            #[allow(clippy::cast_possible_truncation)] // PLY's float
            let v = (map.origin[a] + (*i as f64 + 0.5) * map.resolution) as f32;
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&fraction_colour(f));
        out.extend_from_slice(&f.to_le_bytes());
    }
    out
}

/// A `.npy` file: the version 1.0 header (padded to 64 bytes) and the data.
fn npy(descr: &str, shape: &[usize], data: &[u8]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(ToString::to_string).collect();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - unpadded % 64) % 64));
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    #[allow(clippy::cast_possible_truncation)] // a header of a few hundred bytes
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

/// The `.npz` of a map (see the module documentation).
#[must_use]
pub fn npz_bytes(map: &ReachabilityMap) -> Vec<u8> {
    let fractions: Vec<u8> = map.fractions.iter().flat_map(|f| f.to_le_bytes()).collect();
    let origin: Vec<u8> = map.origin.iter().flat_map(|v| v.to_le_bytes()).collect();
    let pitches = i64::try_from(map.pitches).unwrap_or(i64::MAX);
    let files = [
        ("fractions.npy", npy("<f4", &map.shape, &fractions)),
        ("origin.npy", npy("<f8", &[3], &origin)),
        (
            "resolution.npy",
            npy("<f8", &[], &map.resolution.to_le_bytes()),
        ),
        ("pitches.npy", npy("<i8", &[], &pitches.to_le_bytes())),
    ];
    zip_stored(&files)
}

/// CRC-32 (IEEE) of `data`, as ZIP needs it.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = (crc >> 1) ^ (0xEDB8_8320 & (crc & 1).wrapping_neg());
        }
    }
    !crc
}

/// A ZIP archive (ZIP64 sizes and offsets, so maps of more than 4 GB work) of files
/// stored without compression.
fn zip_stored(files: &[(&str, Vec<u8>)]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    for (name, data) in files {
        let offset = out.len() as u64;
        let crc = crc32(data);
        let size = data.len() as u64;
        // ZIP64 extra field: original size, compressed size (and, centrally, the offset).
        let mut local_extra = vec![0x01, 0x00, 16, 0];
        local_extra.extend_from_slice(&size.to_le_bytes());
        local_extra.extend_from_slice(&size.to_le_bytes());
        let mut central_extra = vec![0x01, 0x00, 24, 0];
        central_extra.extend_from_slice(&size.to_le_bytes());
        central_extra.extend_from_slice(&size.to_le_bytes());
        central_extra.extend_from_slice(&offset.to_le_bytes());
        #[allow(clippy::cast_possible_truncation)] // short names and extra fields
        let (name_len, local_len, central_len) = (
            name.len() as u16,
            local_extra.len() as u16,
            central_extra.len() as u16,
        );
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        for v in [45u16, 0, 0, 0, 0x21] {
            out.extend_from_slice(&v.to_le_bytes()); // version, flags, stored, time, date
        }
        out.extend_from_slice(&crc.to_le_bytes());
        out.extend_from_slice(&u32::MAX.to_le_bytes());
        out.extend_from_slice(&u32::MAX.to_le_bytes());
        out.extend_from_slice(&name_len.to_le_bytes());
        out.extend_from_slice(&local_len.to_le_bytes());
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(&local_extra);
        out.extend_from_slice(data);

        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        for v in [45u16, 45, 0, 0, 0, 0x21] {
            central.extend_from_slice(&v.to_le_bytes());
        }
        central.extend_from_slice(&crc.to_le_bytes());
        central.extend_from_slice(&u32::MAX.to_le_bytes());
        central.extend_from_slice(&u32::MAX.to_le_bytes());
        central.extend_from_slice(&name_len.to_le_bytes());
        central.extend_from_slice(&central_len.to_le_bytes());
        for v in [0u16, 0, 0] {
            central.extend_from_slice(&v.to_le_bytes()); // comment, disk, internal attributes
        }
        central.extend_from_slice(&0u32.to_le_bytes()); // external attributes
        central.extend_from_slice(&u32::MAX.to_le_bytes()); // offset: in the ZIP64 field
        central.extend_from_slice(name.as_bytes());
        central.extend_from_slice(&central_extra);
    }
    let cd_offset = out.len() as u64;
    let cd_size = central.len() as u64;
    let count = files.len() as u64;
    out.extend_from_slice(&central);
    // ZIP64 end of central directory record and locator, then the classic end record.
    let eocd64 = out.len() as u64;
    out.extend_from_slice(&0x0606_4b50u32.to_le_bytes());
    out.extend_from_slice(&44u64.to_le_bytes());
    out.extend_from_slice(&45u16.to_le_bytes());
    out.extend_from_slice(&45u16.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&count.to_le_bytes());
    out.extend_from_slice(&count.to_le_bytes());
    out.extend_from_slice(&cd_size.to_le_bytes());
    out.extend_from_slice(&cd_offset.to_le_bytes());
    out.extend_from_slice(&0x0706_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&eocd64.to_le_bytes());
    out.extend_from_slice(&1u32.to_le_bytes());
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    for _ in 0..4 {
        out.extend_from_slice(&u16::MAX.to_le_bytes());
    }
    out.extend_from_slice(&u32::MAX.to_le_bytes());
    out.extend_from_slice(&u32::MAX.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out
}

/// Whether `path` names a PLY (for tests and callers choosing a writer).
#[must_use]
pub fn is_ply(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ply"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_the_check_string() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn npy_headers_are_aligned() {
        let f = npy("<f4", &[2, 3, 4], &[0; 96]);
        assert_eq!(&f[..8], b"\x93NUMPY\x01\x00");
        let header_len = usize::from(u16::from_le_bytes([f[8], f[9]]));
        assert_eq!((10 + header_len) % 64, 0);
        assert!(
            std::str::from_utf8(&f[10..10 + header_len])
                .unwrap()
                .contains("(2, 3, 4)")
        );
        assert_eq!(f.len(), 10 + header_len + 96);
    }

    #[test]
    fn ply_has_one_point_per_reached_voxel() {
        let map = Arm::lab_volt_5150()
            .reachability_map(0.1, 4, false, None)
            .unwrap();
        let bytes = ply_bytes(&map);
        let reached = map.fractions.iter().filter(|&&f| f > 0.0).count();
        let split = bytes
            .windows(11)
            .position(|w| w == b"end_header\n")
            .unwrap()
            + 11;
        assert_eq!(bytes.len() - split, reached * 19);
        let header = std::str::from_utf8(&bytes[..split]).unwrap();
        assert!(header.contains(&format!("element vertex {reached}\n")));
        assert!(is_ply(Path::new("a.PLY")) && !is_ply(Path::new("a.npz")));
        assert_eq!(fraction_colour(0.0), [48, 18, 120]);
        assert_eq!(fraction_colour(1.0), [250, 230, 40]);
    }
}
