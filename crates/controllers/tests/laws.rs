//! The control laws against what they promise: exact reference derivatives, u3 = 0, and the
//! closed-loop error equations: `M_c* ė + (C_c* + C_K + K_d) e = 0` of the factitious force
//! (spec §6), and `M_a ė + (C_a + K_d) e = 0` of the rival on a plant that obeys its constraint
//! (docs/rival-controller.md), for the paper's columns and another admissible choice.

use std::sync::Arc;

use mobman_controllers::{
    ArmReference, ArtificialConstraint, Circle, ControlInput, ControlOutput, DynamicController,
    FactitiousForce, JointReference, KinematicController, KinematicReference, PlatformTrajectory,
    PointAhead, Samson, SlotineLi, Unicycle,
};
use mobman_dynamics::{Matrix10, Robot, Vector8, Vector10};
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use rex_model::{
    FactitiousColumns, Matrix5, Matrix5x2, PaperColumns, Platform, PlatformParams, Vector5,
};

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

/// An admissible choice whose lateral share `γ` and longitudinal share vary with the heading:
/// `G3 = γ(θ) n + a(θ) G1` with `n = (−sinθ, cosθ, 0, 0, 0)`, `γ = 1.5 + 0.5 cosθ`, `a = 0.3 sinθ`.
#[derive(Debug)]
struct StretchedDrifting;

impl FactitiousColumns for StretchedDrifting {
    fn g3(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        let (gamma, a) = (1.5 + 0.5 * c, 0.3 * s);
        let g1 = Vector5::new(c, s, -1.0 / p.half_width, 2.0 / p.wheel_radius, 0.0);
        Vector5::new(-s, c, 0.0, 0.0, 0.0) * gamma + g1 * a
    }
    fn g3_dtheta(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        let (gamma, dgamma, a, da) = (1.5 + 0.5 * c, -0.5 * s, 0.3 * s, 0.3 * c);
        let g1 = Vector5::new(c, s, -1.0 / p.half_width, 2.0 / p.wheel_radius, 0.0);
        let (n, dn, dg1) = (
            Vector5::new(-s, c, 0.0, 0.0, 0.0),
            Vector5::new(-c, -s, 0.0, 0.0, 0.0),
            Vector5::new(-s, c, 0.0, 0.0, 0.0),
        );
        n * dgamma + dn * gamma + g1 * da + dg1 * a
    }
    fn b3(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        PaperColumns.b3(p, theta)
    }
}

fn robot(columns: Arc<dyn FactitiousColumns>) -> Robot {
    let platform = Platform::with_columns(PlatformParams::default(), columns).unwrap();
    Robot::new(platform, Default::default(), Default::default()).unwrap()
}

type Vector7 = SVector<f64, 7>;
type Matrix10x7 = SMatrix<f64, 10, 7>;

/// The rival's assumed motions at heading θ, built apart from the law: `q̇ = T_a w_a` with
/// `T_a = blockdiag(G_a, I5)`, where `G_a` solves `A G_a = 0`, `(−sinθ, cosθ, x0, 0, 0) G_a = 0`
/// (`v_y + x0 ω = 0`) and `(r/2) (φ̇1, φ̇2) = (w_a1, w_a2)`.
fn assumed_map(platform: &Platform, x0: f64, theta: f64) -> Matrix10x7 {
    let (s, c) = theta.sin_cos();
    let half_r = 0.5 * platform.params().wheel_radius;
    let mut k = Matrix5::zeros();
    k.fixed_view_mut::<2, 5>(0, 0)
        .copy_from(&platform.constraint(theta));
    k.fixed_view_mut::<1, 3>(2, 0)
        .copy_from(&nalgebra::RowVector3::new(-s, c, x0));
    k[(3, 3)] = half_r;
    k[(4, 4)] = half_r;
    let mut rhs = Matrix5x2::zeros();
    rhs[(3, 0)] = 1.0;
    rhs[(4, 1)] = 1.0;
    let mut t = Matrix10x7::zeros();
    t.fixed_view_mut::<5, 2>(0, 0)
        .copy_from(&k.lu().solve(&rhs).unwrap());
    t.fixed_view_mut::<5, 5>(5, 2).fill_with_identity();
    t
}

