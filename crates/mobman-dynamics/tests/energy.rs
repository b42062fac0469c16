//! Without friction and input the reduced model conserves the total energy.

use std::sync::Arc;

use mobman_dynamics::{Arm5R, Robot5R};
use nalgebra::SVector;
use rex_model::{CoulombTerrain, Platform, PlatformParams};

type Vector8 = SVector<f64, 8>;
type State = (Vector8, Vector8);

fn rhs(robot: &Robot5R, (q, w): &State) -> State {
    let r = robot.reduced(q, w);
    let accel = r
        .m_c
        .cholesky()
        .unwrap()
        .solve(&(-r.c_c * w - r.d_c - r.f_c));
    (r.dq, accel)
}

fn rk4_step(robot: &Robot5R, s: &State, h: f64) -> State {
    let add = |s: &State, k: &State, a: f64| (s.0 + k.0 * a, s.1 + k.1 * a);
    let k1 = rhs(robot, s);
    let k2 = rhs(robot, &add(s, &k1, h / 2.0));
    let k3 = rhs(robot, &add(s, &k2, h / 2.0));
    let k4 = rhs(robot, &add(s, &k3, h));
    let q = s.0 + (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0) * (h / 6.0);
    let w = s.1 + (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1) * (h / 6.0);
    (q, w)
}

#[test]
fn free_motion_without_friction_conserves_energy() {
    let frictionless = CoulombTerrain {
        longitudinal_friction: 0.0,
        lateral_friction: 0.0,
        ..Default::default()
    };
    let platform = Platform::new(PlatformParams::default()).unwrap();
    let robot = Robot5R::new(platform, Arc::new(Arm5R::default()), Arc::new(frictionless));
    let q = Vector8::from_column_slice(&[0.5, -0.5, 0.3, 0.2, 0.6, -0.4, 0.3, 0.1]);
    let w = Vector8::from_column_slice(&[0.3, 0.7, 0.2, 0.5, -0.4, 0.6, 0.3, 1.0]);
    let mut s = (q, w);
    let e0 = robot.energy(&s.0, &s.1);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        s = rk4_step(&robot, &s, 5e-4);
        worst = worst.max((robot.energy(&s.0, &s.1) - e0).abs());
    }
    // The arm swings a lot in this second: the energy moves between kinetic and potential.
    let kinetic_change = (0.5 * (s.1.transpose() * robot.reduced(&s.0, &s.1).m_c * s.1)[(0, 0)]
        - 0.5 * (w.transpose() * robot.reduced(&q, &w).m_c * w)[(0, 0)])
        .abs();
    assert!(
        kinetic_change > 1.0,
        "the motion should exchange energy, got {kinetic_change}"
    );
    assert!(
        worst < 1e-8 * e0.abs().max(1.0),
        "energy drifted by {worst} from {e0}"
    );
}

#[test]
fn friction_takes_energy_out() {
    let robot = Robot5R::default();
    let q = Vector8::from_column_slice(&[0.0, 0.0, 0.3, 0.2, 0.6, -0.4, 0.3, 0.1]);
    let w = Vector8::from_column_slice(&[0.3, 0.7, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let mut s = (q, w);
    let e0 = robot.energy(&s.0, &s.1);
    for _ in 0..200 {
        s = rk4_step(&robot, &s, 1e-4);
    }
    assert!(robot.energy(&s.0, &s.1) < e0);
}
