//! What mobman draws of a run, for every front end (the `mobman` CLI, and the Python package
//! in time): the figures of one run (the paper's Figs. 5-8 and the signals behind them), the 3D
//! animation page `animation.html` and the top-view `animation.gif`, the overlays of two or
//! more runs, and the figures of a sweep. Every file is written atomically ([`atomic`]).
//!
//! A run's samples are [`Rows`] laid out as [`Columns`](mobman_sim::Columns) says, those of
//! `trajectory.csv`; a long run's are thinned as they arrive ([`Thinning`]) to what is drawn
//! ([`Drawn`]). Then [`figures::write_all`] writes the figures, [`animation::write`] the page
//! and the GIF (from the run's [`Built`](mobman_scenario::Built): its robot, its URDF chain),
//! [`compare::write_all`] the overlays and [`sweep::write_all`] a sweep's figures.
//!
//! ```
//! use mobman_draw::{Rows, Thinning, figures};
//! use rex_model::PatchedTerrain;
//!
//! // Three samples of a 5R arm's run (the columns of `trajectory.csv`), made up.
//! let columns = mobman_sim::Columns::new(5, &["eta3r"]);
//! let mut rows = Rows::new(columns.clone(), 3);
//! for t in [0.0, 0.5, 1.0] {
//!     let row: Vec<f64> = (0..columns.len()).map(|i| t * (i + 1) as f64).collect();
//!     rows.push(&row);
//! }
//! let drawn = Thinning::of(&rows, 3, 2);
//! assert_eq!(drawn.rows.signal(columns.t()), [0.0, 1.0]);
//!
//! let dir = tempfile::tempdir()?;
//! let terrain = PatchedTerrain::new(Default::default(), Vec::new())?;
//! figures::write_all(dir.path(), "example", &rows, &terrain)?;
//! assert!(dir.path().join("path.png").exists() && dir.path().join("torques.svg").exists());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod animation;
pub mod atomic;
pub mod compare;
pub mod figures;
mod frames;
mod plot;
pub mod rundir;
pub mod sweep;

pub use frames::{Drawn, Rows, Thinning};
