//! A run stopped through its `Cancel` flag: where it stops, what it handed out before, and that
//! a flag set from another thread ends a long run.

mod common;

use std::time::{Duration, Instant};

use common::paper;
use mobman_controllers::Circle;
use mobman_sim::{Cancel, Run, Sample, SimError, Solver};

fn circle(duration: f64, solver: Solver) -> common::Paper {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), solver);
    sim.duration = duration;
    sim
}

#[test]
fn a_run_cancelled_from_its_sink_stops_at_the_next_step_with_the_same_samples_before() {
    for solver in [Solver::default(), Solver::Rk4 { step: 5e-5 }] {
        let sim = circle(3.0, solver);
        let mut full: Vec<Sample<5, 8>> = Vec::new();
        sim.run(|s| full.push(s.clone())).unwrap();
        assert_eq!(full.last().unwrap().t, 3.0);

        let cancel = Cancel::new();
        let mut part: Vec<Sample<5, 8>> = Vec::new();
        let result = sim.run_cancellable(&cancel, |s| {
            part.push(s.clone());
            if s.t >= 1.0 {
                cancel.cancel();
            }
        });
        let Err(SimError::Cancelled { t }) = result else {
            panic!("{solver:?}: not cancelled: {result:?}");
        };
        // The step that produced the sample at 1.0 may still hand out its later samples; no
        // step is taken after it.
        let max_step = match solver {
            Solver::Bdf { max_step, .. } | Solver::Explicit { max_step, .. } => max_step,
            Solver::Rk4 { step } => step,
        };
        assert!((1.0..=1.0 + max_step).contains(&t), "{solver:?}: t = {t}");
        let last = part.last().unwrap().t;
        assert!(
            (1.0..=t).contains(&last),
            "{solver:?}: last sample {last}, t = {t}"
        );
        // Cancelling changes nothing before it: the samples are the full run's, bit for bit.
        assert_eq!(part[..], full[..part.len()], "{solver:?}");
        assert!(!SimError::Cancelled { t }.to_string().is_empty());
    }
}

#[test]
fn a_flag_set_before_the_run_stops_it_before_its_first_step() {
    let sim = circle(3.0, Solver::default());
    let cancel = Cancel::new();
    cancel.cancel();
    let mut times = Vec::new();
    let result = sim.run_cancellable(&cancel, |s| times.push(s.t));
    assert!(
        matches!(result, Err(SimError::Cancelled { t }) if t == 0.0),
        "{result:?}"
    );
    // The sample at t = 0 needs no step.
    assert_eq!(times, [0.0]);
}

#[test]
fn a_flag_set_from_another_thread_ends_a_long_run_behind_the_run_trait() {
    // Hours of simulated time: the run would take minutes; the flag ends it at once.
    let mut sim = circle(1e6, Solver::default());
    sim.sample_period = 100.0;
    let sim: Box<dyn Run> = Box::new(sim);
    let cancel = Cancel::new();
    let start = Instant::now();
    let result = std::thread::scope(|scope| {
        scope.spawn(|| {
            std::thread::sleep(Duration::from_millis(100));
            cancel.cancel();
        });
        sim.run_summary_cancellable(&cancel)
    });
    assert!(
        matches!(result, Err(SimError::Cancelled { .. })),
        "{result:?}"
    );
    // Generous for a loaded machine; without the flag this is minutes.
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
}

/// The flag carries the solver's time, stored after every step: a progress line can show how
/// far a run got between two samples. It is at or past every sample handed out (a sample comes
/// from a step's continuous extension) and at the duration when the run ends.
#[test]
fn the_flag_carries_the_solver_time() {
    for solver in [Solver::default(), Solver::Rk4 { step: 5e-5 }] {
        let sim = circle(0.5, solver);
        let cancel = Cancel::new();
        assert_eq!(cancel.solver_time(), 0.0);
        let mut behind = Vec::new();
        sim.run_cancellable(&cancel, |s| {
            if cancel.solver_time() < s.t {
                behind.push(s.t);
            }
        })
        .unwrap();
        assert!(behind.is_empty(), "{solver:?}: {behind:?}");
        assert_eq!(cancel.solver_time(), 0.5, "{solver:?}");
    }
}
