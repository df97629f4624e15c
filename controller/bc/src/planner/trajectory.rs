//! The planned joint trajectory: a fixed-capacity buffer sampled at 500 Hz.
//!
//! Owns [`PlannedTrajectory`] and [`JointSample`]. Invariants:
//! * capacity is fixed at construction; filling never grows the buffers
//!   (over-capacity fills are refused), and [`PlannedTrajectory::sample`]
//!   never allocates — it is safe in a real-time loop;
//! * knot times strictly increase from 0; positions and tangents are finite;
//! * between knots the trajectory is the cubic Hermite interpolant of the knot
//!   positions and tangents, so velocity is continuous and acceleration is
//!   piecewise linear; before 0 and after the end it holds still.
//!
//! The knots live in `Vec`s allocated once with the planner's capacity, not in `heapless`
//! vectors: the capacity is a run-time number (the fitted library's sample count plus the
//! transit's knots, [`crate::Planner::required_capacity`]), while a `heapless::Vec` needs it at
//! compile time; a compile-time bound large enough for any library would put hundreds of
//! kilobytes inline in each of the two handoff buffers for no gain (sampling allocates
//! nothing either way).

use super::error::PlanError;

/// Position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointSample {
    /// Joint positions (rad).
    pub q: [f64; 6],
    /// Joint velocities (rad/s).
    pub qd: [f64; 6],
    /// Joint accelerations (rad/s²).
    pub qdd: [f64; 6],
}

/// Cubic Hermite knots in preallocated buffers.
#[derive(Debug, Clone)]
pub struct PlannedTrajectory {
    times: Vec<f64>,
    positions: Vec<[f64; 6]>,
    tangents: Vec<[f64; 6]>,
    capacity: usize,
}

/// Velocity polynomial coefficients `v(u) = A u² + B u + C` of a segment.
#[inline]
pub(crate) fn velocity_coefficients(p0: f64, p1: f64, m0: f64, m1: f64, h: f64) -> (f64, f64, f64) {
    let slope = 6.0 * (p1 - p0) / h;
    (
        -slope + 3.0 * m0 + 3.0 * m1,
        slope - 4.0 * m0 - 2.0 * m1,
        m0,
    )
}

/// Exact max |velocity| and |acceleration| of one Hermite segment (one joint).
pub(crate) fn segment_bounds(p0: f64, p1: f64, m0: f64, m1: f64, h: f64) -> (f64, f64) {
    let (a, b, c) = velocity_coefficients(p0, p1, m0, m1, h);
    let mut v = m0.abs().max(m1.abs());
    if a.abs() > 0.0 {
        let u = -b / (2.0 * a);
        if (0.0..=1.0).contains(&u) {
            v = v.max((c - b * b / (4.0 * a)).abs());
        }
    }
    let acc = (b / h).abs().max(((2.0 * a + b) / h).abs());
    (v, acc)
}

impl PlannedTrajectory {
    /// An empty trajectory that can hold `capacity` knots.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            times: Vec::with_capacity(capacity),
            positions: Vec::with_capacity(capacity),
            tangents: Vec::with_capacity(capacity),
            capacity,
        }
    }

    /// Knots it can hold.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Knots it holds.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether it holds no knots.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Time of the last knot (s); 0 when empty.
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// Knot times (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Knot positions (rad).
    pub fn positions(&self) -> &[[f64; 6]] {
        &self.positions
    }

    /// Knot velocities (rad/s).
    pub fn tangents(&self) -> &[[f64; 6]] {
        &self.tangents
    }

    /// Replace the content; refused (and the old content kept) over capacity.
    pub(crate) fn fill(
        &mut self,
        times: &[f64],
        positions: &[[f64; 6]],
        tangents: &[[f64; 6]],
    ) -> Result<(), PlanError> {
        let n = times.len().min(positions.len()).min(tangents.len());
        if n > self.capacity {
            return Err(PlanError::CapacityExceeded {
                needed: n,
                capacity: self.capacity,
            });
        }
        self.times.clear();
        self.positions.clear();
        self.tangents.clear();
        self.times.extend_from_slice(times.get(..n).unwrap_or(&[]));
        self.positions
            .extend_from_slice(positions.get(..n).unwrap_or(&[]));
        self.tangents
            .extend_from_slice(tangents.get(..n).unwrap_or(&[]));
        Ok(())
    }

    /// Exact maxima over the whole trajectory of |q̇| and |q̈| per joint.
    pub fn bounds(&self) -> ([f64; 6], [f64; 6]) {
        let mut v = [0.0f64; 6];
        let mut a = [0.0f64; 6];
        for i in 1..self.len() {
            let (Some(t0), Some(t1), Some(p0), Some(p1), Some(m0), Some(m1)) = (
                self.times.get(i - 1),
                self.times.get(i),
                self.positions.get(i - 1),
                self.positions.get(i),
                self.tangents.get(i - 1),
                self.tangents.get(i),
            ) else {
                continue;
            };
            let h = t1 - t0;
            for j in 0..6 {
                let (vs, acc) = segment_bounds(p0[j], p1[j], m0[j], m1[j], h);
                v[j] = v[j].max(vs);
                a[j] = a[j].max(acc);
            }
        }
        (v, a)
    }

    /// Position, velocity and acceleration at time `t` (s). Never allocates.
    pub fn sample(&self, t: f64) -> JointSample {
        let n = self.times.len();
        let (Some(&first_t), Some(&last_t)) = (self.times.first(), self.times.last()) else {
            return JointSample::default();
        };
        let hold = |i: usize| JointSample {
            q: self.positions.get(i).copied().unwrap_or([0.0; 6]),
            ..JointSample::default()
        };
        if t.is_nan() || t <= first_t || n < 2 {
            return hold(0);
        }
        if t >= last_t {
            return hold(n - 1);
        }
        let i = self
            .times
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(n - 2);
        let (Some(&t0), Some(&t1), Some(p0), Some(p1), Some(m0), Some(m1)) = (
            self.times.get(i),
            self.times.get(i + 1),
            self.positions.get(i),
            self.positions.get(i + 1),
            self.tangents.get(i),
            self.tangents.get(i + 1),
        ) else {
            return hold(0);
        };
        let h = t1 - t0;
        let u = (t - t0) / h;
        let (u2, u3) = (u * u, u * u * u);
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = u3 - 2.0 * u2 + u;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = u3 - u2;
        let mut out = JointSample::default();
        for j in 0..6 {
            out.q[j] = h00 * p0[j] + h10 * h * m0[j] + h01 * p1[j] + h11 * h * m1[j];
            let (a, b, c) = velocity_coefficients(p0[j], p1[j], m0[j], m1[j], h);
            out.qd[j] = a * u2 + b * u + c;
            out.qdd[j] = (2.0 * a * u + b) / h;
        }
        out
    }
}
