//! Domain randomisation: seeded colours of the bowl, table and food, light direction and
//! intensity, pixel noise, blur and a small bowl offset.
//!
//! Owns [`Randomisation`]. Invariants: every value is within the configured ranges; the same
//! seed gives the same values; [`Randomisation::none`] is the neutral setting (base colours,
//! light from above, no noise, no blur, no offset).

use lava_config::{CameraConfig, FoodKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One draw of the randomised appearance.
#[derive(Debug, Clone, PartialEq)]
pub struct Randomisation {
    /// Table colour, linear 0..1.
    pub table: [f32; 3],
    /// Bowl colour.
    pub bowl: [f32; 3],
    /// Spoon colour.
    pub spoon: [f32; 3],
    /// Additive colour shift of the food.
    pub food_shift: [f32; 3],
    /// Light direction in the base frame (towards the light, unit).
    pub light_dir: [f32; 3],
    /// Light intensity.
    pub light: f32,
    /// Ambient term.
    pub ambient: f32,
    /// Pixel noise standard deviation (0..255).
    pub noise_sigma: f32,
    /// Box-blur radius, px.
    pub blur: usize,
    /// Bowl offset, m (x, y in the base frame).
    pub bowl_offset: [f64; 2],
    /// Seed of the pixel noise.
    pub noise_seed: u64,
}

/// The base colour of a food kind.
pub fn food_colour(kind: FoodKind) -> [f32; 3] {
    match kind {
        FoodKind::Cereal => [0.85, 0.62, 0.25],
        FoodKind::Water | FoodKind::SoupTofu => [0.55, 0.7, 0.85],
        FoodKind::Yogurt => [0.95, 0.94, 0.9],
        FoodKind::Jelly => [0.85, 0.15, 0.25],
        FoodKind::Tofu => [0.96, 0.93, 0.8],
        FoodKind::Fruit => [0.95, 0.85, 0.45],
    }
}

impl Randomisation {
    /// The neutral appearance.
    pub fn none() -> Randomisation {
        Randomisation {
            table: [0.45, 0.32, 0.22],
            bowl: [0.82, 0.85, 0.88],
            spoon: [0.7, 0.7, 0.72],
            food_shift: [0.0; 3],
            light_dir: normalise([0.3, -0.2, 1.0]),
            light: 0.75,
            ambient: 0.3,
            noise_sigma: 0.0,
            blur: 0,
            bowl_offset: [0.0; 2],
            noise_seed: 0,
        }
    }

    /// A seeded draw within the configured ranges.
    pub fn draw(cfg: &CameraConfig, seed: u64) -> Randomisation {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_ca3e_u64);
        let base = Randomisation::none();
        let j = cfg.colour_jitter as f32;
        let jitter = |c: [f32; 3], rng: &mut ChaCha8Rng| {
            c.map(|v| (v + rng.gen_range(-j..=j)).clamp(0.0, 1.0))
        };
        let table = jitter(base.table, &mut rng);
        let bowl = jitter(base.bowl, &mut rng);
        let spoon = jitter(base.spoon, &mut rng);
        let food_shift = [0.0; 3].map(|_| rng.gen_range(-j..=j) * 0.5);
        let lj = cfg.light_jitter as f32;
        let light_dir = normalise([rng.gen_range(-0.6..0.6), rng.gen_range(-0.6..0.6), 1.0]);
        let light = base.light * (1.0 + rng.gen_range(-lj..=lj));
        let ambient = base.ambient * (1.0 + rng.gen_range(-lj..=lj) * 0.5);
        let noise_sigma = rng.gen_range(0.0..=cfg.noise_sigma as f32);
        let blur = rng.gen_range(0.0..=cfg.blur_radius).round() as usize;
        let o = cfg.bowl_offset;
        let bowl_offset = [rng.gen_range(-o..=o), rng.gen_range(-o..=o)];
        Randomisation {
            table,
            bowl,
            spoon,
            food_shift,
            light_dir,
            light,
            ambient,
            noise_sigma,
            blur,
            bowl_offset,
            noise_seed: rng.gen(),
        }
    }

    /// The food colour under this draw.
    pub fn food(&self, kind: FoodKind) -> [f32; 3] {
        let c = food_colour(kind);
        [0, 1, 2].map(|i| (c[i] + self.food_shift[i]).clamp(0.0, 1.0))
    }
}

fn normalise(v: [f32; 3]) -> [f32; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / n)
}
