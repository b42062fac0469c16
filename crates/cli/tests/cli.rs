//! The `mobman` binary as a user meets it: commands, files, and errors for bad input.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod common;
use common::{mobman, names, stderr};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// Writes the paper circle with `edit` applied to its text, returns the path.
fn scenario_with(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(scenarios().join("paper-circle.toml")).unwrap();
    let path = dir.join("edited.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn assert_clean_error(out: &Output, needles: &[&str]) {
    assert!(!out.status.success(), "expected failure for {needles:?}");
    let err = stderr(out);
    assert!(!err.contains("panicked"), "panic: {err}");
    for needle in needles {
        assert!(err.contains(needle), "missing {needle:?} in: {err}");
    }
}

#[test]
fn bad_scenario_values_name_the_file_the_key_and_what_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 15] = [
        (
            "mass = 42.0",
            "mass = -42.0",
            &["edited.toml", "platform.mass", "-42", "> 0"],
        ),
        (
            "lateral_friction = 0.5",
            "lateral_friction = nan",
            &["terrain.lateral_friction", "≥ 0"],
        ),
        (
            "link_masses = [3.0, 2.0, 1.0, 1.0]",
            "link_masses = [3.0, 2.0, 0.0, 1.0]",
            &["arm.link_masses.2", "> 0"],
        ),
        // A key of another kind.
        (
            "radius = 10.0",
            "side = 10.0",
            &[
                "edited.toml",
                "`trajectory.side`: unknown key for kind = \"circle\", expected `radius` or `rate`",
            ],
        ),
        // A missing key of a kind.
        (
            "radius = 10.0\n",
            "",
            &[
                "edited.toml",
                "`trajectory.radius` = (missing) is not allowed: it must be given for kind = \"circle\"",
            ],
        ),
        // An unknown kind.
        (
            "\nkind = \"circle\"",
            "\nkind = \"ellipse\"",
            &[
                "edited.toml",
                "`trajectory.kind` = \"ellipse\" is not allowed: it must be one of `circle`, `square`, `line`",
            ],
        ),
        // An unknown key inside a kind.
        (
            "rate = 0.1",
            "rate = 0.1\nrate_ = 0.2",
            &["`trajectory.rate_`: unknown key for kind = \"circle\", expected `radius` or `rate`"],
        ),
        // Arrays too long and too short.
        (
            "link_masses = [3.0, 2.0, 1.0, 1.0]",
            "link_masses = [3, 2, 1, 1, 5]",
            &[
                "edited.toml",
                "`arm.link_masses` = [3, 2, 1, 1, 5] is not allowed: invalid length 5, expected an array of 4 numbers",
            ],
        ),
        (
            "pose = [0.5, -0.5, 0.0]",
            "pose = [0.5, -0.5, 0.0, 0.0]",
            &[
                "`initial.pose`",
                "invalid length 4, expected an array of 3 numbers",
            ],
        ),
        (
            "offset = [0.0, 0.5, 0.1, 0.1, 0.3]",
            "offset = [0.0, 0.5, 0.1, 0.1, 0.3, 0.0, 0.0]",
            &[
                "`arm_trajectory.offset`",
                "invalid length 7, expected an array of 5 numbers",
            ],
        ),
        ("kd = 300.0", "kd = 0.0", &["controller.kd", "[1e-6, 1e6]"]),
        (
            "kd = 300.0",
            "kd = 1e300",
            &["`controller.kd`", "[1e-6, 1e6]"],
        ),
        ("rate = 0.1", "rate = 0.0", &["trajectory.rate", "≠ 0"]),
        (
            "k1 = 1.0",
            "k1 = 1.0\nk3 = 2.0",
            &[
                "edited.toml",
                "`controller.k3`: unknown key",
                "`k1`, `k2`, `kd`",
            ],
        ),
        (
            "offset = [0.0, 0.5, 0.1, 0.1, 0.3]",
            "offset = [0.0, 0.5, 0.1]",
            &[
                "edited.toml",
                "`arm_trajectory.offset`",
                "invalid length 3, expected an array of 5 numbers",
            ],
        ),
    ];
    for (from, to, needles) in cases {
        let path = scenario_with(dir.path(), |t| t.replacen(from, to, 1));
        let out = mobman(
            &["run", path.to_str().unwrap(), "--no-plots", "--quiet"],
            dir.path(),
        );
        assert_clean_error(&out, needles);
    }
    let solver = |extra: &str| scenario_with(dir.path(), |t| format!("{t}\n{extra}\n"));
    for (extra, needles) in [
        ("[solver]\nrtol = 2.0", &["solver.rtol"][..]),
        (
            "[solver]\nmethod = \"euler\"",
            &[
                "`solver.method` = \"euler\" is not allowed: it must be one of `bdf`, `dopri5`, `rk43`, `rk4`",
            ],
        ),
        ("[output]\nsample_period = 0.0", &["output.sample_period"]),
        (
            "[solver]\nmethod = \"rk4\"\nrtol = 1e-8",
            &["`solver.rtol`: unknown key for method = \"rk4\", expected `step`"],
        ),
    ] {
        let out = mobman(
            &["run", solver(extra).to_str().unwrap(), "--quiet"],
            dir.path(),
        );
        assert_clean_error(&out, needles);
    }
    let out = mobman(&["run", "no-such-file.toml"], dir.path());
    assert_clean_error(&out, &["no-such-file.toml"]);
}

