//! One decision from one frame: ScoopNet (wide or deep) -> TargetNet (wide; and the bowl) or
//! DepthNet (deep) -> the mid-level policy -> a [`PrimitiveCommand`] in the observed bowl.
//!
//! Owns [`Pipeline`], [`FrameView`], [`Outcome`], [`StageTimes`] and [`DecideError`].
//! Invariants: a frame gives a command or a typed error, never a guess: a NaN in any network
//! output, a frame of the wrong size, a camera pose that is not a rigid transform, or no bowl
//! is an error and no command; the command carries the frame's capture time and the bowl
//! pose the decision was made in (when TargetNet finds food but not the bowl, the bowl last
//! seen, or the workcell's nominal one); TargetNet runs on every wide frame and on deep frames when
//! no bowl has been seen yet or every `bowl_refresh_deep` deep decisions (DepthNet does not
//! see the bowl), so a moved bowl is followed.

use crate::nets::{DepthEstimate, Detection, InferError, Networks, ScoopDecision};
use crate::policy::{
    build_scene, build_scene_in, decide_deep, decide_fts, decide_wide, food_is_deep, jelly_sweep,
    jelly_turn, marks_deep_bowl, shows_jelly, shows_sparse_layer, slows_near_rim,
    sweep_sparse_layer, vary_stuck, Action, BowlEstimate, BowlGeometry, CameraView, Decision,
    DeepDig, Food, LavaLow, LavaLowParams, Observation, ObservedClass, PolicyKind, PolicyParams,
    Scene, SceneError, SceneParams, StuckChunks, HIDDEN_SCOOP, JELLY_SCOOP, JELLY_SWEEP,
    SPARSE_SCOOP,
};
use crate::preprocess::Image;
use lava_config::WorkcellConfig;
use lava_msg::decision::{PICK_NONE, PICK_NOT_FOUND, PICK_TAKEN};
use lava_msg::frame::{FRAME_BYTES, FRAME_HEIGHT, FRAME_WIDTH};
use lava_msg::{Header, PrimitiveCommand};
use std::time::Instant;
use thiserror::Error;

/// Why a frame gave no decision.
#[derive(Debug, Error)]
pub enum DecideError {
    /// The frame is not a 640 x 480 RGB image.
    #[error("frame {sequence} is {width} x {height} with {bytes} bytes; a 640 x 480 RGB frame is expected")]
    FrameSize {
        /// The frame's sequence number.
        sequence: u64,
        /// Width it says.
        width: usize,
        /// Height it says.
        height: usize,
        /// Bytes it has.
        bytes: usize,
    },
    /// The intrinsics or the camera pose are not usable.
    #[error("frame {0}: the camera pose or intrinsics are not finite or not a rigid transform")]
    BadPose(u64),
    /// A network failed.
    #[error(transparent)]
    Infer(#[from] InferError),
    /// A network's output is not finite.
    #[error("{net} gave a non-finite {what}")]
    NotFinite {
        /// Which network.
        net: &'static str,
        /// Which output.
        what: &'static str,
    },
    /// No bowl could be located.
    #[error("no bowl: {0:?}")]
    Scene(SceneError),
    /// A decision picture could not be written.
    #[error("overlay: {0}")]
    Overlay(String),
}

/// A frame as the pipeline reads it (borrowed: from shared memory, a file or a camera).
#[derive(Debug, Clone, Copy)]
pub struct FrameView<'a> {
    /// The frame's sequence number.
    pub sequence: u64,
    /// Capture time, `CLOCK_MONOTONIC` ns.
    pub capture_ns: u64,
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
    /// RGB bytes, row-major.
    pub rgb: &'a [u8],
    /// fx, fy, cx, cy.
    pub intrinsics: [f64; 4],
    /// `base_T_camera`, row-major 4x4.
    pub camera_pose: [f64; 16],
}

/// How long each stage took, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StageTimes {
    /// Frame checks and the image copy.
    pub prepare_ms: f64,
    /// ScoopNet (preprocess, run, decode).
    pub scoopnet_ms: f64,
    /// TargetNet (preprocess, run, decode), 0 when not run.
    pub targetnet_ms: f64,
    /// DepthNet, 0 when not run.
    pub depthnet_ms: f64,
    /// Scene building and the decision.
    pub policy_ms: f64,
}

