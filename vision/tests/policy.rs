//! The mid-level policy on synthetic masks with known answers: the bowl and square chunks are
//! drawn into 320 x 320 masks by casting each mask pixel's ray onto the plane the object lies
//! on, from the observation pose of the shipped workcell; then the scene and the decision are
//! checked against the positions they were drawn at.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use glam::{Vec2, Vec3};
use lava_config::WorkcellConfig;
use lava_vision::camera_pose::camera_pose;
use lava_vision::mask::Mask;
use lava_vision::policy::decide::{gamma_of, wrap, CROWDED_CENTRE};
use lava_vision::policy::{
    build_scene, decide_deep, decide_wide, region_of, vary_stuck, Action, BowlGeometry, CameraView,
    Decision, Observation, ObservedClass, PolicyParams, Region, Scene, SceneParams, HIDDEN_SCOOP,
    STUCK_ALIGNED, STUCK_TURNED,
};
use proptest::prelude::*;
use std::f32::consts::PI;

const CHUNK: f32 = 0.025;

struct Rig {
    view: CameraView,
    geometry: BowlGeometry,
    params: PolicyParams,
    scene: SceneParams,
}

fn rig() -> Rig {
    let w = WorkcellConfig::default();
    let pose = camera_pose(&w.observation_q, &w.camera);
    let p = lava_config::vision::PolicyParams::default();
    Rig {
        view: CameraView::new(w.camera.intrinsics, &pose).unwrap(),
        geometry: BowlGeometry::from_workcell(&w),
        params: PolicyParams::from_config(&p),
        scene: SceneParams::from_config(&p),
    }
}

/// A 320 x 320 mask of the pixels whose ray meets plane `z` inside `inside` (base x, y).
fn draw(view: &CameraView, z: f32, inside: impl Fn(Vec2) -> bool) -> Mask {
    let (w, h) = (320, 320);
    let bits = (0..w * h)
        .map(|k| {
            let px = [(k % w) as f32 * 2.0 + 1.0, (k / w) as f32 * 1.5 + 0.75];
            view.pixel_to_plane(px, z).is_some_and(&inside)
        })
        .collect();
    Mask::new(w, h, bits).unwrap()
}

fn base_of(rig: &Rig, centre: Vec2, p: Vec2) -> Vec2 {
    centre + Vec2::from_angle(rig.geometry.yaw).rotate(p)
}

/// The bowl seen from above: everything inside the rim's outer edge.
fn bowl_mask(rig: &Rig, centre: Vec2) -> Mask {
    let outer = rig.geometry.rim_radius + rig.geometry.wall;
    let z = rig.geometry.plane_z + rig.geometry.depth;
    draw(&rig.view, z, |p| p.distance(centre) <= outer)
}

/// A square chunk centred at `at` (bowl frame), drawn on the chunk plane.
fn chunk_mask(rig: &Rig, centre: Vec2, at: Vec2) -> Mask {
    let c = base_of(rig, centre, at);
    let z = rig.geometry.plane_z + rig.scene.chunk_height;
    draw(&rig.view, z, |p| (p - c).abs().max_element() <= CHUNK / 2.0)
}

fn nominal(rig: &Rig) -> Vec2 {
    let b = WorkcellConfig::default().bowl.pose;
    let _ = rig;
    Vec2::new(b[0] as f32, b[1] as f32)
}

fn scene_with(rig: &Rig, centre: Vec2, chunks: &[Vec2]) -> lava_vision::policy::Scene {
    let bowl = bowl_mask(rig, centre);
    let masks: Vec<Mask> = chunks.iter().map(|c| chunk_mask(rig, centre, *c)).collect();
    let mut obs = vec![Observation {
        class: ObservedClass::Bowl,
        score: 0.99,
        mask: &bowl,
    }];
    obs.extend(masks.iter().map(|m| Observation {
        class: ObservedClass::Chunk,
        score: 0.9,
        mask: m,
    }));
    build_scene(&obs, &rig.view, &rig.geometry, &rig.scene).unwrap()
}

#[test]
fn the_bowl_and_a_chunk_are_found_where_they_were_drawn() {
    let r = rig();
    let centre = nominal(&r);
    let s = scene_with(&r, centre, &[Vec2::new(0.01, 0.03)]);
    assert!(s.bowl.centre.distance(centre) < 0.002, "{:?}", s.bowl);
    assert_eq!(s.food.len(), 1);
    assert!(
        s.food[0].centroid.distance(Vec2::new(0.01, 0.03)) < 0.002,
        "{:?}",
        s.food[0]
    );
}

