//! TargetNet's figures on one image and over a dataset: chunks (tofu, fruit) and the jelly
//! region matched one to one ([`super::matching`]) at mask IoU >= [`IOU_MATCH`], compared at
//! the ground truth's 640 x 480 (detections upsampled nearest-neighbour from the network's
//! 320 x 320, as [`crate::mask::Mask::to_frame`] does).
//!
//! * Chunks: detections of a chunk class (score >= the card's threshold, which `detect`
//!   applies) against ground-truth tofu and fruit instances, class-agnostic (a bowl holds one
//!   food kind); instances of fewer than [`MIN_CHUNK_AREA_PX`] visible pixels are ignored
//!   (a detection on one counts neither way). Per class: recall over the ground-truth class
//!   (by any chunk detection; `recall_same_class` also asks for the right label) and
//!   precision over the detections of that label.
//! * Jelly: the frame's one jelly region (every visible cube merged, as the dataset writer
//!   annotates it) against `jelly` detections, the same way; `region_iou` is the mean over
//!   ground-truth regions of the best jelly detection's IoU (0 where none).
//! * Bowl: the IoU of the highest-scoring bowl detection (0 where none), per image with a bowl.
//!
//! Owns [`TargetTally`] and [`ImageTruth`]. Invariants: a detection is counted at most once,
//! in the tally of its own label; ratios of nothing are 0.

use super::dataset::TruthInstance;
use super::matching::{greedy_match, Prf};
use super::metrics::{mask_iou, Mean, MIN_CHUNK_AREA_PX};
use crate::nets::Detection;
use serde::Serialize;

/// Mask IoU at which a detection matches an instance.
pub const IOU_MATCH: f64 = 0.5;

/// The chunk classes, in the order the figures list them.
pub const CHUNK_CLASSES: [&str; 2] = ["tofu", "fruit"];

/// The jelly region's class.
pub const JELLY: &str = "jelly";

/// Whether a class name is a food chunk (tofu or fruit: not the background, the bowl or the
/// jelly region).
pub fn is_chunk(class: &str) -> bool {
    CHUNK_CLASSES.contains(&class)
}

/// One image's ground truth, by class, at 640 x 480.
#[derive(Debug, Clone, Copy)]
pub struct ImageTruth<'a> {
    /// Its instances.
    pub instances: &'a [TruthInstance],
}

/// Figures of one chunk class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassFigures {
    /// Class name.
    pub class: String,
    /// Counted ground-truth instances of the class.
    pub truth: usize,
    /// Of those, matched by a chunk detection.
    pub found: usize,
    /// Of those, matched by a detection with this label.
    pub found_same_class: usize,
    /// Detections with this label, less those matched to ignored slivers.
    pub detections: usize,
    /// Of those, matched to nothing.
    pub false_positives: usize,
    /// found / truth.
    pub recall: f64,
    /// (detections - false_positives) / detections.
    pub precision: f64,
}

#[derive(Debug, Clone, Default)]
struct ClassTally {
    truth: usize,
    found: usize,
    found_same: usize,
    detections: usize,
    fp: usize,
}

/// Running TargetNet figures.
#[derive(Debug, Clone, Default)]
pub struct TargetTally {
    /// Images seen.
    pub images: usize,
    /// Chunks, class-agnostic.
    pub chunks: Prf,
    classes: [ClassTally; 2],
    matched_iou: Mean,
    bowl_iou: Mean,
    /// The jelly region.
    pub jelly: Prf,
    jelly_iou: Mean,
}

fn class_index(class: &str) -> Option<usize> {
    CHUNK_CLASSES.iter().position(|c| *c == class)
}

fn count(mask: &[bool]) -> usize {
    mask.iter().filter(|m| **m).count()
}

