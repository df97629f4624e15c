//! Decision pictures: the frame with TargetNet's masks, the fitted bowl rim, the subregions
//! (R2's circle, R1's sector), the chosen target and the stroke, and the primitive with its
//! parameters written on it; saved as PNG (`lava-vision run --overlays DIR`, `infer`).
//!
//! Owns [`draw_overlay`] and [`write_overlay`]. Invariant: metric shapes are drawn by
//! projecting them through the same [`CameraView`] the decision used, so the picture shows
//! exactly where the policy thought things were.

use crate::pipeline::Outcome;
use crate::policy::{Action, BowlGeometry, CameraView, ObservedClass, PolicyParams};
use glam::{Vec2, Vec3};
use lava_msg::frame::{FRAME_HEIGHT, FRAME_WIDTH};
use opencv::core::{Mat, Point, Scalar, Vector};
use opencv::imgproc;
use opencv::prelude::*;
use std::path::Path;

/// BGR colours.
fn colour(class: Option<ObservedClass>) -> Scalar {
    match class {
        Some(ObservedClass::Bowl) => Scalar::new(255.0, 160.0, 40.0, 0.0),
        Some(ObservedClass::Chunk) => Scalar::new(40.0, 200.0, 255.0, 0.0),
        Some(ObservedClass::Jelly) => Scalar::new(200.0, 60.0, 220.0, 0.0),
        None => Scalar::new(160.0, 160.0, 160.0, 0.0),
    }
}

fn pt(p: [f32; 2]) -> Point {
    Point::new(p[0].round() as i32, p[1].round() as i32)
}

/// The polyline of a bowl-frame circle at height `z` above the bowl plane.
fn circle_points(view: &CameraView, o: &Outcome, radius: f32, z: f32) -> Vector<Point> {
    (0..=72)
        .filter_map(|i| {
            let a = i as f32 / 72.0 * std::f32::consts::TAU;
            let p = o.bowl.to_base(Vec2::from_angle(a) * radius);
            view.project(Vec3::new(p.x, p.y, o.bowl.z + z)).map(pt)
        })
        .collect()
}

fn to_image(o: &Outcome, view: &CameraView, bowl_frame: Vec2, z: f32) -> Option<Point> {
    let p = o.bowl.to_base(bowl_frame);
    view.project(Vec3::new(p.x, p.y, o.bowl.z + z)).map(pt)
}

/// The frame (RGB, 640 x 480) with the decision drawn over it, as a BGR matrix; chunk
/// shapes are drawn `h` above the floor.
pub fn draw_overlay(
    rgb: &[u8],
    o: &Outcome,
    view: &CameraView,
    geometry: &BowlGeometry,
    params: &PolicyParams,
    h: f32,
) -> opencv::Result<Mat> {
    let flat = Mat::new_rows_cols_with_data(FRAME_HEIGHT as i32, (FRAME_WIDTH * 3) as i32, rgb)?;
    let shaped = flat.reshape(3, FRAME_HEIGHT as i32)?;
    let mut img = Mat::default();
    imgproc::cvt_color_def(&shaped, &mut img, imgproc::COLOR_RGB2BGR)?;
    // Masks: tint and outline.
    for d in &o.detections {
        let c = colour(ObservedClass::from_name(&d.class));
        for p in d.mask.outline_points() {
            imgproc::circle(&mut img, pt(p), 1, c, -1, imgproc::LINE_8, 0)?;
        }
    }
    let white = Scalar::new(255.0, 255.0, 255.0, 0.0);
    let yellow = Scalar::new(0.0, 230.0, 255.0, 0.0);
    let green = Scalar::new(60.0, 220.0, 60.0, 0.0);
    // The rim and the floor's edge.
    let rim = circle_points(view, o, geometry.rim_radius, geometry.depth);
    imgproc::polylines(&mut img, &rim, false, white, 1, imgproc::LINE_AA, 0)?;
    let floor = circle_points(view, o, geometry.floor_radius, h);
    imgproc::polylines(&mut img, &floor, false, white, 1, imgproc::LINE_AA, 0)?;
    // R2's circle and R1's sector.
    let r2 = circle_points(view, o, params.centre_radius, h);
    imgproc::polylines(&mut img, &r2, false, green, 1, imgproc::LINE_AA, 0)?;
    for side in [-1.0f32, 1.0] {
        let a = params.scoop_heading + side * params.r1_half_angle;
        let from = to_image(o, view, Vec2::from_angle(a) * params.centre_radius, h);
        let to = to_image(o, view, Vec2::from_angle(a) * geometry.floor_radius, h);
        if let (Some(f), Some(t)) = (from, to) {
            imgproc::line(&mut img, f, t, green, 1, imgproc::LINE_AA, 0)?;
        }
    }
    // The target and the stroke.
    if let Some(t) = &o.decision.target {
        if let Some(c) = to_image(o, view, t.centroid, h) {
            imgproc::draw_marker(
                &mut img,
                c,
                yellow,
                imgproc::MARKER_CROSS,
                18,
                2,
                imgproc::LINE_AA,
            )?;
        }
    }
    let stroke = match o.decision.action {
        Action::WallGuidedScoop { delta, gamma } => {
            let dir = Vec2::from_angle(gamma + std::f32::consts::PI);
            Some((dir * (delta - 0.015).max(0.0), dir * geometry.floor_radius))
        }
        Action::Align { delta, gamma, push } => {
            let out = Vec2::from_angle(gamma + std::f32::consts::PI);
            let land = out * (delta + params.align_behind);
            Some((land, land - out * push))
        }
        _ => None,
    };
    if let Some((a, b)) = stroke {
        if let (Some(a), Some(b)) = (to_image(o, view, a, h), to_image(o, view, b, h)) {
            imgproc::arrowed_line(&mut img, a, b, yellow, 2, imgproc::LINE_AA, 0, 0.2)?;
        }
    }
    let lines = caption(o);
    for (i, text) in lines.iter().enumerate() {
        let at = Point::new(
            8,
            FRAME_HEIGHT as i32 - 12 - 18 * (lines.len() - 1 - i) as i32,
        );
        imgproc::put_text(
            &mut img,
            text,
            at,
            imgproc::FONT_HERSHEY_SIMPLEX,
            0.5,
            Scalar::all(0.0),
            3,
            imgproc::LINE_AA,
            false,
        )?;
        imgproc::put_text(
            &mut img,
            text,
            at,
            imgproc::FONT_HERSHEY_SIMPLEX,
            0.5,
            white,
            1,
            imgproc::LINE_AA,
            false,
        )?;
    }
    Ok(img)
}

