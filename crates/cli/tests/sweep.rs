//! `mobman sweep` and `mobman merge`: determinism, resume, shards, failures.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{mobman, names};

/// A short base scenario and a sweep over it, written into `dir`.
fn setup(dir: &Path, sweep: &str) -> PathBuf {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let base = std::fs::read_to_string(scenarios.join("paper-circle.toml")).unwrap();
    std::fs::write(
        dir.join("base.toml"),
        base.replace("duration = 60.0", "duration = 4.0"),
    )
    .unwrap();
    let path = dir.join("sweep.toml");
    std::fs::write(&path, format!("base = \"base.toml\"\n{sweep}")).unwrap();
    path
}

const GRID: &str = "[grid]\n\"controller.kd\" = [100.0, 300.0]\n\"controller.k1\" = [0.5, 1.0, 2.0]\n\n[random]\ncount = 2\nseed = 7\n\"terrain.lateral_friction\" = { min = 0.3, max = 0.7 }\n";

/// `results.csv` without its `wall_s` column (the only one that may differ between runs).
fn results_without_wall(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
    text.lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string())
        .collect()
}

fn sweep(dir: &Path, out: &str, extra: &[&str]) -> Output {
    let mut args = vec!["sweep", "sweep.toml", "--out", out, "--quiet"];
    args.extend(extra);
    mobman(&args, dir)
}

#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path(), GRID);
    assert!(sweep(dir.path(), "one", &["--jobs", "1"]).status.success());
    assert!(
        sweep(dir.path(), "two", &["--jobs", "2", "--no-plots"])
            .status
            .success()
    );
    let (a, b) = (
        results_without_wall(&dir.path().join("one")),
        results_without_wall(&dir.path().join("two")),
    );
    assert_eq!(a.len(), 13);
    assert_eq!(a, b);
    assert!(a[0].starts_with(
        "run,controller.k1,controller.kd,terrain.lateral_friction,status,message,position_error_rms"
    ));
    assert!(
        dir.path()
            .join("one/sweep_scatter_terrain_lateral_friction.png")
            .exists()
    );
}

/// The sweep `GRID` run whole into `dir/full`, and `dir/cut` as a crash would leave it: the
/// partial results `partial` makes of the full results' lines, an incomplete manifest. Gives
/// both directories and the full `results.csv`.
fn crashed(dir: &Path, partial: impl Fn(&[&str]) -> String) -> (PathBuf, String, PathBuf) {
    setup(dir, GRID);
    assert!(sweep(dir, "full", &["--no-plots"]).status.success());
    let full = dir.join("full");
    let text = std::fs::read_to_string(full.join("results.csv")).unwrap();
    let cut = dir.join("cut");
    std::fs::create_dir(&cut).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(cut.join("results.partial.csv"), partial(&lines)).unwrap();
    let manifest = std::fs::read_to_string(full.join("sweep.json")).unwrap();
    let manifest = manifest.replace("\"complete\": true", "\"complete\": false");
    std::fs::write(cut.join("sweep.json"), manifest).unwrap();
    (full, text, cut)
}

