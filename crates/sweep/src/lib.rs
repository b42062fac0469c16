//! Parameter sweeps of mobman (docs/cli.md, `mobman sweep`): a sweep file names a base scenario, a
//! Cartesian `[grid]` and seeded `[random]` draws over the scenario's dotted keys
//! (`controller.kd`, `arm.link_masses.2`); [`Sweep`] expands them into numbered runs, and
//! [`Sweep::run_one`] runs one into a [`RunRow`], the row of `results.csv`. The runs go in
//! parallel in a rayon pool ([`Sweep::check`], then [`Sweep::run_each`]); the draws of a run
//! depend on its index only, so any thread, shard or order gives the same rows.
//!
//! The same dotted keys set values of a single scenario ([`with_values`]). The command-line
//! tool adds the files (results.csv, resuming, shards, plots); the Python package returns the
//! rows.
//!
//! ```
//! use mobman_sweep::{Sweep, Status};
//!
//! let temp = tempfile::tempdir()?;
//! let dir = temp.path();
//! std::fs::write(dir.join("base.toml"), "duration = 0.2\n")?;
//! let sweep = Sweep::parse(&dir, "base = \"base.toml\"\n[grid]\n\"controller.kd\" = [100.0, 300.0]\n")?;
//! assert_eq!((sweep.len(), sweep.keys()), (2, vec!["controller.kd".to_string()]));
//! let row = sweep.run_one(1, None);
//! assert_eq!((row.run, row.status), (1, Status::Ok));
//! assert_eq!(row.values, [toml::Value::Float(300.0)]);
//! assert!(row.metrics.unwrap()[0].0 == "position_error_rms");
//! assert!(Sweep::parse(&dir, "base = \"base.toml\"\n[grid]\n\"controller.kx.y\" = [1.0]\n").is_err());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod error;
mod row;
mod spec;

pub use error::Error;
pub use row::{RunRow, Status, header, number_field, value_field};
pub use spec::{Draw, Sweep, key_base, pool, set_key, with_values};