/// What one frame gave.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The decision.
    pub decision: Decision,
    /// The bowl it was made in.
    pub bowl: BowlEstimate,
    /// ScoopNet's output.
    pub scoop: ScoopDecision,
    /// DepthNet's output (deep).
    pub depth: Option<DepthEstimate>,
    /// TargetNet's detections (when it ran).
    pub detections: Vec<Detection>,
    /// The scene (when TargetNet ran).
    pub scene: Option<Scene>,
    /// Stage times.
    pub times: StageTimes,
    /// What became of the operator's chosen piece (`lava_msg::decision::PICK_*`).
    pub pick: u32,
    /// The bite will be loose pieces (LAVA in a bowl that showed jelly): the command is
    /// flagged `FLAG_LOOSE_BITE`, and the controller carries it tipped back further.
    pub loose_bite: bool,
    /// The decision targets a chunk TargetNet named tofu ([`FRAGILE_CLASSES`], LAVA's only), or
    /// is a direct scoop in a bowl filled near its rim ([`slows_near_rim`]): the command is
    /// flagged `FLAG_FRAGILE`, and the controller runs the primitive slower (a dish pressing tofu
    /// fast breaks it; a fast stroke's wave spills over the rim).
    pub fragile: bool,
    /// The bite will be loose food a shaken dish sheds (LAVA's, in a bowl it takes for deep
    /// food, or one that showed jelly): the command is flagged `FLAG_GENTLE_CARRY`, and the
    /// controller lifts and carries it at its gentle acceleration.
    pub gentle_carry: bool,
}

impl Outcome {
    /// The command for this decision, in the observed bowl, from the frame captured at
    /// `capture_ns`, with sequence `sequence`.
    pub fn command(&self, sequence: u64, capture_ns: u64) -> PrimitiveCommand {
        let header = Header {
            sequence,
            capture_ns,
            publish_ns: 0,
        };
        let cmd = match self.decision.action {
            Action::WallGuidedScoop { delta, gamma } => {
                PrimitiveCommand::wall_guided_scoop(header, delta as f64, gamma as f64)
            }
            Action::Align { delta, gamma, push } => {
                PrimitiveCommand::align(header, delta as f64, gamma as f64, push as f64)
            }
            Action::DirectScoop { depth } => PrimitiveCommand::direct_scoop(header, depth as f64),
            Action::FixedScoop => PrimitiveCommand::fixed_scoop(header),
            Action::BowlDone => PrimitiveCommand::bowl_done(header),
        };
        let mut cmd = cmd.in_bowl(self.bowl.pose());
        if self.loose_bite {
            cmd = cmd.loose_bite();
        }
        if self.fragile {
            cmd = cmd.fragile();
        }
        if self.gentle_carry {
            cmd = cmd.gentle_carry();
        }
        cmd
    }
}

