//! Closed-loop simulation of a skid-steering mobile manipulator (docs/model.md, Closed loop and integration).
//!
//! A [`Simulation`] of an arm of `N` joints (`W = N + 3` body coordinates and reduced
//! velocities) holds the plant (a [`mobman_dynamics::Robot`]), optionally a different model of
//! it for the controller, the desired motions ([`References`]), the [`Controllers`], the
//! [`Initial`] state and the [`Solver`]. [`Simulation::run`] integrates the closed loop
//! `z = (q, w, c)` (its [`Layout`]: `5 + N` coordinates, `3 + N` velocities and the dynamic
//! controller's own state `c`) with one stepper of `mobman-ode` for the whole run, stopping at
//! every discontinuity the references declare (and every controller tick) and restarting the
//! method where `f` jumps, and hands a [`Sample`] of every signal to a sink at each multiple of
//! the sample period, from the stepper's dense output; it returns a [`Summary`] with the
//! solver's work and the tracking [`Metrics`]. A run that diverges stops with
//! [`SimError::Diverged`], saying when, why and in which state. A [`Cancel`] flag set from
//! another thread stops a run early ([`Simulation::run_cancellable`]).
//!
//! [`Run`] drives a simulation of any arm size through one object-safe interface, a sample as
//! a row of the named [`Columns`] of `trajectory.csv`: what a command line, a sweep or a
//! binding needs. [`ExternalRun`] is the same controller, sensing and report for a plant that
//! something else integrates (MuJoCo, from the Python package's `mobman.contact`).
//!
//! ```
//! use mobman_controllers::{Circle, FactitiousForce, Limits, Samson, SineArm, SlotineLi};
//! use mobman_dynamics::Robot5R;
//! use mobman_sim::{Controller, Controllers, Initial, References, Simulation, Solver};
//! use nalgebra::SVector;
//!
//! let plant = Robot5R::default();
//! let c = plant.platform().params().half_width;
//! let references = References {
//!     platform: Box::new(Circle::new(10.0, 0.1)?),
//!     joints: Box::new(SineArm {
//!         offset: SVector::from([0.0, 0.5, 0.1, 0.1, 0.3]),
//!         amplitude: SVector::from([3.0, 0.0, 0.0, 0.0, 0.0]),
//!         frequency: SVector::from([0.5, 0.0, 0.0, 0.0, 0.0]),
//!     }),
//! };
//! let laws = Controllers {
//!     kinematic: Box::new(Samson::new(1.0, 1.0, c)?),
//!     arm: Box::new(SlotineLi::new(1.0)?),
//!     dynamic: Box::new(FactitiousForce::new(300.0)?),
//! };
//! let duration = 2.0;
//! let sim = Simulation {
//!     // The controller on the plant's own model, without limits.
//!     controller: Controller::new(plant.clone(), references, laws, Limits::default(), duration),
//!     plant,
//!     // At rest at (x, y, θ) = (0.5, −0.5, 0), the joints at zero.
//!     initial: Initial::at_rest(SVector::from([0.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])),
//!     duration,
//!     solver: Solver::default(),
//!     sample_period: 0.1,
//!     sensing: None,
//!     // A divergence would state its cause and state, without advice.
//!     advice: Default::default(),
//! };
//! let mut last = None;
//! let summary = sim.run(|s| last = Some(s.t)).unwrap();
//! assert!(summary.metrics.position.rms > 0.0);
//! assert!(summary.metrics.max_factitious < 1e-6);
//! assert_eq!(last.unwrap(), 2.0);
//! # Ok::<(), mobman_controllers::Error>(())
//! ```
#![deny(missing_docs)]

mod cancel;
mod closed_loop;
mod erased;
mod external;
mod grid;
mod metrics;
mod plant;
mod rows;
mod sensing;
mod simulation;

pub use cancel::Cancel;
pub use closed_loop::{ClosedLoop, Layout, LoopError, Sample};
pub use erased::Run;
pub use external::{ExternalRun, ExternalStep, SLIP_COLUMNS};
pub use grid::METRICS_PERIOD;
pub use metrics::{ErrorStats, Metrics};
pub use mobman_controllers::{Controller, Controllers, References};
pub use mobman_ode::Pair;
pub use plant::{PlantRun, PlantStep};
pub use rows::Columns;
pub use sensing::{Noise, Sensing, standard_normal};
pub use simulation::{
    Advice, Divergence, Initial, InvalidSetting, SimError, Simulation, Solver, Summary,
};
