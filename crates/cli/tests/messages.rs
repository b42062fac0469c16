//! The wording of what the commands print: counts in the singular for one, the simulated time
//! with the digits it has, every file written named, and a file where a directory is expected
//! called so.

use std::path::Path;

mod common;
use common::{mobman, stderr};

/// The paper circle for `duration` seconds in `dir/s.toml`.
fn scenario(dir: &Path, duration: &str) {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let text = std::fs::read_to_string(scenarios.join("paper-circle.toml")).unwrap();
    let text = text.replace("duration = 60.0", &format!("duration = {duration}"));
    std::fs::write(dir.join("s.toml"), text).unwrap();
}

fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn a_file_where_a_directory_is_expected_is_called_so() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "0.5");
    let out = mobman(&["run", "s.toml", "--out", "res", "--quiet"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::write(d.join("taken"), "a file").unwrap();
    let refused = [
        vec!["animate", "res/summary.json"],
        vec!["run", "s.toml", "--out", "taken", "--no-plots"],
        vec!["compare", "res", "res", "--out", "taken"],
    ];
    for args in refused {
        let out = mobman(&args, d);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains("is not a directory"), "{args:?}: {e}");
        assert!(!e.contains("no such directory"), "{args:?}: {e}");
        assert!(!e.contains("File exists"), "{args:?}: {e}");
    }
    assert_eq!(std::fs::read_to_string(d.join("taken")).unwrap(), "a file");
}

#[test]
fn a_run_says_its_simulated_time_as_written_and_animate_names_both_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "0.01");
    let out = mobman(&["run", "s.toml", "--out", "res"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains(": 0.01 s simulated in"),
        "{}",
        stdout(&out)
    );
    let out = mobman(&["animate", "res"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    let said = stdout(&out);
    for file in ["animation.html", "animation.gif"] {
        assert!(said.contains(&format!("res/{file}")), "{file}: {said}");
    }
}

#[test]
fn one_run_and_one_shard_are_singular() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "0.05");
    std::fs::write(
        d.join("sweep.toml"),
        "base = \"s.toml\"\n[grid]\n\"controller.kd\" = [300.0]\n",
    )
    .unwrap();
    let out = mobman(&["sweep", "sweep.toml", "--out", "one", "--no-plots"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    let said = stdout(&out);
    assert!(said.contains("1 run in "), "{said}");
    assert!(said.contains("1 run: 1 ok"), "{said}");
    // Not "1 runs" (a rate such as "409.1 runs/s" may contain those characters).
    assert!(said.lines().all(|l| !l.starts_with("1 runs")), "{said}");
    let out = mobman(&["merge", "one", "--out", "merged", "--no-plots"], d);
    assert!(out.status.success(), "{}", stderr(&out));
    let said = stdout(&out);
    assert!(said.contains("merged 1 shard, 1 run: 1 ok"), "{said}");
}

#[test]
fn a_sweep_file_given_to_run_is_named_as_one() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "0.5");
    std::fs::write(
        d.join("sweep.toml"),
        "base = \"s.toml\"\n[grid]\n\"controller.kd\" = [200.0, 300.0]\n",
    )
    .unwrap();
    let out = mobman(&["run", "sweep.toml", "--no-plots"], d);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("sweep.toml is a sweep file (it has `base`), not a scenario: run it with `mobman sweep sweep.toml`"),
        "{e}"
    );
    assert!(!d.join("out").exists(), "nothing written");
}

