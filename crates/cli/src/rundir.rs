//! A finished run read back from its output directory: the scenario in `summary.json`, built
//! once, and the samples in `trajectory.csv` (for `mobman animate` and `mobman compare`).

use std::path::Path;

use anyhow::{Context, bail};
use mobman_draw::Rows;
use mobman_report::{RunSummary, Status};
use mobman_scenario::{Built, Scenario};
use mobman_sim::Columns;
use serde_json::error::Category;

/// The scenario and samples of a run that finished.
pub struct RunDir {
    /// The scenario, as `summary.json` records it.
    pub scenario: Scenario,
    /// The scenario built (which checks it): what its drawings need of the robot.
    pub built: Built,
    /// The rows of `trajectory.csv`.
    pub rows: Rows,
}

impl RunDir {
    /// Reads the run in `dir`; errors name the file and what is wrong (a missing directory, a
    /// summary that is not JSON or of a run that diverged, a scenario that does not check, a
    /// cell that is not a number).
    pub fn load(dir: &Path) -> anyhow::Result<Self> {
        if !dir.exists() {
            bail!(
                "{} is not a run directory (no such directory)",
                dir.display()
            );
        }
        if !dir.is_dir() {
            bail!(
                "{} is not a run directory: it is not a directory (give the output directory of `mobman run`)",
                dir.display()
            );
        }
        let summary_path = dir.join("summary.json");
        let text = std::fs::read_to_string(&summary_path).with_context(|| {
            format!(
                "cannot read {} (is {} the output directory of `mobman run`?)",
                summary_path.display(),
                dir.display()
            )
        })?;
        let summary: RunSummary = serde_json::from_str(&text).map_err(|e| {
            let what = match e.classify() {
                Category::Data => "is not the summary.json of `mobman run`",
                Category::Syntax | Category::Eof | Category::Io => "is not valid JSON",
            };
            anyhow::Error::from(e).context(format!("{} {what}", summary_path.display()))
        })?;
        if summary.status == Status::Diverged {
            bail!(
                "{}: the run diverged and left no trajectory",
                summary_path.display()
            );
        }
        let scenario = summary.scenario;
        let built = scenario
            .build()
            .with_context(|| format!("{}: `scenario`", summary_path.display()))?;
        let trajectory = dir.join("trajectory.csv");
        let rows = read_trajectory(&trajectory, built.layout())?;
        complete(&trajectory, &rows, &scenario, &summary_path)?;
        Ok(Self {
            scenario,
            built,
            rows,
        })
    }
}

/// A `trajectory.csv` of a run that finished starts at 0, ends at its scenario's duration and
/// has a row at every multiple of `output.sample_period`: a file cut short (copied in part, a
/// disk that filled up) is named as such, not drawn as the whole run.
fn complete(path: &Path, rows: &Rows, scenario: &Scenario, summary: &Path) -> anyhow::Result<()> {
    let duration = scenario.duration;
    let t = rows.signal(rows.columns().t());
    let (first, last) = (t.first().copied(), t.last().copied());
    let ends = last.is_some_and(|last| (last - duration).abs() <= 1e-9 * duration.max(1.0));
    // As the simulation's sample times: k · period up to the duration (and the duration).
    let samples = (duration / scenario.output.sample_period * (1.0 + 1e-12)).floor() + 1.0;
    if first == Some(0.0) && ends && rows.len() as f64 >= samples {
        return Ok(());
    }
    bail!(
        "{} is cut short: its {} end at t = {} s, but the run of {} lasted {duration} s",
        path.display(),
        crate::count(rows.len(), "row"),
        last.map_or("(none)".into(), |t| t.to_string()),
        summary.display(),
    )
}

/// Reads `trajectory.csv` into rows laid out as `layout`, the layout of its scenario's run,
/// followed by any columns a plant stepped elsewhere added.
fn read_trajectory(path: &Path, layout: Columns) -> anyhow::Result<Rows> {
    let mut reader = csv::ReaderBuilder::new()
        .from_path(path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let own = layout.names();
    let header = reader
        .headers()
        .with_context(|| format!("cannot read {}", path.display()))?;
    let differs = (0..own.len()).find(|&k| Some(own[k].as_str()) != header.get(k));
    if let Some(k) = differs {
        bail!(
            "{}: has no column `{}` where the run of its summary.json writes it (column {} is `{}`)",
            path.display(),
            own[k],
            k + 1,
            header.get(k).unwrap_or("(none)")
        );
    }
    // Columns after the run's own are a plant's stepped elsewhere (slips, normal loads).
    let layout = layout.with_extra(header.iter().skip(own.len()).map(str::to_owned));
    let columns = layout.names();
    let mut rows = Rows::new(layout, 0);
    let mut row = Vec::with_capacity(columns.len());
    for (line, record) in reader.records().enumerate() {
        let record = record.with_context(|| format!("cannot read {}", path.display()))?;
        row.clear();
        for (k, (value, name)) in record.iter().zip(&columns).enumerate() {
            // The run's own signals are finite (a run stops at its last finite state); the
            // columns of a plant stepped elsewhere may mark a missing value with NaN.
            let v = value
                .trim()
                .parse()
                .ok()
                .filter(|v: &f64| k >= own.len() || v.is_finite());
            let v = v.ok_or_else(|| {
                anyhow::anyhow!(
                    "{}: row {}, column `{name}`: `{value}` is not a finite number",
                    path.display(),
                    line + 1
                )
            })?;
            row.push(v);
        }
        rows.push(&row);
    }
    Ok(rows)
}
