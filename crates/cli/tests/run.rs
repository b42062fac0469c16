//! `mobman run` against hostile input and interruptions: where it writes, what it leaves behind,
//! and its exit codes.

use std::path::{Path, PathBuf};

mod common;
use common::{mobman, names, stderr};

/// The paper circle with `edit` applied to its text, written as `dir/<file>`.
fn scenario(dir: &Path, file: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-circle.toml");
    let path = dir.join(file);
    std::fs::write(&path, edit(std::fs::read_to_string(base).unwrap())).unwrap();
    path
}

/// `mobman run SCENARIO --out res --quiet --no-plots` in `dir`.
fn run_without_plots(dir: &Path, scenario: &Path) -> std::process::Output {
    let args = [
        "run",
        scenario.to_str().unwrap(),
        "--out",
        "res",
        "--quiet",
        "--no-plots",
    ];
    mobman(&args, dir)
}

/// Every file and directory under `dir`, relative to it, sorted.
fn tree(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            out.push(path.strip_prefix(root).unwrap().display().to_string());
            if path.is_dir() {
                walk(root, &path, out);
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

#[test]
fn a_name_that_is_not_a_plain_file_name_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let cwd = dir.path().join("a/b");
    std::fs::create_dir_all(&cwd).unwrap();
    let absolute = dir.path().join("abs").display().to_string();
    for name in ["../../x", "/tmp/x", absolute.as_str(), "", ".", ".."] {
        let path = scenario(dir.path(), "s.toml", |t| {
            t.replace("name = \"paper-circle\"", &format!("name = {name:?}"))
                .replace("duration = 60.0", "duration = 0.1")
        });
        let out = mobman(&["run", path.to_str().unwrap(), "--no-plots"], &cwd);
        assert!(!out.status.success(), "{name:?} was accepted");
        let err = stderr(&out);
        assert!(
            err.contains("`name`") && err.contains("a plain file name"),
            "{err}"
        );
        assert_eq!(tree(dir.path()), ["a", "a/b", "s.toml"], "{name:?}");
    }
    // A plain name goes to out/<name> below the working directory.
    let path = scenario(dir.path(), "s.toml", |t| {
        t.replace("duration = 60.0", "duration = 0.1")
    });
    let out = mobman(
        &["run", path.to_str().unwrap(), "--no-plots", "--quiet"],
        &cwd,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(cwd.join("out/paper-circle/summary.json").is_file());
}

/// Exit status: 0 success, 1 a recorded run that diverged, 2 bad input or usage (nothing run).
#[test]
fn exit_codes_follow_one_rule() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let short = |t: String| t.replace("duration = 60.0", "duration = 0.1");
    let code = |args: &[&str]| mobman(args, d).status.code();
    let ok = scenario(d, "ok.toml", short);
    assert_eq!(code(&["run", "ok.toml", "--no-plots", "--quiet"]), Some(0));
    let diverging = scenario(d, "div.toml", |t| {
        format!("{t}\n[solver]\nmethod = \"rk4\"\nstep = 0.002\n")
    });
    let out = mobman(&["run", diverging.to_str().unwrap(), "--quiet"], d);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    scenario(d, "bad.toml", |t| {
        short(t).replace("mass = 42.0", "mass = -1.0")
    });
    scenario(d, "unknown.toml", |t| {
        format!("{}\nspeed = 1.0\n", short(t))
    });
    std::fs::write(d.join("not-toml.toml"), "[[[").unwrap();
    std::fs::write(d.join("file"), "").unwrap();
    std::fs::write(d.join("state.json"), r#"{"q": [1, 2], "w": []}"#).unwrap();
    for args in [
        &["run", "bad.toml", "--no-plots"][..],
        &["run", "unknown.toml", "--no-plots"],
        &["run", "not-toml.toml"],
        &["run", "no-such-file.toml"],
        &["run", "ok.toml", "--out", "file/sub"],
        &["run", "--bogus"],
        &["bogus"],
        &["inspect", "--state", "state.json"],
        &["inspect", "--state", "no-such-state.json"],
    ] {
        let out = mobman(args, d);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"), "{args:?}");
    }
    drop(ok);
}

/// A setting the simulation would refuse is bad input, refused before the run: no
/// summary.json saying "diverged".
#[test]
fn a_too_fast_controller_is_bad_input_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario(dir.path(), "s.toml", |t| {
        format!("{t}\n[sensing]\nrate = 1e8\n")
    });
    let out = mobman(&["run", path.to_str().unwrap(), "--out", "res"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("`sensing.rate` = 100000000"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.path().join("res/summary.json").exists());
}

/// The last sample is at the duration, where the period does not divide it, and the times are
/// short decimals.
#[test]
fn the_trajectory_ends_at_the_duration_with_decimal_times() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario(dir.path(), "s.toml", |t| {
        format!(
            "{}\n[output]\nsample_period = 0.3\n",
            t.replace("duration = 60.0", "duration = 1.0")
        )
    });
    let out = run_without_plots(dir.path(), &path);
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = std::fs::read_to_string(dir.path().join("res/trajectory.csv")).unwrap();
    let times: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(times, ["0.0", "0.3", "0.6", "0.9", "1.0"]);
}

/// A run into the directory of an earlier one leaves only its own files: a diverged run or
/// one without plots removes the earlier plots (a diverged run writes its animation up to the
/// divergence, unless without plots); other files stay.
#[test]
fn a_run_leaves_no_stale_outputs_of_an_earlier_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let short = scenario(d, "short.toml", |t| {
        t.replace("duration = 60.0", "duration = 0.2")
    });
    let run = |args: &[&str]| {
        let mut all = vec!["run"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--out", "res", "--quiet"]);
        mobman(&all, d)
    };
    assert!(run(&[short.to_str().unwrap()]).status.success());
    std::fs::write(d.join("res/notes.txt"), "mine").unwrap();
    let with_plots = names(&d.join("res"));
    assert_eq!(with_plots.len(), 21, "{with_plots:?}");
    assert!(with_plots.contains(&"animation.html".to_string()));
    assert!(with_plots.contains(&"animation.gif".to_string()));

    assert!(
        run(&[short.to_str().unwrap(), "--no-plots"])
            .status
            .success()
    );
    assert_eq!(
        names(&d.join("res")),
        ["notes.txt", "summary.json", "trajectory.csv"]
    );

    // The adaptive controller's run adds its estimates figure; a run without it removes it.
    let adaptive = scenario(d, "adaptive.toml", |t| {
        t.replace("duration = 60.0", "duration = 0.2").replace(
            r#"dynamic = "factitious-force""#,
            r#"dynamic = "adaptive-factitious-force""#,
        )
    });
    assert!(run(&[adaptive.to_str().unwrap()]).status.success());
    let adaptive_files = names(&d.join("res"));
    for file in ["terrain_estimates.png", "terrain_estimates.svg"] {
        assert!(
            adaptive_files.contains(&file.to_string()),
            "{adaptive_files:?}"
        );
    }
    assert!(run(&[short.to_str().unwrap()]).status.success());
    assert_eq!(names(&d.join("res")), with_plots);
    let diverging = scenario(d, "div.toml", |t| {
        format!("{t}\n[solver]\nmethod = \"rk4\"\nstep = 0.002\n")
    });
    assert_eq!(run(&[diverging.to_str().unwrap()]).status.code(), Some(1));
    // The animation shows the samples up to the divergence, its time marked on the slider.
    assert_eq!(
        names(&d.join("res")),
        [
            "animation.gif",
            "animation.html",
            "notes.txt",
            "summary.json"
        ]
    );
    let page = std::fs::read_to_string(d.join("res/animation.html")).unwrap();
    assert!(page.contains(r#""label":"diverged"#));
    assert!(
        run(&[diverging.to_str().unwrap(), "--no-plots"])
            .status
            .code()
            == Some(1)
    );
    assert_eq!(names(&d.join("res")), ["notes.txt", "summary.json"]);
}

/// `mobman run` of `scenario` into `res` in the background, without plots or output.
#[cfg(unix)]
fn spawn_run(scenario: &Path, res: &Path) -> std::process::Child {
    use std::process::{Command, Stdio};
    Command::new(env!("CARGO_BIN_EXE_mobman"))
        .args([
            "run",
            scenario.to_str().unwrap(),
            "--no-plots",
            "--quiet",
            "--out",
        ])
        .arg(res)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// The hidden (temporary) files in `res`; none if it does not exist.
#[cfg(unix)]
fn hidden(res: &Path) -> Vec<String> {
    std::fs::read_dir(res)
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|name| name.starts_with('.'))
                .collect()
        })
        .unwrap_or_default()
}

/// Waits (at most a minute) until a temporary file appears in `res`.
#[cfg(unix)]
fn wait_for_temporary_file(res: &Path) {
    let start = std::time::Instant::now();
    while hidden(res).is_empty() {
        assert!(
            start.elapsed() < std::time::Duration::from_secs(60),
            "no temporary file"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// SIGTERM or SIGINT while the trajectory is being written: the temporary file is removed and
/// the exit status is 128 + the signal (143, 130).
#[cfg(unix)]
#[test]
fn a_signal_during_a_run_leaves_no_temporary_file() {
    use std::process::Command;
    use std::time::Duration;

    let dir = tempfile::tempdir().unwrap();
    // Far longer than the test waits: about 1e7 samples.
    let path = scenario(dir.path(), "long.toml", |t| {
        t.replace("duration = 60.0", "duration = 90000.0")
    });
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let res = dir.path().join(signal);
        let mut child = spawn_run(&path, &res);
        wait_for_temporary_file(&res);
        // Some rows written into it.
        std::thread::sleep(Duration::from_millis(200));
        let killed = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "{signal}: {status:?}");
        assert_eq!(names(&res), Vec::<String>::new(), "{signal}");
    }
}

/// SIGKILL runs no handler: the temporary trajectory stays, and the next run into the same
/// directory removes it (its own kind of file only).
#[cfg(unix)]
#[test]
fn a_run_removes_the_temporary_files_a_killed_run_left() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let long = scenario(d, "long.toml", |t| {
        t.replace("duration = 60.0", "duration = 90000.0")
    });
    let res = d.join("res");
    let mut child = spawn_run(&long, &res);
    wait_for_temporary_file(&res);
    child.kill().unwrap();
    child.wait().unwrap();
    let left = hidden(&res);
    assert_eq!(left.len(), 1, "{left:?}");
    assert!(left[0].starts_with(".trajectory.csv."), "{left:?}");
    // Not of mobman's kind: they stay.
    for other in [".notes.txt.ab12CD.txt", ".trajectory.csv.bak"] {
        std::fs::write(res.join(other), "mine").unwrap();
    }

    let short = scenario(d, "short.toml", |t| {
        t.replace("duration = 60.0", "duration = 0.05")
    });
    let out = run_without_plots(d, &short);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        names(&res),
        [
            ".notes.txt.ab12CD.txt",
            ".trajectory.csv.bak",
            "summary.json",
            "trajectory.csv"
        ]
    );
}
