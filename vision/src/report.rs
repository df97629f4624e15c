//! The decision as one JSON object (`lava-vision run` prints one line per decision on stdout;
//! `lava-vision infer --json` one per file).
//!
//! Owns [`decision_json`]. Invariant: every field is a plain number or string, in metres,
//! radians and milliseconds; nothing is omitted when it does not apply (it is `null`).

use crate::pipeline::Outcome;
use crate::policy::Action;
use lava_msg::PrimitiveCommand;
use serde_json::{json, Value};

/// The JSON object of one decision: the command, the frame it came from, and why.
pub fn decision_json(
    cmd: &PrimitiveCommand,
    frame_sequence: u64,
    o: &Outcome,
    published_ns: u64,
) -> Value {
    let d = &o.decision;
    let params = match d.action {
        Action::WallGuidedScoop { delta, gamma } => json!({"delta": delta, "gamma": gamma}),
        Action::Align { delta, gamma, push } => {
            json!({"delta": delta, "gamma": gamma, "push": push})
        }
        Action::DirectScoop { depth } => json!({"depth": depth}),
        Action::FixedScoop | Action::BowlDone => json!({}),
    };
    let pick_name = |p: u32| match p {
        lava_msg::decision::PICK_TAKEN => "taken",
        lava_msg::decision::PICK_NOT_FOUND => "not_found",
        _ => "none",
    };
    let target = d.target.map(|t| {
        json!({
            "class": format!("{:?}", t.class).to_lowercase(),
            "centroid": [t.centroid.x, t.centroid.y],
            "delta": t.delta,
            "extent": t.extent,
            "area_px": t.area_px,
        })
    });
    json!({
        "sequence": cmd.header.sequence,
        "frame": frame_sequence,
        "capture_ns": cmd.header.capture_ns,
        "published_ns": published_ns,
        "latency_ms": published_ns.saturating_sub(cmd.header.capture_ns) as f64 / 1e6,
        "primitive": d.action.name(),
        "params": params,
        "region": d.region.map(|r| r.name()),
        "target": target,
        "why": d.why,
        "turn_bowl": d.turn_bowl,
        "bowl": cmd.bowl,
        "p_deep": o.scoop.p_deep,
        "depth_h": o.depth.map(|e| e.h_m),
        "instances": o.detections.len(),
        "food": o.scene.as_ref().map(|s| s.food.len()),
        "pick": pick_name(o.pick),
        "times_ms": o.times,
    })
}
