//! Paths of one's own and payloads: a table sampling the paper circle reproduces the circle
//! run, the figure eight is tracked, a payload of 0 is no payload bit for bit, a payload the
//! controller does not know gives the offset `−ΔD/(kd λ)` of docs/studies.md, and every misuse
//! of the new keys is named.

use std::path::{Path, PathBuf};

use mobman_dynamics::Robot;
use mobman_scenario::{Error, Scenario, WithRobot};
use nalgebra::SVector;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario(name: &str) -> Scenario {
    Scenario::load(&repo().join("scenarios").join(name)).unwrap()
}

/// The scenario's text read as if it were a file in `scenarios/`.
fn in_scenarios(text: &str) -> Result<Scenario, Error> {
    let mut s = Scenario::parse(text)?;
    s.resolve_paths(&repo().join("scenarios"));
    Ok(s)
}

/// Every sample row of `s` run for `duration` seconds, and the column names.
fn rows(mut s: Scenario, duration: f64) -> (Vec<String>, Vec<Vec<f64>>, mobman_sim::Metrics) {
    s.duration = duration;
    let simulation = s.simulation().unwrap();
    let columns = simulation.layout().names();
    let mut out = Vec::new();
    let summary = simulation
        .run_rows(&mut |row| out.push(row.to_vec()))
        .unwrap();
    (columns, out, summary.metrics)
}

fn column(columns: &[String], name: &str) -> usize {
    columns.iter().position(|c| c == name).unwrap()
}

#[test]
fn a_table_of_the_paper_circle_at_10_hz_reproduces_the_circle_run() {
    let circle = Scenario::parse(mobman_scenario::PAPER_CIRCLE).unwrap();
    let mut table = circle.clone();
    table.trajectory = mobman_scenario::Trajectory::Table {
        file: "circle-10hz.csv".into(),
    };
    table.resolve_paths(&repo().join("scenarios"));
    let (columns, a, _) = rows(circle, 60.0);
    let (_, b, _) = rows(table, 60.0);
    assert_eq!(a.len(), b.len());
    let (x, y) = (column(&columns, "x"), column(&columns, "y"));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(a, b)| (a[x] - b[x]).hypot(a[y] - b[y]))
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-3,
        "the table's run is {worst} m off the circle's"
    );
    assert!(worst > 0.0, "the two runs are the same run");
}

#[test]
fn the_figure_eight_is_tracked() {
    let (_, _, metrics) = rows(scenario("figure-eight.toml"), 80.0);
    // From 0.71 m off the start, at rest again at the origin after about 65 s.
    assert!(metrics.position.max > 0.7, "{:?}", metrics.position);
    // At rest Samson's law no longer turns the platform to remove a lateral error: what is
    // left when the path stops stays (4.5 mm).
    assert!(metrics.position.last < 1e-2, "{:?}", metrics.position);
    assert!(metrics.heading.last.abs() < 1e-2, "{:?}", metrics.heading);
    assert!(
        metrics.max_factitious < 1e-12,
        "u3 = {}",
        metrics.max_factitious
    );
}

#[test]
fn a_payload_of_zero_is_no_payload_bit_for_bit() {
    for (name, payload) in [
        (
            "paper-circle.toml",
            "payload = { mass = 0.0, com = [0.1, 0.0, 0.0] }",
        ),
        (
            "ur5-circle.toml",
            "payload = { mass = 0.0, com = [0.0, 0.0, 0.05] }",
        ),
    ] {
        let text = std::fs::read_to_string(repo().join("scenarios").join(name)).unwrap();
        // The payload as the first key of [arm].
        let mut loaded = String::new();
        for line in text.lines() {
            loaded += line;
            loaded += "\n";
            if line.starts_with("[arm]") {
                loaded += payload;
                loaded += "\n";
            }
        }
        let (plain, zero) = (in_scenarios(&text).unwrap(), in_scenarios(&loaded).unwrap());
        assert!(zero.arm.payload.is_some(), "{name}: {loaded}");
        let (_, a, _) = rows(plain, 3.0);
        let (_, b, _) = rows(zero, 3.0);
        assert_eq!(a, b, "{name}");
    }
}

/// D_r of the plant minus D_r of the controller's model at the joints `q_r`.
struct GravityGap {
    q_r: [f64; 5],
}

impl WithRobot for GravityGap {
    type Output = SVector<f64, 8>;
    type Error = Error;

    fn with<const N: usize, const W: usize>(
        self,
        robot: Robot<N, W>,
    ) -> Result<Self::Output, Error> {
        let mut q = SVector::<f64, W>::zeros();
        for (i, v) in self.q_r.iter().enumerate().take(N) {
            q[3 + i] = *v;
        }
        let d = robot
            .arm()
            .dynamics(9.81, rex_model::Heading::new(0.0), &q, &SVector::zeros())
            .d;
        Ok(SVector::from_fn(|i, _| if i < W { d[i] } else { 0.0 }))
    }
}

