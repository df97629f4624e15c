//! LAVA's mid-level decision for the wide primitive (TargetNet's scene -> wall-guided scoop or
//! align of one target) and the deep primitive (DepthNet's h -> direct scoop), and when the
//! bowl is clear. The choices and the paper's words behind them are in [`crate::policy`].
//!
//! Owns [`Region`], [`Action`], [`Decision`], [`PolicyParams`], [`region_of`], [`decide_wide`],
//! [`decide_deep`], [`food_is_deep`], [`marks_deep_bowl`], [`jelly_sweep`],
//! [`sweep_sparse_layer`] and [`vary_stuck`]. Invariants: pure functions of their inputs;
//! every parameter of an action is finite and inside the planner's domain (delta on the floor,
//! a positive push that ends near the centre, a depth in the bowl); angles are in `(-pi, pi]`.

use super::dig::DigParams;
use super::scene::{BowlGeometry, Food, ObservedClass, Scene};
use glam::Vec2;
use std::f32::consts::PI;

/// The paper's subregions of the bowl.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// "Rightmost and closest to the wall": off the centre, within the scoop sector.
    R1,
    /// "At the center of the bowl".
    R2,
    /// "Otherwise": off the centre, outside the scoop sector.
    R3,
}

impl Region {
    /// "R1", "R2", "R3".
    pub fn name(self) -> &'static str {
        match self {
            Region::R1 => "R1",
            Region::R2 => "R2",
            Region::R3 => "R3",
        }
    }
}

/// A primitive with its parameters (bowl frame, metres and radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Wall-guided scooping of the target at `delta` whose heading from the centre is
    /// `gamma + pi`.
    WallGuidedScoop {
        /// Target distance from the bowl centre, m.
        delta: f32,
        /// The paper's gamma = atan2(yb - yt, xb - xt), rad.
        gamma: f32,
    },
    /// Align: push the target toward the bowl centre.
    Align {
        /// Target distance from the bowl centre, m.
        delta: f32,
        /// gamma, rad.
        gamma: f32,
        /// How far to push, m.
        push: f32,
    },
    /// Direct scooping at food depth h.
    DirectScoop {
        /// h, m.
        depth: f32,
    },
    /// The Fixed Trajectory Scooping baseline's predefined scoop.
    FixedScoop,
    /// The bowl is clear.
    BowlDone,
}

impl Action {
    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            Action::WallGuidedScoop { .. } => "wall_guided_scoop",
            Action::Align { .. } => "align",
            Action::DirectScoop { .. } => "direct_scoop",
            Action::FixedScoop => "fixed_scoop",
            Action::BowlDone => "bowl_done",
        }
    }
}

/// One decision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// What to do.
    pub action: Action,
    /// The target food (wide primitive), as found in the scene.
    pub target: Option<Food>,
    /// The target's subregion.
    pub region: Option<Region>,
    /// Why, in a few words.
    pub why: &'static str,
    /// Turn the bowl by this angle (rad) once the command is done (LAVA-low's intervention).
    pub turn_bowl: Option<f32>,
}

/// The policy's parameters (see `config/vision.toml`'s `[policy]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolicyParams {
    /// Heading (bowl frame) of the wall wall-guided scoops push against, rad.
    pub scoop_heading: f32,
    /// Half-width of the R1 sector, rad.
    pub r1_half_angle: f32,
    /// R2 radius, m.
    pub centre_radius: f32,
    /// A chunk whose outermost point is within this of the floor's edge is at the wall, m.
    pub wall_band: f32,
    /// Align pushes to this distance from the centre, m.
    pub align_goal_radius: f32,
    /// Shortest push, m.
    pub min_push: f32,
    /// Deep: clear below this h, m.
    pub deep_clear_depth: f32,
    /// Deep: shallowest scoop, m.
    pub min_scoop_depth: f32,
    /// Align lands this far beyond the target's centroid (the planner's `behind_target`), m.
    pub align_behind: f32,
    /// Clearance the align landing keeps from the wall (the planner's `wall_margin`), m.
    pub align_wall_margin: f32,
    /// Distance from the centre at which a jelly region is scooped, m: 0, so that the stroke
    /// starts on the far side of the centre and pushes a whole radius of cubes to the wall
    /// (from 3 cm out it took half as much: seed 7305, 600 s, jelly-4cm 13 -> 29 % eaten).
    pub jelly_delta: f32,
    /// Width of the corridor a wall-guided stroke sweeps (the spoon's dish), m.
    pub stroke_width: f32,
    /// Length of the spoon's dish behind its tip, m.
    pub dish_length: f32,
    /// A wall-guided stroke touches down this far short of its target (the planner's
    /// `touchdown_behind`), m.
    pub touchdown_behind: f32,
    /// Wide food: the bowl is clear only when at least this share of its floor shows.
    pub clear_floor_visible: f32,
    /// Jelly: the same share for a bowl that showed jelly ([`shows_jelly`]).
    pub jelly_clear_floor_visible: f32,
    /// Deep food: the share of the floor showing from which the food left is a sparse last
    /// layer ([`shows_sparse_layer`]).
    pub sparse_floor_visible: f32,
    /// Deep food: when LAVA's direct scoops go deeper than h.
    pub dig: DigParams,
    /// Deep food: a fill closer than this to the rim scoops the difference higher, m
    /// ([`decide_deep`]).
    pub rim_freeboard: f32,
    /// Deep food: a fill closer than this to the rim is scooped slower, m ([`slows_near_rim`]).
    pub slow_freeboard: f32,
}

