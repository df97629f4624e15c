//! Packages a client sends to the controller, decoded by the server and encoded by the client.
//!
//! Invariant: `decode(encode(m)) == m` for every message the codec can encode (tested by the
//! round-trip property test), and `decode` never panics on any input.

use crate::cursor::Reader;
use crate::error::{DecodeError, EncodeError};
use crate::header::PackageType;
use crate::package::{write_package, MAX_NAME_LIST};
use crate::text::TextMessage;
use crate::version::ProtocolVersion;

/// A package from client to controller, borrowing from the bytes it was decoded from.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ClientMessage<'a> {
    /// `V`: ask for a protocol version.
    RequestProtocolVersion {
        /// The version asked for.
        version: u16,
    },
    /// `v`: ask for the controller version.
    GetUrcontrolVersion,
    /// `M`: a text message for the controller's log.
    Text(TextMessage<'a>),
    /// `O`: set up the output recipe.
    SetupOutputs {
        /// Output frequency in Hz (absent in protocol v1).
        frequency: Option<f64>,
        /// Comma-joined variable names.
        names: &'a str,
    },
    /// `I`: set up an input recipe.
    SetupInputs {
        /// Comma-joined variable names.
        names: &'a str,
    },
    /// `S`: start synchronisation.
    Start,
    /// `P`: pause synchronisation.
    Pause,
    /// `U`: input data for a recipe.
    Data {
        /// The input recipe id.
        recipe_id: u8,
        /// The packed fields.
        payload: &'a [u8],
    },
}

fn names<'a>(bytes: &'a [u8], package: &'static str) -> Result<&'a str, DecodeError> {
    if bytes.len() > MAX_NAME_LIST {
        return Err(DecodeError::NameListTooLong {
            package,
            len: bytes.len(),
        });
    }
    std::str::from_utf8(bytes).map_err(|_| DecodeError::NotUtf8 {
        package,
        field: "variable names",
    })
}

fn empty(payload: &[u8], kind: PackageType) -> Result<(), DecodeError> {
    Reader::new(payload).finish(kind.name())
}

impl<'a> ClientMessage<'a> {
    /// The package type of this message.
    pub const fn kind(&self) -> PackageType {
        match self {
            ClientMessage::RequestProtocolVersion { .. } => PackageType::RequestProtocolVersion,
            ClientMessage::GetUrcontrolVersion => PackageType::GetUrcontrolVersion,
            ClientMessage::Text(_) => PackageType::TextMessage,
            ClientMessage::SetupOutputs { .. } => PackageType::SetupOutputs,
            ClientMessage::SetupInputs { .. } => PackageType::SetupInputs,
            ClientMessage::Start => PackageType::Start,
            ClientMessage::Pause => PackageType::Pause,
            ClientMessage::Data { .. } => PackageType::DataPackage,
        }
    }

    /// Decodes the payload of a package of type `kind` under protocol `v`.
    pub fn decode(
        kind: PackageType,
        payload: &'a [u8],
        v: ProtocolVersion,
    ) -> Result<Self, DecodeError> {
        let mut r = Reader::new(payload);
        let msg = match kind {
            PackageType::RequestProtocolVersion => {
                let version = r.u16()?;
                r.finish(kind.name())?;
                ClientMessage::RequestProtocolVersion { version }
            }
            PackageType::GetUrcontrolVersion => {
                empty(payload, kind)?;
                ClientMessage::GetUrcontrolVersion
            }
            PackageType::TextMessage => ClientMessage::Text(TextMessage::decode(payload, v)?),
            PackageType::SetupOutputs => {
                let frequency = match v {
                    ProtocolVersion::V1 => None,
                    ProtocolVersion::V2 => Some(r.f64()?),
                };
                let names = names(r.remaining(), kind.name())?;
                ClientMessage::SetupOutputs { frequency, names }
            }
            PackageType::SetupInputs => ClientMessage::SetupInputs {
                names: names(payload, kind.name())?,
            },
            PackageType::Start => {
                empty(payload, kind)?;
                ClientMessage::Start
            }
            PackageType::Pause => {
                empty(payload, kind)?;
                ClientMessage::Pause
            }
            PackageType::DataPackage => {
                let recipe_id = r.u8()?;
                ClientMessage::Data {
                    recipe_id,
                    payload: r.remaining(),
                }
            }
        };
        Ok(msg)
    }

    /// Encodes the whole package (header included) into `out`; returns its length.
    pub fn encode(&self, out: &mut [u8], v: ProtocolVersion) -> Result<usize, EncodeError> {
        write_package(out, self.kind(), |w| match *self {
            ClientMessage::RequestProtocolVersion { version } => w.u16(version),
            ClientMessage::GetUrcontrolVersion | ClientMessage::Start | ClientMessage::Pause => {
                Ok(())
            }
            ClientMessage::Text(t) => t.encode(w, v),
            ClientMessage::SetupOutputs { frequency, names } => {
                if v == ProtocolVersion::V2 {
                    w.f64(frequency.unwrap_or(125.0))?;
                }
                w.bytes(names.as_bytes())
            }
            ClientMessage::SetupInputs { names } => w.bytes(names.as_bytes()),
            ClientMessage::Data { recipe_id, payload } => {
                w.u8(recipe_id)?;
                w.bytes(payload)
            }
        })
    }
}
