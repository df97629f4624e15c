//! From instance masks to the scene the policy decides on: the bowl (its centre on the base
//! frame's bowl plane, from a circle fitted to the rim), and each piece of food (chunk or jelly
//! region) as a centroid and extent in the bowl frame.
//!
//! Owns [`Observation`], [`ObservedClass`], [`BowlEstimate`], [`Food`], [`Scene`],
//! [`BowlGeometry`] and [`build_scene`]. Invariants: every metric quantity is in the bowl frame
//! (origin at the inner bottom centre, x along the bowl's yaw, z up) or, for the bowl itself,
//! the base frame; a pixel is put on the plane it lies on (the rim's top for the bowl's
//! outline, the floor plus the chunk height for food); masks are read at their own resolution;
//! food smaller than the configured area, or whose centroid lies outside the bowl, is dropped;
//! the floor is sampled through the masks, so that food no network found still hides the
//! floor ([`Scene::floor_visible`], [`Scene::hidden`]).

use super::circle::fit_circle;
use super::geometry::CameraView;
use crate::mask::Mask;
use glam::Vec2;
use lava_msg::frame::{FRAME_HEIGHT, FRAME_WIDTH};

/// What an observed instance is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObservedClass {
    /// The bowl.
    Bowl,
    /// A chunk (tofu, fruit).
    Chunk,
    /// The visible region of diced jelly.
    Jelly,
}

impl ObservedClass {
    /// The class of a TargetNet class name (`None`: not used by the policy).
    pub fn from_name(name: &str) -> Option<ObservedClass> {
        match name {
            "bowl" => Some(ObservedClass::Bowl),
            "tofu" | "fruit" | "chunk" => Some(ObservedClass::Chunk),
            "jelly" => Some(ObservedClass::Jelly),
            _ => None,
        }
    }
}

/// One instance the network found.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// What it is.
    pub class: ObservedClass,
    /// Its confidence.
    pub score: f32,
    /// Its mask.
    pub mask: &'a Mask,
}

/// The bowl's shape as the policy needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BowlGeometry {
    /// Inner radius of the flat floor, m.
    pub floor_radius: f32,
    /// Inner radius at the rim, m.
    pub rim_radius: f32,
    /// Wall thickness, m.
    pub wall: f32,
    /// Rim above the inner bottom, m.
    pub depth: f32,
    /// The bowl plane's height (inner bottom) in the base frame, m.
    pub plane_z: f32,
    /// The bowl's yaw (a round bowl shows none: the workcell's), rad.
    pub yaw: f32,
}

impl BowlGeometry {
    /// The workcell's bowl.
    pub fn from_workcell(workcell: &lava_config::WorkcellConfig) -> BowlGeometry {
        let b = &workcell.bowl;
        BowlGeometry {
            floor_radius: b.floor_radius as f32,
            rim_radius: b.rim_radius as f32,
            wall: b.wall as f32,
            depth: b.depth as f32,
            plane_z: b.pose[2] as f32,
            yaw: b.pose[3] as f32,
        }
    }
}

/// Where the bowl is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BowlEstimate {
    /// Inner bottom centre, base frame x, y, m.
    pub centre: Vec2,
    /// Its height (the bowl plane), m.
    pub z: f32,
    /// Yaw, rad.
    pub yaw: f32,
    /// The fitted outer rim radius, m.
    pub rim_radius: f32,
    /// Rim points that agree with the fit.
    pub inliers: usize,
}

impl BowlEstimate {
    /// The pose as a command carries it: x, y, z, yaw.
    pub fn pose(&self) -> [f64; 4] {
        [
            self.centre.x as f64,
            self.centre.y as f64,
            self.z as f64,
            self.yaw as f64,
        ]
    }

    /// A base-frame (x, y) point in the bowl frame.
    pub fn to_bowl(&self, p: Vec2) -> Vec2 {
        Vec2::from_angle(-self.yaw).rotate(p - self.centre)
    }

    /// A bowl-frame point in the base frame (x, y).
    pub fn to_base(&self, p: Vec2) -> Vec2 {
        self.centre + Vec2::from_angle(self.yaw).rotate(p)
    }
}

/// One piece of food in the bowl.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Food {
    /// Index of its observation.
    pub index: usize,
    /// Chunk or jelly region.
    pub class: ObservedClass,
    /// Centroid in the bowl frame, m.
    pub centroid: Vec2,
    /// Distance of the centroid from the bowl centre, m (the paper's delta).
    pub delta: f32,
    /// Largest distance of one of its points from the centroid, m.
    pub extent: f32,
    /// Visible area, frame px.
    pub area_px: f32,
    /// The point of the region farthest from the bowl centre, bowl frame, m.
    pub outermost: Vec2,
}

/// What the policy decides on.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The bowl.
    pub bowl: BowlEstimate,
    /// The food found in it.
    pub food: Vec<Food>,
    /// Fraction of the bowl's floor the camera sees as bowl (1: an empty floor; food, found
    /// or not, hides it). `None` when not measured.
    pub floor_visible: Option<f32>,
    /// The part of the floor hidden by something no network found (food it missed), as one
    /// region; `None` when nothing is hidden.
    pub hidden: Option<Food>,
}