impl PolicyParams {
    /// From the checked configuration.
    pub fn from_config(p: &lava_config::vision::PolicyParams) -> PolicyParams {
        PolicyParams {
            scoop_heading: p.scoop_heading as f32,
            r1_half_angle: p.r1_half_angle as f32,
            centre_radius: p.centre_radius as f32,
            wall_band: p.wall_band as f32,
            align_goal_radius: p.align_goal_radius as f32,
            min_push: p.min_push as f32,
            deep_clear_depth: p.deep_clear_depth as f32,
            min_scoop_depth: p.min_scoop_depth as f32,
            align_behind: 0.02,
            align_wall_margin: 0.005,
            jelly_delta: 0.0,
            stroke_width: 0.035,
            dish_length: 0.05,
            touchdown_behind: 0.015,
            clear_floor_visible: p.clear_floor_visible as f32,
            jelly_clear_floor_visible: p.jelly_clear_floor_visible as f32,
            sparse_floor_visible: p.sparse_floor_visible as f32,
            dig: DigParams {
                window: p.dig_window as usize,
                min_drop: p.dig_min_drop as f32,
                step: p.dig_step as f32,
                max: p.dig_max as f32,
            },
            rim_freeboard: p.rim_freeboard as f32,
            slow_freeboard: p.slow_freeboard as f32,
        }
    }
}

impl Default for PolicyParams {
    fn default() -> Self {
        PolicyParams::from_config(&lava_config::vision::PolicyParams::default())
    }
}

/// `a` wrapped into `(-pi, pi]`.
pub fn wrap(a: f32) -> f32 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

/// The paper's gamma for a target at `t` (bowl frame; the centre is the origin).
pub fn gamma_of(t: Vec2) -> f32 {
    (-t.y).atan2(-t.x)
}

/// The subregion of a piece of food.
pub fn region_of(food: &Food, params: &PolicyParams) -> Region {
    if food.delta <= params.centre_radius {
        return Region::R2;
    }
    let heading = food.centroid.y.atan2(food.centroid.x);
    if wrap(heading - params.scoop_heading).abs() <= params.r1_half_angle {
        Region::R1
    } else {
        Region::R3
    }
}

fn at_wall(food: &Food, geometry: &BowlGeometry, params: &PolicyParams) -> bool {
    food.outermost.length() >= geometry.floor_radius - params.wall_band
}

/// Whether a wall-guided stroke from the centre side of `target` to the wall, along `dir`,
/// sweeps another chunk.
fn stroke_hits_other(target: &Food, dir: Vec2, others: &[&Food], params: &PolicyParams) -> bool {
    let start = target.centroid.dot(dir) - target.extent - 0.015;
    others.iter().any(|o| {
        if o.index == target.index {
            return false;
        }
        let along = o.centroid.dot(dir);
        let across = o.centroid.perp_dot(dir).abs() - target.centroid.perp_dot(dir).abs();
        along > start && across.abs() < 0.5 * params.stroke_width + o.extent
    })
}

/// Whether the dish of a wall-guided stroke at `target` along `dir` comes down on another
/// chunk: the spoon touches down `touchdown_behind` short of the target with its dish (as long
/// as `dish_length`) behind the touchdown point, on the stroke's line through the bowl centre.
/// A chunk under it is pressed onto the floor (and breaks) instead of being pushed.
fn landing_hits_other(target: &Food, dir: Vec2, others: &[&Food], params: &PolicyParams) -> bool {
    let touchdown = target.centroid.dot(dir) - params.touchdown_behind;
    others.iter().any(|o| {
        if o.index == target.index {
            return false;
        }
        let along = o.centroid.dot(dir);
        let under = along < touchdown && along + o.extent > touchdown - params.dish_length;
        under && o.centroid.perp_dot(dir).abs() < 0.5 * params.stroke_width + o.extent
    })
}

