//! The toy arm and its controller in mobman's closed loop: the paper's platform, terrain and
//! circle with a 2R arm, driven by the factitious-force law wrapped in [`CostTracking`].

use std::sync::Arc;

use mobman_controllers::{Circle, Controller, FactitiousForce, Limits, Samson, SineArm, SlotineLi};
use mobman_dynamics::Robot;
use mobman_sim::{Controllers, Initial, References, Run, Sample, Simulation, Solver};
use nalgebra::SVector;
use rex_model::{CoulombTerrain, Platform, PlatformParams};
use toy_arm::{CostTracking, PlanarArm};

/// The paper's circle (10 m at 0.1 rad/s) from the paper's start (0.5, −0.5) at rest, the
/// joints swinging about an offset.
fn simulation(duration: f64, sample_period: f64) -> Simulation<2, 5> {
    let platform = Platform::new(PlatformParams::default()).unwrap();
    let c = platform.params().half_width;
    let arm = PlanarArm {
        lengths: [0.6, 0.4],
        masses: [3.0, 2.0],
    };
    let plant = Robot::new(platform, Arc::new(arm), Arc::new(CoulombTerrain::default()));
    let references = References {
        platform: Box::new(Circle::new(10.0, 0.1).unwrap()),
        joints: Box::new(SineArm {
            offset: SVector::from([0.3, -0.5]),
            amplitude: SVector::from([0.5, 0.3]),
            frequency: SVector::from([0.5, 0.8]),
        }),
    };
    let laws = Controllers {
        kinematic: Box::new(Samson::new(1.0, 1.0, c).unwrap()),
        arm: Box::new(SlotineLi::new(1.0).unwrap()),
        dynamic: Box::new(CostTracking {
            inner: FactitiousForce::new(300.0).unwrap(),
        }),
    };
    Simulation {
        controller: Controller::new(plant.clone(), references, laws, Limits::default(), duration),
        plant,
        initial: Initial::at_rest(SVector::from([0.5, -0.5, 0.0, 0.0, 0.0])),
        duration,
        solver: Solver::default(),
        sample_period,
        sensing: None,
        advice: Default::default(),
    }
}

fn run(sim: &Simulation<2, 5>) -> Vec<Sample<2, 5>> {
    let mut samples = Vec::new();
    sim.run(|s| samples.push(s.clone())).unwrap();
    samples
}

fn cost(s: &Sample<2, 5>) -> f64 {
    s.controller_state[1]
}

#[test]
fn the_platform_and_the_joints_track_and_the_cost_is_the_integral_of_the_error() {
    let samples = run(&simulation(20.0, 1e-3));
    let last = samples.last().unwrap();
    assert_eq!(last.t, 20.0);

    let position = |s: &Sample<2, 5>| s.platform_errors[0].hypot(s.platform_errors[1]);
    let (start, end) = (position(&samples[0]), position(last));
    assert!(start > 0.5, "the run starts off the circle: {start} m");
    assert!(end < 0.03, "position error after 20 s: {end} m");

    let effort = samples
        .iter()
        .map(|s| s.u.xy().abs().max())
        .fold(0.0, f64::max);
    let max_u3 = samples.iter().map(|s| s.u[2].abs()).fold(0.0, f64::max);
    assert!(
        effort > 1.0,
        "the sides are driven: max |u1|, |u2| = {effort}"
    );
    assert!(max_u3 < 1e-10 * effort, "max |u3| = {max_u3:e}");

    let (e0, e_end) = (samples[0].e_q.norm(), last.e_q.norm());
    assert!(e0 > 0.3, "the joints start off their reference: {e0} rad");
    assert!(e_end < 1e-3 * e0, "joint error {e0} → {e_end} rad");

    // The running cost only grows, up to the integrator's tolerance on the flat stretch after
    // convergence, and is the integral of |w − w_r|² it claims to be.
    assert_eq!(cost(&samples[0]), 0.0);
    let worst_decrease = samples
        .windows(2)
        .map(|p| cost(&p[0]) - cost(&p[1]))
        .fold(0.0, f64::max);
    let tolerance = Solver::DEFAULT_ATOL + Solver::DEFAULT_RTOL * cost(last);
    assert!(
        worst_decrease <= tolerance,
        "the cost decreases by up to {worst_decrease:e}"
    );
    let trapezoid: f64 = samples
        .windows(2)
        .map(|p| 0.5 * (p[1].t - p[0].t) * (p[0].e().norm_squared() + p[1].e().norm_squared()))
        .sum();
    let integrated = cost(last);
    eprintln!(
        "position error {start} → {end} m, joint error {e0} → {e_end} rad, max |u3| {max_u3:e}, \
         cost {integrated} vs trapezoid {trapezoid}, worst decrease {worst_decrease:e}"
    );
    assert!(
        integrated > 0.01,
        "the run starts with a velocity error: cost {integrated}"
    );
    assert!(
        (integrated - trapezoid).abs() < 0.02 * trapezoid,
        "integrated cost {integrated} vs trapezoid {trapezoid}"
    );
}

#[test]
fn a_row_names_the_arm_and_the_controller_state() {
    let sim = simulation(0.5, 0.1);
    let columns = sim.layout().names();
    for name in ["eta3r", "cost", "q1", "q2", "dq2", "e_q2", "tau2", "x_ee"] {
        assert!(
            columns.iter().any(|c| c == name),
            "no column {name} in {columns:?}"
        );
    }
    assert!(!columns.iter().any(|c| c == "q3"), "{columns:?}");

    let samples = run(&sim);
    let mut rows = Vec::new();
    let run: &dyn Run = &sim;
    run.run_rows(&mut |row| rows.push(row.to_vec())).unwrap();
    assert_eq!(rows.len(), samples.len());
    let at = |row: &[f64], name: &str| row[columns.iter().position(|c| c == name).unwrap()];
    for (row, s) in rows.iter().zip(&samples) {
        assert_eq!(row.len(), columns.len());
        assert_eq!(
            [
                at(row, "t"),
                at(row, "q2"),
                at(row, "eta3r"),
                at(row, "cost"),
                at(row, "tau2")
            ],
            [s.t, s.q[4], s.controller_state[0], cost(s), s.tau[1]]
        );
    }
}
