//! Seeded initial positions of the food in the bowl frame.
//!
//! Owns the lattice fill of particles (to a depth once settled, inside the flared wall, outside keep-out
//! boxes) and the placement of chunks on the floor. Invariants: every position is inside the
//! bowl with a clearance of one particle radius (or half a chunk) from the wall; the same seed
//! gives the same positions.

use crate::scene::error::SceneError;
use lava_config::world::{chunk_slots, BowlConfig};
use rand::seq::SliceRandom;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Particle centres filling the bowl to `depth` with spheres of `radius` on a cubic lattice
/// (seeded jitter of a tenth of a radius), skipping points inside any `keep_out` disc
/// (x, y, radius) below `keep_out_top`.
pub fn fill(
    bowl: &BowlConfig,
    depth: f64,
    radius: f64,
    keep_out: &[[f64; 3]],
    keep_out_top: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<[f64; 3]> {
    let pitch = 2.0 * radius * 1.02;
    let mut out = Vec::new();
    // Alternate layers nest into each other's hollows when they settle, a layer pitch of
    // sqrt(2) r: count the layers that fill `depth` once settled.
    let settled = std::f64::consts::SQRT_2 * radius;
    let layers = ((depth - 2.0 * radius) / settled).round().max(0.0) as usize + 1;
    for layer in 0..layers {
        let z = radius + layer as f64 * pitch + 0.0005;
        let reach = bowl.radius_at(z - radius) - radius - 0.001;
        if reach <= 0.0 {
            continue;
        }
        // Alternate layers are shifted by half a pitch so that they nest.
        let shift = if layer % 2 == 1 { pitch / 2.0 } else { 0.0 };
        let k = (reach / pitch).ceil() as i64 + 1;
        for i in -k..=k {
            for j in -k..=k {
                let x = i as f64 * pitch + shift + rng.gen_range(-0.1..0.1) * radius;
                let y = j as f64 * pitch + shift + rng.gen_range(-0.1..0.1) * radius;
                if x * x + y * y > reach * reach {
                    continue;
                }
                let blocked = z < keep_out_top
                    && keep_out.iter().any(|c| {
                        let (dx, dy) = (x - c[0], y - c[1]);
                        dx * dx + dy * dy < (c[2] + radius) * (c[2] + radius)
                    });
                if !blocked {
                    out.push([x, y, z]);
                }
            }
        }
    }
    out
}

/// Centres (x, y) of `n` chunks of edge `size` on the floor: the configured positions, or
/// seeded slots of [`chunk_slots`] with a small jitter.
pub fn chunks(
    bowl: &BowlConfig,
    n: usize,
    size: f64,
    given: &[[f64; 2]],
    rng: &mut ChaCha8Rng,
) -> Result<Vec<[f64; 2]>, SceneError> {
    if !given.is_empty() {
        return Ok(given.to_vec());
    }
    let mut slots = chunk_slots(bowl, size);
    if slots.len() < n {
        return Err(SceneError::NoRoom {
            wanted: n,
            slots: slots.len(),
        });
    }
    slots.shuffle(rng);
    Ok(slots
        .into_iter()
        .take(n)
        .map(|[x, y]| {
            [
                x + rng.gen_range(-0.12..0.12) * size,
                y + rng.gen_range(-0.12..0.12) * size,
            ]
        })
        .collect())
}