/// Whether a wall-guided stroke at `target` along `dir` meets no other chunk: none on its way
/// to the wall, none under its dish where it lands.
fn stroke_is_clear(target: &Food, dir: Vec2, others: &[&Food], params: &PolicyParams) -> bool {
    !stroke_hits_other(target, dir, others, params)
        && !landing_hits_other(target, dir, others, params)
}

/// Headings a chunk in the centre may be pushed along to a wall when the scoop heading's
/// stroke meets another chunk: every 45 degrees from the scoop heading.
fn centre_headings(params: &PolicyParams) -> impl Iterator<Item = Vec2> + '_ {
    [1.0f32, -1.0, 2.0, -2.0, 3.0, -3.0, 4.0]
        .into_iter()
        .map(move |k| Vec2::from_angle(params.scoop_heading + k * PI / 4.0))
}

fn wall_guided(target: &Food, heading: Vec2, geometry: &BowlGeometry) -> Action {
    // The target's distance along the stroke's heading, on the floor.
    let delta = target
        .centroid
        .dot(heading)
        .clamp(0.0, geometry.floor_radius - 0.01);
    Action::WallGuidedScoop {
        delta,
        gamma: wrap(heading.to_angle() + PI),
    }
}

/// Align `target` toward the centre, if the spoon can land between it and the wall.
fn align(target: &Food, geometry: &BowlGeometry, params: &PolicyParams) -> Option<Action> {
    let land = target.delta + params.align_behind;
    if land > geometry.floor_radius - params.align_wall_margin {
        return None;
    }
    let push = (target.delta - params.align_goal_radius).max(params.min_push);
    (push <= land + params.align_behind).then_some(Action::Align {
        delta: target.delta,
        gamma: wrap(gamma_of(target.centroid)),
        push,
    })
}

/// The `why` of a wall-guided scoop into jelly (the pipeline turns each one's heading from the
/// last: [`jelly_turn`]).
pub const JELLY_SCOOP: &str = "jelly: wall-guided scoop into the jelly";

/// The heading change of the `strokes`-th jelly scoop of a bowl, rad: 0, +45, -45, +90, -90,
/// +135, -135, 180 degrees, then again. Jelly is one region with no instance to aim at, so a
/// stroke along one heading only ever pushes the cubes in front of it against one stretch of
/// the wall; turning the spoon reaches the rest of the wall (where LAVA-low has the bowl
/// turned by hand).
pub fn jelly_turn(strokes: u32) -> f32 {
    const ORDER: [f32; 8] = [0.0, 1.0, -1.0, 2.0, -2.0, 3.0, -3.0, 4.0];
    let k = ORDER.get((strokes % 8) as usize).copied().unwrap_or(0.0);
    wrap(k * PI / 4.0)
}

/// Why a centre chunk with no clear stroke goes first when every R1 stroke would land on a
/// chunk. Five 25 mm tofu chunks fill the 11 cm floor as a plus (the centre and four at the
/// wall), where no stroke is clear: the R1 chunk's stroke touches down 15 mm short of it with
/// its dish over the centre chunk, which broke in 8 of 9 bowls (seeds 20261232 and 20261233,
/// 3 and 6 bowls of `lava-eval run --policies lava --configs tofu-5`); the centre chunk pushed
/// to the scoop wall carries the R1 chunk ahead of it into one bite and broke a chunk in 2 of
/// 9 (successes 1 -> 4 of 9; 3 of the others spilled a chunk over the rim instead). Pushed
/// along a diagonal, between two chunks at the wall, it broke 3 of 6 and spilled 4 of 6
/// (seed 20261233). Scored on the fresh seed 20261235 (`--configs tofu-4 --bowls 7`): with
/// / without this rule, 5 / 1 successes of 7, every other bowl one chunk broken.
pub const CROWDED_CENTRE: &str = "R2 first: every R1 stroke lands on a chunk";

