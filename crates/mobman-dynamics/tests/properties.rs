//! Structural facts of the full and the reduced model, at random states of random robots.

mod common;

use mobman_dynamics::Matrix10;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn mass_matrices_are_symmetric_positive_definite(robot in common::robot(), (q, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let full = robot.full(&q, &r.dq);
        prop_assert!((full.m - full.m.transpose()).norm() < 1e-12 * full.m.norm());
        prop_assert!((r.m_c - r.m_c.transpose()).norm() < 1e-12 * r.m_c.norm());
        prop_assert!(full.m.symmetric_eigenvalues().min() > 0.0);
        prop_assert!(r.m_c.symmetric_eigenvalues().min() > 0.0);
    }

    /// Ṁ from a central difference of M along q̇, independent of C.
    #[test]
    fn m_dot_minus_2c_is_skew_symmetric(robot in common::robot(), (q, w) in common::state()) {
        let dq = robot.velocity(&q, &w);
        let m_at = |h: f64| -> Matrix10 { robot.full(&(q + dq * h), &dq).m };
        let h = 1e-5;
        let m_dot = (m_at(h) - m_at(-h)) / (2.0 * h);
        let n = m_dot - 2.0 * robot.full(&q, &dq).c;
        let scale = 1.0 + m_dot.norm();
        prop_assert!((n + n.transpose()).norm() < 1e-6 * scale, "N + Nᵀ = {}", n + n.transpose());
    }

    #[test]
    fn exact_m_c_dot_matches_a_finite_difference_and_property_25(robot in common::robot(), (q, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let rate = robot.reduced_rate(&q, &w);
        let h = 1e-5;
        let m_c_at = |h: f64| robot.reduced(&(q + r.dq * h), &w).m_c;
        let fd = (m_c_at(h) - m_c_at(-h)) / (2.0 * h);
        let scale = 1.0 + rate.m_c_dot.norm();
        prop_assert!((fd - rate.m_c_dot).norm() < 1e-6 * scale, "{fd} vs {}", rate.m_c_dot);
        let c = r.c_c + rate.c_k;
        prop_assert!((rate.m_c_dot - c - c.transpose()).norm() < 1e-10 * scale);
        prop_assert!((rate.c_k - rate.c_k.transpose()).norm() < 1e-10 * scale);
        // C_K vanishes: the controller may drop it (docs/model.md). Checked against the
        // difference quotient, so that it is not a consequence of how Ṁ_c* is formed.
        prop_assert!((fd - r.c_c - r.c_c.transpose()).norm() < 1e-6 * scale);
    }

    #[test]
    fn terrain_resistance_dissipates(robot in common::robot(), (q, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let full = robot.full(&q, &r.dq);
        prop_assert!(full.f.dot(&r.dq) >= 0.0);
        // The reduced resistance does the same power: F_c*ᵀ w = Fᵀ q̇.
        prop_assert!((r.f_c.dot(&w) - full.f.dot(&r.dq)).abs() < 1e-9 * (1.0 + full.f.norm()));
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential(robot in common::robot(), (q, w) in common::state()) {
        let d = robot.full(&q, &robot.velocity(&q, &w)).d;
        let zero = mobman_dynamics::Vector8::zeros();
        for k in 0..10 {
            let mut e = mobman_dynamics::Vector10::zeros();
            e[k] = 1e-6;
            let fd = (robot.energy(&(q + e), &zero) - robot.energy(&(q - e), &zero)) / 2e-6;
            prop_assert!((fd - d[k]).abs() < 1e-5 * (1.0 + d.norm()), "D[{k}] = {} vs {fd}", d[k]);
        }
    }
}
