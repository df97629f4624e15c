//! The latency chain of each primitive, from a telemetry CSV (`lava-controller report`): frame
//! capture -> decision published (vision) -> command taken by a tick (iceoryx2 and the tick's
//! period) -> first servo target of that primitive (planning off the real-time thread) -> the
//! arm's reported joints start to move (the robot's servo law and RTDE). Measured at the tick
//! that used the command (the CSV's `command_*` columns), not by polling a status.
//!
//! Invariants: every time is the one clock of `lava_msg::clock` (CLOCK_MONOTONIC, shared by
//! the processes of one machine); a command that never moved the arm (refused, bowl done) has
//! its first two stages only.

use super::report::{draw_histograms, percentiles, Percentiles, ReportBuildError};
use plotters::style::{BLUE, GREEN, MAGENTA, RED};
use std::path::Path;

/// Joints moved further than this from where they were when the command was taken: the arm
/// has started to move, rad.
pub const MOVED: f64 = 1e-3;

/// One data row's columns used here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainRow {
    /// Actual wake of the tick, ns.
    pub woke_ns: u64,
    /// Target sent, rad.
    pub target_q: [f64; 6],
    /// Measured joints, rad.
    pub actual_q: [f64; 6],
    /// The command taken this tick: sequence, capture ns, publish ns (zeros: none).
    pub command: (u64, u64, u64),
}

/// Reads a data row (`None` for the header, a malformed row or a file without command columns).
pub fn parse_row(line: &str) -> Option<ChainRow> {
    let f: Vec<&str> = line.split(',').map(str::trim).collect();
    if f.len() < 21 {
        return None;
    }
    let u = |i: usize| f.get(i).and_then(|x| x.parse::<u64>().ok());
    let q = |from: usize| -> Option<[f64; 6]> {
        let mut out = [0.0; 6];
        for (k, v) in out.iter_mut().enumerate() {
            *v = f.get(from + k)?.parse().ok()?;
        }
        Some(out)
    };
    Some(ChainRow {
        woke_ns: u(2)?,
        target_q: q(6)?,
        actual_q: q(12)?,
        command: (u(18)?, u(19)?, u(20)?),
    })
}

/// One primitive's chain, ms (`None`: that stage did not happen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chain {
    /// The command's sequence.
    pub sequence: u64,
    /// Frame capture -> decision published.
    pub decide_ms: f64,
    /// Published -> taken by a tick.
    pub deliver_ms: f64,
    /// Taken -> the first servo target of the primitive.
    pub first_target_ms: Option<f64>,
    /// First target -> the arm's joints start to move.
    pub arm_ms: Option<f64>,
    /// Frame capture -> the arm moves.
    pub total_ms: Option<f64>,
}

fn ms(a: u64, b: u64) -> f64 {
    b.saturating_sub(a) as f64 / 1e6
}

fn differs(a: &[f64; 6], b: &[f64; 6], by: f64) -> bool {
    a.iter().zip(b).any(|(x, y)| (x - y).abs() > by)
}

/// The chains of every command in `rows` (in tick order).
pub fn chains(rows: &[ChainRow]) -> Vec<Chain> {
    let mut out = Vec::new();
    let mut last_seq = 0;
    for (i, r) in rows.iter().enumerate() {
        let (seq, capture, publish) = r.command;
        if seq == 0 || seq == last_seq {
            continue;
        }
        last_seq = seq;
        // Up to the next command.
        let rest = rows.get(i + 1..).unwrap_or(&[]);
        let end = rest
            .iter()
            .position(|x| x.command.0 != 0 && x.command.0 != seq)
            .unwrap_or(rest.len());
        let window = rest.get(..end).unwrap_or(&[]);
        let first = window
            .iter()
            .find(|x| differs(&x.target_q, &r.target_q, 1e-9));
        let moved = first.and_then(|f| {
            window
                .iter()
                .filter(|x| x.woke_ns >= f.woke_ns)
                .find(|x| differs(&x.actual_q, &r.actual_q, MOVED))
        });
        out.push(Chain {
            sequence: seq,
            decide_ms: ms(capture, publish),
            deliver_ms: ms(publish, r.woke_ns),
            first_target_ms: first.map(|f| ms(r.woke_ns, f.woke_ns)),
            arm_ms: first.zip(moved).map(|(f, m)| ms(f.woke_ns, m.woke_ns)),
            total_ms: moved.map(|m| ms(capture, m.woke_ns)),
        });
    }
    out
}

