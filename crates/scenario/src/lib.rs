//! Scenario files of mobman (docs/cli.md, Scenario files): a TOML description of the robot, the terrain, the desired
//! motion, the controllers, the solver and the sampling, read into a [`Scenario`] and turned
//! into a closed-loop simulation, behind [`mobman_sim::Run`] whatever the arm's size.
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
//! in scenario file my.toml: `trajectory.kind` = "ellipse" is not allowed: it must be one of `circle`, `square`, `line`
//! in scenario file my.toml: `trajectory.side`: unknown key for kind = "circle", expected `radius` or `rate`
//! in scenario file my.toml: `platform.mass` = -42 is not allowed: it must be a finite number > 0
//! ```
//!
//! ```
//! use mobman_scenario::Scenario;
//!
//! let mut scenario = Scenario::default(); // the paper circle
//! scenario.duration = 1.0;
//! let simulation = scenario.simulation()?;
//! let columns = simulation.columns();
//! let mut last = Vec::new();
//! let summary = simulation
//!     .run_rows(&mut |row| last = row.to_vec())
//!     .expect("the paper circle does not diverge");
//! assert_eq!(last[columns.iter().position(|c| c == "t").unwrap()], 1.0);
//! assert!(summary.metrics.position.rms < 1.0);
//!
//! let text = scenario.to_toml();
//! assert_eq!(Scenario::parse(&text)?, scenario);
//! assert!(Scenario::parse("[trajectory]\nkind = \"ellipse\"").is_err());
//! # Ok::<(), mobman_scenario::Error>(())
//! ```
#![deny(missing_docs)]

mod build;
mod check;
mod document;
mod error;
mod sections;

use std::path::Path;

use mobman_dynamics::Robot5R;
use mobman_sim::Run;
use rex_model::PlatformParams;
use serde::{Deserialize, Serialize};

pub use error::Error;
pub use sections::{
    Arm, ArmTrajectory, Controller, Dynamic, Initial, Kinematic, ModelOverrides, Output,
    SensingSection, SolverSection, TerrainSection, Trajectory,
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
            arm: Arm::default(),
            terrain: TerrainSection::default(),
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

impl Scenario {
    /// Reads a scenario file and checks its schema; errors name the file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text).map_err(|e| e.in_file(path))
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

    /// Checks every value; the same checks as [`Scenario::simulation`], which builds as it
    /// checks.
    pub fn validate(&self) -> Result<(), Error> {
        self.simulation().map(drop)
    }

    /// The closed-loop simulation this scenario describes, its values checked as it is built;
    /// an error names the first bad key.
    pub fn simulation(&self) -> Result<Box<dyn Run>, Error> {
        check::values(self)?;
        let simulation = build::simulation(self)?;
        simulation.validate().map_err(build::setting)?;
        Ok(Box::new(simulation))
    }

    /// The number of arm joints (the 5R's five; a URDF arm's movable joints on its chain).
    pub fn joints(&self) -> usize {
        5
    }

    /// The plant: the robot of `[platform]`, `[arm]` and `[terrain]` with its patches.
    pub fn robot(&self) -> Result<Robot5R, Error> {
        let ground = build::robot(&self.platform, &self.arm, &self.terrain.ground(), "")?;
        build::with_patches(ground, self)
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_adaptive;