#[test]
fn an_r1_chunk_gets_a_wall_guided_scoop_along_its_heading() {
    let r = rig();
    let at = Vec2::new(0.04, 0.0);
    let s = scene_with(&r, nominal(&r), &[at]);
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.region, Some(Region::R1));
    let Action::WallGuidedScoop { delta, gamma } = d.action else {
        panic!("{d:?}")
    };
    assert!((delta - 0.04).abs() < 0.002, "{delta}");
    // gamma = atan2(yb - yt, xb - xt) = atan2(0, -0.04) = pi.
    assert!((gamma.abs() - PI).abs() < 0.05, "{gamma}");
}

#[test]
fn an_r2_chunk_is_pushed_along_the_scoop_heading() {
    let r = rig();
    let s = scene_with(&r, nominal(&r), &[Vec2::new(0.0, 0.005)]);
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.region, Some(Region::R2));
    let Action::WallGuidedScoop { delta, gamma } = d.action else {
        panic!("{d:?}")
    };
    // Heading gamma + pi is the scoop heading (+y); the target's distance along it is ~0.
    assert!(
        (wrap(gamma + PI) - r.params.scoop_heading).abs() < 1e-4,
        "{gamma}"
    );
    assert!(delta < 0.003, "{delta}");
}

#[test]
fn an_r3_chunk_off_the_wall_is_aligned_toward_the_centre() {
    let r = rig();
    let at = Vec2::new(-0.025, 0.0);
    let s = scene_with(&r, nominal(&r), &[at]);
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.region, Some(Region::R3));
    let Action::Align { delta, gamma, push } = d.action else {
        panic!("{d:?}")
    };
    assert!((delta - 0.025).abs() < 0.002, "{delta}");
    // gamma = atan2(yb - yt, xb - xt) = atan2(0, 0.025) = 0.
    assert!(gamma.abs() < 0.05, "{gamma}");
    assert!(
        (push - (0.025 - r.params.align_goal_radius)).abs() < 0.002,
        "{push}"
    );
}

#[test]
fn an_r3_chunk_at_the_wall_is_scooped_against_its_own_wall() {
    let r = rig();
    let s = scene_with(&r, nominal(&r), &[Vec2::new(-0.042, 0.0)]);
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.region, Some(Region::R3));
    let Action::WallGuidedScoop { gamma, .. } = d.action else {
        panic!("{d:?}")
    };
    assert!(wrap(gamma).abs() < 0.05, "{gamma}");
}

#[test]
fn r1_comes_first_then_the_one_closest_to_the_wall() {
    let r = rig();
    // No chunk in the centre: one there, with every stroke at it meeting another chunk, would
    // go first (`in_a_plus_of_five_chunks_the_centre_one_goes_first_toward_the_scoop_wall`).
    let chunks = [
        Vec2::new(-0.02, 0.04),
        Vec2::new(-0.045, -0.01),
        Vec2::new(0.022, -0.036),
        Vec2::new(0.045, 0.012),
    ];
    let s = scene_with(&r, nominal(&r), &chunks);
    assert_eq!(s.food.len(), 4);
    let d = decide_wide(&s, &r.geometry, &r.params);
    let t = d.target.unwrap();
    assert_eq!(d.region, Some(Region::R1));
    assert!(t.centroid.distance(chunks[3]) < 0.003, "{t:?}");
}

