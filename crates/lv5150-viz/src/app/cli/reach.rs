//! `lv5150 reach`: the reachability map of an arm, written as numpy's `.npz` or a PLY point
//! cloud coloured by fraction, with a progress bar.
//!
//! The `.npz` holds `fractions` (float32, nx × ny × nz), `origin` (float64, 3, m),
//! `resolution` (float64, m), `pitches` (int64) and `robot` (the arm's name), as Python's
//! `ReachabilityMap.save_npz` writes it: a ZIP of `.npy` files, stored without compression,
//! streamed by [`crate::app::reach::write`] into a temporary file renamed over `--out` when whole.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use lv5150_kin::{Arm, ReachGrid, ReachabilityMap};

use lv5150_kin::format::Sig;

use crate::app::AppError;
use crate::app::output::AtomicFile;
pub use crate::app::reach::write::{write_npz, write_ply};

/// `lv5150 reach`.
#[derive(Debug, Args)]
pub struct ReachArgs {
    /// A robot description instead of the built-in Lab-Volt.
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// The voxel edge (mm).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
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
    // Opened before the minutes of computing: a folder that cannot be written fails now.
    let mut file = AtomicFile::create(&args.out)?;
    let map = compute_map(&arm, args)?;
    let written = if ply {
        write_ply(&map, &mut file)
    } else {
        write_npz(&map, arm.name(), &mut file)
    };
    written.map_err(|source| AppError::Io {
        action: "write",
        path: args.out.clone(),
        source,
    })?;
    // Streamed into a temporary file beside the target, renamed over it only when whole.
    file.commit()?;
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
    if let Some(path) = urdf {
        crate::app::args::robot::not_a_folder("--urdf", path)?;
    }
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
/// [`AppError::InvalidArgument`] naming `--pitches` for no pitch, `--resolution-mm` when the
/// grid will not do.
fn compute_map(arm: &Arm, args: &ReachArgs) -> Result<ReachabilityMap, AppError> {
    if args.pitches == 0 {
        return Err(AppError::InvalidArgument {
            what: "--pitches",
            value: "0".into(),
            reason: "at least one approach angle is needed".into(),
        });
    }
    let invalid_resolution = |reason: String| AppError::InvalidArgument {
        what: "--resolution-mm",
        value: Sig(args.resolution_mm).to_string(),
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
    fn no_pitch_is_a_pitches_error() {
        let args = ReachArgs {
            urdf: None,
            resolution_mm: 50.0,
            pitches: 0,
            out: PathBuf::from("m.npz"),
        };
        let e = compute_map(&Arm::lab_volt_5150(), &args)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--pitches") && !e.contains("--resolution-mm"),
            "{e}"
        );
    }

    #[test]
    fn only_npz_and_ply_are_written() {
        assert!(is_ply(Path::new("a.PLY")) && !is_ply(Path::new("a.npz")));
        assert!(
            !writes_ply(Path::new("m.NPZ")).unwrap() && writes_ply(Path::new("m.ply")).unwrap()
        );
        assert!(writes_ply(Path::new("m.csv")).is_err());
    }
}