#[test]
fn an_interrupted_sweep_resumes_without_redoing_finished_runs() {
    let dir = tempfile::tempdir().unwrap();
    // Simulate a crash: five finished rows, then half a row, and an incomplete manifest.
    let (full, text, cut) = crashed(dir.path(), |lines| {
        format!("{}\n{}", lines[..6].join("\n"), &lines[6][..20])
    });
    let lines: Vec<&str> = text.lines().collect();
    // Without --resume the directory is protected.
    let refused = sweep(dir.path(), "cut", &[]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));
    let out = sweep(dir.path(), "cut", &["--resume", "--no-plots"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(results_without_wall(&cut), results_without_wall(&full));
    // The five finished rows were kept as they were, wall time included.
    let resumed = std::fs::read_to_string(cut.join("results.csv")).unwrap();
    assert_eq!(resumed.lines().take(6).collect::<Vec<_>>(), lines[..6]);
    assert!(!cut.join("results.partial.csv").exists());
}

#[test]
fn shards_merge_into_the_unsharded_result() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path(), GRID);
    assert!(sweep(dir.path(), "all", &["--no-plots"]).status.success());
    for k in ["1/3", "2/3", "3/3"] {
        let out = format!("shard{}", &k[..1]);
        assert!(
            sweep(dir.path(), &out, &["--shard", k, "--no-plots"])
                .status
                .success()
        );
    }
    let missing = mobman(
        &["merge", "shard1", "shard3", "--out", "merged", "--no-plots"],
        dir.path(),
    );
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("2/3"));
    let twice = mobman(
        &[
            "merge",
            "shard1",
            "shard1",
            "shard3",
            "--out",
            "merged",
            "--no-plots",
        ],
        dir.path(),
    );
    assert!(!twice.status.success());
    let merged = mobman(
        &["merge", "shard1", "shard2", "shard3", "--out", "merged"],
        dir.path(),
    );
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    assert_eq!(
        results_without_wall(&dir.path().join("merged")),
        results_without_wall(&dir.path().join("all"))
    );
    // A shard of another sweep is refused.
    setup(
        dir.path(),
        "[grid]\n\"controller.kd\" = [100.0, 200.0, 300.0]\n",
    );
    assert!(
        sweep(dir.path(), "other", &["--shard", "2/3", "--no-plots"])
            .status
            .success()
    );
    let mixed = mobman(
        &["merge", "shard1", "other", "shard3", "--out", "mixed"],
        dir.path(),
    );
    assert!(!mixed.status.success());
    assert!(String::from_utf8_lossy(&mixed.stderr).contains("not a shard of the same sweep"));
}

#[test]
fn a_diverging_run_is_recorded_and_the_others_go_on() {
    let dir = tempfile::tempdir().unwrap();
    // RK4 is stable with the paper's gains below a step of about 1e-4 only.
    let grid = "[grid]\n\"solver.method\" = [\"rk4\"]\n\"solver.step\" = [5e-5, 0.002]\n";
    setup(dir.path(), grid);
    let out = sweep(dir.path(), "res", &["--no-plots"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("2 runs: 1 ok, 1 diverged, 0 failed"),
        "{stderr}"
    );
    ok_then(&dir.path().join("res"), "diverged", "diverged at t =");
}

/// The first run of the sweep in `dir` is ok, the second has `status` and says `message`.
fn ok_then(dir: &Path, status: &str, message: &str) {
    let rows = results_without_wall(dir);
    assert!(rows[1].contains(",ok,"), "{}", rows[1]);
    let second = &rows[2];
    assert!(
        second.contains(&format!(",{status},")) && second.contains(message),
        "{second}"
    );
}

#[test]
fn bad_sweeps_are_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    for (sweep_text, needle) in [
        ("[grid]\n\"controller.kx\" = [1.0]\n", "kx"),
        (
            "[grid]\n\"arm.link_masses.7\" = [1.0]\n",
            "arm.link_masses.7",
        ),
        (
            "[grid]\n\"controller.kd\" = [100.0, -1.0]\n",
            "run 1 (controller.kd = -1.0)",
        ),
        ("[grid]\n\"controller.kd\" = []\n", "non-empty array"),
        (
            "[random]\ncount = 3\n\"terrain.gravity\" = { min = 2.0, max = 1.0 }\n",
            "terrain.gravity",
        ),
        (
            "[random]\ncount = 0\n",
            "[random] `count` = 0 is not allowed",
        ),
        (
            "[grid]\ncontroller.kd = [1.0]\n",
            "quote the dotted key: \"controller.kd\" = [1.0]",
        ),
        (
            "[random]\ncount = 2\ncontroller.kd = { min = 1.0, max = 2.0 }\n",
            "quote the dotted key: \"controller.kd\"",
        ),
        ("[gird]\n", "gird"),
    ] {
        setup(dir.path(), sweep_text);
        let out = sweep(dir.path(), "res", &[]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains(needle),
            "{needle}: {stderr}"
        );
        assert!(stderr.contains("sweep.toml"), "{stderr}");
        assert!(!stderr.contains("panicked"));
        assert!(!dir.path().join("res/results.partial.csv").exists());
    }
}

