//! The 3-byte RTDE package header and package type codes.
//!
//! Owns framing: `u16` size (big-endian, counting the header itself) followed by a `u8` type.
//! Invariant: a [`Frame`] returned by [`split_frame`] always covers exactly `size` bytes of the
//! input, with `3 <= size <= limit`.

use crate::error::DecodeError;

/// Length of the package header in bytes.
pub const HEADER_LEN: usize = 3;

/// The largest package this codec accepts by default: a 2048-byte name list plus its header and
/// frequency, or the largest data package of 64 six-vectors, fit well inside.
pub const DEFAULT_MAX_PACKAGE: usize = 4096;

/// RTDE package types (the header's type byte).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum PackageType {
    /// `V`: request protocol version.
    RequestProtocolVersion = b'V',
    /// `v`: get the controller (URControl) version.
    GetUrcontrolVersion = b'v',
    /// `M`: text message.
    TextMessage = b'M',
    /// `U`: data package.
    DataPackage = b'U',
    /// `O`: control package set-up of outputs.
    SetupOutputs = b'O',
    /// `I`: control package set-up of inputs.
    SetupInputs = b'I',
    /// `S`: start synchronisation.
    Start = b'S',
    /// `P`: pause synchronisation.
    Pause = b'P',
}

impl PackageType {
    /// Maps a type byte to a package type.
    pub fn from_byte(kind: u8) -> Result<PackageType, DecodeError> {
        Ok(match kind {
            b'V' => PackageType::RequestProtocolVersion,
            b'v' => PackageType::GetUrcontrolVersion,
            b'M' => PackageType::TextMessage,
            b'U' => PackageType::DataPackage,
            b'O' => PackageType::SetupOutputs,
            b'I' => PackageType::SetupInputs,
            b'S' => PackageType::Start,
            b'P' => PackageType::Pause,
            _ => return Err(DecodeError::UnknownType { kind }),
        })
    }

    /// A short name for messages.
    pub const fn name(self) -> &'static str {
        match self {
            PackageType::RequestProtocolVersion => "request protocol version",
            PackageType::GetUrcontrolVersion => "get controller version",
            PackageType::TextMessage => "text message",
            PackageType::DataPackage => "data",
            PackageType::SetupOutputs => "setup outputs",
            PackageType::SetupInputs => "setup inputs",
            PackageType::Start => "start",
            PackageType::Pause => "pause",
        }
    }
}

/// One complete package found at the front of a byte stream.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Frame<'a> {
    /// The package type.
    pub kind: PackageType,
    /// The bytes after the header.
    pub payload: &'a [u8],
    /// Bytes the whole package occupies (header included): drop these from the stream.
    pub len: usize,
}

/// Finds the package at the front of `stream`.
///
/// Returns `Ok(None)` while the stream holds less than one whole package, and an error as soon
/// as the header itself is invalid (a size below 3 or above `limit`, or an unknown type), so a
/// peer sending garbage is detected without waiting for more bytes.
pub fn split_frame(stream: &[u8], limit: usize) -> Result<Option<Frame<'_>>, DecodeError> {
    let Some(&[size_hi, size_lo, kind]) = stream.get(..HEADER_LEN) else {
        return Ok(None);
    };
    let size = u16::from_be_bytes([size_hi, size_lo]);
    if usize::from(size) < HEADER_LEN {
        return Err(DecodeError::SizeBelowHeader { size });
    }
    if usize::from(size) > limit {
        return Err(DecodeError::SizeAboveLimit { size, limit });
    }
    let kind = PackageType::from_byte(kind)?;
    let Some(payload) = stream.get(HEADER_LEN..usize::from(size)) else {
        return Ok(None);
    };
    Ok(Some(Frame {
        kind,
        payload,
        len: usize::from(size),
    }))
}
