//! Where a bowl's wall time goes: simulated and wall seconds per phase of the meal, so that
//! the harness's speed can be read per phase (the spoon in the food costs the physics far more
//! than an empty move in the air) and the grid's wall time explained.
//!
//! Owns [`Phase`] and [`PhaseTimes`]. Invariants: every controller period of a bowl is counted
//! in exactly one phase, by the controller's state at the start of the period, so the phases'
//! simulated seconds sum to the bowl's simulated time; vision's work (the frame rendered, the
//! networks and the policy) is its own phase, with wall time and no simulated time. The figures
//! go to `timing.csv` only: they are wall times, never part of the deterministic `bowls.csv`.

use lava_msg::ControllerState;

/// A phase of the meal, as the harness times it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The primitive's stroke in the bowl (`Execute`, and `Planning` before it).
    Stroke,
    /// The spoon lifted out of the food (`Lift`).
    Lift,
    /// The empty or loaded spoon in the air: to the bite transfer, holding there, back, and to
    /// the observation pose.
    Move,
    /// At the observation pose, waiting for vision's decision (and every other state).
    Wait,
    /// Vision: the frame rendered and decided on.
    Vision,
}

impl Phase {
    /// Every phase, in the order of `timing.csv`'s columns.
    pub const ALL: [Phase; 5] = [
        Phase::Stroke,
        Phase::Lift,
        Phase::Move,
        Phase::Wait,
        Phase::Vision,
    ];

    /// The phase's name in `timing.csv` (`<name>_sim_s`, `<name>_wall_s`).
    pub fn name(self) -> &'static str {
        match self {
            Phase::Stroke => "stroke",
            Phase::Lift => "lift",
            Phase::Move => "move",
            Phase::Wait => "wait",
            Phase::Vision => "vision",
        }
    }

    /// The phase a controller period in `state` belongs to.
    pub fn of_state(state: ControllerState) -> Phase {
        use ControllerState::*;
        match state {
            Planning | Execute => Phase::Stroke,
            Lift => Phase::Lift,
            MoveToObservation | MoveToTransfer | Transfer | Return => Phase::Move,
            Starting | WaitCommand | Done | Stopping | Faulted | Paused => Phase::Wait,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Simulated and wall seconds per phase of one bowl.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    /// Simulated seconds, by [`Phase::ALL`]'s order.
    pub sim_s: [f64; 5],
    /// Wall seconds, by [`Phase::ALL`]'s order.
    pub wall_s: [f64; 5],
}

impl PhaseTimes {
    /// Counts `sim_s` simulated and `wall_s` wall seconds in `phase`.
    pub fn add(&mut self, phase: Phase, sim_s: f64, wall_s: f64) {
        let i = phase.index();
        if let (Some(s), Some(w)) = (self.sim_s.get_mut(i), self.wall_s.get_mut(i)) {
            *s += sim_s;
            *w += wall_s;
        }
    }

    /// The simulated seconds of `phase`.
    pub fn sim(&self, phase: Phase) -> f64 {
        self.sim_s.get(phase.index()).copied().unwrap_or(0.0)
    }

    /// The wall seconds of `phase`.
    pub fn wall(&self, phase: Phase) -> f64 {
        self.wall_s.get(phase.index()).copied().unwrap_or(0.0)
    }

    /// `timing.csv`'s phase column names: `<phase>_sim_s`, `<phase>_wall_s` per phase.
    pub fn columns() -> Vec<String> {
        Phase::ALL
            .iter()
            .flat_map(|p| {
                [
                    format!("{}_sim_s", p.name()),
                    format!("{}_wall_s", p.name()),
                ]
            })
            .collect()
    }

    /// The values of [`PhaseTimes::columns`], in their order; empty when unknown (all zero: a
    /// row read from a `timing.csv` that predates the phases).
    pub fn values(&self) -> Vec<String> {
        if *self == PhaseTimes::default() {
            return vec![String::new(); 2 * Phase::ALL.len()];
        }
        Phase::ALL
            .iter()
            .flat_map(|p| {
                [
                    format!("{:.3}", self.sim(*p)),
                    format!("{:.3}", self.wall(*p)),
                ]
            })
            .collect()
    }

    /// Reads the phase columns of a `timing.csv` record (`get` by column name); all zero when
    /// the file predates them.
    pub fn read(get: impl Fn(&str) -> Option<f64>) -> PhaseTimes {
        let mut t = PhaseTimes::default();
        for p in Phase::ALL {
            let sim = get(&format!("{}_sim_s", p.name())).unwrap_or(0.0);
            let wall = get(&format!("{}_wall_s", p.name())).unwrap_or(0.0);
            t.add(p, sim, wall);
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_has_one_phase_and_the_columns_read_back() {
        assert_eq!(Phase::of_state(ControllerState::Execute), Phase::Stroke);
        assert_eq!(Phase::of_state(ControllerState::Lift), Phase::Lift);
        assert_eq!(Phase::of_state(ControllerState::Return), Phase::Move);
        assert_eq!(Phase::of_state(ControllerState::WaitCommand), Phase::Wait);
        let mut t = PhaseTimes::default();
        t.add(Phase::Stroke, 0.002, 0.001);
        t.add(Phase::Stroke, 0.002, 0.001);
        t.add(Phase::Vision, 0.0, 0.25);
        let cols = PhaseTimes::columns();
        let vals = PhaseTimes::values(&t);
        assert_eq!(cols.len(), 10);
        assert_eq!(cols[0], "stroke_sim_s");
        assert_eq!(vals[0], "0.004");
        let back = PhaseTimes::read(|k| {
            cols.iter()
                .position(|c| c == k)
                .and_then(|i| vals[i].parse().ok())
        });
        assert!((back.sim(Phase::Stroke) - 0.004).abs() < 1e-9);
        assert!((back.wall(Phase::Vision) - 0.25).abs() < 1e-9);
        assert_eq!(PhaseTimes::read(|_| None), PhaseTimes::default());
        assert!(PhaseTimes::default().values().iter().all(String::is_empty));
    }
}
