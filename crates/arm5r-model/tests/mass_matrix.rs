//! The generated M_arm against geometric Jacobians and Newton-Euler, and its structure.

mod common;

use arm5r_model::{Matrix8, Vector8, dynamics, mass_matrix};
use common::{N, rnea, vector};
use common::{arm_params, coordinates, dual, gravity, jacobian, matrix, rates, relative_error};
use proptest::prelude::*;

const TOL: f64 = 1e-9;

proptest! {
    #[test]
    fn matches_geometric_jacobians(p in arm_params(), q in coordinates()) {
        let expected = matrix(&jacobian::mass_matrix(&p, &q));
        let err = relative_error(&mass_matrix(&p, &vector(&q)), &expected);
        prop_assert!(err < TOL, "relative error {err:e}");
    }

    #[test]
    fn columns_match_newton_euler(p in arm_params(), q in coordinates()) {
        // With q̇ = 0 and no gravity, inverse dynamics of q̈ = e_j is column j of M.
        let mut expected = Matrix8::zeros();
        for j in 0..N {
            let tau = rnea::inverse_dynamics(&p, 0.0, &q, &[0.0; N], &dual::unit(j));
            expected.set_column(j, &vector(&tau));
        }
        let err = relative_error(&mass_matrix(&p, &vector(&q)), &expected);
        prop_assert!(err < TOL, "relative error {err:e}");
    }

    #[test]
    fn is_symmetric_positive_semidefinite(p in arm_params(), q in coordinates()) {
        let m = mass_matrix(&p, &vector(&q));
        prop_assert_eq!(m, m.transpose());
        let lowest = m.symmetric_eigenvalues().min();
        prop_assert!(lowest > -TOL * m.amax(), "eigenvalue {lowest:e}");
    }

    #[test]
    fn ignores_position(
        p in arm_params(),
        q in coordinates(),
        shift in prop::array::uniform2(-10.0..10.0f64),
    ) {
        let mut moved = q;
        for (k, s) in [0, 1].into_iter().zip(shift) {
            moved[k] += s;
        }
        prop_assert_eq!(mass_matrix(&p, &vector(&q)), mass_matrix(&p, &vector(&moved)));
    }

    #[test]
    fn base_turn_equals_joint_1_without_planar_offset(p in arm_params(), q in coordinates()) {
        // Mounted on the turning axis, turning the base and turning joint 1 move the arm
        // alike, so e_θ - e_q1 is a zero-energy direction.
        let mut p = p;
        p.mount = [0.0, 0.0, p.mount[2]];
        let m = mass_matrix(&p, &vector(&q));
        let direction = Vector8::from_fn(|i, _| match i { 2 => 1.0, 3 => -1.0, _ => 0.0 });
        let residual = (m * direction).amax();
        prop_assert!(residual < TOL * m.amax(), "residual {residual:e}");
    }

    #[test]
    fn dynamics_gives_the_same_mass_matrix(
        p in arm_params(),
        g in gravity(),
        q in coordinates(),
        dq in rates(),
    ) {
        let m = mass_matrix(&p, &vector(&q));
        let err = relative_error(&dynamics(&p, g, &vector(&q), &vector(&dq)).m, &m);
        prop_assert!(err < 1e-13, "relative error {err:e}");
    }
}
