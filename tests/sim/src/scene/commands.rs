//! The simulator-only dashboard commands on the bowl world (sans-IO: one line in, one reply
//! line out). They stand in for what people do at the table and for an observer's notebook,
//! and travel on the dashboard (never to `lava-vision`):
//! * `sim tally`: the measurements and the outcome as one JSON line ([`TallyReply`]);
//! * `sim load NAME [SEED]`: a new bowl of set-up `NAME` ([`crate::meal`]); the spoon stays
//!   where the arm holds it;
//! * `sim rotate bowl DEG`: a person turns the bowl (counted as an intervention).
//!
//! Invariant: a command that does not parse changes nothing and says what was wrong.

use crate::meal;
use crate::scene::{BowlWorld, Outcome, Tally};
use lava_config::WorldConfig;
use serde::Serialize;

/// The reply of `sim tally`.
#[derive(Debug, Serialize)]
pub struct TallyReply<'a> {
    /// The set-up loaded (`custom` for a world file's food).
    pub setup: &'a str,
    /// The world's seed.
    pub seed: u64,
    /// The outcome now.
    pub outcome: Outcome,
    /// The spoon tip in the bowl frame now, m (for plots of the spoon's path).
    pub tip: [f64; 3],
    /// The measurements.
    #[serde(flatten)]
    pub tally: &'a Tally,
}

/// Whether `cmd` is one of this module's commands.
pub fn is_scene_command(cmd: &str) -> bool {
    let words: Vec<&str> = cmd.split_whitespace().take(3).collect();
    matches!(
        words.as_slice(),
        ["sim", "tally"] | ["sim", "load", ..] | ["sim", "rotate", "bowl", ..]
    )
}

/// Answers `cmd` if it is a bowl-world command; `None` if it is not one.
pub fn answer(
    cmd: &str,
    world: &mut BowlWorld,
    base: &WorldConfig,
    setup: &mut String,
    q: &[f64; 6],
) -> Option<String> {
    let words: Vec<&str> = cmd.split_whitespace().collect();
    match words.as_slice() {
        ["sim", "tally"] => Some(tally_line(world, setup)),
        ["sim", "load", rest @ ..] => Some(load(rest, world, base, setup, q)),
        ["sim", "rotate", "bowl", rest @ ..] => Some(rotate(rest, world)),
        _ => None,
    }
}

fn tally_line(world: &BowlWorld, setup: &str) -> String {
    let tally = world.tally();
    let tip = world.bowl().to_bowl(&nalgebra::Point3::from(
        world.spoon().pose.translation.vector,
    ));
    let reply = TallyReply {
        setup,
        seed: world.config().food.seed,
        outcome: tally.outcome(&world.config().success),
        tip: [tip.x, tip.y, tip.z],
        tally: &tally,
    };
    serde_json::to_string(&reply).unwrap_or_else(|e| format!("error: tally: {e}"))
}

fn load(
    args: &[&str],
    world: &mut BowlWorld,
    base: &WorldConfig,
    setup: &mut String,
    q: &[f64; 6],
) -> String {
    let (name, seed) = match args {
        [name] => (*name, base.food.seed),
        [name, seed] => match seed.parse::<u64>() {
            Ok(s) => (*name, s),
            Err(_) => return format!("error: sim load: seed '{seed}' is not an integer"),
        },
        _ => return "error: usage: sim load NAME [SEED]".to_owned(),
    };
    let Some(meal) = meal::parse(name) else {
        let names: Vec<&str> = meal::all().iter().map(|s| s.name).collect();
        return format!(
            "error: sim load: unknown set-up '{name}' (one of {}, {})",
            names.join(", "),
            meal::DEMO.name
        );
    };
    match BowlWorld::new(&meal.world(base, seed)) {
        Ok(mut fresh) => {
            let tip = fresh.tip_pose(q);
            fresh.teleport_tip(tip);
            *world = fresh;
            *setup = name.to_owned();
            format!("Loaded {name} seed {seed}")
        }
        Err(e) => format!("error: sim load {name}: {e}"),
    }
}

fn rotate(args: &[&str], world: &mut BowlWorld) -> String {
    let deg = match args {
        [deg] => deg
            .parse::<f64>()
            .ok()
            .filter(|d| d.is_finite() && d.abs() <= 360.0),
        _ => None,
    };
    match deg {
        Some(d) => {
            world.rotate_contents(d.to_radians());
            format!(
                "Rotated the bowl by {d} deg (interventions={})",
                world.interventions()
            )
        }
        None => "error: usage: sim rotate bowl DEG (finite, at most 360)".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world() -> (BowlWorld, WorldConfig) {
        let base = WorldConfig::default();
        let w = meal::DEMO.world(&base, 3);
        (BowlWorld::new(&w).unwrap(), base)
    }

    #[test]
    fn tally_is_one_json_line_with_the_outcome() {
        let (mut w, base) = world();
        let mut setup = "tofu-3".to_owned();
        let q = [0.0; 6];
        let line = answer("sim tally", &mut w, &base, &mut setup, &q).unwrap();
        let v: serde_json::Value = serde_json::from_str(&line).unwrap();
        assert_eq!(v["setup"], "tofu-3");
        assert_eq!(v["outcome"], "failure");
        assert_eq!(v["chunks"], 3);
        assert!(!line.contains('\n'));
    }

    #[test]
    fn load_builds_the_named_set_up_and_refuses_unknown_ones() {
        let (mut w, base) = world();
        let mut setup = "tofu-3".to_owned();
        let q = [0.0; 6];
        let reply = answer("sim load tofu-5 9", &mut w, &base, &mut setup, &q).unwrap();
        assert_eq!(reply, "Loaded tofu-5 seed 9");
        assert_eq!(w.chunks().len(), 5);
        assert_eq!(w.config().food.seed, 9);
        let bad = answer("sim load soup 9", &mut w, &base, &mut setup, &q).unwrap();
        assert!(bad.contains("unknown set-up 'soup'"), "{bad}");
        let bad = answer("sim load tofu-4 x", &mut w, &base, &mut setup, &q).unwrap();
        assert!(bad.contains("seed 'x'"), "{bad}");
        assert_eq!(w.chunks().len(), 5, "a refused load changes nothing");
        assert_eq!(setup, "tofu-5");
    }

    #[test]
    fn rotate_counts_interventions_and_refuses_nonsense() {
        let (mut w, base) = world();
        let mut setup = String::new();
        let q = [0.0; 6];
        let r = answer("sim rotate bowl 45", &mut w, &base, &mut setup, &q).unwrap();
        assert!(r.contains("interventions=1"), "{r}");
        let r = answer("sim rotate bowl nan", &mut w, &base, &mut setup, &q).unwrap();
        assert!(r.starts_with("error"), "{r}");
        assert_eq!(w.interventions(), 1);
        assert!(answer("sim stats", &mut w, &base, &mut setup, &q).is_none());
    }
}