#[test]
fn a_payload_the_controller_does_not_know_gives_the_offset_of_its_weight() {
    let with = |payload: &str| {
        let text = format!(
            "[arm]\n{payload}\n[arm_trajectory]\namplitude = [0.0, 0.0, 0.0, 0.0, 0.0]\n\
             [controller_model.arm]\npayload = {{ mass = 0.0 }}\n"
        );
        Scenario::parse(&text).unwrap()
    };
    let s = with("payload = { mass = 1.0, com = [0.0, 0.0, 0.0] }");
    let (columns, rows, _) = rows(s.clone(), 30.0);
    let last = rows.last().unwrap();
    let offset: Vec<f64> = (1..=5)
        .map(|i| last[column(&columns, &format!("e_q{i}"))])
        .collect();
    // Expected: K_d s = −ΔD_r at rest, s = Λ e_q: e_q = −ΔD_r / (kd λ), ΔD_r the payload's
    // weight on the joints where they are (the platform's slow turn adds under 1 %).
    let q_r: [f64; 5] = std::array::from_fn(|i| last[column(&columns, &format!("q{}", i + 1))]);
    let plant = s.with_robot(GravityGap { q_r }).unwrap();
    let believed = with("").with_robot(GravityGap { q_r }).unwrap();
    for i in 0..5 {
        let expected = -(plant[3 + i] - believed[3 + i]) / 300.0;
        // Within 2 %, and 1e-3 rad for the joints the payload's weight does not load (the
        // platform's turn and the arm's swing couple into them).
        assert!(
            (offset[i] - expected).abs() <= 0.02 * expected.abs() + 1e-3,
            "joint {}: e_q = {} vs −ΔD/(kd λ) = {expected}",
            i + 1,
            offset[i]
        );
    }
    assert!(offset[1].abs() > 0.03, "joint 2 sags: {offset:?}");
}

/// Each text's error holds each of its needles.
fn assert_named(cases: &[(String, Vec<&str>)]) {
    for (text, needles) in cases {
        let message = error(text);
        for needle in needles {
            assert!(message.contains(needle), "{needle:?} in {message}");
        }
    }
}

fn error(text: &str) -> String {
    let e = in_scenarios(text).and_then(|s| s.validate().map(|_| s));
    e.expect_err("an error").to_string()
}

