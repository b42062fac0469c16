//! Loading the shipped files, and the error of each kind of mistake.

use super::*;

#[test]
fn the_built_in_default_is_the_paper_circle() {
    assert_eq!(Scenario::parse(PAPER_CIRCLE).unwrap(), Scenario::default());
}

#[test]
fn the_paper_square_differs_only_in_name_and_trajectory() {
    let text = include_str!("../../../scenarios/paper-square.toml");
    let expected = Scenario {
        name: "paper-square".into(),
        trajectory: Trajectory::Square {
            side: 10.0,
            speed: 1.0,
        },
        ..Scenario::default()
    };
    assert_eq!(Scenario::parse(text).unwrap(), expected);
}

#[test]
fn missing_tables_and_keys_take_the_defaults() {
    let s = Scenario::parse("name = \"x\"\n[controller]\nkd = 100.0\n").unwrap();
    assert_eq!(
        s.controller.dynamic,
        Dynamic::FactitiousForce {
            kd: Some(crate::Kd::Scalar(100.0)),
            kd_inertia: None
        }
    );
    assert_eq!(s.platform, PlatformParams::default());
    let s = Scenario::parse("[controller]\ndynamic = \"artificial-constraint\"\n").unwrap();
    assert_eq!(
        s.controller.dynamic,
        Dynamic::ArtificialConstraint {
            kd: Some(crate::Kd::Scalar(300.0)),
            kd_inertia: None,
            x0: 0.2
        }
    );
    let s = Scenario::parse("[solver]\nmethod = \"rk4\"\n").unwrap();
    assert_eq!(s.solver, SolverSection::Rk4 { step: 5e-5 });
}

fn toml_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            toml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

/// Every scenario in `scenarios/` and `scenarios/studies/` loads, builds, and reads back equal
/// from its own `to_toml` (sweep files, with a `base`, are the CLI's).
#[test]
fn every_shipped_scenario_loads_builds_and_round_trips() {
    let mut paths = Vec::new();
    toml_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios"),
        &mut paths,
    );
    let mut scenarios = 0;
    for path in &paths {
        let table: toml::Table = std::fs::read_to_string(path).unwrap().parse().unwrap();
        if table.contains_key("base") {
            continue;
        }
        scenarios += 1;
        let s = Scenario::load(path).unwrap_or_else(|e| panic!("{e}"));
        s.simulation()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(
            Scenario::parse(&s.to_toml()).unwrap(),
            s,
            "{}",
            path.display()
        );
    }
    assert!(scenarios >= 4, "{paths:?}");
}

/// The paper circle with `from` replaced by `to` (which must be in it).
fn edited(from: &str, to: &str) -> String {
    assert!(PAPER_CIRCLE.contains(from), "{from}");
    PAPER_CIRCLE.replacen(from, to, 1)
}

/// The message of the first error of `text`: reading it, or building its simulation.
pub(crate) fn error_of(text: &str) -> String {
    match Scenario::parse(text) {
        Ok(s) => s.simulation().err().expect("an error").to_string(),
        Err(e) => e.to_string(),
    }
}

/// The error of `text` contains every one of `needles`.
pub(crate) fn assert_error(text: &str, needles: &[&str]) {
    let e = error_of(text);
    for needle in needles {
        assert!(e.contains(needle), "missing {needle:?} in: {e}");
    }
}

#[test]
fn an_unknown_kind_is_named_with_the_allowed_ones() {
    let kind = "`trajectory.kind` = \"ellipse\" is not allowed: it must be one of `circle`, `square`, `line`";
    assert_error(
        &edited("\nkind = \"circle\"", "\nkind = \"ellipse\""),
        &[kind],
    );
    let method = "`solver.method` = \"euler\" is not allowed: it must be one of `bdf`, `dopri5`, `rk43`, `rk4`";
    assert_error(
        &format!("{PAPER_CIRCLE}\n[solver]\nmethod = \"euler\"\n"),
        &[method],
    );
    let dynamic = "`controller.dynamic` = \"pid\" is not allowed: it must be one of `factitious-force`, `artificial-constraint`, `adaptive-factitious-force`";
    assert_error(
        &edited("dynamic = \"factitious-force\"", "dynamic = \"pid\""),
        &[dynamic],
    );
    let kinematic = "`controller.kinematic` = \"pure-pursuit\" is not allowed: it must be `samson`";
    assert_error(
        &edited("kinematic = \"samson\"", "kinematic = \"pure-pursuit\""),
        &[kinematic],
    );
}

