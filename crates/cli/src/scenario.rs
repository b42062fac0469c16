//! Scenario files (spec §10): TOML with the spec's keys, every value checked, each error naming
//! the key, the value and what is allowed.

use std::fmt;
use std::path::Path;

use anyhow::Context;
use arm5r_model::ArmParams;
use mobman_dynamics::Robot;
use mobman_sim::{Controllers, Noise, References, Sensing, Simulation, Solver, State};
use rex_model::{PlatformParams, Terrain};
use serde::{Deserialize, Serialize};

/// The built-in default: the paper's circle (spec §8).
pub const PAPER_CIRCLE: &str = include_str!("../../../scenarios/paper-circle.toml");

/// A whole scenario. Every table may be left out and then takes the paper circle's values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Name of the scenario, used for the default output directory.
    pub name: String,
    /// Simulated time [s].
    pub duration: f64,
    /// Platform parameters.
    pub platform: PlatformParams,
    /// Arm parameters.
    pub arm: ArmParams,
    /// Terrain and gravity.
    pub terrain: Terrain,
    /// Desired platform motion.
    pub trajectory: Trajectory,
    /// Desired joint motion.
    pub arm_trajectory: ArmTrajectory,
    /// Initial state.
    pub initial: Initial,
    /// Controller choice and gains.
    pub controller: Controller,
    /// What the controller believes about the robot, where it differs from the plant.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller_model: Option<ModelOverrides>,
    /// Noisy measurements and a sampled-data controller.
    pub sensing: SensingSection,
    /// Integration method and tolerances.
    pub solver: SolverSection,
    /// What is written.
    pub output: Output,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: "paper-circle".into(),
            duration: 60.0,
            platform: PlatformParams::default(),
            arm: ArmParams::default(),
            terrain: Terrain::default(),
            trajectory: Trajectory::default(),
            arm_trajectory: ArmTrajectory::default(),
            initial: Initial::default(),
            controller: Controller::default(),
            controller_model: None,
            sensing: SensingSection::default(),
            solver: SolverSection::default(),
            output: Output::default(),
        }
    }
}

/// `[trajectory]`: `kind = "circle"` with `radius`, `rate`; `kind = "square"` with `side`,
/// `speed`; `kind = "line"` (along +x from the origin) with `speed`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trajectory {
    /// `circle` or `square`.
    pub kind: String,
    /// Circle radius R [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Circle angular rate Ω [rad/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// Square side L [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<f64>,
    /// Square speed V [m/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
}

impl Default for Trajectory {
    fn default() -> Self {
        Self {
            kind: "circle".into(),
            radius: Some(10.0),
            rate: Some(0.1),
            side: None,
            speed: None,
        }
    }
}

/// `[arm_trajectory]`: `q_rd,i(t) = offset_i + amplitude_i sin(frequency_i t)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmTrajectory {
    /// Offsets [rad].
    pub offset: [f64; 5],
    /// Amplitudes [rad].
    pub amplitude: [f64; 5],
    /// Angular frequencies [rad/s].
    pub frequency: [f64; 5],
}

impl Default for ArmTrajectory {
    fn default() -> Self {
        Self {
            offset: [0.0, 0.5, 0.1, 0.1, 0.3],
            amplitude: [3.0, 0.0, 0.0, 0.0, 0.0],
            frequency: [0.5, 0.0, 0.0, 0.0, 0.0],
        }
    }
}

/// `[initial]`: the initial pose and joint angles; all velocities start at zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Initial {
    /// `(x, y, θ)` [m, m, rad].
    pub pose: [f64; 3],
    /// Joint angles [rad].
    pub arm: [f64; 5],
}

impl Default for Initial {
    fn default() -> Self {
        Self {
            pose: [0.5, -0.5, 0.0],
            arm: [0.0; 5],
        }
    }
}

