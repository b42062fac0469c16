//! The generated Christoffel-form C against exact derivatives of an independent numeric M,
//! against Newton-Euler, and the skew-symmetry of Ṁ − 2C (docs/model.md, Full and reduced model).

mod common;

use arm5r_model::{Matrix8, dynamics};
use common::{
    N, arm_params, coordinates, dual, gravity, jacobian, rates, relative_error, rnea, vector,
};
use proptest::prelude::*;

const TOL: f64 = 1e-9;

/// ∂M/∂q_k of the Jacobian-based numeric M, exact through dual numbers.
fn mass_matrix_partial(p: &arm5r_model::ArmParams, q: &[f64; N], direction: &[f64; N]) -> Matrix8 {
    let m = jacobian::mass_matrix(p, &dual::seeded(q, direction));
    Matrix8::from_fn(|i, j| m[i][j].eps)
}

proptest! {
    #[test]
    fn matches_christoffel_symbols(
        p in arm_params(),
        g in gravity(),
        q in coordinates(),
        dq in rates(),
    ) {
        let partial: Vec<Matrix8> =
            (0..N).map(|k| mass_matrix_partial(&p, &q, &dual::unit(k))).collect();
        // C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k
        let expected = Matrix8::from_fn(|i, j| {
            (0..N)
                .map(|k| 0.5 * (partial[k][(i, j)] + partial[j][(i, k)] - partial[i][(j, k)]) * dq[k])
                .sum()
        });
        let c = dynamics(&p, g, &vector(&q), &vector(&dq)).c;
        let err = relative_error(&c, &expected);
        prop_assert!(err < TOL, "relative error {err:e}");
    }

    #[test]
    fn coriolis_and_gravity_match_newton_euler(
        p in arm_params(),
        g in gravity(),
        q in coordinates(),
        dq in rates(),
    ) {
        let terms = dynamics(&p, g, &vector(&q), &vector(&dq));
        let expected = vector(&rnea::inverse_dynamics(&p, g, &q, &dq, &[0.0; N]));
        let err = relative_error(&(terms.c * vector(&dq) + terms.d), &expected);
        prop_assert!(err < TOL, "relative error {err:e}");
    }

    #[test]
    fn mdot_minus_two_c_is_skew_symmetric(
        p in arm_params(),
        g in gravity(),
        q in coordinates(),
        dq in rates(),
    ) {
        let m_dot = mass_matrix_partial(&p, &q, &dq);
        let s = m_dot - 2.0 * dynamics(&p, g, &vector(&q), &vector(&dq)).c;
        let asymmetry = (s + s.transpose()).amax();
        prop_assert!(asymmetry < TOL * m_dot.amax().max(1.0), "|S + Sᵀ| = {asymmetry:e}");
    }

    #[test]
    fn is_linear_in_the_rates(
        p in arm_params(),
        q in coordinates(),
        dq in rates(),
        factor in -3.0..3.0f64,
    ) {
        let c = dynamics(&p, 9.81, &vector(&q), &vector(&dq)).c;
        let scaled = dynamics(&p, 9.81, &vector(&q), &(factor * vector(&dq))).c;
        let err = relative_error(&scaled, &(factor * c));
        prop_assert!(err < 1e-12, "relative error {err:e}");
    }
}
