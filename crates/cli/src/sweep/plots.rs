//! Figures of a sweep: the RMS position error against the swept keys.

use std::path::Path;

use anyhow::{Context, bail};

use super::table::{self, Manifest};
use crate::plot::{self, Heatmap, LineChart, Scatter, Series};

/// The metric the figures show.
const METRIC: &str = "position_error_rms";
const METRIC_LABEL: &str = "RMS position error [m]";

/// One swept key as a plot axis: its label and its value in each run. Numbers spanning more
/// than a decade (all positive) are shown as log10; strings as the index of their first
/// appearance, named in the label.
struct KeyAxis {
    label: String,
    values: Vec<f64>,
    /// `values` are log10 of the swept ones; `key` names them.
    log: Option<String>,
}

fn key_axis(key: &str, texts: &[String]) -> KeyAxis {
    let numbers: Option<Vec<f64>> = texts.iter().map(|t| t.parse::<f64>().ok()).collect();
    match numbers {
        Some(v) => {
            let (lo, hi) = v.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
            if lo > 0.0 && hi / lo >= 10.0 {
                KeyAxis {
                    label: format!("log10({key})"),
                    values: v.iter().map(|x| x.log10()).collect(),
                    log: Some(key.to_string()),
                }
            } else {
                KeyAxis {
                    label: key.to_string(),
                    values: v,
                    log: None,
                }
            }
        }
        None => {
            let mut names: Vec<&String> = Vec::new();
            let values = texts
                .iter()
                .map(|t| {
                    let i = names.iter().position(|n| *n == t).unwrap_or_else(|| {
                        names.push(t);
                        names.len() - 1
                    });
                    i as f64
                })
                .collect();
            let legend: Vec<String> = names
                .iter()
                .enumerate()
                .map(|(i, n)| format!("{i} = {n}"))
                .collect();
            KeyAxis {
                label: format!("{key} ({})", legend.join(", ")),
                values,
                log: None,
            }
        }
    }
}

