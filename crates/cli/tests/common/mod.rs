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

/// The names of the entries of `dir`, sorted.
// Not every test file lists directories; each compiles this module on its own.
#[allow(dead_code)]
pub fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