/// The decision pipeline: the three networks and the policy.
#[derive(Debug)]
pub struct Pipeline {
    nets: Networks,
    geometry: BowlGeometry,
    scene: SceneParams,
    policy: PolicyParams,
    kind: PolicyKind,
    lava_low: LavaLow,
    bowl_refresh_deep: u32,
    last_bowl: Option<BowlEstimate>,
    nominal_bowl: BowlEstimate,
    deep_since_bowl: u32,
    /// A point the operator chose in the image, for the next wide decision.
    pick: Option<[f32; 2]>,
    /// The controller's refusals in a row of LAVA's last plans ([`Pipeline::note_refused`]).
    refused_in_a_row: u32,
    /// Turning strokes (jelly scoops and sweeps, a sparse layer's strokes) carried out this
    /// bowl (each next one turns: `jelly_turn`).
    turning_strokes: u32,
    /// Whether the last decision was a turning stroke.
    last_turned: bool,
    /// How much deeper than h LAVA's direct scoops go this bowl.
    dig: DeepDig,
    /// Where chunks stayed through LAVA's scoops this bowl.
    stuck: StuckChunks,
    /// ScoopNet called this bowl deep with at least `decide::DEEP_BOWL_P`.
    deep_bowl: bool,
    /// TargetNet named jelly in this bowl ([`shows_jelly`]): it never holds a bed.
    jelly_bowl: bool,
    /// Last strokes made through this jelly bowl once it looked clear ([`jelly_sweep`]).
    jelly_sweeps: u32,
    /// Deep food in this bowl thinned to a sparse last layer ([`shows_sparse_layer`]).
    sparse_layer: bool,
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

impl Pipeline {
    /// A pipeline over loaded networks, for the workcell's bowl, with the policy's settings.
    pub fn new(
        nets: Networks,
        workcell: &WorkcellConfig,
        policy: &lava_config::vision::PolicyParams,
    ) -> Pipeline {
        let params = PolicyParams::from_config(policy);
        Pipeline {
            nets,
            geometry: BowlGeometry::from_workcell(workcell),
            scene: SceneParams::from_config(policy),
            policy: params,
            kind: PolicyKind::Lava,
            lava_low: LavaLow::new(LavaLowParams::default()),
            bowl_refresh_deep: policy.bowl_refresh_deep.max(1),
            last_bowl: None,
            nominal_bowl: BowlEstimate {
                centre: glam::Vec2::new(workcell.bowl.pose[0] as f32, workcell.bowl.pose[1] as f32),
                z: workcell.bowl.pose[2] as f32,
                yaw: workcell.bowl.pose[3] as f32,
                rim_radius: (workcell.bowl.rim_radius + workcell.bowl.wall) as f32,
                inliers: 0,
            },
            deep_since_bowl: 0,
            pick: None,
            refused_in_a_row: 0,
            turning_strokes: 0,
            last_turned: false,
            dig: DeepDig::new(params.dig),
            stuck: StuckChunks::new(),
            deep_bowl: false,
            jelly_bowl: false,
            jelly_sweeps: 0,
            sparse_layer: false,
        }
    }

    /// The operator chose the piece at pixel `px` (or nobody chose, `None`): wide decisions
    /// target the chunk there, if it is one TargetNet found, until this is called again
    /// (the live loop clears it once the bite is published).
    pub fn set_pick(&mut self, px: Option<[f32; 2]>) {
        self.pick = px;
    }

    /// The bowl geometry.
    pub fn geometry(&self) -> &BowlGeometry {
        &self.geometry
    }

    /// The scene-building thresholds.
    pub fn scene_params(&self) -> &SceneParams {
        &self.scene
    }

    /// The policy's parameters.
    pub fn policy(&self) -> &PolicyParams {
        &self.policy
    }

    /// The decision picture of `outcome` (made on `frame`) as 640 x 480 RGB bytes.
    pub fn overlay_rgb(
        &self,
        frame: &FrameView,
        outcome: &Outcome,
    ) -> Result<Vec<u8>, DecideError> {
        let view = CameraView::new(frame.intrinsics, &frame.camera_pose)
            .ok_or(DecideError::BadPose(frame.sequence))?;
        crate::overlay::overlay_rgb(
            frame.rgb,
            outcome,
            &view,
            &self.geometry,
            &self.policy,
            self.scene.chunk_height,
        )
        .map_err(|e| DecideError::Overlay(e.to_string()))
    }

    /// Writes the decision picture of `outcome` (made on `frame`) to `path`.
    pub fn write_overlay(
        &self,
        path: &std::path::Path,
        frame: &FrameView,
        outcome: &Outcome,
    ) -> Result<(), DecideError> {
        let view = CameraView::new(frame.intrinsics, &frame.camera_pose)
            .ok_or(DecideError::BadPose(frame.sequence))?;
        crate::overlay::write_overlay(
            path,
            frame.rgb,
            outcome,
            &view,
            &self.geometry,
            &self.policy,
            self.scene.chunk_height,
        )
        .map_err(|e| DecideError::Overlay(e.to_string()))
    }

    /// The networks (for their cards).
    pub fn networks(&self) -> &Networks {
        &self.nets
    }