/// The swept keys as axes, and the metric of each run (NaN if the run did not finish).
fn read(dir: &Path, keys: &[String]) -> anyhow::Result<(Vec<KeyAxis>, Vec<f64>)> {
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
    let axes = keys
        .iter()
        .zip(&texts)
        .map(|(k, t)| key_axis(k, t))
        .collect();
    Ok((axes, metrics))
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
    let (axes, metric) = read(dir, &keys)?;
    let grid = m.grid_keys.len();
    if grid == 1 && m.random_keys.is_empty() {
        // Runs that diverged or failed are marked, not dropped: a dot at 0 each (isolated
        // points of a series are drawn as dots), where the line has its gap.
        let failed_at_zero: Vec<f64> = metric
            .iter()
            .map(|e| if e.is_finite() { f64::NAN } else { 0.0 })
            .collect();
        let any_failed = metric.iter().any(|e| !e.is_finite());
        let title = if any_failed {
            format!("{METRIC_LABEL} against {} (failed runs at 0)", keys[0])
        } else {
            format!("{METRIC_LABEL} against {}", keys[0])
        };
        let mut series = vec![Series {
            label: "",
            x: &axes[0].values,
            y: &metric,
            dashed: false,
        }];
        if any_failed {
            series[0].label = "finished";
            series.push(Series {
                label: "diverged or failed",
                x: &axes[0].values,
                y: &failed_at_zero,
                dashed: false,
            });
        }
        let chart = LineChart {
            title: &title,
            x_label: &axes[0].label,
            y_label: METRIC_LABEL,
            series,
            equal_aspect: false,
            log_y: false,
        };
        plot::line_chart(dir, "sweep", &chart)?;
    }
    if grid == 2 {
        let (x, y) = (&axes[1], &axes[0]);
        let (xs, ys) = (
            levels(x.values.iter().copied()),
            levels(y.values.iter().copied()),
        );
        let mut sum = vec![vec![(0.0, 0usize, false); xs.len()]; ys.len()];
        for ((vx, vy), e) in x.values.iter().zip(&y.values).zip(&metric) {
            let (Some(ix), Some(iy)) = (
                xs.iter().position(|v| v == vx),
                ys.iter().position(|v| v == vy),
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
        // With random keys, each cell averages its draws: say over how many.
        let draws = sum.iter().flatten().map(|c| c.1).max().unwrap_or(0);
        let title = if m.random_keys.is_empty() {
            format!("RMS position error over {} × {}", keys[1], keys[0])
        } else {
            format!(
                "RMS position error over {} × {}, mean over {draws} draws",
                keys[1], keys[0]
            )
        };
        // A log key's axis is labelled in its swept values (powers of ten), not in log10.
        let label = |a: &'_ KeyAxis| a.log.clone().unwrap_or_else(|| a.label.clone());
        let (x_label, y_label) = (label(x), label(y));
        let map = Heatmap {
            title: &title,
            x_label: &x_label,
            y_label: &y_label,
            x_log: x.log.is_some(),
            y_log: y.log.is_some(),
            xs: &xs,
            ys: &ys,
            values: &values,
            colorbar_label: METRIC_LABEL,
        };
        plot::heatmap(dir, "sweep_heatmap", &map)?;
    }
    if grid > 2 || !m.random_keys.is_empty() {
        // Each run's grid point (the tuple of its grid keys' values), for the dots' colours.
        let grid_axes = &axes[..grid];
        let mut grid_points: Vec<Vec<u64>> = Vec::new();
        let mut labels: Vec<String> = Vec::new();
        // The legend names the grid keys that tell the grid points apart, not those of one value.
        let varying: Vec<bool> = grid_axes
            .iter()
            .map(|a| levels(a.values.iter().copied()).len() > 1)
            .collect();
        let group: Vec<usize> = (0..metric.len())
            .map(|r| {
                let point: Vec<u64> = grid_axes.iter().map(|a| a.values[r].to_bits()).collect();
                grid_points
                    .iter()
                    .position(|p| *p == point)
                    .unwrap_or_else(|| {
                        grid_points.push(point);
                        let text: Vec<String> = grid_axes
                            .iter()
                            .zip(&keys)
                            .zip(&varying)
                            .filter(|(_, varies)| **varies)
                            .map(|((a, k), _)| {
                                let v = a.values[r];
                                let v = if a.log.is_some() { 10f64.powf(v) } else { v };
                                format!("{k} = {v}")
                            })
                            .collect();
                        labels.push(text.join(", "));
                        grid_points.len() - 1
                    })
            })
            .collect();
        for (key, axis) in keys.iter().zip(&axes) {
            let pairs = axis.values.iter().copied().zip(metric.iter().copied());
            let finished: Vec<bool> = metric.iter().map(|e| e.is_finite()).collect();
            let group_of: Vec<usize> = group
                .iter()
                .zip(&finished)
                .filter(|(_, ok)| **ok)
                .map(|(g, _)| *g)
                .collect();
            let (points, failed): (Vec<_>, Vec<_>) = pairs.partition(|p| p.1.is_finite());
            let failed: Vec<(f64, f64)> = failed.into_iter().map(|(x, _)| (x, 0.0)).collect();
            // The legend names the grid points' colours; the title says what the crosses are.
            let title = if failed.is_empty() {
                format!("{METRIC_LABEL} against {key}")
            } else {
                format!("{METRIC_LABEL} against {key} (failed runs: crosses at 0)")
            };
            let stem = format!("sweep_scatter_{}", key.replace('.', "_"));
            let scatter = Scatter {
                title: &title,
                x_label: &axis.label,
                y_label: METRIC_LABEL,
                points: &points,
                failed: &failed,
                group_of: &group_of,
                group_labels: &labels,
            };
            plot::scatter(dir, &stem, &scatter)?;
        }
    }
    Ok(())
}
