//! What mobman reports, computed once for the command-line tool and the Python package: a
//! run's `summary.json` (its status, metrics and solver statistics, [`RunSummary`]), its
//! files' text ([`push_csv_numbers`], [`write_summary`]) and the model's terms at a state
//! (`mobman inspect`, [`terms_at`]).
//!
//! The metrics are named once, in a fixed order ([`metric_fields`]): the same names are the
//! keys of `summary.json`'s `metrics`, the columns of a sweep's `results.csv` and the keys of
//! the Python package's `metrics`.
//!
//! ```
//! use mobman_report::{RunSummary, Status, metric_names, terms_at};
//! use mobman_scenario::Scenario;
//!
//! let mut scenario = Scenario::default(); // the paper circle
//! scenario.duration = 0.5;
//! let built = scenario.build()?;
//! let result = built.run().run_summary();
//! let summary = RunSummary::new(&scenario, built.chain(), &result);
//! assert_eq!(summary.status, Status::Ok);
//! let metrics = summary.metrics.as_ref().unwrap();
//! for name in metric_names(built.joints()) {
//!     assert!(metrics[&name].is_finite(), "{name}");
//! }
//! let mut json = Vec::new();
//! mobman_report::write_summary(&mut json, &summary)?;
//! assert_eq!(serde_json::from_slice::<RunSummary>(&json)?, summary);
//!
//! let q = [0.0; 10];
//! let w = [0.0; 8];
//! let terms = terms_at(&scenario, &q, &w)?;
//! assert_eq!(terms["M"].as_array().unwrap().len(), 10); // M is 10 × 10
//! assert!(terms_at(&scenario, &q[..9], &w).is_err());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod error;
mod files;
mod inspect;
mod summary;

pub use error::Error;
pub use files::{push_csv_numbers, write_summary};
pub use inspect::{terms, terms_at};
pub use summary::{
    ActuatorLimit, JointLimit, JointLimits, Numbers, OutsidePlant, RunSummary, SolverStats, Status,
    is_bad_input, metric_fields, metric_names,
};
