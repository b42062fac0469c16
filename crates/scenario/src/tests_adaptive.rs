//! The adaptive controller's keys and the plant's terrain patches: defaults, round trips and
//! the error of each kind of mistake.

use super::*;
use crate::tests::assert_error;

const ADAPTIVE: &str = "[controller]\ndynamic = \"adaptive-factitious-force\"\n";

#[test]
fn the_adaptive_keys_have_working_defaults_and_round_trip() {
    let s = Scenario::parse(ADAPTIVE).unwrap();
    assert_eq!(
        s.controller.dynamic,
        Dynamic::AdaptiveFactitiousForce {
            kd: Some(crate::Kd::Scalar(300.0)),
            kd_inertia: None,
            adaptation_gain: sections::ADAPTATION_GAIN,
            estimate_bounds: [[0.0, 2.0], [0.0, 2.0]],
            leakage: 0.0,
        }
    );
    s.validate().unwrap();
    let text = format!(
        "{ADAPTIVE}adaptation_gain = [0.0, 0.5]\nestimate_bounds = [[0.05, 0.3], [0.1, 1.0]]\n"
    );
    let s = Scenario::parse(&text).unwrap();
    assert_eq!(Scenario::parse(&s.to_toml()).unwrap(), s);
    s.validate().unwrap();
}

#[test]
fn bad_adaptive_keys_are_named() {
    let cases: [(&str, &[&str]); 7] = [
        ("leakage = -1.0", &["`controller.leakage` = -1", "≥ 0"]),
        (
            "adaptation_gain = [-1.0, 0.0]",
            &["`controller.adaptation_gain.0` = -1", "≥ 0"],
        ),
        (
            "adaptation_gain = [1.0]",
            &["controller", "expected an array of 2 numbers"],
        ),
        (
            "estimate_bounds = [[0.0, 2.0]]",
            &["controller", "two arrays [min, max]"],
        ),
        (
            "estimate_bounds = [[0.0, 2.0], [0.0, 2.0, 3.0]]",
            &["controller", "two arrays of 2 numbers"],
        ),
        (
            "estimate_bounds = [[0.0, 2.0], [0.7, 0.6]]",
            &[
                "`controller.estimate_bounds.1.1` = 0.6",
                "greater than the lower bound",
            ],
        ),
        (
            "estimate_bounds = [[0.2, 2.0], [0.0, 2.0]]",
            &["`terrain.longitudinal_friction` = 0.1", "estimate_bounds"],
        ),
    ];
    for (line, needles) in cases {
        assert_error(&format!("{ADAPTIVE}{line}\n"), needles);
    }
    // The initial estimate is the controller's belief where it has one.
    assert_error(
        &format!(
            "{ADAPTIVE}estimate_bounds = [[0.0, 2.0], [0.0, 1.0]]\n\
             [controller_model.terrain]\nlateral_friction = 1.5\n"
        ),
        &["`controller_model.terrain.lateral_friction` = 1.5"],
    );
    // Keys of another kind are unknown for the factitious force.
    assert_error(
        "[controller]\nadaptation_gain = [0.1, 0.1]\n",
        &[
            "`controller.adaptation_gain`: unknown key for",
            "dynamic = \"factitious-force\"",
        ],
    );
}

const PATCH: &str = "[[terrain.patch]]\nx = [5.0, 12.0]\ny = [-2.0, 4.0]\n\
                     longitudinal_friction = 0.05\nlateral_friction = 0.2\nblend = 1.0\n";

#[test]
fn patches_parse_build_and_round_trip() {
    let s = Scenario::parse(&format!("{PATCH}{PATCH}")).unwrap();
    assert_eq!(s.terrain.patch.len(), 2);
    assert_eq!(s.terrain.patch[0].x, [5.0, 12.0]);
    assert_eq!(Scenario::parse(&s.to_toml()).unwrap(), s);
    s.validate().unwrap();
    // The plant feels the patch; the ground is the default.
    let (on, off) = s.with_robot(Resistance).unwrap();
    assert!((on / off - 0.5).abs() < 1e-9, "{on} vs {off}");
}

/// The plant's longitudinal resistance at x = 8 (on the patch) and x = 0 (off it).
struct Resistance;

impl WithRobot for Resistance {
    type Output = (f64, f64);
    type Error = Error;

    fn with<const N: usize, const W: usize>(
        self,
        robot: mobman_dynamics::Robot<N, W>,
    ) -> Result<(f64, f64), Error> {
        let resistance = |x: f64| {
            let h = rex_model::Heading::new(0.0);
            let v = rex_model::Vector3::new(1.0, 0.0, 0.0);
            let m = robot.total_mass();
            robot
                .terrain()
                .resistance(robot.platform().params(), m, [x, 0.0], h, &v)[0]
        };
        Ok((resistance(8.0), resistance(0.0)))
    }
}

#[test]
fn bad_patches_are_named() {
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "blend = 1.0",
            "blend = 0.0",
            &["`terrain.patch.0.blend` = 0", "> 0"],
        ),
        (
            "x = [5.0, 12.0]",
            "x = [5.0, 1.0]",
            &["`terrain.patch.0.x.1` = 1", "greater than the minimum"],
        ),
        (
            "lateral_friction = 0.2",
            "lateral_friction = -0.2",
            &["`terrain.patch.0.lateral_friction` = -0.2"],
        ),
        ("blend = 1.0", "blnd = 1.0", &["terrain.patch", "unknown"]),
    ];
    for (from, to, needles) in cases {
        assert_error(&PATCH.replacen(from, to, 1), needles);
    }
    assert_error(
        &PATCH.replacen("blend = 1.0\n", "", 1),
        &["terrain.patch", "blend"],
    );
    // The controller never sees patches: its model has none to override.
    assert_error(
        "[controller_model.terrain]\npatch = []\n",
        &["`controller_model.terrain.patch`: the controller believes the ground alone"],
    );
}

/// The controller believes the ground: a patch under the start changes the run, and the run is
/// the same whether the controller's model is left out or written as the ground.
#[test]
fn the_controller_does_not_see_patches() {
    let patch = "[[terrain.patch]]\nx = [-5.0, 5.0]\ny = [-5.0, 5.0]\n\
                 longitudinal_friction = 0.05\nlateral_friction = 0.15\nblend = 1.0\n";
    let run = |text: &str| {
        let s = Scenario::parse(&format!("duration = 3.0\n{text}")).unwrap();
        s.simulation().unwrap().run_summary().unwrap().metrics
    };
    let left_out = run(patch);
    let ground = "[controller_model.terrain]\nlateral_friction = 0.5\n";
    assert_eq!(left_out, run(&format!("{patch}{ground}")));
    assert_ne!(left_out, run(""));
}
