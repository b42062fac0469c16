//! Rows of sweep runs, the dotted keys of one scenario, and the errors' chains.

use std::path::Path;

use mobman_report::metric_names;
use mobman_scenario::Scenario;
use mobman_sweep::{Error, Status, Sweep, header, key_base, set_key, with_values};
use toml::{Table, Value};

/// A temporary directory (removed when dropped) holding a short `base.toml`.
fn dir() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("base.toml"), "duration = 0.3\n").unwrap();
    d
}

#[test]
fn with_values_is_set_key_after_set_key_then_the_schema() {
    let written: Table = "[controller]\nkd = 300.0\n".parse().unwrap();
    let scenario = Scenario::from_toml(&written).unwrap();
    let base = key_base(&scenario);
    let values = [
        ("controller.kd", Value::Float(211.0)),
        ("arm.link_masses.2", Value::Float(1.5)),
        (
            "controller_model.terrain.lateral_friction",
            Value::Float(0.3),
        ),
    ];
    let (table, swept) = with_values(&written, &base, values.clone()).unwrap();
    let mut by_hand = written.clone();
    for (k, v) in values {
        set_key(&mut by_hand, &base, k, v).unwrap();
    }
    assert_eq!(table, by_hand);
    assert_eq!(swept, Scenario::from_toml(&by_hand).unwrap());
    assert_eq!(swept.arm.link_masses, [3.0, 2.0, 1.5, 1.0]);
    let e = with_values(&written, &base, [("nothing.kd", Value::Float(1.0))]).unwrap_err();
    assert_eq!(e.key(), Some("nothing.kd"));
    let e = with_values(&written, &base, [("controller.kx", Value::Float(1.0))]).unwrap_err();
    assert_eq!(e.key(), Some("controller.kx"));
}

#[test]
fn rows_have_the_header_s_fields_and_a_bad_run_fails_naming_its_key() {
    let dir = dir();
    let d = dir.path();
    let text = "base = \"base.toml\"\n[grid]\n\"platform.mass\" = [42.0, -1.0]\n";
    let sweep = Sweep::parse(d, text).unwrap();
    let header = header(&sweep.keys(), &metric_names(sweep.joints()));
    let ok = sweep.run_one(0, None);
    assert_eq!(ok.status, Status::Ok);
    assert_eq!(ok.fields(sweep.joints()).len(), header.len());
    let bad = sweep.run_one(1, None);
    assert_eq!((bad.status, bad.metrics.is_none()), (Status::Failed, true));
    assert!(
        bad.message
            .starts_with("run 1 (platform.mass = -1.0): `platform.mass` = -1"),
        "{}",
        bad.message
    );
    let fields = bad.fields(sweep.joints());
    assert_eq!(fields.len(), header.len());
    assert_eq!((fields[0].as_str(), fields[2].as_str()), ("1", "failed"));
    assert_eq!(fields[1].parse::<f64>(), Ok(-1.0));
    // The check before the runs refuses the sweep for it, naming the run and the key.
    let e = sweep
        .check(&[0, 1], true, &Default::default())
        .err()
        .unwrap();
    assert_eq!(e.key(), Some("platform.mass"));
}

#[test]
fn errors_chain_their_context_first() {
    let dir = dir();
    let d = dir.path();
    let path = d.join("s.toml");
    std::fs::write(
        &path,
        "base = \"base.toml\"\n[grid]\n\"controller.kd\" = 1.0\n",
    )
    .unwrap();
    let e = Sweep::load(&path).unwrap_err();
    assert!(matches!(e, Error::InFile { .. }));
    assert_eq!(
        e.chain(),
        format!(
            "in sweep file {}: [grid] `controller.kd` = 1.0 is not allowed: it must be a \
             non-empty array",
            path.display()
        )
    );
    // A swept value of the wrong type inside a tagged table is named by its key.
    let sweep = Sweep::parse(
        d,
        "base = \"base.toml\"\n[grid]\n\"controller.kd\" = [\"x\"]\n",
    );
    let e = sweep
        .unwrap()
        .check(&[0], false, &Default::default())
        .err()
        .unwrap();
    assert_eq!(e.key(), Some("controller.kd"));
    assert_eq!(
        e.chain(),
        "run 0 (controller.kd = \"x\"): `controller.kd` = \"x\" is not allowed: invalid type: \
         string \"x\", expected a number or an array of numbers (one per reduced velocity)"
    );
    let e = Sweep::parse(Path::new("/nonexistent"), "base = \"b.toml\"\n").unwrap_err();
    assert!(
        e.chain()
            .starts_with("cannot read base scenario /nonexistent/b.toml: ")
    );
    // A base whose URDF arm cannot be read fails the sweep before any run (its results.csv
    // would have no joint columns).
    std::fs::write(d.join("arm.toml"), "[arm]\nurdf = \"no-such.urdf\"\n").unwrap();
    let e = Sweep::parse(d, "base = \"arm.toml\"\n").unwrap_err();
    let chain = e.chain();
    assert!(
        chain.starts_with(&format!(
            "base scenario: in scenario file {}: `arm.urdf`",
            d.join("arm.toml").display()
        )),
        "{chain}"
    );
    assert!(chain.contains("cannot read URDF file"), "{chain}");
}

/// 10 keys of 10 values are 1e10 runs, whose list of indices alone (80 GB) aborted `mobman
/// sweep` with "memory allocation failed" and a backtrace; past `usize` the count wrapped.
#[test]
fn a_sweep_of_more_than_1e8_runs_is_refused_before_anything_is_allocated() {
    let d = dir();
    let values = "[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]";
    let keys = ["k1", "k2", "kd", "lambda"]
        .map(|k| format!("controller.{k}"))
        .into_iter()
        .chain(["mass", "wheel_mass", "inertia_z"].map(|k| format!("platform.{k}")))
        .chain(["gravity", "lateral_friction", "sign_smoothing"].map(|k| format!("terrain.{k}")));
    let grid: String = keys.map(|k| format!("\"{k}\" = {values}\n")).collect();
    let e = Sweep::parse(d.path(), &format!("base = \"base.toml\"\n[grid]\n{grid}")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the sweep has 1e10 runs (the [grid] points × [random] `count`): at most 1e8 are allowed"
    );
    let draws =
        "[random]\ncount = 100000000000\nseed = 1\n\"platform.mass\" = { min = 1.0, max = 2.0 }\n";
    let e = Sweep::parse(d.path(), &format!("base = \"base.toml\"\n{draws}")).unwrap_err();
    assert!(e.to_string().contains("has 1e11 runs"), "{e}");
    let at_most =
        "[random]\ncount = 100000000\nseed = 1\n\"platform.mass\" = { min = 1.0, max = 2.0 }\n";
    let sweep = Sweep::parse(d.path(), &format!("base = \"base.toml\"\n{at_most}")).unwrap();
    assert_eq!(sweep.len(), 100_000_000);
}
