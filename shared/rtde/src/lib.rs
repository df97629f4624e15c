//! Sans-IO codec for Universal Robots' Real-Time Data Exchange (RTDE), protocol v2 with the v1
//! fallback, shared by LAVA's controller (client side) and `lava-sim` (server side).
//!
//! This crate owns the bytes: package framing ([`header`]), the message of every package type
//! in each direction ([`ClientMessage`], [`ServerMessage`], [`TextMessage`]), field types and
//! values ([`FieldType`], [`Value`]), recipes ([`Recipe`]) and the controller's real
//! name->type table ([`variables`]). It does no I/O: bytes in, messages out; messages in, bytes
//! into caller-owned buffers. After set-up, decoding and encoding data packages allocates
//! nothing.
//!
//! Wire format (all big-endian): `u16 size` (header included), `u8 type`, payload.
//!
//! | type | client -> controller | controller -> client |
//! |---|---|---|
//! | `V` 86 | `u16` version | `u8` accepted |
//! | `v` 118 | (empty) | `u32` major, minor, bugfix, build |
//! | `M` 77 | text message | text message |
//! | `O` 79 | v2: `f64` frequency; names | v2: `u8` recipe id; types |
//! | `I` 73 | names | `u8` recipe id; types |
//! | `S` 83 / `P` 80 | (empty) | `u8` accepted |
//! | `U` 85 | `u8` recipe id; fields | v2: `u8` recipe id; fields |
//!
//! Beside the codec: [`client_session`], the client side of a connection as a sans-IO state
//! machine (handshake with `now`-driven timeouts, then newest-state reads and input packages);
//! [`register_protocol`], the command/state register protocol between a
//! client and the control program on the controller (ur_rtde's numbering, LAVA's program
//! header), and [`robot_modes`], the controller's mode numbers.
//!
//! Names and types are comma-joined ASCII; an unknown name reads `NOT_FOUND`, an input
//! another client writes reads `IN_USE`. Name lists are at most 2048 bytes.

pub mod client_message;
pub mod client_session;
mod cursor;
pub mod error;
pub mod field;
pub mod fuzz;
pub mod header;
mod package;
pub mod recipe;
pub mod register_protocol;
pub mod robot_modes;
pub mod server_message;
pub mod stream;
pub mod text;
pub mod variables;
pub mod version;

pub use client_message::ClientMessage;
pub use client_session::{ClientSession, SessionConfig, SessionEvent};
pub use error::{DecodeError, EncodeError, RecipeError};
pub use field::{FieldType, Value};
pub use header::{split_frame, Frame, PackageType, DEFAULT_MAX_PACKAGE, HEADER_LEN};
pub use package::{split_names, MAX_NAME_LIST};
pub use recipe::Recipe;
pub use server_message::ServerMessage;
pub use stream::StreamBuffer;
pub use text::{clip_to_field, MessageLevel, TextMessage};
pub use version::{ControllerVersion, ProtocolVersion};
