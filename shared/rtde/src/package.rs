//! Writing one whole package (header + body) into a caller-owned buffer.

use crate::cursor::Writer;
use crate::error::EncodeError;
use crate::header::{PackageType, HEADER_LEN};

/// Writes the header for `kind`, lets `body` write the payload, then patches the size.
/// Returns the package's length in bytes.
pub(crate) fn write_package(
    out: &mut [u8],
    kind: PackageType,
    body: impl FnOnce(&mut Writer<'_>) -> Result<(), EncodeError>,
) -> Result<usize, EncodeError> {
    let mut w = Writer::new(out);
    w.u16(0)?;
    w.u8(kind as u8)?;
    body(&mut w)?;
    let len = w.len();
    let size = u16::try_from(len).map_err(|_| EncodeError::TooLarge {
        len,
        limit: usize::from(u16::MAX),
    })?;
    debug_assert!(len >= HEADER_LEN);
    w.patch_u16(0, size)?;
    Ok(len)
}

/// The largest variable-name list the controller accepts, in bytes.
pub const MAX_NAME_LIST: usize = 2048;

/// Splits a comma-joined variable list. A trailing comma (which ur_rtde sends) adds no name.
pub fn split_names(list: &str) -> impl Iterator<Item = &str> {
    let trimmed = list.strip_suffix(',').unwrap_or(list);
    let empty = trimmed.is_empty();
    trimmed.split(',').filter(move |_| !empty)
}
