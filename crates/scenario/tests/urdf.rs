//! Scenarios with an arm from a URDF file: the shipped UR5 and Panda scenarios run and converge
//! with the factitious input at round-off, paths resolve against the scenario file, and every
//! misuse of the `[arm]` keys and the per-joint arrays is named.

use std::path::{Path, PathBuf};

use mobman_dynamics::Robot;
use mobman_scenario::{Error, Scenario, WithRobot};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario(name: &str) -> Scenario {
    Scenario::load(&repo().join("scenarios").join(name)).unwrap()
}

/// Runs `s` for `duration` seconds: the last row by column name, and the summary's metrics.
fn run(mut s: Scenario, duration: f64) -> (Vec<String>, Vec<f64>, mobman_sim::Metrics) {
    s.duration = duration;
    let simulation = s.simulation().unwrap();
    let columns = simulation.layout().names();
    let mut last = Vec::new();
    let summary = simulation.run_rows(&mut |row| last = row.to_vec()).unwrap();
    (columns, last, summary.metrics)
}

#[test]
fn ur5_circle_converges_with_the_factitious_input_at_round_off() {
    let s = scenario("ur5-circle.toml");
    assert_eq!(s.joints().unwrap(), 6);
    let (columns, last, metrics) = run(s, 20.0);
    for name in ["q6", "dq6", "e_q6", "tau6", "x_ee", "y_ee", "z_ee"] {
        assert!(columns.iter().any(|c| c == name), "{name} in {columns:?}");
    }
    assert!(!columns.iter().any(|c| c == "q7"));
    let at = |name: &str| last[columns.iter().position(|c| c == name).unwrap()];
    assert_eq!(at("t"), 20.0);
    // Starts 0.71 m off the circle; the paper's gains bring it within a few cm in 20 s.
    assert!(metrics.position.max > 0.7);
    assert!(metrics.position.last < 0.1, "{:?}", metrics.position);
    assert!(metrics.joints.last < 1e-4, "{:?}", metrics.joints);
    assert!(
        metrics.max_factitious < 1e-12,
        "u3 = {}",
        metrics.max_factitious
    );
    // The tool point is above the platform: base_link at 0.3 m, the UR5 reaching up and out.
    assert!(at("z_ee") > 0.3);
}

#[test]
fn panda_square_converges_with_the_factitious_input_at_round_off() {
    let s = scenario("panda-square.toml");
    assert_eq!(s.joints().unwrap(), 7);
    let (columns, _, metrics) = run(s, 8.0);
    assert!(columns.iter().any(|c| c == "tau7"));
    assert!(metrics.position.last < 0.1, "{:?}", metrics.position);
    assert!(metrics.joints.last < 1e-3, "{:?}", metrics.joints);
    assert!(
        metrics.max_factitious < 1e-12,
        "u3 = {}",
        metrics.max_factitious
    );
}

#[test]
fn the_urdf_path_is_resolved_against_the_scenario_file_and_survives_to_toml() {
    let s = scenario("ur5-circle.toml");
    let urdf = PathBuf::from(s.arm.urdf.clone().unwrap());
    assert!(urdf.is_absolute(), "{}", urdf.display());
    assert!(
        !urdf
            .components()
            .any(|c| c == std::path::Component::ParentDir)
    );
    assert_eq!(
        std::fs::canonicalize(&urdf).unwrap(),
        std::fs::canonicalize(repo().join("robots/ur5.urdf")).unwrap()
    );
    // Written back and read from text (no file, another working directory): the same arm.
    let again = Scenario::parse(&s.to_toml()).unwrap();
    assert_eq!(again, s);
    assert_eq!(again.joints().unwrap(), 6);
    assert!(again.to_toml().contains("tip_link = \"tool0\""));
    assert!(!again.to_toml().contains("link_masses"));
}

/// The number of joints the visitor sees.
struct Joints;

