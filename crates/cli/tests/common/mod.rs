//! What the integration test files share.

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `mobman` binary with `args` in `dir`.
pub fn mobman(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mobman"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}