    /// The same pipeline running `kind` (LAVA, or one of the paper's baselines).
    pub fn with_policy(mut self, kind: PolicyKind) -> Pipeline {
        self.kind = kind;
        self
    }

    /// The policy it runs.
    pub fn kind(&self) -> PolicyKind {
        self.kind
    }

    /// Forgets the last bowl and the baselines' counts (a new bowl is served).
    pub fn new_bowl(&mut self) {
        self.last_bowl = None;
        self.deep_since_bowl = 0;
        self.refused_in_a_row = 0;
        self.turning_strokes = 0;
        self.last_turned = false;
        self.dig.new_bowl();
        self.stuck.new_bowl();
        self.lava_low.new_bowl();
        self.deep_bowl = false;
        self.jelly_bowl = false;
        self.jelly_sweeps = 0;
        self.sparse_layer = false;
    }

    /// The controller refused the last command (its plan broke a limit: for some headings
    /// the arm's wrist cannot follow the stroke). LAVA's next wall-guided scoop or align then
    /// turns its heading by [`refusal_turn`] instead of asking for the same plan again.
    pub fn note_refused(&mut self) {
        self.refused_in_a_row = self.refused_in_a_row.saturating_add(1);
    }

    /// The controller carried out the last command.
    pub fn note_done(&mut self) {
        self.refused_in_a_row = 0;
        if self.last_turned {
            self.turning_strokes = self.turning_strokes.saturating_add(1);
        }
        self.dig.scoop_done();
    }