impl WithRobot for Joints {
    type Output = (usize, f64);
    type Error = Error;

    fn with<const N: usize, const W: usize>(
        self,
        robot: Robot<N, W>,
    ) -> Result<(usize, f64), Error> {
        Ok((N, robot.total_mass()))
    }
}

#[test]
fn the_visitor_sees_the_arm_s_size_and_every_link_s_mass() {
    let (n, mass) = scenario("panda-square.toml").with_robot(Joints).unwrap();
    assert_eq!(n, 7);
    // m_t of the platform plus all 13 links of the Panda, fingers and hand included.
    let platform = rex_model::PlatformParams::default().m_t();
    assert!((mass - platform - 17.451901).abs() < 1e-9, "{mass}");
    assert_eq!(Scenario::default().with_robot(Joints).unwrap().0, 5);
}

fn ur5_text(edit: impl Fn(String) -> String) -> String {
    let s = scenario("ur5-circle.toml");
    edit(s.to_toml())
}

fn error(text: &str) -> String {
    match Scenario::parse(text) {
        Ok(s) => s.simulation().err().expect("an error").to_string(),
        Err(e) => e.to_string(),
    }
}

fn assert_error(text: &str, needles: &[&str]) {
    let e = error(text);
    for needle in needles {
        assert!(e.contains(needle), "missing {needle:?} in: {e}");
    }
}

#[test]
fn keys_of_the_other_kind_of_arm_are_errors() {
    let with_masses =
        ur5_text(|t| t.replace("[arm]\n", "[arm]\nlink_masses = [1.0, 1.0, 1.0, 1.0]\n"));
    assert_error(
        &with_masses,
        &[
            "`arm`",
            "`link_masses` is a key of the 5R arm and not allowed with `urdf`",
        ],
    );
    let tip_without_urdf = Scenario::default()
        .to_toml()
        .replace("[arm]\n", "[arm]\ntip_link = \"tool0\"\n");
    assert_error(
        &tip_without_urdf,
        &["`tip_link` is a key of an arm from a URDF file and needs `urdf`"],
    );
}

