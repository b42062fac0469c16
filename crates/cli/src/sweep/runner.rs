//! `mobman sweep`: every run of a sweep file, in parallel, persisted as it goes, resumable and
//! shardable.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use mobman_report::metric_names;
use mobman_sweep::{RunRow, Sweep};

use super::table::{self, Manifest, Row};
use crate::count;
use crate::progress::{PERIOD, Progress};
use mobman_draw::atomic::{create_output_dir, write_atomic};

/// `K/N`: run only the runs `i` with `i % N == K − 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shard {
    /// This shard, from 1.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let parsed = s
            .split_once('/')
            .and_then(|(k, n)| Some((k.parse().ok()?, n.parse().ok()?)));
        match parsed {
            Some((k, n)) if 1 <= k && k <= n => Ok(Shard { k, n }),
            _ => Err(format!(
                "`{s}` is not a shard: it must be K/N with 1 ≤ K ≤ N, e.g. 2/8"
            )),
        }
    }
}

/// Options of `mobman sweep`.
#[derive(clap::Args)]
pub struct Options {
    /// Sweep file (TOML): `base`, `[grid]`, `[random]`.
    sweep: PathBuf,
    /// Output directory [default: out/SWEEP_STEM, the sweep file's name without extension].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only shard K of N: the runs i with i % N == K - 1.
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// Continue an interrupted sweep in the output directory.
    #[arg(long)]
    resume: bool,
    /// When stderr is not a terminal (a cluster's log), a line saying how far the checks
    /// and the runs are every SECONDS; 0: never.
    #[arg(long, value_name = "SECONDS", default_value_t = 20.0)]
    heartbeat: f64,
    /// Do not write PNG/SVG plots.
    #[arg(long)]
    no_plots: bool,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
}

/// The longest a finished run's row stays in the page cache only: rows written within it
/// share one fsync.
const SYNC: Duration = Duration::from_secs(1);

/// Simulations the check before the first run keeps for the runs (about 1.2 kB each): up to
/// this many runs to do, each is built once; a larger shard builds each again when it runs
/// rather than hold them all.
const KEEP: usize = 100_000;

