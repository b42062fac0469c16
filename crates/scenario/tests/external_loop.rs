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
        let columns = sim.columns();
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
