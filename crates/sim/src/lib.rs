//! Closed-loop simulation of a skid-steering mobile manipulator (spec §7).
//!
//! A [`Simulation`] holds the plant (a [`mobman_dynamics::Robot`]), optionally a different
//! model of it for the controller, the desired motions ([`References`]), the [`Controllers`],
//! the initial state and the [`Solver`]. [`Simulation::run`] integrates the 19-state closed
//! loop `z = (q, w, η3r)` with one stepper of `mobman-ode` for the whole run, stopping at
//! every discontinuity the references declare (and every controller tick) and restarting the
//! method where `f` jumps, and hands a [`Sample`] of every signal to a sink at each multiple of
//! the sample period, from the stepper's dense output; it returns a [`Summary`] with the
//! solver's work and the tracking [`Metrics`]. A run that diverges stops with
//! [`SimError::Diverged`], saying when, why and in which state.
//!
//! The integrators are those of the `mobman-ode` crate: a variable-order BDF for the stiff loop
//! (the default) and a fixed-step RK4 for comparison.
//!
//! ```
//! use mobman_controllers::{Circle, FactitiousForce, Samson, SineArm, SlotineLi};
//! use mobman_dynamics::Robot;
//! use mobman_sim::{Controllers, References, Simulation, Solver, State};
//! use rex_model::Vector5;
//!
//! let plant = Robot::default();
//! let c = plant.platform().params().half_width;
//! let sim = Simulation {
//!     references: References {
//!         platform: Box::new(Circle::new(10.0, 0.1)?),
//!         joints: Box::new(SineArm {
//!             offset: Vector5::new(0.0, 0.5, 0.1, 0.1, 0.3),
//!             amplitude: Vector5::new(3.0, 0.0, 0.0, 0.0, 0.0),
//!             frequency: Vector5::new(0.5, 0.0, 0.0, 0.0, 0.0),
//!         }),
//!     },
//!     controllers: Controllers {
//!         kinematic: Box::new(Samson::new(1.0, 1.0, c)?),
//!         arm: SlotineLi::new(1.0)?,
//!         dynamic: Box::new(FactitiousForce::new(300.0)?),
//!     },
//!     plant,
//!     model: None,
//!     initial: State::from_fn(|i, _| [0.5, -0.5][..].get(i).copied().unwrap_or(0.0)),
//!     duration: 2.0,
//!     solver: Solver::default(),
//!     sample_period: 0.1,
//!     sensing: None,
//! };
//! let mut last = None;
//! let summary = sim.run(|s| last = Some(*s)).unwrap();
//! assert_eq!(summary.metrics.position.rms > 0.0, true);
//! assert!(summary.metrics.max_factitious < 1e-6);
//! assert_eq!(last.unwrap().t, 2.0);
//! # Ok::<(), mobman_controllers::Error>(())
//! ```
#![deny(missing_docs)]

mod closed_loop;
mod metrics;
mod sensing;
mod simulation;
mod spd;

pub use closed_loop::{ClosedLoop, Controllers, LoopError, References, Sample, State};
pub use metrics::{ErrorStats, Metrics};
pub use sensing::{Noise, Sensing, standard_normal};
pub use simulation::{SimError, Simulation, Solver, Summary};