    /// Decides for one frame.
    pub fn decide(&mut self, frame: &FrameView) -> Result<Outcome, DecideError> {
        let mut times = StageTimes::default();
        // Only a direct scoop decided on this frame counts toward the dig once it is done.
        self.dig.decided(None);
        let t = Instant::now();
        let image = check_frame(frame)?;
        let view = CameraView::new(frame.intrinsics, &frame.camera_pose)
            .ok_or(DecideError::BadPose(frame.sequence))?;
        times.prepare_ms = ms(t);

        let scoop = if self.kind == PolicyKind::Fts {
            // FTS does not tell foods apart.
            ScoopDecision {
                p_deep: 0.0,
                deep: false,
            }
        } else {
            let t = Instant::now();
            let scoop = self.nets.scoopnet.decide(&image)?;
            times.scoopnet_ms = ms(t);
            scoop
        };
        if !scoop.p_deep.is_finite() {
            return Err(DecideError::NotFinite {
                net: "scoopnet",
                what: "probability",
            });
        }
        let need_bowl = !scoop.deep
            || self.last_bowl.is_none()
            || self.deep_since_bowl + 1 >= self.bowl_refresh_deep;
        let (mut detections, mut scene) = if need_bowl {
            let (detections, scene) = self.look_at_bowl(&image, &view, &mut times)?;
            (detections, Some(scene))
        } else {
            self.deep_since_bowl += 1;
            (Vec::new(), None)
        };
        let bowl = match (&scene, self.last_bowl) {
            (Some(s), _) => s.bowl,
            (None, Some(b)) => b,
            (None, None) => return Err(DecideError::Scene(SceneError::NoBowl)),
        };
        let mut pick = PICK_NONE;
        let (decision, depth) = if self.kind == PolicyKind::Fts {
            (decide_fts(), None)
        } else if self.kind == PolicyKind::LavaLow {
            (self.lava_low.decide(scoop.deep, &self.policy), None)
        } else if self.deep_food(&scoop, scene.as_ref()) {
            let t = Instant::now();
            let depth = self.nets.depthnet.estimate(&image)?;
            times.depthnet_ms = ms(t);
            if depth.h_m < self.policy.deep_clear_depth {
                // A low level ends the bowl only where the floor shows: look at it.
                self.look_unless_seen(&mut scene, &mut detections, &image, &view, &mut times)?;
            }
            let t = Instant::now();
            let floor_visible = scene.as_ref().and_then(|s| s.floor_visible);
            let decision = decide_deep(
                depth.h_m,
                floor_visible,
                self.dig.dig(),
                &self.geometry,
                &self.policy,
            )
            .ok_or(DecideError::NotFinite {
                net: "depthnet",
                what: "depth",
            })?;
            self.sparse_layer |= shows_sparse_layer(floor_visible, &self.policy);
            let decision = if self.sparse_layer {
                sweep_sparse_layer(decision, &self.geometry, &self.policy)
            } else {
                decision
            };
            let scooped = matches!(decision.action, Action::DirectScoop { .. });
            self.dig.decided(scooped.then_some(depth.h_m));
            times.policy_ms += ms(t);
            self.last_turned = decision.why == SPARSE_SCOOP;
            let decision = turned(self.turning(decision), self.refused_in_a_row);
            (decision, Some(depth))
        } else {
            let t = Instant::now();
            let policy = self.wide_policy();
            let scene = scene
                .as_ref()
                .ok_or(DecideError::Scene(SceneError::NoBowl))?;
            // A pick lasts until the caller clears it (the bite went out); one on no chunk is
            // reported once and forgotten.
            let (decision, picked) = match self.pick {
                Some(px) => match picked_scene(scene, &view, px, self.scene.chunk_height) {
                    Some(only) => (decide_wide(&only, &self.geometry, &policy), PICK_TAKEN),
                    None => {
                        self.pick = None;
                        (decide_wide(scene, &self.geometry, &policy), PICK_NOT_FOUND)
                    }
                },
                None => {
                    let others = self.stuck.without_stuck(scene);
                    let d = decide_wide(others.as_ref().unwrap_or(scene), &self.geometry, &policy);
                    // A target at a set-aside place means every chunk is (the others would
                    // have been decided on): try it another way.
                    let stuck_target = d.target.is_some_and(|t| {
                        t.class == ObservedClass::Chunk && self.stuck.is_set_aside(t.centroid)
                    });
                    let d = if stuck_target {
                        vary_stuck(d, self.stuck.run(), &self.geometry, &policy)
                    } else {
                        d
                    };
                    (d, PICK_NONE)
                }
            };
            let chunk = decision
                .target
                .filter(|f| f.class == ObservedClass::Chunk)
                .map(|f| f.centroid);
            self.stuck.decided(chunk);
            pick = picked;
            times.policy_ms += ms(t);
            let decision = if self.jelly_bowl {
                jelly_sweep(decision, self.jelly_sweeps, &self.geometry, &policy)
            } else {
                decision
            };
            if decision.why == JELLY_SWEEP {
                self.jelly_sweeps = self.jelly_sweeps.saturating_add(1);
            }
            self.last_turned = decision.why == JELLY_SCOOP
                || decision.why == JELLY_SWEEP
                || (self.jelly_bowl && decision.why == HIDDEN_SCOOP);
            (turned(self.turning(decision), self.refused_in_a_row), None)
        };
        let lava = self.kind == PolicyKind::Lava;
        let near_rim = depth
            .as_ref()
            .is_some_and(|d| slows_near_rim(&decision, d.h_m, &self.geometry, &self.policy));
        let fragile =
            lava && (near_rim || decision.target.is_some_and(|t| is_fragile(&t, &detections)));
        let gentle_carry = lava && (depth.is_some() || self.jelly_bowl);
        Ok(Outcome {
            decision,
            bowl,
            scoop,
            depth,
            detections,
            scene,
            times,
            pick,
            loose_bite: lava && self.jelly_bowl,
            fragile,
            gentle_carry,
        })
    }

    /// `decision` turned by [`jelly_turn`] of the turning strokes made so far when it is one
    /// itself (`last_turned`: a jelly scoop or sweep, a sparse layer's stroke), else as it is.
    fn turning(&self, decision: Decision) -> Decision {
        if self.last_turned {
            turned_by(decision, jelly_turn(self.turning_strokes))
        } else {
            decision
        }
    }

    /// The policy's settings for a wide decision: a bowl that showed jelly is clear only when
    /// `jelly_clear_floor_visible` of its floor shows ([`shows_jelly`]).
    fn wide_policy(&self) -> PolicyParams {
        let mut policy = self.policy;
        if self.jelly_bowl {
            policy.clear_floor_visible = policy.jelly_clear_floor_visible;
        }
        policy
    }

