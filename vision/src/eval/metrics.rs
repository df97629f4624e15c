//! The figures `lava-vision eval` reports, defined once here and in the model cards:
//! * ScoopNet accuracy: the decision (deep if `p_deep >= threshold`) equals the label;
//! * DepthNet bin accuracy: the card's bin nearest the estimate equals the configured fill
//!   depth, over the bowls as served (a part-eaten bowl's fill is not its level); MAE:
//!   |estimate - measured level h|, over every image and over the part-eaten ones;
//! * TargetNet: chunk and jelly-region precision, recall and F1 from a one-to-one matching at
//!   mask IoU >= 0.5 (ground-truth chunks of at least [`MIN_CHUNK_AREA_PX`] visible pixels
//!   count: slivers between soup droplets do not), the mean IoU of the matches, the bowl IoU;
//!   defined in [`super::targetnet`], the matching in [`super::matching`].
//!
//! Owns [`Counts`], [`Mean`] and [`mask_iou`]. Invariants: a ratio of nothing is 0, never NaN.

/// Smallest visible chunk that counts as a ground-truth instance, px of the 640 x 480 frame.
pub const MIN_CHUNK_AREA_PX: usize = 50;

/// Intersection over union of two masks of equal length (0 when both are empty).
pub fn mask_iou(a: &[bool], b: &[bool]) -> f64 {
    let (mut inter, mut union) = (0usize, 0usize);
    for (x, y) in a.iter().zip(b) {
        inter += usize::from(*x && *y);
        union += usize::from(*x || *y);
    }
    if union == 0 {
        0.0
    } else {
        inter as f64 / union as f64
    }
}

/// Hits out of trials.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Counts {
    /// Successes.
    pub hits: usize,
    /// Trials.
    pub total: usize,
}

impl Counts {
    /// Adds one trial.
    pub fn add(&mut self, hit: bool) {
        self.hits += usize::from(hit);
        self.total += 1;
    }

    /// hits / total (0 for no trials).
    pub fn ratio(&self) -> f64 {
        if self.total == 0 {
            0.0
        } else {
            self.hits as f64 / self.total as f64
        }
    }
}

/// A running mean.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Mean {
    sum: f64,
    n: usize,
}

impl Mean {
    /// Adds a value.
    pub fn add(&mut self, v: f64) {
        self.sum += v;
        self.n += 1;
    }

    /// The mean (0 for none).
    pub fn value(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum / self.n as f64
        }
    }
}

pub use super::targetnet::is_chunk;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iou_of_half_overlapping_masks() {
        let a = [true, true, false, false];
        let b = [false, true, true, false];
        assert!((mask_iou(&a, &b) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(mask_iou(&[false; 3], &[false; 3]), 0.0);
    }

    #[test]
    fn empty_ratios_are_zero() {
        assert_eq!(Counts::default().ratio(), 0.0);
        assert_eq!(Mean::default().value(), 0.0);
    }
}
