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
    /// The Fixed Trajectory Scooping baseline's one predefined scoop: no parameters.
    FixedScoop = 5,
}

impl CommandKind {
    /// The kind for a wire number, `None` if unknown.
    pub fn from_wire(kind: u32) -> Option<CommandKind> {
        match kind {
            1 => Some(CommandKind::WallGuidedScoop),
            2 => Some(CommandKind::Align),
            3 => Some(CommandKind::DirectScoop),
            4 => Some(CommandKind::BowlDone),
            5 => Some(CommandKind::FixedScoop),
            _ => None,
        }
    }
}

/// [`PrimitiveCommand::flags`] bit: `bowl` holds the bowl pose vision observed.
pub const FLAG_BOWL_POSE: u32 = 1;

/// [`PrimitiveCommand::flags`] bit: the bite is loose pieces (jelly cubes) that roll on the
/// dish and off a heap of them; the controller lifts and carries it tipped back further
/// (`executor.loose_carry_tilt`).
pub const FLAG_LOOSE_BITE: u32 = 2;

/// [`PrimitiveCommand::flags`] bit: the primitive must run slower, for its target is a chunk
/// that breaks when the dish presses it fast (tofu), or the bowl is filled so near its rim that
/// a fast stroke's wave spills over it; the controller runs the primitive slower
/// (`executor.fragile_slow_down` stretches its demonstrated timing).
pub const FLAG_FRAGILE: u32 = 4;

/// [`PrimitiveCommand::flags`] bit: the bite is loose food that slides or rolls off the dish
/// when it is shaken (grains, liquid, paste, jelly cubes); the controller lifts and carries it
/// at `executor.gentle_carry_acceleration` instead of `carry_acceleration`.
pub const FLAG_GENTLE_CARRY: u32 = 8;

/// Every [`PrimitiveCommand::flags`] bit a command may carry.
pub const KNOWN_FLAGS: u32 = FLAG_BOWL_POSE | FLAG_LOOSE_BITE | FLAG_FRAGILE | FLAG_GENTLE_CARRY;

/// One primitive to run (vision -> controller).
///
/// The parameters are in the bowl frame (origin at the inner bottom centre, z up, x along the
/// bowl's yaw); `bowl` says where that frame is in the robot base frame, as vision saw it in
/// the frame the decision came from. `lava-vision` always sets it; a command without it (a
/// test publisher) is planned around the workcell's nominal bowl.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct PrimitiveCommand {
    /// Sequence and timestamps (capture = the camera frame the decision came from).
    pub header: Header,
    /// A [`CommandKind`] number.
    pub kind: u32,
    /// Flags: [`FLAG_BOWL_POSE`], [`FLAG_LOOSE_BITE`], [`FLAG_FRAGILE`], [`FLAG_GENTLE_CARRY`];
    /// other bits 0.
    pub flags: u32,
    /// Parameters, metres and radians in the bowl frame (see [`CommandKind`]).
    pub params: [f64; 3],
    /// Bowl pose in the base frame: x, y, z of the inner bottom centre (m), yaw (rad); valid
    /// when `flags & FLAG_BOWL_POSE`.
    pub bowl: [f64; 4],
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

    /// The fixed-scoop command (the FTS baseline).
    pub fn fixed_scoop(header: Header) -> Self {
        Self::new(header, CommandKind::FixedScoop, [0.0; 3])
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
            ..PrimitiveCommand::default()
        }
    }

    /// A command of a known kind (no bowl pose).
    pub fn new(header: Header, kind: CommandKind, params: [f64; 3]) -> Self {
        PrimitiveCommand {
            header,
            kind: kind as u32,
            params,
            ..PrimitiveCommand::default()
        }
    }

    /// The same command with the bowl pose vision observed (x, y, z, yaw in the base frame).
    pub fn in_bowl(mut self, bowl: [f64; 4]) -> Self {
        self.bowl = bowl;
        self.flags |= FLAG_BOWL_POSE;
        self
    }

    /// The same command flagged a loose bite ([`FLAG_LOOSE_BITE`]).
    pub fn loose_bite(mut self) -> Self {
        self.flags |= FLAG_LOOSE_BITE;
        self
    }

    /// Whether the command is flagged a loose bite ([`FLAG_LOOSE_BITE`]).
    pub fn is_loose_bite(&self) -> bool {
        self.flags & FLAG_LOOSE_BITE != 0
    }

    /// The same command flagged for a gentle carry ([`FLAG_GENTLE_CARRY`]).
    pub fn gentle_carry(mut self) -> Self {
        self.flags |= FLAG_GENTLE_CARRY;
        self
    }

    /// Whether the command is flagged for a gentle carry ([`FLAG_GENTLE_CARRY`]).
    pub fn is_gentle_carry(&self) -> bool {
        self.flags & FLAG_GENTLE_CARRY != 0
    }

    /// The same command flagged fragile ([`FLAG_FRAGILE`]).
    pub fn fragile(mut self) -> Self {
        self.flags |= FLAG_FRAGILE;
        self
    }

    /// Whether the command is flagged fragile ([`FLAG_FRAGILE`]).
    pub fn is_fragile(&self) -> bool {
        self.flags & FLAG_FRAGILE != 0
    }

    /// The bowl pose, if the command carries one.
    pub fn bowl_pose(&self) -> Option<[f64; 4]> {
        (self.flags & FLAG_BOWL_POSE != 0).then_some(self.bowl)
    }
}
