//! The telemetry CSV: one row per tick — scheduled and actual wake (ns), compute time (ns),
//! state, whether a target was streamed, target and actual joints (rad), and the command the
//! tick took (sequence, capture and publish ns; zeros when none).

use lava_msg::TickTelemetry;
use std::io::Write;

/// The header line.
pub const HEADER: &str = "tick,scheduled_ns,woke_ns,compute_ns,state,streaming,\
target_q0,target_q1,target_q2,target_q3,target_q4,target_q5,\
actual_q0,actual_q1,actual_q2,actual_q3,actual_q4,actual_q5,\
command_seq,command_capture_ns,command_publish_ns";

/// Writes one row.
pub fn write_row(out: &mut impl Write, t: &TickTelemetry) -> std::io::Result<()> {
    write!(
        out,
        "{},{},{},{},{},{}",
        t.header.sequence, t.scheduled_ns, t.woke_ns, t.compute_ns, t.state, t.streaming
    )?;
    for q in t.target_q.iter().chain(&t.actual_q) {
        write!(out, ",{q:.6}")?;
    }
    let c = &t.command;
    writeln!(out, ",{},{},{}", c.sequence, c.capture_ns, c.publish_ns)
}

/// The timing columns of one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Tick number.
    pub tick: u64,
    /// Scheduled wake, ns.
    pub scheduled_ns: u64,
    /// Actual wake, ns.
    pub woke_ns: u64,
    /// Compute time, ns.
    pub compute_ns: u64,
}

/// Reads the timing columns of a data row (`None` for the header or a malformed row).
pub fn parse_timing(line: &str) -> Option<Timing> {
    let mut f = line.split(',').map(|x| x.trim().parse::<u64>().ok());
    Some(Timing {
        tick: f.next()??,
        scheduled_ns: f.next()??,
        woke_ns: f.next()??,
        compute_ns: f.next()??,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_row_reads_back() {
        let mut t = TickTelemetry::default();
        t.header.sequence = 7;
        t.scheduled_ns = 1_000;
        t.woke_ns = 1_050;
        t.compute_ns = 20;
        t.target_q = [0.5; 6];
        let mut out = Vec::new();
        write_row(&mut out, &t).unwrap();
        let line = String::from_utf8(out).unwrap();
        assert_eq!(line.split(',').count(), HEADER.split(',').count());
        let timing = parse_timing(&line).unwrap();
        assert_eq!(
            (timing.tick, timing.woke_ns, timing.compute_ns),
            (7, 1_050, 20)
        );
        assert_eq!(parse_timing(HEADER), None);
    }
}
