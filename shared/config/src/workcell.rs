//! The workcell (`config/workcell*.toml`): where the bowl is and what it looks like, the spoon
//! on the flange, the wrist camera's intrinsics and hand-eye transform, and the observation
//! pose. One file, read by `lava-controller` (planning around the bowl, the spoon tip for the
//! safety box), `lava-vision` (pixels to metres on the bowl plane) and `lava-sim` (the world
//! it builds and the camera it renders).
//!
//! Invariants after validation: the bowl's floor is narrower than its rim; the nominal bowl
//! pose lies inside the bowl region (the box in which vision may find the bowl, and which a
//! command's bowl pose is checked against); the principal point lies inside the image; every
//! length is positive and bounded; the observation pose is a finite joint vector.

use crate::check::{in_range, int_in_range, joints};
use crate::error::FieldError;
use crate::load::Validate;
use serde::Deserialize;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorkcellFile {
    /// `[bowl]`.
    pub bowl: BowlRaw,
    /// `[spoon]`.
    pub spoon: SpoonRaw,
    /// `[camera]`.
    pub camera: CameraRaw,
    /// `[observation]`.
    pub observation: ObservationRaw,
    /// `[transfer]`.
    pub transfer: TransferRaw,
}

/// `[bowl]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BowlRaw {
    /// Inner diameter at the rim, m.
    pub diameter: f64,
    /// Inner diameter of the floor, m: where the floor meets the wall.
    pub floor_diameter: f64,
    /// How much lower the floor's centre is than its edge, m (a real bowl's bottom is curved:
    /// loose food gathers in the middle; 0 = a flat floor).
    pub floor_sag: f64,
    /// Inner depth (rim above the inner bottom), m.
    pub depth: f64,
    /// Wall thickness, m.
    pub wall: f64,
    /// Nominal pose of the inner bottom centre in the robot base frame: x, y, z (m), yaw
    /// (rad). z is the bowl plane's height: vision puts the bowl's floor there.
    pub pose: [f64; 4],
    /// Lower corner (x, y, m, base frame) of the region the bowl's centre may be in.
    pub region_min: [f64; 2],
    /// Upper corner of that region, m.
    pub region_max: [f64; 2],
}

impl Default for BowlRaw {
    fn default() -> Self {
        BowlRaw {
            diameter: 0.15,
            floor_diameter: 0.11,
            floor_sag: 0.003,
            depth: 0.06,
            wall: 0.005,
            pose: [-0.49, -0.13, 0.05, 0.0],
            region_min: [-0.56, -0.20],
            region_max: [-0.42, -0.06],
        }
    }
}

/// `[spoon]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpoonRaw {
    /// Spoon length from the flange to the tip along the flange z axis, m (the paper: 0.10).
    pub length: f64,
    /// Length of the spoon's dish along the spoon, m.
    pub dish_length: f64,
    /// Width of the dish, m.
    pub dish_width: f64,
    /// Height of the dish's rim, m.
    pub dish_rim: f64,
}

impl Default for SpoonRaw {
    fn default() -> Self {
        SpoonRaw {
            length: 0.10,
            dish_length: 0.05,
            dish_width: 0.035,
            dish_rim: 0.012,
        }
    }
}

/// `[camera]` as written: the colour stream's intrinsics and the camera on the flange.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraRaw {
    /// Image width, px.
    pub width: i64,
    /// Image height, px.
    pub height: i64,
    /// Focal length along x, px.
    pub fx: f64,
    /// Focal length along y, px.
    pub fy: f64,
    /// Principal point x, px.
    pub cx: f64,
    /// Principal point y, px.
    pub cy: f64,
    /// Camera origin in the flange frame, m.
    pub hand_eye_translation: [f64; 3],
    /// Camera orientation in the flange frame as roll, pitch, yaw (rad, applied z-y-x).
    pub hand_eye_rpy: [f64; 3],
}

impl Default for CameraRaw {
    fn default() -> Self {
        CameraRaw {
            width: 640,
            height: 480,
            fx: 615.0,
            fy: 615.0,
            cx: 320.0,
            cy: 240.0,
            hand_eye_translation: [0.0, -0.07, 0.0],
            hand_eye_rpy: [0.0, 0.0, FRAC_PI_2],
        }
    }
}

