//! Recording `lava-vision eval` figures in the model cards: each card gets (or has replaced)
//! a `[metrics.eval]` table with the command, the dataset and the figures, so that the card
//! carries the accuracy the Rust pipeline measured on seeds never used in training.
//!
//! Invariants: only the `[metrics.eval]` table is touched (everything else in the card is kept
//! byte for byte); the card still parses after the edit (checked before it is written).

use super::EvalReport;
use crate::card::{CardError, ModelCard, NetName};
use std::fmt::Write as _;
use std::path::Path;

const HEADER: &str = "[metrics.eval]";

/// The network a report is about.
pub fn report_net(r: &EvalReport) -> NetName {
    match r {
        EvalReport::ScoopNet { .. } => NetName::ScoopNet,
        EvalReport::TargetNet { .. } => NetName::TargetNet,
        EvalReport::DepthNet { .. } => NetName::DepthNet,
    }
}

fn table(r: &EvalReport, dataset: &Path, command: &str) -> String {
    let mut t = format!("{HEADER}\n");
    let _ = writeln!(t, "command = {command:?}");
    let _ = writeln!(t, "dataset = {:?}", dataset.display().to_string());
    match r {
        EvalReport::ScoopNet {
            images,
            accuracy,
            per_kind,
        } => {
            let _ = writeln!(t, "images = {images}\naccuracy = {accuracy:.4}");
            for (k, hit, n) in per_kind {
                let _ = writeln!(t, "accuracy_{k} = {:.4}", *hit as f64 / (*n).max(1) as f64);
            }
        }
        EvalReport::DepthNet {
            images,
            bin_accuracy,
            mae_m,
            part_eaten,
            mae_part_eaten_m,
        } => {
            let _ = writeln!(
                t,
                "images = {images}\nbin_accuracy = {bin_accuracy:.4}\nmae_m = {mae_m:.5}\n\
                 part_eaten = {part_eaten}\nmae_m_part_eaten = {mae_part_eaten_m:.5}"
            );
        }
        EvalReport::TargetNet {
            images,
            score_threshold,
            chunks,
            chunk_true_positives,
            chunk_false_positives,
            chunk_precision,
            chunk_recall,
            chunk_f1,
            chunk_recall_same_class,
            per_class,
            matched_iou,
            bowl_iou,
            jelly_regions,
            jelly_true_positives,
            jelly_false_positives,
            jelly_precision,
            jelly_recall,
            jelly_region_iou,
        } => {
            let _ = writeln!(
                t,
                "matching = \"one to one at mask IoU >= 0.5, greedy by descending score (640x480)\"\nimages = {images}\nscore_threshold = {score_threshold}\nchunks = {chunks}\nchunk_true_positives = {chunk_true_positives}\nchunk_false_positives = {chunk_false_positives}\nchunk_precision = {chunk_precision:.4}\nchunk_recall = {chunk_recall:.4}\nchunk_f1 = {chunk_f1:.4}\nchunk_recall_same_class = {chunk_recall_same_class:.4}\nmatched_mask_iou = {matched_iou:.4}\nbowl_mask_iou = {bowl_iou:.4}"
            );
            for c in per_class {
                let k = &c.class;
                let _ = writeln!(
                    t,
                    "{k}_instances = {}\n{k}_precision = {:.4}\n{k}_recall = {:.4}",
                    c.truth, c.precision, c.recall
                );
            }
            let _ = writeln!(
                t,
                "jelly_regions = {jelly_regions}\njelly_true_positives = {jelly_true_positives}\njelly_false_positives = {jelly_false_positives}\njelly_precision = {jelly_precision:.4}\njelly_recall = {jelly_recall:.4}\njelly_region_iou = {jelly_region_iou:.4}"
            );
        }
    }
    t
}

/// `text` without its `[metrics.eval]` table.
fn without_eval(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            skipping = t == HEADER;
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// Writes `report` into the card of its network in `models`.
pub fn record(
    models: &Path,
    report: &EvalReport,
    dataset: &Path,
    command: &str,
) -> Result<(), CardError> {
    let path = crate::nets::card_path(models, report_net(report));
    let text = std::fs::read_to_string(&path).map_err(|source| CardError::Read {
        path: path.clone(),
        source,
    })?;
    let mut new = without_eval(&text);
    while new.ends_with("\n\n") {
        new.pop();
    }
    new.push('\n');
    new.push_str(&table(report, dataset, command));
    ModelCard::parse(&path, &new)?;
    std::fs::write(&path, new).map_err(|source| CardError::Read { path, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_eval_table_is_replaced() {
        let card = "a = 1\n[metrics]\nx = 2\n[metrics.eval]\nold = 3\n[other]\ny = 4\n";
        assert_eq!(
            without_eval(card),
            "a = 1\n[metrics]\nx = 2\n[other]\ny = 4\n"
        );
    }
}