/// A CSV file in the temporary directory.
fn csv(name: &str, text: &str) -> String {
    let path = std::env::temp_dir().join(format!("mobman-paths-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn bad_tables_are_named_with_file_line_and_what_is_allowed() {
    let table = |file: &str| format!("[trajectory]\nkind = \"table\"\nfile = {file:?}\n");
    let cases = [
        (
            table("no-such.csv"),
            vec!["`trajectory.file`", "no-such.csv", "cannot be read"],
        ),
        (
            table(&csv("header.csv", "time,x,y\n0,0,0\n")),
            vec![
                "line 1",
                "the header is `time, x, y`",
                "`t, x, y` or `t, x, y, theta`",
            ],
        ),
        (
            table(&csv("few.csv", "t,x,y\n0,0,0\n1,1,0\n")),
            vec!["2 rows: at least 3"],
        ),
        (
            table(&csv("back.csv", "t,x,y\n0,0,0\n2,1,0\n1,2,0\n")),
            vec!["line 4", "`t` = 1 does not come after 2"],
        ),
        (
            table(&csv("nan.csv", "t,x,y\n0,0,0\n1,NaN,0\n2,2,0\n")),
            vec!["line 3", "`x` is NaN or infinite"],
        ),
        (
            table(&csv("word.csv", "t,x,y\n0,0,0\n1,one,0\n")),
            vec!["line 3", "`x` = \"one\" is not a number"],
        ),
        (
            table(&csv("ragged.csv", "t,x,y\n0,0,0\n1,1\n")),
            vec!["line 3", "2 fields, expected 3"],
        ),
        (
            table(&csv("short.csv", "t,x,y\n0,0,0\n1,1,0\n2,2,0\n")),
            vec!["times run from 0 to 2 s", "duration 60 s"],
        ),
        (
            "[arm_trajectory]\nkind = \"table\"\nfile = \"circle-10hz.csv\"\n".into(),
            vec!["`arm_trajectory.file`", "`t, q1, q2, q3, q4, q5`"],
        ),
    ];
    assert_named(&cases);
}

#[test]
fn bad_waypoints_and_payloads_are_named() {
    let path = |rest: &str| format!("[trajectory]\nkind = \"waypoints\"\nspeed = 1.0\n{rest}\n");
    let cases = [
        (
            path("points = [[0, 0], [1, 0]]"),
            vec!["`trajectory.points`", "2 points: at least 3"],
        ),
        (
            path("points = [[0, 0], [1, 0], [1, 0]]"),
            vec!["`trajectory.points.2`", "repeats"],
        ),
        (
            path("points = [[0, 0], [1e300, 1], [2, 0]]"),
            vec![
                "`trajectory.points.1.0` = 1e300",
                "magnitude at most 1e6 (m)",
            ],
        ),
        (
            path("points = [[0, 0], [1, 0, 3], [2, 0]]"),
            vec!["`trajectory.points`", "point 1 has 3 numbers"],
        ),
        (
            path("points = [[0, 0], [1, 1], [2, 0]]\nend_at_rest = false"),
            vec![
                "`trajectory.end_at_rest` = false",
                "before the duration 60 s",
            ],
        ),
        (
            path("points = [[0, 0], [0.5, 0.1], [1, 0]]"),
            vec!["`trajectory.speed` = 1", "lower the speed"],
        ),
        (
            path("points = [[0, 0], [1, 1], [2, 0]]\nacceleration = 0"),
            vec!["`trajectory.acceleration` = 0"],
        ),
        (
            "[arm]\npayload = { mass = -1 }\n".into(),
            vec!["`arm.payload.mass` = -1", "≥ 0"],
        ),
        (
            "[arm]\npayload = { mass = 1, com = [0, 0] }\n".into(),
            vec!["`arm.payload.com`", "3 numbers"],
        ),
        (
            "[arm]\npayload = { mass = 1, weight = 2 }\n".into(),
            vec![
                "`arm.payload.weight`",
                "unknown key, expected `mass` or `com`",
            ],
        ),
        (
            "[controller_model.arm]\npayload = { mass = -2 }\n".into(),
            vec!["`controller_model.arm.payload.mass` = -2"],
        ),
        (
            "[controller_model.arm]\nweight = 2\n".into(),
            vec!["`controller_model.arm.weight`", "unknown key"],
        ),
    ];
    assert_named(&cases);
}

#[test]
fn new_keys_survive_to_toml_and_the_speed_is_a_number_key() {
    for name in ["figure-eight.toml", "ur5-table.toml"] {
        let s = scenario(name);
        assert_eq!(Scenario::parse(&s.to_toml()).unwrap(), s, "{name}");
    }
    let table = toml::Table::try_from(scenario("figure-eight.toml")).unwrap();
    assert_eq!(table["trajectory"]["speed"].as_float(), Some(1.0));
    let ur5 = scenario("ur5-table.toml");
    let mobman_scenario::Trajectory::Table { file } = &ur5.trajectory else {
        panic!("a table path");
    };
    assert!(
        Path::new(file).is_absolute() && Path::new(file).exists(),
        "{file}"
    );
}

/// A scenario file of `scenarios/` with `more` appended.
fn with_more(name: &str, more: &str) -> Scenario {
    let text = std::fs::read_to_string(repo().join("scenarios").join(name)).unwrap();
    in_scenarios(&format!("{text}\n{more}")).unwrap()
}

#[test]
fn the_adaptive_controller_still_tracks_with_a_payload_it_does_not_know() {
    let name = "studies/payload-unknown.toml";
    let adaptive = with_more(
        name,
        "[controller]\ndynamic = \"adaptive-factitious-force\"\n",
    );
    let (_, _, fixed) = rows(scenario(name), 60.0);
    let (columns, rows, tracked) = rows(adaptive, 60.0);
    // The unknown kilogram loads the wheels: the fixed friction feed-forward falls short and
    // the platform ends 0.10 m off; the estimates take the load for friction and track.
    assert!(fixed.position.last > 0.08, "{:?}", fixed.position);
    assert!(tracked.position.last < 0.02, "{:?}", tracked.position);
    let last = rows.last().unwrap();
    let ratio = last[column(&columns, "f_hat")] / 0.5;
    assert!((ratio - 59.52 / 58.52).abs() < 2e-3, "f̂ / f = {ratio}");
}

#[test]
fn a_urdf_arm_s_controller_believes_its_own_payload() {
    let unknown = with_more(
        "ur5-table.toml",
        "[controller_model.arm]\npayload = { mass = 0.0 }\n",
    );
    let (_, _, known) = rows(scenario("ur5-table.toml"), 5.0);
    let (_, _, wrong) = rows(unknown, 5.0);
    assert!(known.joints.last < 1e-3, "{:?}", known.joints);
    assert!(
        wrong.joints.last > 10.0 * known.joints.last,
        "{:?} vs {:?}",
        wrong.joints,
        known.joints
    );
}

#[test]
fn a_table_with_a_heading_column_drives_that_heading() {
    // The paper circle at 10 Hz with θ_d = Ωt written out (wrapped, as a recorder would).
    let mut text = String::from("t,x,y,theta\n");
    for k in 0..=200 {
        let t = k as f64 / 10.0;
        let (s, c) = (0.1 * t).sin_cos();
        let theta = (0.1 * t + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        text += &format!("{t},{},{},{theta}\n", 10.0 * s, 10.0 * (1.0 - c));
    }
    let file = csv("heading.csv", &text);
    let circle = Scenario::parse(mobman_scenario::PAPER_CIRCLE).unwrap();
    let mut table = circle.clone();
    table.trajectory = mobman_scenario::Trajectory::Table { file };
    let (columns, a, _) = rows(circle, 20.0);
    let (_, b, _) = rows(table, 20.0);
    for name in ["x", "y", "theta"] {
        let k = column(&columns, name);
        let worst = a
            .iter()
            .zip(&b)
            .map(|(a, b)| (a[k] - b[k]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-3, "{name}: {worst}");
    }
}