/// The default observation pose: the inverse kinematics of the camera looking straight down
/// at the nominal bowl from 0.32 m (see `lava-sim`'s `CameraModel::flange_looking_down`).
pub const OBSERVATION_Q: [f64; 6] = [
    -0.007866801632187226,
    -1.702804098553238,
    1.9982682631398916,
    -1.8662604913815493,
    -FRAC_PI_2,
    -0.007866801632187226,
];

/// `[observation]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObservationRaw {
    /// The observation pose (camera over the bowl), rad.
    pub q: [f64; 6],
}

impl Default for ObservationRaw {
    fn default() -> Self {
        ObservationRaw {
            // The camera straight above the nominal bowl centre, 0.32 m above its floor, image
            // x along the base x: the view the networks were trained on (`lava-sim dataset`).
            q: OBSERVATION_Q,
        }
    }
}

/// `[transfer]` as written: the bite-transfer pose as the spoon tip's pose.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TransferRaw {
    /// Spoon tip position in the base frame, m.
    pub tip: [f64; 3],
    /// Direction the spoon points, about the base z axis, rad (with `heading = "taught"`).
    pub yaw: f64,
    /// Spoon pitch in the planner's convention (0: pointing straight down; pi/2: level with
    /// the dish up), rad.
    pub pitch: f64,
    /// Which way the spoon points at the transfer pose.
    pub heading: TransferHeading,
}

/// Which way the spoon points at the bite-transfer pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TransferHeading {
    /// The taught `yaw`: the spoon turns on the way (a UR arm cannot turn a level spoon far
    /// about the vertical without passing a wrist singularity, so for scoop headings on the
    /// far side of it the carry is a plain joint move that tips the dish).
    Taught,
    /// The scoop's own heading: the spoon is carried level without turning (`yaw` is used only
    /// for a spoon that points straight down). In the bowl world this spills nothing on the
    /// way; turning spilled 1 to 4 % of the food (config/workcell.toml says where). The default (the
    /// simulator's workcell); a real workcell names its choice.
    #[default]
    Scoop,
}

impl Default for TransferRaw {
    fn default() -> Self {
        TransferRaw {
            // Chosen so that the joint move from a lift at any scoop heading keeps the dish
            // within 10 degrees of level (scanned over headings and reaches).
            tip: [-0.30, -0.35, 0.40],
            yaw: 3.0,
            pitch: FRAC_PI_2,
            heading: TransferHeading::Scoop,
        }
    }
}

/// The checked bite-transfer pose: where the controller holds the spoon for the person (the
/// joints are solved per scoop, nearest the lift) and where the simulator counts a bite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferPose {
    /// Tip position, base frame, m.
    pub tip: [f64; 3],
    /// Spoon heading, rad.
    pub yaw: f64,
    /// Spoon pitch, rad (the dish stays up for 0.9..=1.65).
    pub pitch: f64,
    /// Whether the spoon turns to `yaw` or keeps the scoop's heading.
    pub heading: TransferHeading,
}

/// The checked bowl.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BowlConfig {
    /// Inner rim radius, m.
    pub rim_radius: f64,
    /// Inner floor radius, m.
    pub floor_radius: f64,
    /// The floor's centre below its edge, m (the floor is a shallow cone; see
    /// [`BowlConfig::floor_z`]).
    pub floor_sag: f64,
    /// Inner depth, m.
    pub depth: f64,
    /// Wall thickness, m.
    pub wall: f64,
    /// Nominal base-frame x, y, z of the inner bottom centre (m) and yaw (rad).
    pub pose: [f64; 4],
}

impl BowlConfig {
    /// Height of the floor `r` (m) from the centre, relative to its edge (the bowl frame's
    /// z = 0): `-floor_sag` at the centre, rising linearly to 0 at `floor_radius`.
    pub fn floor_z(&self, r: f64) -> f64 {
        -self.floor_sag * (1.0 - r / self.floor_radius).clamp(0.0, 1.0)
    }

    /// Inner radius at height `z` above the inner bottom (linear flare).
    pub fn radius_at(&self, z: f64) -> f64 {
        let s = (z / self.depth).clamp(0.0, 1.0);
        self.floor_radius + (self.rim_radius - self.floor_radius) * s
    }
}

