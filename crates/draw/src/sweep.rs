//! Figures of a sweep: the RMS position error against the swept keys (`mobman sweep`,
//! `mobman merge`).

use std::path::Path;

use crate::plot::{self, Heatmap, LineChart, Scatter, Series};

/// The results of a sweep, as its figures show them: the rows of its `results.csv`.
pub struct Results<'a> {
    /// The keys of the grid, in column order.
    pub grid_keys: &'a [String],
    /// The keys drawn at random, in column order after the grid's.
    pub random_keys: &'a [String],
    /// Per key (grid keys first), each run's value as `results.csv` writes it.
    pub values: Vec<Vec<String>>,
    /// Each run's RMS position error; NaN for a run that did not finish.
    pub metric: Vec<f64>,
}

/// The label of the metric the figures show.
const METRIC_LABEL: &str = "RMS position error [m]";

/// One swept key as a plot axis: its label and its value in each run. Numbers spanning more
/// than a decade (all positive) are shown as log10; strings as the index of their first
/// appearance, named in the label.
struct KeyAxis {
    label: String,
    values: Vec<f64>,
    /// Each run's value as `results.csv` writes it (what legends and heat-map cells show).
    texts: Vec<String>,
}

impl KeyAxis {
    /// Whether the key takes more than one value: one of a single value is no axis.
    fn varies(&self) -> bool {
        levels(self.values.iter().copied()).len() > 1
    }

    /// Whether the key's values are names (`controller.dynamic`), not numbers: categories, each
    /// at its index.
    fn categorical(&self) -> bool {
        self.texts.iter().any(|t| t.parse::<f64>().is_err())
    }

    /// The key's distinct values in increasing order, and their texts: a heat map's cells.
    fn cells(&self) -> (Vec<f64>, Vec<String>) {
        let values = levels(self.values.iter().copied());
        let texts = values
            .iter()
            .map(|v| {
                let first = self.values.iter().position(|x| x == v);
                first.map_or_else(String::new, |i| self.texts[i].clone())
            })
            .collect();
        (values, texts)
    }
}

fn key_axis(key: &str, texts: Vec<String>) -> KeyAxis {
    let numbers: Option<Vec<f64>> = texts.iter().map(|t| t.parse::<f64>().ok()).collect();
    let (label, values) = match numbers {
        Some(v) => {
            let (lo, hi) = v.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
            if lo > 0.0 && hi / lo >= 10.0 {
                (
                    format!("log10({key})"),
                    v.iter().map(|x| x.log10()).collect(),
                )
            } else {
                (key.to_string(), v)
            }
        }
        None => {
            let mut names: Vec<&String> = Vec::new();
            let values = (texts.iter())
                .map(|t| first_index(&mut names, t) as f64)
                .collect();
            let legend: Vec<String> = names
                .iter()
                .enumerate()
                .map(|(i, n)| format!("{i} = {n}"))
                .collect();
            (format!("{key} ({})", legend.join(", ")), values)
        }
    };
    KeyAxis {
        label,
        values,
        texts,
    }
}

/// The index of `item` in `seen`, where it is appended if it is new: the order of first
/// appearance.
fn first_index<T: PartialEq>(seen: &mut Vec<T>, item: T) -> usize {
    seen.iter().position(|s| *s == item).unwrap_or_else(|| {
        seen.push(item);
        seen.len() - 1
    })
}