#[test]
fn per_joint_arrays_have_exactly_n_entries() {
    let five = ur5_text(|t| {
        t.replacen(
            "offset = [0.0, -1.2, 1.5, -1.8, -1.57, 0.0]",
            "offset = [0.0, -1.2, 1.5, -1.8, -1.57]",
            1,
        )
    });
    assert_error(
        &five,
        &[
            "`arm_trajectory.offset` = [0, -1.2, 1.5, -1.8, -1.57]",
            "invalid length 5, expected an array of 6 numbers",
        ],
    );
    let initial = ur5_text(|t| {
        t.replace(
            "arm = [0.0, -1.2, 1.5, -1.8, -1.57, 0.0]",
            "arm = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        )
    });
    assert_error(
        &initial,
        &[
            "`initial.arm`",
            "invalid length 7, expected an array of 6 numbers",
        ],
    );
}

/// `text` without the lines that set `key`.
fn without(text: &str, key: &str) -> String {
    let set = format!("{key} = ");
    text.lines()
        .filter(|l| !l.starts_with(&set))
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn per_joint_keys_left_out_are_required_for_a_urdf_arm_and_the_5r_s_defaults_for_the_5r() {
    // Not the 5R's default ([0, 0.5, 0.1, 0.1, 0.3]), which the user never wrote.
    for key in ["offset", "amplitude", "frequency"] {
        let e = error(&ur5_text(|t| without(&t, key)));
        assert!(
            e.contains(&format!(
                "`arm_trajectory.{key}`: required for this arm of 6 joints"
            )),
            "{e}"
        );
        assert!(!e.contains("is not allowed"), "{e}");
    }
    assert_error(
        &ur5_text(|t| without(&t, "arm")),
        &["`initial.arm`: required for this arm of 6 joints"],
    );
    // The 5R without the keys takes its defaults, and writes them back.
    let five_r = without(&Scenario::default().to_toml(), "offset");
    let five_r = without(&without(&without(&five_r, "amplitude"), "frequency"), "arm");
    let s = Scenario::parse(&five_r).unwrap();
    assert_eq!(s, Scenario::default());
    assert!(s.to_toml().contains("offset = [0.0, 0.5, 0.1, 0.1, 0.3]"));
    s.validate().unwrap();
}

#[test]
fn urdf_errors_name_the_key_the_file_and_the_element() {
    let missing = ur5_text(|t| t.replace("robots/ur5.urdf", "robots/ur6.urdf"));
    assert_error(
        &missing,
        &["`arm.urdf`", "cannot read URDF file", "robots/ur6.urdf"],
    );
    let tip = ur5_text(|t| t.replace("tip_link = \"tool0\"", "tip_link = \"tool9\""));
    assert_error(
        &tip,
        &[
            "`arm.urdf`",
            "ur5.urdf",
            "tip_link \"tool9\"",
            "no link of this name",
        ],
    );
    // Without tip_link the UR5's tree has several leaves (tool0, ee_link, base).
    let no_tip = ur5_text(|t| t.replace("tip_link = \"tool0\"\n", ""));
    assert_error(
        &no_tip,
        &[
            "`arm.urdf`",
            "several leaves",
            "name the chain's end as tip_link",
        ],
    );
    let e = Scenario::load(&repo().join("scenarios/ur5-circle.toml"))
        .map(|mut s| {
            s.arm.urdf = Some("/nonexistent/arm.urdf".into());
            s.simulation().err().unwrap()
        })
        .unwrap();
    assert!(matches!(e, Error::Urdf { .. }));
    assert_eq!(e.key(), Some("arm.urdf"));
}

#[test]
fn the_controller_s_model_may_move_the_mount_but_must_keep_the_size() {
    let moved = ur5_text(|t| format!("{t}\n[controller_model.arm]\nmount = [0.12, 0.0, 0.3]\n"));
    let mut s = Scenario::parse(&moved).unwrap();
    s.duration = 2.0;
    let metrics = s.simulation().unwrap().run_summary().unwrap().metrics;
    assert!(metrics.max_factitious < 1e-9);
    let five_r =
        ur5_text(|t| format!("{t}\n[controller_model.arm]\nlink_masses = [3.0, 2.0, 1.0, 1.0]\n"));
    assert_error(
        &five_r,
        &[
            "`controller_model.arm.link_masses`",
            "not allowed with `urdf`; with `urdf` the keys are `urdf`, `base_link`",
        ],
    );
    let panda = repo().join("robots/panda.urdf");
    let other = ur5_text(|t| {
        format!(
            "{t}\n[controller_model.arm]\nurdf = \"{}\"\nbase_link = \"panda_link0\"\ntip_link = \"panda_hand_tcp\"\n",
            panda.display()
        )
    });
    assert_error(
        &other,
        &[
            "`controller_model.arm.urdf`",
            "has 7 movable joints",
            "6 (the size asked for)",
        ],
    );
}

#[test]
fn a_divergence_message_shows_all_of_q_for_the_arm_s_size() {
    // RK4 at 1 ms is ten times beyond the stability limit of the paper's gains.
    let text = ur5_text(|t| {
        let start = t.find("[solver]").unwrap();
        let end = t[start + 1..]
            .find("\n[")
            .map_or(t.len(), |i| start + 1 + i + 1);
        format!(
            "{}[solver]\nmethod = \"rk4\"\nstep = 1e-3\n{}",
            &t[..start],
            &t[end..]
        )
    });
    let mut s = Scenario::parse(&text).unwrap();
    s.duration = 1.0;
    let e = s.simulation().unwrap().run_summary().unwrap_err();
    let mobman_sim::SimError::Diverged {
        ref state,
        coordinates,
        ..
    } = e
    else {
        panic!("expected a divergence, got {e}");
    };
    // z = (q, w, η3r): 5 + 6 coordinates, 3 + 6 velocities, one controller state.
    assert_eq!((state.len(), coordinates), (21, 11));
    let message = e.to_string();
    let q = message.split("(q = [").nth(1).expect("q is shown");
    let q = q.split(']').next().unwrap();
    assert_eq!(q.split(", ").count(), 11, "{message}");
    assert!(message.contains("solver.step"), "{message}");
}

/// `[arm] package_dirs`: folders relative to the scenario file, made absolute, written back
/// only when given; a folder that is not there, or the key without `urdf`, is an error naming
/// the key.
#[test]
fn package_dirs_are_resolved_against_the_scenario_file_and_checked() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("share")).unwrap();
    let text = ur5_text(|t| t.replace("[arm]\n", "[arm]\npackage_dirs = [\"share\"]\n"));
    let file = dir.path().join("s.toml");
    std::fs::write(&file, &text).unwrap();
    let s = Scenario::load(&file).unwrap();
    assert_eq!(
        s.arm.package_dirs,
        [dir.path().join("share").to_string_lossy().into_owned()]
    );
    s.validate().unwrap();
    assert_eq!(Scenario::parse(&s.to_toml()).unwrap(), s);
    assert!(
        !scenario("ur5-circle.toml")
            .to_toml()
            .contains("package_dirs")
    );
    let missing =
        ur5_text(|t| t.replace("[arm]\n", "[arm]\npackage_dirs = [\"/nowhere/at/all\"]\n"));
    assert_error(
        &missing,
        &[
            "arm.package_dirs.0",
            "/nowhere/at/all",
            "no such folder",
            "ROS packages",
        ],
    );
    let not_strings = ur5_text(|t| t.replace("[arm]\n", "[arm]\npackage_dirs = [1]\n"));
    assert_error(&not_strings, &["package_dirs"]);
    let five_r = Scenario::default()
        .to_toml()
        .replace("[arm]\n", "[arm]\npackage_dirs = [\".\"]\n");
    assert_error(
        &five_r,
        &["`package_dirs` is a key of an arm from a URDF file and needs `urdf`"],
    );
}