/// The percentiles of each stage over `chains`, ms, in the order of [`STAGES`].
pub fn stage_percentiles(chains: &[Chain]) -> Vec<(usize, Percentiles)> {
    stage_series(chains)
        .into_iter()
        .map(|mut v| (v.len(), percentiles(&mut v)))
        .collect()
}

/// The stages' names.
pub const STAGES: [&str; 5] = [
    "capture -> published",
    "published -> taken by a tick",
    "taken -> first servo target",
    "first target -> arm moves",
    "capture -> arm moves",
];

fn stage_series(chains: &[Chain]) -> [Vec<f64>; 5] {
    [
        chains.iter().map(|c| c.decide_ms).collect(),
        chains.iter().map(|c| c.deliver_ms).collect(),
        chains.iter().filter_map(|c| c.first_target_ms).collect(),
        chains.iter().filter_map(|c| c.arm_ms).collect(),
        chains.iter().filter_map(|c| c.total_ms).collect(),
    ]
}

/// Draws the stages' histograms into `png`.
pub fn draw(png: &Path, chains: &[Chain]) -> Result<(), ReportBuildError> {
    let s = stage_series(chains);
    let [a, b, c, d, e] = &s;
    draw_histograms(
        png,
        &[
            (STAGES[0], a, BLUE, "ms", "primitives"),
            (STAGES[1], b, GREEN, "ms", "primitives"),
            (STAGES[2], c, MAGENTA, "ms", "primitives"),
            (STAGES[3], d, RED, "ms", "primitives"),
            (STAGES[4], e, BLUE, "ms", "primitives"),
        ],
    )
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::indexing_slicing)]
    use super::*;

    fn row(t_ms: u64, target: f64, actual: f64, cmd: (u64, u64, u64)) -> ChainRow {
        ChainRow {
            woke_ns: t_ms * 1_000_000,
            target_q: [target; 6],
            actual_q: [actual; 6],
            command: cmd,
        }
    }

    #[test]
    fn a_command_is_followed_from_the_frame_to_the_arm_moving() {
        // Frame at 100 ms, published at 150, taken at 152; the plan's first target at 160; the
        // arm's joints 2 mrad off at 200.
        let rows = vec![
            row(150, 0.0, 0.0, (0, 0, 0)),
            row(152, 0.0, 0.0, (1, 100_000_000, 150_000_000)),
            row(154, 0.0, 0.0, (0, 0, 0)),
            row(160, 0.001, 0.0, (0, 0, 0)),
            row(180, 0.01, 0.0005, (0, 0, 0)),
            row(200, 0.02, 0.002, (0, 0, 0)),
        ];
        let c = chains(&rows);
        assert_eq!(c.len(), 1);
        let c = c[0];
        assert!((c.decide_ms - 50.0).abs() < 1e-9);
        assert!((c.deliver_ms - 2.0).abs() < 1e-9);
        assert_eq!(c.first_target_ms, Some(8.0));
        assert_eq!(c.arm_ms, Some(40.0));
        assert_eq!(c.total_ms, Some(100.0));
    }

    #[test]
    fn a_refused_command_has_no_motion_stages() {
        let rows = vec![
            row(10, 0.0, 0.0, (3, 1_000_000, 5_000_000)),
            row(12, 0.0, 0.0, (0, 0, 0)),
            row(14, 0.0, 0.0, (4, 11_000_000, 13_000_000)),
        ];
        let c = chains(&rows);
        assert_eq!(c.len(), 2);
        assert_eq!((c[0].first_target_ms, c[0].total_ms), (None, None));
    }

    #[test]
    fn rows_without_command_columns_are_skipped() {
        assert_eq!(parse_row("1,2,3,4,5,6,0,0,0,0,0,0,0,0,0,0,0,0"), None);
        let r = parse_row("1,2,3,4,5,6,0,0,0,0,0,0,1,1,1,1,1,1,9,10,11").unwrap();
        assert_eq!(r.command, (9, 10, 11));
    }
}
