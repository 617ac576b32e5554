//! The writers, and the reader of `super::super::npz` on what they write and on
//! hostile archives of our own (issue 25, items 6 and 7).

use std::io::Write as _;

use lv5150_kin::{Arm, ReachabilityMap};

use super::*;
use crate::app::reach::npz::{NpzMap, map_from_npz_bytes};

fn npz(map: &ReachabilityMap, robot: &str) -> Vec<u8> {
    let mut out = Vec::new();
    write_npz(map, robot, &mut out).unwrap();
    out
}

fn small_map() -> ReachabilityMap {
    Arm::lab_volt_5150()
        .reachability_map(0.1, 4, false, None)
        .unwrap()
}

/// A hand-made map of `shape` whose fractions are `f`.
fn map_of(shape: [usize; 3], f: &[f32]) -> ReachabilityMap {
    ReachabilityMap {
        fractions: f.to_vec(),
        shape,
        origin: nalgebra::Vector3::new(-0.1, 0.0, 0.2),
        resolution: 0.01,
        pitches: 4,
    }
}

#[test]
fn npy_headers_are_aligned() {
    let f = npy_header("<f4", &[2, 3, 4]);
    assert_eq!(&f[..8], b"\x93NUMPY\x01\x00");
    let header_len = usize::from(u16::from_le_bytes([f[8], f[9]]));
    assert_eq!((10 + header_len) % 64, 0);
    let text = std::str::from_utf8(&f[10..10 + header_len]).unwrap();
    assert!(text.contains("(2, 3, 4)"), "{text}");
    assert_eq!(f.len(), 10 + header_len);
}

#[test]
fn the_archive_is_a_zip_of_stored_npy_files() {
    let map = small_map();
    let bytes = npz(&map, "Lab-Volt 5150");
    let mut archive = zip::ZipArchive::new(io::Cursor::new(bytes)).unwrap();
    let names: Vec<String> = (0..archive.len())
        .map(|i| archive.by_index(i).unwrap().name().unwrap().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "fractions.npy",
            "origin.npy",
            "resolution.npy",
            "pitches.npy",
            "robot.npy"
        ]
    );
    let fractions = archive.by_name("fractions.npy").unwrap();
    assert_eq!(fractions.compression(), zip::CompressionMethod::Stored);
    let header_len = npy_header("<f4", &map.shape).len() as u64;
    assert_eq!(
        fractions.size(),
        header_len + 4 * map.fractions.len() as u64
    );
}

#[test]
fn the_writer_s_file_reads_back_exactly_with_its_robot() {
    let map = small_map();
    let back = map_from_npz_bytes(&npz(&map, "Lab-Volt 5150")).unwrap();
    assert_eq!(back.map, map);
    assert_eq!(back.robot.as_deref(), Some("Lab-Volt 5150"));
    // A name beyond ASCII survives too; another arm's map is refused, naming both.
    let back = map_from_npz_bytes(&npz(&map, "bras à 5 axes")).unwrap();
    assert_eq!(back.robot.as_deref(), Some("bras à 5 axes"));
    let e = back.for_arm("wx250").unwrap_err();
    assert!(e.contains("bras à 5 axes") && e.contains("wx250"), "{e}");
    // A map without a name (older files) is taken for any arm.
    let old = NpzMap {
        map: map.clone(),
        robot: None,
    };
    assert_eq!(old.for_arm("wx250").unwrap(), map);
}

#[test]
fn invalid_values_are_refused_as_python_refuses_them() {
    for (f, needle) in [
        (2.0, "outside 0..1"),
        (f32::NAN, "outside 0..1"),
        (-0.5, "outside 0..1"),
    ] {
        let e = map_from_npz_bytes(&npz(&map_of([1, 1, 2], &[0.5, f]), "a")).unwrap_err();
        assert!(e.contains(needle), "{f}: {e}");
    }
    let mut m = map_of([1, 1, 1], &[0.5]);
    m.resolution = 0.0;
    assert!(
        map_from_npz_bytes(&npz(&m, "a"))
            .unwrap_err()
            .contains("resolution")
    );
    m.resolution = -1.0;
    assert!(
        map_from_npz_bytes(&npz(&m, "a"))
            .unwrap_err()
            .contains("resolution")
    );
    let mut m = map_of([1, 1, 1], &[0.5]);
    m.pitches = 0;
    assert!(
        map_from_npz_bytes(&npz(&m, "a"))
            .unwrap_err()
            .contains("pitches")
    );
}

