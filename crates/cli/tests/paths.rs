//! Paths from files and waypoints through the binary: a table is found beside its scenario
//! file from any working directory, a bad table or waypoint is an error that names the
//! scenario file, the key, the table file and its line (exit code 2), and a waypoint path's
//! speed is swept like any number.

use std::path::Path;

mod common;
use common::{mobman, stderr};

/// `dir/paths/s.toml`: the paper circle for `duration` seconds along `table` (a CSV file
/// written beside it as `circle.csv`).
fn table_scenario(dir: &Path, duration: &str, table: &str) {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let text = std::fs::read_to_string(scenarios.join("paper-circle.toml")).unwrap();
    let text = text
        .replace("duration = 60.0", &format!("duration = {duration}"))
        .replace(
            "\nkind = \"circle\"\n",
            "\nkind = \"table\"\nfile = \"circle.csv\"\n",
        )
        .replace("radius = 10.0\n", "")
        .replace("rate = 0.1\n", "");
    std::fs::create_dir_all(dir.join("paths")).unwrap();
    std::fs::write(dir.join("paths/s.toml"), text).unwrap();
    std::fs::write(dir.join("paths/circle.csv"), table).unwrap();
}

#[test]
fn a_table_beside_its_scenario_file_is_found_from_elsewhere() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    table_scenario(d, "0.5", "t,x,y\n0,0,0\n0.5,0.5,0\n1,1,0.01\n");
    let out = mobman(
        &[
            "run",
            "paths/s.toml",
            "--out",
            "res",
            "--no-plots",
            "--quiet",
        ],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(d.join("res/trajectory.csv").exists());
}

#[test]
fn a_bad_table_names_the_scenario_the_key_the_file_and_the_line() {
    let cases = [
        (
            "t,x,y\n0,0,0\n1,1,0\n0.5,2,0\n",
            vec!["line 4", "`t` = 0.5 does not come after 1"],
        ),
        (
            "t,x,y\n0,0,0\n1,inf,0\n2,2,0\n",
            vec!["line 3", "`x` is NaN or infinite"],
        ),
        (
            "t,x\n0,0\n1,1\n2,2\n",
            vec!["line 1", "the header is `t, x`"],
        ),
        ("t,x,y\n0,0,0\n", vec!["1 rows: at least 3"]),
    ];
    for (table, needles) in cases {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        table_scenario(d, "0.5", table);
        let out = mobman(&["run", "paths/s.toml", "--no-plots", "--quiet"], d);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{table}: {e}");
        for needle in ["paths/s.toml", "`trajectory.file`", "paths/circle.csv"]
            .into_iter()
            .chain(needles)
        {
            assert!(e.contains(needle), "{needle:?} in {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    table_scenario(d, "0.5", "");
    std::fs::remove_file(d.join("paths/circle.csv")).unwrap();
    let out = mobman(&["run", "paths/s.toml", "--no-plots", "--quiet"], d);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("circle.csv") && e.contains("cannot be read"),
        "{e}"
    );
}

#[test]
fn the_speed_of_a_waypoint_path_is_swept() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let text = std::fs::read_to_string(scenarios.join("figure-eight.toml")).unwrap();
    std::fs::write(
        d.join("eight.toml"),
        text.replace("duration = 80.0", "duration = 0.5"),
    )
    .unwrap();
    std::fs::write(
        d.join("sweep.toml"),
        "base = \"eight.toml\"\n[grid]\n\"trajectory.speed\" = [0.5, 1.0, -1.0]\n",
    )
    .unwrap();
    let out = mobman(&["sweep", "sweep.toml", "--out", "speeds", "--no-plots"], d);
    let e = stderr(&out);
    // The negative speed is named before any run starts.
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("`trajectory.speed` = -1"), "{e}");
    std::fs::write(
        d.join("sweep.toml"),
        "base = \"eight.toml\"\n[grid]\n\"trajectory.speed\" = [0.5, 1.0]\n",
    )
    .unwrap();
    let out = mobman(&["sweep", "sweep.toml", "--out", "speeds", "--no-plots"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    let results = std::fs::read_to_string(d.join("speeds/results.csv")).unwrap();
    assert_eq!(results.lines().count(), 3, "{results}");
}