impl TargetTally {
    /// Adds one image: its detections (those `detect` returned) and its ground truth.
    pub fn add(&mut self, detections: &[Detection], truth: ImageTruth<'_>) {
        self.images += 1;
        let frames: Vec<Vec<bool>> = detections.iter().map(|d| d.mask.to_frame()).collect();
        let select = |keep: &dyn Fn(&str) -> bool| -> Vec<usize> {
            (0..detections.len())
                .filter(|i| keep(&detections[*i].class))
                .collect()
        };
        let of_truth = |keep: &dyn Fn(&str) -> bool| -> Vec<&TruthInstance> {
            truth.instances.iter().filter(|t| keep(&t.class)).collect()
        };

        // Chunks.
        let dets = select(&is_chunk);
        let gts = of_truth(&is_chunk);
        let ignore: Vec<bool> = gts
            .iter()
            .map(|t| count(&t.mask) < MIN_CHUNK_AREA_PX)
            .collect();
        let iou: Vec<Vec<f64>> = gts
            .iter()
            .map(|t| {
                dets.iter()
                    .map(|d| mask_iou(&frames[*d], &t.mask))
                    .collect()
            })
            .collect();
        let scores: Vec<f32> = dets.iter().map(|d| detections[*d].score).collect();
        let matches = greedy_match(&iou, &scores, IOU_MATCH);
        self.chunks.add(&matches, dets.len(), &ignore);
        for (t, g) in gts.iter().enumerate() {
            if let (Some(c), false) = (class_index(&g.class), ignore[t]) {
                self.classes[c].truth += 1;
            }
        }
        let mut matched = vec![None; dets.len()];
        for m in &matches {
            matched[m.detection] = Some(m.truth);
            if ignore[m.truth] {
                continue;
            }
            self.matched_iou.add(m.iou);
            let det_class = &detections[dets[m.detection]].class;
            if let Some(c) = class_index(&gts[m.truth].class) {
                self.classes[c].found += 1;
                self.classes[c].found_same += usize::from(*det_class == gts[m.truth].class);
            }
        }
        for (k, d) in dets.iter().enumerate() {
            let Some(c) = class_index(&detections[*d].class) else {
                continue;
            };
            match matched[k] {
                Some(t) if ignore[t] => {}
                Some(_) => self.classes[c].detections += 1,
                None => {
                    self.classes[c].detections += 1;
                    self.classes[c].fp += 1;
                }
            }
        }

        // The jelly region.
        let dets = select(&|c| c == JELLY);
        let gts = of_truth(&|c| c == JELLY);
        let ignore: Vec<bool> = gts
            .iter()
            .map(|t| count(&t.mask) < MIN_CHUNK_AREA_PX)
            .collect();
        let iou: Vec<Vec<f64>> = gts
            .iter()
            .map(|t| {
                dets.iter()
                    .map(|d| mask_iou(&frames[*d], &t.mask))
                    .collect()
            })
            .collect();
        let scores: Vec<f32> = dets.iter().map(|d| detections[*d].score).collect();
        let matches = greedy_match(&iou, &scores, IOU_MATCH);
        self.jelly.add(&matches, dets.len(), &ignore);
        for (row, skip) in iou.iter().zip(&ignore) {
            if !skip {
                self.jelly_iou.add(row.iter().copied().fold(0.0, f64::max));
            }
        }

        // The bowl.
        let bowl = detections
            .iter()
            .enumerate()
            .filter(|(_, d)| d.class == "bowl")
            .max_by(|a, b| a.1.score.total_cmp(&b.1.score))
            .map(|(i, _)| i);
        for t in truth.instances.iter().filter(|t| t.class == "bowl") {
            self.bowl_iou
                .add(bowl.map_or(0.0, |i| mask_iou(&frames[i], &t.mask)));
        }
    }

    /// Per chunk class.
    pub fn per_class(&self) -> Vec<ClassFigures> {
        CHUNK_CLASSES
            .iter()
            .zip(&self.classes)
            .map(|(name, c)| ClassFigures {
                class: (*name).to_owned(),
                truth: c.truth,
                found: c.found,
                found_same_class: c.found_same,
                detections: c.detections,
                false_positives: c.fp,
                recall: ratio(c.found, c.truth),
                precision: ratio(c.detections - c.fp, c.detections),
            })
            .collect()
    }

    /// Mean IoU of the matched (counted) chunks.
    pub fn matched_iou(&self) -> f64 {
        self.matched_iou.value()
    }

    /// Mean bowl IoU.
    pub fn bowl_iou(&self) -> f64 {
        self.bowl_iou.value()
    }

    /// Mean best IoU of the ground-truth jelly regions.
    pub fn jelly_region_iou(&self) -> f64 {
        self.jelly_iou.value()
    }

