//! `controller.kd` as an array, `controller.kd_inertia`, `[limits]` and the stepped controller:
//! what they accept, and the errors that name the key, the value and what is allowed.

use mobman_scenario::Scenario;

mod common;
use common::assert_error;

#[test]
fn a_gain_is_kd_or_kd_inertia_never_both() {
    assert_error(
        "[controller]\nkd = 300.0\nkd_inertia = 50.0\n",
        &["`controller`", "`kd` and `kd_inertia` are both given"],
    );
    assert_error(
        "[controller]\nkd_inertia = -1.0\n",
        &["`controller.kd_inertia` = -1", "a number in [1e-6, 1e6]"],
    );
    assert_error(
        "[controller]\nkd = [300.0, 300.0]\n",
        &[
            "`controller.kd` = [300, 300]",
            "invalid length 2",
            "array of 8 numbers",
        ],
    );
    assert_error(
        "[controller]\nkd = [300.0, 300.0, 300.0, 300.0, 300.0, 300.0, 300.0, 0.0]\n",
        &["`controller.kd.7` = 0", "a number in [1e-6, 1e6]"],
    );
    // Runaway gains are bad input, not a run that hangs or diverges.
    assert_error(
        "[controller]\nkd = [300.0, 300.0, 300.0, 300.0, 300.0, 300.0, 300.0, 1e14]\n",
        &[
            "`controller.kd.7` = 100000000000000",
            "a number in [1e-6, 1e6]",
        ],
    );
    assert_error(
        "[controller]\nkd_inertia = 1e7\n",
        &["`controller.kd_inertia` = 1", "a number in [1e-6, 1e6]"],
    );
    for key in ["kd_inertia = 50.0", "kd = [1, 2, 3, 4, 5, 6, 7]"] {
        let text = format!("[controller]\ndynamic = \"artificial-constraint\"\n{key}\n");
        assert_error(&text, &["artificial-constraint"]);
    }
}

#[test]
fn gains_of_every_form_run_and_are_written_back() {
    for gains in [
        "kd = 250.0",
        "kd = [300.0, 300.0, 300.0, 300.0, 300.0, 300.0, 300.0, 300.0]",
        "kd_inertia = 80.0",
    ] {
        for dynamic in ["factitious-force", "adaptive-factitious-force"] {
            let text = format!("duration = 0.5\n[controller]\ndynamic = \"{dynamic}\"\n{gains}\n");
            let s = Scenario::parse(&text).unwrap();
            assert_eq!(Scenario::parse(&s.to_toml()).unwrap(), s, "{text}");
            s.simulation().unwrap().run_summary().unwrap();
        }
    }
}

#[test]
fn a_diagonal_of_equal_gains_is_the_scalar_gain() {
    let run = |gains: &str| {
        let text = format!("duration = 1.0\n[controller]\n{gains}\n");
        let mut rows = Vec::new();
        let sim = Scenario::parse(&text).unwrap().simulation().unwrap();
        sim.run_rows(&mut |row| rows.push(row.to_vec())).unwrap();
        rows
    };
    assert_eq!(
        run("kd = 300.0"),
        run("kd = [300, 300, 300, 300, 300, 300, 300, 300]")
    );
}

#[test]
fn limits_are_checked_and_named() {
    assert_error(
        "[limits]\nside_torque = 0.0\n",
        &["`limits.side_torque` = 0", "a finite number > 0 [N m]"],
    );
    assert_error(
        "[limits]\njoint_torque = [1.0, 2.0]\n",
        &["`limits.joint_torque`", "invalid length 2", "5 numbers"],
    );
    assert_error(
        "[limits]\njoint_torque = \"urdf\"\n",
        &["`limits.joint_torque` = \"urdf\"", "for the 5R arm"],
    );
    assert_error(
        "[limits]\njoint_torque = \"soft\"\n",
        &["`limits.joint_torque`", "\"urdf\""],
    );
    assert_error(
        "[limits]\nanti_windup = \"maybe\"\n",
        &["`limits.anti_windup`", "freeze", "off"],
    );
    assert_error("[limits]\nside = 1.0\n", &["`limits.side`", "unknown"]);
}

#[test]
fn a_stepped_controller_needs_a_rate_and_checks_its_input() {
    let e = Scenario::default().controller().err().unwrap().to_string();
    assert!(e.contains("`sensing.rate`"), "{e}");
    let mut s = Scenario::default();
    s.sensing.rate = Some(1000.0);
    let mut c = s.controller().unwrap();
    assert_eq!(
        (c.joints(), c.rate(), c.state_names()),
        (5, 1000.0, &["eta3r"][..])
    );
    let q = [0.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let dq = [0.0; 10];
    let first = c.step(0.0, &q, &dq).unwrap();
    assert_eq!(first.tau.len(), 5);
    let e = c.step(1e-3, &q[..9], &dq).unwrap_err().to_string();
    assert!(e.contains("`q` has 9 entries, expected 10"), "{e}");
    let mut nan = dq;
    nan[4] = f64::NAN;
    let e = c.step(1e-3, &q, &nan).unwrap_err().to_string();
    assert!(e.contains("`qdot` entry 4"), "{e}");
    c.step(2e-3, &q, &dq).unwrap();
    let e = c.step(1e-3, &q, &dq).unwrap_err().to_string();
    assert!(e.contains("goes backwards"), "{e}");
    c.reset();
    assert_eq!(c.step(0.0, &q, &dq).unwrap(), first);
}

#[test]
fn the_applied_commands_stay_within_the_limits() {
    let text = "duration = 2.0\n[limits]\nside_torque = 40.0\njoint_torque = [100.0, 150.0, \
                50.0, 20.0, 2.0]\n[sensing]\nrate = 1000.0\n[controller]\nkd_inertia = 100.0\n";
    let sim = Scenario::parse(text).unwrap().simulation().unwrap();
    let columns = sim.layout().names();
    let at = |name: &str| columns.iter().position(|c| c == name).unwrap();
    let limited = [
        ("u1", 40.0),
        ("u2", 40.0),
        ("tau1", 100.0),
        ("tau2", 150.0),
        ("tau3", 50.0),
        ("tau4", 20.0),
        ("tau5", 2.0),
    ];
    let mut at_limit = 0;
    let summary = sim
        .run_rows(&mut |row| {
            for (name, limit) in limited {
                let v: f64 = row[at(name)];
                assert!(v.abs() <= limit, "{name} = {v} beyond {limit}");
                at_limit += usize::from(v.abs() == limit);
            }
        })
        .unwrap();
    assert!(at_limit > 0, "the limits never bound");
    let shares = &summary.metrics.at_limit;
    assert_eq!(shares.len(), 7);
    assert!(shares.iter().any(|&s| s > 0.0) && shares.iter().all(|&s| s < 1.0));
}
