//! Errors inside the tagged tables (`[trajectory]`, `[controller]`, `[solver]`), which serde
//! reads whole before their keys: a value of the wrong type is named by its own key, and the
//! unknown keys and kinds still list what is allowed.

use super::*;
use crate::tests::assert_error;

/// `table`'s text after the paper circle's other tables.
fn with(table: &str) -> String {
    let mut text: toml::Table = PAPER_CIRCLE.parse().unwrap();
    let name = table.trim_start_matches('[').split(']').next().unwrap();
    text.remove(name);
    format!("{text}\n{table}\n")
}

#[test]
fn a_value_of_the_wrong_type_in_a_tagged_table_is_named_by_its_key() {
    let f64 = "is not allowed: invalid type: string \"x\", expected f64";
    let cases = [
        (
            "[trajectory]\nkind = \"circle\"\nradius = 10.0\nrate = \"x\"",
            format!("`trajectory.rate` = \"x\" {f64}"),
        ),
        (
            "[trajectory]\nkind = \"square\"\nside = true\nspeed = 1.0",
            "`trajectory.side` = true is not allowed: invalid type: boolean `true`, expected f64"
                .into(),
        ),
        (
            "[controller]\nk1 = \"x\"",
            format!("`controller.k1` = \"x\" {f64}"),
        ),
        (
            "[controller]\nkd = [1, 2]\nlambda = 2.0",
            "`controller.kd` = [1, 2] is not allowed: invalid length 2, expected a number or an \
             array of 8 numbers (one per reduced velocity: η1, η2, η3 and the arm's 5 joints)"
                .into(),
        ),
        (
            "[controller]\nlambda = \"x\"",
            format!("`controller.lambda` = \"x\" {f64}"),
        ),
        (
            "[controller]\ndynamic = \"artificial-constraint\"\nx0 = \"x\"",
            format!("`controller.x0` = \"x\" {f64}"),
        ),
        (
            "[controller]\ndynamic = \"adaptive-factitious-force\"\nadaptation_gain = [0.1, \"x\"]",
            format!("`controller.adaptation_gain.1` = \"x\" {f64}"),
        ),
        (
            "[controller]\ndynamic = \"adaptive-factitious-force\"\nestimate_bounds = [[0.0, 1.0]]",
            "`controller.estimate_bounds` = [[0.0, 1.0]] is not allowed: invalid length 1, \
             expected two arrays [min, max]"
                .into(),
        ),
        (
            "[controller]\nkinematic = \"samson\"\ndynamic = 3",
            "`controller.dynamic` = 3 is not allowed".into(),
        ),
        (
            "[solver]\nrtol = \"x\"",
            format!("`solver.rtol` = \"x\" {f64}"),
        ),
        (
            "[solver]\nmethod = \"rk4\"\nstep = \"x\"",
            format!("`solver.step` = \"x\" {f64}"),
        ),
        // Untagged tables had their keys named already; so do they still.
        (
            "[terrain]\ngravity = \"x\"",
            format!("`terrain.gravity` = \"x\" {f64}"),
        ),
        (
            "[[terrain.patch]]\nx = [0, 1]\ny = \"a\"",
            "`terrain.patch.0.y` = \"a\" is not allowed: invalid type".into(),
        ),
    ];
    for (table, expected) in &cases {
        assert_error(&with(table), &[expected]);
    }
}

#[test]
fn of_two_bad_values_the_first_is_named_and_the_good_ones_never() {
    // The bad key after good ones of a kind with keys that must be given.
    assert_error(
        &with("[trajectory]\nkind = \"circle\"\nradius = 10.0\nrate = \"x\""),
        &["`trajectory.rate`"],
    );
    let e = crate::tests::error_of(&with("[controller]\nk1 = 1.0\nk2 = \"y\"\nkd = \"y\""));
    assert!(e.starts_with("`controller.k2` = \"y\""), "{e}");
}

#[test]
fn the_file_is_named_with_the_exact_key() {
    let temp = tempfile::tempdir().unwrap();
    let dir = temp.path();
    let path = dir.join("bad-gain.toml");
    std::fs::write(&path, "[controller]\nkd = \"high\"\n").unwrap();
    let e = Scenario::load(&path).unwrap_err();
    assert_eq!(e.key(), Some("controller.kd"));
    assert_eq!(
        e.to_string(),
        format!(
            "in scenario file {}: `controller.kd` = \"high\" is not allowed: invalid type: \
             string \"high\", expected a number or an array of numbers (one per reduced \
             velocity)",
            path.display()
        )
    );
}

#[test]
fn unknown_keys_and_kinds_of_every_tagged_table_list_what_is_allowed() {
    let cases = [
        (
            "[trajectory]\nkind = \"line\"\nspeed = 1.0\nrate = 0.1",
            "`trajectory.rate`: unknown key for kind = \"line\", expected `speed`",
        ),
        (
            "[trajectory]\nkind = \"spiral\"",
            "`trajectory.kind` = \"spiral\" is not allowed: it must be one of `circle`, `square`, `line`",
        ),
        (
            "[controller]\ndynamic = \"adaptive-factitious-force\"\ngamma = 0.1",
            "`controller.gamma`: unknown key for kinematic = \"samson\", dynamic = \
             \"adaptive-factitious-force\", expected one of `adaptation_gain`, `dynamic`, \
             `estimate_bounds`, `k1`, `k2`, `kd`, `kd_inertia`, `kinematic`, `lambda`, \
             `leakage`",
        ),
        (
            "[controller]\ndynamic = \"pid\"",
            "`controller.dynamic` = \"pid\" is not allowed: it must be one of `factitious-force`, \
             `artificial-constraint`, `adaptive-factitious-force`",
        ),
        (
            "[controller]\nkinematic = \"pure-pursuit\"",
            "`controller.kinematic` = \"pure-pursuit\" is not allowed: it must be `samson`",
        ),
        (
            "[solver]\nmethod = \"bdf\"\nstep = 1e-4",
            "`solver.step`: unknown key for method = \"bdf\", expected one of `rtol`, `atol`, `max_step`",
        ),
        (
            "[solver]\nmethod = \"euler\"",
            "`solver.method` = \"euler\" is not allowed: it must be one of `bdf`, `dopri5`, `rk43`, `rk4`",
        ),
    ];
    for (table, expected) in cases {
        assert_error(&with(table), &[expected]);
    }
}

/// `[controller]` hands the kinematic controller the keys it lists for it, before the others.
#[test]
fn the_kinematic_controller_s_keys_are_those_the_controller_reads_first() {
    let written = toml::Table::try_from(Kinematic::Samson { k1: 1.0, k2: 1.0 }).unwrap();
    for key in written.keys() {
        assert!(
            crate::sections::CONTROLLER_KEYS[..3].contains(&key.as_str()),
            "{key}"
        );
    }
}
