//! summary.json's `controller_state_final`: the controller's own state at the last sample, by
//! name, equal to the last row of the trajectory; for the adaptive controller its estimates.

use mobman_report::{Numbers, RunSummary};
use mobman_scenario::Scenario;
use mobman_sim::Columns;

fn final_state(text: &str) -> (Numbers, Columns, Vec<f64>) {
    let scenario = Scenario::parse(text).unwrap();
    let built = scenario.build().unwrap();
    let mut last = Vec::new();
    let result = built.run().run_rows(&mut |row| last = row.to_vec());
    let summary = RunSummary::new(&scenario, built.chain(), &result);
    (
        summary.controller_state_final.unwrap(),
        built.layout(),
        last,
    )
}

#[test]
fn the_final_estimates_are_the_last_row_s_and_near_the_truth() {
    // The plant's terrain is (μ, f) = (0.1, 0.5); the controller starts believing (0.05, 0.3).
    let (state, layout, last) = final_state(
        "duration = 20.0\n[controller]\ndynamic = \"adaptive-factitious-force\"\n\
         [controller_model.terrain]\nlongitudinal_friction = 0.05\nlateral_friction = 0.3\n",
    );
    for name in ["eta3r", "mu_hat", "f_hat"] {
        let i = layout.state(name).unwrap();
        assert_eq!(state[name], last[i], "{name}");
    }
    let (mu, f) = (state["mu_hat"], state["f_hat"]);
    assert!(
        (mu - 0.1).abs() < 1e-3 && (f - 0.5).abs() < 5e-3,
        "{mu} {f}"
    );
    // The factitious force's state is η3r alone.
    let (state, _, _) = final_state("duration = 1.0\n");
    let keys: Vec<&String> = state.keys().collect();
    assert_eq!(keys, ["eta3r"]);
}
