//! The writers of `lv5150 reach --out`: numpy's `.npz` (a ZIP64 of `.npy` files, stored)
//! and a binary PLY point cloud, both streamed into any [`Write`] (an
//! [`crate::app::output::AtomicFile`] for the command): the map's values go out through a buffer
//! of 64 KiB, never as a second copy of the map (the CRC of a ZIP entry is computed by a
//! first pass over the values, the bytes written by a second).

use std::io::{self, Write};

use lv5150_kin::ReachabilityMap;

/// Bytes handed to the writer at a time.
const CHUNK: usize = 1 << 16;

/// Where an entry's bytes go (a CRC, then the file).
type Sink<'s> = dyn FnMut(&[u8]) -> io::Result<()> + 's;

/// A producer of an entry's data, called once per pass.
type Producer<'a> = Box<dyn Fn(&mut Sink<'_>) -> io::Result<()> + 'a>;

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

/// Feeds `sink` the little-endian bytes of `values`, a buffer at a time.
fn in_chunks<const N: usize, T: Copy>(
    values: &[T],
    bytes: impl Fn(T) -> [u8; N],
    sink: &mut Sink<'_>,
) -> io::Result<()> {
    let mut buf = Vec::with_capacity(CHUNK);
    for chunk in values.chunks(CHUNK / N) {
        buf.clear();
        for &v in chunk {
            buf.extend_from_slice(&bytes(v));
        }
        sink(&buf)?;
    }
    Ok(())
}

/// A binary PLY of the reached voxel centres: x, y, z (float, m), colour, fraction.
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
        buf.extend_from_slice(&fraction_colour(f));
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

/// CRC-32 (IEEE) update, as ZIP needs it (start from `!0`, finish with `!`).
fn crc32_update(mut crc: u32, data: &[u8]) -> u32 {
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = (crc >> 1) ^ (0xEDB8_8320 & (crc & 1).wrapping_neg());
        }
    }
    crc
}

/// One `.npy` of the archive: its header and a producer of its data (called twice).
struct Entry<'a> {
    name: &'a str,
    header: Vec<u8>,
    data: Producer<'a>,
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
/// What the writer returns.
pub fn write_npz(map: &ReachabilityMap, robot: &str, w: &mut dyn Write) -> io::Result<()> {
    let pitches = i64::try_from(map.pitches).unwrap_or(i64::MAX);
    let name = utf32(robot);
    let chars = robot.chars().count().max(1);
    let origin: Vec<u8> = map.origin.iter().flat_map(|v| v.to_le_bytes()).collect();
    let resolution = map.resolution.to_le_bytes();
    let small =
        |bytes: Vec<u8>| -> Producer<'static> { Box::new(move |sink: &mut Sink<'_>| sink(&bytes)) };
    let entries = [
        Entry {
            name: "fractions.npy",
            header: npy_header("<f4", &map.shape),
            data: Box::new(|sink: &mut Sink<'_>| in_chunks(&map.fractions, f32::to_le_bytes, sink)),
        },
        Entry {
            name: "origin.npy",
            header: npy_header("<f8", &[3]),
            data: small(origin),
        },
        Entry {
            name: "resolution.npy",
            header: npy_header("<f8", &[]),
            data: small(resolution.to_vec()),
        },
        Entry {
            name: "pitches.npy",
            header: npy_header("<i8", &[]),
            data: small(pitches.to_le_bytes().to_vec()),
        },
        Entry {
            name: "robot.npy",
            header: npy_header(&format!("<U{chars}"), &[]),
            data: small(if name.is_empty() { vec![0; 4] } else { name }),
        },
    ];
    write_zip(&entries, w)
}

/// Counts what goes through it.
struct Counting<'w> {
    inner: &'w mut dyn Write,
    written: u64,
}

impl Counting<'_> {
    fn put(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.inner.write_all(bytes)?;
        self.written += bytes.len() as u64;
        Ok(())
    }
}

/// A ZIP archive (ZIP64 sizes and offsets, so maps of more than 4 GB work) of files
/// stored without compression, streamed.
fn write_zip(entries: &[Entry<'_>], w: &mut dyn Write) -> io::Result<()> {
    let mut out = Counting {
        inner: w,
        written: 0,
    };
    let mut central = Vec::new();
    for entry in entries {
        let mut crc = crc32_update(!0, &entry.header);
        let mut size = entry.header.len() as u64;
        (entry.data)(&mut |b| {
            crc = crc32_update(crc, b);
            size += b.len() as u64;
            Ok(())
        })?;
        let crc = !crc;
        let offset = out.written;
        let (local, central_record) = records(entry.name, crc, size, offset);
        out.put(&local)?;
        out.put(&entry.header)?;
        (entry.data)(&mut |b| out.put(b))?;
        central.extend_from_slice(&central_record);
    }
    let cd_offset = out.written;
    out.put(&central)?;
    out.put(&end_records(
        entries.len() as u64,
        central.len() as u64,
        cd_offset,
        out.written,
    ))
}

/// The local header and the central directory record of one stored entry.
fn records(name: &str, crc: u32, size: u64, offset: u64) -> (Vec<u8>, Vec<u8>) {
    // ZIP64 extra field: original size, compressed size (and, centrally, the offset).
    let mut local_extra = vec![0x01, 0x00, 16, 0];
    local_extra.extend_from_slice(&size.to_le_bytes());
    local_extra.extend_from_slice(&size.to_le_bytes());
    let mut central_extra = local_extra.clone();
    central_extra[2] = 24;
    central_extra.extend_from_slice(&offset.to_le_bytes());
    #[allow(clippy::cast_possible_truncation)] // short names and extra fields
    let (name_len, local_len, central_len) = (
        name.len() as u16,
        local_extra.len() as u16,
        central_extra.len() as u16,
    );
    let mut local = 0x0403_4b50u32.to_le_bytes().to_vec();
    for v in [45u16, 0, 0, 0, 0x21] {
        local.extend_from_slice(&v.to_le_bytes()); // version, flags, stored, time, date
    }
    local.extend_from_slice(&crc.to_le_bytes());
    local.extend_from_slice(&u32::MAX.to_le_bytes());
    local.extend_from_slice(&u32::MAX.to_le_bytes());
    local.extend_from_slice(&name_len.to_le_bytes());
    local.extend_from_slice(&local_len.to_le_bytes());
    local.extend_from_slice(name.as_bytes());
    local.extend_from_slice(&local_extra);

    let mut central = 0x0201_4b50u32.to_le_bytes().to_vec();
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
    (local, central)
}

/// The ZIP64 end of central directory record and locator, then the classic end record.
fn end_records(count: u64, cd_size: u64, cd_offset: u64, eocd64: u64) -> Vec<u8> {
    let mut out = 0x0606_4b50u32.to_le_bytes().to_vec();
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

#[cfg(test)]
mod tests;