/// The checked spoon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpoonConfig {
    /// Flange to tip, m.
    pub length: f64,
    /// Dish length, m.
    pub dish_length: f64,
    /// Dish width, m.
    pub dish_width: f64,
    /// Dish rim height, m.
    pub dish_rim: f64,
}

/// The checked camera geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraGeometry {
    /// Image width, px.
    pub width: usize,
    /// Image height, px.
    pub height: usize,
    /// fx, fy, cx, cy in px.
    pub intrinsics: [f64; 4],
    /// Camera origin in the flange frame, m.
    pub hand_eye_translation: [f64; 3],
    /// Roll, pitch, yaw of the camera in the flange frame, rad.
    pub hand_eye_rpy: [f64; 3],
}

/// The box a bowl pose must lie in (base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BowlRegion {
    /// Lower corner x, y, m.
    pub min: [f64; 2],
    /// Upper corner x, y, m.
    pub max: [f64; 2],
    /// The bowl plane's height z, m (a bowl stands on the table: z is not observed).
    pub z: f64,
    /// Largest |z - plane height| accepted, m.
    pub z_tolerance: f64,
}

impl BowlRegion {
    /// Whether a bowl pose (x, y, z, yaw) is finite and inside the region.
    pub fn contains(&self, pose: &[f64; 4]) -> bool {
        pose.iter().all(|v| v.is_finite())
            && (self.min[0]..=self.max[0]).contains(&pose[0])
            && (self.min[1]..=self.max[1]).contains(&pose[1])
            && (pose[2] - self.z).abs() <= self.z_tolerance
            && pose[3].abs() <= TAU
    }
}

/// The checked workcell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkcellConfig {
    /// The bowl and its nominal pose.
    pub bowl: BowlConfig,
    /// Where the bowl may be.
    pub bowl_region: BowlRegion,
    /// The spoon.
    pub spoon: SpoonConfig,
    /// The wrist camera.
    pub camera: CameraGeometry,
    /// The observation pose, rad.
    pub observation_q: [f64; 6],
    /// The bite-transfer pose: the controller holds the spoon there, the simulator counts
    /// what the spoon holds there as a bite.
    pub transfer: TransferPose,
}

impl Default for WorkcellConfig {
    fn default() -> Self {
        // The defaults are within every bound (tested).
        match WorkcellFile::default().validate() {
            Ok(c) => c,
            Err(e) => unreachable!("default workcell config invalid: {e:?}"),
        }
    }
}

fn fail(field: &str, value: String, limit: String) -> FieldError {
    FieldError {
        field: field.to_owned(),
        value,
        limit,
    }
}

fn bowl(b: &BowlRaw) -> Result<BowlConfig, FieldError> {
    let diameter = in_range("bowl.diameter", b.diameter, 0.05, 0.40)?;
    let floor = in_range("bowl.floor_diameter", b.floor_diameter, 0.02, diameter)?;
    let depth = in_range("bowl.depth", b.depth, 0.01, 0.20)?;
    let floor_sag = in_range("bowl.floor_sag", b.floor_sag, 0.0, 0.01)?;
    let wall = in_range("bowl.wall", b.wall, 0.002, 0.03)?;
    for (i, (v, lim)) in b.pose.iter().zip([2.0, 2.0, 2.0, 2.0 * PI]).enumerate() {
        in_range(&format!("bowl.pose[{i}]"), *v, -lim, lim)?;
    }
    Ok(BowlConfig {
        rim_radius: diameter / 2.0,
        floor_radius: floor / 2.0,
        floor_sag,
        depth,
        wall,
        pose: b.pose,
    })
}

fn transfer(t: &TransferRaw) -> Result<TransferPose, FieldError> {
    for (i, v) in t.tip.iter().enumerate() {
        in_range(&format!("transfer.tip[{i}]"), *v, -1.0, 1.0)?;
    }
    in_range("transfer.tip[2]", t.tip[2], 0.0, 1.0)?;
    Ok(TransferPose {
        tip: t.tip,
        yaw: in_range("transfer.yaw", t.yaw, -2.0 * PI, 2.0 * PI)?,
        // Outside this range the dish tips and the bite falls out.
        pitch: in_range("transfer.pitch", t.pitch, 0.9, 1.65)?,
        heading: t.heading,
    })
}

