//! The writers of `lv5150 reach --out`: numpy's `.npz` (a ZIP of `.npy` files, stored, by the
//! `zip` crate's streaming writer, ZIP64 for an entry of 4 GiB or more) and a binary PLY point
//! cloud, both streamed into any [`Write`] (an [`crate::app::output::AtomicFile`] for the
//! command): the map's values go out through a buffer of 64 KiB, never as a second copy of
//! the map (each entry's CRC and size follow its data, in a data descriptor).

use std::io::{self, Write};

use lv5150_kin::ReachabilityMap;

/// Bytes handed to the writer at a time.
const CHUNK: usize = 1 << 16;

/// Writes the little-endian bytes of `values`, a buffer at a time.
fn in_chunks<const N: usize, T: Copy>(
    values: &[T],
    bytes: impl Fn(T) -> [u8; N],
    w: &mut dyn Write,
) -> io::Result<()> {
    let mut buf = Vec::with_capacity(CHUNK);
    for chunk in values.chunks(CHUNK / N) {
        buf.clear();
        for &v in chunk {
            buf.extend_from_slice(&bytes(v));
        }
        w.write_all(&buf)?;
    }
    Ok(())
}

/// A binary PLY of the reached voxel centres: x, y, z (float, m), colour (the viewer's ramp,
/// [`super::slice::fraction_srgb8`]), fraction.
///
/// # Errors
/// What the writer returns.
pub fn write_ply(map: &ReachabilityMap, w: &mut dyn Write) -> io::Result<()> {
    let [_, ny, nz] = map.shape;
    let reached = map.fractions.iter().filter(|&&f| f > 0.0).count();
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\n\
         comment lv5150 reachability map: resolution {} m, {} pitches\n\
         element vertex {reached}\n\
         property float x\nproperty float y\nproperty float z\n\
         property uchar red\nproperty uchar green\nproperty uchar blue\n\
         property float fraction\nend_header\n",
        map.resolution, map.pitches,
    )?;
    let mut buf = Vec::with_capacity(CHUNK + 19);
    for (index, &f) in map.fractions.iter().enumerate().filter(|&(_, &f)| f > 0.0) {
        let ijk = [index / (ny * nz), index / nz % ny, index % nz];
        for (a, i) in ijk.iter().enumerate() {
            #[allow(clippy::cast_possible_truncation)] // PLY's float
            let v = (map.origin[a] + (*i as f64 + 0.5) * map.resolution) as f32;
            buf.extend_from_slice(&v.to_le_bytes());
        }
        buf.extend_from_slice(&super::slice::fraction_srgb8(f));
        buf.extend_from_slice(&f.to_le_bytes());
        if buf.len() >= CHUNK {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    w.write_all(&buf)
}

/// A `.npy` version 1.0 header (padded to 64 bytes) for `data_len` bytes of data.
fn npy_header(descr: &str, shape: &[usize]) -> Vec<u8> {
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
    out
}

/// The robot's name as numpy's `<U{n}` scalar: UTF-32 little-endian.
fn utf32(name: &str) -> Vec<u8> {
    name.chars()
        .flat_map(|c| u32::from(c).to_le_bytes())
        .collect()
}

/// Writes the `.npz` of a map computed for the arm named `robot`: `fractions`, `origin`,
/// `resolution`, `pitches`, `robot` (see [`super::npz`]).
///
/// # Errors
/// What the writer returns (the archive's own errors as [`io::Error`]s).
pub fn write_npz(map: &ReachabilityMap, robot: &str, w: &mut dyn Write) -> io::Result<()> {
    let pitches = i64::try_from(map.pitches).unwrap_or(i64::MAX);
    let name = utf32(robot);
    let chars = robot.chars().count().max(1);
    let origin: Vec<u8> = map.origin.iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut zip = zip::ZipWriter::new_stream(Quiet {
        inner: w,
        failed: false,
    });
    let fractions_len = size_of_val(map.fractions.as_slice()) as u64;
    entry(
        &mut zip,
        "fractions.npy",
        &npy_header("<f4", &map.shape),
        fractions_len,
    )?;
    in_chunks(&map.fractions, f32::to_le_bytes, &mut zip)?;
    let small: [(&str, Vec<u8>, Vec<u8>); 4] = [
        ("origin.npy", npy_header("<f8", &[3]), origin),
        (
            "resolution.npy",
            npy_header("<f8", &[]),
            map.resolution.to_le_bytes().to_vec(),
        ),
        (
            "pitches.npy",
            npy_header("<i8", &[]),
            pitches.to_le_bytes().to_vec(),
        ),
        (
            "robot.npy",
            npy_header(&format!("<U{chars}"), &[]),
            if name.is_empty() { vec![0; 4] } else { name },
        ),
    ];
    for (file, header, data) in small {
        entry(&mut zip, file, &header, data.len() as u64)?;
        zip.write_all(&data)?;
    }
    zip.finish().map_err(zip_error)?;
    Ok(())
}

/// The writer under the archive: its first error goes back to the caller, and what comes
/// after it is dropped, so that the crate's `Drop` (which finishes an archive left open, and
/// prints to stderr when that fails) finishes quietly into nothing.
struct Quiet<'w> {
    inner: &'w mut dyn Write,
    failed: bool,
}

impl Write for Quiet<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.failed {
            return Ok(buf.len());
        }
        self.inner.write(buf).inspect_err(|_| self.failed = true)
    }

    fn flush(&mut self) -> io::Result<()> {
        if self.failed {
            return Ok(());
        }
        self.inner.flush().inspect_err(|_| self.failed = true)
    }
}

/// The streaming archive [`write_npz`] writes into.
type Archive<'w> = zip::ZipWriter<zip::write::StreamWriter<Quiet<'w>>>;

/// Starts the stored entry `name` of `data_len` bytes after its `.npy` `header`, ZIP64 when
/// it needs it (a stream cannot go back to widen a size it has already written).
fn entry(zip: &mut Archive<'_>, name: &str, header: &[u8], data_len: u64) -> io::Result<()> {
    let size = header.len() as u64 + data_len;
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .large_file(size >= u64::from(u32::MAX));
    zip.start_file(name, options).map_err(zip_error)?;
    zip.write_all(header)
}

/// The archive's error as an [`io::Error`] (its own when it is one).
fn zip_error(error: zip::result::ZipError) -> io::Error {
    match error {
        zip::result::ZipError::Io(e) => e,
        other => io::Error::other(other),
    }
}

#[cfg(test)]
mod tests;
