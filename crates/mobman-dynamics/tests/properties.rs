//! Structural facts of the full and the reduced model, at random states of random robots.

mod common;

use std::sync::Arc;

use mobman_dynamics::{Matrix10, Matrix10x8, Robot};
use proptest::prelude::*;
use rex_model::{FactitiousColumns, PaperColumns, Platform, PlatformParams, Vector5};

/// An admissible third column other than the paper's, with wheel and θ entries that vary with
/// the heading: `G3 = G3_paper + a(θ) G1`, `a = 0.3 sin θ`.
#[derive(Debug)]
struct Drifting;

impl FactitiousColumns for Drifting {
    fn g3(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        let a = 0.3 * s;
        let (half, r) = (p.half_width, p.wheel_radius);
        Vector5::new(-s + a * c, c + a * s, -a / half, 2.0 * a / r, 0.0)
    }
    fn g3_dtheta(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        let (a, da) = (0.3 * s, 0.3 * c);
        let (half, r) = (p.half_width, p.wheel_radius);
        Vector5::new(
            -c + da * c - a * s,
            -s + da * s + a * c,
            -da / half,
            2.0 * da / r,
            0.0,
        )
    }
    fn b3(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        PaperColumns.b3(p, theta)
    }
}

/// A random robot, with the paper's columns or with [`Drifting`].
fn any_robot() -> impl Strategy<Value = Robot> {
    (common::robot(), any::<bool>()).prop_map(|(robot, drifting)| {
        if !drifting {
            return robot;
        }
        let platform =
            Platform::with_columns(robot.platform().params().clone(), Arc::new(Drifting))
                .expect("an admissible choice");
        Robot::new(platform, robot.arm().clone(), robot.terrain().clone()).unwrap()
    })
}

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
    fn exact_m_c_dot_matches_a_finite_difference_and_property_25(robot in any_robot(), (q, w) in common::state()) {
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

    /// What `Robot::reduced` skips is zero: the φ rows and columns of M but for the wheels'
    /// own block, and the x, y, φ columns and the φ rows of C.
    #[test]
    fn the_full_model_has_the_structure_the_reduced_one_uses(robot in common::robot(), (q, w) in common::state()) {
        let full = robot.full(&q, &robot.velocity(&q, &w));
        for wheel in [3, 4] {
            for k in (0..10).filter(|k| ![3, 4].contains(k)) {
                prop_assert_eq!(full.m[(wheel, k)], 0.0);
            }
            for k in 0..10 {
                prop_assert_eq!(full.c[(wheel, k)], 0.0);
            }
        }
        for column in [0, 1, 3, 4] {
            for k in 0..10 {
                prop_assert_eq!(full.c[(k, column)], 0.0, "C[({}, {})]", k, column);
            }
        }
    }

    /// The reduced terms against dense products with `T = blockdiag(G, I5)` and `Ṫ`.
    #[test]
    fn the_reduced_model_matches_dense_products(robot in any_robot(), (q, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let full = robot.full(&q, &r.dq);
        let t = robot.velocity_map(q[2]);
        let mut t_dot = Matrix10x8::zeros();
        t_dot.fixed_view_mut::<5, 3>(0, 0)
            .copy_from(&robot.platform().kinematics_dot(q[2], r.dq[2]));
        let close = |ours: &[f64], dense: &[f64]| {
            let scale = 1.0 + dense.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            ours.iter().zip(dense).all(|(a, b)| (a - b).abs() <= 1e-12 * scale)
        };
        let m_c = t.transpose() * full.m * t;
        prop_assert!(close(r.m_c.as_slice(), m_c.as_slice()), "{} vs {m_c}", r.m_c);
        let c_c = t.transpose() * (full.c * t + full.m * t_dot);
        prop_assert!(close(r.c_c.as_slice(), c_c.as_slice()), "{} vs {c_c}", r.c_c);
        let d_c = t.transpose() * full.d;
        prop_assert!(close(r.d_c.as_slice(), d_c.as_slice()));
        let mut f_c = t.transpose() * full.f;
        f_c.fixed_rows_mut::<5>(3).fill(0.0);
        prop_assert!(close(r.f_c.as_slice(), f_c.as_slice()));
        let g = robot.platform().kinematics(q[2]);
        let real_input = g.transpose() * robot.platform().input_matrix();
        prop_assert!(close(r.real_input.fixed_rows::<3>(0).clone_owned().as_slice(), real_input.as_slice()));
        prop_assert!(r.real_input.fixed_rows::<5>(3).iter().all(|x| *x == 0.0));
        prop_assert_eq!(r.b_e_star, robot.platform().b_e_star(q[2]));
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