/// Floor samples: a grid of this pitch over the floor disc, m.
const FLOOR_PITCH: f32 = 0.004;
/// The floor hidden by food no network found counts as a region once it covers one floor
/// sample in this many: 1 %, about one 1 cm jelly cube (a decision scoops it only while less
/// of the floor shows than the policy's `clear_floor_visible`, or `jelly_clear_floor_visible`
/// in a jelly bowl). At 4 % until stop 29, the last three or four cubes of a 2 cm jelly fill
/// (29 cubes) made no region and the bowl was declared done with 14 % of it left
/// (`lava-eval run --policies lava --configs jelly-2cm --bowls 1 --seed 20261239`).
const HIDDEN_MIN_ONE_IN: usize = 100;

/// The bowl floor seen through the masks: which share of it shows as bowl, and the region
/// that neither the bowl nor any found food explains.
fn floor_view(
    view: &CameraView,
    bowl: &BowlEstimate,
    bowl_mask: &Mask,
    food: &[&Mask],
    geometry: &BowlGeometry,
) -> (Option<f32>, Option<Food>) {
    let r = geometry.floor_radius - 0.004;
    let k = (r / FLOOR_PITCH).floor() as i32;
    let at = |m: &Mask, px: [f32; 2]| {
        let (sx, sy) = m.scale();
        px[0] >= 0.0 && px[1] >= 0.0 && m.get((px[0] / sx) as usize, (px[1] / sy) as usize)
    };
    let (mut seen, mut total) = (0usize, 0usize);
    let mut hidden: Vec<Vec2> = Vec::new();
    for i in -k..=k {
        for j in -k..=k {
            let p = Vec2::new(i as f32, j as f32) * FLOOR_PITCH;
            if p.length() > r {
                continue;
            }
            let b = bowl.to_base(p);
            let Some(px) = view.project(glam::Vec3::new(b.x, b.y, bowl.z + 0.001)) else {
                continue;
            };
            if on_border(px) {
                continue;
            }
            total += 1;
            if at(bowl_mask, px) {
                seen += 1;
            } else if !food.iter().any(|m| at(m, px)) {
                hidden.push(p);
            }
        }
    }
    if total == 0 {
        return (None, None);
    }
    let visible = seen as f32 / total as f32;
    let region = (hidden.len() * HIDDEN_MIN_ONE_IN >= total).then(|| {
        let centroid = hidden.iter().fold(Vec2::ZERO, |s, p| s + *p) / hidden.len() as f32;
        let outermost = hidden
            .iter()
            .copied()
            .max_by(|a, b| a.length().total_cmp(&b.length()))
            .unwrap_or(centroid);
        Food {
            index: usize::MAX,
            class: ObservedClass::Jelly,
            centroid,
            delta: centroid.length(),
            extent: hidden
                .iter()
                .map(|p| p.distance(centroid))
                .fold(0.0, f32::max),
            area_px: 0.0,
            outermost,
        }
    });
    (Some(visible), region)
}

/// Why no scene could be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneError {
    /// No bowl instance, or too small.
    NoBowl,
    /// The bowl's rim did not fit a circle of its size.
    NoRim,
    /// The camera looks away from the bowl plane.
    BadView,
}

/// Thresholds of scene building.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneParams {
    /// Chunk centroid height above the floor, m.
    pub chunk_height: f32,
    /// Smallest food, frame px.
    pub min_food_area_px: f32,
    /// Smallest bowl, frame px.
    pub min_bowl_area_px: f32,
}

impl SceneParams {
    /// From the checked `[policy]` configuration.
    pub fn from_config(p: &lava_config::vision::PolicyParams) -> SceneParams {
        SceneParams {
            chunk_height: p.chunk_height as f32,
            min_food_area_px: p.min_food_area_px as f32,
            min_bowl_area_px: p.min_bowl_area_px as f32,
        }
    }
}

fn on_border(p: [f32; 2]) -> bool {
    p[0] < 2.0 || p[1] < 2.0 || p[0] > FRAME_WIDTH as f32 - 2.0 || p[1] > FRAME_HEIGHT as f32 - 2.0
}

/// The bowl from its mask: its outline put on the rim plane, a circle of about the rim's
/// outer radius fitted to it, the centre dropped to the bowl plane.
pub fn find_bowl(
    view: &CameraView,
    mask: &Mask,
    geometry: &BowlGeometry,
) -> Result<BowlEstimate, SceneError> {
    let rim_z = geometry.plane_z + geometry.depth;
    let points: Vec<Vec2> = mask
        .outline_points()
        .filter(|p| !on_border(*p))
        .filter_map(|p| view.pixel_to_plane(p, rim_z))
        .collect();
    if points.is_empty() {
        return Err(SceneError::BadView);
    }
    let outer = geometry.rim_radius + geometry.wall;
    let fit = fit_circle(&points, 0.8 * outer, 1.2 * outer, 0.004).ok_or(SceneError::NoRim)?;
    Ok(BowlEstimate {
        centre: fit.centre,
        z: geometry.plane_z,
        yaw: geometry.yaw,
        rim_radius: fit.radius,
        inliers: fit.inliers,
    })
}

