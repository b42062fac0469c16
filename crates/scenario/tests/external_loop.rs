//! A robot's loop outside the simulator, on the scenario's own plant: measure, step the
//! controller, hold its command to the next tick. It gives `mobman run`'s rows bit for bit.

use mobman_scenario::Scenario;

#[test]
fn the_scenarios_controller_and_plant_in_a_loop_give_the_runs_numbers() {
    for dynamic in ["factitious-force", "adaptive-factitious-force"] {
        let text = format!(
            "duration = 1.0\n[controller]\ndynamic = \"{dynamic}\"\nkd_inertia = 20.0\n\
             [limits]\nside_torque = 30.0\njoint_torque = [100, 100, 30, 10, 2]\n\
             [sensing]\nrate = 1000.0\nposition = 0.002\nheading = 0.002\njoints = 0.001\n\
             seed = 3\n[output]\nsample_period = 0.001\n"
        );
        let scenario = Scenario::parse(&text).unwrap();
        let sim = scenario.simulation().unwrap();
        let columns = sim.layout().names();
        let at = |name: &str| columns.iter().position(|c| c == name).unwrap();
        let mut rows = Vec::new();
        sim.run_rows(&mut |row| rows.push(row.to_vec())).unwrap();

        let mut controller = scenario.controller().unwrap();
        let mut plant = scenario.plant().unwrap();
        let period = 1.0 / controller.rate();
        let (mut saturated, mut k) = (0, 0u64);
        loop {
            let t = k as f64 * period;
            if t >= scenario.duration {
                break;
            }
            let (q, dq) = plant.measure();
            let command = controller.step(t, &q, &dq).unwrap();
            saturated += usize::from(command.saturated);
            let row = &rows[k as usize];
            let (exact, _) = plant.coordinates();
            assert_eq!(
                &row[at("x")..at("x") + 5],
                &exact[..5],
                "{dynamic}: tick {k}"
            );
            assert_eq!(
                [
                    row[at("u1")],
                    row[at("u2")],
                    row[at("tau1")],
                    row[at("tau5")]
                ],
                [command.u[0], command.u[1], command.tau[0], command.tau[4]],
                "{dynamic}: tick {k}"
            );
            k += 1;
            let t_next = (k as f64 * period).min(scenario.duration);
            plant.advance(command.u, &command.tau, t_next).unwrap();
        }
        assert_eq!(k, 1000);
        assert!(saturated > 0, "{dynamic}: the limits never bound");
        let (last, _) = plant.coordinates();
        assert_eq!(
            rows.last().unwrap()[at("x")],
            last[0],
            "{dynamic}: at the end"
        );
    }
}

