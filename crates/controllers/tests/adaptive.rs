//! The adaptive factitious force against what docs/adaptive.md derives: its mapped regressor
//! is the model's `F_c*`, frozen at the truth it is the factitious force, and along the closed
//! loop on the exact plant `V̇ = −eᵀ K_d e` with `V = ½ eᵀ M_c* e + ½ θ̃ᵀ Γ⁻¹ θ̃`.

use std::sync::Arc;

use mobman_controllers::{
    AdaptiveFactitiousForce, ArmReference, ControlInput, DynamicController, Error, FactitiousForce,
    KinematicReference,
};
use mobman_dynamics::{Arm5R, Robot5R};
use nalgebra::{SVector, Vector2};
use proptest::prelude::*;
use rex_model::{CoulombTerrain, Platform, PlatformParams, Vector5};

type Vector8 = SVector<f64, 8>;

const KD: f64 = 300.0;

fn terrain(mu: f64, f: f64) -> CoulombTerrain {
    CoulombTerrain {
        longitudinal_friction: mu,
        lateral_friction: f,
        ..CoulombTerrain::default()
    }
}

fn robot(truth: &CoulombTerrain) -> Robot5R {
    let platform = Platform::new(PlatformParams::default()).unwrap();
    Robot5R::new(
        platform,
        Arc::new(Arm5R::default()),
        Arc::new(truth.clone()),
    )
}

fn adaptive(belief: CoulombTerrain, gain: [f64; 2]) -> AdaptiveFactitiousForce {
    AdaptiveFactitiousForce::new(
        FactitiousForce::new(KD).unwrap(),
        Arc::new(belief),
        gain,
        [[0.0, 2.0], [0.0, 2.0]],
    )
    .unwrap()
}

/// A state of the robot and references, from proptest's numbers.
struct Case {
    q: Vector8,
    w: Vector8,
    platform: KinematicReference,
    arm: ArmReference<5>,
}

fn case(v: &[f64]) -> Case {
    let q = Vector8::from_fn(|i, _| v[i] * if i < 2 { 5.0 } else { 2.0 });
    let w = Vector8::from_fn(|i, _| v[8 + i] * if i < 3 { 0.6 } else { 0.8 });
    let platform = KinematicReference {
        eta_r: [0.5 + 0.4 * v[16], 0.5 + 0.4 * v[17]],
        eta_r_dot: [v[18], v[19]],
        errors: [0.0; 3],
    };
    let arm = ArmReference {
        e_q: Vector5::zeros(),
        dq_ref: Vector5::from_fn(|i, _| v[20 + i]),
        ddq_ref: Vector5::from_fn(|i, _| v[25 + i]),
    };
    Case {
        q,
        w,
        platform,
        arm,
    }
}

