//! The bowl world as render primitives: triangles (table, bowl, spoon, boxes, hulls) and
//! spheres (particles), in the base frame, each with a colour and an instance id.
//!
//! Owns [`Primitive`] and [`world_primitives`]. Invariants: triangles are listed with
//! consistent ids per object; the bowl is a closed surface of revolution (inner floor and
//! wall, rim, outer wall) of `SEGMENTS` sectors.

use crate::camera::randomise::Randomisation;
use crate::camera::{InstanceId, ID_BOWL, ID_CHUNK0, ID_FOOD, ID_NONE, ID_SPOON};
use crate::scene::{BowlWorld, FoodShape};
use nalgebra::{Isometry3, Point3};

/// Opacity of soup broth.
pub const BROTH_ALPHA: f32 = 0.45;

/// Sectors of the rendered bowl.
pub const SEGMENTS: usize = 48;

/// One thing to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// A triangle (base frame).
    Tri {
        /// Vertices.
        v: [[f32; 3]; 3],
        /// Colour, linear 0..1.
        colour: [f32; 3],
        /// Instance id.
        id: InstanceId,
    },
    /// A sphere of translucent liquid (soup broth): drawn over what lies behind it with
    /// opacity `alpha`; a chunk seen through it keeps its instance id.
    Liquid {
        /// Centre.
        c: [f32; 3],
        /// Radius.
        r: f32,
        /// Colour.
        colour: [f32; 3],
        /// Opacity, 0..1.
        alpha: f32,
        /// Instance id.
        id: InstanceId,
    },
    /// A sphere (base frame).
    Sphere {
        /// Centre.
        c: [f32; 3],
        /// Radius.
        r: f32,
        /// Colour.
        colour: [f32; 3],
        /// Instance id.
        id: InstanceId,
    },
}

fn p32(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

fn quad(out: &mut Vec<Primitive>, q: [[f32; 3]; 4], colour: [f32; 3], id: InstanceId) {
    out.push(Primitive::Tri {
        v: [q[0], q[1], q[2]],
        colour,
        id,
    });
    out.push(Primitive::Tri {
        v: [q[0], q[2], q[3]],
        colour,
        id,
    });
}

/// The 12 triangles of a box of half extents `h` centred at `c` in the frame `pose`.
pub fn cuboid(
    out: &mut Vec<Primitive>,
    pose: &Isometry3<f64>,
    c: [f64; 3],
    h: [f64; 3],
    colour: [f32; 3],
    id: InstanceId,
) {
    let corner = |sx: f64, sy: f64, sz: f64| {
        p32(&(pose * Point3::new(c[0] + sx * h[0], c[1] + sy * h[1], c[2] + sz * h[2])))
    };
    let faces = [
        [(1., -1., -1.), (1., 1., -1.), (1., 1., 1.), (1., -1., 1.)],
        [
            (-1., -1., -1.),
            (-1., -1., 1.),
            (-1., 1., 1.),
            (-1., 1., -1.),
        ],
        [(-1., 1., -1.), (-1., 1., 1.), (1., 1., 1.), (1., 1., -1.)],
        [
            (-1., -1., -1.),
            (1., -1., -1.),
            (1., -1., 1.),
            (-1., -1., 1.),
        ],
        [(-1., -1., 1.), (1., -1., 1.), (1., 1., 1.), (-1., 1., 1.)],
        [
            (-1., -1., -1.),
            (-1., 1., -1.),
            (1., 1., -1.),
            (1., -1., -1.),
        ],
    ];
    for f in faces {
        quad(out, f.map(|(x, y, z)| corner(x, y, z)), colour, id);
    }
}

/// Every primitive of the world under a randomised appearance.
pub fn world_primitives(world: &BowlWorld, look: &Randomisation) -> Vec<Primitive> {
    let mut out = Vec::new();
    let bowl = world.bowl();
    let b = &bowl.cfg;
    let pose = bowl.pose;
    // Table: a square around the bowl at its outer bottom.
    let t = 0.6;
    let z = -b.wall;
    let corner = |x: f64, y: f64| p32(&(pose * Point3::new(x, y, z)));
    quad(
        &mut out,
        [corner(-t, -t), corner(t, -t), corner(t, t), corner(-t, t)],
        look.table,
        ID_NONE,
    );
    // Bowl: profile (radius, height) from the inner centre out over the rim to the outer base.
    let profile = [
        (0.0, 0.0),
        (b.floor_radius, 0.0),
        (b.rim_radius, b.depth),
        (b.rim_radius + b.wall, b.depth),
        (b.floor_radius + b.wall, -b.wall),
    ];
    for s in 0..SEGMENTS {
        let a0 = s as f64 * std::f64::consts::TAU / SEGMENTS as f64;
        let a1 = (s + 1) as f64 * std::f64::consts::TAU / SEGMENTS as f64;
        let at =
            |(r, h): (f64, f64), a: f64| p32(&(pose * Point3::new(r * a.cos(), r * a.sin(), h)));
        for w in profile.windows(2) {
            quad(
                &mut out,
                [at(w[0], a0), at(w[0], a1), at(w[1], a1), at(w[1], a0)],
                look.bowl,
                ID_BOWL,
            );
        }
    }
    // Spoon.
    let spoon = world.spoon();
    for (c, h) in &spoon.boxes {
        cuboid(&mut out, &spoon.pose, *c, *h, look.spoon, ID_SPOON);
    }
    // Food. Soup broth is translucent: its tofu shows through.
    let soup = world.config().food.kind == lava_config::FoodKind::SoupTofu;
    for body in world.food().iter().filter(|b| !b.eaten) {
        let colour = look.food(body.kind);
        let id = body
            .chunk
            .map_or(ID_FOOD, |c| ID_CHUNK0.saturating_add(c as InstanceId));
        let pose = world.food_pose(body);
        match &body.shape {
            FoodShape::Ball { radius } if soup => out.push(Primitive::Liquid {
                c: p32(&Point3::from(pose.translation.vector)),
                r: *radius as f32,
                colour,
                alpha: BROTH_ALPHA,
                id,
            }),
            FoodShape::Ball { radius } => out.push(Primitive::Sphere {
                c: p32(&Point3::from(pose.translation.vector)),
                r: *radius as f32,
                colour,
                id,
            }),
            FoodShape::Cuboid { half } => cuboid(&mut out, &pose, [0.0; 3], *half, colour, id),
            FoodShape::Hull { triangles } => {
                for tri in triangles {
                    out.push(Primitive::Tri {
                        v: tri.map(|p| p32(&(pose * Point3::new(p[0], p[1], p[2])))),
                        colour,
                        id,
                    });
                }
            }
        }
    }
    out
}
