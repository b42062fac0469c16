//! summary.json's shape for finished and diverged runs, and the checks of `terms_at`.

use mobman_dynamics::Robot5R;
use mobman_report::{Error, RunSummary, Status, metric_names, terms, terms_at};
use mobman_scenario::Scenario;
use nalgebra::SVector;

#[test]
fn a_finished_run_has_every_metric_by_name_and_a_diverged_one_a_message() {
    let scenario = Scenario {
        duration: 0.5,
        ..Scenario::default()
    };
    let built = scenario.build().unwrap();
    let summary = RunSummary::new(&scenario, built.chain(), &built.run().run_summary());
    assert_eq!(summary.status, Status::Ok);
    let metrics = summary.metrics.unwrap();
    let mut names = metric_names(built.joints());
    assert_eq!(names.len(), 12 + built.joints() + 3);
    names.sort();
    assert_eq!(metrics.keys().cloned().collect::<Vec<_>>(), names);
    assert!(summary.solver.unwrap().steps > 0);

    // RK4 with a step 40 times too long for the paper's gains.
    let diverging =
        Scenario::parse("duration = 0.5\n[solver]\nmethod = \"rk4\"\nstep = 0.002\n").unwrap();
    let result = diverging.simulation().unwrap().run_summary();
    let summary = RunSummary::new(&diverging, None, &result);
    assert_eq!(summary.status, Status::Diverged);
    assert_eq!(summary.message, Some(result.unwrap_err().to_string()));
    assert!(summary.metrics.is_none());
    let mut json = Vec::new();
    mobman_report::write_summary(&mut json, &summary).unwrap();
    let json = String::from_utf8(json).unwrap();
    assert!(json.starts_with("{\n  \"message\": "), "{json}");
    assert!(json.ends_with("\n  \"status\": \"diverged\"\n}"), "{json}");
}

#[test]
fn terms_at_checks_sizes_and_values_and_equals_terms() {
    let scenario = Scenario::default();
    let q: Vec<f64> = (0..10).map(|i| 0.1 * i as f64 - 0.3).collect();
    let w: Vec<f64> = (0..8).map(|i| 0.05 * i as f64 - 0.2).collect();
    let checked = terms_at(&scenario, &q, &w).unwrap();
    let robot = Robot5R::default(); // the default scenario's plant
    assert_eq!(checked, terms(&robot, &q, &SVector::from_column_slice(&w)));
    // M is symmetric.
    let m = checked["M"].as_array().unwrap();
    for (i, row) in m.iter().enumerate() {
        for (j, v) in row.as_array().unwrap().iter().enumerate() {
            assert_eq!(*v, m[j][i]);
        }
    }
    let e = terms_at(&scenario, &q[..9], &w).unwrap_err();
    assert!(matches!(
        e,
        Error::Length {
            name: "q",
            got: 9,
            expected: 10,
            ..
        }
    ));
    assert_eq!(
        e.to_string(),
        "`q` has 9 numbers; it must have exactly 10 (x, y, θ, φ1, φ2 and 5 joints)"
    );
    let mut bad = w.clone();
    bad[3] = f64::NAN;
    let e = terms_at(&scenario, &q, &bad).unwrap_err();
    assert_eq!(e.to_string(), "`w[3]` = NaN is not a finite number");
    assert!(terms_at(&scenario, &q, &w[..7]).is_err());
}

/// A state far out of the model's range (q[0] = w[0] = 1e308): its terms overflow, and JSON
/// would turn them into `null`s; refused naming the first such term.
#[test]
fn terms_at_refuses_terms_that_are_not_finite() {
    let scenario = Scenario::default();
    let mut q = vec![0.0; 10];
    let mut w = vec![0.0; 8];
    q[0] = 1e308;
    w[0] = 1e308;
    let robot = Robot5R::default(); // the default scenario's plant
    let unchecked = terms(&robot, &q, &SVector::from_column_slice(&w));
    assert!(unchecked.to_string().contains("null"), "{unchecked}");
    let e = terms_at(&scenario, &q, &w).unwrap_err();
    let Error::TermNotFinite { term, at } = &e else {
        panic!("{e:?}");
    };
    assert!(unchecked[*term].to_string().contains("null"));
    let message = e.to_string();
    assert!(
        message.contains(&format!("the term `{term}` is not finite")),
        "{message}"
    );
    assert!(message.contains(&format!("`{term}{at}`")), "{message}");
}