fn numbers() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.0..1.0f64, 31)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `Y_c θ` is the model's `F_c*` for the terrain with coefficients θ, at any state.
    #[test]
    fn the_mapped_regressor_reproduces_the_reduced_resistance(v in numbers(), mu in 0.0..2.0f64, f in 0.0..2.0f64) {
        let truth = terrain(mu, f);
        let robot = robot(&truth);
        let c = case(&v);
        let model = robot.reduced(&c.q, &c.w);
        let input = ControlInput { robot: &robot, q: &c.q, model: &model, w: &c.w, platform: &c.platform, arm: &c.arm, state: &[0.0, mu, f] };
        // The controller's own terrain has other coefficients: the regressor does not use them.
        let y_c = adaptive(terrain(0.3, 0.7), [0.0; 2]).regressor(&input);
        let f_c = y_c * Vector2::new(mu, f);
        let scale = 1.0 + model.f_c.norm();
        prop_assert!((f_c - model.f_c.fixed_rows::<3>(0)).norm() <= 1e-12 * scale, "{f_c} vs {}", model.f_c);
    }

    /// With `Γ = 0` and the estimates at the truth the law is the factitious force's, bit for bit.
    #[test]
    fn frozen_at_the_truth_it_is_the_factitious_force(v in numbers(), mu in 0.0..2.0f64, f in 0.0..2.0f64, eta3r in -0.5..0.5f64) {
        let truth = terrain(mu, f);
        let robot = robot(&truth);
        let c = case(&v);
        let model = robot.reduced(&c.q, &c.w);
        let input = ControlInput { robot: &robot, q: &c.q, model: &model, w: &c.w, platform: &c.platform, arm: &c.arm, state: &[eta3r] };
        let mut plain_dot = [0.0];
        let plain = FactitiousForce::new(KD).unwrap().control(&input, &mut plain_dot).unwrap();
        let state = [eta3r, mu, f];
        let mut ours_dot = [0.0; 3];
        let ours = adaptive(truth.clone(), [0.0; 2]).control(&ControlInput { state: &state, ..input }, &mut ours_dot).unwrap();
        prop_assert_eq!(ours.u, plain.u);
        prop_assert_eq!(ours.tau, plain.tau);
        prop_assert_eq!(ours.w_r, plain.w_r);
        prop_assert_eq!(ours_dot[0], plain_dot[0]);
        prop_assert_eq!(&ours_dot[1..3], &[0.0, 0.0]);
    }

    /// `V̇ = eᵀ M_c* ė + ½ eᵀ Ṁ_c* e + θ̃ᵀ Γ⁻¹ θ̂̇` with `ẇ` from the plant's dynamics under the
    /// law's torques and `ẇ_r` the law's own reference rate: it is `−eᵀ K_d e`, whatever the
    /// estimate (away from the bounds).
    #[test]
    fn along_the_exact_plant_v_dot_is_minus_e_kd_e(v in numbers(), mu in 0.05..1.5f64, f in 0.05..1.5f64, mu_hat in 0.05..1.9f64, f_hat in 0.05..1.9f64, eta3r in -0.5..0.5f64) {
        let truth = terrain(mu, f);
        let robot = robot(&truth);
        let c = case(&v);
        let model = robot.reduced(&c.q, &c.w);
        let gain = [3e-3, 5e-3];
        let ctl = adaptive(terrain(mu_hat, f_hat), gain);
        let state = [eta3r, mu_hat, f_hat];
        let input = ControlInput { robot: &robot, q: &c.q, model: &model, w: &c.w, platform: &c.platform, arm: &c.arm, state: &state };
        let mut state_dot = [0.0; 3];
        let out = ctl.control(&input, &mut state_dot).unwrap();
        prop_assert!(out.u[2].abs() <= 1e-9 * (1.0 + out.u.norm()), "u3 = {}", out.u[2]);
        // The plant: M_c* ẇ = Gᵀ B u_m ⊕ u_r − C_c* w − D_c* − F_c* (the true terrain).
        let mut force = model.real_input * out.u.fixed_rows::<2>(0);
        force.fixed_rows_mut::<5>(3).copy_from(&out.tau);
        force -= model.c_c * c.w + model.d_c + model.f_c;
        let dw = model.m_c.cholesky().unwrap().solve(&force);
        let mut dw_r = Vector8::zeros();
        dw_r[0] = c.platform.eta_r_dot[0];
        dw_r[1] = c.platform.eta_r_dot[1];
        dw_r[2] = state_dot[0];
        dw_r.fixed_rows_mut::<5>(3).copy_from(&c.arm.ddq_ref);
        let e = c.w - out.w_r;
        let de = dw - dw_r;
        let m_dot = robot.reduced_rate(&c.q, &c.w).m_c_dot;
        let m_dot_e = &m_dot * nalgebra::DVector::from_column_slice(e.as_slice());
        let theta_err = [mu_hat - mu, f_hat - f];
        let adaptation: f64 = (0..2).map(|i| theta_err[i] * state_dot[1 + i] / gain[i]).sum();
        let v_dot = e.dot(&(model.m_c * de)) + 0.5 * e.as_slice().iter().zip(m_dot_e.iter()).map(|(a, b)| a * b).sum::<f64>() + adaptation;
        let expected = -KD * e.norm_squared();
        let scale = 1.0 + KD * e.norm_squared() + (model.m_c * de).norm() * e.norm() + adaptation.abs();
        prop_assert!((v_dot - expected).abs() <= 1e-9 * scale, "V̇ = {v_dot:e}, −eᵀK_d e = {expected:e}");
    }
}