    /// Whether LAVA treats this frame's food as deep ([`food_is_deep`]), remembering for the
    /// rest of the bowl whether it showed jelly ([`shows_jelly`]: [`Self::wide_policy`] reads
    /// it) and a confident deep call or a bed outside a jelly bowl ([`marks_deep_bowl`]).
    fn deep_food(&mut self, scoop: &ScoopDecision, scene: Option<&Scene>) -> bool {
        let instances = scene.map(|s| s.food.len());
        self.jelly_bowl |= scene.is_some_and(shows_jelly);
        self.deep_bowl |= marks_deep_bowl(
            scoop.p_deep,
            scoop.deep,
            instances,
            scene.and_then(|s| s.floor_visible),
            self.jelly_bowl,
        );
        food_is_deep(scoop.deep, self.deep_bowl, instances)
    }

    /// [`Self::look_at_bowl`] unless this frame's `scene` is already there (then as it was).
    fn look_unless_seen(
        &mut self,
        scene: &mut Option<Scene>,
        detections: &mut Vec<Detection>,
        image: &Image,
        view: &CameraView,
        times: &mut StageTimes,
    ) -> Result<(), DecideError> {
        if scene.is_none() {
            let (d, s) = self.look_at_bowl(image, view, times)?;
            *detections = d;
            *scene = Some(s);
        }
        Ok(())
    }

    /// TargetNet on `image` and the scene it shows (timed into `times`); remembers the bowl.
    fn look_at_bowl(
        &mut self,
        image: &Image,
        view: &CameraView,
        times: &mut StageTimes,
    ) -> Result<(Vec<Detection>, Scene), DecideError> {
        let t = Instant::now();
        let detections = self.nets.targetnet.detect(image)?;
        times.targetnet_ms = ms(t);
        let t = Instant::now();
        let scene = self.scene_of(&detections, view)?;
        times.policy_ms += ms(t);
        self.last_bowl = Some(scene.bowl);
        self.deep_since_bowl = 0;
        Ok((detections, scene))
    }