#[test]
fn long_values_are_cut_and_numbers_short() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "0.5");
    let text = std::fs::read_to_string(d.join("s.toml")).unwrap();
    let ones = vec!["1.0"; 100_000].join(", ");
    let cases = [
        (
            text.replace("[3.0, 2.0, 1.0, 1.0]", &format!("[{ones}]")),
            "`arm.link_masses` = [1.0, 1.0, ",
            "…] (100000 entries) is not allowed: invalid length 100000",
        ),
        (
            text.replace(
                "duration = 0.5",
                &format!("duration = 1{}.0", "0".repeat(300)),
            ),
            "`duration` = 1e300 is not allowed",
            "1e7 samples",
        ),
        (
            text.replace("kd = 300.0", &format!("kd = \"{}\"", "h".repeat(100_000))),
            "`controller.kd` = \"hhhh",
            "… (100000 characters)\", expected a number",
        ),
        (
            text.replace("duration = 0.5", &format!("duration = 0.5\nx = [{ones}] y")),
            "TOML parse error at line",
            "(500010 characters)",
        ),
    ];
    for (i, (text, start, end)) in cases.iter().enumerate() {
        std::fs::write(d.join("long.toml"), text).unwrap();
        let out = mobman(&["run", "long.toml", "--no-plots"], d);
        let e = stderr(&out);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{i}: {}",
            &e[..e.len().min(500)]
        );
        assert!(e.len() < 600, "{i}: {} bytes: {}", e.len(), &e[..500]);
        assert!(e.contains(start) && e.contains(end), "{i}: {e}");
    }
    // A sweep's grid value and the values of a run are cut the same way.
    std::fs::write(
        d.join("sweep.toml"),
        format!(
            "base = \"s.toml\"\n[grid]\n\"controller.kd\" = \"{}\"\n",
            "x".repeat(10_000)
        ),
    )
    .unwrap();
    let out = mobman(&["sweep", "sweep.toml", "--no-plots"], d);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{}", &e[..e.len().min(500)]);
    assert!(e.len() < 400, "{} bytes", e.len());
    assert!(e.contains("(10002 characters) is not allowed"), "{e}");
}

#[test]
fn check_validates_without_running_and_prints_every_default() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "0.5");
    std::fs::write(
        d.join("short.toml"),
        "[trajectory]\nkind = \"square\"\nside = 2.0\nspeed = 0.5\n",
    )
    .unwrap();
    let out = mobman(&["check", "s.toml"], d);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(
        stdout(&out),
        "s.toml: a valid scenario (paper-circle, an arm of 5 joints, 0.5 s)\n"
    );
    let out = mobman(&["check", "short.toml", "--print"], d);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let printed = stdout(&out);
    for key in [
        "side = 2.0",
        "[platform]",
        "mass = 42.0",
        "method = \"bdf\"",
        "kd = 300.0",
    ] {
        assert!(printed.contains(key), "{key}: {printed}");
    }
    // What it prints is the same scenario.
    std::fs::write(d.join("printed.toml"), &printed).unwrap();
    let again = mobman(&["check", "printed.toml", "--print"], d);
    assert_eq!(stdout(&again), printed);
    let bad = std::fs::read_to_string(d.join("s.toml"))
        .unwrap()
        .replace("mass = 42.0", "mass = -1.0");
    std::fs::write(d.join("bad.toml"), bad).unwrap();
    let out = mobman(&["check", "bad.toml"], d);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("`platform.mass` = -1 is not allowed"),
        "{}",
        stderr(&out)
    );
    assert!(stdout(&out).is_empty());
    assert_eq!(
        common::names(d),
        ["bad.toml", "printed.toml", "s.toml", "short.toml"],
        "nothing written"
    );
}

#[test]
fn animate_and_compare_refuse_a_trajectory_cut_short() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    scenario(d, "0.5");
    let out = mobman(
        &["run", "s.toml", "--out", "res", "--no-plots", "--quiet"],
        d,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = std::fs::read_to_string(d.join("res/trajectory.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 52);
    // The last rows missing, or rows missing in the middle.
    for kept in [
        lines[..40].join("\n"),
        [&lines[..20], &lines[30..]].concat().join("\n"),
    ] {
        std::fs::write(d.join("res/trajectory.csv"), format!("{kept}\n")).unwrap();
        for args in [
            vec!["animate", "res"],
            vec!["compare", "res", "res", "--out", "cmp"],
        ] {
            let out = mobman(&args, d);
            let e = stderr(&out);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {e}");
            assert!(
                e.contains("res/trajectory.csv is cut short: its "),
                "{args:?}: {e}"
            );
        }
    }
}

/// `mobman mjcf` of an invalid scenario said its error twice ("in scenario file s.toml:
/// `platform.mass` = NaN ...: in scenario file s.toml: `platform.mass` = NaN ..."): the
/// MJCF error printed its cause and was its source too.
#[test]
fn an_invalid_scenario_s_error_is_said_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.toml"), "[platform]\nmass = nan\n").unwrap();
    for command in ["mjcf", "run", "check"] {
        let out = mobman(&[command, "s.toml"], d);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{command}: {e}");
        assert_eq!(
            e,
            "error: in scenario file s.toml: `platform.mass` = NaN is not allowed: it must be a \
             finite number > 0\n",
            "{command}"
        );
    }
}