/// The rival at the constrained motion `q̇ = T_a w_a`, handed to it as the platform's own `w`.
fn rival_at(
    robot: &Robot,
    q: &Vector10,
    w_a: &Vector7,
    kd: f64,
    x0: f64,
) -> (ControlOutput, KinematicReference, ArmReference, Vector8) {
    let platform = robot.platform();
    let dq: Vector10 = assumed_map(platform, x0, q[2]) * w_a;
    let g = platform.kinematics(q[2]);
    let eta = (g.transpose() * g)
        .lu()
        .solve(&(g.transpose() * dq.fixed_rows::<5>(0)))
        .unwrap();
    let mut w = Vector8::zeros();
    w.fixed_rows_mut::<3>(0).copy_from(&eta);
    w.fixed_rows_mut::<5>(3).copy_from(&w_a.fixed_rows::<5>(2));
    let model = robot.reduced(q, &w);
    assert!(
        (model.dq - dq).norm() < 1e-12 * (1.0 + dq.norm()),
        "w does not give the motion"
    );
    let desired = Unicycle {
        x: 1.0,
        y: 0.5,
        theta: 0.3,
        v: 0.8,
        omega: 0.1,
        v_dot: 0.05,
        omega_dot: -0.02,
    };
    let point = PointAhead::new(Samson::new(1.0, 1.0, 0.387).unwrap(), x0).unwrap();
    let kin = point.reference(&desired, &[q[0], q[1], q[2]], &[dq[0], dq[1], dq[2]]);
    let joints = JointReference {
        q: Vector5::repeat(0.2),
        dq: Vector5::repeat(0.1),
        ddq: Vector5::repeat(-0.1),
    };
    let q_r: Vector5 = q.fixed_rows::<5>(5).into_owned();
    let arm =
        SlotineLi::new(1.0)
            .unwrap()
            .reference(&joints, &q_r, &w.fixed_rows::<5>(3).into_owned());
    let ctl = ArtificialConstraint::new(kd, x0).unwrap();
    let input = ControlInput {
        robot,
        q,
        model: &model,
        w: &w,
        platform: &kin,
        arm: &arm,
        state: 0.0,
    };
    (ctl.control(&input).unwrap(), kin, arm, w)
}

