//! What the message of a diverging run advises, in the scenario file's keys: the sampled-data
//! bound of `sensing.rate` on `controller.kd` and `controller.kd_inertia`, and RK4's
//! `solver.step`, each where it applies.

use mobman_scenario::Scenario;

/// The message of the run of the paper circle edited by `toml`, which must diverge.
fn diverged(toml: &str) -> String {
    let scenario = Scenario::parse(toml).unwrap();
    let run = scenario.simulation().unwrap();
    let message = run.run_rows(&mut |_| {}).unwrap_err().to_string();
    assert!(message.starts_with("diverged at t ="), "{message}");
    message
}

#[test]
fn a_sampled_controller_below_the_stiffness_limit_is_told_its_bound() {
    let err = diverged("duration = 1.0\n[sensing]\nrate = 1000.0\n");
    for bound in [
        "(the controller holds each command for T = 1 / `sensing.rate` = 0.001 s",
        "kd T / λ_min(M_c*) < 2 with `controller.kd`",
        "kd < 28.4 at this rate",
        "κ T < 2 with `controller.kd_inertia` = κ",
        "lower the gain or raise `sensing.rate`; else unstable gains or initial state) (q = [",
    ] {
        assert!(err.contains(bound), "{bound}: {err}");
    }
    // The BDF's advice is the sampled-data bound at this rate, not RK4's step.
    assert!(
        !err.contains("RK4") && !err.contains("solver.step"),
        "{err}"
    );
}

#[test]
fn a_blow_up_gives_rk4_step_advice_only_with_rk4() {
    let err = diverged("duration = 5.0\n[solver]\nmethod = \"rk4\"\nstep = 2e-3\n");
    assert!(
        err.contains(
            "(unstable gains or initial state; or a `solver.step` above RK4's stability limit \
             (about 1e-4 s for the paper's gains in continuous control)) (q = ["
        ),
        "{err}"
    );
    assert!(!err.contains("sensing.rate"), "{err}");
}
