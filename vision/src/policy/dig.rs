//! How much deeper than DepthNet's h LAVA's next direct scoop goes: the deep primitive's one
//! piece of memory within a bowl.
//!
//! Owns [`DeepDig`] and [`DigParams`]. The direct scoop sweeps one path through the bowl; once
//! the food under that path is gone down to the spoon's dip, the next scoop at the same h
//! brings up next to nothing while the food around the crater keeps DepthNet's reading where
//! it was (measured on the simulated cereal at 5.5 cm: the reading stalled at 4.3 cm with half
//! the food left, bites under 0.5 % of the bowl). So when the reading has fallen less than
//! `min_drop` over the last `window` direct scoops, the scoops go `step` deeper, and again
//! after every further `window` scoops without progress; the dig never shrinks within a bowl.
//! The paper does not say this; it is our mid-level's answer to a crater it made itself.
//!
//! Invariants: the dig is finite, at least 0 and at most `max`; it changes only when a direct
//! scoop is done ([`DeepDig::scoop_done`]), never on a frame alone; a new bowl starts at 0.

/// When and by how much to dig deeper (see `config/vision.toml`'s `[policy]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DigParams {
    /// Direct scoops over which the reading must fall by `min_drop`.
    pub window: usize,
    /// The fall in h (m) over `window` scoops that counts as progress.
    pub min_drop: f32,
    /// How much deeper each stall sends the scoops, m.
    pub step: f32,
    /// The deepest dig, m.
    pub max: f32,
}

/// The readings of the direct scoops done since the dig last changed, and the dig.
#[derive(Debug, Clone)]
pub struct DeepDig {
    params: DigParams,
    readings: heapless::Deque<f32, 16>,
    pending: Option<f32>,
    dig: f32,
}

impl DeepDig {
    /// A fresh bowl.
    pub fn new(params: DigParams) -> DeepDig {
        DeepDig {
            params,
            readings: heapless::Deque::new(),
            pending: None,
            dig: 0.0,
        }
    }

    /// How much deeper than h the next direct scoop goes, m.
    pub fn dig(&self) -> f32 {
        self.dig
    }

    /// Forgets the bowl.
    pub fn new_bowl(&mut self) {
        self.readings.clear();
        self.pending = None;
        self.dig = 0.0;
    }

    /// A direct scoop was decided on DepthNet's reading `h` (m); it counts once it is done.
    /// Any other decision: `None`.
    pub fn decided(&mut self, h: Option<f32>) {
        self.pending = h.filter(|h| h.is_finite());
    }

    /// The last decided command was carried out.
    pub fn scoop_done(&mut self) {
        let Some(h) = self.pending.take() else {
            return;
        };
        let window = self.params.window.clamp(1, self.readings.capacity() - 1);
        if self.readings.len() > window {
            self.readings.pop_front();
        }
        let _ = self.readings.push_back(h);
        if self.readings.len() <= window {
            return;
        }
        let Some(&first) = self.readings.front() else {
            return;
        };
        if first - h < self.params.min_drop {
            self.dig = (self.dig + self.params.step).clamp(0.0, self.params.max.max(0.0));
            self.readings.clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> DigParams {
        DigParams {
            window: 3,
            min_drop: 0.002,
            step: 0.005,
            max: 0.012,
        }
    }

    fn scoop(d: &mut DeepDig, h: f32) {
        d.decided(Some(h));
        d.scoop_done();
    }

    #[test]
    fn a_falling_reading_keeps_the_scoop_at_h() {
        let mut d = DeepDig::new(params());
        for k in 0..10 {
            scoop(&mut d, 0.05 - 0.001 * k as f32);
        }
        assert_eq!(d.dig(), 0.0);
    }

    #[test]
    fn a_stalled_reading_digs_a_step_deeper_per_window_up_to_the_max() {
        let mut d = DeepDig::new(params());
        let digs: Vec<f32> = (0..13)
            .map(|_| {
                scoop(&mut d, 0.043);
                d.dig()
            })
            .collect();
        // The first stall needs window + 1 readings; each next one a fresh window + 1.
        assert_eq!(digs[2], 0.0);
        assert_eq!(digs[3], 0.005);
        assert_eq!(digs[7], 0.010);
        assert_eq!(digs[12], 0.012);
        d.new_bowl();
        assert_eq!(d.dig(), 0.0);
    }

    #[test]
    fn only_done_direct_scoops_count() {
        let mut d = DeepDig::new(params());
        for _ in 0..10 {
            d.decided(Some(0.043));
        }
        d.decided(None);
        d.scoop_done();
        d.decided(Some(f32::NAN));
        d.scoop_done();
        assert_eq!(d.dig(), 0.0);
        for _ in 0..3 {
            scoop(&mut d, 0.043);
        }
        assert_eq!(d.dig(), 0.0);
    }
}