/// The decision for wide food (chunks and jelly) in `scene`.
///
/// 1. R1 first, the chunk closest to the wall (largest delta) whose stroke is clear (sweeps
///    no other chunk on its way to the wall, and its dish lands on none): a wall-guided scoop
///    along its own heading from the centre.
/// 2. Then R2, the chunk nearest the centre: a wall-guided scoop along the scoop heading
///    (the stroke pushes it to the R1 wall, then scoops it there). While no R1 stroke is
///    clear, R2 goes first if its stroke is clear toward the scoop wall or, failing that,
///    toward another wall (every 45 degrees); else R1 as in 1 whose dish lands on no chunk;
///    else, with a chunk in the centre, that chunk toward the scoop wall ([`CROWDED_CENTRE`]);
///    else R1 as in 1 whose stroke sweeps no chunk, then any.
/// 3. Then R3: an align toward the centre (it becomes R2), or, for a chunk at the wall where
///    the spoon cannot land behind it, a wall-guided scoop against its own wall.
/// 4. No chunk but jelly (found, or the part of the floor that does not show while too little
///    of it does): a wall-guided scoop into it toward the scoop wall, or toward its side of the
///    bowl when the scoop sector holds none.
/// 5. Nothing, and the floor shows: the bowl is clear.
pub fn decide_wide(scene: &Scene, geometry: &BowlGeometry, params: &PolicyParams) -> Decision {
    let chunks: Vec<&Food> = scene
        .food
        .iter()
        .filter(|f| f.class == ObservedClass::Chunk)
        .collect();
    let of = |r: Region| {
        chunks
            .iter()
            .copied()
            .filter(move |f| region_of(f, params) == r)
    };
    let decision = |action, target: &Food, region, why| Decision {
        action,
        target: Some(*target),
        region: Some(region),
        why,
        turn_bowl: None,
    };
    let scoop_dir = Vec2::from_angle(params.scoop_heading);

    let mut r1: Vec<&Food> = of(Region::R1).collect();
    r1.sort_by(|a, b| b.delta.total_cmp(&a.delta));
    let own = |f: &Food| f.centroid.normalize_or(scoop_dir);
    let r1_clear = r1
        .iter()
        .find(|f| stroke_is_clear(f, own(f), &chunks, params));
    let r2 = of(Region::R2).min_by(|a, b| a.delta.total_cmp(&b.delta));
    // No R1 stroke is clear: a centre chunk goes first where its stroke is (toward the scoop
    // wall, else toward another wall).
    let r2_clear = r2.filter(|_| r1_clear.is_none()).and_then(|t| {
        std::iter::once(scoop_dir)
            .chain(centre_headings(params))
            .find(|d| stroke_is_clear(t, *d, &chunks, params))
            .map(|d| (t, d))
    });
    if let Some((t, d)) = r2_clear {
        let why = if d == scoop_dir {
            "R2: pushed to the scoop wall and scooped"
        } else {
            "R2: pushed to a clear wall and scooped"
        };
        return decision(wall_guided(t, d, geometry), t, Region::R2, why);
    }
    let landing_clear = |f: &&&Food| !landing_hits_other(f, own(f), &chunks, params);
    let stroke_clear = |f: &&&Food| !stroke_hits_other(f, own(f), &chunks, params);
    let r1_landing = r1_clear.or_else(|| r1.iter().find(landing_clear));
    // Every R1 stroke lands its dish on a chunk, and a centre chunk has no clear stroke: the
    // centre chunk goes first, toward the scoop wall ([`CROWDED_CENTRE`]).
    if let Some(t) = r2.filter(|_| r1_landing.is_none() && !r1.is_empty()) {
        let action = wall_guided(t, scoop_dir, geometry);
        return decision(action, t, Region::R2, CROWDED_CENTRE);
    }
    let r1_pick = r1_landing
        .or_else(|| r1.iter().find(stroke_clear))
        .or(r1.first());
    if let Some(t) = r1_pick {
        let action = wall_guided(t, own(t), geometry);
        return decision(
            action,
            t,
            Region::R1,
            "R1: wall-guided scoop against its wall",
        );
    }
    if let Some(t) = r2 {
        let action = wall_guided(t, scoop_dir, geometry);
        return decision(
            action,
            t,
            Region::R2,
            "R2: pushed to the scoop wall and scooped",
        );
    }
    let mut r3: Vec<&Food> = of(Region::R3).collect();
    r3.sort_by(|a, b| {
        let off = |f: &Food| wrap(f.centroid.to_angle() - params.scoop_heading).abs();
        off(a).total_cmp(&off(b))
    });
    if let Some(t) = r3
        .iter()
        .find(|t| !at_wall(t, geometry, params))
        .or(r3.first())
    {
        if let Some(action) = align(t, geometry, params) {
            return decision(action, t, Region::R3, "R3: aligned toward the centre");
        }
        let action = wall_guided(t, t.centroid.normalize_or(scoop_dir), geometry);
        return decision(
            action,
            t,
            Region::R3,
            "R3 at the wall: scooped against its wall",
        );
    }
    let found_jelly = scene
        .food
        .iter()
        .filter(|f| f.class == ObservedClass::Jelly)
        .max_by(|a, b| a.area_px.total_cmp(&b.area_px));
    // Food no network found still hides the floor: scoop where the floor does not show.
    let floor_hidden = scene
        .floor_visible
        .is_some_and(|v| v < params.clear_floor_visible);
    let hidden = scene.hidden.as_ref().filter(|_| floor_hidden);
    if let (None, Some(h)) = (found_jelly, hidden) {
        return scoop_through(h, HIDDEN_SCOOP, geometry, params);
    }
    if let Some(j) = found_jelly {
        let in_sector = wrap(j.outermost.to_angle() - params.scoop_heading).abs()
            <= params.r1_half_angle
            || j.delta <= params.centre_radius;
        let dir = if in_sector {
            scoop_dir
        } else {
            j.centroid.normalize_or(scoop_dir)
        };
        let region = if in_sector { Region::R1 } else { Region::R3 };
        return decision(
            turning_stroke(dir, geometry, params),
            j,
            region,
            JELLY_SCOOP,
        );
    }
    Decision {
        action: Action::BowlDone,
        target: None,
        region: None,
        why: "no food instance in the bowl",
        turn_bowl: None,
    }
}

