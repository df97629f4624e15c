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
        } => {
            let _ = writeln!(
                t,
                "images = {images}\nbin_accuracy = {bin_accuracy:.4}\nmae_m = {mae_m:.5}"
            );
        }
        EvalReport::TargetNet {
            images,
            chunks,
            chunk_detection,
            matched_iou,
            bowl_iou,
        } => {
            let _ = writeln!(
                t,
                "images = {images}\nchunks = {chunks}\nchunk_detection = {chunk_detection:.4}\nmatched_mask_iou = {matched_iou:.4}\nbowl_mask_iou = {bowl_iou:.4}"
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
