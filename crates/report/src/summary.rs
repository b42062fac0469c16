//! `summary.json` as one typed value, and the numbers of a run named once for it, sweep tables
//! and Python.

use std::collections::BTreeMap;

use mobman_scenario::Scenario;
use mobman_scenario::mobman_urdf::Chain;
use mobman_sim::{Metrics, SimError, Summary};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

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

/// Numbers by name (the metrics, the controller's final state): a number that is not finite
/// is written `null` and read back as NaN.
pub type Numbers = BTreeMap<String, f64>;

/// `summary.json` of a run: written by serializing it ([`crate::write_summary`]), read back
/// by deserializing it. Its fields are declared in alphabetical order, the order of the
/// file's keys (it was written from `serde_json` maps, which sort them). The parts of a
/// finished run are `None` for a run that diverged, and its `message` is `None` for one that
/// finished.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The actuators with a limit (`[limits]`) by column name (`u1`, `u2`, `tau1`..); `None`
    /// without limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator_limits: Option<BTreeMap<String, ActuatorLimit>>,
    /// The dynamic controller's own state at the end of the run by name (`eta3r`; an adaptive
    /// controller's final estimates `mu_hat`, `f_hat`).
    #[serde(default, deserialize_with = "numbers")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller_state_final: Option<Numbers>,
    /// A URDF arm's joints against their URDF limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_limits: Option<JointLimits>,
    /// Why the run did not finish.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// The tracking metrics by [`metric_fields`]' names.
    #[serde(default, deserialize_with = "numbers")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics: Option<Numbers>,
    /// The plant outside mobman that integrated the run (Python's `ExternalRun`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<OutsidePlant>,
    /// The scenario that ran, every key written.
    #[serde(serialize_with = "sorted")]
    pub scenario: Scenario,
    /// The solver's work.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverStats>,
    /// How the run ended.
    pub status: Status,
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// It finished.
    Ok,
    /// The integration diverged or failed.
    Diverged,
}

impl Status {
    /// `ok` or `diverged`, as in `summary.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Diverged => "diverged",
        }
    }
}

/// One actuator's limit and the share of the samples at which the applied command is at it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorLimit {
    /// The limit \[N·m\].
    #[serde(deserialize_with = "number")]
    pub limit: f64,
    /// The share of the samples at the limit, from 0 to 1.
    #[serde(deserialize_with = "number")]
    pub time_at_limit: f64,
}

/// Whether a run of a URDF arm is feasible on the real arm, joint by joint; the verdicts hold
/// for all joints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Each joint on the chain, in order.
    pub joints: Vec<JointLimit>,
    /// No joint's peak `|τ|` exceeds its effort limit.
    pub within_effort_limits: bool,
    /// No joint left its position range.
    pub within_position_limits: bool,
}

/// One joint's sampled range against its URDF position limits and its peak `|τ|` against its
/// effort limit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimit {
    /// The URDF effort limit; `None` if the URDF gives none.
    pub effort_limit: Option<f64>,
    /// The peak `|τ|` exceeds the effort limit.
    pub exceeds_effort_limit: bool,
    /// The sampled range leaves `[lower, upper]`.
    pub left_position_limits: bool,
    /// The lower position limit; `None` for a continuous joint or one without limits.
    pub lower: Option<f64>,
    /// The URDF joint's name.
    pub name: String,
    /// The peak `|τ|` over the samples \[N·m\].
    #[serde(deserialize_with = "number")]
    pub peak_abs_torque: f64,
    /// The largest sampled position.
    #[serde(deserialize_with = "number")]
    pub position_max: f64,
    /// The smallest sampled position.
    #[serde(deserialize_with = "number")]
    pub position_min: f64,
    /// The upper position limit; `None` as for `lower`.
    pub upper: Option<f64>,
}

/// The plant outside mobman that integrated a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutsidePlant {
    /// Its name (`mujoco`).
    pub engine: String,
    /// Its time step \[s\].
    #[serde(deserialize_with = "number")]
    pub timestep: f64,
    /// Its version.
    pub version: String,
}

/// The solver's work over a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverStats {
    /// Jacobian evaluations.
    pub jacobian_evaluations: usize,
    /// LU decompositions.
    pub lu_decompositions: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Restarts at discontinuities.
    pub restarts: usize,
    /// Right-hand side evaluations.
    pub rhs_evaluations: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Wall time of the integration \[s\].
    #[serde(deserialize_with = "number")]
    pub wall_time_s: f64,
}

