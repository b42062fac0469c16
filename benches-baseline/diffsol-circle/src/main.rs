//! The paper circle (60 s, 6001 samples at 100 Hz) integrated by mobman's own BDF and by
//! diffsol 0.19's BDF, TR-BDF2 and ESDIRK34, on the same right-hand side
//! (`ClosedLoop::evaluate`), the same tolerances and the same Newton tolerance.
//!
//! Prints, for each integrator: the median wall time of `ROUNDS` runs (the integrators take
//! turns, so that a slow spell of the shared machine hits all of them alike), the work counters,
//! and the largest absolute error of x, y, θ and q1..q5 against the LSODA reference the sim tests
//! use (rtol 1e-9, 61 rows at 1 s). Run with `cargo run --release`.

#[path = "../../../crates/sim/tests/common/mod.rs"]
mod common;

use std::cell::{Cell, RefCell};
use std::ops::ControlFlow;
use std::time::Instant;

use diffsol::{
    DiffsolError, NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations, OdeSolverMethod,
    VectorCommon, ode_solver::OdeSolverStatistics,
};
use mobman_controllers::Circle;
use mobman_sim::ode::{self, AdaptiveOptions, OdeSystem, Tolerances, finite_difference_jacobian};
use mobman_sim::{ClosedLoop, LoopError, Simulation, Solver, State};
use nalgebra::SMatrix;

/// Timed runs of each integrator.
const ROUNDS: usize = 61;
/// mobman's Newton tolerance (`Simulation::options`), in units of the error tolerance; diffsol's
/// `nonlinear_solver_tolerance` is the same quantity (`η · ‖Δ‖ < tol`, weighted RMS norm).
const NEWTON_TOL: f64 = 0.03;
/// mobman's (and this comparison's) default tolerances.
const DEFAULTS: Tolerances = Tolerances::new(Solver::DEFAULT_RTOL, Solver::DEFAULT_ATOL);
/// The reference the sim tests compare with (`crates/sim/tests/paper.rs`).
const REFERENCE: &str = include_str!("../../../crates/sim/tests/data/paper-circle-reference.csv");
/// Reference columns compared, with their index in the state `z = (q, w, η3r)`.
const COMPARED: [(&str, usize); 8] = [
    ("x", 0),
    ("y", 1),
    ("theta", 2),
    ("q1", 5),
    ("q2", 6),
    ("q3", 7),
    ("q4", 8),
    ("q5", 9),
];

/// The closed loop on its only smooth piece (the circle has no discontinuity), counting calls.
struct Loop<'a> {
    closed_loop: &'a ClosedLoop<'a>,
    calls: &'a Cell<usize>,
}

impl OdeSystem<19> for Loop<'_> {
    type Error = LoopError;

    fn rhs(&mut self, t: f64, z: &State) -> Result<State, LoopError> {
        self.calls.set(self.calls.get() + 1);
        Ok(self.closed_loop.evaluate(t, z, 0, None)?.1)
    }
}

/// What one run did.
#[derive(Clone, Debug, Default)]
struct Work {
    steps: usize,
    rejected: usize,
    /// Right-hand side calls of the integrator itself.
    rhs: usize,
    /// Right-hand side calls for the finite-difference Jacobians.
    rhs_jacobian: usize,
    jacobians: usize,
    /// LU factorizations of the Newton matrix.
    lu: usize,
    newton_iterations: Option<usize>,
}

/// mobman's BDF with the options `Simulation::run` uses for `Solver::default()` (Newton
/// tolerance `NEWTON_TOL`, largest step `Solver::DEFAULT_MAX_STEP`) or others.
fn ours(
    sim: &Simulation,
    times: &[f64],
    tol: Tolerances,
    newton_tol: f64,
    max_step: f64,
) -> (Vec<State>, Work) {
    let closed_loop = sim.closed_loop();
    let calls = Cell::new(0);
    let mut sys = Loop {
        closed_loop: &closed_loop,
        calls: &calls,
    };
    let opts = AdaptiveOptions {
        max_step,
        newton_tol: Some(newton_tol),
        ..AdaptiveOptions::new(tol)
    };
    let mut samples = Vec::with_capacity(times.len());
    let (_, stats) = ode::bdf(
        &mut sys,
        0.0,
        sim.initial,
        sim.duration,
        times,
        &opts,
        |_, z| {
            samples.push(*z);
            ControlFlow::Continue(())
        },
    )
    .expect("mobman's BDF integrates the paper circle");
    let work = Work {
        steps: stats.steps,
        rejected: stats.rejected,
        rhs: stats.rhs_evals,
        rhs_jacobian: calls.get() - stats.rhs_evals,
        jacobians: stats.jacobian_evals,
        lu: stats.lu_decompositions,
        newton_iterations: None,
    };
    (samples, work)
}

#[derive(Clone, Copy, Debug)]
enum Method {
    Bdf,
    TrBdf2,
    Esdirk34,
}

