//! [`ServoJ`]: one servoj command, and its values in the servo input recipe
//! ([`super::SERVO_INPUT_VARIABLES`]) in both directions.

use super::{cmd, servoj, ARGUMENT_REGISTER, SERVO_INPUT_FIELDS};
use crate::Value;

/// One servoj command as the register protocol carries it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoJ {
    /// Joint target, rad.
    pub q: [f64; 6],
    /// servoj `t`: how long the command controls the arm, s (one period when streaming).
    pub t: f64,
    /// Lookahead time, s.
    pub lookahead: f64,
    /// Gain.
    pub gain: f64,
}

fn put(doubles: &mut [f64], index: usize, x: f64) {
    if let Some(slot) = doubles.get_mut(index) {
        *slot = x;
    }
}

fn get(doubles: &[f64], index: usize) -> f64 {
    doubles.get(index).copied().unwrap_or(0.0)
}

/// The recipe's values: the command, then the double registers.
fn recipe_values(code: i32, doubles: &[f64; servoj::REGISTERS]) -> [Value; SERVO_INPUT_FIELDS] {
    let mut values = [Value::Double(0.0); SERVO_INPUT_FIELDS];
    let mut slots = values.iter_mut();
    if let Some(first) = slots.next() {
        *first = Value::Int32(code);
    }
    for (slot, x) in slots.zip(doubles) {
        *slot = Value::Double(*x);
    }
    values
}

impl ServoJ {
    /// The servo input recipe's values for this command (speed and acceleration 0: servoj
    /// does not use them).
    pub fn to_values(&self) -> [Value; SERVO_INPUT_FIELDS] {
        let mut d = [0.0; servoj::REGISTERS];
        for (j, x) in self.q.iter().enumerate() {
            put(&mut d, servoj::Q + j, *x);
        }
        put(&mut d, servoj::TIME, self.t);
        put(&mut d, servoj::LOOKAHEAD, self.lookahead);
        put(&mut d, servoj::GAIN, self.gain);
        recipe_values(cmd::SERVOJ, &d)
    }

    /// The command in the input double registers (the controller's side of the protocol).
    pub fn from_doubles(doubles: &[f64]) -> ServoJ {
        let mut q = [0.0; 6];
        for (j, x) in q.iter_mut().enumerate() {
            *x = get(doubles, servoj::Q + j);
        }
        ServoJ {
            q,
            t: get(doubles, servoj::TIME),
            lookahead: get(doubles, servoj::LOOKAHEAD),
            gain: get(doubles, servoj::GAIN),
        }
    }
}

/// The servo input recipe's values for a one-shot or bare command (clear, servo stop, set
/// watchdog, stop script) with its argument.
pub fn command_values(code: i32, argument: f64) -> [Value; SERVO_INPUT_FIELDS] {
    let mut d = [0.0; servoj::REGISTERS];
    put(&mut d, ARGUMENT_REGISTER, argument);
    recipe_values(code, &d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_registers_round_trip() {
        let c = ServoJ {
            q: [0.1, -1.2, 1.3, -1.4, -1.5, 0.6],
            t: 0.002,
            lookahead: 0.1,
            gain: 300.0,
        };
        let values = c.to_values();
        assert_eq!(values.first(), Some(&Value::Int32(cmd::SERVOJ)));
        let doubles: Vec<f64> = values
            .iter()
            .skip(1)
            .map(|v| v.as_f64().unwrap_or(f64::NAN))
            .collect();
        assert_eq!(ServoJ::from_doubles(&doubles), c);
        assert_eq!(doubles.get(servoj::SPEED), Some(&0.0));
    }

    #[test]
    fn a_bare_command_carries_its_argument_in_register_0() {
        let values = command_values(cmd::SERVO_STOP, 4.0);
        assert_eq!(values.first(), Some(&Value::Int32(cmd::SERVO_STOP)));
        assert_eq!(values.get(1 + ARGUMENT_REGISTER), Some(&Value::Double(4.0)));
    }
}
