//! The control laws against what they promise: exact reference derivatives, u3 = 0, and the
//! closed-loop error equation `M_c* ė + (C_c* + C_K + K_d) e = 0` (spec §6).

use std::sync::Arc;

use mobman_controllers::{
    ArmReferenceLaw, Circle, ControlInput, DynamicController, FactitiousForce, JointReference,
    KinematicController, PlatformTrajectory, Samson, SlotineLi, Unicycle,
};
use mobman_dynamics::{Arm5R, Robot5R};
use nalgebra::{DMatrix, SVector};
use proptest::prelude::*;
use rex_model::{
    CoulombTerrain, FactitiousColumns, PaperColumns, Platform, PlatformParams, Vector5,
};

type Vector8 = SVector<f64, 8>;

/// An admissible choice other than the paper's: lateral slip combined with a spin.
#[derive(Debug)]
struct SpinningLateral;

impl FactitiousColumns for SpinningLateral {
    fn g3(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        let k = p.half_width / p.wheel_radius;
        Vector5::new(-s, c, 0.5, -0.5 * k, 0.5 * k)
    }
    fn g3_dtheta(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        Vector5::new(-c, -s, 0.0, 0.0, 0.0)
    }
    fn b3(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        Vector5::new(s + 0.3 * c, 0.3 * s - c, 0.2, 0.0, 0.0)
    }
}

fn robot(columns: Arc<dyn FactitiousColumns>) -> Robot5R {
    let platform = Platform::with_columns(PlatformParams::default(), columns).unwrap();
    Robot5R::new(
        platform,
        Arc::new(Arm5R::default()),
        Arc::new(CoulombTerrain::default()),
    )
}

fn array<const N: usize>(range: std::ops::Range<f64>) -> impl Strategy<Value = [f64; N]> {
    prop::array::uniform(range)
}

proptest! {
    /// η̇_r of Samson's law is the time derivative of η_r along the motion.
    #[test]
    fn samson_rates_are_exact(
        pose in array::<3>(-2.0..2.0), vel in array::<3>(-1.0..1.0), t in 0.0..50.0f64,
        k in array::<2>(0.2..3.0),
    ) {
        let samson = Samson::new(k[0], k[1], 0.387).unwrap();
        let circle = Circle::new(3.0, 0.3).unwrap();
        let at = |h: f64| {
            let p = [pose[0] + h * vel[0], pose[1] + h * vel[1], pose[2] + h * vel[2]];
            samson.reference(&circle.desired(t + h, 0), &p, &vel)
        };
        let h = 1e-6;
        let (a, b, mid) = (at(-h), at(h), at(0.0));
        for i in 0..2 {
            let fd = (b.eta_r[i] - a.eta_r[i]) / (2.0 * h);
            prop_assert!((fd - mid.eta_r_dot[i]).abs() < 1e-6 * (1.0 + fd.abs()), "η̇{}r: {fd} vs {}", i + 1, mid.eta_r_dot[i]);
        }
    }

    #[test]
    fn the_closed_loop_obeys_the_error_equation(
        q in array::<8>(-2.0..2.0), w in array::<8>(-1.0..1.0), eta3r in -0.5..0.5f64,
        paper in any::<bool>(), kd in 1.0..500.0f64,
    ) {
        let columns: Arc<dyn FactitiousColumns> = if paper { Arc::new(PaperColumns) } else { Arc::new(SpinningLateral) };
        let robot = robot(columns);
        let (q, w) = (Vector8::from(q), Vector8::from(w));
        let model = robot.reduced(&q, &w);
        let samson = Samson::new(1.0, 1.0, 0.387).unwrap();
        let desired = Unicycle { x: 1.0, y: 0.5, theta: 0.3, v: 0.8, omega: 0.1, v_dot: 0.05, omega_dot: -0.02 };
        let platform = samson.reference(&desired, &[q[0], q[1], q[2]], &[model.dq[0], model.dq[1], model.dq[2]]);
        let joints = JointReference { q: Vector5::repeat(0.2), dq: Vector5::repeat(0.1), ddq: Vector5::repeat(-0.1) };
        let q_r: Vector5 = q.fixed_rows::<5>(3).into_owned();
        let dq_r: Vector5 = w.fixed_rows::<5>(3).into_owned();
        let arm = SlotineLi::new(1.0).unwrap().reference(&joints, &q_r, &dq_r);
        let ctl = FactitiousForce::new(kd).unwrap();
        let out = ctl.control(&ControlInput { robot: &robot, q: &q, model: &model, w: &w, platform: &platform, arm: &arm, state: &[eta3r] }).unwrap();
        prop_assert!(out.u[2].abs() < 1e-9 * (1.0 + out.u.norm()), "u3 = {}", out.u[2]);

        // The plant only feels the real inputs.
        let mut force = model.real_input * out.u.fixed_rows::<2>(0);
        force.fixed_rows_mut::<5>(3).copy_from(&out.tau);
        let dw = model.m_c.cholesky().unwrap().solve(&(force - model.c_c * w - model.d_c - model.f_c));
        let mut dw_r = Vector8::zeros();
        dw_r[0] = platform.eta_r_dot[0];
        dw_r[1] = platform.eta_r_dot[1];
        dw_r[2] = out.state_dot[0];
        dw_r.fixed_rows_mut::<5>(3).copy_from(&arm.ddq_ref);
        let e = w - out.w_r;
        // The spec's error equation, with the C_K the law drops because it vanishes.
        let dense = |m: &nalgebra::SMatrix<f64, 8, 8>| DMatrix::from_column_slice(8, 8, m.as_slice());
        let c_k = robot.reduced_rate(&q, &w).c_k;
        let e_dyn = DMatrix::from_column_slice(8, 1, e.as_slice());
        let residual = dense(&model.m_c) * DMatrix::from_column_slice(8, 1, (dw - dw_r).as_slice())
            + (dense(&model.c_c) + c_k) * &e_dyn + kd * &e_dyn;
        prop_assert!(residual.norm() < 1e-8 * (1.0 + force.norm()), "residual {residual}");
    }
}