impl SolverStats {
    /// The solver statistics of a run.
    pub fn new(summary: &Summary) -> Self {
        let s = &summary.stats;
        Self {
            jacobian_evaluations: s.jacobian_evals,
            lu_decompositions: s.lu_decompositions,
            rejected_steps: s.rejected,
            restarts: summary.pieces - 1,
            rhs_evaluations: s.rhs_evals,
            steps: s.steps,
            wall_time_s: summary.wall_s,
        }
    }
}

/// The actuators with a limit (`[limits]`), by column name; `None` without limits.
fn actuator_limits(m: &Metrics) -> Option<BTreeMap<String, ActuatorLimit>> {
    let joints = m.limits.len().saturating_sub(2);
    let names = ["u1".to_string(), "u2".to_string()]
        .into_iter()
        .chain((1..=joints).map(|i| format!("tau{i}")));
    let map: BTreeMap<String, ActuatorLimit> = names
        .zip(m.limits.iter().zip(&m.at_limit))
        .filter_map(|(name, (limit, &time_at_limit))| {
            let limit = (*limit)?;
            Some((
                name,
                ActuatorLimit {
                    limit,
                    time_at_limit,
                },
            ))
        })
        .collect();
    (!map.is_empty()).then_some(map)
}

impl JointLimits {
    /// The joints of `chain` against the sampled ranges and peak torques of `m`.
    pub fn new(chain: &Chain, m: &Metrics) -> Self {
        let joints: Vec<JointLimit> = chain
            .joints
            .iter()
            .zip(m.joint_range.iter().zip(&m.joint_torque_max))
            .map(|(joint, (&[low, high], &peak))| JointLimit {
                effort_limit: joint.effort,
                exceeds_effort_limit: joint.effort.is_some_and(|effort| peak > effort),
                left_position_limits: joint
                    .limits
                    .is_some_and(|(lower, upper)| low < lower || high > upper),
                lower: joint.limits.map(|l| l.0),
                name: joint.name.clone(),
                peak_abs_torque: peak,
                position_max: high,
                position_min: low,
                upper: joint.limits.map(|l| l.1),
            })
            .collect();
        Self {
            within_effort_limits: !joints.iter().any(|j| j.exceeds_effort_limit),
            within_position_limits: !joints.iter().any(|j| j.left_position_limits),
            joints,
        }
    }
}

/// Whether a run's error is bad input (a value the scenario's checks refuse before the run)
/// rather than a run that diverged or failed: bad input gives no summary.
pub fn is_bad_input(err: &SimError) -> bool {
    matches!(err, SimError::Invalid(_) | SimError::Options(_))
}

impl RunSummary {
    /// The summary of a run of `scenario`: status "ok" with the solver's work, the metrics
    /// and the controller's final state (and `joint_limits` when the arm comes from a URDF
    /// file, its `chain`, [`mobman_scenario::Built::chain`]), or "diverged" with the error's
    /// `message` (a result too, not an error). Bad input ([`is_bad_input`]) is the caller's
    /// to refuse first; it would read "diverged" here.
    pub fn new(
        scenario: &Scenario,
        chain: Option<&Chain>,
        result: &Result<Summary, SimError>,
    ) -> Self {
        let diverged = Self {
            actuator_limits: None,
            controller_state_final: None,
            joint_limits: None,
            message: None,
            metrics: None,
            plant: None,
            scenario: scenario.clone(),
            solver: None,
            status: Status::Diverged,
        };
        match result {
            Ok(run) => Self {
                actuator_limits: actuator_limits(&run.metrics),
                controller_state_final: Some(
                    run.controller_state
                        .iter()
                        .map(|&(k, v)| (k.to_string(), v))
                        .collect(),
                ),
                joint_limits: chain.map(|chain| JointLimits::new(chain, &run.metrics)),
                metrics: Some(metric_fields(&run.metrics).into_iter().collect()),
                solver: Some(SolverStats::new(run)),
                status: Status::Ok,
                ..diverged
            },
            Err(err) => Self {
                message: Some(err.to_string()),
                ..diverged
            },
        }
    }
}

/// The scenario with every table's keys in alphabetical order, as `summary.json` has always
/// written it (through a `serde_json` map) and as the rest of [`RunSummary`] is declared.
fn sorted<S: Serializer>(scenario: &Scenario, out: S) -> Result<S::Ok, S::Error> {
    serde_json::to_value(scenario)
        .map_err(serde::ser::Error::custom)?
        .serialize(out)
}

/// A number, or NaN for the `null` that a number which is not finite is written as.
fn number<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// [`Numbers`], `null`s read as NaN.
fn numbers<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Numbers>, D::Error> {
    let numbers = Option::<BTreeMap<String, Option<f64>>>::deserialize(d)?;
    Ok(numbers.map(|n| {
        n.into_iter()
            .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
            .collect()
    }))
}
