//! The z-buffer rasteriser: colour, depth and instance id per pixel.
//!
//! Owns [`Raster`]. Invariants: a pixel keeps the nearest surface (smallest camera z) drawn
//! over it, with that surface's instance id; triangles with a vertex nearer than `NEAR` are
//! skipped (near-plane culling, not clipping); shading is Lambertian, two-sided, from one
//! directional light plus an ambient term; spheres are drawn as exact ray-sphere impostors;
//! liquid spheres are drawn into their own layer and blended over the rest where in front.

use crate::camera::mesh::Primitive;
use crate::camera::model::CameraModel;
use crate::camera::InstanceId;
use nalgebra::{Isometry3, Matrix3, Vector3};

/// Nearest rendered distance, m.
pub const NEAR: f32 = 0.01;

/// The render buffers.
#[derive(Debug, Clone)]
pub struct Raster {
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
    /// Linear colour per pixel.
    pub colour: Vec<[f32; 3]>,
    /// Camera z per pixel (infinity where nothing was drawn).
    pub depth: Vec<f32>,
    /// Instance id per pixel.
    pub ids: Vec<InstanceId>,
}

struct View {
    r: Matrix3<f32>,
    t: Vector3<f32>,
    k: [f32; 4],
    light: Vector3<f32>,
    intensity: f32,
    ambient: f32,
}

impl View {
    fn to_cam(&self, p: [f32; 3]) -> Vector3<f32> {
        self.r * Vector3::new(p[0], p[1], p[2]) + self.t
    }

    fn shade(&self, colour: [f32; 3], n: Vector3<f32>, view: Vector3<f32>) -> [f32; 3] {
        let n = if n.dot(&view) > 0.0 { -n } else { n };
        let d = n.dot(&self.light).max(0.0) * self.intensity + self.ambient;
        colour.map(|c| c * d)
    }
}

impl Raster {
    /// Renders `prims` seen from `camera` (base frame) with a light towards `light_dir`
    /// (base frame), background `background`.
    pub fn render(
        model: &CameraModel,
        camera: &Isometry3<f64>,
        prims: &[Primitive],
        light_dir: [f32; 3],
        intensity: f32,
        ambient: f32,
    ) -> Raster {
        let (w, h) = (model.width, model.height);
        let inv = camera.inverse();
        let rot = inv.rotation.to_rotation_matrix();
        let r: Matrix3<f32> = rot.matrix().map(|x| x as f32);
        let tv = inv.translation.vector;
        let view = View {
            r,
            t: Vector3::new(tv.x as f32, tv.y as f32, tv.z as f32),
            k: model.k.map(|x| x as f32),
            light: r * Vector3::new(light_dir[0], light_dir[1], light_dir[2]),
            intensity,
            ambient,
        };
        let blank = || Raster {
            width: w,
            height: h,
            colour: vec![[0.05, 0.05, 0.06]; w * h],
            depth: vec![f32::INFINITY; w * h],
            ids: vec![0; w * h],
        };
        let mut out = blank();
        let mut liquid: Option<(Raster, f32)> = None;
        for p in prims {
            match p {
                Primitive::Tri { v, colour, id } => out.triangle(&view, v, *colour, *id),
                Primitive::Sphere { c, r, colour, id } => out.sphere(&view, *c, *r, *colour, *id),
                Primitive::Liquid {
                    c,
                    r,
                    colour,
                    alpha,
                    id,
                } => {
                    let (layer, a) = liquid.get_or_insert_with(|| (blank(), *alpha));
                    *a = *alpha;
                    layer.sphere(&view, *c, *r, *colour, *id);
                }
            }
        }
        if let Some((layer, alpha)) = liquid {
            out.composite(&layer, alpha);
        }
        out
    }

    /// Blends a translucent layer over the opaque buffers where it lies in front; a chunk
    /// seen through it keeps its id.
    fn composite(&mut self, layer: &Raster, alpha: f32) {
        for i in 0..self.depth.len() {
            if layer.depth[i] >= self.depth[i] {
                continue;
            }
            let (front, back) = (layer.colour[i], self.colour[i]);
            self.colour[i] = [0, 1, 2].map(|c| alpha * front[c] + (1.0 - alpha) * back[c]);
            self.depth[i] = layer.depth[i];
            if self.ids[i] < crate::camera::ID_CHUNK0 {
                self.ids[i] = layer.ids[i];
            }
        }
    }

