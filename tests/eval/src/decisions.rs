//! `lava-eval decisions`: how often vision's decision agrees with the one the policy makes on
//! the simulator's truth, frame by frame: a fresh bowl of a random set-up (chunk counts vary,
//! placements follow the seed), settled, seen from the observation pose under the camera's
//! randomised appearance, decided on by the real pipeline, and scored with [`agrees`].
//!
//! Owns [`DecisionScore`] and [`score_decisions`]. Invariant: deterministic per seed; the
//! seeds used here are never used for training or tuning the networks (see the model cards).

use crate::setup::{Setup, GRID};
use crate::truth::{agrees, truth_decision};
use lava_config::{FoodKind, WorkcellConfig, WorldConfig};
use lava_sim::camera::truth::{count_visible, take_truth};
use lava_sim::camera::{CameraModel, Frame, Randomisation};
use lava_sim::scene::BowlWorld;
use lava_vision::pipeline::{FrameView, Pipeline};
use serde::Serialize;
use std::collections::BTreeMap;

/// Agreement over some frames.
#[derive(Debug, Clone, Default, Serialize)]
pub struct DecisionScore {
    /// Frames decided on.
    pub frames: usize,
    /// Frames whose decision agreed with the truth's.
    pub agreed: usize,
    /// Frames without a decision (an error).
    pub errors: usize,
    /// Per food kind: (frames, agreed).
    pub per_food: BTreeMap<String, (usize, usize)>,
    /// One line per disagreement: frame, set-up, vision's and the truth's primitive.
    pub misses: Vec<String>,
}

impl DecisionScore {
    /// agreed / frames (0 for none).
    pub fn rate(&self) -> f64 {
        if self.frames == 0 {
            0.0
        } else {
            self.agreed as f64 / self.frames as f64
        }
    }
}

fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The world of frame `i`: the set-ups in turn, chunk counts 1 to 5 (1 to 3 in soup).
fn frame_world(base: &WorldConfig, seed: u64, i: usize) -> (Setup, WorldConfig) {
    let setup = GRID[i % GRID.len()];
    let s = mix(seed ^ (i as u64).wrapping_mul(0x5851_f42d_4c95_7f2d));
    let mut w = setup.world(base, s);
    if setup.kind.has_chunks() {
        let most = if setup.kind == FoodKind::SoupTofu {
            3
        } else {
            5
        };
        w.food.chunks = 1 + (s >> 7) as usize % most;
    }
    (setup, w)
}

/// Which frames to score.
#[derive(Debug, Clone, Copy)]
pub struct DecisionRun<'a> {
    /// Frames.
    pub frames: usize,
    /// Seed.
    pub seed: u64,
    /// Write every frame as a PNG here.
    pub dump: Option<&'a std::path::Path>,
}

/// Scores `run.frames` frames from `run.seed` with `pipeline` (LAVA) in `workcell`.
pub fn score_decisions(
    pipeline: &mut Pipeline,
    base: &WorldConfig,
    workcell: &WorkcellConfig,
    policy: &lava_config::vision::PolicyParams,
    run: DecisionRun,
    mut progress: impl FnMut(usize),
) -> DecisionScore {
    let DecisionRun { frames, seed, dump } = run;
    let mut score = DecisionScore::default();
    let flange = lava_kinematics::forward(&workcell.observation_q);
    for i in 0..frames {
        progress(i);
        let (setup, cfg) = frame_world(base, seed, i);
        let Ok(mut world) = BowlWorld::new(&cfg) else {
            score.errors += 1;
            continue;
        };
        world.settle(400);
        let camera = CameraModel::new(&cfg.camera);
        let look = Randomisation::draw(&cfg.camera, mix(seed ^ 0xa5a5 ^ i as u64));
        let frame = Frame::capture(&world, &camera, &flange, &look);
        let mut truth = take_truth(&world, i as u64, 0);
        count_visible(&mut truth, &frame);
        let mut want = truth_decision(&truth, cfg.food.chunk_size as f32, workcell, policy);
        if want.depth.is_some() {
            // A fresh bowl: the depth to scoop at is the depth it was served at (DepthNet's
            // target; the settled level of a lattice of grains sits a few mm lower).
            want.depth = Some(cfg.food.depth as f32);
        }
        let pose = camera.pose(&flange).to_homogeneous();
        let mut camera_pose = [0.0; 16];
        for (k, v) in camera_pose.iter_mut().enumerate() {
            *v = pose[(k / 4, k % 4)];
        }
        pipeline.new_bowl();
        let view = FrameView {
            sequence: i as u64 + 1,
            capture_ns: 1,
            width: frame.width,
            height: frame.height,
            rgb: &frame.rgb,
            intrinsics: camera.k,
            camera_pose,
        };
        let entry = score
            .per_food
            .entry(setup.kind.name().to_owned())
            .or_default();
        entry.0 += 1;
        score.frames += 1;
        match pipeline.decide(&view) {
            Ok(o) => {
                let target = o.decision.target.map(|t| t.centroid);
                if agrees(&want, &o.decision.action, target) {
                    score.agreed += 1;
                    entry.1 += 1;
                } else {
                    score.misses.push(format!(
                        "frame {i} {} ({} chunks): vision {:?} {:?}, truth {} {:?} depth {:?}",
                        setup.name,
                        cfg.food.chunks,
                        o.decision.action,
                        target.map(|t| [t.x, t.y]),
                        want.primitive,
                        want.target.map(|t| [t.x, t.y]),
                        want.depth,
                    ));
                }
            }
            Err(e) => {
                score.errors += 1;
                score
                    .misses
                    .push(format!("frame {i} {}: no decision: {e}", setup.name));
            }
        }
        if let Some(dir) = dump {
            let path = dir.join(format!("frame_{i:04}_{}.png", setup.name));
            let _ =
                lava_sim::camera::png_io::write_rgb(&path, frame.width, frame.height, &frame.rgb);
        }
    }
    score
}