/// ScoopNet's probability of deep at which LAVA takes the bowl for deep food for the rest of
/// it ([`food_is_deep`]). ScoopNet's call flickers on a filled bowl (water-5.5cm, seed 7305:
/// p_deep 0.09 to 0.45 on 6 of 44 frames at 4.8 to 5.4 cm, between frames at 0.6 to 1.0, as
/// logged by `RUST_LOG=lava_eval=debug lava-eval run --policies lava --configs water-5.5cm
/// --bowls 1 --seed 7305` before this rule), and the wide branch pushed the water no network
/// names to the wall, over the rim: 3.5 % of the bowl spilled in those strokes.
pub const DEEP_BOWL_P: f32 = 0.9;

/// Whether ScoopNet's call (`p_deep`, its `deep` verdict) marks the bowl as deep food.
pub fn called_deep_bowl(p_deep: f32, deep: bool) -> bool {
    deep && p_deep >= DEEP_BOWL_P
}

/// The share of the bowl's floor TargetNet sees as bowl under which food it names no instance
/// of is a bed (a liquid or a layer over the floor), not chunks it missed: 0.8. A 25 mm tofu
/// chunk hides 7 % of the 11 cm floor. The broth left in soup with tofu once its chunks are
/// eaten hides all but 0.2 to 0.4 % of it at first, and ScoopNet, having seen the chunks,
/// calls the bowl wide (p_deep under 0.001); the wide primitive's strokes through it to the
/// wall lifted nothing in 33 strokes (before this rule, at 6e2a8e3's parent, in the first
/// 600 s: `RUST_LOG=lava_eval=debug lava-eval run --policies lava --configs soup-tofu
/// --bowls 1 --seed 20261226 --eval E`, E a harness file with `[budget] max_time_s = 600`).
pub const BED_FLOOR_VISIBLE: f32 = 0.8;

/// Whether this frame shows a bed ([`BED_FLOOR_VISIBLE`]): TargetNet names no food instance
/// (`instances`; `None`: not looked at) and food hides the floor (`floor_visible`, the share of
/// it seen as bowl; `None`: not looked at). A bowl that showed one is deep food for the rest
/// of it, as one ScoopNet called deep is ([`food_is_deep`]): its last sparse layer shows
/// more of the floor than that, and is still liquid (the same command at the full budget,
/// with this threshold and no memory: the broth's last 10 % took 85 wall-guided strokes and
/// no bite once the floor showed through it).
pub fn holds_bed(instances: Option<usize>, floor_visible: Option<f32>) -> bool {
    instances == Some(0) && floor_visible.is_some_and(|v| v < BED_FLOOR_VISIBLE)
}

/// Whether this frame marks the bowl as deep food for the rest of it: a confident deep call
/// ([`called_deep_bowl`]), or a bed ([`holds_bed`]) in a bowl that never showed jelly
/// (`jelly_bowl`, [`shows_jelly`]).
pub fn marks_deep_bowl(
    p_deep: f32,
    deep: bool,
    instances: Option<usize>,
    floor_visible: Option<f32>,
    jelly_bowl: bool,
) -> bool {
    called_deep_bowl(p_deep, deep) || (!jelly_bowl && holds_bed(instances, floor_visible))
}

/// Whether TargetNet names jelly in `scene`. A bowl that showed jelly is diced cubes to its
/// end, never a bed ([`holds_bed`], [`marks_deep_bowl`]): once a few strokes have spread the
/// last cubes of a 2 cm fill thin (29 cubes of 1 cm), TargetNet names no region in them while
/// they still hide a third of the floor, and the bed rule took the bowl for deep food; the
/// direct scoops that followed lifted no cube in 117 attempts (`RUST_LOG=lava_eval=debug
/// lava-eval run --policies lava --configs jelly-2cm --bowls 1 --seed 20261239`, `decision`
/// lines, before this rule).
/// The floor they hide is scooped by the wide primitive instead ([`HIDDEN_SCOOP`]).
pub fn shows_jelly(scene: &Scene) -> bool {
    scene.food.iter().any(|f| f.class == ObservedClass::Jelly)
}

