//! rapier's integration parameters for food at the millimetre scale.
//!
//! rapier scales its tolerances with `length_unit` (1 m by default). Two of them decide the
//! cost of a step full of 5 mm grains:
//! * the broad phase's change-detection skin, `0.04 * length_unit`: with a 1 m unit every
//!   grain's fat box is 8 cm wide, so every grain pairs with every other one and a step grows
//!   with the square of the food (755 grains: 282 601 pairs, 200 ms per 2 ms step);
//! * the contact prediction distance, `0.02 * length_unit`: 2 cm ahead.
//!
//! Invariants: the length unit is 1 cm (a grain's size), so the skin is 0.4 mm; the absolute
//! tolerances below stay what they are whatever the unit: contacts are predicted 2 mm ahead,
//! 0.5 mm of penetration is allowed, penetrations are pushed out at up to 3 m/s (rapier's
//! default: slower correction let the spoon sink into chunks), contacts are reused within
//! 2 mm and no body moves faster than 400 m/s.
//!
//! Settled food sleeps (the harness's main saving on filled bowls): a food body whose points
//! move slower than [`SETTLED_SPEED`] for [`SETTLE_TIME`] may sleep, and rapier puts an island
//! to sleep when all of its bodies may; a body the spoon or a moving neighbour touches wakes
//! with its island. rapier's default (0.5 mm/s for 0.5 s) never let a bed of a few hundred
//! spheres sleep between scoops: the solver's position corrections keep it trembling at a
//! few mm/s, and every step of a meal paid for every contact of the bed (430 spheres: ~2.4 ms
//! a step, slower than real time; asleep: 0.04 ms).

use rapier3d::prelude::{IntegrationParameters, RigidBodyActivation};

/// rapier's length unit for the bowl world, m.
pub const LENGTH_UNIT: f32 = 0.01;
/// Contacts are generated this far ahead, m.
pub const PREDICTION_DISTANCE: f32 = 0.002;
/// Penetration left uncorrected, m.
pub const ALLOWED_LINEAR_ERROR: f32 = 0.0005;
/// Fastest penetration correction, m/s.
pub const MAX_CORRECTIVE_VELOCITY: f32 = 3.0;
/// Contacts moved less than this are reused, m.
pub const CONTACT_RECYCLE_DISTANCE: f32 = 0.002;
/// Speed cap of any body, m/s.
pub const MAX_LINEAR_VELOCITY: f32 = 400.0;

/// Food slower than this may sleep, m/s.
pub const SETTLED_SPEED: f32 = 0.01;
/// ... once it stayed that slow this long, s.
pub const SETTLE_TIME: f32 = 0.2;

/// The sleep thresholds of a food body (see the module docs).
pub fn food_activation() -> RigidBodyActivation {
    let mut a = RigidBodyActivation::active();
    a.normalized_linear_threshold = SETTLED_SPEED / LENGTH_UNIT;
    a.time_until_sleep = SETTLE_TIME;
    a
}

/// Integration parameters for a step of `dt` seconds with `iterations` solver iterations.
pub fn integration_parameters(dt: f64, iterations: usize) -> IntegrationParameters {
    let unit = LENGTH_UNIT;
    IntegrationParameters {
        dt: dt as f32,
        num_solver_iterations: iterations,
        length_unit: unit,
        normalized_prediction_distance: PREDICTION_DISTANCE / unit,
        normalized_allowed_linear_error: ALLOWED_LINEAR_ERROR / unit,
        normalized_max_corrective_velocity: MAX_CORRECTIVE_VELOCITY / unit,
        normalized_contact_recycle_distance: CONTACT_RECYCLE_DISTANCE / unit,
        normalized_max_linear_velocity: MAX_LINEAR_VELOCITY / unit,
        ..IntegrationParameters::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absolute_tolerances_do_not_depend_on_the_unit() {
        let p = integration_parameters(0.002, 4);
        assert!((p.prediction_distance() - PREDICTION_DISTANCE).abs() < 1e-7);
        assert!((p.allowed_linear_error() - ALLOWED_LINEAR_ERROR).abs() < 1e-7);
        assert!((p.max_corrective_velocity() - MAX_CORRECTIVE_VELOCITY).abs() < 1e-5);
        assert_eq!(p.num_solver_iterations, 4);
    }

    #[test]
    fn food_sleeps_below_one_centimetre_per_second() {
        let a = food_activation();
        assert!((a.normalized_linear_threshold * LENGTH_UNIT - 0.01).abs() < 1e-6);
        assert!(!a.sleeping);
    }
}
