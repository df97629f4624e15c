//! Configuration of the evaluation harness `lava-eval` (`config/eval*.toml`): each bowl's
//! budget (the paper stops a trial at 1000 s) and how vision is paced on the virtual clock.
//!
//! Invariants after validation: the budget is positive and bounded; the settling time and the
//! decision latency are non-negative and below a few seconds.

use crate::check::{in_range, int_in_range};
use crate::error::FieldError;
use crate::load::Validate;
use serde::Deserialize;

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvalFile {
    /// `[budget]`.
    pub budget: BudgetRaw,
    /// `[vision]`.
    pub vision: EvalVisionRaw,
}

/// `[budget]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BudgetRaw {
    /// A bowl not cleared after this much simulated time is a failure, s.
    pub max_time_s: f64,
    /// A bowl not cleared after this many primitives is a failure.
    pub max_attempts: i64,
}

impl Default for BudgetRaw {
    fn default() -> Self {
        BudgetRaw {
            max_time_s: 2400.0,
            max_attempts: 120,
        }
    }
}

/// `[vision]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvalVisionRaw {
    /// Vision decides on a frame taken this long after the arm reached the observation pose, s.
    pub settle_s: f64,
    /// The decision reaches the controller this long after the frame (virtual time), s.
    pub decision_latency_s: f64,
}

impl Default for EvalVisionRaw {
    fn default() -> Self {
        EvalVisionRaw {
            settle_s: 0.25,
            decision_latency_s: 0.15,
        }
    }
}

/// The checked harness configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalConfig {
    /// Simulated seconds per bowl.
    pub max_time_s: f64,
    /// Primitives per bowl.
    pub max_attempts: u32,
    /// Settling time before a frame, s.
    pub settle_s: f64,
    /// Frame -> command latency, s.
    pub decision_latency_s: f64,
}

impl Default for EvalConfig {
    fn default() -> Self {
        match EvalFile::default().validate() {
            Ok(c) => c,
            Err(e) => unreachable!("default eval config invalid: {e:?}"),
        }
    }
}

impl Validate for EvalFile {
    type Checked = EvalConfig;

    fn validate(self) -> Result<EvalConfig, FieldError> {
        Ok(EvalConfig {
            max_time_s: in_range("budget.max_time_s", self.budget.max_time_s, 1.0, 100_000.0)?,
            max_attempts: int_in_range("budget.max_attempts", self.budget.max_attempts, 1, 10_000)?
                as u32,
            settle_s: in_range("vision.settle_s", self.vision.settle_s, 0.0, 5.0)?,
            decision_latency_s: in_range(
                "vision.decision_latency_s",
                self.vision.decision_latency_s,
                0.0,
                5.0,
            )?,
        })
    }
}
