//! The numbers of a run, named once for `summary.json`, sweep tables and Python.

use mobman_scenario::Scenario;
use mobman_scenario::mobman_urdf::Chain;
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

/// The actuators with a limit (`[limits]`), by column name (`u1`, `u2`, `tau1`..): the limit and
/// the share of the samples at which the applied command is at it; `None` without limits.
pub fn actuator_limits_json(m: &Metrics) -> Option<Value> {
    let joints = m.limits.len().saturating_sub(2);
    let names = ["u1".to_string(), "u2".to_string()]
        .into_iter()
        .chain((1..=joints).map(|i| format!("tau{i}")));
    let map: Map<String, Value> = names
        .zip(m.limits.iter().zip(&m.at_limit))
        .filter_map(|(name, (limit, share))| {
            let limit = (*limit)?;
            Some((name, json!({"limit": limit, "time_at_limit": share})))
        })
        .collect();
    (!map.is_empty()).then_some(Value::Object(map))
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
        Ok(summary) => {
            let mut json = json!({
                "status": "ok",
                "scenario": scenario,
                "solver": solver_json(summary),
                "metrics": metrics_json(&summary.metrics),
                "controller_state_final": controller_state_json(summary),
            });
            if let Some(limits) = actuator_limits_json(&summary.metrics) {
                json["actuator_limits"] = limits;
            }
            json
        }
        Err(err) => json!({"status": "diverged", "message": err.to_string(), "scenario": scenario}),
    }
}

/// Whether a run of a URDF arm is feasible on the real arm, joint by joint: the sampled range of
/// each joint against its URDF position limits (`lower`, `upper`; `null` for a continuous joint
/// or one without limits) and its peak `|τ|` against its effort limit (`null` if the URDF gives
/// none). The verdicts `within_position_limits` and `within_effort_limits` hold for all joints.
pub fn joint_limits_json(chain: &Chain, m: &Metrics) -> Value {
    let mut all_positions = true;
    let mut all_efforts = true;
    let joints: Vec<Value> = chain
        .joints
        .iter()
        .zip(m.joint_range.iter().zip(&m.joint_torque_max))
        .map(|(joint, (&[low, high], &peak))| {
            let left = joint
                .limits
                .is_some_and(|(lower, upper)| low < lower || high > upper);
            let exceeds = joint.effort.is_some_and(|effort| peak > effort);
            all_positions &= !left;
            all_efforts &= !exceeds;
            json!({
                "name": joint.name,
                "position_min": low,
                "position_max": high,
                "lower": joint.limits.map(|l| l.0),
                "upper": joint.limits.map(|l| l.1),
                "left_position_limits": left,
                "peak_abs_torque": peak,
                "effort_limit": joint.effort,
                "exceeds_effort_limit": exceeds,
            })
        })
        .collect();
    json!({
        "within_position_limits": all_positions,
        "within_effort_limits": all_efforts,
        "joints": joints,
    })
}

/// [`summary_json`] of a run of `scenario`, with `joint_limits` ([`joint_limits_json`]) when
/// the arm comes from a URDF file (its `chain`, [`mobman_scenario::Built::chain`]) and the run
/// finished.
pub fn scenario_summary_json(
    scenario: &Scenario,
    chain: Option<&Chain>,
    result: &Result<Summary, SimError>,
) -> Value {
    let mut summary = summary_json(scenario, result);
    if let (Ok(run), Some(chain)) = (result, chain) {
        summary["joint_limits"] = joint_limits_json(chain, &run.metrics);
    }
    summary
}
