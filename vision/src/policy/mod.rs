//! LAVA's mid-level policy as pure code: no I/O, no network, no clock. From what the networks
//! saw (instance masks, or a food depth) and where the camera was, to one primitive with its
//! parameters.
//!
//! - [`geometry`]: pixels to metres on a horizontal plane through the intrinsics and the
//!   camera pose, and back;
//! - [`circle`]: the robust circle fit that finds the bowl's rim;
//! - [`scene`]: masks -> the bowl's centre and each piece of food's centroid, extent and area
//!   in the bowl frame;
//! - [`decide`]: the subregions, the target and the primitive;
//! - [`dig`]: how much deeper than h the next direct scoop goes;
//! - [`baselines`]: the paper's LAVA-low and FTS on the same scene and low level.
//!
//! # The paper's words, and what we chose
//!
//! > "A food item is classified as R1 if it is rightmost and closest to the wall, R2 if the
//! > food item is at the center of the bowl, and R3 otherwise."
//!
//! "Rightmost" is the image's right at the observation pose, which is the bowl frame's +x
//! (`policy.scoop_heading_deg = 0`, also the heading the wall-guided demonstrations were
//! made in): the wall wall-guided scoops push against. A chunk is in
//! R2 when its centroid lies within `policy.centre_radius` of the bowl centre; in R1 when it
//! lies off the centre within `policy.r1_half_angle_deg` of the scoop heading; in R3 otherwise.
//!
//! > "For food items in subregion R1, the strategy uses the wall's structural support for a
//! > scooping action. Conversely, items in central subregion R2 require a pre-scooping
//! > alignment, tactically moving the food towards the wall to simplify the scooping motion."
//!
//! Which target comes first (the paper does not say): R1 before R2 before R3, and within R1
//! the chunk closest to the wall (largest delta) whose stroke sweeps no other chunk, so that
//! every stroke has the wall behind its target and meets nothing on the way (the paper's
//! "identifying the target instance to not collide with other instances"). A stroke is clear
//! only if its dish also lands on no chunk: the spoon touches down 15 mm short of its target
//! with 5 cm of dish behind that point, and a chunk under it is pressed onto the floor (in
//! the bowl world, it breaks). While no R1 stroke is clear, a centre chunk goes first along
//! a clear heading (the scoop heading, else every 45 degrees); in a bowl too crowded for any
//! clear stroke, R1 goes first as before, landing clear where it can; where every R1 stroke
//! would land on a chunk, the centre chunk goes first toward the scoop wall and carries what
//! it meets ahead of it (`decide::CROWDED_CENTRE`: tofu with 5 chunks). An R1 chunk is
//! scooped along its own heading from the centre (delta = its centroid distance, gamma =
//! atan2(yb - yt, xb - xt)). An R2 chunk's "pre-scooping alignment towards the wall" is the
//! wall-guided stroke itself, made along the scoop heading: the spoon lands on the centre
//! side of the chunk and pushes it to the R1 wall, where it is scooped.
//!
//! > "Align: ... the instance is pushed from its current position towards the bowl's center"
//! > with "gamma = arctan((yb - yt)/(xb - xt))" and "beta = 0".
//!
//! Where Align pushes (the paper is terse): an R3 chunk that is not at the wall is pushed
//! toward the centre until its centroid is `policy.align_goal_radius` from it (push = delta -
//! goal, at least `policy.min_push`); next time it is in R2. A chunk at the wall outside the
//! sector leaves no room to land the untilted spoon behind it, so it is scooped against its
//! own wall instead.
//!
//! Jelly (diced, filled to a depth) is one region, not instances: it is scooped by a
//! wall-guided stroke toward the scoop wall while the sector holds jelly, else toward the
//! jelly's side of the bowl, at delta 0 (the stroke starts on the far side of the centre and
//! pushes a whole radius of cubes to the wall: from 3 cm out it took half as much), and each
//! next jelly stroke of the bowl turns its heading (`decide::jelly_turn`: 0, +45, -45, +90,
//! ... degrees), so that the strokes work around the whole wall instead of pushing cubes into
//! one stretch of it 60 times (the paper does not say; LAVA-low reaches the rest of the wall
//! by having the bowl turned). Deep food (DepthNet's h) is a direct scoop at depth h (at least
//! `policy.min_scoop_depth`), sent deeper ([`dig`]: `policy.dig_step` per stall, up to
//! `policy.dig_max`) once h has fallen less than `policy.dig_min_drop` over
//! `policy.dig_window` direct scoops: the scoop's one path leaves a crater in the centre that
//! DepthNet, reading the food around it, barely sees (the paper does not say). In a bowl
//! filled to within `policy.rim_freeboard` of its rim the scoop runs the difference higher
//! (`decide::rim_raise`): a full dish's heap fell off on the carry out of the bowl and the
//! stroke's rise along the far wall pushed food over the rim (the paper does not say); within
//! `policy.slow_freeboard` of it the direct scoop is also flagged fragile and runs slower
//! (`decide::slows_near_rim`: its wave along the floor carried droplets over). The direct
//! scoop runs the floor clearance over the bowl's curved floor, where loose food gathers, and
//! the bare edge of the spoon gets under 12 mm grains. Once `policy.sparse_floor_visible` of the
//! floor shows through deep food (`decide::shows_sparse_layer`), the rest of the bowl is scooped
//! by wall-guided strokes from the centre along turning headings instead
//! (`decide::sweep_sparse_layer`, turned like the jelly strokes): the direct scoop's one path
//! pushes a lone droplet ahead of its edge and lifted about 1 % of a 2 cm bowl of water per
//! attempt, while the wall pins what a stroke pushes (the paper does not say). (Until stop 26 a
//! wall-guided stroke took over once the direct scoop was at its shallowest; with the simulated
//! spoon's old tip lip it pushed a one-layer bed ahead of it, and water fared better by direct
//! scoops alone. Stop 29's strokes end 3 mm into the flared wall.) Once ScoopNet
//! has called a bowl deep with `decide::DEEP_BOWL_P`, a frame it calls wide in which TargetNet
//! finds no food instance is still deep food (`decide::food_is_deep`; its call flickers on
//! filled bowls, and the wide branch pushed water it could not name over the rim). So does a
//! bowl once a frame in it showed a bed (`decide::holds_bed`: TargetNet names no instance
//! while food hides more than a fifth of the floor): the broth left in soup once its tofu is
//! eaten, which ScoopNet, having seen the chunks, calls wide, and which the wide primitive's
//! strokes to the wall cannot lift. A bowl in which TargetNet once named jelly never holds a
//! bed (`decide::marks_deep_bowl`, `decide::shows_jelly`): the last cubes spread thin show no
//! region yet hide a third of the floor, and direct scoops lift no cube. In a jelly bowl the
//! floor they hide is scooped along turning headings like the jelly strokes, the bowl is clear
//! only when `policy.jelly_clear_floor_visible` of the floor shows (a 1 cm cube hides about
//! 1 %), and once it looks clear LAVA makes `decide::JELLY_SWEEPS` last strokes, one along each
//! heading (`decide::jelly_sweep`): two lone cubes on the floor hide under TargetNet's bowl
//! mask (the paper does not say). Every command of LAVA's in a jelly bowl is flagged a loose
//! bite (`pipeline::Outcome::loose_bite`, `FLAG_LOOSE_BITE`): the controller carries it tipped
//! back further (`executor.loose_carry_tilt`), for cubes roll off a heaped level dish.
//! Every command of LAVA's at a chunk TargetNet names tofu is flagged fragile
//! (`pipeline::Outcome::fragile`, `FLAG_FRAGILE`): the controller runs it slower
//! (`executor.fragile_slow_down`), for a dish landing fast on a crowded tofu chunk breaks it;
//! fruit pieces are rigid and go at full speed.
//! Every command of LAVA's for deep food (the deep primitive's, and the sparse last layer's
//! strokes) and in a jelly bowl is flagged for a gentle carry (`pipeline::Outcome::gentle_carry`,
//! `FLAG_GENTLE_CARRY`): the controller lifts and carries the bite at
//! `executor.gentle_carry_acceleration`, for a shaken dish sheds grains, droplets and cubes over
//! its rim on the way to the mouth (the paper does not say; the README's "The gentle carry"
//! has the figures). Chunks are carried at the usual pace.
//!
//! Bowl clear: no chunk or jelly region of at least `policy.min_food_area_px` in the bowl and
//! at least `policy.clear_floor_visible` of its floor showing as bowl (wide: food a network
//! missed still hides the floor; once it covers one floor sample in 100 it is a region, and
//! a wall-guided stroke runs from the centre through it to the wall beyond), or h below
//! `policy.deep_clear_depth` (deep) with the floor showing as for wide food (the pipeline runs
//! TargetNet on such a frame; a low level over a hidden floor is scooped at
//! `policy.min_scoop_depth`: a last partial layer of yogurt reads a few millimetres deep).
//!
//! A plan the controller refuses (for some headings the wrist cannot follow the stroke within
//! the joint-jump limit) is not asked for again as it was: the pipeline
//! (`Pipeline::note_refused`) turns the next wall-guided scoop's or align's heading by +0.3,
//! -0.3, +0.6, -0.6, ... rad until a plan is carried out (the paper does not say what to do).
//!
//! A chunk LAVA has decided on four times in a row at one place (within 8 mm: the scoops did
//! not move it) is set aside for the bowl and the policy decides on the others
//! ([`stuck::StuckChunks`]; never down to no chunk; the paper does not say this either).
//! When every chunk left is set aside, the one decided on is tried another way each time
//! (`decide::vary_stuck`): in the centre, scooped along a heading turned by 45, -45, 90, ...
//! degrees; off the centre, aligned and scooped in turn, the scoop turned to one side of its
//! heading and then the other by as much as keeps the chunk under the dish. Never the same
//! stroke over and over.

pub mod baselines;
pub mod circle;
pub mod decide;
pub mod dig;
pub mod geometry;
pub mod scene;
pub mod stuck;

pub use baselines::{decide_fts, LavaLow, LavaLowParams, PolicyKind};
pub use decide::{
    called_deep_bowl, decide_deep, decide_wide, food_is_deep, holds_bed, jelly_sweep, jelly_turn,
    marks_deep_bowl, region_of, shows_jelly, shows_sparse_layer, slows_near_rim,
    sweep_sparse_layer, vary_stuck, Action, Decision, PolicyParams, Region, BED_FLOOR_VISIBLE,
    DEEP_BOWL_P, DEEP_DONE, DEEP_FLOOR_HIDDEN, HIDDEN_SCOOP, JELLY_SCOOP, JELLY_SWEEP,
    JELLY_SWEEPS, SPARSE_SCOOP, STUCK_ALIGNED, STUCK_TURNED,
};
pub use dig::{DeepDig, DigParams};
pub use geometry::CameraView;
pub use scene::{
    build_scene, build_scene_in, scene_from_positions, BowlEstimate, BowlGeometry, Food,
    KnownChunk, Observation, ObservedClass, Scene, SceneError, SceneParams,
};
pub use stuck::StuckChunks;
