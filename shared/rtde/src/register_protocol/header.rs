//! [`ProgramHeader`]: the first line of LAVA's control program. It names the program and
//! carries the numbers the program was generated with, so that whoever receives the script
//! (the simulator) knows what it runs without reading the script's body:
//!
//! `# lava-control-program v1 period=0.002000 lookahead=0.100000 gain=300.000000 watchdog_periods=25 stop_deceleration=4.000000`
//!
//! Invariants: [`ProgramHeader::line`] writes only the fixed keys and formatted finite
//! numbers; [`ProgramHeader::parse`] accepts exactly what `line` writes for values within the
//! ranges below, and refuses anything else naming the field.

/// How every LAVA control program starts.
pub const PROGRAM_MAGIC: &str = "# lava-control-program v1";

/// Servo period, s.
const PERIOD: (f64, f64) = (0.001, 0.01);
/// Lookahead time, s (servoj's range).
const LOOKAHEAD: (f64, f64) = (0.03, 0.2);
/// Gain (servoj's range).
const GAIN: (f64, f64) = (100.0, 2000.0);
/// Periods without a fresh command before the program stops.
const WATCHDOG_PERIODS: (f64, f64) = (1.0, 500.0);
/// Deceleration of stops, rad/s^2.
const STOP_DECELERATION: (f64, f64) = (0.1, 40.0);

/// The numbers a LAVA control program was generated with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgramHeader {
    /// Servo period, s.
    pub period: f64,
    /// servoj lookahead time, s.
    pub lookahead: f64,
    /// servoj gain.
    pub gain: f64,
    /// Watchdog: periods without a fresh command register before the program stops.
    pub watchdog_periods: u32,
    /// Deceleration of stops, rad/s^2.
    pub stop_deceleration: f64,
}

/// Why a script's first line is not a valid LAVA program header.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProgramHeaderError {
    /// The script does not start with [`PROGRAM_MAGIC`].
    #[error("the first line is not a LAVA control program header ({PROGRAM_MAGIC} ...)")]
    NotLava,
    /// A field is missing.
    #[error("LAVA control program header: {0} is missing")]
    Missing(&'static str),
    /// A field is not `key=number`, or not a number.
    #[error("LAVA control program header: {field} is not a number: {text:?}")]
    NotANumber {
        /// The field.
        field: &'static str,
        /// What stood there.
        text: String,
    },
    /// A number out of its range.
    #[error("LAVA control program header: {field} = {value} is outside [{min}, {max}]")]
    OutOfRange {
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A token that is no field of the header.
    #[error("LAVA control program header: unknown field {0:?}")]
    Unknown(String),
}

/// A number as URScript reads it: finite, decimal, no exponent (non-finite reads 0).
pub fn script_number(x: f64) -> String {
    let x = if x.is_finite() { x } else { 0.0 };
    format!("{x:.6}")
}

const KEYS: [&str; 5] = [
    "period",
    "lookahead",
    "gain",
    "watchdog_periods",
    "stop_deceleration",
];

impl ProgramHeader {
    /// The header line (no newline).
    pub fn line(&self) -> String {
        format!(
            "{PROGRAM_MAGIC} period={} lookahead={} gain={} watchdog_periods={} stop_deceleration={}",
            script_number(self.period),
            script_number(self.lookahead),
            script_number(self.gain),
            self.watchdog_periods,
            script_number(self.stop_deceleration),
        )
    }

    /// Reads the header from the first non-empty line of `script`.
    pub fn parse(script: &str) -> Result<ProgramHeader, ProgramHeaderError> {
        let first = script
            .lines()
            .map(str::trim)
            .find(|l| !l.is_empty())
            .unwrap_or("");
        let rest = first
            .strip_prefix(PROGRAM_MAGIC)
            .filter(|r| r.is_empty() || r.starts_with(' '))
            .ok_or(ProgramHeaderError::NotLava)?;
        let mut values = [None; KEYS.len()];
        for token in rest.split_whitespace() {
            let (key, text) = token.split_once('=').unwrap_or((token, ""));
            let Some(i) = KEYS.iter().position(|k| *k == key) else {
                return Err(ProgramHeaderError::Unknown(token.to_owned()));
            };
            let field = KEYS.get(i).copied().unwrap_or("");
            let value = text
                .parse::<f64>()
                .map_err(|_| ProgramHeaderError::NotANumber {
                    field,
                    text: text.to_owned(),
                })?;
            if let Some(slot) = values.get_mut(i) {
                *slot = Some(value);
            }
        }
        let field = |i: usize, (min, max): (f64, f64)| -> Result<f64, ProgramHeaderError> {
            let name = KEYS.get(i).copied().unwrap_or("");
            let value = values
                .get(i)
                .copied()
                .flatten()
                .ok_or(ProgramHeaderError::Missing(name))?;
            if value.is_finite() && (min..=max).contains(&value) {
                Ok(value)
            } else {
                Err(ProgramHeaderError::OutOfRange {
                    field: name,
                    value,
                    min,
                    max,
                })
            }
        };
        Ok(ProgramHeader {
            period: field(0, PERIOD)?,
            lookahead: field(1, LOOKAHEAD)?,
            gain: field(2, GAIN)?,
            watchdog_periods: field(3, WATCHDOG_PERIODS)?.round() as u32,
            stop_deceleration: field(4, STOP_DECELERATION)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> ProgramHeader {
        ProgramHeader {
            period: 0.002,
            lookahead: 0.1,
            gain: 300.0,
            watchdog_periods: 25,
            stop_deceleration: 4.0,
        }
    }

    #[test]
    fn golden_line_and_round_trip() {
        let line = header().line();
        assert_eq!(
            line,
            "# lava-control-program v1 period=0.002000 lookahead=0.100000 gain=300.000000 watchdog_periods=25 stop_deceleration=4.000000"
        );
        let script = format!("\n{line}\ndef lava_control():\nend\n");
        assert_eq!(ProgramHeader::parse(&script), Ok(header()));
    }

    #[test]
    fn bad_headers_are_refused_naming_the_field() {
        let line = header().line();
        let cases = [
            (
                "def rtde_control():".to_owned(),
                ProgramHeaderError::NotLava,
            ),
            (
                line.replace("gain=300.000000", "gain=9000"),
                ProgramHeaderError::OutOfRange {
                    field: "gain",
                    value: 9000.0,
                    min: 100.0,
                    max: 2000.0,
                },
            ),
            (
                line.replace(" watchdog_periods=25", ""),
                ProgramHeaderError::Missing("watchdog_periods"),
            ),
            (
                line.replace("period=0.002000", "period=fast"),
                ProgramHeaderError::NotANumber {
                    field: "period",
                    text: "fast".to_owned(),
                },
            ),
            (
                format!("{line} speed=2"),
                ProgramHeaderError::Unknown("speed=2".to_owned()),
            ),
            (line.replace("v1 ", "v1x "), ProgramHeaderError::NotLava),
        ];
        for (text, want) in cases {
            assert_eq!(ProgramHeader::parse(&text), Err(want), "{text}");
        }
    }

    #[test]
    fn non_finite_numbers_never_reach_the_line() {
        let mut h = header();
        h.gain = f64::NAN;
        assert!(!h.line().to_lowercase().contains("nan"));
    }
}
