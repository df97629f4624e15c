//! One camera frame: the 8-bit RGB image and its ground truth.
//!
//! Owns [`Frame`], [`GroundTruth`], [`Instance`] and [`InstanceClass`]. Invariants: `rgb` has
//! `3 * width * height` bytes and `ids` `width * height` entries, row-major from the top left;
//! every instance listed has at least one pixel, in id order; the ground truth's depth `h` is
//! the food level measured from the physical state when the frame was taken.

use crate::camera::mesh::world_primitives;
use crate::camera::model::CameraModel;
use crate::camera::randomise::Randomisation;
use crate::camera::raster::Raster;
use crate::camera::{InstanceId, ID_BOWL, ID_CHUNK0, ID_FOOD, ID_SPOON};
use crate::scene::BowlWorld;
use lava_config::{FoodKind, PrimitiveClass};
use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr_free::gaussian;

/// What an instance is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstanceClass {
    /// The bowl.
    Bowl,
    /// The spoon.
    Spoon,
    /// Particulate food (cereal, water, yogurt).
    Food,
    /// One chunk (tofu, fruit, jelly cube).
    Chunk,
}

impl InstanceClass {
    /// Label name.
    pub fn name(self) -> &'static str {
        match self {
            InstanceClass::Bowl => "bowl",
            InstanceClass::Spoon => "spoon",
            InstanceClass::Food => "food",
            InstanceClass::Chunk => "chunk",
        }
    }
}

/// One visible instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Its pixel id.
    pub id: InstanceId,
    /// What it is.
    pub class: InstanceClass,
    /// The food it is made of (None for bowl and spoon).
    pub kind: Option<FoodKind>,
    /// Visible pixels.
    pub area: usize,
    /// Bounding box x, y, width, height, px.
    pub bbox: [usize; 4],
}

/// Ground truth of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundTruth {
    /// The food kind in the bowl.
    pub kind: FoodKind,
    /// ScoopNet's class.
    pub primitive: PrimitiveClass,
    /// Food level above the inner bottom, m (DepthNet's h).
    pub depth_h: f64,
    /// Visible instances.
    pub instances: Vec<Instance>,
    /// `base_T_camera`.
    pub camera_pose: Isometry3<f64>,
    /// Simulated capture time, s.
    pub time: f64,
}

/// A rendered frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
    /// RGB bytes.
    pub rgb: Vec<u8>,
    /// Instance id per pixel.
    pub ids: Vec<InstanceId>,
    /// Ground truth.
    pub truth: GroundTruth,
}

/// Minimal seeded Gaussian noise (Box-Muller), so that no distribution crate is needed.
mod rand_distr_free {
    use rand::Rng;

    /// A standard normal sample.
    pub fn gaussian<R: Rng>(rng: &mut R) -> f32 {
        let u1: f32 = rng.gen_range(1e-7..1.0);
        let u2: f32 = rng.gen_range(0.0..1.0);
        (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
    }
}

/// What a frame needs from the world, copied out quickly (under the world's lock) so that
/// rasterising (tens of ms) does not hold the physics back.
#[derive(Debug, Clone)]
pub struct Snapshot {
    camera: Isometry3<f64>,
    prims: Vec<crate::camera::mesh::Primitive>,
    kind: FoodKind,
    chunk_kinds: Vec<FoodKind>,
    depth_h: f64,
    time: f64,
}

impl Snapshot {
    /// Copies what the camera on a flange at `flange` (base frame) sees of `world`.
    pub fn take(
        world: &BowlWorld,
        model: &CameraModel,
        flange: &Isometry3<f64>,
        look: &Randomisation,
    ) -> Snapshot {
        Snapshot {
            camera: model.pose(flange),
            prims: world_primitives(world, look),
            kind: world.config().food.kind,
            chunk_kinds: world.chunks().iter().map(|c| c.kind).collect(),
            depth_h: world.food_level(),
            time: world.time(),
        }
    }

