//! A sweep stopped through its `Cancel` flag hands out no row of a run it cut short.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use mobman_sim::Cancel;
use mobman_sweep::{RunRow, Status, Sweep};

fn sweep(duration: f64, runs: usize) -> Sweep {
    // The base file is read by `parse`: the directory may go with it.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = format!("duration = {duration:?}\n[output]\nsample_period = 100.0\n");
    std::fs::write(d.join(format!("base-{runs}.toml")), base).unwrap();
    let kd: Vec<String> = (0..runs).map(|i| format!("{}.0", 200 + i)).collect();
    let text = format!(
        "base = \"base-{runs}.toml\"\n[grid]\n\"controller.kd\" = [{}]\n",
        kd.join(", ")
    );
    Sweep::parse(d, &text).unwrap()
}

fn run(
    sweep: &Sweep,
    jobs: usize,
    cancel: &Cancel,
    on_row: impl Fn(&RunRow) + Sync,
) -> Vec<RunRow> {
    let all: Vec<usize> = (0..sweep.len()).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .unwrap();
    let built = pool
        .install(|| sweep.check(&all, true, &Default::default()))
        .unwrap();
    let rows = Mutex::new(Vec::new());
    pool.install(|| {
        sweep.run_each_cancellable(&all, built, cancel, |row| {
            on_row(&row);
            rows.lock().unwrap().push(row);
            Ok::<(), ()>(())
        })
    })
    .unwrap();
    rows.into_inner().unwrap()
}

#[test]
fn runs_after_the_flag_is_set_give_no_row_and_the_rows_before_are_whole() {
    let sweep = sweep(0.3, 6);
    let cancel = Cancel::new();
    // One thread: the runs go in order, and the flag is set as the second row arrives.
    let rows = run(&sweep, 1, &cancel, |row| {
        if row.run == 1 {
            cancel.cancel();
        }
    });
    let runs: Vec<usize> = rows.iter().map(|r| r.run).collect();
    assert_eq!(runs, [0, 1]);
    for row in &rows {
        assert_eq!(
            *row,
            RunRow {
                wall_s: row.wall_s,
                ..sweep.run_one(row.run, None)
            }
        );
        assert_eq!(row.status, Status::Ok);
    }
    assert!(run(&sweep, 2, &cancel, |_| {}).is_empty());
}

#[test]
fn a_flag_set_from_another_thread_stops_the_runs_under_way() {
    // Runs of hours of simulated time (minutes each): the flag ends them at once, with no row.
    let sweep = sweep(1e6, 4);
    let cancel = Cancel::new();
    let start = Instant::now();
    let rows = std::thread::scope(|scope| {
        scope.spawn(|| {
            std::thread::sleep(Duration::from_millis(200));
            cancel.cancel();
        });
        run(&sweep, 2, &cancel, |_| {})
    });
    assert!(rows.is_empty(), "{rows:?}");
    // Generous for a loaded machine; without the flag this is many minutes.
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
}