/// Appends each row of `rows` to the partial results `file` as it arrives, counting it in
/// `manifest`. A write puts the row beyond the reach of a kill; for a crash of the machine
/// the file is fsynced at most [`SYNC`] after a row was written.
fn append_rows(
    rows: Receiver<RunRow>,
    joints: usize,
    file: &mut File,
    manifest: &mut Manifest,
) -> anyhow::Result<()> {
    let mut unsynced: Option<Instant> = None;
    loop {
        let received = match unsynced {
            None => rows.recv().map_err(|_| RecvTimeoutError::Disconnected),
            Some(since) => rows.recv_timeout(SYNC.saturating_sub(since.elapsed())),
        };
        match received {
            Ok(row) => {
                let mut text = csv::Writer::from_writer(Vec::new());
                text.write_record(row.fields(joints))?;
                file.write_all(&text.into_inner()?)?;
                manifest.count(row.status.as_str());
                if unsynced.get_or_insert_with(Instant::now).elapsed() < SYNC {
                    continue;
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
        }
        file.sync_data()?;
        unsynced = None;
    }
    Ok(file.sync_data()?)
}

/// Progress (`label` and how many of `total` are done, rate and remaining time) while `work`
/// runs: a line redrawn on a terminal, or else (a cluster's log) one line every `heartbeat`
/// (`None` with `--quiet`).
fn with_progress<T>(
    mut progress: Progress,
    heartbeat: Option<Duration>,
    label: &str,
    total: usize,
    done: &AtomicUsize,
    work: impl FnOnce() -> T,
) -> T {
    let heartbeat = heartbeat.filter(|_| !progress.enabled());
    if !progress.enabled() && heartbeat.is_none() {
        return work();
    }
    let finished = AtomicBool::new(false);
    let start = Instant::now();
    std::thread::scope(|scope| {
        scope.spawn(|| {
            let mut beat = Instant::now();
            let line = || {
                let n = done.load(Ordering::Relaxed);
                let rate = n as f64 / start.elapsed().as_secs_f64().max(1e-9);
                let eta = (total - n.min(total)) as f64 / rate.max(1e-9);
                format!("{label} {n}/{total}  {rate:.1}/s  ETA {eta:.0} s")
            };
            while !finished.load(Ordering::Relaxed) {
                std::thread::sleep(PERIOD);
                match heartbeat {
                    Some(every) if beat.elapsed() >= every => {
                        beat = Instant::now();
                        eprintln!("{}", line());
                    }
                    Some(_) => {}
                    None => progress.show(line),
                }
            }
            progress.finish();
        });
        let result = work();
        finished.store(true, Ordering::Relaxed);
        result
    })
}

/// Runs `mobman sweep`; returns whether every run succeeded.
pub fn run(opts: &Options) -> anyhow::Result<bool> {
    if opts.jobs == Some(0) {
        bail!("--jobs must be at least 1");
    }
    let heartbeat = opts.heartbeat;
    if !(heartbeat.is_finite() && heartbeat >= 0.0) {
        bail!("--heartbeat {heartbeat} is not allowed: it must be seconds ≥ 0");
    }
    // A line every `heartbeat` when stderr is not a terminal; none with --quiet.
    let heartbeat = (heartbeat > 0.0 && !opts.quiet).then(|| Duration::from_secs_f64(heartbeat));
    let path = opts.sweep.as_path();
    let sweep = Sweep::load(path)?;
    let mine: Vec<usize> = (opts.shard.k - 1..sweep.len())
        .step_by(opts.shard.n)
        .collect();
    let pool =
        mobman_sweep::pool(opts.jobs, mine.len()).context("cannot start the worker threads")?;
    let stem = path
        .file_stem()
        .map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
    let dir = opts
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(stem));
    let (results, partial) = (dir.join("results.csv"), dir.join("results.partial.csv"));
    let header = mobman_sweep::header(&sweep.keys(), &metric_names(sweep.joints()));
    let mut manifest = new_manifest(&sweep, path, opts.shard);
    let (done, valid_bytes) = if opts.resume {
        match resumed(&dir, &partial, &header, &mine, &manifest)? {
            Resumed::Complete(old) => {
                report(&old, opts.quiet);
                return Ok(old.ok == old.runs_in_shard());
            }
            Resumed::Partial { rows, end } => (rows, end),
        }
    } else if results.exists() || partial.exists() {
        bail!(
            "{} already holds sweep results: pass --resume to continue them, or choose another --out",
            dir.display()
        );
    } else {
        (Vec::new(), 0)
    };
    Manifest::refuse_foreign(&dir, &manifest.fingerprint)?;
    let mut finished: Vec<usize> = done.iter().map(|r| r.run).collect();
    finished.sort_unstable();
    let remaining: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|i| finished.binary_search(i).is_err())
        .collect();
    // The runs of this shard still to do are built and checked before the first one starts
    // (each shard checks its own; the keys and ranges were checked for the whole sweep), and
    // keep their simulation (up to KEEP of them), so that each is built once.
    let keep = remaining.len() <= KEEP;
    if opts.shard.n > 1 && !opts.quiet {
        say!(
            "checking the {} of shard {}/{} to do (each shard checks its own)",
            count(remaining.len(), "run"),
            opts.shard.k,
            opts.shard.n
        );
    }
    let checked = AtomicUsize::new(0);
    let built = with_progress(
        Progress::new(opts.quiet),
        heartbeat,
        "checked",
        remaining.len(),
        &checked,
        || pool.install(|| sweep.check(&remaining, keep, &checked)),
    )
    .with_context(|| format!("in sweep file {}", path.display()))?;

    create_output_dir(&dir)?;
    for row in &done {
        manifest.count(&row.status);
    }
    manifest.write(&dir)?;
    let mut file = open_partial(&partial, valid_bytes, &header)?;
    let counter = AtomicUsize::new(done.len());
    let start = Instant::now();
    with_progress(
        Progress::new(opts.quiet),
        heartbeat,
        "runs",
        mine.len(),
        &counter,
        || -> anyhow::Result<()> {
            let (send, rows) = std::sync::mpsc::channel();
            std::thread::scope(|scope| {
                let writer =
                    scope.spawn(|| append_rows(rows, sweep.joints(), &mut file, &mut manifest));
                // One run stops the others only when the writer has failed.
                pool.install(|| {
                    sweep.run_each(&remaining, built, |row| {
                        counter.fetch_add(1, Ordering::Relaxed);
                        send.send(row)
                    })
                })
                .ok();
                drop(send);
                writer
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            })
            .with_context(|| format!("cannot write {}", partial.display()))
        },
    )?;
    drop(file);
    finish(&dir, &header, &mine, &mut manifest)?;
    if !opts.no_plots {
        super::figures::write_all(&dir, &manifest)?;
    }
    if !opts.quiet {
        let n = remaining.len();
        say!(
            "{} in {:.1} s ({:.1} runs/s), results in {}",
            count(n, "run"),
            start.elapsed().as_secs_f64(),
            n as f64 / start.elapsed().as_secs_f64().max(1e-9),
            results.display()
        );
    }
    report(&manifest, opts.quiet);
    Ok(manifest.ok == manifest.runs_in_shard())
}

