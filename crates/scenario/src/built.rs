//! A scenario built: its simulation and the view of its robot that a report or a drawing needs.

use mobman_sim::{Columns, Run};
use mobman_urdf::Chain;
use nalgebra::{Isometry3, Vector3};
use rex_model::PlatformParams;

/// What [`crate::Scenario::build`] gives: the run, ready to go, and what its consumers need to
/// know of the robot (the platform's parameters, the size of its arm, the layout of a sample row, the URDF chain with its
/// names, limits and visuals, the arm's frames at a configuration), so that none of them
/// builds the robot again or reads its URDF file a second time.
pub struct Built {
    run: Box<dyn Run>,
    chain: Option<Chain>,
    platform: PlatformParams,
    total_mass: f64,
}

impl Built {
    /// The run `run` of a platform of parameters `platform` and an arm whose URDF chain is
    /// `chain` (`None` for the 5R), of `total_mass` in all.
    pub(crate) fn new(
        run: Box<dyn Run>,
        chain: Option<Chain>,
        platform: PlatformParams,
        total_mass: f64,
    ) -> Self {
        Self {
            run,
            chain,
            platform,
            total_mass,
        }
    }

    /// The simulation.
    pub fn run(&self) -> &dyn Run {
        self.run.as_ref()
    }

    /// The simulation alone (what a sweep keeps).
    pub fn into_run(self) -> Box<dyn Run> {
        self.run
    }

    /// The number of arm joints.
    pub fn joints(&self) -> usize {
        self.run.layout().joints()
    }

    /// Where each signal sits in a sample row.
    pub fn layout(&self) -> Columns {
        self.run.layout()
    }

    /// The chain of a URDF arm (`[arm] urdf`): joint names, kinds, limits and the links'
    /// visuals; `None` for the 5R.
    pub fn chain(&self) -> Option<&Chain> {
        self.chain.as_ref()
    }

    /// The platform's parameters (its size, as a drawing shows it).
    pub fn platform(&self) -> &PlatformParams {
        &self.platform
    }

    /// The mass resting on the wheels, the platform's `m_t` plus the arm's with its payload
    /// \[kg\].
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The arm's link frames in the platform frame at the joint coordinates `joints`.
    pub fn link_frames(&self, joints: &[f64]) -> Vec<Isometry3<f64>> {
        self.run.link_frames(joints)
    }

    /// The arm's tool point in the platform frame at the joint coordinates `joints`.
    pub fn tool_point(&self, joints: &[f64]) -> Vector3<f64> {
        self.run.tool_point(joints)
    }
}