#[test]
fn an_unknown_key_inside_a_kind_is_named_with_the_kind_s_keys() {
    assert_error(
        &edited("rate = 0.1", "rate = 0.1\nradus = 3.0"),
        &["`trajectory.radus`: unknown key for kind = \"circle\", expected `radius` or `rate`"],
    );
    assert_error(
        &format!("{PAPER_CIRCLE}\n[solver]\nmethod = \"rk4\"\nstpe = 1e-5\n"),
        &["`solver.stpe`: unknown key for method = \"rk4\", expected `step`"],
    );
    assert_error(
        &edited("k1 = 1.0", "k1 = 1.0\nk3 = 2.0"),
        &[
            "`controller.k3`: unknown key for kinematic = \"samson\", dynamic = \"factitious-force\"",
            "expected one of `dynamic`, `k1`, `k2`, `kd`, `kd_inertia`, `kinematic`, `lambda`",
        ],
    );
    assert_error(
        &edited("mass = 42.0", "mass = 42.0\nmas = 1.0"),
        &["`platform.mas`: unknown key, expected one of `mass`, `wheel_mass`"],
    );
}

#[test]
fn a_key_of_another_kind_is_named_with_this_kind_s_keys() {
    assert_error(
        &edited("rate = 0.1", "rate = 0.1\nside = 3.0"),
        &["`trajectory.side`: unknown key for kind = \"circle\", expected `radius` or `rate`"],
    );
    assert_error(
        &edited("lambda = 1.0", "lambda = 1.0\nx0 = 0.3"),
        &[
            "`controller.x0`: unknown key for",
            "dynamic = \"factitious-force\"",
            "`kd`",
        ],
    );
    assert_error(
        &format!("{PAPER_CIRCLE}\n[solver]\nmethod = \"rk4\"\nrtol = 1e-8\n"),
        &["`solver.rtol`: unknown key for method = \"rk4\", expected `step`"],
    );
    let ac = edited(
        "dynamic = \"factitious-force\"",
        "dynamic = \"artificial-constraint\"\nx0 = 0.3",
    );
    let s = Scenario::parse(&ac).unwrap();
    assert_eq!(
        s.controller.dynamic,
        Dynamic::ArtificialConstraint {
            kd: Some(crate::Kd::Scalar(300.0)),
            kd_inertia: None,
            x0: 0.3
        }
    );
}

#[test]
fn a_missing_key_of_a_kind_is_named() {
    assert_error(
        &edited("radius = 10.0\n", ""),
        &["`trajectory.radius` = (missing) is not allowed: it must be given for kind = \"circle\""],
    );
    assert_error(
        &edited(
            "\nkind = \"circle\"\nradius = 10.0\nrate = 0.1",
            "\nkind = \"square\"\nside = 1.0",
        ),
        &["`trajectory.speed` = (missing)", "kind = \"square\""],
    );
    assert_error(
        &edited("\nkind = \"circle\"\n", "\n"),
        &["`trajectory.kind` = (missing)"],
    );
}

#[test]
fn arrays_of_the_wrong_length_are_named_too_long_and_too_short() {
    let cases = [
        (
            "link_masses = [3.0, 2.0, 1.0, 1.0]",
            "link_masses = [3, 2, 1, 1, 5]",
            "`arm.link_masses` = [3, 2, 1, 1, 5]",
            "invalid length 5, expected an array of 4 numbers",
        ),
        (
            "link_masses = [3.0, 2.0, 1.0, 1.0]",
            "link_masses = [3, 2, 1]",
            "`arm.link_masses` = [3, 2, 1]",
            "invalid length 3, expected an array of 4 numbers",
        ),
        (
            "pose = [0.5, -0.5, 0.0]",
            "pose = [0.5, -0.5, 0.0, 1.0]",
            "`initial.pose`",
            "invalid length 4, expected an array of 3 numbers",
        ),
        (
            "pose = [0.5, -0.5, 0.0]",
            "pose = []",
            "`initial.pose` = []",
            "invalid length 0, expected an array of 3 numbers",
        ),
        (
            "offset = [0.0, 0.5, 0.1, 0.1, 0.3]",
            "offset = [0.0, 0.5, 0.1, 0.1, 0.3, 0, 0]",
            "`arm_trajectory.offset`",
            "invalid length 7, expected an array of 5 numbers",
        ),
        (
            "offset = [0.0, 0.5, 0.1, 0.1, 0.3]",
            "offset = [0.0, 0.5, 0.1]",
            "`arm_trajectory.offset`",
            "invalid length 3, expected an array of 5 numbers",
        ),
    ];
    for (from, to, key, message) in cases {
        assert_error(&edited(from, to), &[key, message]);
    }
    assert_error(
        &format!("{PAPER_CIRCLE}\n[controller_model.arm]\nmount = [0, 0]\n"),
        &[
            "`controller_model.arm.mount` = [0, 0]",
            "invalid length 2, expected an array of 3 numbers",
        ],
    );
}