/// The mount is a key of the scenario, not of the URDF file; `[controller_model.arm]` of a URDF
/// arm lists the keys of `[arm]` as the 5R's does, and takes a key its base does not write.
#[test]
fn mount_and_controller_model_arm_errors_name_the_scenario_key() {
    let text = std::fs::read_to_string(repo().join("scenarios/ur5-circle.toml")).unwrap();
    let load = |text: &str| {
        let file = repo().join("scenarios/mount-test.toml");
        Scenario::parse(text)
            .map_err(|e| e.in_file(&file).to_string())
            .and_then(|mut s| {
                s.resolve_paths(&repo().join("scenarios"));
                s.simulation().map(|_| ()).map_err(|e| e.to_string())
            })
    };
    let nan = text.replace("mount_rpy = [0.0, 0.0, 0.0]", "mount_rpy = [0.0, nan, 0.0]");
    let e = load(&nan).unwrap_err();
    assert!(
        e.contains("`arm.mount_rpy.1` = NaN is not allowed: it must be a finite number"),
        "{e}"
    );
    assert!(!e.contains("arm.urdf"), "{e}");
    let e = load(&format!("{text}\n[controller_model.arm]\nfoo = 1\n")).unwrap_err();
    assert!(
        e.contains("`controller_model.arm.foo`: unknown key, expected one of `mount`"),
        "{e}"
    );
    assert!(e.contains("`mount_rpy`"), "{e}");
    let rootless = text.replace("base_link = \"base_link\"\n", "");
    load(&format!(
        "{rootless}\n[controller_model.arm]\nbase_link = \"base_link\"\n"
    ))
    .unwrap();
}