/// The projection: at a bound an outward update vanishes, an inward one passes, and inside
/// the boundary layer the outward update fades linearly.
#[test]
fn the_projection_keeps_the_estimates_within_their_bounds() {
    let truth = terrain(0.1, 0.5);
    let robot = robot(&truth);
    let c = case(&[0.3; 31]);
    let model = robot.reduced(&c.q, &c.w);
    let ctl = adaptive(terrain(0.1, 0.5), [1e-2, 1e-2]);
    let rate = |mu_hat: f64, f_hat: f64| {
        let state = [0.0, mu_hat, f_hat];
        let input = ControlInput {
            robot: &robot,
            q: &c.q,
            model: &model,
            w: &c.w,
            platform: &c.platform,
            arm: &c.arm,
            state: &state,
        };
        let mut state_dot = [0.0; 3];
        ctl.control(&input, &mut state_dot).unwrap();
        [state_dot[1], state_dot[2]]
    };
    let free = rate(1.0, 1.0);
    assert!(free[0] != 0.0 && free[1] != 0.0, "{free:?}");
    for i in 0..2 {
        // The bound the free update points at, and the opposite one.
        let (towards, away) = if free[i] > 0.0 {
            (2.0, 0.0)
        } else {
            (0.0, 2.0)
        };
        let at = |value: f64| {
            let mut theta = [1.0, 1.0];
            theta[i] = value;
            rate(theta[0], theta[1])[i]
        };
        assert_eq!(
            at(towards),
            0.0,
            "estimate {i} at the bound it is driven to"
        );
        // Half-way into the layer (0.01 of the interval = 0.02): half the update. The drive
        // does not depend on the estimate, only on its own coefficient's value through F̂.
        let half = at(towards - (towards - away).signum() * 0.01);
        assert!(half.signum() == free[i].signum(), "{half} vs {}", free[i]);
        let inward = at(away);
        assert!(inward.signum() == free[i].signum() && inward != 0.0);
    }
}

#[test]
fn bad_parameters_are_named() {
    let make = |gain: [f64; 2], bounds: [[f64; 2]; 2], belief: CoulombTerrain| {
        AdaptiveFactitiousForce::new(
            FactitiousForce::new(KD).unwrap(),
            Arc::new(belief),
            gain,
            bounds,
        )
        .unwrap_err()
    };
    let ok = [[0.0, 2.0], [0.0, 2.0]];
    let name = |e: Error| match e {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other}"),
    };
    assert_eq!(
        name(make([-1.0, 0.0], ok, terrain(0.1, 0.5))),
        "adaptation_gain.0"
    );
    assert_eq!(
        name(make([0.0, f64::NAN], ok, terrain(0.1, 0.5))),
        "adaptation_gain.1"
    );
    assert_eq!(
        name(make([0.0; 2], [[-0.1, 2.0], [0.0, 2.0]], terrain(0.1, 0.5))),
        "estimate_bounds.0.0"
    );
    assert_eq!(
        name(make([0.0; 2], [[0.0, 2.0], [1.0, 1.0]], terrain(0.1, 0.5))),
        "estimate_bounds.1.1"
    );
    assert_eq!(
        name(make([0.0; 2], ok, terrain(0.1, 2.5))),
        "lateral_friction"
    );
}

/// The σ-modification adds `−γ σ (θ̂ − θ̂(0))` to the rate (away from the bounds), and a
/// negative σ is refused.
#[test]
fn leakage_pulls_towards_the_initial_estimate() {
    let truth = terrain(0.1, 0.5);
    let robot = robot(&truth);
    let c = case(&[0.2; 31]);
    let model = robot.reduced(&c.q, &c.w);
    let gain = [1e-2, 2e-2];
    let plain = adaptive(terrain(0.3, 0.7), gain);
    let leaky = plain.clone().with_leakage(50.0).unwrap();
    let state = [0.0, 0.9, 1.1];
    let input = ControlInput {
        robot: &robot,
        q: &c.q,
        model: &model,
        w: &c.w,
        platform: &c.platform,
        arm: &c.arm,
        state: &state,
    };
    let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
    let plain_out = plain.control(&input, &mut a).unwrap();
    let leaky_out = leaky.control(&input, &mut b).unwrap();
    for (i, initial) in [0.3, 0.7].into_iter().enumerate() {
        let expected = -gain[i] * 50.0 * (state[1 + i] - initial);
        let got = b[1 + i] - a[1 + i];
        assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
    }
    assert_eq!(plain_out.u, leaky_out.u);
    assert!(matches!(
        plain.with_leakage(-1.0),
        Err(Error::InvalidParameter {
            name: "leakage",
            ..
        })
    ));
}
