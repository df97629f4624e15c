//! The wrist camera: what it sees from the observation pose, its ground truth, determinism
//! and domain randomisation.

use lava_config::{FoodKind, PrimitiveClass, WorldConfig};
use lava_sim::camera::{CameraModel, Frame, InstanceClass, Randomisation, ID_BOWL, ID_CHUNK0};
use lava_sim::scene::BowlWorld;
use nalgebra::Point3;

fn world(kind: FoodKind) -> BowlWorld {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = kind;
    cfg.food.chunks = if kind.has_chunks() { 4 } else { 0 };
    cfg.food.depth = if kind.has_depth() { 0.02 } else { 0.0 };
    let mut w = BowlWorld::new(&cfg).unwrap();
    w.settle(20);
    w
}

fn look_down(w: &BowlWorld, cam: &CameraModel) -> nalgebra::Isometry3<f64> {
    let centre = w.bowl().pose * Point3::new(0.0, 0.0, 0.0);
    cam.flange_looking_down(&centre, 0.32, 0.0)
}

#[test]
fn the_bowl_is_seen_centred_from_the_observation_pose() {
    let w = world(FoodKind::Cereal);
    let cam = CameraModel::new(&w.config().camera);
    let f = Frame::capture(&w, &cam, &look_down(&w, &cam), &Randomisation::none());
    assert_eq!((f.width, f.height), (640, 480));
    assert_eq!(f.rgb.len(), 640 * 480 * 3);
    let bowl = f
        .truth
        .instances
        .iter()
        .find(|i| i.id == ID_BOWL)
        .expect("bowl visible");
    let [x, y, bw, bh] = bowl.bbox;
    let (cx, cy) = (x + bw / 2, y + bh / 2);
    assert!(
        cx.abs_diff(320) < 20 && cy.abs_diff(240) < 20,
        "bowl box {:?} not centred",
        bowl.bbox
    );
    // The outer rim (16 cm across) is 32 - 6 = 26 cm below the camera: 615 * 0.16 / 0.26 =
    // 378 px.
    assert!(bw.abs_diff(378) <= 6, "bowl width {bw} px");
    let food = f
        .truth
        .instances
        .iter()
        .find(|i| i.class == InstanceClass::Food)
        .expect("cereal visible");
    assert!(food.area > 10_000, "{food:?}");
    assert_eq!(f.truth.primitive, PrimitiveClass::Deep);
    assert!(
        f.truth.depth_h > 0.01 && f.truth.depth_h < 0.03,
        "h {}",
        f.truth.depth_h
    );
}

#[test]
fn every_chunk_has_its_own_mask_and_kind() {
    let w = world(FoodKind::Tofu);
    let cam = CameraModel::new(&w.config().camera);
    let f = Frame::capture(&w, &cam, &look_down(&w, &cam), &Randomisation::none());
    let chunks: Vec<_> = f
        .truth
        .instances
        .iter()
        .filter(|i| i.class == InstanceClass::Chunk)
        .collect();
    assert_eq!(chunks.len(), 4, "{:?}", f.truth.instances);
    for (n, c) in chunks.iter().enumerate() {
        assert_eq!(c.id, ID_CHUNK0 + n as u16);
        assert_eq!(c.kind, Some(FoodKind::Tofu));
        // A 2.5 cm chunk seen from about 30 cm: roughly 50 px across.
        assert!(c.area > 1000, "{c:?}");
        let mask = f.mask(c.id);
        assert_eq!(mask.iter().filter(|m| **m).count(), c.area);
    }
    assert_eq!(f.truth.primitive, PrimitiveClass::Wide);
}

#[test]
fn same_seed_same_image_and_randomisation_changes_it() {
    let w = world(FoodKind::Fruit);
    let cfg = &w.config().camera;
    let cam = CameraModel::new(cfg);
    let pose = look_down(&w, &cam);
    let a = Frame::capture(&w, &cam, &pose, &Randomisation::draw(cfg, 3));
    let b = Frame::capture(&w, &cam, &pose, &Randomisation::draw(cfg, 3));
    let c = Frame::capture(&w, &cam, &pose, &Randomisation::draw(cfg, 4));
    assert!(a.rgb == b.rgb, "same seed gave different images");
    assert!(a.rgb != c.rgb, "another seed gave the same image");
    // Randomised appearance, same geometry: the masks do not change.
    assert!(a.ids == c.ids);
}

#[test]
fn the_camera_rides_on_the_flange() {
    let w = world(FoodKind::Cereal);
    let cam = CameraModel::new(&w.config().camera);
    let q = [0.1, -1.6, 1.5, -1.4, -1.57, 0.2];
    let flange = lava_kinematics::forward(&q);
    let pose = cam.pose(&flange);
    let want = flange * cam.hand_eye;
    assert!((pose.translation.vector - want.translation.vector).norm() < 1e-12);
    // The camera sits 7 cm beside the flange, as configured.
    let d = (pose.translation.vector - flange.translation.vector).norm();
    assert!((d - 0.07).abs() < 1e-9, "{d}");
}
