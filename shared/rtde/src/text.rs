//! The text message package (`M`), in both protocol versions.
//!
//! v2: `u8` message length, message, `u8` source length, source, `u8` level.
//! v1: `u8` level, then the message to the end of the package (no source).

use crate::cursor::{Reader, Writer};
use crate::error::{DecodeError, EncodeError};
use crate::version::ProtocolVersion;

/// Severity of a text message.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum MessageLevel {
    /// 0: an exception.
    Exception,
    /// 1: an error.
    Error,
    /// 2: a warning.
    Warning,
    /// 3: information.
    Info,
}

impl MessageLevel {
    /// The level's byte.
    pub const fn byte(self) -> u8 {
        match self {
            MessageLevel::Exception => 0,
            MessageLevel::Error => 1,
            MessageLevel::Warning => 2,
            MessageLevel::Info => 3,
        }
    }

    /// The level with this byte.
    pub fn from_byte(b: u8) -> Result<MessageLevel, DecodeError> {
        Ok(match b {
            0 => MessageLevel::Exception,
            1 => MessageLevel::Error,
            2 => MessageLevel::Warning,
            3 => MessageLevel::Info,
            other => return Err(DecodeError::BadLevel(other)),
        })
    }
}

/// A text message, borrowing its text from the package.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct TextMessage<'a> {
    /// The message.
    pub message: &'a str,
    /// Who sent it (empty in protocol v1).
    pub source: &'a str,
    /// Its severity.
    pub level: MessageLevel,
}

const PACKAGE: &str = "text message";

fn utf8<'a>(bytes: &'a [u8], field: &'static str) -> Result<&'a str, DecodeError> {
    std::str::from_utf8(bytes).map_err(|_| DecodeError::NotUtf8 {
        package: PACKAGE,
        field,
    })
}

impl<'a> TextMessage<'a> {
    pub(crate) fn decode(payload: &'a [u8], v: ProtocolVersion) -> Result<Self, DecodeError> {
        let mut r = Reader::new(payload);
        match v {
            ProtocolVersion::V1 => {
                let level = MessageLevel::from_byte(r.u8()?)?;
                let message = utf8(r.remaining(), "message")?;
                Ok(TextMessage {
                    message,
                    source: "",
                    level,
                })
            }
            ProtocolVersion::V2 => {
                let len = usize::from(r.u8()?);
                let message = utf8(r.take(len)?, "message")?;
                let len = usize::from(r.u8()?);
                let source = utf8(r.take(len)?, "source")?;
                let level = MessageLevel::from_byte(r.u8()?)?;
                r.finish(PACKAGE)?;
                Ok(TextMessage {
                    message,
                    source,
                    level,
                })
            }
        }
    }

    pub(crate) fn encode(&self, w: &mut Writer<'_>, v: ProtocolVersion) -> Result<(), EncodeError> {
        match v {
            ProtocolVersion::V1 => {
                w.u8(self.level.byte())?;
                w.bytes(self.message.as_bytes())
            }
            ProtocolVersion::V2 => {
                short_text(w, self.message, "message")?;
                short_text(w, self.source, "source")?;
                w.u8(self.level.byte())
            }
        }
    }
}

fn short_text(w: &mut Writer<'_>, text: &str, field: &'static str) -> Result<(), EncodeError> {
    let len = u8::try_from(text.len()).map_err(|_| EncodeError::TextTooLong {
        field,
        len: text.len(),
    })?;
    w.u8(len)?;
    w.bytes(text.as_bytes())
}

/// Cuts `text` to at most 255 bytes on a character boundary, so it fits a v2 text field.
pub fn clip_to_field(text: &str) -> &str {
    let mut end = text.len().min(255);
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    text.get(..end).unwrap_or("")
}
