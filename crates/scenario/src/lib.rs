//! Scenario files of mobman (docs/cli.md, Scenario files): a TOML description of the robot, the terrain, the desired
//! motion, the controllers, the solver and the sampling, read into a [`Scenario`] and turned
//! into a closed-loop simulation, behind [`mobman_sim::Run`] whatever the arm's size, with the
//! view of its robot that reports and drawings need ([`Built`]).
//!
//! Every table may be left out and takes the paper circle's values ([`Scenario::default`] is
//! `scenarios/paper-circle.toml`). Kinds are tagged enums: `[trajectory] kind`
//! ([`Trajectory`]), `[controller] kinematic` and `dynamic` ([`Kinematic`], [`Dynamic`]),
//! `[solver] method` ([`SolverSection`]), each with its own keys. Reading a file checks the
//! schema (known keys and kinds, types, arrays of exactly their length); building the
//! simulation checks the values, in one step with building it. Every [`Error`] names the file,
//! the dotted key, the value and what is allowed, and the lists of allowed names and keys come
//! from the types themselves:
//!
//! ```text
//! in scenario file my.toml: `trajectory.kind` = "ellipse" is not allowed: it must be one of `circle`, `square`, `line`, `waypoints`, `table`
//! in scenario file my.toml: `trajectory.side`: unknown key for kind = "circle", expected `radius` or `rate`
//! in scenario file my.toml: `controller.kd` = "high" is not allowed: invalid type: string "high", expected a number or an array of numbers (one per reduced velocity)
//! in scenario file my.toml: `platform.mass` = -42 is not allowed: it must be a finite number > 0
//! ```
//!
//! ```
//! use mobman_scenario::Scenario;
//!
//! let mut scenario = Scenario::default(); // the paper circle
//! scenario.duration = 1.0;
//! let built = scenario.build()?;
//! let layout = built.layout();
//! let mut last = Vec::new();
//! let summary = built
//!     .run()
//!     .run_rows(&mut |row| last = row.to_vec())
//!     .expect("the paper circle does not diverge");
//! assert_eq!(last[layout.t()], 1.0);
//! assert_eq!(built.tool_point(&last[layout.q(1)..=layout.q(5)]).len(), 3);
//! assert!(summary.metrics.position.rms < 1.0);
//!
//! let text = scenario.to_toml();
//! assert_eq!(Scenario::parse(&text)?, scenario);
//! assert!(Scenario::parse("[trajectory]\nkind = \"ellipse\"").is_err());
//! # Ok::<(), mobman_scenario::Error>(())
//! ```
#![deny(missing_docs)]

mod arm;
mod build;
mod built;
mod check;
mod document;
mod error;
mod references;
mod sections;
mod table;

use std::path::Path;

use mobman_dynamics::Robot;
use mobman_sim::Run;
use rex_model::PlatformParams;
use serde::{Deserialize, Serialize};

pub use built::Built;
pub use error::{Error, abridged, abridged_lines};
pub use mobman_urdf;
pub use sections::{
    Arm, ArmTrajectory, Controller, Dynamic, Initial, JointTorque, Kd, Kinematic, LimitsSection,
    ModelOverrides, Output, Payload, SensingSection, SolverSection, TerrainSection, Tolerances,
    Trajectory, UrdfWord,
};

/// The crate's error under the name the other crates use.
pub type ScenarioError = Error;

/// The built-in default, `scenarios/paper-circle.toml`: the paper's circle (docs/model.md, Controllers: Desired motions).
pub const PAPER_CIRCLE: &str = include_str!("../../../scenarios/paper-circle.toml");

/// A whole scenario. Every table may be left out and then takes the paper circle's values.
///
/// Read it with [`Scenario::load`] or [`Scenario::parse`]: they fill in the kinds left out
/// (`solver.method`, `controller.kinematic`, `controller.dynamic`) and name the keys in errors;
/// serde's `Deserialize` alone does neither.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Name of the scenario, used for the default output directory.
    pub name: String,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Platform parameters.
    pub platform: PlatformParams,
    /// Arm parameters.
    pub arm: Arm,
    /// Terrain and gravity, with the plant's patches.
    pub terrain: TerrainSection,
    /// Desired platform motion.
    pub trajectory: Trajectory,
    /// Desired joint motion.
    #[serde(default = "ArmTrajectory::unwritten")]
    pub arm_trajectory: ArmTrajectory,
    /// Initial state.
    #[serde(default = "Initial::unwritten")]
    pub initial: Initial,
    /// Controller choice and gains.
    pub controller: Controller,
    /// What the controller believes about the robot, where it differs from the plant.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub controller_model: Option<ModelOverrides>,
    /// Actuator limits.
    #[serde(skip_serializing_if = "LimitsSection::is_empty")]
    pub limits: LimitsSection,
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
            arm: Arm::default(),
            terrain: TerrainSection::default(),
            trajectory: Trajectory::default(),
            arm_trajectory: ArmTrajectory::default(),
            initial: Initial::default(),
            controller: Controller::default(),
            controller_model: None,
            limits: LimitsSection::default(),
            sensing: SensingSection::default(),
            solver: SolverSection::default(),
            output: Output::default(),
        }
    }
}