/// An `.npz` with `fractions.npy` replaced by a header claiming `shape` (and `data` after it).
fn with_fractions_header(shape: &str, data: &[u8]) -> Vec<u8> {
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {shape}, }}");
    header.push_str(&" ".repeat((64 - (11 + header.len()) % 64) % 64));
    header.push('\n');
    let mut npy = b"\x93NUMPY\x01\x00".to_vec();
    npy.extend_from_slice(&u16::try_from(header.len()).unwrap().to_le_bytes());
    npy.extend_from_slice(header.as_bytes());
    npy.extend_from_slice(data);
    let mut zip = zip::ZipWriter::new(io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("fractions.npy", options).unwrap();
    zip.write_all(&npy).unwrap();
    for (name, bytes) in [
        (
            "origin.npy",
            [npy_header("<f8", &[3]), [0_u8; 24].to_vec()].concat(),
        ),
        (
            "resolution.npy",
            [npy_header("<f8", &[]), 0.01_f64.to_le_bytes().to_vec()].concat(),
        ),
        (
            "pitches.npy",
            [npy_header("<i8", &[]), 4_i64.to_le_bytes().to_vec()].concat(),
        ),
    ] {
        zip.start_file(name, options).unwrap();
        zip.write_all(&bytes).unwrap();
    }
    zip.finish().unwrap().into_inner()
}

#[test]
fn shapes_that_wrap_or_lie_are_refused() {
    // 2^32 · 2^32 · 1 wraps to 0 in an unchecked product (it panicked, index out of bounds).
    let e =
        map_from_npz_bytes(&with_fractions_header("(4294967296, 4294967296, 1)", &[])).unwrap_err();
    assert!(e.contains("too large"), "{e}");
    let e = map_from_npz_bytes(&with_fractions_header("(2, 2)", &[0; 16])).unwrap_err();
    assert!(e.contains("not nx × ny × nz"), "{e}");
    let e = map_from_npz_bytes(&with_fractions_header("(0, 2, 2)", &[])).unwrap_err();
    assert!(e.contains("no voxel"), "{e}");
    let e = map_from_npz_bytes(&with_fractions_header("(2, 2, 2)", &[0; 16])).unwrap_err();
    assert!(e.contains("cut short"), "{e}");
    let e = map_from_npz_bytes(&with_fractions_header("(1, 1, 1)", &[0; 16])).unwrap_err();
    assert!(e.contains("more data"), "{e}");
    // 2^28 voxels claimed (1 GiB of float32 and more): refused before reading or allocating.
    let e = map_from_npz_bytes(&with_fractions_header("(1024, 1024, 300)", &[])).unwrap_err();
    assert!(e.contains("more than the"), "{e}");
}

#[test]
fn a_deflated_bomb_stops_at_the_bytes_its_header_announces() {
    // 64 MiB of zeros deflate to about 64 kB; the header claims one voxel.
    let mut zip = zip::ZipWriter::new(io::Cursor::new(Vec::new()));
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(true);
    zip.start_file("fractions.npy", deflated).unwrap();
    zip.write_all(&npy_header("<f4", &[1, 1, 1])).unwrap();
    let zeros = vec![0_u8; 1 << 20];
    for _ in 0..64 {
        zip.write_all(&zeros).unwrap();
    }
    let bytes = zip.finish().unwrap().into_inner();
    assert!(bytes.len() < 1 << 20);
    let e = map_from_npz_bytes(&bytes).unwrap_err();
    assert!(e.contains("more data"), "{e}");
}

#[test]
fn ply_has_one_point_per_reached_voxel() {
    let map = small_map();
    let mut bytes = Vec::new();
    write_ply(&map, &mut bytes).unwrap();
    let reached = map.fractions.iter().filter(|&&f| f > 0.0).count();
    let split = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .unwrap()
        + 11;
    assert_eq!(bytes.len() - split, reached * 19);
    let header = std::str::from_utf8(&bytes[..split]).unwrap();
    assert!(header.contains(&format!("element vertex {reached}\n")));
    // The points are coloured by the viewer's ramp, as its slice draws them.
    let first = split + 12; // after the first point's x, y, z
    let f = map.fractions.iter().copied().find(|&f| f > 0.0).unwrap();
    assert_eq!(
        bytes[first..first + 3],
        crate::app::reach::slice::fraction_srgb8(f)
    );
}

/// Fails every write after `left` bytes, as a full disk does.
struct FullAfter {
    left: usize,
}

impl Write for FullAfter {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.left == 0 {
            return Err(io::Error::other("no space left on device"));
        }
        let n = buf.len().min(self.left);
        self.left -= n;
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_full_disk_is_an_error_not_a_short_file() {
    let map = small_map();
    let full = npz(&map, "a").len();
    assert!(write_npz(&map, "a", &mut FullAfter { left: full - 1 }).is_err());
    assert!(write_npz(&map, "a", &mut FullAfter { left: full }).is_ok());
    assert!(write_ply(&map, &mut FullAfter { left: 100 }).is_err());
}
