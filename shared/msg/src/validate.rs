//! Validation of a received [`PrimitiveCommand`]: a command is either a [`ValidCommand`] or
//! refused with a typed [`CommandRefusal`].

use crate::command::{CommandKind, PrimitiveCommand};
use thiserror::Error;

/// Why a command was refused; the number goes into [`crate::ControllerStatus::refusal`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[repr(u32)]
pub enum CommandRefusal {
    /// A parameter is NaN or infinite.
    #[error("a parameter is not finite")]
    NotFinite = 1,
    /// A parameter is outside its range.
    #[error("a parameter is out of range")]
    OutOfRange = 2,
    /// The kind number is unknown.
    #[error("unknown command kind")]
    UnknownKind = 3,
    /// Captured too long ago (or in the future).
    #[error("the command is stale")]
    Stale = 4,
    /// The sequence number is 0 or not newer than the last one seen.
    #[error("sequence number not newer than the last command")]
    OldSequence = 5,
    /// The planner could not plan it.
    #[error("the planner refused the primitive")]
    PlanFailed = 6,
    /// The bowl pose is not finite or outside the workcell's bowl region.
    #[error("the bowl pose is outside the workcell's bowl region")]
    BowlOutsideRegion = 7,
    /// Unknown flag bits are set.
    #[error("unknown flag bits are set")]
    UnknownFlags = 8,
    /// The operator paused the meal: no command is started until it is resumed.
    #[error("the meal is paused by the operator")]
    Paused = 9,
}

impl CommandRefusal {
    /// The refusal for a wire number.
    pub fn from_wire(v: u32) -> Option<CommandRefusal> {
        use CommandRefusal::*;
        [
            NotFinite,
            OutOfRange,
            UnknownKind,
            Stale,
            OldSequence,
            PlanFailed,
            BowlOutsideRegion,
            UnknownFlags,
            Paused,
        ]
        .into_iter()
        .find(|r| *r as u32 == v)
    }
}

/// Parameter ranges and the staleness bound a command is checked against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandLimits {
    /// Largest target distance from the bowl centre, m.
    pub max_delta: f64,
    /// Largest |gamma|, rad.
    pub max_abs_gamma: f64,
    /// Largest push distance, m.
    pub max_push: f64,
    /// Largest food depth, m.
    pub max_depth: f64,
    /// Oldest capture accepted, ns before now.
    pub max_age_ns: u64,
    /// Where a command's bowl may be: x min, y min, x max, y max (m, base frame).
    pub bowl_region: [f64; 4],
    /// The bowl plane's height (m) and the largest |z - height| accepted (m).
    pub bowl_plane: [f64; 2],
}

impl Default for CommandLimits {
    fn default() -> Self {
        CommandLimits {
            max_delta: 0.1,
            max_abs_gamma: 2.0 * std::f64::consts::PI,
            max_push: 0.1,
            max_depth: 0.1,
            max_age_ns: 2_000_000_000,
            bowl_region: [-2.0, -2.0, 2.0, 2.0],
            bowl_plane: [0.0, 2.0],
        }
    }
}

impl CommandLimits {
    /// Whether a bowl pose is finite and inside the bowl region.
    pub fn bowl_ok(&self, bowl: &[f64; 4]) -> bool {
        let [x0, y0, x1, y1] = self.bowl_region;
        let [z, tol] = self.bowl_plane;
        bowl.iter().all(|v| v.is_finite())
            && (x0..=x1).contains(&bowl[0])
            && (y0..=y1).contains(&bowl[1])
            && (bowl[2] - z).abs() <= tol
            && bowl[3].abs() <= 2.0 * std::f64::consts::PI
    }
}