/// A stroke of the turning sweeps (jelly, [`jelly_sweep`], a sparse last layer,
/// [`sweep_sparse_layer`]): wall-guided from `jelly_delta` out (kept on the floor) toward the
/// wall at heading `dir`; the pipeline turns each next one by [`jelly_turn`].
fn turning_stroke(dir: Vec2, geometry: &BowlGeometry, params: &PolicyParams) -> Action {
    Action::WallGuidedScoop {
        delta: params.jelly_delta.min(geometry.floor_radius - 0.01),
        gamma: wrap(dir.to_angle() + PI),
    }
}

/// The `why` of a last stroke through a jelly bowl that looks clear ([`jelly_sweep`]).
pub const JELLY_SWEEP: &str =
    "jelly: the bowl looks clear; a last stroke for cubes no network sees";

/// Strokes LAVA makes through a jelly bowl once it looks clear, one along each heading of
/// [`jelly_turn`]: 8. The last two or three 1 cm cubes of a 2 cm fill lie apart on the floor
/// where TargetNet's bowl mask covers them (the floor shows 99.8 to 100 % with two cubes left
/// at 42 to 49 mm from the centre: seeds 20261239 and 20261240, `lava-eval run --policies lava
/// --configs jelly-2cm --bowls 1`), and 7 % of the bowl was left; with the last strokes both
/// bowls cleared (in 437 and 465 s), and so did the 7 jelly-2cm bowls of the fresh seed
/// 20261242 (stop 29's 7-bowl run); on seed 20261245 6 of 7 (`tests/eval/results`: one
/// was declared done with 2 cubes left after its 8 strokes).
pub const JELLY_SWEEPS: u32 = 8;

/// `decision` unless it declares a jelly bowl done with fewer than [`JELLY_SWEEPS`] last
/// strokes made (`sweeps`): then a wall-guided stroke from the centre toward the scoop wall
/// ([`JELLY_SWEEP`]; the pipeline turns it as it turns every jelly stroke).
pub fn jelly_sweep(
    decision: Decision,
    sweeps: u32,
    geometry: &BowlGeometry,
    params: &PolicyParams,
) -> Decision {
    if decision.action != Action::BowlDone || sweeps >= JELLY_SWEEPS {
        return decision;
    }
    scoop_wall_stroke(JELLY_SWEEP, geometry, params)
}

/// A decision on no target for a turning stroke from the centre toward the scoop wall, `why`.
fn scoop_wall_stroke(
    why: &'static str,
    geometry: &BowlGeometry,
    params: &PolicyParams,
) -> Decision {
    Decision {
        action: turning_stroke(Vec2::from_angle(params.scoop_heading), geometry, params),
        target: None,
        region: None,
        why,
        turn_bowl: None,
    }
}

/// Why a direct scoop through a sparse last layer was made a wall-guided stroke
/// ([`sweep_sparse_layer`]).
pub const SPARSE_SCOOP: &str =
    "deep food: a sparse last layer, pushed to the wall along a turning heading and scooped";

/// Whether this frame shows deep food thinned to a sparse last layer: at least
/// `sparse_floor_visible` of the floor shows through it (`floor_visible`, the share seen as
/// bowl; `None`: not looked at). The pipeline remembers it for the rest of the bowl.
///
/// The direct scoop runs one path across the floor, and its plate's edge pushes a lone
/// frictionless droplet ahead of it rather than getting under it: in a 2 cm bowl of water the
/// direct scoops stalled at 80 % eaten with 60 to 70 % of the floor showing, and lifted about
/// 1 % of the bowl per attempt from there (`RUST_LOG=lava_eval=debug lava-eval run --policies
/// lava --configs water-2cm --bowls 1 --seed 20261244`, `decision` and `command done` lines;
/// each of the 7 water-2cm bowls of seed 20261242 ran out of its 120 attempts at 90 to 95 %).
/// A wall-guided stroke pins the droplets it pushes against the wall, where they ride onto the
/// dish (3 to 4 droplets a stroke). On the same seed (`lava-eval run --policies lava --configs
/// water-2cm,water-4cm,water-5.5cm,soup-tofu --bowls 2 --seed 20261244`), from 40 % of the
/// floor showing the strokes spilled 4 % of the 2 cm water and of the soup (4 partials of
/// 8); from 60 % all 8 bowls cleared with at most 0.76 % spilled, in 337 to 846 s;
/// from 80 % all 8, in 496 to 951 s.
pub fn shows_sparse_layer(floor_visible: Option<f32>, params: &PolicyParams) -> bool {
    floor_visible.is_some_and(|v| v >= params.sparse_floor_visible)
}

