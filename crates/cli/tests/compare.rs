//! `mobman compare`: overlays of two or more runs, named by their scenarios.

use std::path::Path;

mod common;
use common::{mobman, names};

/// The paper circle as `dir/<name>.toml` under the name `name`, 2 s long, `kd` its gain.
fn scenario(dir: &Path, name: &str, kd: f64) -> String {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-circle.toml");
    let text = std::fs::read_to_string(base)
        .unwrap()
        .replace("name = \"paper-circle\"", &format!("name = \"{name}\""))
        .replace("duration = 60.0", "duration = 2.0")
        .replace("kd = 300.0", &format!("kd = {kd:?}"));
    assert!(text.contains(&format!("name = \"{name}\"")));
    let file = format!("{name}.toml");
    std::fs::write(dir.join(&file), text).unwrap();
    file
}

#[test]
fn two_runs_are_overlaid_with_their_names_in_the_legends() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (name, kd) in [("stiff", 300.0), ("soft", 30.0)] {
        let file = scenario(d, name, kd);
        let out = mobman(&["run", &file, "--out", name, "--quiet", "--no-plots"], d);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = mobman(&["compare", "stiff", "soft", "--out", "cmp", "--quiet"], d);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stems = [
        "compare_joint_error",
        "compare_path",
        "compare_position_error",
        "compare_torques",
    ];
    let expected: Vec<String> = stems
        .iter()
        .flat_map(|s| [format!("{s}.png"), format!("{s}.svg")])
        .collect();
    assert_eq!(names(&d.join("cmp")), expected);
    for stem in stems {
        let svg = std::fs::read_to_string(d.join("cmp").join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("stiff") && svg.contains("soft"), "{stem}");
    }
    // The inputs are left as they were.
    assert_eq!(names(&d.join("stiff")), ["summary.json", "trajectory.csv"]);

    // The same run twice: the legends tell them apart by directory.
    let out = mobman(
        &["compare", "stiff", "./stiff", "--out", "same", "--quiet"],
        d,
    );
    assert!(out.status.success());
    let svg = std::fs::read_to_string(d.join("same/compare_path.svg")).unwrap();
    assert!(svg.contains("stiff (./stiff)"));
}

#[test]
fn compare_refuses_bad_input_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let file = scenario(d, "one", 300.0);
    assert!(
        mobman(&["run", &file, "--out", "one", "--quiet", "--no-plots"], d)
            .status
            .success()
    );
    for (args, says) in [
        (&["compare", "one"][..], "2 values"),
        (
            &["compare", "one", "missing"],
            "missing is not a run directory",
        ),
        (
            &["compare", "one", "one/summary.json"],
            "not a run directory",
        ),
        // Into an input run, whose directory would mix the overlays with its own figures.
        (
            &["compare", "one", "./one", "--out", "one"],
            "--out one is the input one: its figures would mix with the run's own",
        ),
    ] {
        let out = mobman(args, d);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!d.join("out").exists(), "{args:?} wrote something");
    }
    assert_eq!(names(&d.join("one")), ["summary.json", "trajectory.csv"]);
}
