//! Model mismatch, noisy sampled-data control and the rival controller (issue: robustness).

mod common;

use std::sync::Arc;

use common::paper;
use mobman_controllers::{ArtificialConstraint, Circle, Line, PointAhead, Samson};
use mobman_sim::{Advice, Noise, Sample, Sensing, Simulation, Solver};

fn run(sim: &Simulation<5, 8>) -> Vec<Sample<5, 8>> {
    let mut samples = Vec::new();
    sim.run(|s| samples.push(s.clone())).unwrap();
    samples
}

fn circle(duration: f64) -> Simulation<5, 8> {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.duration = duration;
    sim
}

#[test]
fn a_controller_model_equal_to_the_plant_changes_nothing() {
    let nominal = circle(10.0);
    let mut mirrored = circle(10.0);
    // A robot of its own: the same description, not the plant's objects.
    let plant = &mirrored.plant;
    mirrored.controller.model = mobman_dynamics::Robot::new(
        plant.platform().clone(),
        Arc::new(mobman_dynamics::Arm5R::default()),
        Arc::new(rex_model::CoulombTerrain::default()),
    );
    assert!(!mirrored.controller.model.is(plant));
    assert_eq!(run(&nominal), run(&mirrored));
}

#[test]
fn zero_noise_is_no_noise_and_noise_is_reproducible() {
    let sensing = |noise, seed| {
        Some(Sensing {
            rate: 20_000.0,
            noise,
            seed,
        })
    };
    let mut exact = circle(0.5);
    exact.sensing = sensing(Noise::default(), 0);
    let mut zero = circle(0.5);
    zero.sensing = sensing(
        Noise {
            position: 0.0,
            heading: 0.0,
            joints: 0.0,
            velocities: 0.0,
        },
        99,
    );
    assert_eq!(run(&exact), run(&zero));
    let noisy = Noise {
        position: 0.01,
        heading: 0.01,
        joints: 0.001,
        velocities: 0.001,
    };
    let mut a = circle(0.5);
    a.sensing = sensing(noisy, 5);
    let mut b = circle(0.5);
    b.sensing = sensing(noisy, 5);
    let (a, b) = (run(&a), run(&b));
    assert_eq!(a, b);
    assert_ne!(a, run(&exact));
}

#[test]
fn the_sampled_controller_converges_to_the_continuous_one() {
    let reference = run(&circle(1.0));
    let mut previous = f64::INFINITY;
    for rate in [25_000.0, 50_000.0, 100_000.0] {
        let mut sim = circle(1.0);
        sim.sensing = Some(Sensing {
            rate,
            noise: Noise::default(),
            seed: 0,
        });
        let samples = run(&sim);
        let gap = samples
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a.q - b.q).amax())
            .fold(0.0, f64::max);
        // Measured: 2.1e-4, 1.2e-4, 4.7e-5 — first order in the hold time once well above
        // the stability limit (~10 kHz for K_d = 300 on the gripper's roll inertia).
        assert!(
            gap < previous,
            "rate {rate}: gap {gap:e} after {previous:e}"
        );
        previous = gap;
    }
    assert!(previous < 1e-4, "gap at 100 kHz {previous:e}");
}

/// The message of a blow-up states its cause and state, with the builder's advice on a
/// blow-up between them (a scenario's words, tests of mobman-scenario) and no other.
#[test]
fn a_sampled_controller_below_the_stiffness_limit_diverges_and_says_so() {
    let mut sim = circle(1.0);
    sim.sensing = Some(Sensing {
        rate: 1000.0,
        noise: Noise::default(),
        seed: 0,
    });
    let plain = sim.run(|_| {}).unwrap_err().to_string();
    assert!(plain.starts_with("diverged at t ="), "{plain}");
    let (cause, state) = plain.split_once(" (q = [").expect("the state is shown");
    assert!(
        cause.contains("beyond 1e8") && !cause.contains('`'),
        "{plain}"
    );
    sim.advice = Advice {
        blow_up: " (lower the gain)".into(),
        step_collapse: "; loosen the tolerances".into(),
    };
    let advised = sim.run(|_| {}).unwrap_err().to_string();
    assert_eq!(advised, format!("{cause} (lower the gain) (q = [{state}"));
}

fn rival(sim: &mut Simulation<5, 8>, x0: f64) {
    let c = sim.plant.platform().params().half_width;
    sim.controller.laws.kinematic =
        Box::new(PointAhead::new(Samson::new(1.0, 1.0, c).unwrap(), x0).unwrap());
    sim.controller.laws.dynamic = Box::new(ArtificialConstraint::new(300.0, x0).unwrap());
}

#[test]
fn the_rival_controller_tracks_a_line_and_a_circle() {
    // On the line it converges where friction is smooth (ε = 0.1 m/s); with the default
    // ε = 0.01 it settles into a lateral limit cycle of ±0.3 m (docs/studies.md).
    let mut line = paper(Box::new(Line::new(1.0).unwrap()), Solver::default());
    line.duration = 30.0;
    let terrain = rex_model::CoulombTerrain {
        sign_smoothing: 0.1,
        ..Default::default()
    };
    line.plant = mobman_dynamics::Robot5R::new(
        line.plant.platform().clone(),
        std::sync::Arc::new(mobman_dynamics::Arm5R::default()),
        std::sync::Arc::new(terrain),
    );
    // The controller on the plant's own model, as before the plant was changed.
    line.controller.model = line.plant.clone();
    rival(&mut line, 0.0);
    let samples = run(&line);
    let last = samples.last().unwrap();
    let error = last.platform_errors[0].hypot(last.platform_errors[1]);
    assert!(
        error < 1e-3,
        "line: final error of the tracked point {error}"
    );
    assert!(last.u[2] == 0.0);

    let mut circle = circle(60.0);
    rival(&mut circle, 0.2);
    let samples = run(&circle);
    let late = samples.iter().filter(|s| s.t > 30.0);
    let worst = late
        .map(|s| s.platform_errors[0].hypot(s.platform_errors[1]))
        .fold(0.0, f64::max);
    // Measured 0.127 m (the factitious force: 0.026 m on the same run).
    assert!(
        worst < 0.2,
        "circle: error of the tracked point after 30 s up to {worst}"
    );
}
