//! The figures `lava-vision eval` reports, defined once here and in the model cards:
//! * ScoopNet accuracy: the decision (deep if `p_deep >= threshold`) equals the label;
//! * DepthNet bin accuracy: the card's bin nearest the estimate equals the configured fill
//!   depth; MAE: |estimate - measured level h|;
//! * TargetNet chunk detection: the fraction of ground-truth tofu and fruit instances (of at
//!   least [`MIN_CHUNK_AREA_PX`] visible pixels: slivers between soup droplets do not count) that
//!   some detected chunk (any class but background and bowl, score >= the card's threshold)
//!   overlaps with mask IoU >= 0.5 at 640 x 480; the mean IoU of those matches; the bowl IoU
//!   of the best bowl detection per image (0 when none).
//!
//! Owns [`Counts`], [`mask_iou`] and the per-network tallies. Invariants: a ratio of nothing is
//! 0, never NaN.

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

/// Whether a class name is a food chunk (not the background or the bowl).
pub fn is_chunk(class: &str) -> bool {
    class != "background" && class != "bowl" && class != "jelly"
}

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