#[test]
fn run_writes_the_trajectory_the_summary_and_the_plots() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario_with(dir.path(), |t| {
        t.replace("duration = 60.0", "duration = 2.0")
    });
    let out = mobman(
        &["run", path.to_str().unwrap(), "--out", "res", "--quiet"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let res = dir.path().join("res");
    let csv = std::fs::read_to_string(res.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in [
        "t", "x", "phi2", "q5", "eta3", "dq1", "eta3r", "theta_d", "e_q5", "u3", "tau5",
    ] {
        assert!(header.contains(&column), "missing column {column}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 201);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert_eq!(rows[200][0], 2.0);
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "ok");
    assert!(summary["solver"]["steps"].as_u64().unwrap() > 10);
    assert!(summary["metrics"]["max_abs_u3"].as_f64().unwrap() < 1e-9);
    assert_eq!(summary["scenario"]["duration"], 2.0);
    for stem in [
        "path",
        "joint_errors",
        "platform_errors",
        "torques",
        "eta3",
        "factitious_force",
    ] {
        for ext in ["png", "svg"] {
            let file = res.join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&file)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{file:?}"
            );
        }
    }
    // The SVGs name the font the PNGs are drawn with (embedded), with a generic fallback.
    let svg = std::fs::read_to_string(res.join("path.svg")).unwrap();
    assert!(svg.contains(r#"font-family="DejaVu Sans, sans-serif""#));
    let leftovers: Vec<_> = std::fs::read_dir(&res)
        .unwrap()
        .filter_map(|e| e.ok())
        // Temporary files are hidden: `.<name>.XXXXXX[.<ext>]`.
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn a_diverging_run_is_reported_not_written_as_complete() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario_with(dir.path(), |t| {
        format!("{t}\n[solver]\nmethod = \"rk4\"\nstep = 0.002\n")
    });
    let res = dir.path().join("res");
    std::fs::create_dir(&res).unwrap();
    std::fs::write(res.join("trajectory.csv"), "t\n0.0\n").unwrap();
    let out = mobman(
        &["run", path.to_str().unwrap(), "--out", "res", "--quiet"],
        dir.path(),
    );
    assert_clean_error(&out, &["diverged at t ="]);
    // Neither the stale trajectory of an earlier run nor a partial one of this run is left;
    // the animation shows the samples up to the divergence.
    assert_eq!(
        names(&res),
        ["animation.gif", "animation.html", "summary.json"]
    );
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "diverged");
}

#[test]
fn inspect_reproduces_the_pinocchio_reference() {
    let dir = tempfile::tempdir().unwrap();
    let reference: Vec<Value> =
        serde_json::from_str(include_str!("data/model-default-robot.json")).unwrap();
    let states: Vec<Value> = reference.iter().map(|r| r["state"].clone()).collect();
    let path = dir.path().join("states.json");
    std::fs::write(&path, serde_json::to_string(&states).unwrap()).unwrap();
    let out = mobman(&["inspect", "--state", path.to_str().unwrap()], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let ours: Vec<Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(ours.len(), reference.len());
    let flat = |v: &Value| -> Vec<f64> {
        match v {
            Value::Array(a) => a
                .iter()
                .flat_map(|x| match x {
                    Value::Array(r) => r.iter().map(|y| y.as_f64().unwrap()).collect::<Vec<_>>(),
                    y => vec![y.as_f64().unwrap()],
                })
                .collect(),
            other => panic!("{other}"),
        }
    };
    for (o, r) in ours.iter().zip(&reference) {
        for key in ["M", "C", "D", "F", "G", "M_c", "C_c", "C_K", "D_c", "F_c"] {
            for (a, b) in flat(&o[key]).iter().zip(flat(&r[key])) {
                assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{key}: {a} vs {b}");
            }
        }
        for key in ["G_dot", "B_e_star"] {
            assert!(o.get(key).is_some(), "missing {key}");
        }
    }
    // One object in, one object out.
    std::fs::write(&path, serde_json::to_string(&states[1]).unwrap()).unwrap();
    let out = mobman(&["inspect", "--state", path.to_str().unwrap()], dir.path());
    let one: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(one.is_object());
}

#[test]
fn inspect_rejects_bad_states() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("state.json");
    for (text, needles) in [
        (
            r#"{"q": [0,0,0,0,0,0,0,0,0], "w": [0,0,0,0,0,0,0,0]}"#,
            &["state.json", "`q` has 9 numbers", "10"][..],
        ),
        (
            r#"[{"q": [0,0,0,0,0,0,0,0,0,0], "w": [0,0,0,0,0,0,0,0]}, {"q": [0,0,0,0,0,0,0,0,0,0], "w": [0,0]}]"#,
            &["state [1]", "`w`"],
        ),
        (
            r#"{"q": [0,0,0,0,0,0,0,0,0,1e999], "w": [0,0,0,0,0,0,0,0]}"#,
            &["state.json"],
        ),
        (
            r#"{"q": [0,0,0,0,0,0,0,0,0,0], "v": [0,0,0,0,0,0,0,0]}"#,
            &["state.json", "v"],
        ),
        ("not json", &["not valid JSON"]),
        // serde_json's maps keep the last of two equal keys: refused, not taken silently.
        (
            r#"{"q": [0,0,0,0,0,0,0,0,0,0], "w": [0,0,0,0,0,0,0,0], "q": [1,1,1,1,1,1,1,1,1,1]}"#,
            &["state.json", "duplicate field `q`"],
        ),
        (
            r#"[{"q": [0,0,0,0,0,0,0,0,0,0], "w": [0,0,0,0,0,0,0,0]}, {"w": [0,0,0,0,0,0,0,0], "q": [0,0,0,0,0,0,0,0,0,0], "w": [0,0,0,0,0,0,0,0]}]"#,
            &["state.json", "state [1]", "duplicate field `w`"],
        ),
    ] {
        std::fs::write(&path, text).unwrap();
        let out = mobman(&["inspect", "--state", path.to_str().unwrap()], dir.path());
        assert_clean_error(&out, needles);
        assert_eq!(out.status.code(), Some(2), "{needles:?}");
    }
}

/// A valid state far out of the model's range: its terms overflow, which JSON would print as
/// `null`s. An error naming the term (and the state's index in an array), nothing on stdout,
/// exit status 1.
#[test]
fn inspect_refuses_terms_that_are_not_finite() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("state.json");
    let huge = r#"{"q": [1e308,0,0,0,0,0,0,0,0,0], "w": [1e308,0,0,0,0,0,0,0]}"#;
    let fine = r#"{"q": [0,0,0,0,0,0,0,0,0,0], "w": [0,0,0,0,0,0,0,0]}"#;
    for (text, needles) in [
        (
            huge.to_string(),
            &["state.json", "the term `", "is not finite"][..],
        ),
        (
            format!("[{fine}, {huge}]"),
            &["state.json", "state [1]", "the term `", "is not finite"],
        ),
    ] {
        std::fs::write(&path, text).unwrap();
        let out = mobman(&["inspect", "--state", path.to_str().unwrap()], dir.path());
        assert_clean_error(&out, needles);
        assert!(
            out.stdout.is_empty(),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert_eq!(out.status.code(), Some(1), "{needles:?}");
    }
}

#[test]
fn a_controller_model_equal_to_the_plant_gives_the_nominal_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let short = |t: String| t.replace("duration = 60.0", "duration = 3.0");
    let nominal = scenario_with(dir.path(), short);
    let out = mobman(
        &[
            "run",
            nominal.to_str().unwrap(),
            "--out",
            "a",
            "--no-plots",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(out.status.success());
    let same = scenario_with(dir.path(), |t| {
        format!(
            "{}\n[controller_model.terrain]\nlateral_friction = 0.5\n",
            short(t)
        )
    });
    let out = mobman(
        &[
            "run",
            same.to_str().unwrap(),
            "--out",
            "b",
            "--no-plots",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let read = |d: &str| std::fs::read(dir.path().join(d).join("trajectory.csv")).unwrap();
    assert_eq!(read("a"), read("b"));
    let other = scenario_with(dir.path(), |t| {
        format!(
            "{}\n[controller_model.terrain]\nlateral_friction = 0.3\n",
            short(t)
        )
    });
    let out = mobman(
        &[
            "run",
            other.to_str().unwrap(),
            "--out",
            "c",
            "--no-plots",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(out.status.success());
    assert_ne!(read("a"), read("c"));
}

#[test]
fn bad_controller_model_and_sensing_values_are_named() {
    let dir = tempfile::tempdir().unwrap();
    for (extra, needles) in [
        (
            "[controller_model.terrain]\nlateral_frction = 0.3",
            &["controller_model.terrain.lateral_frction"][..],
        ),
        (
            "[controller_model.platform]\nmass = -1.0",
            &["controller_model.platform.mass", "> 0"],
        ),
        ("[controller_model.robot]\nmass = 1.0", &["robot"]),
        ("[sensing]\nposition = 0.01", &["sensing", "rate"]),
        ("[sensing]\nrate = 0.0", &["sensing.rate", "> 0"]),
        (
            "[sensing]\nrate = 100.0\njoints = -1.0",
            &["sensing.joints", "≥ 0"],
        ),
        (
            "[controller]\ndynamic = \"pid\"",
            &[
                "`controller.dynamic` = \"pid\" is not allowed: it must be one of `factitious-force`, `artificial-constraint`, `adaptive-factitious-force`",
            ],
        ),
    ] {
        let path = scenario_with(dir.path(), |t| {
            // A second [controller] table is a TOML error; edit the existing one instead.
            if extra.starts_with("[controller]") {
                t.replace("dynamic = \"factitious-force\"", "dynamic = \"pid\"")
            } else {
                format!("{t}\n{extra}\n")
            }
        });
        let out = mobman(
            &["run", path.to_str().unwrap(), "--quiet", "--no-plots"],
            dir.path(),
        );
        assert_clean_error(&out, needles);
    }
}

#[test]
fn mjcf_writes_the_robot_and_names_what_mujoco_cannot_represent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ur5.xml");
    let ur5 = scenarios().join("ur5-circle.toml");
    let done = mobman(
        &[
            "mjcf",
            ur5.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(done.status.success(), "{}", stderr(&done));
    let written = std::fs::read_to_string(&out).unwrap();
    let scenario = mobman_scenario::Scenario::load(&ur5).unwrap();
    assert_eq!(written, mobman_mjcf::to_mjcf(&scenario).unwrap());
    // Without --out, on stdout.
    let done = mobman(&["mjcf"], dir.path());
    assert!(done.status.success());
    let xml = String::from_utf8(done.stdout).unwrap();
    assert!(xml.starts_with("<!-- The robot of mobman scenario \"paper-circle\""));
    assert!(xml.contains("<body name=\"gripper\""));

    let patched = scenario_with(dir.path(), |text| {
        text + "\n[[terrain.patch]]\nx = [1.0, 2.0]\ny = [-1.0, 1.0]\nlongitudinal_friction = 0.3\nlateral_friction = 0.2\nblend = 0.5\n"
    });
    let done = mobman(&["mjcf", patched.to_str().unwrap()], dir.path());
    assert_eq!(done.status.code(), Some(2));
    assert_clean_error(
        &done,
        &[
            "edited.toml",
            "`terrain.patch`",
            "cannot be represented in MuJoCo",
        ],
    );
}