/// One piece of food from its mask, or `None` when it is too small, off the plane or
/// outside the bowl.
fn food(
    index: usize,
    obs: &Observation,
    view: &CameraView,
    bowl: &BowlEstimate,
    geometry: &BowlGeometry,
    params: &SceneParams,
) -> Option<Food> {
    let area_px = obs.mask.frame_area();
    if area_px < params.min_food_area_px {
        return None;
    }
    let z = geometry.plane_z + params.chunk_height;
    let points: Vec<Vec2> = obs
        .mask
        .frame_points()
        .filter_map(|p| view.pixel_to_plane(p, z))
        .map(|p| bowl.to_bowl(p))
        .collect();
    if points.is_empty() {
        return None;
    }
    let centroid = points.iter().fold(Vec2::ZERO, |s, p| s + *p) / points.len() as f32;
    let delta = centroid.length();
    if delta > geometry.rim_radius {
        return None;
    }
    let extent = points
        .iter()
        .map(|p| p.distance(centroid))
        .fold(0.0, f32::max);
    let outermost = points
        .iter()
        .copied()
        .max_by(|a, b| a.length().total_cmp(&b.length()))
        .unwrap_or(centroid);
    Some(Food {
        index,
        class: obs.class,
        centroid,
        delta,
        extent,
        area_px,
        outermost,
    })
}

/// The scene of one frame in a bowl known from elsewhere (the last frame's, or the workcell's
/// nominal one) when this frame's bowl could not be found: every piece of food in it; the
/// floor is not measured.
pub fn build_scene_in(
    bowl: BowlEstimate,
    observations: &[Observation],
    view: &CameraView,
    geometry: &BowlGeometry,
    params: &SceneParams,
) -> Scene {
    let food = observations
        .iter()
        .enumerate()
        .filter(|(_, o)| o.class != ObservedClass::Bowl)
        .filter_map(|(i, o)| food(i, o, view, &bowl, geometry, params))
        .collect();
    Scene {
        bowl,
        food,
        floor_visible: None,
        hidden: None,
    }
}

/// The scene of one frame: the best-scoring bowl, then every piece of food in it.
pub fn build_scene(
    observations: &[Observation],
    view: &CameraView,
    geometry: &BowlGeometry,
    params: &SceneParams,
) -> Result<Scene, SceneError> {
    let bowl_obs = observations
        .iter()
        .filter(|o| o.class == ObservedClass::Bowl)
        .filter(|o| o.mask.frame_area() >= params.min_bowl_area_px)
        .max_by(|a, b| a.score.total_cmp(&b.score))
        .ok_or(SceneError::NoBowl)?;
    let bowl = find_bowl(view, bowl_obs.mask, geometry)?;
    let food = observations
        .iter()
        .enumerate()
        .filter(|(_, o)| o.class != ObservedClass::Bowl)
        .filter_map(|(i, o)| food(i, o, view, &bowl, geometry, params))
        .collect();
    let food_masks: Vec<&Mask> = observations
        .iter()
        .filter(|o| o.class != ObservedClass::Bowl)
        .map(|o| o.mask)
        .collect();
    let (floor_visible, hidden) = floor_view(view, &bowl, bowl_obs.mask, &food_masks, geometry);
    Ok(Scene {
        bowl,
        food,
        floor_visible,
        hidden,
    })
}

/// A chunk whose position is known (the simulator's truth, a test): its centre in the base
/// frame and how much of it the camera sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnownChunk {
    /// Centre, base frame x, y, m.
    pub centre: Vec2,
    /// Visible area, frame px.
    pub area_px: f32,
}

/// The scene the policy would see if every chunk were found exactly: the same thresholds as
/// [`build_scene`] (area, inside the bowl), centroids at the chunks' centres, extents of a
/// cube of edge `chunk_size`. The reference a decision is scored against.
pub fn scene_from_positions(
    bowl: BowlEstimate,
    chunks: &[KnownChunk],
    chunk_size: f32,
    geometry: &BowlGeometry,
    params: &SceneParams,
) -> Scene {
    let food = chunks
        .iter()
        .enumerate()
        .filter(|(_, c)| c.area_px >= params.min_food_area_px)
        .filter_map(|(index, c)| {
            let centroid = bowl.to_bowl(c.centre);
            let delta = centroid.length();
            (delta <= geometry.rim_radius).then(|| Food {
                index,
                class: ObservedClass::Chunk,
                centroid,
                delta,
                extent: chunk_size * std::f32::consts::FRAC_1_SQRT_2,
                area_px: c.area_px,
                outermost: centroid + centroid.normalize_or_zero() * chunk_size / 2.0,
            })
        })
        .collect();
    Scene {
        bowl,
        food,
        floor_visible: None,
        hidden: None,
    }
}