fn region(b: &BowlRaw) -> Result<BowlRegion, FieldError> {
    for i in 0..2 {
        let lo = in_range(&format!("bowl.region_min[{i}]"), b.region_min[i], -2.0, 2.0)?;
        let field = format!("bowl.region_max[{i}]");
        let hi = in_range(&field, b.region_max[i], -2.0, 2.0)?;
        if lo >= hi {
            let limit = format!("greater than bowl.region_min[{i}] = {lo}");
            return Err(fail(&field, hi.to_string(), limit));
        }
        if !(lo..=hi).contains(&b.pose[i]) {
            let limit = format!("inside bowl.region_min[{i}]..bowl.region_max[{i}] = {lo}..{hi}");
            return Err(fail(
                &format!("bowl.pose[{i}]"),
                b.pose[i].to_string(),
                limit,
            ));
        }
    }
    Ok(BowlRegion {
        min: b.region_min,
        max: b.region_max,
        z: b.pose[2],
        z_tolerance: 0.005,
    })
}

impl CameraRaw {
    /// Checks every bound.
    pub fn validate(&self) -> Result<CameraGeometry, FieldError> {
        let width = int_in_range("camera.width", self.width, 16, 1920)? as usize;
        let height = int_in_range("camera.height", self.height, 16, 1080)? as usize;
        let fx = in_range("camera.fx", self.fx, 10.0, 5000.0)?;
        let fy = in_range("camera.fy", self.fy, 10.0, 5000.0)?;
        let cx = in_range("camera.cx", self.cx, 0.0, width as f64)?;
        let cy = in_range("camera.cy", self.cy, 0.0, height as f64)?;
        for (i, v) in self.hand_eye_translation.iter().enumerate() {
            in_range(&format!("camera.hand_eye_translation[{i}]"), *v, -0.5, 0.5)?;
        }
        for (i, v) in self.hand_eye_rpy.iter().enumerate() {
            in_range(&format!("camera.hand_eye_rpy[{i}]"), *v, -PI, PI)?;
        }
        Ok(CameraGeometry {
            width,
            height,
            intrinsics: [fx, fy, cx, cy],
            hand_eye_translation: self.hand_eye_translation,
            hand_eye_rpy: self.hand_eye_rpy,
        })
    }
}

impl Validate for WorkcellFile {
    type Checked = WorkcellConfig;

    fn validate(self) -> Result<WorkcellConfig, FieldError> {
        let s = &self.spoon;
        Ok(WorkcellConfig {
            bowl: bowl(&self.bowl)?,
            bowl_region: region(&self.bowl)?,
            spoon: SpoonConfig {
                length: in_range("spoon.length", s.length, 0.03, 0.30)?,
                dish_length: in_range("spoon.dish_length", s.dish_length, 0.01, 0.10)?,
                dish_width: in_range("spoon.dish_width", s.dish_width, 0.01, 0.08)?,
                dish_rim: in_range("spoon.dish_rim", s.dish_rim, 0.0, 0.03)?,
            },
            camera: self.camera.validate()?,
            observation_q: joints("observation.q", self.observation.q, TAU)?,
            transfer: transfer(&self.transfer)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nominal_bowl_is_in_its_region() {
        let w = WorkcellConfig::default();
        assert!(w.bowl_region.contains(&w.bowl.pose));
        let mut far = w.bowl.pose;
        far[0] += 0.2;
        assert!(!w.bowl_region.contains(&far));
        far = w.bowl.pose;
        far[2] += 0.02;
        assert!(!w.bowl_region.contains(&far));
        far[2] = f64::NAN;
        assert!(!w.bowl_region.contains(&far));
    }

    #[test]
    fn a_bowl_outside_its_region_is_refused() {
        let raw = WorkcellFile {
            bowl: BowlRaw {
                pose: [0.3, -0.13, 0.05, 0.0],
                ..BowlRaw::default()
            },
            ..WorkcellFile::default()
        };
        let e = raw.validate().unwrap_err();
        assert_eq!(e.field, "bowl.pose[0]");
    }
}