    /// Rasterises the snapshot under `look`.
    pub fn render(self, model: &CameraModel, look: &Randomisation) -> Frame {
        let raster = Raster::render(
            model,
            &self.camera,
            &self.prims,
            look.light_dir,
            look.light,
            look.ambient,
        );
        let (w, h) = (raster.width, raster.height);
        let mut colour = raster.colour;
        if look.blur > 0 {
            box_blur(&mut colour, w, h, look.blur);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(look.noise_seed);
        let mut rgb = Vec::with_capacity(3 * w * h);
        for c in &colour {
            for v in c {
                let mut x = v.clamp(0.0, 1.0).sqrt() * 255.0;
                if look.noise_sigma > 0.0 {
                    x += gaussian(&mut rng) * look.noise_sigma;
                }
                rgb.push(x.round().clamp(0.0, 255.0) as u8);
            }
        }
        let instances = instances(self.kind, &self.chunk_kinds, &raster.ids, w);
        Frame {
            width: w,
            height: h,
            rgb,
            ids: raster.ids,
            truth: GroundTruth {
                kind: self.kind,
                primitive: self.kind.primitive(),
                depth_h: self.depth_h,
                instances,
                camera_pose: self.camera,
                time: self.time,
            },
        }
    }
}

impl Frame {
    /// The bowl of `cfg` built, settled `steps` physics steps and seen undisturbed (no
    /// randomisation) by `cfg`'s camera on a flange at `flange`: the frame a test of what
    /// vision makes of a set-up starts from.
    pub fn of_settled_bowl(
        cfg: &lava_config::WorldConfig,
        steps: usize,
        flange: &Isometry3<f64>,
    ) -> Result<Frame, crate::scene::SceneError> {
        let mut world = BowlWorld::new(cfg)?;
        world.settle(steps);
        Ok(Frame::capture(
            &world,
            &CameraModel::new(&cfg.camera),
            flange,
            &Randomisation::none(),
        ))
    }

    /// Renders the world from the camera on a flange at `flange` (base frame).
    pub fn capture(
        world: &BowlWorld,
        model: &CameraModel,
        flange: &Isometry3<f64>,
        look: &Randomisation,
    ) -> Frame {
        Snapshot::take(world, model, flange, look).render(model, look)
    }

    /// The binary mask of one instance.
    pub fn mask(&self, id: InstanceId) -> Vec<bool> {
        self.ids.iter().map(|&i| i == id).collect()
    }
}

fn instances(
    kind: FoodKind,
    chunk_kinds: &[FoodKind],
    ids: &[InstanceId],
    w: usize,
) -> Vec<Instance> {
    let n = ID_CHUNK0 as usize + chunk_kinds.len();
    let mut area = vec![0usize; n];
    let mut bbox = vec![[usize::MAX, usize::MAX, 0, 0]; n];
    for (i, &id) in ids.iter().enumerate() {
        let id = id as usize;
        if id == 0 || id >= n {
            continue;
        }
        let (x, y) = (i % w, i / w);
        area[id] += 1;
        let b = &mut bbox[id];
        b[0] = b[0].min(x);
        b[1] = b[1].min(y);
        b[2] = b[2].max(x);
        b[3] = b[3].max(y);
    }
    (1..n)
        .filter(|&id| area[id] > 0)
        .map(|id| {
            let (class, k) = match id as InstanceId {
                ID_BOWL => (InstanceClass::Bowl, None),
                ID_SPOON => (InstanceClass::Spoon, None),
                ID_FOOD => (
                    InstanceClass::Food,
                    Some(if kind == FoodKind::SoupTofu {
                        FoodKind::Water
                    } else {
                        kind
                    }),
                ),
                c => (
                    InstanceClass::Chunk,
                    chunk_kinds.get((c - ID_CHUNK0) as usize).copied(),
                ),
            };
            let b = bbox[id];
            Instance {
                id: id as InstanceId,
                class,
                kind: k,
                area: area[id],
                bbox: [b[0], b[1], b[2] - b[0] + 1, b[3] - b[1] + 1],
            }
        })
        .collect()
}

/// A separable box blur of radius `r`, in place.
fn box_blur(img: &mut [[f32; 3]], w: usize, h: usize, r: usize) {
    let mut tmp = img.to_vec();
    let pass = |src: &[[f32; 3]], dst: &mut [[f32; 3]], horizontal: bool| {
        let (outer, inner) = if horizontal { (h, w) } else { (w, h) };
        for o in 0..outer {
            let at = |i: usize| if horizontal { o * w + i } else { i * w + o };
            for i in 0..inner {
                let lo = i.saturating_sub(r);
                let hi = (i + r).min(inner - 1);
                let mut s = [0.0f32; 3];
                for j in lo..=hi {
                    let p = src[at(j)];
                    s = [s[0] + p[0], s[1] + p[1], s[2] + p[2]];
                }
                let n = (hi - lo + 1) as f32;
                dst[at(i)] = s.map(|v| v / n);
            }
        }
    };
    pass(img, &mut tmp, true);
    pass(&tmp, img, false);
}
