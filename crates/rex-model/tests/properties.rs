//! Structural facts of the platform model, for every state (proptest) and for bad choices.

use std::sync::Arc;

use proptest::prelude::*;
use rex_model::{
    CoulombTerrain, Error, FactitiousColumns, Heading, PaperColumns, Platform, PlatformParams,
    Terrain, Vector3, Vector5,
};

fn params() -> impl Strategy<Value = PlatformParams> {
    (
        10.0..100.0,
        0.5..5.0,
        1.0..10.0,
        0.01..0.5,
        0.05..0.3,
        0.1..0.6,
        0.1..0.6,
        0.1..0.6,
    )
        .prop_map(
            |(mass, wheel_mass, inertia_z, wheel_inertia_z, r, c, a_f, a_r)| PlatformParams {
                mass,
                wheel_mass,
                inertia_z,
                wheel_inertia_z,
                wheel_radius: r,
                half_width: c,
                front_axle_distance: a_f,
                rear_axle_distance: a_r,
            },
        )
}

proptest! {
    #[test]
    fn constraint_annihilates_kinematics(p in params(), theta in -10.0..10.0f64) {
        let platform = Platform::new(p).unwrap();
        let ag = platform.constraint(theta) * platform.kinematics(theta);
        prop_assert!(ag.norm() < 1e-12, "A G = {ag}");
    }

    #[test]
    fn kinematics_has_full_rank(p in params(), theta in -10.0..10.0f64) {
        let platform = Platform::new(p).unwrap();
        let g = platform.kinematics(theta);
        let sv = g.svd(false, false).singular_values;
        prop_assert!(sv.min() > 1e-3 * sv.max(), "singular values {sv}");
    }

    #[test]
    fn b_e_star_is_the_papers_diagonal(p in params(), theta in -10.0..10.0f64) {
        let r = p.wheel_radius;
        let platform = Platform::new(p).unwrap();
        let b = platform.b_e_star(theta);
        let expected = rex_model::Matrix3::from_diagonal(&Vector3::new(2.0 / r, 2.0 / r, -1.0));
        prop_assert!((b - expected).norm() < 1e-12, "B_e* = {b}");
        prop_assert!(b.determinant().abs() > 1e-9);
    }

    #[test]
    fn g_dot_is_the_time_derivative(p in params(), theta in -4.0..4.0f64, eta in prop::array::uniform3(-2.0..2.0f64)) {
        let platform = Platform::new(p).unwrap();
        let eta = Vector3::from(eta);
        let theta_dot = platform.velocity(theta, &eta)[2];
        let h = 1e-6;
        let fd = (platform.kinematics(theta + h * theta_dot) - platform.kinematics(theta - h * theta_dot)) / (2.0 * h);
        let exact = platform.kinematics_dot(theta, theta_dot);
        prop_assert!((fd - exact).norm() < 1e-6 * (1.0 + exact.norm()), "{fd} vs {exact}");
    }

    #[test]
    fn friction_dissipates(
        p in params(),
        theta in -4.0..4.0f64,
        v in prop::array::uniform3(-3.0..3.0f64),
        scale in prop::sample::select(vec![1e-4, 1e-2, 1.0]),
        mu in 0.0..1.0f64, f in 0.0..1.0f64, eps in 1e-4..0.1f64,
    ) {
        let terrain = CoulombTerrain { gravity: 9.81, longitudinal_friction: mu, lateral_friction: f, sign_smoothing: eps };
        let dq = Vector3::new(v[0] * scale, v[1] * scale, v[2] * scale);
        let fr = terrain.resistance(&p, 70.0, [0.0, 0.0], Heading::new(theta), &dq);
        prop_assert!(fr.dot(&dq) >= 0.0, "Fᵀq̇ = {}", fr.dot(&dq));
    }
}

proptest! {
    /// Against the sum over the four wheels of the forces at their contact points, mapped to
    /// (x, y, θ) by the contact points' velocity Jacobians.
    #[test]
    fn resistance_is_the_sum_over_the_wheels(
        theta in -4.0f64..4.0,
        v in proptest::array::uniform3(-1.0f64..1.0),
        a_f in 0.05f64..0.5,
        a_r in 0.05f64..0.5,
        half_width in 0.1f64..0.5,
    ) {
        let p = PlatformParams { front_axle_distance: a_f, rear_axle_distance: a_r, half_width, ..Default::default() };
        let terrain = CoulombTerrain::default();
        let dq = Vector3::new(v[0], v[1], v[2]);
        let (n_f, n_r) = terrain.normal_loads(&p, 70.0);
        let (s, c) = theta.sin_cos();
        let mut expected = Vector3::zeros();
        for (x_i, y_i) in p.contact_points() {
            let n_i = if x_i > 0.0 { n_f } else { n_r };
            // World velocity of the contact point, then in the platform frame.
            let (px, py) = (c * x_i - s * y_i, s * x_i + c * y_i);
            let (wx, wy) = (dq[0] - v[2] * py, dq[1] + v[2] * px);
            let (along, across) = (c * wx + s * wy, -s * wx + c * wy);
            let sign = |u: f64| (u / terrain.sign_smoothing).tanh();
            let f_along = terrain.longitudinal_friction * n_i * sign(along);
            let f_across = terrain.lateral_friction * n_i * sign(across);
            let (fx, fy) = (c * f_along - s * f_across, s * f_along + c * f_across);
            // Generalized force: Jᵀ f with ∂(p_world)/∂θ = (−py, px).
            expected += Vector3::new(fx, fy, -py * fx + px * fy);
        }
        let fr = terrain.resistance(&p, 70.0, [0.0, 0.0], Heading::new(theta), &dq);
        prop_assert!((fr - expected).norm() < 1e-9 * (1.0 + expected.norm()), "{fr} vs {expected}");
    }
}

