//! The input under the CSV reader of a batch, bounded per record.

use std::io::Read;

use super::{MAX_RECORD_BYTES, READ_BUFFER_BYTES};

/// Why the reader stopped: a record beyond [`MAX_RECORD_BYTES`].
#[derive(Debug)]
pub(crate) struct RecordTooLong;

impl std::fmt::Display for RecordTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a record longer than {} KiB", MAX_RECORD_BYTES / 1024)
    }
}

impl std::error::Error for RecordTooLong {}

/// The input under the CSV reader: counts the bytes it delivers, refuses to deliver more than
/// a record's bound past the start of the record being read, and keeps the last chunk so
/// the byte ending a record can be looked at (for its line number).
pub(crate) struct BoundedReader<R> {
    inner: R,
    delivered: u64,
    pub(crate) record_start: u64,
    chunk: Vec<u8>,
    chunk_start: u64,
    before_chunk: Option<u8>,
}

impl<R: Read> BoundedReader<R> {
    pub(crate) fn new(inner: R) -> Self {
        Self {
            inner,
            delivered: 0,
            record_start: 0,
            chunk: Vec::with_capacity(READ_BUFFER_BYTES),
            chunk_start: 0,
            before_chunk: None,
        }
    }

    /// The byte at `offset`, if still held (the reader's last chunk and the byte before it).
    pub(super) fn byte_at(&self, offset: u64) -> Option<u8> {
        if offset >= self.chunk_start {
            let i = usize::try_from(offset - self.chunk_start).ok()?;
            self.chunk.get(i).copied()
        } else if offset + 1 == self.chunk_start {
            self.before_chunk
        } else {
            None
        }
    }
}

impl<R: Read> Read for BoundedReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.delivered - self.record_start > MAX_RECORD_BYTES {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                RecordTooLong,
            ));
        }
        let n = self.inner.read(buf)?;
        if n > 0 {
            self.before_chunk = self.chunk.last().copied().or(self.before_chunk);
            self.chunk.clear();
            self.chunk.extend_from_slice(&buf[..n]);
            self.chunk_start = self.delivered;
            self.delivered += n as u64;
        }
        Ok(n)
    }
}

/// Whether a CSV error is the bound of [`BoundedReader`].
pub(super) fn too_long(error: &csv::Error) -> bool {
    match error.kind() {
        csv::ErrorKind::Io(e) => e
            .get_ref()
            .is_some_and(<dyn std::error::Error + Send + Sync>::is::<RecordTooLong>),
        _ => false,
    }
}