    fn scene_of(&self, detections: &[Detection], view: &CameraView) -> Result<Scene, DecideError> {
        if let Some(d) = detections.iter().find(|d| !d.score.is_finite()) {
            let _ = d;
            return Err(DecideError::NotFinite {
                net: "targetnet",
                what: "score",
            });
        }
        let observations: Vec<Observation> = observed(detections)
            .map(|(d, class)| Observation {
                class,
                score: d.score,
                mask: &d.mask,
            })
            .collect();
        match build_scene(&observations, view, &self.geometry, &self.scene) {
            Ok(scene) => Ok(scene),
            // The bowl was not found but food was: the bowl has not moved since it was last
            // seen (or stands where the workcell says).
            Err(SceneError::NoBowl | SceneError::NoRim)
                if observations.iter().any(|o| o.class != ObservedClass::Bowl) =>
            {
                let bowl = self.last_bowl.unwrap_or(self.nominal_bowl);
                Ok(build_scene_in(
                    bowl,
                    &observations,
                    view,
                    &self.geometry,
                    &self.scene,
                ))
            }
            Err(e) => Err(DecideError::Scene(e)),
        }
    }
}

/// TargetNet's classes whose chunks break under a dish pressing them fast (fruit pieces are
/// rigid: in the simulated world only tofu breaks, and a slower stroke only costs time).
pub const FRAGILE_CLASSES: [&str; 1] = ["tofu"];

/// The detections the policy uses and their classes, in the order of the scene's observations:
/// a [`Food`]'s `index` is its place here.
fn observed(detections: &[Detection]) -> impl Iterator<Item = (&Detection, ObservedClass)> {
    detections
        .iter()
        .filter_map(|d| ObservedClass::from_name(&d.class).map(|class| (d, class)))
}

/// Whether `target` is a chunk TargetNet named one of [`FRAGILE_CLASSES`] in `detections`
/// (the frame its scene came from).
fn is_fragile(target: &Food, detections: &[Detection]) -> bool {
    target.class == ObservedClass::Chunk
        && observed(detections)
            .nth(target.index)
            .is_some_and(|(d, _)| FRAGILE_CLASSES.contains(&d.class.as_str()))
}

/// The heading change after `refusals` refusals in a row, rad: 0, then +0.3, -0.3, +0.6,
/// -0.6, ... (a stroke 0.3 rad off still sweeps a target 4 cm out within the dish's width).
pub fn refusal_turn(refusals: u32) -> f32 {
    if refusals == 0 {
        return 0.0;
    }
    let step = 0.3 * refusals.div_ceil(2).min(3) as f32;
    if refusals % 2 == 1 {
        step
    } else {
        -step
    }
}

/// `d` with its heading turned after `refusals` refusals (wall-guided scoops and aligns).
fn turned(d: Decision, refusals: u32) -> Decision {
    turned_by(d, refusal_turn(refusals))
}

/// `d` with its heading (wall-guided scoops and aligns) turned by `turn` rad.
fn turned_by(mut d: Decision, turn: f32) -> Decision {
    match &mut d.action {
        Action::WallGuidedScoop { gamma, .. } | Action::Align { gamma, .. } if turn != 0.0 => {
            *gamma = crate::policy::decide::wrap(*gamma + turn);
        }
        _ => {}
    }
    d
}

/// How far from a chunk's centroid (beyond its extent) a chosen point still picks it, m.
const PICK_SLACK: f32 = 0.01;

/// `scene` with only the chunk under pixel `px` (on the plane `chunk_height` above the
/// floor), or `None` when the point is on no chunk.
fn picked_scene(
    scene: &Scene,
    view: &CameraView,
    px: [f32; 2],
    chunk_height: f32,
) -> Option<Scene> {
    let base = view.pixel_to_plane(px, scene.bowl.z + chunk_height)?;
    let at = scene.bowl.to_bowl(base);
    let chunk = scene
        .food
        .iter()
        .filter(|f| f.class == ObservedClass::Chunk)
        .map(|f| (f, (f.centroid - at).length()))
        .filter(|(f, d)| *d <= f.extent + PICK_SLACK)
        .min_by(|a, b| a.1.total_cmp(&b.1))?
        .0;
    Some(Scene {
        food: vec![*chunk],
        ..scene.clone()
    })
}

fn check_frame(frame: &FrameView) -> Result<Image, DecideError> {
    if frame.width != FRAME_WIDTH || frame.height != FRAME_HEIGHT || frame.rgb.len() != FRAME_BYTES
    {
        return Err(DecideError::FrameSize {
            sequence: frame.sequence,
            width: frame.width,
            height: frame.height,
            bytes: frame.rgb.len(),
        });
    }
    Image::from_rgb("frame", frame.width, frame.height, frame.rgb.to_vec())
        .map_err(|e| DecideError::Infer(InferError::Frame(e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refused_headings_turn_one_way_then_the_other_and_stay_bounded() {
        let turns: Vec<f32> = (0..8).map(refusal_turn).collect();
        assert_eq!(turns[0], 0.0);
        assert!((turns[1] - 0.3).abs() < 1e-6 && (turns[2] + 0.3).abs() < 1e-6);
        assert!((turns[3] - 0.6).abs() < 1e-6 && (turns[4] + 0.6).abs() < 1e-6);
        assert!(turns.iter().all(|t| t.abs() <= 0.9 + 1e-6));
        let wgs = Decision {
            action: Action::WallGuidedScoop {
                delta: 0.04,
                gamma: 3.0,
            },
            target: None,
            region: None,
            why: "",
            turn_bowl: None,
        };
        let Action::WallGuidedScoop { gamma, delta } = turned(wgs, 1).action else {
            panic!("not a wall-guided scoop");
        };
        assert_eq!(delta, 0.04);
        assert!(gamma > -std::f32::consts::PI && gamma <= std::f32::consts::PI);
        assert!(
            (crate::policy::decide::wrap(gamma - 3.3)).abs() < 1e-5,
            "{gamma}"
        );
        let deep = Decision {
            action: Action::DirectScoop { depth: 0.02 },
            ..wgs
        };
        assert_eq!(
            turned(deep, 3).action,
            deep.action,
            "a direct scoop has no heading"
        );
    }
}
