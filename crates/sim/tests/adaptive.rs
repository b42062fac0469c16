//! The adaptive factitious force in the closed loop (docs/adaptive.md): frozen at the truth it
//! is the factitious force at every evaluation of a run, and on the exact plant without noise
//! `V = ½ eᵀ M_c* e + ½ θ̃ᵀ Γ⁻¹ θ̃` does not increase, falling by `∫ eᵀ K_d e dt`.

mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::paper;
use mobman_controllers::{
    AdaptiveFactitiousForce, Circle, ControlInput, ControlOutput, DynamicController, Error,
    FactitiousForce,
};
use mobman_sim::{Sample, Solver};
use rex_model::CoulombTerrain;

const KD: f64 = 300.0;

fn bounds() -> [[f64; 2]; 2] {
    [[0.0, 2.0], [0.0, 2.0]]
}

/// Runs the factitious force, and at every evaluation also the adaptive law with `Γ = 0` and
/// the estimates at the truth, counting the evaluations where any output differs in a bit.
struct Both {
    plain: FactitiousForce,
    adaptive: AdaptiveFactitiousForce,
    truth: [f64; 2],
    calls: AtomicUsize,
    differences: AtomicUsize,
}

impl DynamicController<5, 8> for Both {
    fn control(
        &self,
        input: &ControlInput<'_, 5, 8>,
        state_dot: &mut [f64],
    ) -> Result<ControlOutput<5, 8>, Error> {
        let plain = self.plain.control(input, state_dot)?;
        let state = [input.state[0], self.truth[0], self.truth[1]];
        let mut ours_dot = [0.0; 3];
        let ours = self.adaptive.control(
            &ControlInput {
                state: &state,
                ..*input
            },
            &mut ours_dot,
        )?;
        let same = ours.u == plain.u
            && ours.tau == plain.tau
            && ours.w_r == plain.w_r
            && ours_dot[0].to_bits() == state_dot[0].to_bits()
            && ours_dot[1..3] == [0.0, 0.0];
        self.calls.fetch_add(1, Ordering::Relaxed);
        if !same {
            self.differences.fetch_add(1, Ordering::Relaxed);
        }
        Ok(plain)
    }

    fn state_names(&self) -> &[&'static str] {
        &["eta3r"]
    }
}

#[test]
fn frozen_at_the_truth_it_is_the_factitious_force_over_a_run() {
    let mut sim = paper(Box::new(Circle::new(10.0, 0.1).unwrap()), Solver::default());
    sim.duration = 10.0;
    let truth = CoulombTerrain::default();
    let both = Arc::new(Both {
        plain: FactitiousForce::new(KD).unwrap(),
        adaptive: AdaptiveFactitiousForce::new(
            FactitiousForce::new(KD).unwrap(),
            Arc::new(truth.clone()),
            [0.0; 2],
            bounds(),
        )
        .unwrap(),
        truth: [truth.longitudinal_friction, truth.lateral_friction],
        calls: AtomicUsize::new(0),
        differences: AtomicUsize::new(0),
    });
    struct Shared(Arc<Both>);
    impl DynamicController<5, 8> for Shared {
        fn control(
            &self,
            input: &ControlInput<'_, 5, 8>,
            state_dot: &mut [f64],
        ) -> Result<ControlOutput<5, 8>, Error> {
            self.0.control(input, state_dot)
        }
        fn state_names(&self) -> &[&'static str] {
            self.0.state_names()
        }
    }
    sim.controller.laws.dynamic = Box::new(Shared(both.clone()));
    sim.run(|_| {}).unwrap();
    let calls = both.calls.load(Ordering::Relaxed);
    assert!(calls > 1000, "{calls} evaluations");
    assert_eq!(both.differences.load(Ordering::Relaxed), 0, "of {calls}");
}

#[test]
fn v_does_not_increase_on_the_exact_plant() {
    let mut sim = paper(
        Box::new(Circle::new(10.0, 0.1).unwrap()),
        Solver::Bdf {
            rtol: 1e-9,
            atol: 1e-11,
            max_step: Solver::DEFAULT_MAX_STEP,
        },
    );
    sim.duration = 20.0;
    let gain = [1e-2, 2e-2];
    // The plant is the spec's terrain (0.1, 0.5); the controller starts believing (0.05, 0.3).
    let belief = CoulombTerrain {
        longitudinal_friction: 0.05,
        lateral_friction: 0.3,
        ..CoulombTerrain::default()
    };
    let truth = [0.1, 0.5];
    sim.controller.laws.dynamic = Box::new(
        AdaptiveFactitiousForce::new(
            FactitiousForce::new(KD).unwrap(),
            Arc::new(belief),
            gain,
            bounds(),
        )
        .unwrap(),
    );
    let mut samples: Vec<Sample<5, 8>> = Vec::new();
    sim.run(|s| samples.push(s.clone())).unwrap();
    let lyapunov = |s: &Sample<5, 8>| {
        let m_c = sim.plant.reduced(&s.q, &s.w).m_c;
        let e = s.e();
        let kinetic = 0.5 * (e.transpose() * m_c * e)[(0, 0)];
        let estimate: f64 = (0..2)
            .map(|i| 0.5 * (s.controller_state[1 + i] - truth[i]).powi(2) / gain[i])
            .sum();
        (kinetic, estimate)
    };
    let (k0, a0) = lyapunov(&samples[0]);
    assert!(a0 > 1.0 && k0 > 1.0, "V(0) = {k0} + {a0}");
    let mut previous = k0 + a0;
    let mut dissipated = 0.0;
    let rate = |s: &Sample<5, 8>| KD * s.e().norm_squared();
    for pair in samples.windows(2) {
        let (k, a) = lyapunov(&pair[1]);
        let v = k + a;
        assert!(
            v <= previous + 1e-6 * (k0 + a0),
            "t = {}: V = {v:e} > {previous:e}",
            pair[1].t
        );
        previous = v;
        dissipated += 0.5 * (rate(&pair[0]) + rate(&pair[1])) * (pair[1].t - pair[0].t);
    }
    // V(0) − V(T) = ∫ eᵀ K_d e dt, up to the trapezoid's error on the fast start-up.
    let drop = k0 + a0 - previous;

    assert!(
        (drop - dissipated).abs() <= 0.02 * drop,
        "V fell by {drop:e}, ∫ eᵀK_d e = {dissipated:e}"
    );
    // And the estimates have moved towards the truth.
    let last = &samples.last().unwrap().controller_state;
    assert!(
        (last[1] - truth[0]).abs() < 0.01 && (last[2] - truth[1]).abs() < 0.05,
        "{last:?}"
    );
}