/// `[controller]`: which controllers and their gains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Controller {
    /// Kinematic controller: `samson`.
    pub kinematic: String,
    /// Samson's gain on the longitudinal error.
    pub k1: f64,
    /// Samson's gain on the heading error.
    pub k2: f64,
    /// Dynamic controller: `factitious-force`.
    pub dynamic: String,
    /// Velocity-error gain `K_d = kd I_8`.
    pub kd: f64,
    /// Arm reference gain `Λ = lambda I_5`.
    pub lambda: f64,
    /// `artificial-constraint` only: the assumed longitudinal offset of the instantaneous
    /// centre of rotation, and of the tracked point [m].
    pub x0: f64,
}

impl Default for Controller {
    fn default() -> Self {
        Self {
            kinematic: "samson".into(),
            k1: 1.0,
            k2: 1.0,
            dynamic: "factitious-force".into(),
            kd: 300.0,
            lambda: 1.0,
            x0: 0.2,
        }
    }
}

/// `[solver]`: `method = "bdf"` (adaptive, stiff-capable) with `rtol`, `atol`, `max_step`;
/// `method = "rk4"` (fixed step, for comparison) with `step`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSection {
    /// `bdf` or `rk4`.
    pub method: String,
    /// Relative tolerance of `bdf`.
    pub rtol: f64,
    /// Absolute tolerance of `bdf`.
    pub atol: f64,
    /// Largest step of `bdf` [s].
    pub max_step: f64,
    /// Step of `rk4` [s].
    pub step: f64,
}

impl Default for SolverSection {
    fn default() -> Self {
        Self {
            method: "bdf".into(),
            rtol: Solver::DEFAULT_RTOL,
            atol: Solver::DEFAULT_ATOL,
            max_step: Solver::DEFAULT_MAX_STEP,
            step: 5e-5,
        }
    }
}

/// `[sensing]`: Gaussian noise on what the controller measures (standard deviations per group)
/// and the controller's rate. Without `rate` the controller is continuous and exact.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingSection {
    /// Controller rate [Hz]; absent: continuous control.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// Noise on x, y [m].
    pub position: f64,
    /// Noise on θ [rad].
    pub heading: f64,
    /// Noise on the joint angles [rad].
    pub joints: f64,
    /// Noise on the reduced velocities `(η, q̇_r)` [m/s, rad/s].
    pub velocities: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl SensingSection {
    fn sensing(&self) -> Result<Option<Sensing>, InvalidValue> {
        let noise = Noise {
            position: self.position,
            heading: self.heading,
            joints: self.joints,
            velocities: self.velocities,
        };
        for (name, v) in [
            ("position", noise.position),
            ("heading", noise.heading),
            ("joints", noise.joints),
            ("velocities", noise.velocities),
        ] {
            check(
                &format!("sensing.{name}"),
                v,
                v >= 0.0,
                "a finite number ≥ 0",
            )?;
        }
        let Some(rate) = self.rate else {
            if noise != Noise::default() {
                let allowed =
                    "0 unless `sensing.rate` is given: noise is drawn at the controller's ticks";
                return Err(invalid("sensing", "(noise without a rate)", allowed));
            }
            return Ok(None);
        };
        check("sensing.rate", rate, rate > 0.0, "a finite number > 0 [Hz]")?;
        Ok(Some(Sensing {
            rate,
            noise,
            seed: self.seed,
        }))
    }
}

/// `[output]`: sampling of the written trajectory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Samples are written at every multiple of this period [s].
    pub sample_period: f64,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            sample_period: 0.01,
        }
    }
}

/// A value that is not allowed, with the key it was given for.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidValue {
    /// Dotted key, e.g. `platform.mass` or `arm.link_masses.2`.
    pub key: String,
    /// The value as written.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

