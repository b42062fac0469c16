//! An external loop, as a robot's or another simulator's would be: it integrates mobman's plant
//! itself and calls [`Controller::step`] at every tick. It gives the simulator's numbers bit for
//! bit, because the simulator's sampled-data mode calls that same step.

mod common;

use common::paper;
use mobman_controllers::{Circle, Command, Damping, FactitiousForce, Limits};
use mobman_ode::{Bdf, OdeSystem, Stepper};
use mobman_sim::{ClosedLoop, LoopError, Noise, Sensing, Simulation, Solver};
use nalgebra::SVector;

/// The plant alone under the command held since the last tick.
struct HeldPlant<'a> {
    closed_loop: ClosedLoop<'a, 5, 8>,
    command: Command<5, 8>,
}

impl OdeSystem for HeldPlant<'_> {
    type Error = LoopError;

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), LoopError> {
        self.closed_loop.evaluate(t, y, 0, Some(&self.command), dy)
    }
}

/// The 1 kHz paper circle with noise and `K_d = 100 M_c*`, limits that bind at the start.
fn sampled(duration: f64) -> Simulation<5, 8> {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.duration = duration;
    sim.sample_period = 1e-3;
    sim.controller.laws.dynamic =
        Box::new(FactitiousForce::with_damping(Damping::Inertia(100.0)).unwrap());
    sim.controller.limits = Limits {
        side_torque: Some(60.0),
        joint_torque: Some(SVector::from([200.0, 150.0, 60.0, 30.0, 5.0])),
        ..Limits::default()
    };
    sim.sensing = Some(Sensing {
        rate: 1000.0,
        noise: Noise {
            position: 0.002,
            heading: 0.002,
            joints: 0.001,
            velocities: 0.0,
        },
        seed: 1,
    });
    sim
}

/// The states and commands at the ticks of a loop outside the simulator.
fn external(sim: &Simulation<5, 8>) -> Vec<(f64, Vec<f64>, Command<5, 8>)> {
    let sensing = sim.sensing.unwrap();
    let period = 1.0 / sensing.rate;
    let closed_loop = ClosedLoop::new(&sim.plant, &sim.controller, true);
    let layout = closed_loop.layout();
    let mut state = sim.controller.initial_state();
    let (mut measured, mut rates) = (Vec::new(), vec![0.0; 10]);
    // What a driver does at a tick: read the state, send the command.
    let mut tick = |k: u64, t: f64, z: &[f64]| {
        sensing.measure(z, layout, k, &mut measured);
        let w = SVector::<f64, 8>::from_column_slice(&measured[10..18]);
        sim.plant.velocity_into(measured[2], &w, &mut rates);
        sim.controller
            .step(&mut state, t, &measured[..10], &rates)
            .unwrap()
    };
    let z0 = sim.initial_state();
    let command = tick(0, 0.0, &z0);
    let mut records = vec![(0.0, z0.clone(), command)];
    let mut plant = HeldPlant {
        closed_loop,
        command,
    };
    let mut solver = Bdf::new(&mut plant, 0.0, &z0, &sim.options()).unwrap();
    for k in 1.. {
        let t = k as f64 * period;
        if t >= sim.duration {
            break;
        }
        solver.set_stop_time(t);
        while solver.t() < t {
            solver.step(&mut plant).unwrap();
        }
        let z = solver.state().to_vec();
        plant.command = tick(k, t, &z);
        solver.restart_warm(&mut plant, t, &z).unwrap();
        records.push((t, z, plant.command));
    }
    records
}

#[test]
fn an_external_loop_gives_the_simulators_numbers_bit_for_bit() {
    let sim = sampled(1.0);
    let mut samples = Vec::new();
    sim.run(|s| samples.push(s.clone())).unwrap();
    let records = external(&sim);
    assert_eq!(records.len(), 1000);
    let mut saturated = 0;
    for (k, (t, z, command)) in records.iter().enumerate() {
        let s = &samples[k];
        assert!(
            (s.t - t).abs() < 1e-12,
            "tick {k}: sample at {} vs {t}",
            s.t
        );
        let q = mobman_dynamics::Robot5R::body(z);
        assert_eq!(s.q, q, "q at tick {k}");
        assert_eq!(s.w.as_slice(), &z[10..18], "w at tick {k}");
        assert_eq!(
            (s.u, s.tau),
            (command.u, command.tau),
            "command at tick {k}"
        );
        saturated += usize::from(command.saturated);
    }
    // The limits bind in the start transient, so the clamping is on the compared path too.
    assert!(
        saturated > 0 && saturated < 1000,
        "{saturated} ticks saturated"
    );
}