/// The text under the picture: the primitive, its parameters, the region and why.
pub fn caption(o: &Outcome) -> Vec<String> {
    let d = &o.decision;
    let what = match d.action {
        Action::WallGuidedScoop { delta, gamma } => {
            format!(
                "wall-guided scoop  delta {:.1} mm  gamma {:.1} deg",
                delta * 1e3,
                gamma.to_degrees()
            )
        }
        Action::Align { delta, gamma, push } => format!(
            "align  delta {:.1} mm  gamma {:.1} deg  push {:.1} mm",
            delta * 1e3,
            gamma.to_degrees(),
            push * 1e3
        ),
        Action::DirectScoop { depth } => format!("direct scoop  h {:.1} mm", depth * 1e3),
        Action::FixedScoop => "fixed scoop (FTS)".to_owned(),
        Action::BowlDone => "bowl done".to_owned(),
    };
    let region = d.region.map_or("", |r| r.name());
    let t = &o.times;
    vec![
        format!("{what}  {region}"),
        format!(
            "{}  (p_deep {:.2}; scoopnet {:.0} ms, targetnet {:.0} ms, depthnet {:.0} ms)",
            d.why, o.scoop.p_deep, t.scoopnet_ms, t.targetnet_ms, t.depthnet_ms
        ),
    ]
}

/// The decision drawn over `rgb`, as RGB bytes (for the operator panel).
pub fn overlay_rgb(
    rgb: &[u8],
    o: &Outcome,
    view: &CameraView,
    geometry: &BowlGeometry,
    params: &PolicyParams,
    chunk_height: f32,
) -> opencv::Result<Vec<u8>> {
    let bgr = draw_overlay(rgb, o, view, geometry, params, chunk_height)?;
    let mut out = Mat::default();
    imgproc::cvt_color_def(&bgr, &mut out, imgproc::COLOR_BGR2RGB)?;
    Ok(out.data_bytes()?.to_vec())
}

/// Draws the decision over `rgb` (chunk centroids on the plane `chunk_height` above the
/// floor) and writes it as a PNG.
pub fn write_overlay(
    path: &Path,
    rgb: &[u8],
    o: &Outcome,
    view: &CameraView,
    geometry: &BowlGeometry,
    params: &PolicyParams,
    chunk_height: f32,
) -> opencv::Result<()> {
    let img = draw_overlay(rgb, o, view, geometry, params, chunk_height)?;
    let ok = opencv::imgcodecs::imwrite(path, &img, &Vector::new())?;
    if ok {
        Ok(())
    } else {
        Err(opencv::Error::new(
            opencv::core::StsError,
            format!("cannot write {}", path.display()),
        ))
    }
}