impl fmt::Display for InvalidValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` = {} is not allowed: it must be {}",
            self.key, self.value, self.allowed
        )
    }
}

impl std::error::Error for InvalidValue {}

fn invalid(key: impl Into<String>, value: impl fmt::Display, allowed: &str) -> InvalidValue {
    InvalidValue {
        key: key.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

fn check(key: &str, value: f64, ok: bool, allowed: &str) -> Result<(), InvalidValue> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(invalid(key, value, allowed))
    }
}

fn positive(key: &str, value: f64) -> Result<(), InvalidValue> {
    check(key, value, value > 0.0, "a finite number > 0")
}

fn finite_all(key: &str, values: &[f64]) -> Result<(), InvalidValue> {
    for (i, &v) in values.iter().enumerate() {
        check(&format!("{key}.{i}"), v, true, "a finite number")?;
    }
    Ok(())
}

fn one_of(key: &str, value: &str, known: &[&str]) -> Result<(), InvalidValue> {
    if known.contains(&value) {
        Ok(())
    } else {
        Err(invalid(
            key,
            format!("\"{value}\""),
            &format!("one of {}", known.join(", ")),
        ))
    }
}

/// `section` with the keys of `overrides` replaced; errors name `controller_model.<table>.<key>`.
fn overridden<T>(
    section: &T,
    overrides: Option<&toml::Table>,
    table: &str,
) -> Result<T, InvalidValue>
where
    T: Clone + Serialize + serde::de::DeserializeOwned,
{
    let Some(overrides) = overrides else {
        return Ok(section.clone());
    };
    let Ok(toml::Value::Table(mut base)) = toml::Value::try_from(section) else {
        return Err(invalid(table, "?", "a table"));
    };
    for (key, value) in overrides {
        let full = format!("controller_model.{table}.{key}");
        if !base.contains_key(key) {
            return Err(invalid(full, value, &format!("a key of [{table}]")));
        }
        base.insert(key.clone(), value.clone());
    }
    toml::Value::Table(base).try_into().map_err(|e| {
        invalid(
            format!("controller_model.{table}"),
            "(overrides)",
            &e.to_string(),
        )
    })
}

/// A robot from its three descriptions; errors are keyed under `prefix` (`""` for the plant).
fn build_robot(
    platform: &PlatformParams,
    arm: &ArmParams,
    terrain: &Terrain,
    prefix: &str,
) -> Result<Robot, InvalidValue> {
    use mobman_dynamics::Error as E;
    let keyed = |table: &str, e: &rex_model::Error| match e {
        rex_model::Error::InvalidParameter {
            name,
            value,
            allowed,
        } => invalid(format!("{prefix}{table}.{name}"), value, allowed),
        other => invalid(
            format!("{prefix}{table}"),
            "(this choice)",
            &other.to_string(),
        ),
    };
    let platform = rex_model::Platform::new(platform.clone()).map_err(|e| keyed("platform", &e))?;
    Robot::new(platform, arm.clone(), terrain.clone()).map_err(|e| match e {
        E::Platform(e) => keyed("platform", &e),
        E::Terrain(e) => keyed("terrain", &e),
        E::InvalidArmParameter {
            name,
            index,
            value,
            allowed,
        } => invalid(format!("{prefix}arm.{name}.{index}"), value, allowed),
        other => invalid(format!("{prefix}arm"), "(this choice)", &other.to_string()),
    })
}

/// `[controller_model]`: parts of the robot's description the controller believes differently
/// from the plant, e.g. `[controller_model.terrain] lateral_friction = 0.3`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelOverrides {
    /// Keys of `[platform]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platform: Option<toml::Table>,
    /// Keys of `[arm]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<toml::Table>,
    /// Keys of `[terrain]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terrain: Option<toml::Table>,
}

/// Names of the trajectory kinds, kinematic and dynamic controllers a scenario may ask for.
pub const TRAJECTORY_KINDS: [&str; 3] = ["circle", "square", "line"];
/// Known kinematic controllers.
pub const KINEMATIC_CONTROLLERS: [&str; 1] = ["samson"];
/// Known dynamic controllers.
pub const DYNAMIC_CONTROLLERS: [&str; 2] = ["factitious-force", "artificial-constraint"];
/// Known integration methods.
pub const SOLVERS: [&str; 2] = ["bdf", "rk4"];

