//! Structural facts of the full and the reduced model, at random states of random robots.

mod common;

use std::sync::Arc;

use common::{Vector8, generalized};
use mobman_dynamics::{FullModel, Robot5R};
use nalgebra::{DMatrix, DVector};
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
fn any_robot() -> impl Strategy<Value = Robot5R> {
    (common::robot(), any::<bool>()).prop_map(|(robot, drifting)| {
        if !drifting {
            return robot;
        }
        let platform =
            Platform::with_columns(robot.platform().params().clone(), Arc::new(Drifting))
                .expect("an admissible choice");
        robot.with_platform(platform)
    })
}

/// The generalized velocity of `w` at body coordinates `q`.
fn velocity(robot: &Robot5R, q: &Vector8, w: &Vector8) -> DVector<f64> {
    robot.velocity(q[2], w)
}

fn max_abs(m: &[f64]) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn mass_matrices_are_symmetric_positive_definite(robot in common::robot(), (q, wheels, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let full = robot.full(&generalized(&q, wheels), velocity(&robot, &q, &w).as_slice());
        prop_assert!((&full.m - full.m.transpose()).norm() < 1e-12 * full.m.norm());
        prop_assert!((r.m_c - r.m_c.transpose()).norm() < 1e-12 * r.m_c.norm());
        prop_assert!(full.m.clone().symmetric_eigenvalues().min() > 0.0);
        prop_assert!(r.m_c.symmetric_eigenvalues().min() > 0.0);
    }

    /// Ṁ from a central difference of M along q̇, independent of C.
    #[test]
    fn m_dot_minus_2c_is_skew_symmetric(robot in any_robot(), (q, wheels, w) in common::state()) {
        let dq = velocity(&robot, &q, &w);
        let q = DVector::from_vec(generalized(&q, wheels));
        let m_at = |h: f64| -> DMatrix<f64> { robot.full((&q + &dq * h).as_slice(), dq.as_slice()).m };
        let h = 1e-5;
        let m_dot = (m_at(h) - m_at(-h)) / (2.0 * h);
        let n = &m_dot - 2.0 * robot.full(q.as_slice(), dq.as_slice()).c;
        let scale = 1.0 + m_dot.norm();
        prop_assert!((&n + n.transpose()).norm() < 1e-6 * scale, "N + Nᵀ = {}", &n + n.transpose());
    }

    #[test]
    fn exact_m_c_dot_matches_a_finite_difference_and_property_25(robot in any_robot(), (q, _wheels, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let rate = robot.reduced_rate(&q, &w);
        let h = 1e-5;
        let m_c_at = |h: f64| robot.reduced(&(q + r.dq * h), &w).m_c;
        let fd = DMatrix::from_column_slice(8, 8, ((m_c_at(h) - m_c_at(-h)) / (2.0 * h)).as_slice());
        let c_c = DMatrix::from_column_slice(8, 8, r.c_c.as_slice());
        let scale = 1.0 + rate.m_c_dot.norm();
        prop_assert!((&fd - &rate.m_c_dot).norm() < 1e-6 * scale, "{fd} vs {}", rate.m_c_dot);
        let c = &c_c + &rate.c_k;
        prop_assert!((&rate.m_c_dot - &c - c.transpose()).norm() < 1e-10 * scale);
        prop_assert!((&rate.c_k - rate.c_k.transpose()).norm() < 1e-10 * scale);
        // C_K vanishes: the controller may drop it (docs/model.md). Checked against the
        // difference quotient, so that it is not a consequence of how Ṁ_c* is formed.
        prop_assert!((&fd - &c_c - c_c.transpose()).norm() < 1e-6 * scale);
    }

    /// What `Robot::reduced` relies on: the wheel angles couple to nothing but themselves in M,
    /// and the wheel rows and columns of C vanish.
    #[test]
    fn the_wheels_couple_only_to_themselves(robot in common::robot(), (q, wheels, w) in common::state()) {
        let full = robot.full(&generalized(&q, wheels), velocity(&robot, &q, &w).as_slice());
        for wheel in [3, 4] {
            for k in (0..10).filter(|k| ![3, 4].contains(k)) {
                prop_assert_eq!(full.m[(wheel, k)], 0.0);
                prop_assert_eq!(full.m[(k, wheel)], 0.0);
            }
            for k in 0..10 {
                prop_assert_eq!(full.c[(wheel, k)], 0.0);
                prop_assert_eq!(full.c[(k, wheel)], 0.0);
            }
        }
    }

    /// `full_into` leaves nothing of an earlier state in the terms it reuses: filled at another
    /// state first (a dirty buffer, NaN in every entry), it equals `full` exactly.
    #[test]
    fn full_into_a_reused_model_equals_full(robot in common::robot(), (q, wheels, w) in common::state()) {
        let dq = velocity(&robot, &q, &w);
        let mut reused = FullModel::zeros(10);
        for term in [&mut reused.m, &mut reused.c] {
            term.fill(f64::NAN);
        }
        reused.d.fill(f64::NAN);
        reused.f.fill(f64::NAN);
        robot.full_into(&generalized(&q, wheels), dq.as_slice(), &mut reused);
        prop_assert_eq!(reused, robot.full(&generalized(&q, wheels), dq.as_slice()));
    }

    /// The reduced terms against dense products with `T = blockdiag(G, I5)` and `Ṫ`.
    #[test]
    fn the_reduced_model_matches_dense_products(robot in any_robot(), (q, wheels, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let dq = velocity(&robot, &q, &w);
        let full = robot.full(&generalized(&q, wheels), dq.as_slice());
        let t = robot.velocity_map(q[2]);
        let mut t_dot = DMatrix::zeros(10, 8);
        t_dot.view_mut((0, 0), (5, 3))
            .copy_from(&robot.platform().kinematics_dot(q[2], r.dq[2]));
        let close = |ours: &[f64], dense: &[f64]| {
            let scale = 1.0 + max_abs(dense);
            ours.iter().zip(dense).all(|(a, b)| (a - b).abs() <= 1e-12 * scale)
        };
        let m_c = t.transpose() * &full.m * &t;
        prop_assert!(close(r.m_c.as_slice(), m_c.as_slice()), "{} vs {m_c}", r.m_c);
        let c_c = t.transpose() * (&full.c * &t + &full.m * &t_dot);
        prop_assert!(close(r.c_c.as_slice(), c_c.as_slice()), "{} vs {c_c}", r.c_c);
        let d_c = t.transpose() * &full.d;
        prop_assert!(close(r.d_c.as_slice(), d_c.as_slice()));
        let mut f_c = t.transpose() * &full.f;
        f_c.rows_mut(3, 5).fill(0.0);
        prop_assert!(close(r.f_c.as_slice(), f_c.as_slice()));
        let g = robot.platform().kinematics(q[2]);
        let real_input = g.transpose() * robot.platform().input_matrix();
        prop_assert!(close(r.real_input.fixed_rows::<3>(0).clone_owned().as_slice(), real_input.as_slice()));
        prop_assert!(r.real_input.fixed_rows::<5>(3).iter().all(|x| *x == 0.0));
        prop_assert_eq!(r.b_e_star, robot.platform().b_e_star(q[2]));
        // The velocities: body rates and wheel rates are the rows of T w.
        prop_assert!(close(&[r.dq[0], r.dq[1], r.dq[2], r.dphi[0], r.dphi[1]], &dq.as_slice()[..5]));
    }

    /// The plant's bias vector and the inertia alone against the same dense products:
    /// `n = Tᵀ ((C T + M Ṫ) w + D) + F_c*`.
    #[test]
    fn the_plant_terms_match_dense_products(robot in any_robot(), (q, wheels, w) in common::state()) {
        let p = robot.reduced_plant(&q, &w);
        let dq = velocity(&robot, &q, &w);
        let full = robot.full(&generalized(&q, wheels), dq.as_slice());
        let t = robot.velocity_map(q[2]);
        let mut t_dot = DMatrix::zeros(10, 8);
        t_dot.view_mut((0, 0), (5, 3))
            .copy_from(&robot.platform().kinematics_dot(q[2], p.dq[2]));
        let w_dyn = DVector::from_column_slice(w.as_slice());
        let mut f_c = t.transpose() * &full.f;
        f_c.rows_mut(3, 5).fill(0.0);
        let bias = t.transpose() * ((&full.c * &t + &full.m * &t_dot) * &w_dyn + &full.d) + f_c;
        let close = |ours: &[f64], dense: &[f64]| {
            let scale = 1.0 + max_abs(dense);
            ours.iter().zip(dense).all(|(a, b)| (a - b).abs() <= 1e-12 * scale)
        };
        prop_assert!(close(p.bias.as_slice(), bias.as_slice()), "{} vs {bias}", p.bias);
        let r = robot.reduced(&q, &w);
        prop_assert!(close(p.inertia.m_c.as_slice(), r.m_c.as_slice()));
        prop_assert_eq!(p.inertia.real_input, r.real_input);
        prop_assert_eq!((p.dq, p.dphi), (r.dq, r.dphi));
        let inertia = robot.reduced_inertia(&q);
        prop_assert!(close(inertia.m_c.as_slice(), r.m_c.as_slice()));
        prop_assert_eq!(inertia.real_input, r.real_input);
    }

    #[test]
    fn terrain_resistance_dissipates(robot in common::robot(), (q, wheels, w) in common::state()) {
        let r = robot.reduced(&q, &w);
        let dq = velocity(&robot, &q, &w);
        let full = robot.full(&generalized(&q, wheels), dq.as_slice());
        prop_assert!(full.f.dot(&dq) >= 0.0);
        // The reduced resistance does the same power: F_c*ᵀ w = Fᵀ q̇.
        prop_assert!((r.f_c.dot(&w) - full.f.dot(&dq)).abs() < 1e-9 * (1.0 + full.f.norm()));
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential(robot in common::robot(), (q, wheels, w) in common::state()) {
        let d = robot.full(&generalized(&q, wheels), velocity(&robot, &q, &w).as_slice()).d;
        let d = Robot5R::body(d.as_slice());
        let zero = Vector8::zeros();
        for k in 0..8 {
            let mut e = Vector8::zeros();
            e[k] = 1e-6;
            let fd = (robot.energy(&(q + e), &zero) - robot.energy(&(q - e), &zero)) / 2e-6;
            prop_assert!((fd - d[k]).abs() < 1e-5 * (1.0 + d.norm()), "D[{k}] = {} vs {fd}", d[k]);
        }
    }
}