/// `decision` for deep food in a bowl that showed a sparse last layer
/// ([`shows_sparse_layer`]): a direct scoop becomes a wall-guided stroke from the centre toward
/// the scoop wall ([`SPARSE_SCOOP`]; the pipeline turns it as it turns every jelly stroke); any
/// other decision (the bowl done) is returned as it is.
pub fn sweep_sparse_layer(
    decision: Decision,
    geometry: &BowlGeometry,
    params: &PolicyParams,
) -> Decision {
    if !matches!(decision.action, Action::DirectScoop { .. }) {
        return decision;
    }
    scoop_wall_stroke(SPARSE_SCOOP, geometry, params)
}

/// Whether LAVA takes this frame's food for deep: ScoopNet says so (`deep`), or the bowl was
/// called deep or showed a bed (`deep_bowl`: [`called_deep_bowl`], [`holds_bed`]) and TargetNet
/// finds no food instance (`instances`; `None`: not looked at) in this frame: no chunk or jelly
/// region to scoop by the wide primitive. A bowl of chunks (tofu in soup) stays wide while they
/// are seen.
pub fn food_is_deep(deep: bool, deep_bowl: bool, instances: Option<usize>) -> bool {
    deep || (deep_bowl && instances == Some(0))
}

/// Why a deep bowl is done.
pub const DEEP_DONE: &str = "food level below the smallest scoopable depth, and the floor shows";
/// Why a deep bowl with a low level is scooped once more.
pub const DEEP_FLOOR_HIDDEN: &str =
    "food level below the smallest scoopable depth, but food still hides the floor";

/// The decision for deep food at DepthNet's depth `h` (m), with `floor_visible` the share of
/// the bowl's floor TargetNet sees as bowl in the same frame (`None`: not looked at), and the
/// scoop sent `dig` (m) deeper than h (see [`super::dig`]); `None` for a non-finite `h` (a
/// network fault, never a clear bowl).
///
/// A level under `deep_clear_depth` ends the bowl only where the floor shows (at least
/// `clear_floor_visible` of it, as for wide food): a last partial layer of yogurt reads as a
/// few millimetres deep, and is scooped at the shallowest depth until the floor shows.
pub fn decide_deep(
    h: f32,
    floor_visible: Option<f32>,
    dig: f32,
    geometry: &BowlGeometry,
    params: &PolicyParams,
) -> Option<Decision> {
    if !h.is_finite() {
        return None;
    }
    let floor_hidden = floor_visible.is_some_and(|v| v < params.clear_floor_visible);
    let (action, why) = if h < params.deep_clear_depth && !floor_hidden {
        (Action::BowlDone, DEEP_DONE)
    } else if h < params.deep_clear_depth {
        (
            Action::DirectScoop {
                depth: params.min_scoop_depth.min(geometry.depth),
            },
            DEEP_FLOOR_HIDDEN,
        )
    } else {
        let dig = if dig.is_finite() { dig.max(0.0) } else { 0.0 };
        let depth = (h - dig + rim_raise(h, geometry, params))
            .clamp(params.min_scoop_depth, geometry.depth);
        (
            Action::DirectScoop { depth },
            "direct scoop at the food's depth",
        )
    };
    Some(Decision {
        action,
        target: None,
        region: None,
        why,
        turn_bowl: None,
    })
}

/// How much higher (m) than the food's depth `h` a direct scoop runs in a bowl filled to
/// within `rim_freeboard` of its rim: the difference, so that the first bites of a full bowl
/// are smaller. A full dish's heap fell off it on the carry out of the bowl (4 yogurt grains
/// on the first bite, 0.9 %), and the stroke's rise along the far wall pushed a grain at a
/// time over a rim 5 mm above the surface (the spoon's `in_spoon` and `spilled` per 50 ticks in
/// `RUST_LOG=lava_eval=trace lava-eval run --policies lava --configs yogurt-5.5cm --bowls 1
/// --seed 20261226`, before this rule). On a fresh seed
/// (`lava-eval run --policies lava --configs cereal-5.5cm,water-5.5cm,yogurt-5.5cm --bowls 3
/// --seed 20261230`) without the raise / with 15 mm: 6 / 9 successes of 9 (the rest partial
/// on spillage: water 1.33 / 0.55 % spilled on average, cereal 0.94 / 0.39 %, yogurt 0.62 /
/// 0.62 %), in 5 % more time for cereal and yogurt and 3 % less for water. Single bowls still
/// spill past 1 % (cereal and water at 5.5 cm on seed 20261227: 1.2 %).
pub fn rim_raise(h: f32, geometry: &BowlGeometry, params: &PolicyParams) -> f32 {
    (params.rim_freeboard - (geometry.depth - h)).max(0.0)
}