#[test]
fn bad_values_are_named_with_what_is_allowed() {
    let cases: [(&str, &str, &[&str]); 10] = [
        (
            "mass = 42.0",
            "mass = -42.0",
            &["`platform.mass` = -42 is not allowed: it must be a finite number > 0"],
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
        (
            "kd = 300.0",
            "kd = 0.0",
            &["`controller.kd` = 0", "[1e-6, 1e6]"],
        ),
        (
            "kd = 300.0",
            "kd = 1e300",
            &["`controller.kd`", "[1e-6, 1e6]"],
        ),
        ("k1 = 1.0", "k1 = 1e7", &["`controller.k1`", "[1e-6, 1e6]"]),
        (
            "lambda = 1.0",
            "lambda = 1e300",
            &["`controller.lambda`", "[1e-6, 1e6]"],
        ),
        ("rate = 0.1", "rate = 0.0", &["trajectory.rate", "≠ 0"]),
        (
            "duration = 60.0",
            "duration = 0.0",
            &["`duration` = 0", "> 0"],
        ),
        (
            "pose = [0.5, -0.5, 0.0]",
            "pose = [0.5, nan, 0.0]",
            &["initial.pose.1", "finite"],
        ),
    ];
    for (from, to, needles) in cases {
        assert_error(&edited(from, to), needles);
    }
    let extra: [(&str, &[&str]); 9] = [
        ("[solver]\nrtol = 2.0", &["solver.rtol", "[2.2e-14, 1)"]),
        // Finite for summary.json, which records the scenario; > 0 for the solver.
        (
            "[solver]\nmax_step = inf",
            &["`solver.max_step` = inf", "a finite number > 0"],
        ),
        (
            "[solver]\nmax_step = -1.0",
            &["`solver.max_step` = -1", "a finite number > 0"],
        ),
        (
            "[solver]\nmethod = \"rk4\"\nstep = 0.0",
            &["`solver.step` = 0", "> 0"],
        ),
        ("[output]\nsample_period = 0.0", &["output.sample_period"]),
        (
            "[output]\nanimation_frames = 1",
            &["`output.animation_frames` = 1", "an integer in [2, 100000]"],
        ),
        ("[sensing]\nposition = 0.01", &["sensing", "rate"]),
        (
            "[controller_model.terrain]\nlateral_frction = 0.3",
            &[
                "`controller_model.terrain.lateral_frction`: unknown key, expected one of \
                 `gravity`, `longitudinal_friction`",
            ],
        ),
        (
            "[controller_model.platform]\nmass = -1.0",
            &["controller_model.platform.mass", "> 0"],
        ),
    ];
    for (extra, needles) in extra {
        assert_error(&format!("{PAPER_CIRCLE}\n{extra}\n"), needles);
    }
}

#[test]
fn a_name_must_be_a_plain_file_name() {
    for bad in [
        "../../x",
        "/tmp/x",
        "",
        ".",
        "..",
        "a/b",
        "a\\\\b",
        "a\\u0000b",
        "a\\nb",
        "a\\u001bb",
        &"a".repeat(256),
    ] {
        let text = edited("name = \"paper-circle\"", &format!("name = \"{bad}\""));
        let e = Scenario::parse(&text)
            .unwrap()
            .simulation()
            .err()
            .expect(bad);
        assert_eq!(e.key(), Some("name"), "{bad}: {e}");
        assert!(e.to_string().contains("a plain file name"), "{e}");
    }
    for good in ["x", "paper circle", "a.b", "...", "ünï", &"a".repeat(255)] {
        let text = edited("name = \"paper-circle\"", &format!("name = \"{good}\""));
        assert!(Scenario::parse(&text).unwrap().validate().is_ok(), "{good}");
    }
}

/// Each message names the key at fault and what is allowed, and every
/// setting the simulation checks is refused here, before any run.
#[test]
fn settings_are_blamed_on_their_own_key() {
    let cases: [(&str, &str, &str, &[&str]); 4] = [
        (
            "duration = 60.0",
            "duration = 1e308",
            "duration",
            &["`duration` = 1e308", "1e7 times `output.sample_period`"],
        ),
        (
            "wheel_radius = 0.127",
            "wheel_radius = 1e300",
            "platform.wheel_radius",
            &["`platform.wheel_radius` = 1e300", "[1e-6, 1e6]"],
        ),
        (
            "[controller]",
            "[sensing]\nrate = 1e8\n\n[controller]",
            "sensing.rate",
            &["`sensing.rate` = 100000000", "1e8 / `duration`"],
        ),
        (
            "[controller]",
            "[solver]\nmethod = \"rk4\"\nstep = -1.0\n\n[controller]",
            "solver.step",
            &["`solver.step` = -1", "> 0"],
        ),
    ];
    for (from, to, key, needles) in cases {
        let e = Scenario::parse(&edited(from, to))
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(e.key(), Some(key), "{e}");
        for needle in needles {
            assert!(e.to_string().contains(needle), "missing {needle:?} in: {e}");
        }
    }
    // A duration shorter than the sample period is valid: samples at 0 and at the end; a BDF
    // run is not told about the rk4-only `solver.step`.
    let short = Scenario::parse(&edited("duration = 60.0", "duration = 1e-12")).unwrap();
    let simulation = short.simulation().unwrap();
    assert_eq!(simulation.sample_times(), [0.0, 1e-12]);
    assert!(simulation.run_summary().is_ok());
}

#[test]
fn a_loaded_file_s_errors_name_it() {
    let temp = tempfile::tempdir().unwrap();
    let dir = temp.path();
    let path = dir.join("bad.toml");
    std::fs::write(&path, "[trajectory]\nkind = \"ellipse\"\n").unwrap();
    let e = Scenario::load(&path).unwrap_err();
    assert_eq!(e.key(), Some("trajectory.kind"));
    assert!(
        e.to_string()
            .starts_with(&format!("in scenario file {}: ", path.display())),
        "{e}"
    );
    let e = Scenario::load(&dir.join("none.toml")).unwrap_err();
    assert!(e.to_string().contains("none.toml"), "{e}");
}

/// The advice of a divergence names the scenario's keys, right after the cause: its words in
/// full where no sampled-data bound applies (tests/divergence.rs runs the bounds).
#[test]
fn a_divergence_advises_in_the_scenario_s_keys() {
    use mobman_ode::OdeError;
    use mobman_sim::{Divergence, SimError, Solver};
    let message = |cause, solver| {
        let cause = Divergence::Solver(cause);
        SimError::Diverged {
            t: 1.25,
            advice: check::advice(None, &solver).on(&cause).to_string(),
            cause,
            state: vec![0.5, 1.0],
            coordinates: 1,
        }
        .to_string()
    };
    let collapsed = OdeError::StepSizeTooSmall { t: 1.25, h: 1e-15 };
    assert_eq!(
        message(collapsed, Solver::default()),
        "diverged at t = 1.250000 s: the step size collapsed to 1e-15 s: the solution changes \
         faster than a double can follow (a blow-up in the making, gains far too high, or a kink \
         of the model that no boundary declares); if the state below is still sound, loosen \
         `solver.rtol` and `solver.atol` (q = [0.5000])"
    );
    let blown = |solver| message(OdeError::NonFinite { t: 1.25 }, solver);
    let cause = "diverged at t = 1.250000 s: the state became NaN or infinite: the closed loop \
                 blows up (unstable gains or initial state";
    assert_eq!(
        blown(Solver::Rk4 { step: 1e-3 }),
        format!(
            "{cause}; or a `solver.step` above RK4's stability limit (about 1e-4 s for the \
             paper's gains in continuous control)) (q = [0.5000])"
        )
    );
    assert_eq!(blown(Solver::default()), format!("{cause}) (q = [0.5000])"));
}
