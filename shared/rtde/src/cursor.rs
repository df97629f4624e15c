//! Bounds-checked big-endian readers and writers over caller-owned slices.
//!
//! Invariant: no method indexes out of bounds or panics; running off the end is an error that
//! says how many bytes were wanted and how many were left.

use crate::error::{DecodeError, EncodeError};

/// Reads big-endian values from a byte slice, front to back.
#[derive(Debug)]
pub(crate) struct Reader<'a> {
    rest: &'a [u8],
}

impl<'a> Reader<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Reader { rest: bytes }
    }

    /// Bytes not read yet.
    pub(crate) fn remaining(&self) -> &'a [u8] {
        self.rest
    }

    pub(crate) fn take(&mut self, n: usize) -> Result<&'a [u8], DecodeError> {
        if self.rest.len() < n {
            return Err(DecodeError::Truncated {
                wanted: n,
                left: self.rest.len(),
            });
        }
        let (head, tail) = self.rest.split_at(n);
        self.rest = tail;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], DecodeError> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }

    pub(crate) fn u8(&mut self) -> Result<u8, DecodeError> {
        Ok(u8::from_be_bytes(self.array()?))
    }
    pub(crate) fn u16(&mut self) -> Result<u16, DecodeError> {
        Ok(u16::from_be_bytes(self.array()?))
    }
    pub(crate) fn u32(&mut self) -> Result<u32, DecodeError> {
        Ok(u32::from_be_bytes(self.array()?))
    }
    pub(crate) fn u64(&mut self) -> Result<u64, DecodeError> {
        Ok(u64::from_be_bytes(self.array()?))
    }
    pub(crate) fn i32(&mut self) -> Result<i32, DecodeError> {
        Ok(i32::from_be_bytes(self.array()?))
    }
    pub(crate) fn f64(&mut self) -> Result<f64, DecodeError> {
        Ok(f64::from_be_bytes(self.array()?))
    }

    /// Fails unless every byte has been read.
    pub(crate) fn finish(&self, what: &'static str) -> Result<(), DecodeError> {
        if self.rest.is_empty() {
            Ok(())
        } else {
            Err(DecodeError::TrailingBytes {
                package: what,
                extra: self.rest.len(),
            })
        }
    }
}

/// Writes big-endian values into a byte slice, front to back.
#[derive(Debug)]
pub(crate) struct Writer<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl<'a> Writer<'a> {
    pub(crate) fn new(buf: &'a mut [u8]) -> Self {
        Writer { buf, len: 0 }
    }

    pub(crate) fn len(&self) -> usize {
        self.len
    }

    pub(crate) fn bytes(&mut self, src: &[u8]) -> Result<(), EncodeError> {
        let capacity = self.buf.len();
        let dst = self.buf.get_mut(self.len..self.len + src.len()).ok_or(
            EncodeError::BufferTooSmall {
                needed: self.len + src.len(),
                capacity,
            },
        )?;
        dst.copy_from_slice(src);
        self.len += src.len();
        Ok(())
    }

    /// Overwrites two bytes already written at `at` (used to patch the package size).
    pub(crate) fn patch_u16(&mut self, at: usize, value: u16) -> Result<(), EncodeError> {
        let capacity = self.buf.len();
        let dst = self
            .buf
            .get_mut(at..at + 2)
            .ok_or(EncodeError::BufferTooSmall {
                needed: at + 2,
                capacity,
            })?;
        dst.copy_from_slice(&value.to_be_bytes());
        Ok(())
    }

    pub(crate) fn u8(&mut self, v: u8) -> Result<(), EncodeError> {
        self.bytes(&[v])
    }
    pub(crate) fn u16(&mut self, v: u16) -> Result<(), EncodeError> {
        self.bytes(&v.to_be_bytes())
    }
    pub(crate) fn u32(&mut self, v: u32) -> Result<(), EncodeError> {
        self.bytes(&v.to_be_bytes())
    }
    pub(crate) fn u64(&mut self, v: u64) -> Result<(), EncodeError> {
        self.bytes(&v.to_be_bytes())
    }
    pub(crate) fn i32(&mut self, v: i32) -> Result<(), EncodeError> {
        self.bytes(&v.to_be_bytes())
    }
    pub(crate) fn f64(&mut self, v: f64) -> Result<(), EncodeError> {
        self.bytes(&v.to_be_bytes())
    }
}
