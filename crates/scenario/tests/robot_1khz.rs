//! The controller as a robot runs it (docs/studies.md, Inertia-shaped gains at 1 kHz, and
//! torque limits): the shipped 1 kHz scenarios track, and limits that bind at the start leave
//! the run converging.

use std::path::PathBuf;

use mobman_scenario::{LimitsSection, Scenario};
use mobman_sim::Summary;

fn load(name: &str) -> Scenario {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    Scenario::load(&root.join(name)).unwrap()
}

fn summary(s: &Scenario) -> Summary {
    s.simulation().unwrap().run_summary().unwrap()
}

#[test]
fn the_1khz_scenarios_track_as_well_as_the_paper_gains_at_20khz() {
    // The RMS position error of each path with the paper's kd = 300 at 20 kHz and the same
    // noise (docs/studies.md gives the commands): the 1 kHz runs must stay within 1.2x of it.
    for (file, paper_20khz) in [
        ("robot-1khz-circle.toml", 0.119),
        ("robot-1khz-square.toml", 0.500),
        ("ur5-1khz-circle.toml", 0.100),
    ] {
        let s = load(file);
        assert_eq!(s.sensing.rate, Some(1000.0), "{file}");
        let m = summary(&s).metrics;
        assert!(
            m.position.rms <= 1.2 * paper_20khz,
            "{file}: rms {}",
            m.position.rms
        );
        assert!(
            m.joints.last <= 1e-3,
            "{file}: final joint error {}",
            m.joints.last
        );
    }
}

#[test]
fn limits_that_bind_at_the_start_still_converge() {
    // The steady circle needs about 22 N m on its outer side, so 20 N m binds for ever
    // (docs/studies.md); 25 N m binds in the start transient only.
    let mut limited = load("studies/circle-1khz-limits.toml");
    limited.limits.side_torque = Some(25.0);
    let mut unlimited = limited.clone();
    unlimited.limits = LimitsSection::default();
    let free = summary(&unlimited).metrics;

    let sim = limited.simulation().unwrap();
    let columns = sim.layout().names();
    let at = |name: &str| columns.iter().position(|c| c == name).unwrap();
    let joint_limits = match &limited.limits.joint_torque {
        Some(mobman_scenario::JointTorque::Values(v)) => v.clone(),
        other => panic!("{other:?}"),
    };
    let mut beyond = Vec::new();
    let m = sim
        .run_rows(&mut |row| {
            for side in ["u1", "u2"] {
                if row[at(side)].abs() > 25.0 {
                    beyond.push((row[0], side.to_string()));
                }
            }
            for (i, limit) in joint_limits.iter().enumerate() {
                if row[at(&format!("tau{}", i + 1))].abs() > *limit {
                    beyond.push((row[0], format!("tau{}", i + 1)));
                }
            }
        })
        .unwrap()
        .metrics;
    assert!(beyond.is_empty(), "beyond a limit: {beyond:?}");
    assert!(
        m.at_limit.iter().any(|&share| share > 0.0),
        "no limit bound"
    );
    assert!(
        m.position.last <= 2.0 * free.position.last,
        "{} vs {}",
        m.position.last,
        free.position.last
    );
    assert!(
        m.joints.last <= 2.0 * free.joints.last,
        "{} vs {}",
        m.joints.last,
        free.joints.last
    );
}

#[test]
fn a_sampled_adaptive_controller_keeps_its_estimates_within_their_bounds() {
    // γ = 0.1 at 1 kHz, 4.2 m and 1 rad off the path, the side torques clamped at first and
    // no anti-windup: a rate held over one tick carries μ̂ past its upper bound (to 2.05 before
    // the estimates were clamped after each tick).
    let mut s = load("studies/adaptive-limits-1khz.toml");
    s.duration = 5.0;
    s.initial.pose = [3.0, -3.0, 1.0];
    s.limits.side_torque = Some(23.0);
    s.limits.anti_windup = mobman_controllers::AntiWindup::Off;
    let sim = s.simulation().unwrap();
    let columns = sim.layout().names();
    let at = |name: &str| columns.iter().position(|c| c == name).unwrap();
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    sim.run_rows(&mut |row| {
        for name in ["mu_hat", "f_hat"] {
            low = low.min(row[at(name)]);
            high = high.max(row[at(name)]);
        }
    })
    .unwrap();
    assert!(
        (0.0..=2.0).contains(&low) && (0.0..=2.0).contains(&high),
        "{low}..{high}"
    );
    // The estimates do reach a bound: the clamp is what holds them.
    assert!(low == 0.0 || high == 2.0, "{low}..{high}");
}

#[test]
fn a_sampled_data_scenario_defaults_to_the_explicit_pair() {
    use mobman_scenario::SolverSection;
    let method = |text: &str| match Scenario::parse(text).unwrap().solver {
        SolverSection::Bdf(_) => "bdf",
        SolverSection::Dopri5(_) => "dopri5",
        SolverSection::Rk43(_) => "rk43",
        SolverSection::Rk4 { .. } => "rk4",
    };
    assert_eq!(method(""), "bdf");
    assert_eq!(method("[sensing]\nrate = 1000.0\n"), "rk43");
    assert_eq!(
        method("[sensing]\nrate = 1000.0\n[solver]\nrtol = 1e-8\n"),
        "rk43"
    );
    assert_eq!(
        method("[sensing]\nrate = 1000.0\n[solver]\nmethod = \"dopri5\"\n"),
        "dopri5"
    );
    assert_eq!(
        method("[sensing]\nrate = 1000.0\n[solver]\nmethod = \"bdf\"\n"),
        "bdf"
    );
    assert_eq!(
        method("[sensing]\nrate = 1e3\n[solver]\nmethod = \"rk4\"\n"),
        "rk4"
    );
    // Written back, the choice is explicit and reads back the same.
    let s = Scenario::parse("[sensing]\nrate = 1000.0\n").unwrap();
    assert_eq!(Scenario::parse(&s.to_toml()).unwrap(), s);
    assert!(s.to_toml().contains("method = \"rk43\""));
}