/// SIGTERM in the middle of a sweep: every run finished before it is in
/// `results.partial.csv`, no temporary file is left, and `--resume` redoes none of them.
#[cfg(unix)]
#[test]
fn a_killed_sweep_keeps_every_finished_run() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::Command;
    use std::time::{Duration, Instant};

    let dir = tempfile::tempdir().unwrap();
    let grid = "[grid]\n\"controller.kd\" = [150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 450.0, 500.0, 600.0, 700.0]\n\"controller.k1\" = [0.5, 1.0, 1.5, 2.0]\n";
    setup(dir.path(), grid);
    // Runs of the full 60 s, so that the sweep (40 runs) lasts long enough to be killed.
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    std::fs::copy(
        scenarios.join("paper-circle.toml"),
        dir.path().join("base.toml"),
    )
    .unwrap();
    assert!(
        sweep(dir.path(), "full", &["--no-plots", "--jobs", "1"])
            .status
            .success()
    );

    let mut child = Command::new(env!("CARGO_BIN_EXE_mobman"))
        .args([
            "sweep",
            "sweep.toml",
            "--out",
            "cut",
            "--quiet",
            "--no-plots",
        ])
        .args(["--jobs", "2"])
        .current_dir(dir.path())
        .spawn()
        .unwrap();
    let cut = dir.path().join("cut");
    let partial = cut.join("results.partial.csv");
    let rows = |text: &str| -> Vec<String> {
        text.split_inclusive('\n')
            .skip(1)
            .filter(|l| l.ends_with('\n'))
            .map(String::from)
            .collect()
    };
    let deadline = Instant::now() + Duration::from_secs(120);
    while rows(&std::fs::read_to_string(&partial).unwrap_or_default()).len() < 5 {
        assert!(Instant::now() < deadline, "no rows after 120 s");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before 5 rows were in its partial file"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    // Killed by the signal, or exiting 128 + 15 from a handler that cleaned up first.
    assert!(
        status.signal() == Some(15) || status.code() == Some(143),
        "the sweep ended before the kill: {status:?}"
    );

    assert_eq!(names(&cut), ["results.partial.csv", "sweep.json"]);
    let kept = rows(&std::fs::read_to_string(&partial).unwrap());
    assert!((5..40).contains(&kept.len()), "{} rows", kept.len());

    let resumed = mobman(
        &[
            "sweep",
            "sweep.toml",
            "--out",
            "cut",
            "--resume",
            "--no-plots",
        ],
        dir.path(),
    );
    assert!(resumed.status.success());
    let stdout = String::from_utf8_lossy(&resumed.stdout);
    assert!(
        stdout.contains(&format!("{} runs in", 40 - kept.len())),
        "{} kept: {stdout}",
        kept.len()
    );
    assert_eq!(
        results_without_wall(&cut),
        results_without_wall(&dir.path().join("full"))
    );
    // The kept rows are in results.csv as they were, wall time included.
    let results = std::fs::read_to_string(cut.join("results.csv")).unwrap();
    for row in &kept {
        assert!(results.contains(row.as_str()), "{row}");
    }
    assert_eq!(names(&cut), ["results.csv", "sweep.json"]);
}

