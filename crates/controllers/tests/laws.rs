//! The control laws against what they promise: exact reference derivatives, u3 = 0, and the
//! closed-loop error equations: `M_c* ė + (C_c* + C_K + K_d) e = 0` of the factitious force
//! (docs/model.md, Controllers), and `M_a ė + (C_a + K_d) e = 0` of the rival on a plant that obeys its constraint
//! (docs/rival-controller.md), for the paper's columns and other admissible choices.

use std::sync::Arc;

use mobman_controllers::{
    ArmReference, ArmReferenceLaw, ArtificialConstraint, Circle, ControlInput, ControlOutput,
    Damping, DynamicController, FactitiousForce, JointReference, KinematicController,
    KinematicReference, PlatformTrajectory, PointAhead, Samson, SlotineLi, Unicycle,
};
use mobman_dynamics::{Arm5R, Robot5R};
use nalgebra::{DMatrix, RowVector3, SMatrix, SVector, Vector2};
use proptest::prelude::*;
use rex_model::{
    CoulombTerrain, FactitiousColumns, Matrix5, Matrix5x2, PaperColumns, Platform, PlatformParams,
    Vector5,
};

type Vector7 = SVector<f64, 7>;
type Vector8 = SVector<f64, 8>;
type Vector10 = SVector<f64, 10>;
type Matrix10 = SMatrix<f64, 10, 10>;
type Matrix10x7 = SMatrix<f64, 10, 7>;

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
/// For the rival, `S` then depends on θ and its `Ṡ` term matters.
#[derive(Debug)]
struct StretchedDrifting;

impl StretchedDrifting {
    /// `n`, `G1` and the shares `γ`, `a` with their θ-derivatives.
    fn parts(p: &PlatformParams, theta: f64) -> ([Vector5; 2], [f64; 4]) {
        let (s, c) = theta.sin_cos();
        let n = Vector5::new(-s, c, 0.0, 0.0, 0.0);
        let g1 = Vector5::new(c, s, -1.0 / p.half_width, 2.0 / p.wheel_radius, 0.0);
        ([n, g1], [1.5 + 0.5 * c, -0.5 * s, 0.3 * s, 0.3 * c])
    }
}

impl FactitiousColumns for StretchedDrifting {
    fn g3(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        let ([n, g1], [gamma, _, a, _]) = Self::parts(p, theta);
        n * gamma + g1 * a
    }
    fn g3_dtheta(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        let ([n, g1], [gamma, d_gamma, a, d_a]) = Self::parts(p, theta);
        // ∂n/∂θ = (−cosθ, −sinθ, 0, 0, 0) = −(x, y rows of G1); ∂G1/∂θ = n on the (x, y) rows.
        let dn = Vector5::new(-g1[0], -g1[1], 0.0, 0.0, 0.0);
        n * d_gamma + dn * gamma + g1 * d_a + n * a
    }
    fn b3(&self, p: &PlatformParams, theta: f64) -> Vector5 {
        PaperColumns.b3(p, theta)
    }
}