impl Trajectory {
    fn validate(&self) -> Result<(), InvalidValue> {
        one_of("trajectory.kind", &self.kind, &TRAJECTORY_KINDS)?;
        let (circle, square) = (self.kind == "circle", self.kind == "square");
        let keys = [
            ("radius", self.radius, circle),
            ("rate", self.rate, circle),
            ("side", self.side, square),
            ("speed", self.speed, !circle),
        ];
        for (name, value, needed) in keys {
            let key = format!("trajectory.{name}");
            match (value, needed) {
                (Some(v), false) => {
                    return Err(invalid(
                        key,
                        v,
                        &format!("absent for kind \"{}\"", self.kind),
                    ));
                }
                (None, true) => {
                    let allowed = format!("given for kind \"{}\"", self.kind);
                    return Err(invalid(key, "(missing)", &allowed));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

impl Scenario {
    /// Reads and checks a scenario file; errors name the file.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read scenario file {}", path.display()))?;
        Self::parse(&text).with_context(|| format!("in scenario file {}", path.display()))
    }

    /// Checks a scenario given as a TOML table (a sweep's base with its overrides applied).
    pub fn from_table(table: toml::Table) -> anyhow::Result<Self> {
        let scenario: Scenario = toml::Value::Table(table).try_into()?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Parses and checks a scenario from TOML text.
    pub fn parse(text: &str) -> anyhow::Result<Self> {
        let scenario: Scenario = toml::from_str(text)?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Checks every value, naming the first bad key.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        positive("duration", self.duration)?;
        self.trajectory.validate()?;
        finite_all("arm_trajectory.offset", &self.arm_trajectory.offset)?;
        finite_all("arm_trajectory.amplitude", &self.arm_trajectory.amplitude)?;
        finite_all("arm_trajectory.frequency", &self.arm_trajectory.frequency)?;
        finite_all("initial.pose", &self.initial.pose)?;
        finite_all("initial.arm", &self.initial.arm)?;
        let c = &self.controller;
        one_of("controller.kinematic", &c.kinematic, &KINEMATIC_CONTROLLERS)?;
        one_of("controller.dynamic", &c.dynamic, &DYNAMIC_CONTROLLERS)?;
        let solver = &self.solver;
        one_of("solver.method", &solver.method, &SOLVERS)?;
        let rtol_ok = solver.rtol >= 1e-13 && solver.rtol < 1.0;
        check(
            "solver.rtol",
            solver.rtol,
            rtol_ok,
            "a number in [1e-13, 1)",
        )?;
        positive("solver.atol", solver.atol)?;
        positive("solver.max_step", solver.max_step)?;
        let step_ok = solver.step > 0.0 && solver.step <= self.duration;
        check(
            "solver.step",
            solver.step,
            step_ok,
            "a number > 0 and at most the duration",
        )?;
        let sp = self.output.sample_period;
        let sp_ok = sp > 0.0 && sp <= self.duration && self.duration / sp <= 1e7;
        let allowed = "a number > 0, at most the duration, giving at most 1e7 samples";
        check("output.sample_period", sp, sp_ok, allowed)?;
        // The libraries check the ranges of what they build (platform, arm, terrain,
        // trajectories, gains); their errors come back keyed.
        self.simulation().map(|_| ())
    }

    /// The closed-loop simulation this scenario describes.
    pub fn simulation(&self) -> Result<Simulation, InvalidValue> {
        use mobman_controllers as ctl;
        let plant = self.robot()?;
        let keyed = |table: &'static str| {
            move |e: ctl::Error| match e {
                ctl::Error::InvalidParameter {
                    name,
                    value,
                    allowed,
                } => invalid(format!("{table}.{name}"), value, allowed),
                other => invalid(table, "(this choice)", &other.to_string()),
            }
        };
        let t = &self.trajectory;
        let platform: Box<dyn ctl::PlatformTrajectory> = match t.kind.as_str() {
            "circle" => Box::new(
                ctl::Circle::new(t.radius.unwrap_or(f64::NAN), t.rate.unwrap_or(f64::NAN))
                    .map_err(keyed("trajectory"))?,
            ),
            "square" => Box::new(
                ctl::Square::new(t.side.unwrap_or(f64::NAN), t.speed.unwrap_or(f64::NAN))
                    .map_err(keyed("trajectory"))?,
            ),
            _ => {
                Box::new(ctl::Line::new(t.speed.unwrap_or(f64::NAN)).map_err(keyed("trajectory"))?)
            }
        };
        let a = &self.arm_trajectory;
        let joints = Box::new(ctl::SineArm {
            offset: a.offset.into(),
            amplitude: a.amplitude.into(),
            frequency: a.frequency.into(),
        });
        let c = &self.controller;
        let model = self.controller_robot()?;
        let believed = model.as_ref().unwrap_or(&plant);
        let samson = ctl::Samson::new(c.k1, c.k2, believed.platform().params().half_width)
            .map_err(keyed("controller"))?;
        let (kinematic, dynamic): (
            Box<dyn ctl::KinematicController>,
            Box<dyn ctl::DynamicController>,
        ) = match c.dynamic.as_str() {
            "artificial-constraint" => (
                Box::new(ctl::PointAhead::new(samson, c.x0).map_err(keyed("controller"))?),
                Box::new(ctl::ArtificialConstraint::new(c.kd, c.x0).map_err(keyed("controller"))?),
            ),
            _ => (
                Box::new(samson),
                Box::new(ctl::FactitiousForce::new(c.kd).map_err(keyed("controller"))?),
            ),
        };
        let controllers = Controllers {
            kinematic,
            arm: ctl::SlotineLi::new(c.lambda).map_err(keyed("controller"))?,
            dynamic,
        };
        let mut initial = State::zeros();
        initial
            .fixed_rows_mut::<3>(0)
            .copy_from_slice(&self.initial.pose);
        initial
            .fixed_rows_mut::<5>(5)
            .copy_from_slice(&self.initial.arm);
        let s = &self.solver;
        let solver = match s.method.as_str() {
            "rk4" => Solver::Rk4 { step: s.step },
            _ => Solver::Bdf {
                rtol: s.rtol,
                atol: s.atol,
                max_step: s.max_step,
            },
        };
        Ok(Simulation {
            plant,
            model,
            references: References { platform, joints },
            controllers,
            initial,
            duration: self.duration,
            solver,
            sample_period: self.output.sample_period,
            sensing: self.sensing.sensing()?,
        })
    }

    /// The robot this scenario describes, with library errors turned into keyed errors.
    pub fn robot(&self) -> Result<Robot, InvalidValue> {
        build_robot(&self.platform, &self.arm, &self.terrain, "")
    }

    /// The controller's model of the robot: the plant's description with the overrides of
    /// `[controller_model]`; `None` without that table (the controller then uses the plant).
    pub fn controller_robot(&self) -> Result<Option<Robot>, InvalidValue> {
        let Some(o) = &self.controller_model else {
            return Ok(None);
        };
        let platform = overridden(&self.platform, o.platform.as_ref(), "platform")?;
        let arm = overridden(&self.arm, o.arm.as_ref(), "arm")?;
        let terrain = overridden(&self.terrain, o.terrain.as_ref(), "terrain")?;
        build_robot(&platform, &arm, &terrain, "controller_model.").map(Some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_default_is_the_paper_circle() {
        assert_eq!(Scenario::parse(PAPER_CIRCLE).unwrap(), Scenario::default());
    }

    #[test]
    fn the_paper_square_differs_only_in_name_and_trajectory() {
        let text = include_str!("../../../scenarios/paper-square.toml");
        let square = Scenario::parse(text).unwrap();
        let expected = Scenario {
            name: "paper-square".into(),
            trajectory: Trajectory {
                kind: "square".into(),
                radius: None,
                rate: None,
                side: Some(10.0),
                speed: Some(1.0),
            },
            ..Scenario::default()
        };
        assert_eq!(square, expected);
    }

    #[test]
    fn missing_tables_take_the_defaults() {
        let s = Scenario::parse("name = \"x\"\n[controller]\nkd = 100.0\n").unwrap();
        assert_eq!(s.controller.kd, 100.0);
        assert_eq!(s.platform, PlatformParams::default());
    }
}
