//! Human-like variation of one demonstration: timing, amplitude, start pose,
//! tremor, rest at both ends, and the occasional outlier.
//!
//! Owns [`HumanVariation`] (drawn from a seeded RNG) and its application to
//! nominal waypoints. Invariants: drawing consumes the RNG in a fixed order,
//! so one seed always gives the same variation; tremor is a sum of sinusoids
//! (6–11 Hz, sub-millimetre), damped to 20 % while the hand rests.

use crate::bowl::BowlGeometry;
use crate::waypoint_path::Waypoint;
use nalgebra::Vector3;
use rand::Rng;
use std::f64::consts::TAU;

/// One sinusoidal tremor component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TremorComponent {
    /// Frequency (Hz).
    pub frequency: f64,
    /// Phase (rad).
    pub phase: f64,
    /// Amplitude per axis (m) and on pitch (rad).
    pub amplitude: [f64; 4],
}

/// Everything that makes one demonstration differ from the nominal one.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanVariation {
    /// Global time scale (> 1 is slower).
    pub time_scale: f64,
    /// Per-stroke duration factors.
    pub stroke_scale: Vec<f64>,
    /// Fraction of overlap between consecutive strokes.
    pub overlap: f64,
    /// Scale of the horizontal stroke displacements.
    pub amplitude: f64,
    /// Offset of the start and approach waypoints (m).
    pub start_offset: Vector3<f64>,
    /// Offset of the in-bowl waypoints' height (m).
    pub depth_offset: f64,
    /// Pitch offsets per waypoint (rad).
    pub pitch_jitter: Vec<f64>,
    /// Small heading offset (rad).
    pub yaw_offset: f64,
    /// Rest before the motion (s).
    pub rest_before: f64,
    /// Rest after the motion (s).
    pub rest_after: f64,
    /// Tremor components.
    pub tremor: Vec<TremorComponent>,
    /// Whether this demo is an outlier (a stroke off to the side, mis-tilted).
    pub outlier: bool,
    /// Sideways offset of the outlier's in-bowl waypoints (m).
    pub outlier_offset: f64,
}

impl HumanVariation {
    /// Draw a variation for `strokes` strokes (waypoints − 1).
    pub fn draw<R: Rng>(rng: &mut R, waypoints: usize, outlier_probability: f64) -> Self {
        let time_scale = rng.gen_range(0.85..1.2);
        let stroke_scale = (0..waypoints).map(|_| rng.gen_range(0.88..1.12)).collect();
        let overlap = rng.gen_range(0.15..0.35);
        let amplitude = rng.gen_range(0.9..1.1);
        let start_offset = Vector3::new(
            rng.gen_range(-0.015..0.015),
            rng.gen_range(-0.015..0.015),
            rng.gen_range(-0.01..0.01),
        );
        let depth_offset = rng.gen_range(-0.002..0.002);
        let pitch_jitter = (0..waypoints).map(|_| rng.gen_range(-0.05..0.05)).collect();
        let yaw_offset = rng.gen_range(-0.04..0.04);
        let rest_before = rng.gen_range(0.2..0.6);
        let rest_after = rng.gen_range(0.2..0.6);
        let tremor = (0..3)
            .map(|_| TremorComponent {
                frequency: rng.gen_range(6.0..11.0),
                phase: rng.gen_range(0.0..TAU),
                amplitude: [
                    rng.gen_range(0.0001..0.0004),
                    rng.gen_range(0.0001..0.0004),
                    rng.gen_range(0.0001..0.0004),
                    rng.gen_range(0.001..0.004),
                ],
            })
            .collect();
        let outlier = rng.gen_bool(outlier_probability.clamp(0.0, 1.0));
        let side = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
        let outlier_offset = side * rng.gen_range(0.025..0.04);
        Self {
            time_scale,
            stroke_scale,
            overlap,
            amplitude,
            start_offset,
            depth_offset,
            pitch_jitter,
            yaw_offset,
            rest_before,
            rest_after,
            tremor,
            outlier,
            outlier_offset,
        }
    }

    /// The nominal waypoints with this variation's geometry and timing.
    pub fn apply(&self, nominal: &[Waypoint]) -> Vec<Waypoint> {
        let origin_x = nominal.get(2).map_or(0.0, |w| w.position.x);
        // No in-bowl waypoint below the floor clearance (the wall-guided slide's height).
        let lowest = BowlGeometry::default().floor_clearance;
        nominal
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let mut w = *w;
                w.duration *= self.time_scale * self.stroke_scale.get(k).copied().unwrap_or(1.0);
                w.pitch += self.pitch_jitter.get(k).copied().unwrap_or(0.0);
                w.yaw += self.yaw_offset;
                if k <= 1 {
                    w.position += self.start_offset;
                } else {
                    w.position.x = origin_x + (w.position.x - origin_x) * self.amplitude;
                    if w.position.z < 0.06 {
                        w.position.z = (w.position.z + self.depth_offset).max(lowest);
                    }
                }
                if self.outlier && (2..nominal.len().saturating_sub(1)).contains(&k) {
                    w.position.y += self.outlier_offset;
                    w.pitch += 0.25;
                }
                w
            })
            .collect()
    }

    /// Tremor displacement (m, m, m, rad) at time `t`, scaled by `gain`.
    pub fn tremor_at(&self, t: f64, gain: f64) -> [f64; 4] {
        let mut out = [0.0; 4];
        for c in &self.tremor {
            let s = (TAU * c.frequency * t + c.phase).sin();
            for (o, a) in out.iter_mut().zip(&c.amplitude) {
                *o += gain * a * s;
            }
        }
        out
    }
}