#[test]
fn an_empty_bowl_is_done_and_deep_food_follows_depthnet() {
    let r = rig();
    let s = scene_with(&r, nominal(&r), &[]);
    assert_eq!(
        decide_wide(&s, &r.geometry, &r.params).action,
        Action::BowlDone
    );
    let d = decide_deep(0.04, None, 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(d.action, Action::DirectScoop { depth: 0.04 });
    let d = decide_deep(0.013, None, 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(d.action, Action::DirectScoop { depth: 0.013 });
    let d = decide_deep(0.009, None, 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(
        d.action,
        Action::DirectScoop {
            depth: r.params.min_scoop_depth
        }
    );
    assert_eq!(
        decide_deep(0.002, None, 0.0, &r.geometry, &r.params)
            .unwrap()
            .action,
        Action::BowlDone
    );
    assert!(decide_deep(f32::NAN, None, 0.0, &r.geometry, &r.params).is_none());
}

#[test]
fn a_low_deep_level_over_a_hidden_floor_is_scooped_at_the_shallowest_depth_not_done() {
    let r = rig();
    let clear = r.params.clear_floor_visible;
    let low = r.params.deep_clear_depth * 0.5;
    let d = decide_deep(low, Some(clear - 0.2), 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(
        d.action,
        Action::DirectScoop {
            depth: r.params.min_scoop_depth
        }
    );
    let d = decide_deep(low, Some(clear + 0.05), 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(d.action, Action::BowlDone);
    // A level worth a scoop is scooped whatever the floor shows.
    let d = decide_deep(0.03, Some(1.0), 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(d.action, Action::DirectScoop { depth: 0.03 });
}

#[test]
fn a_bowl_filled_near_its_rim_is_scooped_higher_by_what_its_freeboard_lacks() {
    let r = rig();
    let rim = r.geometry.depth;
    let freeboard = r.params.rim_freeboard;
    assert!(freeboard > 0.004, "the shipped freeboard is {freeboard}");
    let depth = |h: f32| match decide_deep(h, None, 0.0, &r.geometry, &r.params)
        .unwrap()
        .action
    {
        Action::DirectScoop { depth } => depth,
        other => panic!("a {h} m level gave {other:?}"),
    };
    // At the freeboard or below it: the food's depth.
    let h = rim - freeboard;
    assert!((depth(h) - h).abs() < 1e-6, "{} at {h}", depth(h));
    // 4 mm closer to the rim: 4 mm higher.
    let h = rim - freeboard + 0.004;
    assert!((depth(h) - (h + 0.004)).abs() < 1e-6, "{} at {h}", depth(h));
    // Never above the rim.
    assert!(depth(rim) <= rim);
}

#[test]
fn only_a_direct_scoop_in_a_bowl_filled_near_its_rim_runs_slower() {
    use lava_vision::policy::slows_near_rim;
    let r = rig();
    let rim = r.geometry.depth;
    let near = r.params.slow_freeboard;
    assert!(near > 0.005, "the shipped slow freeboard is {near}");
    let slows = |h: f32| {
        let d = decide_deep(h, None, 0.0, &r.geometry, &r.params).unwrap();
        slows_near_rim(&d, h, &r.geometry, &r.params)
    };
    assert!(slows(rim - near + 0.002));
    assert!(!slows(rim - near - 0.002));
    // A bowl done, or a non-finite level, never slows.
    let done = decide_deep(0.0, Some(1.0), 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(done.action, Action::BowlDone);
    assert!(!slows_near_rim(&done, rim, &r.geometry, &r.params));
    let scoop = decide_deep(rim, None, 0.0, &r.geometry, &r.params).unwrap();
    assert!(!slows_near_rim(&scoop, f32::NAN, &r.geometry, &r.params));
}

#[test]
fn a_dig_sends_the_direct_scoop_deeper_than_h_but_never_under_the_shallowest_depth() {
    let r = rig();
    let depth_of = |h: f32, dig: f32| match decide_deep(h, None, dig, &r.geometry, &r.params)
        .unwrap()
        .action
    {
        Action::DirectScoop { depth } => depth,
        other => panic!("{other:?}"),
    };
    assert!((depth_of(0.043, 0.01) - 0.033).abs() < 1e-6);
    assert_eq!(depth_of(0.02, 0.03), r.params.min_scoop_depth);
    // A dig that is not a number, or negative, is no dig.
    assert_eq!(depth_of(0.043, f32::NAN), 0.043);
    assert_eq!(depth_of(0.043, -0.01), 0.043);
    // A level under the clear depth over a bare floor is done, whatever the dig.
    let done = decide_deep(0.002, Some(1.0), 0.02, &r.geometry, &r.params).unwrap();
    assert_eq!(done.action, Action::BowlDone);
}

#[test]
fn pixel_to_bowl_plane_to_pixel_through_the_renderers_projection_is_within_2_mm() {
    use lava_sim::camera::CameraModel;
    use nalgebra::{Isometry3, Point3};
    let r = rig();
    let wc = WorkcellConfig::default();
    let world = lava_config::WorldConfig::default();
    let model = CameraModel::new(&world.camera);
    let flange: Isometry3<f64> = lava_kinematics::forward(&wc.observation_q);
    let cam = model.pose(&flange);
    let z = r.geometry.plane_z;
    let centre = nominal(&r);
    let mut worst = 0.0f32;
    for i in -5..=5 {
        for j in -5..=5 {
            let p = centre + Vec2::new(i as f32, j as f32) * 0.01;
            let pc = cam.inverse() * Point3::new(p.x as f64, p.y as f64, z as f64);
            let px = model.project(&pc).unwrap();
            let back = r
                .view
                .pixel_to_plane([px[0] as f32, px[1] as f32], z)
                .unwrap();
            worst = worst.max(back.distance(p));
            let again = r.view.project(Vec3::new(back.x, back.y, z)).unwrap();
            assert!(
                (again[0] - px[0] as f32).abs() < 0.05 && (again[1] - px[1] as f32).abs() < 0.05
            );
        }
    }
    assert!(worst < 0.002, "worst round trip {worst} m");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Any bowl in its region and any chunk on its floor: the bowl is found within 3 mm, the
    /// chunk within 3 mm, the region is the one its true position has (away from the
    /// boundaries), and the parameters are finite and inside the planner's domain.
    #[test]
    fn decisions_follow_the_true_positions(
        dx in -0.03f32..0.03, dy in -0.03f32..0.03,
        r_frac in 0.0f32..1.0, angle in -PI..PI,
    ) {
        let r = rig();
        let centre = nominal(&r) + Vec2::new(dx, dy);
        let usable = r.geometry.floor_radius - CHUNK / 2.0;
        let at = Vec2::from_angle(angle) * (r_frac * usable);
        let s = scene_with(&r, centre, &[at]);
        prop_assert!(s.bowl.centre.distance(centre) < 0.003, "bowl {:?} vs {centre}", s.bowl);
        prop_assert_eq!(s.food.len(), 1);
        let f = s.food[0];
        prop_assert!(f.centroid.distance(at) < 0.003, "{:?} vs {at}", f);
        let d = decide_wide(&s, &r.geometry, &r.params);
        let truth = Region::R2;
        let _ = truth;
        let heading_off = wrap(at.to_angle() - r.params.scoop_heading).abs();
        let near_boundary = (at.length() - r.params.centre_radius).abs() < 0.004
            || (heading_off - r.params.r1_half_angle).abs() < 0.1;
        if !near_boundary {
            let want = if at.length() <= r.params.centre_radius {
                Region::R2
            } else if heading_off <= r.params.r1_half_angle {
                Region::R1
            } else {
                Region::R3
            };
            prop_assert_eq!(region_of(&f, &r.params), want);
            prop_assert_eq!(d.region, Some(want));
        }
        match d.action {
            Action::WallGuidedScoop { delta, gamma } => {
                prop_assert!(delta.is_finite() && (0.0..=r.geometry.floor_radius).contains(&delta));
                prop_assert!(gamma.is_finite() && gamma.abs() <= PI + 1e-4);
            }
            Action::Align { delta, gamma, push } => {
                prop_assert!((gamma - wrap(gamma_of(f.centroid))).abs() < 1e-4);
                prop_assert!(delta + r.params.align_behind <= r.geometry.floor_radius);
                prop_assert!(push > 0.0 && push <= delta + 2.0 * r.params.align_behind);
            }
            other => prop_assert!(false, "{other:?}"),
        }
    }
}

/// The scene of a bowl whose mask has a hole of `radius` at `at` (bowl frame), where food no
/// network found covers the floor.
fn scene_with_hidden(r: &Rig, centre: Vec2, at: Vec2, radius: f32) -> Scene {
    let outer = r.geometry.rim_radius + r.geometry.wall;
    let rim_z = r.geometry.plane_z + r.geometry.depth;
    let floor_z = r.geometry.plane_z;
    let hidden_at = base_of(r, centre, at);
    let bowl = {
        let (w, h) = (320, 320);
        let bits = (0..w * h)
            .map(|k| {
                let px = [(k % w) as f32 * 2.0 + 1.0, (k / w) as f32 * 1.5 + 0.75];
                let on_rim = r
                    .view
                    .pixel_to_plane(px, rim_z)
                    .is_some_and(|p| p.distance(centre) <= outer);
                let on_food = r
                    .view
                    .pixel_to_plane(px, floor_z)
                    .is_some_and(|p| p.distance(hidden_at) <= radius);
                on_rim && !on_food
            })
            .collect();
        Mask::new(w, h, bits).unwrap()
    };
    let obs = [Observation {
        class: ObservedClass::Bowl,
        score: 0.99,
        mask: &bowl,
    }];
    build_scene(&obs, &r.view, &r.geometry, &r.scene).unwrap()
}

/// A wall-guided scoop's heading from the centre (gamma + pi) and its delta.
fn stroke(action: Action) -> (Vec2, f32) {
    match action {
        Action::WallGuidedScoop { delta, gamma } => (Vec2::from_angle(gamma + PI), delta),
        other => panic!("not a wall-guided scoop: {other:?}"),
    }
}

#[test]
fn food_that_no_network_found_still_hides_the_floor_and_is_scooped_through() {
    let r = rig();
    let centre = nominal(&r);
    let at = Vec2::new(0.0, 0.02);
    let s = scene_with_hidden(&r, centre, at, 0.025);
    assert!(s.food.is_empty());
    let visible = s.floor_visible.unwrap();
    assert!(visible < 0.85, "floor visible {visible}");
    let hidden = s.hidden.unwrap();
    assert!(hidden.centroid.distance(at) < 0.006, "{hidden:?}");
    // The stroke runs from the centre through the hidden food to the wall beyond it.
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.why, HIDDEN_SCOOP);
    let (heading, delta) = stroke(d.action);
    assert!(heading.dot(at.normalize()) > 0.98, "{d:?}");
    assert!((delta - at.length()).abs() < 0.006, "{d:?}");
    // The same bowl with its floor showing is clear.
    let empty = scene_with(&r, centre, &[]);
    assert!(
        empty.floor_visible.unwrap() > 0.95,
        "{:?}",
        empty.floor_visible
    );
    assert_eq!(
        decide_wide(&empty, &r.geometry, &r.params).action,
        Action::BowlDone
    );
}

#[test]
fn a_small_patch_of_food_no_network_found_is_scooped_not_called_done() {
    // 14 mm of radius: about 7 % of the floor, the last few grains of a cereal bowl (5 % of
    // the food left is the world's "cleared"); a bowl with it is not clear.
    let r = rig();
    let at = Vec2::new(0.025, -0.01);
    let s = scene_with_hidden(&r, nominal(&r), at, 0.014);
    let visible = s.floor_visible.unwrap();
    assert!(
        visible < r.params.clear_floor_visible,
        "floor visible {visible}"
    );
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.why, HIDDEN_SCOOP, "{d:?}");
    let (heading, _) = stroke(d.action);
    assert!(heading.dot(at.normalize()) > 0.95, "{d:?}");
}

#[test]
fn a_stuck_chunk_in_the_centre_is_scooped_along_a_turned_heading_each_time() {
    let r = rig();
    let s = scene_with(&r, nominal(&r), &[Vec2::new(0.01, 0.005)]);
    let asked = decide_wide(&s, &r.geometry, &r.params);
    let (plain, _) = stroke(asked.action);
    let headings: Vec<Vec2> = (0..3)
        .map(|turn| {
            let d = vary_stuck(asked, turn, &r.geometry, &r.params);
            assert_eq!(d.why, STUCK_TURNED);
            assert_eq!(d.target, asked.target, "the same chunk");
            stroke(d.action).0
        })
        .collect();
    // 45 degrees off the stroke asked for, one way then the other, then 90.
    let off = |h: Vec2| plain.angle_to(h);
    assert!((off(headings[0]) - PI / 4.0).abs() < 1e-3, "{headings:?}");
    assert!((off(headings[1]) + PI / 4.0).abs() < 1e-3, "{headings:?}");
    assert!((off(headings[2]) - PI / 2.0).abs() < 1e-3, "{headings:?}");
    // No target: as it was.
    let done = Decision {
        target: None,
        ..asked
    };
    assert_eq!(vary_stuck(done, 0, &r.geometry, &r.params), done);
}

#[test]
fn a_stuck_chunk_off_the_centre_is_aligned_and_scooped_in_turn_and_stays_under_the_dish() {
    let r = rig();
    let centre = nominal(&r);
    // R1, with room to land behind it: aligned on even tries, scooped to one side on odd ones.
    let at = Vec2::new(0.025, 0.0);
    let asked = decide_wide(&scene_with(&r, centre, &[at]), &r.geometry, &r.params);
    assert!(
        matches!(asked.action, Action::WallGuidedScoop { .. }),
        "{asked:?}"
    );
    let first = vary_stuck(asked, 0, &r.geometry, &r.params);
    assert_eq!(first.why, STUCK_ALIGNED, "{first:?}");
    let second = vary_stuck(asked, 1, &r.geometry, &r.params);
    assert_eq!(second.why, STUCK_TURNED, "{second:?}");
    // Every turned stroke's line passes the chunk within half a stroke width.
    let t = asked.target.unwrap();
    let sides: Vec<f32> = (1..8)
        .filter_map(|turn| {
            let d = vary_stuck(asked, turn, &r.geometry, &r.params);
            let (heading, delta) = match d.action {
                Action::WallGuidedScoop { .. } => stroke(d.action),
                _ => return None,
            };
            let miss = heading.perp_dot(t.centroid);
            assert!(miss.abs() <= 0.5 * r.params.stroke_width + 1e-4, "{d:?}");
            assert!((0.0..=r.geometry.floor_radius).contains(&delta), "{d:?}");
            Some(miss)
        })
        .collect();
    assert!(sides.iter().any(|m| *m > 0.005) && sides.iter().any(|m| *m < -0.005));
    // R3, aligned when it stuck: scooped along its own heading, turned to a side.
    let at = Vec2::new(-0.025, 0.0);
    let asked = decide_wide(&scene_with(&r, centre, &[at]), &r.geometry, &r.params);
    assert!(matches!(asked.action, Action::Align { .. }), "{asked:?}");
    let d = vary_stuck(asked, 0, &r.geometry, &r.params);
    assert_eq!(d.why, STUCK_TURNED, "{d:?}");
    let (heading, _) = stroke(d.action);
    let t = asked.target.unwrap().centroid;
    assert!(heading.dot(t) > 0.0, "toward the chunk's side: {d:?}");
    assert!(
        heading.perp_dot(t).abs() <= 0.5 * r.params.stroke_width + 1e-4,
        "{d:?}"
    );
}

#[test]
fn jelly_scoops_turn_around_the_whole_wall_nearest_the_scoop_heading_first() {
    use lava_vision::policy::{decide::wrap, jelly_turn};
    let turns: Vec<f32> = (0..8).map(jelly_turn).collect();
    assert_eq!(turns[0], 0.0, "the first stroke is the plain one");
    // Eight distinct headings, 45 degrees apart, the smaller turns first.
    let mut sorted: Vec<f32> = turns.iter().map(|t| wrap(*t)).collect();
    sorted.sort_by(f32::total_cmp);
    for pair in sorted.windows(2) {
        assert!(
            (pair[1] - pair[0] - std::f32::consts::FRAC_PI_4).abs() < 1e-4,
            "{sorted:?}"
        );
    }
    for pair in turns.windows(2) {
        assert!(pair[0].abs() <= pair[1].abs() + 1e-6, "{turns:?}");
    }
    assert_eq!(jelly_turn(8), turns[0], "then again");
}

#[test]
fn an_r1_stroke_whose_dish_would_land_on_a_centre_chunk_waits_for_it() {
    let r = rig();
    // The R1 stroke at (0.04, 0) touches down 15 mm short of it with its dish over the centre
    // chunk; the centre chunk's stroke toward the scoop wall runs into the R1 chunk, and at
    // +-45 degrees its dish still sweeps it: it goes to the wall at +90 degrees.
    let chunks = [Vec2::new(0.04, 0.0), Vec2::new(0.0, 0.0)];
    let s = scene_with(&r, nominal(&r), &chunks);
    assert_eq!(s.food.len(), 2);
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.region, Some(Region::R2), "{d:?}");
    assert!(
        d.target.unwrap().centroid.distance(chunks[1]) < 0.003,
        "{d:?}"
    );
    let (heading, _) = stroke(d.action);
    let off = wrap(heading.to_angle() - r.params.scoop_heading).abs();
    assert!((off - PI / 2.0).abs() < 1e-3, "{d:?}");
    // Alone, the R1 chunk is scooped along its own heading as before.
    let alone = scene_with(&r, nominal(&r), &chunks[..1]);
    let d = decide_wide(&alone, &r.geometry, &r.params);
    assert_eq!(d.region, Some(Region::R1), "{d:?}");
}

#[test]
fn in_a_plus_of_five_chunks_the_centre_one_goes_first_toward_the_scoop_wall() {
    let r = rig();
    // Tofu with 5 chunks: the centre and four at the wall. Every stroke at an outer chunk
    // lands its dish on the centre chunk, and the centre chunk's strokes all meet one.
    let a = 0.039;
    let chunks = [
        Vec2::new(0.0, 0.0),
        Vec2::new(a, 0.0),
        Vec2::new(0.0, a),
        Vec2::new(-a, 0.0),
        Vec2::new(0.0, -a),
    ];
    let s = scene_with(&r, nominal(&r), &chunks);
    assert_eq!(s.food.len(), 5);
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.why, CROWDED_CENTRE, "{d:?}");
    assert_eq!(d.region, Some(Region::R2), "{d:?}");
    assert!(d.target.unwrap().centroid.length() < 0.003, "{d:?}");
    let (heading, _) = stroke(d.action);
    assert!(
        wrap(heading.to_angle() - r.params.scoop_heading).abs() < 1e-3,
        "{d:?}"
    );
    // Without the centre chunk, the R1 chunk is scooped against its wall.
    let s = scene_with(&r, nominal(&r), &chunks[1..]);
    let d = decide_wide(&s, &r.geometry, &r.params);
    assert_eq!(d.region, Some(Region::R1), "{d:?}");
}

#[test]
fn a_bowl_called_deep_stays_deep_while_no_food_instance_shows() {
    use lava_vision::policy::{called_deep_bowl, food_is_deep, DEEP_BOWL_P};
    // Only a confident deep call marks the bowl.
    assert!(called_deep_bowl(DEEP_BOWL_P, true));
    assert!(!called_deep_bowl(DEEP_BOWL_P - 0.05, true));
    assert!(!called_deep_bowl(0.95, false));
    // ScoopNet's own deep call is always deep.
    assert!(food_is_deep(true, false, None));
    // A wide call in a bowl called deep, with nothing TargetNet names: deep food.
    assert!(food_is_deep(false, true, Some(0)));
    // ... but chunks in view (tofu in soup) are scooped by the wide primitive,
    assert!(!food_is_deep(false, true, Some(2)));
    // and a bowl never called deep stays as ScoopNet says.
    assert!(!food_is_deep(false, false, Some(0)));
    assert!(!food_is_deep(false, true, None));
}

#[test]
fn food_no_network_names_that_hides_the_floor_is_a_bed() {
    use lava_vision::policy::{holds_bed, BED_FLOOR_VISIBLE};
    // The broth left in soup once its chunks are eaten.
    assert!(holds_bed(Some(0), Some(0.003)));
    assert!(holds_bed(Some(0), Some(BED_FLOOR_VISIBLE - 0.05)));
    // Chunks TargetNet missed hide little of the floor; chunks it sees are no bed.
    assert!(!holds_bed(Some(0), Some(BED_FLOOR_VISIBLE + 0.05)));
    assert!(!holds_bed(Some(1), Some(0.0)));
    // Not looked at: no bed.
    assert!(!holds_bed(None, Some(0.0)));
    assert!(!holds_bed(Some(0), None));
}

#[test]
fn a_bowl_that_showed_jelly_never_turns_into_a_bed() {
    use lava_vision::policy::{marks_deep_bowl, BED_FLOOR_VISIBLE};
    let spread = Some(BED_FLOOR_VISIBLE - 0.1);
    // No instance found and the floor hidden: a bed (broth), unless the bowl showed jelly
    // (its last cubes spread thin).
    assert!(marks_deep_bowl(0.0, false, Some(0), spread, false));
    assert!(!marks_deep_bowl(0.0, false, Some(0), spread, true));
    // A confident deep call marks the bowl either way.
    assert!(marks_deep_bowl(0.95, true, Some(0), spread, true));
    assert!(!marks_deep_bowl(0.5, false, Some(0), Some(1.0), false));
}

#[test]
fn a_jelly_region_shows_jelly_and_chunks_do_not() {
    use lava_vision::policy::shows_jelly;
    let r = rig();
    let centre = nominal(&r);
    let chunks = scene_with(&r, centre, &[Vec2::new(0.02, 0.0)]);
    assert!(!shows_jelly(&chunks));
    let bowl = bowl_mask(&r, centre);
    let jelly = chunk_mask(&r, centre, Vec2::new(0.0, 0.02));
    let obs = [
        Observation {
            class: ObservedClass::Bowl,
            score: 0.99,
            mask: &bowl,
        },
        Observation {
            class: ObservedClass::Jelly,
            score: 0.9,
            mask: &jelly,
        },
    ];
    let s = build_scene(&obs, &r.view, &r.geometry, &r.scene).unwrap();
    assert!(shows_jelly(&s), "{:?}", s.food);
}

#[test]
fn a_jelly_bowl_that_looks_clear_gets_a_last_stroke_along_each_heading() {
    use lava_vision::policy::{jelly_sweep, JELLY_SWEEP, JELLY_SWEEPS};
    let r = rig();
    let done = Decision {
        action: Action::BowlDone,
        target: None,
        region: None,
        why: "no food instance in the bowl",
        turn_bowl: None,
    };
    for k in 0..JELLY_SWEEPS {
        let d = jelly_sweep(done, k, &r.geometry, &r.params);
        assert_eq!(d.why, JELLY_SWEEP, "sweep {k}");
        let (heading, delta) = stroke(d.action);
        // From the centre toward the scoop wall (the pipeline turns it).
        assert!(delta < 0.01, "{d:?}");
        assert!(
            heading.dot(Vec2::from_angle(r.params.scoop_heading)) > 0.999,
            "{d:?}"
        );
    }
    assert_eq!(
        jelly_sweep(done, JELLY_SWEEPS, &r.geometry, &r.params),
        done
    );
    // A decision that scoops is left as it is.
    let scoop = Decision {
        action: Action::WallGuidedScoop {
            delta: 0.02,
            gamma: 1.0,
        },
        ..done
    };
    assert_eq!(jelly_sweep(scoop, 0, &r.geometry, &r.params), scoop);
}

#[test]
fn the_last_cube_of_jelly_hides_the_floor_of_a_jelly_bowl_only() {
    // A 7 mm patch (one or two 1 cm cubes, under 2 % of the floor): food in a jelly bowl,
    // where the floor must show `jelly_clear_floor_visible`; clear in any other.
    let r = rig();
    let at = Vec2::new(-0.02, 0.025);
    let s = scene_with_hidden(&r, nominal(&r), at, 0.007);
    let visible = s.floor_visible.unwrap();
    assert!(
        visible > r.params.clear_floor_visible && visible < r.params.jelly_clear_floor_visible,
        "floor visible {visible}"
    );
    assert_eq!(
        decide_wide(&s, &r.geometry, &r.params).action,
        Action::BowlDone
    );
    let jelly = PolicyParams {
        clear_floor_visible: r.params.jelly_clear_floor_visible,
        ..r.params
    };
    let d = decide_wide(&s, &r.geometry, &jelly);
    assert_eq!(d.why, HIDDEN_SCOOP, "{d:?}");
    let (heading, _) = stroke(d.action);
    assert!(heading.dot(at.normalize()) > 0.95, "{d:?}");
}

#[test]
fn deep_food_thinned_to_a_sparse_layer_is_swept_to_the_wall_not_direct_scooped() {
    use lava_vision::policy::{shows_sparse_layer, sweep_sparse_layer, SPARSE_SCOOP};
    let r = rig();
    let sparse = r.params.sparse_floor_visible;
    assert!(!shows_sparse_layer(None, &r.params));
    assert!(!shows_sparse_layer(Some(sparse - 0.05), &r.params));
    assert!(shows_sparse_layer(Some(sparse), &r.params));
    let scoop = decide_deep(0.013, Some(sparse + 0.1), 0.0, &r.geometry, &r.params).unwrap();
    assert!(
        matches!(scoop.action, Action::DirectScoop { .. }),
        "{scoop:?}"
    );
    let d = sweep_sparse_layer(scoop, &r.geometry, &r.params);
    assert_eq!(d.why, SPARSE_SCOOP);
    let (heading, delta) = stroke(d.action);
    // From the centre toward the scoop wall (the pipeline turns it).
    assert!(delta < 0.01, "{d:?}");
    assert!(
        heading.dot(Vec2::from_angle(r.params.scoop_heading)) > 0.999,
        "{d:?}"
    );
    // The bowl done stays done.
    let done = decide_deep(0.002, Some(1.0), 0.0, &r.geometry, &r.params).unwrap();
    assert_eq!(done.action, Action::BowlDone);
    assert_eq!(sweep_sparse_layer(done, &r.geometry, &r.params), done);
}
