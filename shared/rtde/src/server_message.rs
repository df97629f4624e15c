//! Packages the controller sends to a client, encoded by the server and decoded by the client.
//!
//! Invariant: `decode(encode(m)) == m` for every message the codec can encode, and `decode`
//! never panics on any input.

use crate::cursor::Reader;
use crate::error::{DecodeError, EncodeError};
use crate::header::PackageType;
use crate::package::write_package;
use crate::text::TextMessage;
use crate::version::{ControllerVersion, ProtocolVersion};

/// A package from controller to client, borrowing from the bytes it was decoded from.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ServerMessage<'a> {
    /// `V` reply: whether the requested protocol version was accepted.
    ProtocolVersionAccepted(bool),
    /// `v` reply.
    UrcontrolVersion(ControllerVersion),
    /// `M`: a text message (an error, a warning or information).
    Text(TextMessage<'a>),
    /// `O` reply: the output recipe id (v2 only) and the comma-joined types, where an unknown
    /// name reads `NOT_FOUND`.
    SetupOutputs {
        /// The output recipe id (absent in protocol v1).
        recipe_id: Option<u8>,
        /// Comma-joined types, one per requested name.
        types: &'a str,
    },
    /// `I` reply: the input recipe id (0 on failure) and the comma-joined types, where an
    /// unknown name reads `NOT_FOUND` and one another client writes reads `IN_USE`.
    SetupInputs {
        /// The input recipe id.
        recipe_id: u8,
        /// Comma-joined types.
        types: &'a str,
    },
    /// `S` reply.
    Start(bool),
    /// `P` reply.
    Pause(bool),
    /// `U`: output data.
    Data {
        /// The output recipe id (absent in protocol v1).
        recipe_id: Option<u8>,
        /// The packed fields.
        payload: &'a [u8],
    },
}

fn types<'a>(bytes: &'a [u8], package: &'static str) -> Result<&'a str, DecodeError> {
    std::str::from_utf8(bytes).map_err(|_| DecodeError::NotUtf8 {
        package,
        field: "variable types",
    })
}

fn flag(r: &mut Reader<'_>, kind: PackageType) -> Result<bool, DecodeError> {
    let b = r.u8()?;
    r.finish(kind.name())?;
    Ok(b != 0)
}

impl<'a> ServerMessage<'a> {
    /// The package type of this message.
    pub const fn kind(&self) -> PackageType {
        match self {
            ServerMessage::ProtocolVersionAccepted(_) => PackageType::RequestProtocolVersion,
            ServerMessage::UrcontrolVersion(_) => PackageType::GetUrcontrolVersion,
            ServerMessage::Text(_) => PackageType::TextMessage,
            ServerMessage::SetupOutputs { .. } => PackageType::SetupOutputs,
            ServerMessage::SetupInputs { .. } => PackageType::SetupInputs,
            ServerMessage::Start(_) => PackageType::Start,
            ServerMessage::Pause(_) => PackageType::Pause,
            ServerMessage::Data { .. } => PackageType::DataPackage,
        }
    }

    /// Decodes the payload of a package of type `kind` under protocol `v`.
    pub fn decode(
        kind: PackageType,
        payload: &'a [u8],
        v: ProtocolVersion,
    ) -> Result<Self, DecodeError> {
        let mut r = Reader::new(payload);
        let v2 = v == ProtocolVersion::V2;
        let msg = match kind {
            PackageType::RequestProtocolVersion => {
                ServerMessage::ProtocolVersionAccepted(flag(&mut r, kind)?)
            }
            PackageType::GetUrcontrolVersion => {
                let version = ControllerVersion {
                    major: r.u32()?,
                    minor: r.u32()?,
                    bugfix: r.u32()?,
                    build: r.u32()?,
                };
                r.finish(kind.name())?;
                ServerMessage::UrcontrolVersion(version)
            }
            PackageType::TextMessage => ServerMessage::Text(TextMessage::decode(payload, v)?),
            PackageType::SetupOutputs => {
                let recipe_id = if v2 { Some(r.u8()?) } else { None };
                ServerMessage::SetupOutputs {
                    recipe_id,
                    types: types(r.remaining(), kind.name())?,
                }
            }
            PackageType::SetupInputs => {
                let recipe_id = r.u8()?;
                ServerMessage::SetupInputs {
                    recipe_id,
                    types: types(r.remaining(), kind.name())?,
                }
            }
            PackageType::Start => ServerMessage::Start(flag(&mut r, kind)?),
            PackageType::Pause => ServerMessage::Pause(flag(&mut r, kind)?),
            PackageType::DataPackage => {
                let recipe_id = if v2 { Some(r.u8()?) } else { None };
                ServerMessage::Data {
                    recipe_id,
                    payload: r.remaining(),
                }
            }
        };
        Ok(msg)
    }

    /// Encodes the whole package (header included) into `out`; returns its length.
    pub fn encode(&self, out: &mut [u8], v: ProtocolVersion) -> Result<usize, EncodeError> {
        let v2 = v == ProtocolVersion::V2;
        write_package(out, self.kind(), |w| match *self {
            ServerMessage::ProtocolVersionAccepted(b)
            | ServerMessage::Start(b)
            | ServerMessage::Pause(b) => w.u8(u8::from(b)),
            ServerMessage::UrcontrolVersion(c) => {
                w.u32(c.major)?;
                w.u32(c.minor)?;
                w.u32(c.bugfix)?;
                w.u32(c.build)
            }
            ServerMessage::Text(t) => t.encode(w, v),
            ServerMessage::SetupOutputs { recipe_id, types } => {
                if v2 {
                    w.u8(recipe_id.unwrap_or(1))?;
                }
                w.bytes(types.as_bytes())
            }
            ServerMessage::SetupInputs { recipe_id, types } => {
                w.u8(recipe_id)?;
                w.bytes(types.as_bytes())
            }
            ServerMessage::Data { recipe_id, payload } => {
                if v2 {
                    w.u8(recipe_id.unwrap_or(1))?;
                }
                w.bytes(payload)
            }
        })
    }
}