/// diffsol on the same loop: the right-hand side, and a Jacobian-vector product from the dense
/// forward-difference Jacobian mobman's BDF uses (computed once per point and kept: diffsol
/// assembles its dense Jacobian from 19 products at the same point).
fn diffsol(sim: &Simulation, times: &[f64], method: Method, newton_tol: f64) -> (Vec<State>, Work) {
    let closed_loop = sim.closed_loop();
    let calls = Cell::new(0);
    let jacobian_calls = Cell::new(0);
    let jacobians = Cell::new(0);
    let kept: RefCell<Option<(f64, State, SMatrix<f64, 19, 19>)>> = RefCell::new(None);
    let rhs = |x: &[f64], _p: &[f64], t: f64, y: &mut [f64]| {
        calls.set(calls.get() + 1);
        let z = State::from_column_slice(x);
        let (_, dz) = closed_loop
            .evaluate(t, &z, 0, None)
            .expect("the loop evaluates on the paper circle");
        y.copy_from_slice(dz.as_slice());
    };
    let jvp = |x: &[f64], _p: &[f64], t: f64, v: &[f64], y: &mut [f64]| {
        let z = State::from_column_slice(x);
        let mut kept = kept.borrow_mut();
        if !kept
            .as_ref()
            .is_some_and(|(kt, kz, _)| *kt == t && *kz == z)
        {
            jacobians.set(jacobians.get() + 1);
            let mut sys = Loop {
                closed_loop: &closed_loop,
                calls: &jacobian_calls,
            };
            let f = sys.rhs(t, &z).expect("the loop evaluates");
            let jac = finite_difference_jacobian(&mut sys, t, &z, &f).expect("the loop evaluates");
            *kept = Some((t, z, jac));
        }
        let jac = &kept.as_ref().unwrap().2;
        y.copy_from_slice((jac * State::from_column_slice(v)).as_slice());
    };
    let initial = sim.initial;
    let mut problem = OdeBuilder::<NalgebraMat<f64>>::new()
        .rtol(Solver::DEFAULT_RTOL)
        .atol([Solver::DEFAULT_ATOL])
        .rhs_implicit(rhs, jvp)
        .init(move |_p, _t, y| y.copy_from_slice(initial.as_slice()), 19)
        .build()
        .expect("the problem builds");
    problem.ode_options.nonlinear_solver_tolerance = newton_tol;
    problem.ode_options.max_number_timesteps = 100_000;
    let (samples, stats) = match method {
        Method::Bdf => drive(problem.bdf::<NalgebraLU<f64>>(), sim.duration, times),
        Method::TrBdf2 => drive(problem.tr_bdf2::<NalgebraLU<f64>>(), sim.duration, times),
        Method::Esdirk34 => drive(problem.esdirk34::<NalgebraLU<f64>>(), sim.duration, times),
    };
    let work = Work {
        steps: stats.number_of_steps,
        rejected: stats.number_of_error_test_failures + stats.number_of_nonlinear_solver_fails,
        rhs: calls.get(),
        rhs_jacobian: jacobian_calls.get(),
        jacobians: jacobians.get(),
        lu: stats.number_of_linear_solver_setups,
        newton_iterations: Some(stats.number_of_nonlinear_solver_iterations),
    };
    (samples, work)
}

/// Steps to `t_end` (a stop time, so the last step ends there), interpolating every sample.
fn drive<'a, Eqn, S>(
    solver: Result<S, DiffsolError>,
    t_end: f64,
    times: &[f64],
) -> (Vec<State>, OdeSolverStatistics)
where
    Eqn: OdeEquations<T = f64, V = NalgebraVec<f64>> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    let mut solver = solver.expect("the solver starts");
    solver.set_stop_time(t_end).expect("the stop time is ahead");
    let mut y = solver.state().y.clone();
    let mut samples = Vec::with_capacity(times.len());
    for &t in times {
        while solver.state().t < t {
            solver.step().expect("diffsol steps on the paper circle");
        }
        solver
            .interpolate_inplace(t, &mut y)
            .expect("t is in the last step");
        samples.push(State::from_column_slice(y.inner().as_slice()));
    }
    (samples, solver.get_statistics().clone())
}

/// Largest absolute error of each compared column against the reference.
fn errors(samples: &[State]) -> [f64; COMPARED.len()] {
    let mut lines = REFERENCE.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut worst = [0.0f64; COMPARED.len()];
    for line in lines {
        let row: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let z = &samples[(row[0] * 100.0).round() as usize];
        for (k, (name, index)) in COMPARED.iter().enumerate() {
            worst[k] = worst[k].max((z[*index] - row[column(name)]).abs());
        }
    }
    worst
}

