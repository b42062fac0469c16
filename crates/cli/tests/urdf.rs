//! `mobman run` and `mobman inspect` with an arm from a URDF file.

use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{mobman, numbers, stderr};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenarios/<name>` copied to `dir/scenarios/` with `edit` applied, the URDF files copied to
/// `dir/robots/`, so that its relative `../robots/...` path resolves against the copy.
fn copied(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    std::fs::create_dir_all(dir.join("scenarios")).unwrap();
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    for robot in ["ur5.urdf", "panda.urdf"] {
        std::fs::copy(
            repo().join("robots").join(robot),
            dir.join("robots").join(robot),
        )
        .unwrap();
    }
    let text = std::fs::read_to_string(repo().join("scenarios").join(name)).unwrap();
    let path = dir.join("scenarios").join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

fn short(t: String) -> String {
    t.replace("duration = 60.0", "duration = 2.0")
}

#[test]
fn a_ur5_run_writes_n_sized_columns_and_a_summary_that_finds_its_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = copied(dir.path(), "ur5-circle.toml", short);
    let elsewhere = dir.path().join("cwd");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let out = mobman(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--no-plots",
            "--quiet",
            "--out",
            "res",
        ],
        &elsewhere,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = std::fs::read_to_string(elsewhere.join("res/trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for name in ["q6", "dq6", "e_q6", "tau6", "x_ee", "y_ee", "z_ee"] {
        assert!(header.contains(&name), "{name} in {header:?}");
    }
    assert!(!header.contains(&"q7"));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(elsewhere.join("res/summary.json")).unwrap())
            .unwrap();
    let urdf = PathBuf::from(summary["scenario"]["arm"]["urdf"].as_str().unwrap());
    assert!(urdf.is_absolute(), "{}", urdf.display());
    assert_eq!(urdf, dir.path().join("robots/ur5.urdf"));
    assert!(summary["metrics"]["max_abs_u3"].as_f64().unwrap() < 1e-12);
}

#[test]
fn a_bad_urdf_arm_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 3] = [
        (
            "tip_link = \"tool0\"",
            &[
                "`arm.urdf`",
                "ur5.urdf",
                "tip_link \"tool1\"",
                "no link of this name",
            ],
        ),
        (
            "urdf = \"../robots/ur5.urdf\"",
            &["`arm.urdf`", "cannot read URDF file", "nothing.urdf"],
        ),
        (
            "mount_rpy = [0.0, 0.0, 0.0]",
            &["`arm`", "`link_lengths` is a key of the 5R arm"],
        ),
    ];
    let replacement = [
        "tip_link = \"tool1\"",
        "urdf = \"../robots/nothing.urdf\"",
        "mount_rpy = [0.0, 0.0, 0.0]\nlink_lengths = [1.0, 1.0, 0.5, 0.5]",
    ];
    for ((from, needles), to) in cases.into_iter().zip(replacement) {
        let path = copied(dir.path(), "ur5-circle.toml", |t| {
            short(t).replacen(from, to, 1)
        });
        let out = mobman(
            &["run", path.to_str().unwrap(), "--no-plots", "--quiet"],
            dir.path(),
        );
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        let e = stderr(&out);
        assert!(e.contains("ur5-circle.toml"), "{e}");
        for needle in needles {
            assert!(e.contains(needle), "missing {needle:?} in: {e}");
        }
        assert!(!e.contains("panicked"), "{e}");
    }
}

/// A link whose inertia no rigid body has (Izz > Ixx + Iyy) is refused when the scenario is
/// loaded, naming the link's <inertial> and the file; nothing runs.
#[test]
fn a_non_physical_inertia_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let path = copied(dir.path(), "ur5-circle.toml", short);
    let urdf = dir.path().join("robots/ur5.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    std::fs::write(&urdf, text.replacen(r#"izz="0.0072""#, r#"izz="0.72""#, 1)).unwrap();
    let out = mobman(
        &["run", path.to_str().unwrap(), "--no-plots", "--out", "res"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let e = stderr(&out);
    for needle in [
        "`arm.urdf`",
        "ur5.urdf",
        "link \"base_link\" <inertial>",
        "triangle inequality",
    ] {
        assert!(e.contains(needle), "missing {needle:?} in: {e}");
    }
    assert!(!dir.path().join("res/trajectory.csv").exists());
}

/// inspect on the UR5 at the states of the Pinocchio fixture (crates/urdf/tests/data): its
/// full model's arm rows and its D are Pinocchio's; x-x carries the platform's m_t too.
#[test]
fn inspect_takes_n_sized_states_and_agrees_with_pinocchio() {
    let dir = tempfile::tempdir().unwrap();
    let fixture: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("crates/urdf/tests/data/pinocchio-ur5.json")).unwrap(),
    )
    .unwrap();
    let three = |key: &str| format!("{:?}", numbers(&fixture[key]));
    let scenario = copied(dir.path(), "ur5-circle.toml", |t| {
        t.replace(
            "mount = [0.1, 0.0, 0.3]",
            &format!("mount = {}", three("mount")),
        )
        .replace(
            "mount_rpy = [0.0, 0.0, 0.0]",
            &format!("mount_rpy = {}", three("mount_rpy")),
        )
    });
    let c = 0.387; // the default half width
    let states: Vec<Value> = fixture["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let (q, dq) = (numbers(&s["q"]), numbers(&s["dq"]));
            let (sin, cos) = q[2].sin_cos();
            // The reduced velocities that give the fixture's (ẋ, ẏ, θ̇): v = η1 + η2,
            // ω = (η2 − η1)/c, η3 the lateral velocity.
            let v = dq[0] * cos + dq[1] * sin;
            let lateral = -dq[0] * sin + dq[1] * cos;
            let mut w = vec![(v - c * dq[2]) / 2.0, (v + c * dq[2]) / 2.0, lateral];
            w.extend_from_slice(&dq[3..]);
            let mut full_q = q[..3].to_vec();
            full_q.extend([0.3, -0.2]);
            full_q.extend_from_slice(&q[3..]);
            serde_json::json!({"q": full_q, "w": w})
        })
        .collect();
    let path = dir.path().join("states.json");
    std::fs::write(&path, serde_json::to_string(&states).unwrap()).unwrap();
    let out = mobman(
        &[
            "inspect",
            scenario.to_str().unwrap(),
            "--state",
            path.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let ours: Vec<Value> = serde_json::from_slice(&out.stdout).unwrap();
    // Full-model index of each arm-model coordinate: x, y, θ, then the joints after φ1, φ2.
    let full = |i: usize| if i < 3 { i } else { i + 2 };
    for (terms, reference) in ours.iter().zip(fixture["states"].as_array().unwrap()) {
        let rows =
            |v: &Value| -> Vec<Vec<f64>> { v.as_array().unwrap().iter().map(numbers).collect() };
        let (m, cm, d) = (rows(&terms["M"]), rows(&terms["C"]), numbers(&terms["D"]));
        assert_eq!(m.len(), 11);
        assert_eq!(rows(&terms["M_c"]).len(), 9);
        let (pm, pc, pd) = (
            rows(&reference["m"]),
            rows(&reference["c"]),
            numbers(&reference["d"]),
        );
        for i in 0..9 {
            assert!((d[full(i)] - pd[i]).abs() < 1e-9, "D[{i}]");
            for j in 0..9 {
                if i >= 3 || j >= 3 {
                    assert!((m[full(i)][full(j)] - pm[i][j]).abs() < 1e-9, "M[{i}][{j}]");
                }
                assert!(
                    (cm[full(i)][full(j)] - pc[i][j]).abs() < 1e-9,
                    "C[{i}][{j}]"
                );
            }
        }
        let m_t = 42.0 + 4.0 * 2.38;
        assert!((m[0][0] - pm[0][0] - m_t).abs() < 1e-9);
    }
    // A 5R-sized state is refused for the UR5, naming the sizes.
    std::fs::write(
        &path,
        r#"{"q": [0,0,0,0,0,0,0,0,0,0], "w": [0,0,0,0,0,0,0,0]}"#,
    )
    .unwrap();
    let out = mobman(
        &[
            "inspect",
            scenario.to_str().unwrap(),
            "--state",
            path.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("`q` has 10 numbers; it must have exactly 11"),
        "{}",
        stderr(&out)
    );
}

/// The column `name` of a trajectory.csv.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn summary_says_which_joints_leave_their_urdf_limits() {
    let dir = tempfile::tempdir().unwrap();
    // Panda joint 4 must stay in [-3.0718, -0.0698]: aim it at -0.05.
    let scenario = copied(dir.path(), "panda-square.toml", |t| {
        short(t).replace(
            "[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]",
            "[0.0, -0.3, 0.0, -0.05, 0.0, 2.0, 0.8]",
        )
    });
    let out = mobman(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--no-plots",
            "--out",
            "res",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("positions LEFT the limits (panda_joint4)"),
        "{stdout}"
    );
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("res/summary.json")).unwrap(),
    )
    .unwrap();
    let limits = &summary["joint_limits"];
    assert_eq!(limits["within_position_limits"], false);
    let csv = std::fs::read_to_string(dir.path().join("res/trajectory.csv")).unwrap();
    let joints = limits["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 7);
    let mut effort_ok = true;
    for (i, joint) in joints.iter().enumerate() {
        assert_eq!(joint["name"], format!("panda_joint{}", i + 1));
        assert_eq!(joint["left_position_limits"], i == 3, "{joint}");
        // The same numbers by another route: the written samples.
        let q = column(&csv, &format!("q{}", i + 1));
        let tau = column(&csv, &format!("tau{}", i + 1));
        let fold = |f: fn(f64, f64) -> f64, init| q.iter().copied().fold(init, f);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
        assert!(close(
            joint["position_min"].as_f64().unwrap(),
            fold(f64::min, f64::INFINITY)
        ));
        assert!(close(
            joint["position_max"].as_f64().unwrap(),
            fold(f64::max, f64::NEG_INFINITY)
        ));
        let peak = tau.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        // serde_json's float parsing may be off by an ulp (no `float_roundtrip` feature).
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs().max(1.0);
        assert!(close(joint["peak_abs_torque"].as_f64().unwrap(), peak));
        let effort = joint["effort_limit"].as_f64().unwrap();
        assert_eq!(joint["exceeds_effort_limit"], peak > effort);
        effort_ok &= peak <= effort;
    }
    assert_eq!(limits["within_effort_limits"], effort_ok);
    // The 5R has no URDF limits to report.
    let paper = copied(dir.path(), "paper-circle.toml", short);
    let out = mobman(
        &[
            "run",
            paper.to_str().unwrap(),
            "--no-plots",
            "--quiet",
            "--out",
            "p",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("p/summary.json")).unwrap())
            .unwrap();
    assert!(summary.get("joint_limits").is_none());
}

#[test]
fn a_sweep_over_a_urdf_arm_finds_the_file_relative_to_its_base_scenario() {
    let dir = tempfile::tempdir().unwrap();
    copied(dir.path(), "ur5-circle.toml", short);
    std::fs::write(
        dir.path().join("scenarios/sweep.toml"),
        "base = \"ur5-circle.toml\"\n[grid]\n\"arm.mount.0\" = [0.0, 0.1]\n",
    )
    .unwrap();
    let elsewhere = dir.path().join("cwd");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let sweep = dir.path().join("scenarios/sweep.toml");
    let out = mobman(
        &[
            "sweep",
            sweep.to_str().unwrap(),
            "--no-plots",
            "--quiet",
            "--out",
            "res",
        ],
        &elsewhere,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let results = std::fs::read_to_string(elsewhere.join("res/results.csv")).unwrap();
    let mut lines = results.lines();
    let header = lines.next().unwrap();
    assert!(
        header.contains("e_q6_max") && !header.contains("e_q7_max"),
        "{header}"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2, "{results}");
    assert!(
        rows.iter().all(|r| r.contains(",ok,") || r.contains("ok")),
        "{results}"
    );
}

/// A relative `urdf` resolves as the operating system does: through a symlinked scenario folder,
/// `../robots/ur5.urdf` is next to the folder the link points to. A URDF file swept in a sweep
/// file is relative to the sweep file, as the base's own is to the base file.
#[cfg(unix)]
#[test]
fn relative_urdf_paths_resolve_like_the_os_and_against_the_file_they_are_written_in() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let real = d.join("project");
    copied(&real, "ur5-circle.toml", short);
    std::os::unix::fs::symlink(real.join("scenarios"), d.join("linked")).unwrap();
    let out = mobman(&["check", "linked/ur5-circle.toml"], d);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));

    // The sweep file sits in another folder than its base, and names the URDF relative to itself.
    std::fs::create_dir_all(d.join("sweeps/robots")).unwrap();
    std::fs::copy(
        repo().join("robots/ur5.urdf"),
        d.join("sweeps/robots/mine.urdf"),
    )
    .unwrap();
    std::fs::write(
        d.join("sweeps/sweep.toml"),
        "base = \"../project/scenarios/ur5-circle.toml\"\n[grid]\n\"arm.urdf\" = [\"robots/mine.urdf\"]\n\"duration\" = [0.05]\n",
    )
    .unwrap();
    let out = mobman(
        &[
            "sweep",
            "sweeps/sweep.toml",
            "--no-plots",
            "--quiet",
            "--out",
            "res",
        ],
        d,
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let results = std::fs::read_to_string(d.join("res/results.csv")).unwrap();
    assert!(
        results.contains("robots/mine.urdf,") && results.contains(",ok,"),
        "{results}"
    );
}