/// The paper's columns (0) and two other admissible choices.
fn columns(choice: usize) -> Arc<dyn FactitiousColumns> {
    match choice {
        0 => Arc::new(PaperColumns),
        1 => Arc::new(SpinningLateral),
        _ => Arc::new(StretchedDrifting),
    }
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
        q in array::<10>(-2.0..2.0), w in array::<8>(-1.0..1.0), eta3r in -0.5..0.5f64,
        paper in any::<bool>(), kd in 1.0..500.0f64,
    ) {
        let columns: Arc<dyn FactitiousColumns> = if paper { Arc::new(PaperColumns) } else { Arc::new(SpinningLateral) };
        let robot = robot(columns);
        let (q, w) = (Vector10::from(q), Vector8::from(w));
        let model = robot.reduced(&q, &w);
        let samson = Samson::new(1.0, 1.0, 0.387).unwrap();
        let desired = Unicycle { x: 1.0, y: 0.5, theta: 0.3, v: 0.8, omega: 0.1, v_dot: 0.05, omega_dot: -0.02 };
        let platform = samson.reference(&desired, &[q[0], q[1], q[2]], &[model.dq[0], model.dq[1], model.dq[2]]);
        let joints = JointReference { q: Vector5::repeat(0.2), dq: Vector5::repeat(0.1), ddq: Vector5::repeat(-0.1) };
        let q_r: Vector5 = q.fixed_rows::<5>(5).into_owned();
        let dq_r: Vector5 = w.fixed_rows::<5>(3).into_owned();
        let arm = SlotineLi::new(1.0).unwrap().reference(&joints, &q_r, &dq_r);
        let ctl = FactitiousForce::new(kd).unwrap();
        let out = ctl.control(&ControlInput { robot: &robot, q: &q, model: &model, w: &w, platform: &platform, arm: &arm, state: eta3r }).unwrap();
        prop_assert!(out.u[2].abs() < 1e-9 * (1.0 + out.u.norm()), "u3 = {}", out.u[2]);

        // The plant only feels the real inputs.
        let mut force = model.real_input * out.u.fixed_rows::<2>(0);
        force.fixed_rows_mut::<5>(3).copy_from(&out.tau);
        let dw = model.m_c.cholesky().unwrap().solve(&(force - model.c_c * w - model.d_c - model.f_c));
        let mut dw_r = Vector8::zeros();
        dw_r[0] = platform.eta_r_dot[0];
        dw_r[1] = platform.eta_r_dot[1];
        dw_r[2] = out.state_dot;
        dw_r.fixed_rows_mut::<5>(3).copy_from(&arm.ddq_ref);
        let e = w - out.w_r;
        // The spec's error equation, with the C_K the law drops because it vanishes.
        let c_k = robot.reduced_rate(&q, &w).c_k;
        let residual = model.m_c * (dw - dw_r) + (model.c_c + c_k) * e + kd * e;
        prop_assert!(residual.norm() < 1e-8 * (1.0 + force.norm()), "residual {residual}");
    }

    /// On a plant that obeys `v_y + x0 ω = 0` (an ideal lateral reaction, through Lagrange
    /// multipliers on the full model), the rival's error obeys its design equation, whatever
    /// the factitious columns of the model it is handed.
    #[test]
    fn the_rival_obeys_its_error_equation_on_its_constraint(
        q in array::<10>(-2.0..2.0), w_a in array::<7>(-1.0..1.0), x0 in -0.3..0.3f64,
        choice in 0..3usize, kd in 1.0..500.0f64,
    ) {
        let robot = robot(columns(choice));
        let (q, w_a) = (Vector10::from(q), Vector7::from(w_a));
        let (out, kin, arm, _) = rival_at(&robot, &q, &w_a, kd, x0);
        prop_assert_eq!(out.u[2], 0.0);

        let platform = robot.platform();
        let t = assumed_map(platform, x0, q[2]);
        let dq: Vector10 = t * w_a;
        let h = 1e-6;
        let t_dot = (assumed_map(platform, x0, q[2] + h) - assumed_map(platform, x0, q[2] - h)) * (dq[2] / (2.0 * h));
        // J q̇ = 0: the two wheel constraints and the artificial one, on the full coordinates.
        let j = |theta: f64| {
            let (s, c) = theta.sin_cos();
            let mut j = SMatrix::<f64, 3, 10>::zeros();
            j.fixed_view_mut::<2, 5>(0, 0).copy_from(&platform.constraint(theta));
            j.fixed_view_mut::<1, 3>(2, 0).copy_from(&nalgebra::RowVector3::new(-s, c, x0));
            j
        };
        let j_dot_dq = (j(q[2] + h) - j(q[2] - h)) * dq * (dq[2] / (2.0 * h));
        let full = robot.full(&q, &dq);
        let mut force = Vector10::zeros();
        force[3] = out.u[0];
        force[4] = out.u[1];
        force.fixed_rows_mut::<5>(5).copy_from(&out.tau);
        let mut kkt = SMatrix::<f64, 13, 13>::zeros();
        kkt.fixed_view_mut::<10, 10>(0, 0).copy_from(&full.m);
        kkt.fixed_view_mut::<3, 10>(10, 0).copy_from(&j(q[2]));
        kkt.fixed_view_mut::<10, 3>(0, 10).copy_from(&j(q[2]).transpose());
        let mut rhs = SVector::<f64, 13>::zeros();
        rhs.fixed_rows_mut::<10>(0).copy_from(&(force - full.c * dq - full.d - full.f));
        rhs.fixed_rows_mut::<3>(10).copy_from(&(-j_dot_dq));
        let ddq: Vector10 = kkt.lu().solve(&rhs).unwrap().fixed_rows::<10>(0).into_owned();
        let half_r = 0.5 * platform.params().wheel_radius;
        let mut dw_a = Vector7::zeros();
        dw_a[0] = half_r * ddq[3];
        dw_a[1] = half_r * ddq[4];
        dw_a.fixed_rows_mut::<5>(2).copy_from(&ddq.fixed_rows::<5>(5));

        let (mut w_r, mut dw_r) = (Vector7::zeros(), Vector7::zeros());
        w_r.fixed_rows_mut::<2>(0).copy_from(&nalgebra::Vector2::from(kin.eta_r));
        w_r.fixed_rows_mut::<5>(2).copy_from(&arm.dq_ref);
        dw_r.fixed_rows_mut::<2>(0).copy_from(&nalgebra::Vector2::from(kin.eta_r_dot));
        dw_r.fixed_rows_mut::<5>(2).copy_from(&arm.ddq_ref);
        let m: Matrix10 = full.m;
        let m_a = t.transpose() * m * t;
        let c_a = t.transpose() * (full.c * t + m * t_dot);
        let e = w_a - w_r;
        let residual = m_a * (dw_a - dw_r) + c_a * e + kd * e;
        prop_assert!(residual.norm() < 1e-7 * (1.0 + force.norm()), "residual {residual}");

        // The reference it reports is the assumed reference motion, in the model's own η.
        let reported = platform.velocity(q[2], &out.w_r.fixed_rows::<3>(0).into_owned());
        let assumed = t.fixed_view::<5, 7>(0, 0) * w_r;
        prop_assert!((reported - assumed).norm() < 1e-9 * (1.0 + assumed.norm()), "{reported} vs {assumed}");
        prop_assert_eq!(out.w_r.fixed_rows::<5>(3).into_owned(), arm.dq_ref);
    }

    /// The rival reads the physical motion only: at one state, the paper's columns and another
    /// admissible choice give it the same torques.
    #[test]
    fn the_rival_does_not_depend_on_the_factitious_columns(
        q in array::<10>(-2.0..2.0), w_a in array::<7>(-1.0..1.0), x0 in -0.3..0.3f64,
        choice in 1..3usize, kd in 1.0..500.0f64,
    ) {
        let (q, w_a) = (Vector10::from(q), Vector7::from(w_a));
        let (paper, ..) = rival_at(&robot(columns(0)), &q, &w_a, kd, x0);
        let (other, ..) = rival_at(&robot(columns(choice)), &q, &w_a, kd, x0);
        let scale = 1.0 + paper.u.norm() + paper.tau.norm();
        prop_assert!((paper.u - other.u).norm() < 1e-9 * scale, "u {} vs {}", paper.u, other.u);
        prop_assert!((paper.tau - other.tau).norm() < 1e-9 * scale, "τ {} vs {}", paper.tau, other.tau);
    }
}
