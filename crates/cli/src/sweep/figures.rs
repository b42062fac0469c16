//! Figures of a sweep: its `results.csv` read for [`mobman_draw::sweep`].

use std::path::Path;

use anyhow::{Context, bail};

use super::table::{self, Manifest};

/// The column of the metric the figures show.
const METRIC: &str = "position_error_rms";

/// Each key's value in each run as written, and the metric of each run (NaN if the run did
/// not finish).
fn read(dir: &Path, keys: &[String]) -> anyhow::Result<(Vec<Vec<String>>, Vec<f64>)> {
    let mut rows = table::results(dir)?;
    let header = rows.next().context("empty results")??;
    let key_columns: Vec<usize> = keys
        .iter()
        .map(|k| table::column(&header, k))
        .collect::<anyhow::Result<_>>()?;
    let (status, metric) = (
        table::column(&header, "status")?,
        table::column(&header, METRIC)?,
    );
    let mut texts: Vec<Vec<String>> = vec![Vec::new(); keys.len()];
    let mut metrics = Vec::new();
    for row in rows {
        let f = row?;
        if f.len() != header.len() {
            bail!(
                "{}: a row of {} columns",
                dir.join("results.csv").display(),
                f.len()
            );
        }
        for (t, &c) in texts.iter_mut().zip(&key_columns) {
            t.push(f[c].to_string());
        }
        metrics.push(if &f[status] == "ok" {
            f[metric].parse().unwrap_or(f64::NAN)
        } else {
            f64::NAN
        });
    }
    Ok((texts, metrics))
}

/// Writes the figures of the sweep in `dir` (see [`mobman_draw::sweep::write_all`]).
pub fn write_all(dir: &Path, m: &Manifest) -> anyhow::Result<()> {
    let (values, metric) = read(dir, &m.keys())?;
    mobman_draw::sweep::write_all(
        dir,
        &mobman_draw::sweep::Results {
            grid_keys: &m.grid_keys,
            random_keys: &m.random_keys,
            values,
            metric,
        },
    )
}