/// The manifest of shard `shard` of `sweep` (read from `path`) before any run.
fn new_manifest(sweep: &Sweep, path: &Path, shard: Shard) -> Manifest {
    let keys = sweep.keys();
    let (grid_keys, random_keys) = keys.split_at(sweep.grid_dims());
    Manifest {
        fingerprint: sweep.fingerprint.clone(),
        sweep: path.display().to_string(),
        runs: sweep.len(),
        shard: [shard.k, shard.n],
        grid_keys: grid_keys.to_vec(),
        random_keys: random_keys.to_vec(),
        // Not complete, and no run counted yet.
        ..Manifest::default()
    }
}

/// What `--resume` finds in the output directory.
enum Resumed {
    /// The shard was complete: its manifest.
    Complete(Manifest),
    /// The finished rows of the partial results (none without that file) and the length of
    /// their valid part.
    Partial { rows: Vec<Row>, end: usize },
}

/// The state of the sweep `manifest` (the runs `mine`) that `--resume` continues in `dir`; an
/// error if `dir` holds another sweep or shard.
fn resumed(
    dir: &Path,
    partial: &Path,
    header: &[String],
    mine: &[usize],
    manifest: &Manifest,
) -> anyhow::Result<Resumed> {
    let old = Manifest::read(dir)?;
    if old.fingerprint != manifest.fingerprint || old.shard != manifest.shard {
        bail!(
            "{} holds a different sweep or shard; resume it with the same sweep file and --shard",
            dir.display()
        );
    }
    if old.complete {
        // Left by a crash after the manifest was written, its rows are in results.csv.
        let _ = std::fs::remove_file(partial);
        return Ok(Resumed::Complete(old));
    }
    let bytes = match std::fs::read(partial) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Ok(Resumed::Partial {
                rows: Vec::new(),
                end: 0,
            });
        }
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", partial.display())),
    };
    let found = table::finished_rows(&bytes, header, mine)?;
    // Said also with --quiet: finished results are being dropped.
    if !found.dropped.is_empty() {
        let lines: Vec<String> = found.dropped.iter().map(u64::to_string).collect();
        eprintln!(
            "warning: {}: {} not valid (line {}), dropped; {} done again, the other finished \
             rows kept",
            partial.display(),
            count(found.dropped.len(), "row"),
            lines.join(", "),
            if found.dropped.len() == 1 {
                "its run is"
            } else {
                "their runs are"
            },
        );
    }
    Ok(Resumed::Partial {
        rows: found.rows,
        end: found.end,
    })
}

/// The partial results file, opened to append after its first `valid_bytes` (a row a crash cut
/// short is dropped), the header written when it is new.
fn open_partial(partial: &Path, valid_bytes: usize, header: &[String]) -> anyhow::Result<File> {
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(partial)
        .with_context(|| format!("cannot open {}", partial.display()))?;
    file.set_len(valid_bytes as u64)?;
    if valid_bytes == 0 {
        let mut w = csv::Writer::from_writer(&mut file);
        w.write_record(header)?;
        w.flush()?;
    }
    Ok(file)
}

/// The rows of the partial results, in the order the runs finished, go to results.csv in run
/// order; the manifest says the shard is complete, and the partial file goes.
fn finish(
    dir: &Path,
    header: &[String],
    mine: &[usize],
    manifest: &mut Manifest,
) -> anyhow::Result<()> {
    let (results, partial) = (dir.join("results.csv"), dir.join("results.partial.csv"));
    let bytes =
        std::fs::read(&partial).with_context(|| format!("cannot read {}", partial.display()))?;
    let rows = table::finished_rows(&bytes, header, mine)?;
    if rows.rows.len() != mine.len() {
        bail!(
            "{} holds {} of the {} runs of the shard",
            partial.display(),
            rows.rows.len(),
            mine.len()
        );
    }
    write_atomic(&results, |out| table::write_ordered(&bytes, &rows, out))?;
    manifest.complete = true;
    manifest.write(dir)?;
    std::fs::remove_file(&partial).with_context(|| format!("cannot remove {}", partial.display()))
}

/// The final line: how many runs of the shard succeeded and failed.
fn report(m: &Manifest, quiet: bool) {
    let line = format!(
        "{}: {} ok, {} diverged, {} failed",
        count(m.runs_in_shard(), "run"),
        m.ok,
        m.diverged,
        m.failed
    );
    if m.ok == m.runs_in_shard() {
        if !quiet {
            say!("{line}");
        }
    } else {
        eprintln!("{line}");
    }
}

impl Manifest {
    /// Runs that belong to this shard.
    pub fn runs_in_shard(&self) -> usize {
        let [k, n] = self.shard;
        (self.runs + n - k) / n
    }
}