/// A command that passed validation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidCommand {
    /// Its sequence number.
    pub sequence: u64,
    /// Its kind.
    pub kind: CommandKind,
    /// Its parameters.
    pub params: [f64; 3],
    /// The bowl pose it carried (checked), if any.
    pub bowl: Option<[f64; 4]>,
    /// Flagged a loose bite (`FLAG_LOOSE_BITE`).
    pub loose_bite: bool,
    /// Flagged fragile (`FLAG_FRAGILE`).
    pub fragile: bool,
    /// Flagged for a gentle carry (`FLAG_GENTLE_CARRY`).
    pub gentle_carry: bool,
}

/// Checks `cmd` at `now_ns` against `limits`; `last_sequence` is the newest sequence number
/// already seen (0: none). Allocates nothing.
pub fn validate_command(
    cmd: &PrimitiveCommand,
    now_ns: u64,
    last_sequence: u64,
    limits: &CommandLimits,
) -> Result<ValidCommand, CommandRefusal> {
    let kind = CommandKind::from_wire(cmd.kind).ok_or(CommandRefusal::UnknownKind)?;
    if cmd.header.sequence == 0 || cmd.header.sequence <= last_sequence {
        return Err(CommandRefusal::OldSequence);
    }
    let age = now_ns.checked_sub(cmd.header.capture_ns);
    match age {
        Some(a) if a <= limits.max_age_ns => {}
        // A capture from the future by more than a millisecond is as suspect as an old one.
        None if cmd.header.capture_ns - now_ns <= 1_000_000 => {}
        _ => return Err(CommandRefusal::Stale),
    }
    let used = match kind {
        CommandKind::WallGuidedScoop => 2,
        CommandKind::Align => 3,
        CommandKind::DirectScoop => 1,
        CommandKind::BowlDone | CommandKind::FixedScoop => 0,
    };
    let params = cmd.params;
    if params.iter().take(used).any(|p| !p.is_finite()) {
        return Err(CommandRefusal::NotFinite);
    }
    let within = |v: f64, lo: f64, hi: f64| (lo..=hi).contains(&v);
    let ok = match kind {
        CommandKind::WallGuidedScoop => {
            within(params[0], 0.0, limits.max_delta)
                && within(params[1], -limits.max_abs_gamma, limits.max_abs_gamma)
        }
        CommandKind::Align => {
            within(params[0], 0.0, limits.max_delta)
                && within(params[1], -limits.max_abs_gamma, limits.max_abs_gamma)
                && within(params[2], 0.0, limits.max_push)
        }
        CommandKind::DirectScoop => within(params[0], 0.0, limits.max_depth),
        CommandKind::BowlDone | CommandKind::FixedScoop => true,
    };
    if !ok {
        return Err(CommandRefusal::OutOfRange);
    }
    if cmd.flags & !crate::command::KNOWN_FLAGS != 0 {
        return Err(CommandRefusal::UnknownFlags);
    }
    let bowl = cmd.bowl_pose();
    if bowl.is_some_and(|b| !limits.bowl_ok(&b)) {
        return Err(CommandRefusal::BowlOutsideRegion);
    }
    Ok(ValidCommand {
        sequence: cmd.header.sequence,
        kind,
        params,
        bowl,
        loose_bite: cmd.is_loose_bite(),
        fragile: cmd.is_fragile(),
        gentle_carry: cmd.is_gentle_carry(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::header::Header;

    const NOW: u64 = 10_000_000_000;

    fn h(seq: u64, capture: u64) -> Header {
        Header {
            sequence: seq,
            capture_ns: capture,
            publish_ns: capture,
        }
    }

    fn check(cmd: &PrimitiveCommand) -> Result<ValidCommand, CommandRefusal> {
        validate_command(cmd, NOW, 3, &CommandLimits::default())
    }

    #[test]
    fn good_commands_pass() {
        let cmds = [
            PrimitiveCommand::wall_guided_scoop(h(4, NOW), 0.03, 1.0),
            PrimitiveCommand::align(h(4, NOW - 1_000), 0.03, -1.0, 0.02),
            PrimitiveCommand::direct_scoop(h(4, NOW), 0.04),
            PrimitiveCommand::bowl_done(h(4, NOW)),
        ];
        for c in cmds {
            let v = check(&c).unwrap();
            assert_eq!(v.sequence, 4);
            assert_eq!(v.kind as u32, c.kind);
        }
    }

    #[test]
    fn nan_is_refused_as_not_finite() {
        let c = PrimitiveCommand::wall_guided_scoop(h(4, NOW), f64::NAN, 1.0);
        assert_eq!(check(&c), Err(CommandRefusal::NotFinite));
        let c = PrimitiveCommand::direct_scoop(h(4, NOW), f64::INFINITY);
        assert_eq!(check(&c), Err(CommandRefusal::NotFinite));
    }

    #[test]
    fn out_of_range_is_refused() {
        let c = PrimitiveCommand::direct_scoop(h(4, NOW), 5.0);
        assert_eq!(check(&c), Err(CommandRefusal::OutOfRange));
        let c = PrimitiveCommand::align(h(4, NOW), 0.03, 0.0, -0.01);
        assert_eq!(check(&c), Err(CommandRefusal::OutOfRange));
    }

    #[test]
    fn unknown_kind_stale_and_old_sequence_are_refused() {
        let mut c = PrimitiveCommand::bowl_done(h(4, NOW));
        c.kind = 77;
        assert_eq!(check(&c), Err(CommandRefusal::UnknownKind));
        let c = PrimitiveCommand::bowl_done(h(4, NOW - 3_000_000_000));
        assert_eq!(check(&c), Err(CommandRefusal::Stale));
        let c = PrimitiveCommand::bowl_done(h(4, NOW + 500_000_000));
        assert_eq!(check(&c), Err(CommandRefusal::Stale));
        let c = PrimitiveCommand::bowl_done(h(3, NOW));
        assert_eq!(check(&c), Err(CommandRefusal::OldSequence));
    }

    #[test]
    fn a_bowl_outside_the_region_or_unknown_flags_are_refused() {
        let limits = CommandLimits {
            bowl_region: [-0.56, -0.2, -0.42, -0.06],
            bowl_plane: [0.05, 0.005],
            ..CommandLimits::default()
        };
        let check = |c: &PrimitiveCommand| validate_command(c, NOW, 3, &limits);
        let c = PrimitiveCommand::direct_scoop(h(4, NOW), 0.03);
        assert_eq!(check(&c).unwrap().bowl, None);
        let inside = c.in_bowl([-0.49, -0.13, 0.05, 0.0]);
        assert_eq!(
            check(&inside).unwrap().bowl,
            Some([-0.49, -0.13, 0.05, 0.0])
        );
        for bad in [
            [-0.30, -0.13, 0.05, 0.0],
            [-0.49, -0.13, 0.08, 0.0],
            [-0.49, f64::NAN, 0.05, 0.0],
            [-0.49, -0.13, 0.05, 9.0],
        ] {
            assert_eq!(
                check(&c.in_bowl(bad)),
                Err(CommandRefusal::BowlOutsideRegion),
                "{bad:?}"
            );
        }
        assert!(!check(&inside).unwrap().loose_bite);
        assert!(check(&inside.loose_bite()).unwrap().loose_bite);
        assert!(!check(&inside).unwrap().gentle_carry);
        assert!(check(&inside.gentle_carry()).unwrap().gentle_carry);
        assert!(!check(&inside).unwrap().fragile);
        assert!(check(&inside.fragile()).unwrap().fragile);
        let mut flagged = inside;
        flagged.flags |= 16;
        assert_eq!(check(&flagged), Err(CommandRefusal::UnknownFlags));
    }

    #[test]
    fn wire_numbers_round_trip() {
        for r in 1..=8 {
            assert_eq!(CommandRefusal::from_wire(r).map(|x| x as u32), Some(r));
        }
        assert_eq!(CommandRefusal::from_wire(0), None);
        assert_eq!(CommandKind::from_wire(0), None);
    }
}