/// `merge` refuses to write onto one of its inputs, rejects an unknown status naming the file,
/// the run and the allowed statuses, calls a read problem one, and leaves no output directory
/// behind when it fails.
#[test]
fn a_failed_merge_touches_no_input_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path(), GRID);
    let shards = ["s1", "s2"];
    for (k, out) in ["1/2", "2/2"].iter().zip(shards) {
        assert!(
            sweep(dir.path(), out, &["--shard", k, "--no-plots"])
                .status
                .success()
        );
    }
    let snapshot = |d: &str| -> Vec<(String, Vec<u8>)> {
        let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir.path().join(d))
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                let bytes = std::fs::read(e.path()).unwrap_or_default();
                (e.file_name().to_string_lossy().into_owned(), bytes)
            })
            .collect();
        files.sort();
        files
    };
    let merge = |out: &str| {
        mobman(
            &["merge", "s1", "s2", "--out", out, "--no-plots"],
            dir.path(),
        )
    };
    let stderr = |o: &Output| String::from_utf8_lossy(&o.stderr).into_owned();

    // Onto an input, also spelled another way.
    let before = snapshot("s2");
    for out in ["s2", "./s2/", "s1/../s2"] {
        let onto = merge(out);
        assert_eq!(onto.status.code(), Some(2), "bad input exits 2: {out}");
        assert!(
            stderr(&onto).contains("is the input s2"),
            "{}",
            stderr(&onto)
        );
        assert_eq!(snapshot("s2"), before);
    }

    // An unknown status.
    let results = dir.path().join("s1/results.csv");
    let good = std::fs::read_to_string(&results).unwrap();
    let row = good.lines().nth(2).unwrap();
    assert!(row.starts_with("2,") && row.contains(",ok,"), "{row}");
    std::fs::write(
        &results,
        good.replacen(row, &row.replacen(",ok,", ",okk,", 1), 1),
    )
    .unwrap();
    let unknown = merge("merged");
    let message = stderr(&unknown);
    assert_eq!(unknown.status.code(), Some(2));
    for needle in [
        "s1/results.csv",
        "run 2",
        "`okk`",
        "`ok`, `diverged`, `failed`",
    ] {
        assert!(message.contains(needle), "{needle}: {message}");
    }
    assert!(!dir.path().join("merged").exists());

    // A read problem (results.csv is a directory) is one, and says which file.
    std::fs::remove_file(&results).unwrap();
    std::fs::create_dir(&results).unwrap();
    let unreadable = merge("merged");
    let message = stderr(&unreadable);
    assert_eq!(unreadable.status.code(), Some(2));
    assert!(message.contains("cannot read s1/results.csv"), "{message}");
    assert!(!message.contains("cannot write"), "{message}");
    assert!(!dir.path().join("merged").exists());

    // A failed merge into a directory that was there keeps it.
    std::fs::create_dir(dir.path().join("kept")).unwrap();
    assert!(!merge("kept").status.success());
    assert!(dir.path().join("kept").is_dir());
    std::fs::remove_dir(&results).unwrap();
    std::fs::write(&results, good).unwrap();
    assert!(merge("kept").status.success());
}