    fn triangle(&mut self, view: &View, v: &[[f32; 3]; 3], colour: [f32; 3], id: InstanceId) {
        let c = v.map(|p| view.to_cam(p));
        if c.iter().any(|p| p.z < NEAR) {
            return;
        }
        let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
        let norm = n.norm();
        if norm <= 0.0 {
            return;
        }
        let shaded = view.shade(colour, n / norm, c[0]);
        let [fx, fy, cx, cy] = view.k;
        let s = c.map(|p| [fx * p.x / p.z + cx, fy * p.y / p.z + cy, 1.0 / p.z]);
        let area =
            (s[1][0] - s[0][0]) * (s[2][1] - s[0][1]) - (s[2][0] - s[0][0]) * (s[1][1] - s[0][1]);
        if area.abs() < 1e-9 {
            return;
        }
        let min_x = s
            .iter()
            .map(|p| p[0])
            .fold(f32::INFINITY, f32::min)
            .floor()
            .max(0.0) as usize;
        let max_x = s
            .iter()
            .map(|p| p[0])
            .fold(f32::NEG_INFINITY, f32::max)
            .ceil();
        let min_y = s
            .iter()
            .map(|p| p[1])
            .fold(f32::INFINITY, f32::min)
            .floor()
            .max(0.0) as usize;
        let max_y = s
            .iter()
            .map(|p| p[1])
            .fold(f32::NEG_INFINITY, f32::max)
            .ceil();
        if max_x < 0.0 || max_y < 0.0 {
            return;
        }
        let max_x = (max_x as usize).min(self.width.saturating_sub(1));
        let max_y = (max_y as usize).min(self.height.saturating_sub(1));
        let edge = |a: [f32; 3], b: [f32; 3], x: f32, y: f32| {
            (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])
        };
        for y in min_y..=max_y {
            let py = y as f32 + 0.5;
            for x in min_x..=max_x {
                let px = x as f32 + 0.5;
                let w0 = edge(s[1], s[2], px, py) / area;
                let w1 = edge(s[2], s[0], px, py) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let inv_z = w0 * s[0][2] + w1 * s[1][2] + w2 * s[2][2];
                let z = 1.0 / inv_z;
                let i = y * self.width + x;
                if z < self.depth[i] {
                    self.depth[i] = z;
                    self.ids[i] = id;
                    self.colour[i] = shaded;
                }
            }
        }
    }

    fn sphere(&mut self, view: &View, c: [f32; 3], r: f32, colour: [f32; 3], id: InstanceId) {
        let c = view.to_cam(c);
        if c.z - r < NEAR {
            return;
        }
        let [fx, fy, cx, cy] = view.k;
        let (u, v) = (fx * c.x / c.z + cx, fy * c.y / c.z + cy);
        let rad = fx.max(fy) * r / (c.z - r) + 1.0;
        let x0 = (u - rad).floor().max(0.0) as usize;
        let y0 = (v - rad).floor().max(0.0) as usize;
        let x1 = (u + rad).ceil().min(self.width as f32 - 1.0);
        let y1 = (v + rad).ceil().min(self.height as f32 - 1.0);
        if x1 < 0.0 || y1 < 0.0 {
            return;
        }
        let cc = c.dot(&c) - r * r;
        for y in y0..=(y1 as usize) {
            for x in x0..=(x1 as usize) {
                // Ray through the pixel centre: d = ((x - cx) / fx, (y - cy) / fy, 1).
                let d = Vector3::new((x as f32 + 0.5 - cx) / fx, (y as f32 + 0.5 - cy) / fy, 1.0);
                let a = d.dot(&d);
                let b = d.dot(&c);
                let disc = b * b - a * cc;
                if disc < 0.0 {
                    continue;
                }
                let t = (b - disc.sqrt()) / a;
                let z = t; // d.z = 1: the ray parameter is the camera z.
                let i = y * self.width + x;
                if z > NEAR && z < self.depth[i] {
                    let hit = d * t;
                    let n = (hit - c) / r;
                    self.depth[i] = z;
                    self.ids[i] = id;
                    self.colour[i] = view.shade(colour, n, hit);
                }
            }
        }
    }
}
