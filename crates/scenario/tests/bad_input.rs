//! Bad input found by an audit of the scenario files: each is an error that names the key, the
//! value and what is allowed, never a value read the wrong way, a hang or a panic.

use mobman_scenario::Scenario;

mod common;
use common::assert_error;

#[test]
fn a_table_written_as_an_array_or_a_number_is_an_error_of_its_key() {
    for table in [
        "platform",
        "sensing",
        "output",
        "limits",
        "controller_model",
        "initial",
    ] {
        assert_error(
            &format!("{table} = [1.0, 2.0]\n"),
            &[
                &format!("`{table}` = [1.0, 2.0] is not allowed"),
                "invalid type: array, expected a table",
            ],
        );
    }
    assert_error(
        "arm = 1\n",
        &["`arm` = 1 is not allowed: invalid type: integer, expected a table"],
    );
    assert_error(
        "[arm]\npayload = \"x\"\n",
        &["`arm.payload` = \"x\" is not allowed: invalid type: string, expected a table"],
    );
}

/// A square whose side takes no time at its speed turned corners without end while its
/// corners were listed: `mobman check` hung.
#[test]
fn a_square_of_more_corners_than_samples_is_refused() {
    assert_error(
        "duration = 0.2\n[trajectory]\nkind = \"square\"\nside = 1e-300\nspeed = 1e300\n",
        &[
            "`trajectory.speed` = 1e300 is not allowed",
            "at most 1e7 × `trajectory.side` / `duration`",
        ],
    );
    assert_error(
        "[trajectory]\nkind = \"square\"\nside = 1e-6\nspeed = 10.0\n",
        &["`trajectory.speed` = 10 is not allowed"],
    );
    let fine = "[trajectory]\nkind = \"square\"\nside = 10.0\nspeed = 1.0\n";
    assert!(Scenario::parse(fine).unwrap().simulation().is_ok());
}

/// A stepped controller fed a state far out of the model's range returned NaN torques, and
/// its state became NaN, so that every later call returned NaN too: the call fails and the
/// state stays as it was.
#[test]
fn a_stepped_controller_refuses_a_command_that_is_not_finite_and_keeps_its_state() {
    let mut s = Scenario::default();
    s.sensing.rate = Some(1000.0);
    let (mut c, mut fresh) = (s.controller().unwrap(), s.controller().unwrap());
    let q = [0.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let dq = [0.0; 10];
    assert_eq!(
        c.step(0.0, &q, &dq).unwrap(),
        fresh.step(0.0, &q, &dq).unwrap()
    );
    let mut far = q;
    far[0] = 1e308;
    let e = c.step(1e-3, &far, &[1e308; 10]).unwrap_err().to_string();
    assert_eq!(
        e,
        "the command at t = 0.001 is not finite: `q` and `qdot` are far out of the model's range \
         (the controller's state is left as it was)"
    );
    assert_eq!((c.state(), c.time()), (fresh.state(), fresh.time()));
    let (next, expected) = (
        c.step(2e-3, &q, &dq).unwrap(),
        fresh.step(2e-3, &q, &dq).unwrap(),
    );
    assert!(next.u.iter().all(|u| u.is_finite()), "{next:?}");
    assert_eq!(next, expected);
}

/// A bad entry of an array key is named by its index, as a wrong type already was
/// (`limits.joint_torque.1`): the key alone left the reader to find which of five numbers.
#[test]
fn a_bad_entry_of_an_array_is_keyed_by_its_index() {
    assert_error(
        "[limits]\njoint_torque = [1.0, 1.0, 1.0, 1.0, nan]\n",
        &["`limits.joint_torque.4` = NaN is not allowed: it must be a finite number > 0 [N m]"],
    );
    assert_error(
        "[controller]\nkd = [300.0, 300.0, 300.0, 0.0, 300.0, 300.0, 300.0, 300.0]\n",
        &["`controller.kd.3` = 0 is not allowed: it must be a number in [1e-6, 1e6]"],
    );
}