/// Sorted distinct finite values.
fn levels(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Writes the sweep's figures into `dir`: a line for a grid of one key, a heat map for a grid
/// of two (mean over the random draws of each cell), and a scatter against every key otherwise.
/// A grid key of one value fixes it for every run and is no axis.
pub fn write_all(dir: &Path, results: &Results) -> anyhow::Result<()> {
    let keys: Vec<String> = results
        .grid_keys
        .iter()
        .chain(results.random_keys)
        .cloned()
        .collect();
    let axes: Vec<KeyAxis> = keys
        .iter()
        .zip(&results.values)
        .map(|(k, t)| key_axis(k, t.clone()))
        .collect();
    let metric = &results.metric;
    let grid: Vec<usize> = (0..results.grid_keys.len())
        .filter(|&i| axes[i].varies())
        .collect();
    let random = !results.random_keys.is_empty();
    if let [k] = grid[..]
        && !random
    {
        line(dir, &keys[k], &axes[k], metric)?;
    }
    if let [y, x] = grid[..] {
        heatmap(
            dir,
            random,
            (&keys[x], &axes[x]),
            (&keys[y], &axes[y]),
            metric,
        )?;
    }
    if grid.len() > 2 || random {
        let varying: Vec<usize> = grid
            .iter()
            .copied()
            .chain(results.grid_keys.len()..keys.len())
            .collect();
        scatters(dir, &keys, &axes, &grid, &varying, metric)?;
    }
    Ok(())
}

/// The metric against the one swept key.
fn line(dir: &Path, key: &str, axis: &KeyAxis, metric: &[f64]) -> anyhow::Result<()> {
    if axis.categorical() {
        return categories(dir, key, axis, metric);
    }
    // Runs that diverged or failed are marked, not dropped: a dot at 0 each, where the line
    // has its gap. A point of its own (a gap after each) is drawn as a dot, also next to
    // another failed run.
    let (failed_x, failed_at_zero): (Vec<f64>, Vec<f64>) = axis
        .values
        .iter()
        .zip(metric)
        .filter(|(_, e)| !e.is_finite())
        .flat_map(|(&x, _)| [(x, 0.0), (f64::NAN, f64::NAN)])
        .unzip();
    let any_failed = metric.iter().any(|e| !e.is_finite());
    let title = if any_failed {
        format!("{METRIC_LABEL} against {key} (failed runs at 0)")
    } else {
        format!("{METRIC_LABEL} against {key}")
    };
    let mut series = vec![Series::solid("", &axis.values, metric)];
    if any_failed {
        series[0].label = "finished";
        series.push(Series::solid(
            "diverged or failed",
            &failed_x,
            &failed_at_zero,
        ));
    }
    let chart = LineChart {
        title: &title,
        x_label: &axis.label,
        y_label: METRIC_LABEL,
        series,
        ..Default::default()
    };
    plot::line_chart(dir, "sweep", &chart)
}

/// The metric for each value of a string key (`controller.dynamic`): a row of cells labelled
/// with the names, not a continuous axis; a run that diverged or failed is a grey cell.
fn categories(dir: &Path, key: &str, axis: &KeyAxis, metric: &[f64]) -> anyhow::Result<()> {
    let (names, texts) = axis.cells();
    let row: Vec<f64> = names
        .iter()
        .map(|name| {
            let runs = axis.values.iter().zip(metric).filter(|(v, _)| *v == name);
            let (sum, n) = runs.fold((0.0, 0usize), |(s, n), (_, e)| (s + e, n + 1));
            if n == 0 { f64::NAN } else { sum / n as f64 }
        })
        .collect();
    let title = format!("{METRIC_LABEL} for each {key}");
    let map = Heatmap {
        title: &title,
        x_label: key,
        y_label: "",
        xs: &texts,
        ys: &[String::new()],
        values: &[row],
        colorbar_label: METRIC_LABEL,
    };
    plot::heatmap(dir, "sweep", &map)
}

/// The metric over the two swept keys, a cell per pair of values labelled as written.
fn heatmap(
    dir: &Path,
    random: bool,
    (x_key, x): (&str, &KeyAxis),
    (y_key, y): (&str, &KeyAxis),
    metric: &[f64],
) -> anyhow::Result<()> {
    let ((xs, x_texts), (ys, y_texts)) = (x.cells(), y.cells());
    let mut sum = vec![vec![(0.0, 0usize, false); xs.len()]; ys.len()];
    for ((vx, vy), e) in x.values.iter().zip(&y.values).zip(metric) {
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
    let title = if !random {
        format!("RMS position error over {x_key} × {y_key}")
    } else {
        format!("RMS position error over {x_key} × {y_key}, mean over {draws} draws")
    };
    let map = Heatmap {
        title: &title,
        x_label: x_key,
        y_label: y_key,
        xs: &x_texts,
        ys: &y_texts,
        values: &values,
        colorbar_label: METRIC_LABEL,
    };
    plot::heatmap(dir, "sweep_heatmap", &map)
}

/// The metric against each key in `varying`, the dots coloured by their point of the
/// `grid` keys.
fn scatters(
    dir: &Path,
    keys: &[String],
    axes: &[KeyAxis],
    grid: &[usize],
    varying: &[usize],
    metric: &[f64],
) -> anyhow::Result<()> {
    // Each run's grid point (the tuple of its grid keys' values), for the dots' colours; the
    // legend names them by the values as written.
    let mut grid_points: Vec<Vec<u64>> = Vec::new();
    let mut labels: Vec<String> = Vec::new();
    let group: Vec<usize> = (0..metric.len())
        .map(|r| {
            let point: Vec<u64> = grid.iter().map(|&k| axes[k].values[r].to_bits()).collect();
            let group = first_index(&mut grid_points, point);
            // A new grid point: its label.
            if group == labels.len() {
                let text: Vec<String> = grid
                    .iter()
                    .map(|&k| format!("{} = {}", keys[k], axes[k].texts[r]))
                    .collect();
                labels.push(text.join(", "));
            }
            group
        })
        .collect();
    for &k in varying {
        let (key, axis) = (&keys[k], &axes[k]);
        let pairs = axis.values.iter().copied().zip(metric.iter().copied());
        let group_of: Vec<usize> = group
            .iter()
            .zip(metric)
            .filter(|(_, e)| e.is_finite())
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
    Ok(())
}