/// Whether LAVA's `decision` for deep food at DepthNet's depth `h` (m) runs slower (flagged
/// `FLAG_FRAGILE`): a direct scoop in a bowl filled to within `slow_freeboard` of its rim. Once
/// the dig has sent the scoop under a crater, its stroke along the floor of a full bowl pushes a
/// wave up the far wall, and in the bowl world single droplets and grains went over the rim
/// (water at 5.5 cm on seed 20261254: 4 of 7 bowls spilled 1 or 2 droplets, in strokes dug
/// 13 to 15 mm under h; with the strokes at half speed none of the 4, in 4 to 14 % more time).
/// A non-finite `h` never slows.
pub fn slows_near_rim(
    decision: &Decision,
    h: f32,
    geometry: &BowlGeometry,
    params: &PolicyParams,
) -> bool {
    matches!(decision.action, Action::DirectScoop { .. })
        && h.is_finite()
        && geometry.depth - h < params.slow_freeboard
}

/// Why food no network found is scooped.
pub const HIDDEN_SCOOP: &str = "food no network found: pushed to the wall beyond it and scooped";

/// A wall-guided scoop through `target` (a region of food, not a chunk) toward the wall beyond
/// it from the centre; at the centre, toward the scoop wall.
fn scoop_through(
    target: &Food,
    why: &'static str,
    geometry: &BowlGeometry,
    params: &PolicyParams,
) -> Decision {
    let scoop_dir = Vec2::from_angle(params.scoop_heading);
    let heading = if target.delta < 0.005 {
        scoop_dir
    } else {
        target.centroid.normalize_or(scoop_dir)
    };
    Decision {
        action: wall_guided(target, heading, geometry),
        target: Some(*target),
        region: Some(region_of(target, params)),
        why,
        turn_bowl: None,
    }
}

/// Why a stuck chunk was scooped along another heading.
pub const STUCK_TURNED: &str = "stuck: scooped along a turned heading";
/// Why a stuck chunk was aligned instead of scooped again.
pub const STUCK_ALIGNED: &str = "stuck: aligned toward the centre instead of scooped again";

/// Another stroke for a decision whose target chunk stayed where it was after
/// [`super::stuck::STUCK_AFTER`] decisions on it, when no other chunk is left to decide on;
/// `turn` counts the tries since (0 first). A wall-guided stroke runs along a line through the
/// bowl centre, so:
/// - a chunk in the centre (R2) is scooped along a heading turned by [`jelly_turn`]`(turn + 1)`
///   from the stroke asked for (45 degrees either way, then 90, ...);
/// - a chunk off the centre that was being scooped is aligned toward the centre on even tries
///   where the spoon can land behind it; otherwise it is scooped along its own heading from
///   the centre turned by as much as keeps it under the dish's edge (half the stroke width at
///   its distance), one way then the other.
///
/// A decision on no target, or for no stroke, is returned as it is.
pub fn vary_stuck(
    decision: Decision,
    turn: u32,
    geometry: &BowlGeometry,
    params: &PolicyParams,
) -> Decision {
    let Some(t) = decision.target else {
        return decision;
    };
    let own = t
        .centroid
        .normalize_or(Vec2::from_angle(params.scoop_heading));
    let asked = match decision.action {
        Action::Align { .. } => own,
        Action::WallGuidedScoop { gamma, .. } => Vec2::from_angle(gamma + PI),
        _ => return decision,
    };
    let (action, why) = if t.delta <= params.centre_radius {
        let turned = Vec2::from_angle(jelly_turn(turn.wrapping_add(1))).rotate(asked);
        (wall_guided(&t, turned, geometry), STUCK_TURNED)
    } else {
        let scooped = matches!(decision.action, Action::WallGuidedScoop { .. });
        match align(&t, geometry, params).filter(|_| scooped && turn.is_multiple_of(2)) {
            Some(a) => (a, STUCK_ALIGNED),
            None => {
                let edge = (0.5 * params.stroke_width / t.delta.max(1e-3))
                    .min(1.0)
                    .asin();
                let side = if (turn / 2).is_multiple_of(2) {
                    edge
                } else {
                    -edge
                };
                let turned = Vec2::from_angle(side).rotate(own);
                (wall_guided(&t, turned, geometry), STUCK_TURNED)
            }
        }
    };
    Decision {
        action,
        why,
        ..decision
    }
}