/// CPU time of this thread [ms].
fn thread_cpu_ms() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0);
    ts.tv_sec as f64 * 1e3 + ts.tv_nsec as f64 * 1e-6
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let sim = common::paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    let times = sim.sample_times();
    assert_eq!(times.len(), 6001);

    // The direct call of our BDF is what `Simulation::run` does, but for the sample signals.
    let mut run_q = Vec::new();
    let summary = sim.run(|s| run_q.push(s.q)).unwrap();
    let (ours_samples, work) = ours(&sim, &times, DEFAULTS, NEWTON_TOL, Solver::DEFAULT_MAX_STEP);
    // diffsol has no largest step: it must not matter here for the comparison to be fair.
    let (unlimited, unlimited_work) = ours(&sim, &times, DEFAULTS, NEWTON_TOL, f64::INFINITY);
    println!(
        "ours without the 0.5 s step limit: same samples {}, same work {}",
        unlimited == ours_samples,
        format!("{unlimited_work:?}") == format!("{work:?}")
    );
    let same = ours_samples
        .iter()
        .zip(&run_q)
        .all(|(z, q)| z.fixed_rows::<10>(0) == *q);
    println!(
        "ours direct == Simulation::run samples, bit for bit: {same} ({:?})",
        summary.stats
    );

    type Runner<'s> = Box<dyn Fn() -> (Vec<State>, Work) + 's>;
    let runners: Vec<(&str, Runner)> = vec![
        (
            "mobman BDF",
            Box::new(|| ours(&sim, &times, DEFAULTS, NEWTON_TOL, Solver::DEFAULT_MAX_STEP)),
        ),
        (
            "mobman BDF (Newton tol 0.2)",
            Box::new(|| ours(&sim, &times, DEFAULTS, 0.2, Solver::DEFAULT_MAX_STEP)),
        ),
        (
            "mobman BDF (rtol 5e-8, atol 5e-10)",
            Box::new(|| {
                let tighter = Tolerances::new(5e-8, 5e-10);
                ours(&sim, &times, tighter, NEWTON_TOL, Solver::DEFAULT_MAX_STEP)
            }),
        ),
        (
            "mobman BDF (rtol 1e-8, atol 1e-10)",
            Box::new(|| {
                let tighter = Tolerances::new(1e-8, 1e-10);
                ours(&sim, &times, tighter, NEWTON_TOL, Solver::DEFAULT_MAX_STEP)
            }),
        ),
        (
            "diffsol BDF",
            Box::new(|| diffsol(&sim, &times, Method::Bdf, NEWTON_TOL)),
        ),
        (
            "diffsol BDF (its Newton tol 0.2)",
            Box::new(|| diffsol(&sim, &times, Method::Bdf, 0.2)),
        ),
        (
            "diffsol TR-BDF2",
            Box::new(|| diffsol(&sim, &times, Method::TrBdf2, NEWTON_TOL)),
        ),
        (
            "diffsol ESDIRK34",
            Box::new(|| diffsol(&sim, &times, Method::Esdirk34, NEWTON_TOL)),
        ),
    ];
    let sim_run = || sim.run(|s| assert!(s.t.is_finite())).unwrap();

    let mut walls = vec![Vec::new(); runners.len() + 1];
    let mut cpus = vec![Vec::new(); runners.len()];
    let mut results = Vec::new();
    for (_, run) in &runners {
        results.push(run());
    }
    for _ in 0..ROUNDS {
        for (k, (_, run)) in runners.iter().enumerate() {
            let (start, cpu) = (Instant::now(), thread_cpu_ms());
            std::hint::black_box(run());
            walls[k].push(start.elapsed().as_secs_f64() * 1e3);
            cpus[k].push(thread_cpu_ms() - cpu);
        }
        let start = Instant::now();
        std::hint::black_box(sim_run());
        walls[runners.len()].push(start.elapsed().as_secs_f64() * 1e3);
    }

    let ours_errors = errors(&results[0].0);
    println!(
        "\n| integrator | median wall [ms] (min) | median CPU [ms] | CPU / mobman's, same round (median) | steps | rejected | rhs calls (+ for Jacobians) | Jacobians | LU | Newton iterations | max error x, y [m] | θ [rad] | q1..q5 [rad] | max |Δz| to mobman |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (k, ((name, _), (samples, work))) in runners.iter().zip(&results).enumerate() {
        let e = errors(samples);
        let to_ours = samples
            .iter()
            .zip(&results[0].0)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max);
        println!(
            "| {name} | {:.2} ({:.2}) | {:.2} | {:.3} | {} | {} | {} (+{}) | {} | {} | {} | {:.1e}, {:.1e} | {:.1e} | {:.1e} | {:.1e} |",
            median(walls[k].clone()),
            walls[k].iter().copied().fold(f64::INFINITY, f64::min),
            median(cpus[k].clone()),
            median(cpus[k].iter().zip(&cpus[0]).map(|(a, b)| a / b).collect()),
            work.steps,
            work.rejected,
            work.rhs,
            work.rhs_jacobian,
            work.jacobians,
            work.lu,
            work.newton_iterations
                .map_or("-".to_string(), |n| n.to_string()),
            e[0],
            e[1],
            e[2],
            e[3..].iter().copied().fold(0.0, f64::max),
            to_ours,
        );
    }
    println!(
        "\n`Simulation::run` (mobman BDF + the 6001 samples' signals): median {:.2} ms",
        median(walls[runners.len()].clone())
    );
    for ((name, _), e) in COMPARED.iter().zip(ours_errors) {
        print!("{name} {e:.1e}  ");
    }
    println!("(mobman BDF, max error per column)");
}