impl Scenario {
    /// Reads a scenario file and checks its schema; errors name the file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            file: path.to_path_buf(),
            cause: source,
        })?;
        let mut scenario = Self::parse(&text).map_err(|e| e.in_file(path))?;
        scenario.resolve_paths(path.parent().unwrap_or(Path::new("")));
        Ok(scenario)
    }

    /// Makes the relative `[arm] urdf` paths (of the plant and of `[controller_model.arm]`)
    /// absolute, relative to `dir` (the scenario file's folder, or the working directory for
    /// `""`), so that the scenario written back (`to_toml`, summary.json) finds the same file
    /// from anywhere.
    pub fn resolve_paths(&mut self, dir: &Path) {
        if let Some(urdf) = &mut self.arm.urdf {
            *urdf = resolve_path(urdf, dir);
        }
        for folder in &mut self.arm.package_dirs {
            *folder = resolve_path(folder, dir);
        }
        if let Trajectory::Table { file } = &mut self.trajectory {
            *file = resolve_path(file, dir);
        }
        if let ArmTrajectory::Table { file } = &mut self.arm_trajectory {
            *file = resolve_path(file, dir);
        }
        if let Some(arm) = self.controller_model.as_mut().and_then(|o| o.arm.as_mut()) {
            resolve_arm(arm, dir);
        }
    }

    /// Reads a scenario from TOML text and checks its schema: known keys and kinds, types,
    /// arrays of exactly their length. The values are checked by [`Scenario::simulation`].
    pub fn parse(text: &str) -> Result<Self, Error> {
        document::parse(text)
    }

    /// [`Scenario::parse`] of a TOML table (a sweep's base with its swept keys set).
    pub fn from_toml(table: &toml::Table) -> Result<Self, Error> {
        // Through the text, so that errors are keyed like a file's.
        Self::parse(&table.to_string())
    }

    /// The scenario as TOML, every key written; [`Scenario::parse`] reads it back equal.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario is a TOML table")
    }

    /// Checks every value; the same checks as [`Scenario::build`], which builds as it
    /// checks.
    pub fn validate(&self) -> Result<(), Error> {
        self.build().map(drop)
    }

    /// The closed-loop simulation this scenario describes with the view of its robot, its
    /// values checked as it is built; an error names the first bad key.
    pub fn build(&self) -> Result<Built, Error> {
        check::values(self)?;
        build::dispatch(self, build::Simulate(self))
    }

    /// The simulation of [`Scenario::build`] alone.
    pub fn simulation(&self) -> Result<Box<dyn Run>, Error> {
        self.build().map(Built::into_run)
    }

    /// The scenario's controller as a value that a robot's loop steps
    /// ([`mobman_controllers::StepController`]): the desired motions, the laws, the controller's
    /// model (`[controller_model]`) and `[limits]`, at `sensing.rate`, which it needs.
    pub fn controller(&self) -> Result<Box<dyn mobman_controllers::StepController>, Error> {
        check::values(self)?;
        if self.sensing.rate.is_none() {
            return Err(Error::invalid(
                "sensing.rate",
                "(not given)",
                "a controller rate [Hz]: a stepped controller holds its state and its commands \
                 from one tick to the next at that rate",
            ));
        }
        build::dispatch(self, build::Stepping(self))
    }

    /// The scenario's plant for a controller outside it ([`mobman_sim::PlantStep`]): its robot,
    /// initial state, solver and `[sensing]` noise, integrated from tick to tick under the
    /// commands it is given as the sampled-data simulation does.
    pub fn plant(&self) -> Result<Box<dyn mobman_sim::PlantStep>, Error> {
        check::values(self)?;
        build::dispatch(self, build::Outside(self))
    }

    /// The scenario's controller, sensing noise and sampling for a plant that something else
    /// integrates ([`mobman_sim::ExternalStep`]), its rows with the columns `extra` after
    /// mobman's; it needs `sensing.rate`, the rate at which that plant calls the controller.
    pub fn external(&self, extra: Vec<String>) -> Result<Box<dyn mobman_sim::ExternalStep>, Error> {
        check::values(self)?;
        if self.sensing.rate.is_none() {
            return Err(Error::invalid(
                "sensing.rate",
                "(not given)",
                "a controller rate [Hz]: an outside plant calls the controller at its ticks and \
                 holds the commands in between",
            ));
        }
        build::dispatch(self, build::External(self, extra))
    }

    /// The number of arm joints (the 5R's five; a URDF arm's movable joints on its chain); an
    /// error keyed `arm.…` if the URDF file cannot be read or has no such chain.
    pub fn joints(&self) -> Result<usize, Error> {
        build::arm_model(&self.arm, "").map(|arm| arm.joints())
    }

    /// The number of arm joints of the plant, built and checked (an error says what is wrong
    /// with `[platform]`, `[arm]` or `[terrain]`).
    pub fn plant_joints(&self) -> Result<usize, Error> {
        build::dispatch(self, build::Joints)
    }

    /// Calls `visitor` with the plant (the robot of `[platform]`, `[arm]` and `[terrain]`),
    /// typed by its arm's number of joints; the plant's build error is the visitor's.
    pub fn with_robot<V: WithRobot>(&self, visitor: V) -> Result<V::Output, V::Error> {
        build::dispatch(self, build::Visit(visitor))?
    }
}

