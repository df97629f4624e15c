//! A fixed-capacity receive buffer that reassembles packages from a byte stream.
//!
//! The caller reads socket bytes into [`StreamBuffer::spare`], commits them, then takes whole
//! packages with [`StreamBuffer::peek`] and [`StreamBuffer::consume`]. The storage is allocated
//! once at construction; nothing after that allocates.
//! Invariant: `start <= end <= buf.len()`; bytes `start..end` are received and not consumed.

use crate::error::DecodeError;
use crate::header::{split_frame, Frame};

/// Reassembly buffer for one connection.
#[derive(Debug)]
pub struct StreamBuffer {
    buf: Box<[u8]>,
    start: usize,
    end: usize,
    limit: usize,
}

impl StreamBuffer {
    /// A buffer of `capacity` bytes that accepts packages of at most `limit` bytes
    /// (`capacity` is raised to `2 * limit` so a whole package always fits).
    pub fn new(capacity: usize, limit: usize) -> StreamBuffer {
        StreamBuffer {
            buf: vec![0u8; capacity.max(2 * limit)].into_boxed_slice(),
            start: 0,
            end: 0,
            limit,
        }
    }

    /// Free space to read into. Compacts first when the free tail is smaller than one package.
    pub fn spare(&mut self) -> &mut [u8] {
        if self.buf.len() - self.end < self.limit {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        self.buf.get_mut(self.end..).unwrap_or_default()
    }

    /// Marks `n` bytes of [`StreamBuffer::spare`] as received.
    pub fn commit(&mut self, n: usize) {
        self.end = (self.end + n).min(self.buf.len());
    }

    /// The package at the front, if a whole one has arrived.
    pub fn peek(&self) -> Result<Option<Frame<'_>>, DecodeError> {
        split_frame(self.pending(), self.limit)
    }

    /// Drops `n` bytes from the front (the `len` of the frame just handled).
    pub fn consume(&mut self, n: usize) {
        self.start = (self.start + n).min(self.end);
        if self.start == self.end {
            self.start = 0;
            self.end = 0;
        }
    }

    /// Bytes received and not consumed.
    pub fn pending(&self) -> &[u8] {
        self.buf.get(self.start..self.end).unwrap_or_default()
    }

    /// Drops everything received.
    pub fn clear(&mut self) {
        self.start = 0;
        self.end = 0;
    }
}
