//! The primitive command: which primitive to run next and its parameters.

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// The wire kind of a heartbeat: "vision is alive, no new decision". It carries no
/// primitive, is never refused and only refreshes the controller's vision-staleness watchdog.
pub const HEARTBEAT: u32 = 100;

/// The kinds of command, as the numbers carried in [`PrimitiveCommand::kind`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum CommandKind {
    /// Wall-guided scoop: `params = [delta, gamma, 0]`.
    WallGuidedScoop = 1,
    /// Align: `params = [delta, gamma, push_distance]`.
    Align = 2,
    /// Direct scoop: `params = [depth, 0, 0]`.
    DirectScoop = 3,
    /// The bowl is empty: no parameters.
    BowlDone = 4,
}

impl CommandKind {
    /// The kind for a wire number, `None` if unknown.
    pub fn from_wire(kind: u32) -> Option<CommandKind> {
        match kind {
            1 => Some(CommandKind::WallGuidedScoop),
            2 => Some(CommandKind::Align),
            3 => Some(CommandKind::DirectScoop),
            4 => Some(CommandKind::BowlDone),
            _ => None,
        }
    }
}

/// One primitive to run (vision -> controller).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct PrimitiveCommand {
    /// Sequence and timestamps (capture = the camera frame the decision came from).
    pub header: Header,
    /// A [`CommandKind`] number.
    pub kind: u32,
    /// Explicit padding (kept 0).
    pub reserved: u32,
    /// Parameters, metres and radians in the bowl frame (see [`CommandKind`]).
    pub params: [f64; 3],
}

impl PrimitiveCommand {
    /// A wall-guided scoop command.
    pub fn wall_guided_scoop(header: Header, delta: f64, gamma: f64) -> Self {
        Self::new(header, CommandKind::WallGuidedScoop, [delta, gamma, 0.0])
    }

    /// An align command.
    pub fn align(header: Header, delta: f64, gamma: f64, push_distance: f64) -> Self {
        Self::new(header, CommandKind::Align, [delta, gamma, push_distance])
    }

    /// A direct scoop command.
    pub fn direct_scoop(header: Header, depth: f64) -> Self {
        Self::new(header, CommandKind::DirectScoop, [depth, 0.0, 0.0])
    }

    /// The bowl-done command.
    pub fn bowl_done(header: Header) -> Self {
        Self::new(header, CommandKind::BowlDone, [0.0; 3])
    }

    /// A heartbeat (see [`HEARTBEAT`]).
    pub fn heartbeat(header: Header) -> Self {
        PrimitiveCommand {
            header,
            kind: HEARTBEAT,
            reserved: 0,
            params: [0.0; 3],
        }
    }

    /// A command of a known kind.
    pub fn new(header: Header, kind: CommandKind, params: [f64; 3]) -> Self {
        PrimitiveCommand {
            header,
            kind: kind as u32,
            reserved: 0,
            params,
        }
    }
}
