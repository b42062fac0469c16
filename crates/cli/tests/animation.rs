//! `animation.html` (and `animation.gif`) of `mobman run` and `mobman animate`: the scene it holds against the run's
//! trajectory, its rebuilding from a run directory, and the page in a real headless browser.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

mod common;
use common::{example_robot_data, mobman, numbers, stderr};

/// `scenarios/<base>` with `duration` and `sample_period` replaced, written as `dir/<base>`
/// (a URDF file named relative to `scenarios/` still found).
fn scenario(dir: &Path, base: &str, duration: f64, sample_period: f64) -> PathBuf {
    scenario_with(dir, base, duration, sample_period, "")
}

/// [`scenario`] with `arm_keys` added to its `[arm]`.
fn scenario_with(
    dir: &Path,
    base: &str,
    duration: f64,
    sample_period: f64,
    arm_keys: &str,
) -> PathBuf {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let text = std::fs::read_to_string(scenarios.join(base))
        .unwrap()
        .replace("duration = 60.0", &format!("duration = {duration:?}"))
        .replace(
            "urdf = \"../",
            &format!("urdf = \"{}/../", scenarios.display()),
        );
    // After the `[arm]` line (and its comment).
    let arm = text.find("\n[arm]").unwrap() + 1;
    let end = arm + text[arm..].find('\n').unwrap() + 1;
    let text = format!("{}{arm_keys}{}", &text[..end], &text[end..]);
    let path = dir.join(base);
    let text = format!("{text}\n[output]\nsample_period = {sample_period:?}\n");
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `scenario` into `dir/res`; panics unless it succeeds.
fn run(dir: &Path, scenario: &Path) -> PathBuf {
    let out = mobman(
        &["run", scenario.to_str().unwrap(), "--out", "res", "--quiet"],
        dir,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    dir.join("res")
}

/// The columns of a `trajectory.csv`, by name.
fn trajectory(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn column(data: &(Vec<String>, Vec<Vec<f64>>), name: &str) -> Vec<f64> {
    let k = data.0.iter().position(|c| c == name).unwrap();
    data.1.iter().map(|r| r[k]).collect()
}

/// The scene inlined into `animation.html`.
fn scene(dir: &Path) -> Value {
    let page = std::fs::read_to_string(dir.join("animation.html")).unwrap();
    let open = r#"<script id="mobman-data" type="application/json">"#;
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

/// The scene's times and platform poses are the trajectory's, exactly; its tool point in the
/// platform frame, placed at the platform's pose, is the trajectory's x_ee, y_ee, z_ee; the
/// square's corner is marked at t = L / V.
#[test]
fn the_scene_holds_the_runs_samples() {
    let dir = tempfile::tempdir().unwrap();
    let res = run(
        dir.path(),
        &scenario(dir.path(), "paper-square.toml", 12.0, 0.05),
    );
    let csv = trajectory(&res);
    let s = scene(&res);
    assert_eq!(numbers(&s["t"]), column(&csv, "t"));
    for (key, name) in [("x", "x"), ("y", "y"), ("theta", "theta")] {
        assert_eq!(numbers(&s["platform_path"][key]), column(&csv, name));
    }
    let (x, y, theta) = (column(&csv, "x"), column(&csv, "y"), column(&csv, "theta"));
    let tool: Vec<Vec<f64>> = ["x", "y", "z"]
        .iter()
        .map(|k| numbers(&s["arm"]["tool"][k]))
        .collect();
    let ee: Vec<Vec<f64>> = ["x_ee", "y_ee", "z_ee"]
        .iter()
        .map(|k| column(&csv, k))
        .collect();
    for i in 0..x.len() {
        let (sin, cos) = theta[i].sin_cos();
        let world = [
            x[i] + cos * tool[0][i] - sin * tool[1][i],
            y[i] + sin * tool[0][i] + cos * tool[1][i],
            tool[2][i],
        ];
        for a in 0..3 {
            assert!((world[a] - ee[a][i]).abs() < 1e-12, "sample {i} axis {a}");
        }
    }
    // Five link frames per sample, each a position and a unit quaternion.
    assert_eq!(s["arm"]["links"], 5);
    let frames = numbers(&s["arm"]["frames"]);
    assert_eq!(frames.len(), 7 * 5 * x.len());
    for f in frames.chunks_exact(7) {
        let norm = f[3..].iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-5, "{f:?}");
    }
    // The gripper box's far end is the tool point: at joint angles zero, the arm of the
    // scenario (link lengths 1, 1, 0.5, box 0.5) reaches x = 2 at z = 1; the box is on frame 5.
    let visuals = s["arm"]["visuals"].as_array().unwrap();
    assert_eq!(visuals.len(), 1);
    assert_eq!(visuals[0]["shape"], "box");
    assert_eq!(visuals[0]["link"], 4);
    assert_eq!(numbers(&visuals[0]["size"]), [0.5, 0.3, 0.3]);
    // The square (L = 10 m, V = 1 m/s) turns at t = 10 s, the only corner before 12 s.
    let marks = s["marks"].as_array().unwrap();
    assert_eq!(marks.len(), 1, "{marks:?}");
    assert!((marks[0]["t"].as_f64().unwrap() - 10.0).abs() < 0.05 + 1e-9);
}

/// A run of more samples than `[output] animation_frames` draws that many, evenly spread from the
/// first sample to the last, each a sample of the trajectory; the corners are found on every
/// sample (a coarse frame spacing would see the circle's turn as jumps); the plots and the GIF
/// are drawn from the same frames, and `mobman animate` thins the same way.
#[test]
fn the_animation_draws_at_most_its_frame_count() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario(dir.path(), "paper-square.toml", 30.0, 0.01);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, format!("{text}animation_frames = 7\n")).unwrap();
    let res = run(dir.path(), &path);
    let csv = trajectory(&res);
    let t = column(&csv, "t");
    assert_eq!(t.len(), 3001);
    let s = scene(&res);
    let frames = numbers(&s["t"]);
    assert_eq!(frames, [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0]);
    assert_eq!(numbers(&s["platform_path"]["x"]).len(), 7);
    assert_eq!(numbers(&s["arm"]["frames"]).len(), 7 * 5 * 7);
    // The corners at 10, 20 and 30 s (the square of side 10 m at 1 m/s; the last sample is on
    // the new side), found on every sample.
    let marks: Vec<f64> = s["marks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["t"].as_f64().unwrap())
        .collect();
    assert_eq!(marks.len(), 3, "{marks:?}");
    for (mark, corner) in marks.iter().zip([10.0, 20.0, 30.0]) {
        assert!((mark - corner).abs() < 0.011, "{marks:?}");
    }
    let page = std::fs::read(res.join("animation.html")).unwrap();
    let out = mobman(&["animate", "res", "--quiet"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read(res.join("animation.html")).unwrap(), page);
}

/// `mobman animate` rebuilds the very page `mobman run` wrote, from the run's files alone.
#[test]
fn animate_rebuilds_the_page_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let res = run(
        dir.path(),
        &scenario(dir.path(), "paper-circle.toml", 3.0, 0.01),
    );
    let written = std::fs::read(res.join("animation.html")).unwrap();
    let gif = std::fs::read(res.join("animation.gif")).unwrap();
    assert!(gif.starts_with(b"GIF89a"));
    std::fs::remove_file(res.join("animation.html")).unwrap();
    std::fs::remove_file(res.join("animation.gif")).unwrap();
    let out = mobman(&["animate", "res", "--quiet"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    assert!(std::fs::read(res.join("animation.html")).unwrap() == written);
    assert!(std::fs::read(res.join("animation.gif")).unwrap() == gif);
    let out = mobman(&["animate", "res"], dir.path());
    assert!(String::from_utf8_lossy(&out.stdout).contains("animation.html"));
}

/// What is not the directory of a finished run is refused with exit 2, naming the file and
/// what is wrong; nothing is written.
#[test]
fn animate_refuses_what_is_not_a_finished_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let res = run(d, &scenario(d, "paper-circle.toml", 0.5, 0.01));
    let refuse = |dir: &str, says: &str| {
        let out = mobman(&["animate", dir], d);
        assert_eq!(out.status.code(), Some(2), "{dir}: {}", stderr(&out));
        assert!(stderr(&out).contains(says), "{dir}: {}", stderr(&out));
        assert!(!d.join(dir).join("animation.html").exists());
        assert!(!d.join(dir).join("animation.gif").exists());
    };
    std::fs::remove_file(res.join("animation.html")).unwrap();
    std::fs::remove_file(res.join("animation.gif")).unwrap();
    refuse("nowhere", "no such directory");

    let copy = |name: &str, edit: &dyn Fn(&str, String) -> String| {
        let to = d.join(name);
        std::fs::create_dir(&to).unwrap();
        for file in ["summary.json", "trajectory.csv"] {
            let text = std::fs::read_to_string(res.join(file)).unwrap();
            std::fs::write(to.join(file), edit(file, text)).unwrap();
        }
    };
    std::fs::create_dir(d.join("empty")).unwrap();
    refuse("empty", "summary.json");
    copy("notjson", &|f, t| {
        if f == "summary.json" { "{".into() } else { t }
    });
    refuse("notjson", "not valid JSON");
    copy("diverged", &|f, t| {
        if f == "summary.json" {
            t.replace("\"status\": \"ok\"", "\"status\": \"diverged\"")
        } else {
            t
        }
    });
    refuse("diverged", "diverged");
    copy("badscenario", &|f, t| {
        if f == "summary.json" {
            t.replace("\"wheel_radius\": 0.127", "\"wheel_radius\": -1.0")
        } else {
            t
        }
    });
    refuse("badscenario", "wheel_radius");
    for (name, x) in [("badnumber", "oops"), ("nan", "NaN")] {
        copy(name, &|f, t| {
            if f == "trajectory.csv" {
                // Data row 3's second field, x.
                let mut lines: Vec<String> = t.lines().map(str::to_owned).collect();
                let mut fields: Vec<&str> = lines[3].split(',').collect();
                fields[1] = x;
                lines[3] = fields.join(",");
                lines.join("\n")
            } else {
                t
            }
        });
        refuse(
            name,
            &format!("row 3, column `x`: `{x}` is not a finite number"),
        );
    }
    copy("nocolumn", &|f, t| {
        if f == "trajectory.csv" {
            t.replacen(",x_ee,", ",x_tool,", 1)
        } else {
            t
        }
    });
    refuse("nocolumn", "no column `x_ee`");
    std::fs::remove_file(res.join("trajectory.csv")).unwrap();
    refuse("res", "trajectory.csv");
}

/// What the browser test needs, or why it cannot run.
fn browser_tools() -> Result<(PathBuf, PathBuf), String> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser");
    let chromium = std::env::var_os("CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    if !chromium.exists() {
        return Err(format!("no Chromium at {}", chromium.display()));
    }
    if Command::new("node").arg("--version").output().is_err() {
        return Err("no `node` on the PATH".into());
    }
    if !folder.join("node_modules/playwright-core").is_dir() {
        return Err(format!(
            "no playwright-core: run `npm ci` in {}",
            folder.display()
        ));
    }
    Ok((folder, chromium))
}

/// The page in headless Chromium (software WebGL), every non-file request blocked: no console
/// error, a canvas that is not blank, the slider's corner mark, and `endEffector()` and
/// `platformPose()` at ten sample times equal to the trajectory's x_ee, y_ee, z_ee and x, y,
/// θ to 1e-9 (check.mjs). CI sets MOBMAN_BROWSER_TEST=required, so that a missing browser
/// fails there; elsewhere it is skipped with a message.
#[test]
fn a_headless_browser_shows_the_run() {
    let Some(report) = browser_check("paper-square.toml", 12.0, "") else {
        return;
    };
    assert_eq!(report["marks"], 1);
}

/// The same for an arm from a URDF file (the UR5 on the circle: six joints, no corner).
#[test]
fn a_headless_browser_shows_a_urdf_arm() {
    let Some(report) = browser_check("ur5-circle.toml", 6.0, "") else {
        return;
    };
    assert_eq!(report["marks"], 0);
    assert!(report["arm"].is_null());
}

/// The UR5 drawn with its meshes (example-robot-data's COLLADA files, found through
/// `package_dirs`): besides the checks above, the arm's pixels where the tool point projects.
#[test]
fn a_headless_browser_shows_a_ur5_with_its_meshes() {
    let Some(data) = example_robot_data() else {
        return;
    };
    let keys = format!("package_dirs = [{:?}]\n", data.display().to_string());
    let Some(report) = browser_check("ur5-circle.toml", 6.0, &keys) else {
        return;
    };
    // check.mjs failed unless a third of the pixels around the tool point are the arm's.
    assert!(report["arm"]["drawn"].as_u64().unwrap() > 0, "{report}");
}

/// A long run: 100,001 samples drawn as 100,000 frames, the most `[output] animation_frames`
/// allows (the viewer once spread such arrays into `Math.min(...)`, and the page stayed blank).
/// About a minute of software WebGL on a 55 MB page: `cargo test -- --ignored` runs it.
#[test]
#[ignore = "about a minute: a 55 MB page in headless Chromium; run with --ignored"]
fn a_headless_browser_shows_a_long_run() {
    let Some(report) = browser_check_with("paper-circle.toml", 1000.0, "", 100_000) else {
        return;
    };
    assert_eq!(
        (report["frames"].as_u64(), report["samples"].as_u64()),
        (Some(100_000), Some(100_001))
    );
}

/// Runs `scenarios/<base>` (with `arm_keys` in its `[arm]`) for `duration` and checks its page
/// in the browser (check.mjs): no failure, ten samples checked; the report, or None when the
/// browser test is skipped.
fn browser_check(base: &str, duration: f64, arm_keys: &str) -> Option<Value> {
    browser_check_with(base, duration, arm_keys, 0)
}

/// [`browser_check`] at a sample period of 0.01 s drawn with `frames` frames, unless `frames` is 0
/// (then a period of 0.05 s and the default frame count).
fn browser_check_with(base: &str, duration: f64, arm_keys: &str, frames: u64) -> Option<Value> {
    let (folder, chromium) = match browser_tools() {
        Ok(tools) => tools,
        Err(why) => {
            let required = std::env::var("MOBMAN_BROWSER_TEST").is_ok_and(|v| v == "required");
            assert!(!required, "the browser test cannot run: {why}");
            eprintln!(
                "skipped the browser test: {why} (MOBMAN_BROWSER_TEST=required makes this fail)"
            );
            return None;
        }
    };
    let dir = tempfile::tempdir().unwrap();
    let res = if frames == 0 {
        run(
            dir.path(),
            &scenario_with(dir.path(), base, duration, 0.05, arm_keys),
        )
    } else {
        let path = scenario_with(dir.path(), base, duration, 0.01, arm_keys);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, format!("{text}animation_frames = {frames}\n")).unwrap();
        run(dir.path(), &path)
    };
    let out = Command::new("node")
        .arg(folder.join("check.mjs"))
        .arg(&res)
        .args(["--zoom", "8"])
        .env("CHROMIUM", chromium)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", stderr(&out));
    let report: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(report["failures"], 0);
    assert_eq!(report["samples_checked"], 10);
    Some(report)
}
