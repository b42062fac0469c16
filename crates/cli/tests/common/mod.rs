//! What the integration test files share.

// Not every test file uses every helper; each compiles this module on its own.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

/// Runs the `mobman` binary with `args` in `dir`.
pub fn mobman(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mobman"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// The names of the entries of `dir`, sorted.
pub fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The standard error of a finished `mobman`.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A JSON array of numbers.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The folder holding the package `example-robot-data` (its UR5 and Panda meshes), named by
/// `MOBMAN_EXAMPLE_ROBOT_DATA` (with pip, the package's `cmeel.prefix/share`); `None`, with a
/// message, when it is not there. `.ci/run` installs it and sets MOBMAN_MESH_TEST=required,
/// so that a missing package fails there.
pub fn example_robot_data() -> Option<std::path::PathBuf> {
    let dir = std::env::var_os("MOBMAN_EXAMPLE_ROBOT_DATA")
        .map(std::path::PathBuf::from)
        .filter(|d| d.join("example-robot-data/robots").is_dir());
    if dir.is_none() {
        let required = std::env::var("MOBMAN_MESH_TEST").is_ok_and(|v| v == "required");
        let why = "MOBMAN_EXAMPLE_ROBOT_DATA names no folder holding example-robot-data/robots";
        assert!(!required, "{why} (MOBMAN_MESH_TEST=required)");
        eprintln!("skipped: {why} (MOBMAN_MESH_TEST=required makes this fail)");
    }
    dir
}