/// The keys cli.md calls sweepable are: `duration`, `name`, and `controller_model.*` also when
/// the base has no `[controller_model]` (the override table is created).
#[test]
fn top_level_keys_and_controller_model_keys_are_sweepable() {
    let dir = tempfile::tempdir().unwrap();
    setup(
        dir.path(),
        "[grid]\n\"duration\" = [1.0, 2.0]\n\"name\" = [\"a\", \"b\"]\n",
    );
    let out = sweep(dir.path(), "top", &["--no-plots"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(results_without_wall(&dir.path().join("top")).len(), 5);
    setup(
        dir.path(),
        "[grid]\n\"controller_model.terrain.lateral_friction\" = [0.5, 0.1]\n\"controller_model.arm.link_masses.3\" = [1.0]\n",
    );
    let out = sweep(dir.path(), "believed", &["--no-plots"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = results_without_wall(&dir.path().join("believed"));
    // Believing the plant (0.5, mass 1.0) differs from believing 0.1: the override is used.
    let metrics = |row: &str| row.split_once(",ok,").unwrap().1.to_string();
    assert_ne!(metrics(&rows[1]), metrics(&rows[2]));
    let plant = mobman(
        &[
            "run",
            "base.toml",
            "--out",
            "plant",
            "--no-plots",
            "--quiet",
        ],
        dir.path(),
    );
    assert!(plant.status.success());
    let summary = std::fs::read_to_string(dir.path().join("plant/summary.json")).unwrap();
    let rms = summary
        .split("\"position_error_rms\": ")
        .nth(1)
        .and_then(|s| s.split([',', '\n']).next())
        .unwrap();
    assert!(
        rows[1].contains(&format!(",ok,,{rms},")),
        "{rms}: {}",
        rows[1]
    );
}

/// A shard checks its own runs only: a bad value in another shard's run does not stop it, and
/// stops that shard with the run named.
#[test]
fn a_shard_checks_its_own_runs() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path(), "[grid]\n\"controller.kd\" = [100.0, -1.0]\n");
    let first = mobman(
        &[
            "sweep",
            "sweep.toml",
            "--out",
            "s1",
            "--shard",
            "1/2",
            "--no-plots",
        ],
        dir.path(),
    );
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert!(
        String::from_utf8_lossy(&first.stdout).contains("checking the 1 run of shard 1/2"),
        "{}",
        String::from_utf8_lossy(&first.stdout)
    );
    let second = sweep(dir.path(), "s2", &["--shard", "2/2", "--no-plots"]);
    assert!(!second.status.success());
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(stderr.contains("run 1 (controller.kd = -1.0)"), "{stderr}");
    assert!(!dir.path().join("s2").exists());
}

/// The figures are over the keys that vary: a grid key of one value fixes it for every run and
/// is no axis, so one varying key gives the line, two the heat map, and no scatter is written.
#[test]
fn grid_keys_of_one_value_are_no_axes() {
    let dir = tempfile::tempdir().unwrap();
    let figures = |dir: &Path| -> Vec<String> {
        names(dir)
            .into_iter()
            .filter(|n| n.ends_with(".png"))
            .collect()
    };
    setup(
        dir.path(),
        "[grid]\n\"controller.kd\" = [100.0, 300.0]\n\"controller.k1\" = [1.0]\n",
    );
    assert!(sweep(dir.path(), "line", &[]).status.success());
    assert_eq!(figures(&dir.path().join("line")), ["sweep.png"]);
    setup(
        dir.path(),
        "[grid]\n\"controller.kd\" = [100.0, 300.0]\n\"controller.k1\" = [1.0]\n\
         \"controller.k2\" = [0.5, 1.0]\n",
    );
    assert!(sweep(dir.path(), "map", &[]).status.success());
    assert_eq!(figures(&dir.path().join("map")), ["sweep_heatmap.png"]);
    // The heat map's cells are labelled with the values as results.csv writes them.
    let svg = std::fs::read_to_string(dir.path().join("map/sweep_heatmap.svg")).unwrap();
    for value in ["100.0", "300.0", "0.5", "1.0"] {
        assert!(svg.contains(&format!("\n{value}\n")), "{value}");
    }
}

/// A run whose fault is a drawn value (a normal draw of a mass below 0) or a combination of
/// values (a swept `duration` that gives the base's controller rate more than 1e8 ticks) is
/// recorded as failed with the reason, and the others go on; a log-normal draw stays positive.
#[test]
fn a_drawn_or_combined_bad_value_fails_its_run_only() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let draws = "[random]\ncount = 8\nseed = 1\n\"platform.mass\" = { mean = 1.0, std = 2.0 }\n\
                 \"arm.link_masses.3\" = { median = 1.0, log_std = 3.0 }\n[grid]\n\"duration\" = [0.05]\n";
    setup(d, draws);
    let out = sweep(d, "drawn", &["--no-plots"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let rows = results_without_wall(&d.join("drawn"));
    let failed: Vec<&String> = rows.iter().filter(|r| r.contains(",failed,")).collect();
    assert!(!failed.is_empty() && failed.len() < 8, "{rows:?}");
    for row in &failed {
        assert!(row.contains("`platform.mass` = -"), "{row}");
    }
    assert!(rows.iter().any(|r| r.contains(",ok,")), "{rows:?}");
    assert!(
        !rows.iter().any(|r| r.contains("link_masses.3` =")),
        "{rows:?}"
    );

    let base = std::fs::read_to_string(d.join("base.toml")).unwrap();
    std::fs::write(
        d.join("base.toml"),
        format!("{base}\n[sensing]\nrate = 1e6\n"),
    )
    .unwrap();
    std::fs::write(
        d.join("sweep.toml"),
        "base = \"base.toml\"\n[grid]\n\"duration\" = [0.01, 1000.0]\n",
    )
    .unwrap();
    let out = sweep(d, "ticks", &["--no-plots"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    ok_then(
        &d.join("ticks"),
        "failed",
        "`sensing.rate` = 1000000 is not allowed",
    );
}

/// A corrupt row in the middle of `results.partial.csv` is dropped and said so; the finished
/// rows after it are kept as they were (wall time included), and only its run is done again.
#[test]
fn resume_keeps_the_rows_after_a_corrupt_one() {
    let dir = tempfile::tempdir().unwrap();
    let (full, text, cut) = crashed(dir.path(), |lines| {
        let corrupt = lines[2].replace(",ok,", ",okk,");
        assert_ne!(corrupt, lines[2]);
        format!(
            "{}\n{}\n{corrupt}\n{}\n",
            lines[0],
            lines[1],
            lines[3..6].join("\n")
        )
    });
    let lines: Vec<&str> = text.lines().collect();
    let out = sweep(dir.path(), "cut", &["--resume", "--no-plots"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("1 row not valid (line 3), dropped; its run is done again"),
        "{stderr}"
    );
    assert_eq!(results_without_wall(&cut), results_without_wall(&full));
    let resumed = std::fs::read_to_string(cut.join("results.csv")).unwrap();
    for kept in [1, 3, 4, 5] {
        assert!(
            resumed.lines().any(|l| l == lines[kept]),
            "{kept}: {resumed}"
        );
    }
}

/// `merge --out` and `sweep --out` refuse a directory that holds a run or another sweep, `run
/// --out` one that holds a sweep, and leave it as it was; merging the same sweep again into its
/// merged directory is allowed.
#[test]
fn merge_and_sweep_refuse_a_directory_of_another_result() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(
        d,
        "[grid]\n\"controller.kd\" = [100.0, 300.0]\n\"duration\" = [0.05]\n",
    );
    for k in ["1/2", "2/2"] {
        let out = sweep(d, &format!("s{}", &k[..1]), &["--shard", k, "--no-plots"]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let merge = |out: &str| mobman(&["merge", "s1", "s2", "--out", out, "--no-plots"], d);
    assert!(merge("merged").status.success());
    assert!(merge("merged").status.success(), "the same sweep again");
    // Another sweep, and a run.
    std::fs::write(
        d.join("sweep.toml"),
        "base = \"base.toml\"\n[grid]\n\"controller.kd\" = [200.0]\n\"duration\" = [0.05]\n",
    )
    .unwrap();
    assert!(sweep(d, "other", &["--no-plots"]).status.success());
    let base = std::fs::read_to_string(d.join("base.toml")).unwrap();
    std::fs::write(
        d.join("base.toml"),
        base.replace("duration = 4.0", "duration = 0.05"),
    )
    .unwrap();
    let run = mobman(
        &["run", "base.toml", "--out", "run", "--no-plots", "--quiet"],
        d,
    );
    assert!(run.status.success());
    for (target, holds) in [("other", "holds another sweep"), ("run", "holds a run")] {
        let before = names(&d.join(target));
        let results = std::fs::read(d.join(target).join(if target == "run" {
            "summary.json"
        } else {
            "results.csv"
        }))
        .unwrap();
        let out = merge(target);
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{e}");
        assert!(e.contains(holds), "{e}");
        assert_eq!(names(&d.join(target)), before);
        let after = std::fs::read(d.join(target).join(if target == "run" {
            "summary.json"
        } else {
            "results.csv"
        }))
        .unwrap();
        assert_eq!(after, results);
    }
    let out = sweep(d, "run", &["--no-plots"]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("holds a run"), "{e}");
    // And the reverse: a run into a sweep's directory.
    let before = names(&d.join("other"));
    let out = mobman(&["run", "base.toml", "--out", "other", "--quiet"], d);
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("other holds a sweep (its sweep.json)"), "{e}");
    assert_eq!(names(&d.join("other")), before);
}

/// With stderr not a terminal (a cluster's log), a sweep says how far it is every
/// `--heartbeat` seconds, while it checks and while it runs; `--quiet` says nothing.
#[test]
fn a_sweep_in_a_log_has_a_heartbeat() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(
        d,
        "[grid]\n\"controller.kd\" = [100.0, 200.0, 300.0, 400.0]\n\"duration\" = [30.0]\n",
    );
    let args = [
        "sweep",
        "sweep.toml",
        "--no-plots",
        "--jobs",
        "1",
        "--heartbeat",
        "0.05",
    ];
    let out = mobman(&[&args[..], &["--out", "beat"]].concat(), d);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{e}");
    assert!(
        e.lines()
            .any(|l| l.starts_with("runs ") && l.contains("/4  ")),
        "{e}"
    );
    let out = mobman(&[&args[..], &["--out", "quiet", "--quiet"]].concat(), d);
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `sweep.png`/`.svg` of a string key shows the names as categories; runs that diverged are
/// dots at 0, also two next to each other (not a line between them).
#[test]
fn sweep_plots_draw_names_as_categories_and_failed_runs_as_dots() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(
        d,
        "[grid]\n\"controller.dynamic\" = [\"factitious-force\", \"artificial-constraint\"]\n\"duration\" = [0.5]\n",
    );
    assert!(sweep(d, "names", &[]).status.success());
    let svg = std::fs::read_to_string(d.join("names/sweep.svg")).unwrap();
    for name in ["factitious-force", "artificial-constraint"] {
        assert!(svg.lines().any(|l| l.trim() == name), "{name}");
    }
    setup(
        d,
        "[grid]\n\"solver.method\" = [\"rk4\"]\n\"solver.step\" = [5e-5, 1e-4, 0.002, 0.004]\n\"duration\" = [0.5]\n",
    );
    let out = sweep(d, "dots", &[]);
    assert_eq!(out.status.code(), Some(1));
    let svg = std::fs::read_to_string(d.join("dots/sweep.svg")).unwrap();
    assert!(svg.matches("<circle").count() >= 2, "{svg}");
}

/// More jobs than runs start no more threads than runs: `--jobs 100000` of two runs took
/// minutes among idle workers, where the rows are the same as with one job.
#[test]
fn more_jobs_than_runs_give_the_same_rows_at_once() {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path(), "[grid]\n\"controller.kd\" = [100.0, 300.0]\n");
    let many = sweep(dir.path(), "many", &["--jobs", "100000", "--no-plots"]);
    assert!(many.status.success(), "{}", common::stderr(&many));
    assert!(
        sweep(dir.path(), "one", &["--jobs", "1", "--no-plots"])
            .status
            .success()
    );
    assert_eq!(
        results_without_wall(&dir.path().join("many")),
        results_without_wall(&dir.path().join("one"))
    );
}

/// A grid of 1e10 runs aborted with "memory allocation of 80000000000 bytes failed" and a
/// backtrace (exit 134): it is bad input, exit 2, and nothing is written.
#[test]
fn a_sweep_of_too_many_runs_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let values = "[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]";
    let keys = [
        "controller.k1",
        "controller.k2",
        "controller.kd",
        "controller.lambda",
        "platform.mass",
        "platform.wheel_mass",
        "platform.inertia_z",
        "terrain.gravity",
        "terrain.lateral_friction",
        "terrain.sign_smoothing",
    ];
    let grid: String = keys.map(|k| format!("\"{k}\" = {values}\n")).concat();
    setup(dir.path(), &format!("[grid]\n{grid}"));
    let out = sweep(dir.path(), "big", &[]);
    let message = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{message}");
    assert!(
        message.contains("sweep.toml: the sweep has 1e10 runs") && message.contains("at most 1e8"),
        "{message}"
    );
    assert!(!message.contains("panicked") && !message.contains("backtrace"));
    assert!(!dir.path().join("big").exists());
}
