//! Parameter sweeps: `mobman sweep` and `mobman merge` (see `docs/cli.md`).

mod figures;
mod merge;
mod runner;
mod table;

pub use merge::run as merge;
pub use runner::{Options, run};