/// `Scenario::external` (what `mobman.contact` drives MuJoCo with) on the scenario's own plant:
/// its noise, its commands, its rows and its metrics are the simulation's, to round-off (it
/// finds `w` by least squares from `q̇`, where the simulation has `w` itself).
#[test]
fn an_external_run_on_mobmans_own_plant_gives_the_runs_rows_and_metrics() {
    for dynamic in ["factitious-force", "adaptive-factitious-force"] {
        let text = format!(
            "duration = 0.5\n[controller]\ndynamic = \"{dynamic}\"\nkd_inertia = 20.0\n\
             [limits]\nside_torque = 30.0\njoint_torque = [100, 100, 30, 10, 2]\n\
             [sensing]\nrate = 1000.0\nposition = 0.002\nheading = 0.002\njoints = 0.001\n\
             velocities = 0.01\nseed = 3\n[output]\nsample_period = 0.005\n"
        );
        let scenario = Scenario::parse(&text).unwrap();
        let sim = scenario.simulation().unwrap();
        let mut rows = Vec::new();
        let summary = sim.run_rows(&mut |row| rows.push(row.to_vec())).unwrap();

        let mut external = scenario.external(vec!["extra".into()]).unwrap();
        let mut columns = sim.layout().names();
        columns.extend(["slip1", "slip2", "extra"].map(String::from));
        assert_eq!(external.layout().names(), columns);
        let mut plant = scenario.plant().unwrap();
        let period = 1.0 / external.rate();
        let times = external.sample_times();
        let mut ours = Vec::new();
        for k in 0..500u64 {
            let t = k as f64 * period;
            let (q, dq) = plant.coordinates();
            let command = external.tick(t, &q, &dq).unwrap().unwrap();
            if k % 5 == 0 {
                let row = external.sample(times[ours.len()], &q, &dq, &[7.0]);
                ours.push(row.unwrap().unwrap());
            }
            plant
                .advance(command.u, &command.tau, (k + 1) as f64 * period)
                .unwrap();
        }
        let (q, dq) = plant.coordinates();
        ours.push(external.sample(0.5, &q, &dq, &[7.0]).unwrap().unwrap());
        assert_eq!(ours.len(), rows.len());
        for (k, (ours, theirs)) in ours.iter().zip(&rows).enumerate() {
            for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-8 * (1.0 + b.abs()),
                    "{dynamic}: row {k}, {}: {a} against {b}",
                    columns[i]
                );
            }
            // No slip on mobman's plant; the extra column as given.
            let tail = &ours[ours.len() - 3..];
            assert!(tail[0].abs() < 1e-12 && tail[1].abs() < 1e-12, "{tail:?}");
            assert_eq!(tail[2], 7.0);
        }
        let mine = external.finish(500).unwrap();
        let m = (&mine.metrics, &summary.metrics);
        assert!((m.0.position.rms - m.1.position.rms).abs() < 1e-9);
        assert!((m.0.joints.last - m.1.joints.last).abs() < 1e-9);
        assert_eq!(m.0.max_side_torque, m.1.max_side_torque);
        assert_eq!(mine.stats.steps, 500);
        assert_eq!(
            mine.controller_state
                .iter()
                .map(|s| s.0)
                .collect::<Vec<_>>(),
            summary
                .controller_state
                .iter()
                .map(|s| s.0)
                .collect::<Vec<_>>()
        );
    }
}

#[test]
fn an_external_run_needs_a_rate_and_says_what_is_wrong_with_its_input() {
    let error = Scenario::default().external(Vec::new()).err().unwrap();
    assert!(error.to_string().contains("sensing.rate"), "{error}");
    let scenario = Scenario::parse("[sensing]\nrate = 1000.0\n").unwrap();
    let mut external = scenario.external(Vec::new()).unwrap();
    let q = [0.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let error = external.tick(0.0, &q[..9], &q).unwrap_err().to_string();
    assert!(error.contains("`q` = 9"), "{error}");
    let error = external.sample(0.0, &q, &q, &[]).unwrap_err().to_string();
    assert!(error.contains("first tick"), "{error}");
    // A state the controller cannot take (NaN) ends the run as diverged, not as bad input.
    let mut nan = q;
    nan[0] = f64::NAN;
    assert!(external.tick(0.0, &nan, &q).unwrap().is_none());
    let failure = external.finish(0).unwrap_err().to_string();
    assert!(failure.contains("diverged at t = 0"), "{failure}");
}

/// A plant that diverged stays diverged, at its last state before it, and says when it did:
/// a method's state after a failed step is no start for another (RK43 took its poisoned slope
/// on, saying "diverged at t = 0.002 s" of a plant at 0.001 s, then 0.0025 s, ...).
#[test]
fn a_plant_stepped_after_it_diverged_names_the_time_it_did() {
    let text = "[sensing]\nrate = 1000.0\n[solver]\nmethod = \"rk43\"\n";
    let mut plant = Scenario::parse(text).unwrap().plant().unwrap();
    plant.advance([0.0; 2], &[0.0; 5], 0.001).unwrap();
    let first = plant.advance([1e308; 2], &[1e308; 5], 0.002).unwrap_err();
    assert!(
        first.to_string().starts_with("diverged at t = 0.001500 s"),
        "{first}"
    );
    for t_next in [0.003, 0.004] {
        assert_eq!(
            plant.advance([0.0; 2], &[0.0; 5], t_next).unwrap_err(),
            first
        );
        assert_eq!(plant.t(), 0.001);
    }
}