/// `path` absolute, relative to `dir` if it is relative: its folder resolved by the file system
/// (symlinks followed, `..` and `.` removed), the file's name as written; a path whose folder
/// does not exist is made absolute only (the missing file is reported when the arm is built).
pub fn resolve_path(path: &str, dir: &Path) -> String {
    // As the operating system resolves it: `..` after a symlinked folder is the parent of the
    // folder it links to, so the existing folders are resolved by the file system, not by
    // text (the file's own name is kept: a linked URDF file stays where it was named).
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let joined = dir.join(path);
    let real = match (joined.parent(), joined.file_name()) {
        (Some(parent), Some(name)) => std::fs::canonicalize(parent).map(|p| p.join(name)),
        _ => std::fs::canonicalize(&joined),
    };
    real.or_else(|_| std::path::absolute(&joined))
        .unwrap_or(joined)
        .to_string_lossy()
        .into_owned()
}

/// The file named by `key` of a table (`[arm] urdf`, a table path's `file`) resolved against
/// `dir`.
fn resolve_in(table: &mut toml::Table, key: &str, dir: &Path) {
    if let Some(toml::Value::String(file)) = table.get_mut(key) {
        *file = resolve_path(file, dir);
    }
}

/// An `[arm]` table's `urdf` and `package_dirs` resolved against `dir`.
fn resolve_arm(arm: &mut toml::Table, dir: &Path) {
    resolve_in(arm, "urdf", dir);
    if let Some(toml::Value::Array(folders)) = arm.get_mut("package_dirs") {
        for folder in folders {
            if let toml::Value::String(f) = folder {
                *f = resolve_path(f, dir);
            }
        }
    }
}

/// The `[arm] urdf` paths of a scenario file's table as written (the plant's and
/// `[controller_model.arm]`'s) resolved against `dir`, the scenario file's folder: for whoever
/// keeps the table and reads it again elsewhere (a sweep's base).
pub fn resolve_table_paths(table: &mut toml::Table, dir: &Path) {
    if let Some(toml::Value::Table(arm)) = table.get_mut("arm") {
        resolve_arm(arm, dir);
    }
    for section in ["trajectory", "arm_trajectory"] {
        if let Some(toml::Value::Table(t)) = table.get_mut(section) {
            resolve_in(t, "file", dir);
        }
    }
    let model = table
        .get_mut("controller_model")
        .and_then(|m| m.as_table_mut());
    if let Some(toml::Value::Table(arm)) = model.and_then(|m| m.get_mut("arm")) {
        resolve_arm(arm, dir);
    }
}

/// What to do with a scenario's plant whatever its arm's size ([`Scenario::with_robot`]): a
/// URDF arm's number of joints is known only once its file is read, and this is where it
/// becomes the const `N` (1 to 7, `W = N + 3`) of the typed model.
pub trait WithRobot {
    /// What the visit gives.
    type Output;

    /// What the visit may fail with, a scenario's [`Error`] (its plant not built) among them.
    type Error: From<Error>;

    /// Does the work on the plant.
    fn with<const N: usize, const W: usize>(
        self,
        robot: Robot<N, W>,
    ) -> Result<Self::Output, Self::Error>;
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_adaptive;
#[cfg(test)]
mod tests_tagged;