    /// Chunks matched by a detection of their own label, over the counted chunks.
    pub fn recall_same_class(&self) -> f64 {
        ratio(
            self.classes.iter().map(|c| c.found_same).sum(),
            self.chunks.truth,
        )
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
    use crate::mask::Mask;
    use lava_msg::frame::{FRAME_HEIGHT, FRAME_WIDTH};

    /// A frame mask of the rectangle [x0, x1) x [y0, y1).
    fn rect(x0: usize, y0: usize, x1: usize, y1: usize) -> Vec<bool> {
        let mut m = vec![false; FRAME_WIDTH * FRAME_HEIGHT];
        for y in y0..y1 {
            for x in x0..x1 {
                m[y * FRAME_WIDTH + x] = true;
            }
        }
        m
    }

    fn det(class: &str, score: f32, frame: &[bool]) -> Detection {
        Detection {
            class: class.to_owned(),
            label: 0,
            score,
            bbox: [0.0; 4],
            mask: Mask::from_frame(frame, 320, 320).unwrap(),
        }
    }

    fn truth(class: &str, mask: Vec<bool>) -> TruthInstance {
        TruthInstance {
            class: class.to_owned(),
            mask,
        }
    }

    #[test]
    fn one_detection_over_two_chunks_finds_one() {
        // Two touching 40x40 tofu chunks; one detection covering both has IoU 0.5 with each.
        let gts = vec![
            truth("bowl", rect(100, 100, 500, 400)),
            truth("tofu", rect(200, 200, 240, 240)),
            truth("tofu", rect(240, 200, 280, 240)),
        ];
        let dets = vec![
            det("bowl", 0.99, &rect(100, 100, 500, 400)),
            det("tofu", 0.9, &rect(200, 200, 280, 240)),
        ];
        let mut t = TargetTally::default();
        t.add(&dets, ImageTruth { instances: &gts });
        assert_eq!((t.chunks.tp, t.chunks.fp, t.chunks.truth), (1, 0, 2));
        assert_eq!(t.chunks.recall(), 0.5);
        assert!(t.bowl_iou() > 0.99);
        let tofu = &t.per_class()[0];
        assert_eq!((tofu.truth, tofu.found, tofu.detections), (2, 1, 1));
    }

    #[test]
    fn duplicates_slivers_and_jelly() {
        let gts = vec![
            truth("fruit", rect(200, 200, 240, 240)),
            truth("fruit", rect(400, 200, 406, 206)), // 36 px: ignored
            truth("jelly", rect(100, 300, 300, 400)),
        ];
        let dets = vec![
            det("fruit", 0.9, &rect(200, 200, 240, 240)),
            det("tofu", 0.8, &rect(202, 200, 240, 240)), // duplicate: false positive
            det("fruit", 0.7, &rect(400, 200, 406, 206)), // on the sliver: not counted
            det("jelly", 0.95, &rect(100, 300, 300, 380)),
        ];
        let mut t = TargetTally::default();
        t.add(&dets, ImageTruth { instances: &gts });
        assert_eq!((t.chunks.tp, t.chunks.fp, t.chunks.truth), (1, 1, 1));
        assert_eq!(t.chunks.precision(), 0.5);
        let per = t.per_class();
        assert_eq!((per[0].detections, per[0].false_positives), (1, 1));
        assert_eq!((per[1].detections, per[1].false_positives), (1, 0));
        assert_eq!(t.recall_same_class(), 1.0);
        assert_eq!((t.jelly.tp, t.jelly.fp, t.jelly.truth), (1, 0, 1));
        assert!((t.jelly_region_iou() - 0.8).abs() < 0.01);
        // No bowl in the truth: no bowl figure.
        assert_eq!(t.bowl_iou(), 0.0);
    }

    #[test]
    fn missing_jelly_is_a_miss() {
        let gts = vec![truth("jelly", rect(100, 300, 300, 400))];
        let mut t = TargetTally::default();
        t.add(&[], ImageTruth { instances: &gts });
        assert_eq!((t.jelly.tp, t.jelly.truth), (0, 1));
        assert_eq!(t.jelly_region_iou(), 0.0);
        assert!(!is_chunk("jelly") && !is_chunk("bowl") && is_chunk("tofu"));
    }
}