/// The paper's columns (0) and two other admissible choices.
fn columns(choice: usize) -> Arc<dyn FactitiousColumns> {
    match choice {
        0 => Arc::new(PaperColumns),
        1 => Arc::new(SpinningLateral),
        _ => Arc::new(StretchedDrifting),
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

/// The rival's assumed motions at heading θ, built apart from the law: `q̇ = T_a w_a` on the
/// generalized coordinates with `T_a = blockdiag(G_a, I5)`, where `G_a` solves `A G_a = 0`,
/// `(−sinθ, cosθ, x0, 0, 0) G_a = 0` (`v_y + x0 ω = 0`) and `(r/2) (φ̇1, φ̇2) = (w_a1, w_a2)`.
fn assumed_map(platform: &Platform, x0: f64, theta: f64) -> Matrix10x7 {
    let half_r = 0.5 * platform.params().wheel_radius;
    let mut k = Matrix5::zeros();
    k.fixed_view_mut::<3, 5>(0, 0)
        .copy_from(&constraints(platform, x0, theta).fixed_view::<3, 5>(0, 0));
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

/// `J` of `J q̇ = 0` on the generalized coordinates: the two wheel constraints and the
/// artificial one.
fn constraints(platform: &Platform, x0: f64, theta: f64) -> SMatrix<f64, 3, 10> {
    let (s, c) = theta.sin_cos();
    let mut j = SMatrix::<f64, 3, 10>::zeros();
    j.fixed_view_mut::<2, 5>(0, 0)
        .copy_from(&platform.constraint(theta));
    j.fixed_view_mut::<1, 3>(2, 0)
        .copy_from(&RowVector3::new(-s, c, x0));
    j
}

/// A fixed desired unicycle motion and joint reference for the controllers under test.
fn desired() -> (Unicycle, JointReference<5>) {
    let unicycle = Unicycle {
        x: 1.0,
        y: 0.5,
        theta: 0.3,
        v: 0.8,
        omega: 0.1,
        v_dot: 0.05,
        omega_dot: -0.02,
    };
    let joints = JointReference {
        q: Vector5::repeat(0.2),
        dq: Vector5::repeat(0.1),
        ddq: Vector5::repeat(-0.1),
    };
    (unicycle, joints)
}

/// The rival at generalized coordinates `q` and the constrained motion `q̇ = T_a w_a`, handed
/// to it as the model's own body coordinates and `w`.
fn rival_at(
    robot: &Robot5R,
    q: &Vector10,
    w_a: &Vector7,
    kd: f64,
    x0: f64,
) -> (ControlOutput<5, 8>, KinematicReference, ArmReference<5>) {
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
    let body = Robot5R::body(q.as_slice());
    let model = robot.reduced(&body, &w);
    let body_dq = Robot5R::body(dq.as_slice());
    let scale = 1e-12 * (1.0 + dq.norm());
    assert!(
        (model.dq - body_dq).norm() < scale,
        "w does not give the motion"
    );
    assert!(
        (model.dphi - dq.fixed_rows::<2>(3)).norm() < scale,
        "w does not give the wheel rates"
    );
    let (unicycle, joints) = desired();
    let point = PointAhead::new(Samson::new(1.0, 1.0, 0.387).unwrap(), x0).unwrap();
    let kin = point.reference(&unicycle, &[q[0], q[1], q[2]], &[dq[0], dq[1], dq[2]]);
    let q_r: Vector5 = q.fixed_rows::<5>(5).into_owned();
    let arm =
        SlotineLi::new(1.0)
            .unwrap()
            .reference(&joints, &q_r, &w.fixed_rows::<5>(3).into_owned());
    let ctl = ArtificialConstraint::new(kd, x0).unwrap();
    let input = ControlInput {
        robot,
        q: &body,
        model: &model,
        w: &w,
        platform: &kin,
        arm: &arm,
        state: &[],
    };
    (ctl.control(&input, &mut []).unwrap(), kin, arm)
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
        choice in 0..3usize, kd in 1.0..500.0f64, gain in 0..3usize,
    ) {
        let robot = robot(columns(choice));
        let (q, w) = (Vector8::from(q), Vector8::from(w));
        let model = robot.reduced(&q, &w);
        // K_d = kd I, a diagonal, or κ M_c* (κ = kd / 10 [1/s]), written out independently.
        let diagonal: Vec<f64> = (0..8).map(|i| kd * (1.0 + i as f64)).collect();
        let (damping, k_d) = match gain {
            0 => (Damping::Scalar(kd), DMatrix::identity(8, 8) * kd),
            1 => (Damping::Diagonal(diagonal.clone()), DMatrix::from_diagonal(&nalgebra::DVector::from_vec(diagonal))),
            _ => (Damping::Inertia(kd / 10.0), DMatrix::from_column_slice(8, 8, model.m_c.as_slice()) * (kd / 10.0)),
        };
        let samson = Samson::new(1.0, 1.0, 0.387).unwrap();
        let (unicycle, joints) = desired();
        let platform = samson.reference(&unicycle, &[q[0], q[1], q[2]], &[model.dq[0], model.dq[1], model.dq[2]]);
        let q_r: Vector5 = q.fixed_rows::<5>(3).into_owned();
        let dq_r: Vector5 = w.fixed_rows::<5>(3).into_owned();
        let arm = SlotineLi::new(1.0).unwrap().reference(&joints, &q_r, &dq_r);
        let ctl = FactitiousForce::with_damping(damping).unwrap();
        let mut state_dot = [0.0];
        let out = ctl.control(&ControlInput { robot: &robot, q: &q, model: &model, w: &w, platform: &platform, arm: &arm, state: &[eta3r] }, &mut state_dot).unwrap();
        prop_assert!(out.u[2].abs() < 1e-9 * (1.0 + out.u.norm()), "u3 = {}", out.u[2]);

        // The plant only feels the real inputs.
        let mut force = model.real_input * out.u.fixed_rows::<2>(0);
        force.fixed_rows_mut::<5>(3).copy_from(&out.tau);
        let dw = model.m_c.cholesky().unwrap().solve(&(force - model.c_c * w - model.d_c - model.f_c));
        let mut dw_r = Vector8::zeros();
        dw_r[0] = platform.eta_r_dot[0];
        dw_r[1] = platform.eta_r_dot[1];
        dw_r[2] = state_dot[0];
        dw_r.fixed_rows_mut::<5>(3).copy_from(&arm.ddq_ref);
        let e = w - out.w_r;
        // The spec's error equation, with the C_K the law drops because it vanishes.
        let dense = |m: &nalgebra::SMatrix<f64, 8, 8>| DMatrix::from_column_slice(8, 8, m.as_slice());
        let c_k = robot.reduced_rate(&q, &w).c_k;
        let e_dyn = DMatrix::from_column_slice(8, 1, e.as_slice());
        let residual = dense(&model.m_c) * DMatrix::from_column_slice(8, 1, (dw - dw_r).as_slice())
            + (dense(&model.c_c) + c_k) * &e_dyn + k_d * &e_dyn;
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
        let (out, kin, arm) = rival_at(&robot, &q, &w_a, kd, x0);
        prop_assert_eq!(out.u[2], 0.0);

        let platform = robot.platform();
        let t = assumed_map(platform, x0, q[2]);
        let dq: Vector10 = t * w_a;
        let h = 1e-6;
        let t_dot = (assumed_map(platform, x0, q[2] + h) - assumed_map(platform, x0, q[2] - h)) * (dq[2] / (2.0 * h));
        let j = constraints(platform, x0, q[2]);
        let j_dot_dq = (constraints(platform, x0, q[2] + h) - constraints(platform, x0, q[2] - h)) * dq * (dq[2] / (2.0 * h));
        let full = robot.full(q.as_slice(), dq.as_slice());
        let m = Matrix10::from_column_slice(full.m.as_slice());
        let c = Matrix10::from_column_slice(full.c.as_slice());
        let (d, f) = (Vector10::from_column_slice(full.d.as_slice()), Vector10::from_column_slice(full.f.as_slice()));
        let mut force = Vector10::zeros();
        force[3] = out.u[0];
        force[4] = out.u[1];
        force.fixed_rows_mut::<5>(5).copy_from(&out.tau);
        // M q̈ + C q̇ + D + F = force + Jᵀλ with J q̈ = −J̇ q̇.
        let mut kkt = SMatrix::<f64, 13, 13>::zeros();
        kkt.fixed_view_mut::<10, 10>(0, 0).copy_from(&m);
        kkt.fixed_view_mut::<3, 10>(10, 0).copy_from(&j);
        kkt.fixed_view_mut::<10, 3>(0, 10).copy_from(&j.transpose());
        let mut rhs = SVector::<f64, 13>::zeros();
        rhs.fixed_rows_mut::<10>(0).copy_from(&(force - c * dq - d - f));
        rhs.fixed_rows_mut::<3>(10).copy_from(&(-j_dot_dq));
        let ddq: Vector10 = kkt.lu().solve(&rhs).unwrap().fixed_rows::<10>(0).into_owned();
        let half_r = 0.5 * platform.params().wheel_radius;
        let mut dw_a = Vector7::zeros();
        dw_a[0] = half_r * ddq[3];
        dw_a[1] = half_r * ddq[4];
        dw_a.fixed_rows_mut::<5>(2).copy_from(&ddq.fixed_rows::<5>(5));

        let (mut w_r, mut dw_r) = (Vector7::zeros(), Vector7::zeros());
        w_r.fixed_rows_mut::<2>(0).copy_from(&Vector2::from(kin.eta_r));
        w_r.fixed_rows_mut::<5>(2).copy_from(&arm.dq_ref);
        dw_r.fixed_rows_mut::<2>(0).copy_from(&Vector2::from(kin.eta_r_dot));
        dw_r.fixed_rows_mut::<5>(2).copy_from(&arm.ddq_ref);
        let m_a = t.transpose() * m * t;
        let c_a = t.transpose() * (c * t + m * t_dot);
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
