//! The generated potential energy and gravity vector against an independent numeric V.

mod common;

use arm5r_model::{ArmParams, Vector8, dynamics, potential_energy};
use common::{arm_params, coordinates, dual, gravity, jacobian, rates, relative_error, vector};
use proptest::prelude::*;

const TOL: f64 = 1e-9;

proptest! {
    #[test]
    fn potential_energy_matches_forward_kinematics(
        p in arm_params(),
        g in gravity(),
        q in coordinates(),
    ) {
        let v = potential_energy(&p, g, &vector(&q));
        let expected = jacobian::potential_energy(&p, g, &q);
        prop_assert!((v - expected).abs() < TOL * expected.abs().max(1.0), "{v} vs {expected}");
    }

    #[test]
    fn gravity_vector_is_the_gradient_of_the_potential(
        p in arm_params(),
        g in gravity(),
        q in coordinates(),
        dq in rates(),
    ) {
        let gradient = Vector8::from_fn(|k, _| {
            jacobian::potential_energy(&p, g, &dual::seeded(&q, &dual::unit(k))).eps
        });
        let d = dynamics(&p, g, &vector(&q), &vector(&dq)).d;
        let err = relative_error(&d, &gradient);
        prop_assert!(err < TOL, "relative error {err:e}");
    }
}

#[test]
fn upright_default_arm_has_the_textbook_potential() {
    // Link 1 stands up (centre at l1/2); everything else lies at height l1.
    let p = ArmParams::default();
    let v = potential_energy(&p, 9.81, &Vector8::zeros());
    assert!((v - 9.81 * (3.0 * 0.5 + 4.0 * 1.0)).abs() < 1e-12, "{v}");
}