#[test]
fn normal_loads_carry_the_weight() {
    let p = PlatformParams {
        front_axle_distance: 0.2,
        ..Default::default()
    };
    let (n_f, n_r) = CoulombTerrain::default().normal_loads(&p, 60.0);
    assert!((2.0 * (n_f + n_r) - 60.0 * 9.81).abs() < 1e-9);
    // Moment balance about the centre of mass: 2 N_f a_f = 2 N_r a_r.
    assert!((n_f * 0.2 - n_r * p.rear_axle_distance).abs() < 1e-9);
}

#[test]
fn straight_motion_meets_rolling_resistance_only() {
    let p = PlatformParams::default();
    let terrain = CoulombTerrain::default();
    let theta: f64 = 0.7;
    let dq = Vector3::new(theta.cos(), theta.sin(), 0.0);
    let fr = terrain.resistance(&p, 60.0, [0.0, 0.0], Heading::new(theta), &dq);
    let expected =
        terrain.longitudinal_friction * 60.0 * 9.81 * (1.0 / terrain.sign_smoothing).tanh();
    assert!((fr.dot(&dq) - expected).abs() < 1e-9, "{fr}");
    assert!(fr[2].abs() < 1e-9);
}

/// A column choice built from closures, to feed the checks bad choices.
#[derive(Debug)]
struct Custom {
    g3: fn(f64) -> Vector5,
    dg3: fn(f64) -> Vector5,
    b3: fn(f64) -> Vector5,
}

impl FactitiousColumns for Custom {
    fn g3(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        (self.g3)(theta)
    }
    fn g3_dtheta(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        (self.dg3)(theta)
    }
    fn b3(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        (self.b3)(theta)
    }
}

fn paper_g3(t: f64) -> Vector5 {
    PaperColumns.g3(&PlatformParams::default(), t)
}
fn paper_dg3(t: f64) -> Vector5 {
    PaperColumns.g3_dtheta(&PlatformParams::default(), t)
}
fn paper_b3(t: f64) -> Vector5 {
    PaperColumns.b3(&PlatformParams::default(), t)
}

fn build(columns: Custom) -> Result<Platform, Error> {
    Platform::with_columns(PlatformParams::default(), Arc::new(columns))
}

#[test]
fn the_papers_columns_pass_as_a_custom_choice() {
    assert!(
        build(Custom {
            g3: paper_g3,
            dg3: paper_dg3,
            b3: paper_b3
        })
        .is_ok()
    );
}

#[test]
fn a_lateral_column_with_spin_is_admissible() {
    // Lateral slip combined with a spin ω = 1 and the wheel rates that keep A G3 = 0
    // (v_x = 0, so r φ̇1 = -c ω and r φ̇2 = c ω).
    fn g3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        let (hw, r) = (0.387, 0.127);
        Vector5::new(-s, c, 1.0, -hw / r, hw / r)
    }
    fn dg3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        Vector5::new(-c, -s, 0.0, 0.0, 0.0)
    }
    let platform = build(Custom {
        g3,
        dg3,
        b3: paper_b3,
    })
    .unwrap();
    assert!((platform.constraint(0.4) * platform.kinematics(0.4)).norm() < 1e-12);
}

#[test]
fn a_column_that_slips_longitudinally_is_rejected() {
    fn g3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        Vector5::new(c - s, s + c, 0.0, 0.0, 0.0)
    }
    fn dg3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        Vector5::new(-s - c, c - s, 0.0, 0.0, 0.0)
    }
    let err = build(Custom {
        g3,
        dg3,
        b3: paper_b3,
    })
    .unwrap_err();
    assert!(matches!(err, Error::ConstraintViolated { .. }), "{err}");
    assert!(err.to_string().contains("A G3"));
}

#[test]
fn a_column_without_lateral_motion_is_rejected() {
    fn g3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        Vector5::new(c, s, 0.0, 1.0 / 0.127, 1.0 / 0.127)
    }
    fn dg3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        Vector5::new(-s, c, 0.0, 0.0, 0.0)
    }
    let err = build(Custom {
        g3,
        dg3,
        b3: paper_b3,
    })
    .unwrap_err();
    assert!(matches!(err, Error::RankDeficient { .. }), "{err}");
}

#[test]
fn a_factitious_force_orthogonal_to_g3_is_rejected() {
    fn b3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        Vector5::new(c, s, 0.0, 0.0, 0.0)
    }
    let err = build(Custom {
        g3: paper_g3,
        dg3: paper_dg3,
        b3,
    })
    .unwrap_err();
    assert!(matches!(err, Error::SingularBeStar { .. }), "{err}");
}

#[test]
fn a_wrong_derivative_is_rejected() {
    fn dg3(t: f64) -> Vector5 {
        let (s, c) = t.sin_cos();
        Vector5::new(c, s, 0.0, 0.0, 0.0)
    }
    let err = build(Custom {
        g3: paper_g3,
        dg3,
        b3: paper_b3,
    })
    .unwrap_err();
    assert!(matches!(err, Error::WrongDerivative { .. }), "{err}");
}

#[test]
fn bad_parameters_are_rejected_by_name() {
    let p = PlatformParams {
        wheel_radius: 0.0,
        ..Default::default()
    };
    let err = Platform::new(p).unwrap_err();
    assert!(err.to_string().contains("wheel_radius"), "{err}");
}
