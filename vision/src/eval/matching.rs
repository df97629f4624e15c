//! One-to-one matching of detections to ground-truth instances, and the precision, recall
//! and F1 that follow from it.
//!
//! The rule is COCO's, greedy by descending score: detections are taken in order of score
//! (ties: the earlier one first); each takes the still unmatched ground-truth instance it
//! overlaps most, if that mask IoU is at least the threshold (0.5 here). A detection claims
//! at most one instance and an instance is claimed by at most one detection. Ground truth
//! marked `ignore` (slivers too small to count) can be claimed, but the detection that claims
//! one counts neither as a true nor as a false positive.
//!
//! Owns [`greedy_match`], [`Match`] and [`Prf`]. Invariants: every returned pair has IoU >=
//! the threshold; `tp + fp` is the number of detections not matched to ignored instances;
//! ratios of nothing are 0, never NaN.

use serde::Serialize;

/// One matched pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Match {
    /// Index of the ground-truth instance.
    pub truth: usize,
    /// Index of the detection.
    pub detection: usize,
    /// Their mask IoU.
    pub iou: f64,
}

/// Matches detections (columns of `iou`, with `scores`) to ground-truth instances (rows) one to
/// one, greedy by descending score, at IoU >= `threshold`. `iou[t][d]` is the IoU of instance
/// `t` and detection `d`.
pub fn greedy_match(iou: &[Vec<f64>], scores: &[f32], threshold: f64) -> Vec<Match> {
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|a, b| scores[*b].total_cmp(&scores[*a]).then(a.cmp(b)));
    let mut taken = vec![false; iou.len()];
    let mut pairs = Vec::new();
    for d in order {
        let best = iou
            .iter()
            .enumerate()
            .filter(|(t, _)| !taken[*t])
            .filter_map(|(t, row)| row.get(d).map(|v| (t, *v)))
            .fold(None, |acc: Option<(usize, f64)>, (t, v)| match acc {
                Some((_, bv)) if bv >= v => acc,
                _ => Some((t, v)),
            });
        if let Some((t, v)) = best {
            if v >= threshold {
                taken[t] = true;
                pairs.push(Match {
                    truth: t,
                    detection: d,
                    iou: v,
                });
            }
        }
    }
    pairs
}

/// True positives, false positives and the ground truth they are counted against.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Prf {
    /// Detections matched to a counted instance.
    pub tp: usize,
    /// Detections matched to nothing.
    pub fp: usize,
    /// Counted ground-truth instances.
    pub truth: usize,
}

impl Prf {
    /// Adds one image: `matches` of `detections` detections against `truth` instances of which
    /// those with `ignore[t]` do not count.
    pub fn add(&mut self, matches: &[Match], detections: usize, ignore: &[bool]) {
        let ignored = |t: usize| ignore.get(t).copied().unwrap_or(false);
        self.tp += matches.iter().filter(|m| !ignored(m.truth)).count();
        self.fp += detections.saturating_sub(matches.len());
        self.truth += (0..ignore.len()).filter(|t| !ignored(*t)).count();
    }

    /// Adds another tally.
    pub fn merge(&mut self, other: Prf) {
        self.tp += other.tp;
        self.fp += other.fp;
        self.truth += other.truth;
    }

    /// tp / (tp + fp); 0 without detections.
    pub fn precision(&self) -> f64 {
        ratio(self.tp, self.tp + self.fp)
    }

    /// tp / truth; 0 without ground truth.
    pub fn recall(&self) -> f64 {
        ratio(self.tp, self.truth)
    }

    /// The harmonic mean of precision and recall; 0 when both are 0.
    pub fn f1(&self) -> f64 {
        let (p, r) = (self.precision(), self.recall());
        if p + r > 0.0 {
            2.0 * p * r / (p + r)
        } else {
            0.0
        }
    }
}

fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_detection_claims_one_instance() {
        // One big detection overlapping two instances at IoU 0.6 and 0.55: it takes the better.
        let iou = vec![vec![0.6], vec![0.55]];
        let m = greedy_match(&iou, &[0.9], 0.5);
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].truth, 0);
        let mut prf = Prf::default();
        prf.add(&m, 1, &[false, false]);
        assert_eq!((prf.tp, prf.fp, prf.truth), (1, 0, 2));
        assert_eq!(prf.recall(), 0.5);
    }

    #[test]
    fn higher_score_chooses_first_and_duplicates_are_false_positives() {
        // Two detections on the same instance: the higher score takes it, the other is an FP.
        let iou = vec![vec![0.7, 0.9]];
        let m = greedy_match(&iou, &[0.6, 0.8], 0.5);
        assert_eq!(
            m,
            vec![Match {
                truth: 0,
                detection: 1,
                iou: 0.9
            }]
        );
        let mut prf = Prf::default();
        prf.add(&m, 2, &[false]);
        assert_eq!((prf.tp, prf.fp), (1, 1));
        assert_eq!(prf.precision(), 0.5);
        assert!((prf.f1() - 2.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn greedy_lets_the_second_detection_take_the_next_instance() {
        // d0 (higher score) takes t0; d1 would prefer t0 but takes t1 at 0.6.
        let iou = vec![vec![0.8, 0.9], vec![0.1, 0.6]];
        let m = greedy_match(&iou, &[0.9, 0.7], 0.5);
        assert_eq!(m.len(), 2);
        assert_eq!((m[1].truth, m[1].detection), (1, 1));
    }

    #[test]
    fn below_threshold_and_ignored_instances() {
        let iou = vec![vec![0.49], vec![0.0]];
        assert!(greedy_match(&iou, &[0.9], 0.5).is_empty());
        // A detection on an ignored sliver is neither a true nor a false positive.
        let iou = vec![vec![0.8, 0.0], vec![0.0, 0.0]];
        let m = greedy_match(&iou, &[0.9, 0.8], 0.5);
        let mut prf = Prf::default();
        prf.add(&m, 2, &[true, false]);
        assert_eq!((prf.tp, prf.fp, prf.truth), (0, 1, 1));
    }

    #[test]
    fn empty_ratios_are_zero() {
        let p = Prf::default();
        assert_eq!((p.precision(), p.recall(), p.f1()), (0.0, 0.0, 0.0));
        assert!(greedy_match(&[], &[0.9], 0.5).is_empty());
    }
}
