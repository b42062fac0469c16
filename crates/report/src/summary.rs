//! The numbers of a run, named once for `summary.json`, sweep tables and Python.

use mobman_sim::{Metrics, SimError, Summary};
use serde::Serialize;
use serde_json::{Map, Value, json};

/// The metrics as `(name, value)` pairs, in a fixed order.
pub fn metric_fields(m: &Metrics) -> Vec<(String, f64)> {
    let mut fields = Vec::new();
    for (name, e) in [
        ("position_error", &m.position),
        ("heading_error", &m.heading),
        ("joint_error", &m.joints),
        ("lateral_velocity", &m.lateral_velocity),
    ] {
        fields.push((format!("{name}_rms"), e.rms));
        fields.push((format!("{name}_max"), e.max));
        fields.push((format!("{name}_final"), e.last));
    }
    for (i, v) in m.joint_max.iter().enumerate() {
        fields.push((format!("e_q{}_max", i + 1), *v));
    }
    fields.push(("max_abs_side_torque".into(), m.max_side_torque));
    fields.push(("max_abs_joint_torque".into(), m.max_joint_torque));
    fields.push(("max_abs_u3".into(), m.max_factitious));
    fields
}

/// The names of the metrics of an arm of `joints` joints, in [`metric_fields`]' order.
pub fn metric_names(joints: usize) -> Vec<String> {
    metric_fields(&Metrics::new(joints))
        .into_iter()
        .map(|(k, _)| k)
        .collect()
}

/// Solver statistics of a run as JSON.
pub fn solver_json(summary: &Summary) -> Value {
    let s = &summary.stats;
    json!({
        "steps": s.steps,
        "rejected_steps": s.rejected,
        "rhs_evaluations": s.rhs_evals,
        "jacobian_evaluations": s.jacobian_evals,
        "lu_decompositions": s.lu_decompositions,
        "restarts": summary.pieces - 1,
        "wall_time_s": summary.wall_s,
    })
}

/// The metrics as a JSON object.
pub fn metrics_json(m: &Metrics) -> Value {
    let map: Map<String, Value> = metric_fields(m)
        .into_iter()
        .map(|(k, v)| (k, json!(v)))
        .collect();
    Value::Object(map)
}

/// The dynamic controller's own state at the end of the run by name (`eta3r`; an adaptive
/// controller's final estimates `mu_hat`, `f_hat`).
pub fn controller_state_json(summary: &Summary) -> Value {
    let map: Map<String, Value> = summary
        .controller_state
        .iter()
        .map(|&(k, v)| (k.to_string(), json!(v)))
        .collect();
    Value::Object(map)
}

/// Whether a run's error is bad input (a value the scenario's checks refuse before the run)
/// rather than a run that diverged or failed: bad input gives no summary.
pub fn is_bad_input(err: &SimError) -> bool {
    matches!(err, SimError::Invalid(_) | SimError::Options(_))
}

/// `summary.json` of a run of `scenario`: `status` "ok" with `solver` and `metrics`, or
/// "diverged" with the error's `message` (a result too, not an error). Bad input
/// ([`is_bad_input`]) is the caller's to refuse first; it would read "diverged" here.
pub fn summary_json(scenario: &impl Serialize, result: &Result<Summary, SimError>) -> Value {
    // A scenario always serializes (every key is a plain TOML value).
    let scenario = serde_json::to_value(scenario).unwrap_or(Value::Null);
    match result {
        Ok(summary) => json!({
            "status": "ok",
            "scenario": scenario,
            "solver": solver_json(summary),
            "metrics": metrics_json(&summary.metrics),
            "controller_state_final": controller_state_json(summary),
        }),
        Err(err) => json!({"status": "diverged", "message": err.to_string(), "scenario": scenario}),
    }
}
