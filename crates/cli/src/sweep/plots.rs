//! Figures of a sweep: the RMS position error against the swept keys.

use std::io::{BufRead, BufReader};
use std::path::Path;

use anyhow::Context;

use super::table::{self, Manifest};
use crate::plot::{self, Heatmap, LineChart, Scatter, Series};

/// The metric the figures show.
const METRIC: &str = "position_error_rms";
const METRIC_LABEL: &str = "RMS position error [m]";

/// Per run: the swept keys' values (NaN where not a number) and the metric (NaN if the run
/// did not finish).
fn read(dir: &Path, keys: &[String]) -> anyhow::Result<Vec<(Vec<f64>, f64)>> {
    let path = dir.join("results.csv");
    let file =
        std::fs::File::open(&path).with_context(|| format!("cannot open {}", path.display()))?;
    let mut lines = BufReader::new(file).lines();
    let header = table::split(&lines.next().context("empty results")??).context("bad header")?;
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("no column {name}"))
    };
    let key_columns: Vec<usize> = keys
        .iter()
        .map(|k| column(k))
        .collect::<anyhow::Result<_>>()?;
    let (status, metric) = (column("status")?, column(METRIC)?);
    let number = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
    lines
        .map(|line| {
            let f = table::split(&line?).context("bad row")?;
            let values = key_columns.iter().map(|&c| number(&f[c])).collect();
            let m = if f[status] == "ok" {
                number(&f[metric])
            } else {
                f64::NAN
            };
            Ok((values, m))
        })
        .collect()
}

/// Sorted distinct finite values.
fn levels(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Writes the sweep's figures into `dir`: a line for a one-key grid, a heat map for a two-key
/// grid (mean over the random draws of each cell), and a scatter against every key otherwise.
pub fn write_all(dir: &Path, m: &Manifest) -> anyhow::Result<()> {
    let keys = m.keys();
    let runs = read(dir, &keys)?;
    let grid = m.grid_keys.len();
    if grid == 1 && m.random_keys.is_empty() {
        let (x, y): (Vec<f64>, Vec<f64>) = runs.iter().map(|(v, e)| (v[0], *e)).unzip();
        let title = format!("{METRIC_LABEL} against {}", keys[0]);
        plot::line_chart(
            dir,
            "sweep",
            &LineChart {
                title: &title,
                x_label: &keys[0],
                y_label: METRIC_LABEL,
                series: vec![Series {
                    label: "",
                    x: &x,
                    y: &y,
                    dashed: false,
                }],
                equal_aspect: false,
            },
        )?;
    }
    if grid == 2 {
        let (xs, ys) = (
            levels(runs.iter().map(|r| r.0[1])),
            levels(runs.iter().map(|r| r.0[0])),
        );
        let mut sum = vec![vec![(0.0, 0usize, false); xs.len()]; ys.len()];
        for (v, e) in &runs {
            let (Some(ix), Some(iy)) = (
                xs.iter().position(|x| *x == v[1]),
                ys.iter().position(|y| *y == v[0]),
            ) else {
                continue;
            };
            let cell = &mut sum[iy][ix];
            if e.is_finite() {
                cell.0 += e;
                cell.1 += 1
            } else {
                cell.2 = true
            }
        }
        // A cell with any failed run is marked failed.
        let values: Vec<Vec<f64>> = sum
            .iter()
            .map(|row| {
                row.iter()
                    .map(|&(s, n, failed)| {
                        if failed || n == 0 {
                            f64::NAN
                        } else {
                            s / n as f64
                        }
                    })
                    .collect()
            })
            .collect();
        let title = format!("{METRIC_LABEL} over {} × {}", keys[1], keys[0]);
        plot::heatmap(
            dir,
            "sweep_heatmap",
            &Heatmap {
                title: &title,
                x_label: &keys[1],
                y_label: &keys[0],
                xs: &xs,
                ys: &ys,
                values: &values,
                colorbar_label: METRIC_LABEL,
            },
        )?;
    }
    if grid > 2 || !m.random_keys.is_empty() {
        for (i, key) in keys.iter().enumerate() {
            let points: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| r.1.is_finite())
                .map(|r| (r.0[i], r.1))
                .collect();
            let failed: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| !r.1.is_finite())
                .map(|r| (r.0[i], 0.0))
                .collect();
            let title = format!("{METRIC_LABEL} against {key} (failed runs as crosses at 0)");
            let stem = format!("sweep_scatter_{}", key.replace('.', "_"));
            plot::scatter(
                dir,
                &stem,
                &Scatter {
                    title: &title,
                    x_label: key,
                    y_label: METRIC_LABEL,
                    points: &points,
                    failed: &failed,
                },
            )?;
        }
    }
    Ok(())
}
