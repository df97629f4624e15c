//! Pixels and metres: the pinhole camera at its pose, rays through pixels, their meeting with
//! a horizontal plane of the base frame, and the projection back.
//!
//! Owns [`CameraView`]. Invariants: camera frame x right, y down, z forward (RealSense and
//! OpenCV); `base_t_camera` is a rigid transform; a pixel whose ray does not meet the plane in
//! front of the camera has no point ([`CameraView::pixel_to_plane`] returns `None`). All
//! arithmetic is `f32` (millimetres at arm's length lose nothing at f32's 7 digits).

use glam::{Affine3A, Mat3A, Vec2, Vec3, Vec3A};

/// A pinhole camera at a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraView {
    /// fx, fy, cx, cy, px.
    pub k: [f32; 4],
    /// `base_T_camera`.
    pub base_t_camera: Affine3A,
    camera_t_base: Affine3A,
}

impl CameraView {
    /// From intrinsics and a row-major 4x4 `base_T_camera` (as [`lava_msg::CameraFrame`]
    /// carries them); `None` when a value is not finite or the rotation is not one.
    pub fn new(intrinsics: [f64; 4], pose_row_major: &[f64; 16]) -> Option<CameraView> {
        if intrinsics
            .iter()
            .chain(pose_row_major)
            .any(|v| !v.is_finite())
        {
            return None;
        }
        let m = |r: usize, c: usize| pose_row_major[4 * r + c] as f32;
        let rot = Mat3A::from_cols(
            Vec3A::new(m(0, 0), m(1, 0), m(2, 0)),
            Vec3A::new(m(0, 1), m(1, 1), m(2, 1)),
            Vec3A::new(m(0, 2), m(1, 2), m(2, 2)),
        );
        let orthonormal = (rot.transpose() * rot - Mat3A::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|v| v.abs() < 1e-3)
            && (rot.determinant() - 1.0).abs() < 1e-3;
        if !orthonormal || intrinsics[0] <= 0.0 || intrinsics[1] <= 0.0 {
            return None;
        }
        let base_t_camera =
            Affine3A::from_mat3_translation(rot.into(), Vec3::new(m(0, 3), m(1, 3), m(2, 3)));
        Some(CameraView {
            k: intrinsics.map(|v| v as f32),
            base_t_camera,
            camera_t_base: base_t_camera.inverse(),
        })
    }

    /// The camera centre in the base frame.
    pub fn origin(&self) -> Vec3 {
        self.base_t_camera.translation.into()
    }

    /// The (unnormalised) base-frame direction of the ray through pixel `(u, v)`.
    pub fn ray(&self, px: [f32; 2]) -> Vec3 {
        let [fx, fy, cx, cy] = self.k;
        let d = Vec3::new((px[0] - cx) / fx, (px[1] - cy) / fy, 1.0);
        self.base_t_camera.transform_vector3(d)
    }

    /// Where the ray through pixel `px` meets the horizontal plane `z = height` (base frame),
    /// as base-frame (x, y); `None` if it meets it behind the camera or not at all.
    pub fn pixel_to_plane(&self, px: [f32; 2], height: f32) -> Option<Vec2> {
        let o = self.origin();
        let d = self.ray(px);
        if d.z.abs() < 1e-6 {
            return None;
        }
        let s = (height - o.z) / d.z;
        (s > 0.0).then(|| {
            let p = o + d * s;
            Vec2::new(p.x, p.y)
        })
    }

    /// The pixel a base-frame point projects to; `None` behind the camera.
    pub fn project(&self, p: Vec3) -> Option<[f32; 2]> {
        let c = self.camera_t_base.transform_point3(p);
        let [fx, fy, cx, cy] = self.k;
        (c.z > 1e-6).then(|| [fx * c.x / c.z + cx, fy * c.y / c.z + cy])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn looking_down() -> CameraView {
        // Camera 0.4 m above the origin, looking straight down: x right = base +x, y down =
        // base -y, z forward = base -z.
        let pose = [
            1.0, 0.0, 0.0, 0.0, //
            0.0, -1.0, 0.0, 0.0, //
            0.0, 0.0, -1.0, 0.4, //
            0.0, 0.0, 0.0, 1.0,
        ];
        CameraView::new([600.0, 600.0, 320.0, 240.0], &pose).unwrap()
    }

    #[test]
    fn the_principal_point_looks_straight_down() {
        let v = looking_down();
        let p = v.pixel_to_plane([320.0, 240.0], 0.0).unwrap();
        assert!(p.length() < 1e-6, "{p}");
        let q = v.pixel_to_plane([380.0, 240.0], 0.0).unwrap();
        assert!((q.x - 0.04).abs() < 1e-5 && q.y.abs() < 1e-6, "{q}");
    }

    #[test]
    fn a_plane_point_projects_back_to_its_pixel() {
        let v = looking_down();
        let px = [101.0, 417.5];
        let p = v.pixel_to_plane(px, 0.05).unwrap();
        let back = v.project(Vec3::new(p.x, p.y, 0.05)).unwrap();
        assert!((back[0] - px[0]).abs() < 1e-3 && (back[1] - px[1]).abs() < 1e-3);
    }

    #[test]
    fn a_plane_above_the_camera_has_no_point_and_bad_poses_are_refused() {
        let v = looking_down();
        assert!(v.pixel_to_plane([320.0, 240.0], 1.0).is_none());
        let mut pose = [0.0; 16];
        pose[15] = 1.0;
        assert!(CameraView::new([600.0, 600.0, 320.0, 240.0], &pose).is_none());
        let mut nan = [0.0; 16];
        nan[0] = f64::NAN;
        assert!(CameraView::new([600.0, 600.0, 320.0, 240.0], &nan).is_none());
    }
}
