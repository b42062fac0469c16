//! Two or more runs overlaid (paths, errors, torques), each named in the legends
//! (`mobman compare`).

use std::path::Path;

use crate::figures::{range_from, settled};
use crate::frames::Rows;
use crate::plot::{self, LineChart, Panel, Panels, Series};

/// What is compared of one run.
struct Signals {
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    x_d: Vec<f64>,
    y_d: Vec<f64>,
    position: Vec<f64>,
    joints: Vec<f64>,
    u1: Vec<f64>,
    u2: Vec<f64>,
    tau: Vec<f64>,
}

impl Signals {
    fn of(rows: &Rows) -> Self {
        let c = rows.columns();
        let e = |k: usize| rows.signal(k);
        // The norm over the joints of the signal `column(i)` of joint i.
        let norm = |column: &dyn Fn(usize) -> usize| -> Vec<f64> {
            rows.iter()
                .map(|row| {
                    (1..=c.joints())
                        .map(|i| row[column(i)] * row[column(i)])
                        .sum::<f64>()
                        .sqrt()
                })
                .collect()
        };
        Self {
            t: e(c.t()),
            x: e(c.x()),
            y: e(c.y()),
            x_d: e(c.x_d()),
            y_d: e(c.y_d()),
            position: rows
                .iter()
                .map(|row| row[c.x_e()].hypot(row[c.y_e()]))
                .collect(),
            joints: norm(&|i| c.e_q(i)),
            u1: e(c.u(1)),
            u2: e(c.u(2)),
            tau: norm(&|i| c.tau(i)),
        }
    }
}

/// A figure's title: what it shows and the runs' names joined by "vs" while that fits the
/// line (80 characters; a title character is ~11 px of the 1000 px figure), else the number of
/// runs, which the legend names.
fn title(what: &str, names: &[String]) -> String {
    let joined = format!("{what}: {}", names.join(" vs "));
    if joined.chars().count() <= 80 {
        joined
    } else {
        format!("{what}: {} runs", names.len())
    }
}

/// Writes the overlays of `runs` (each its scenario's name and its rows, those of
/// `trajectory.csv`) into the directory `out`: `compare_path`, `compare_position_error`,
/// `compare_joint_error` and `compare_torques`, each as PNG and SVG. The legends name the runs
/// by their scenarios, the run `i` of a name that two runs share as `name (tag(i))`.
pub fn write_all(
    out: &Path,
    runs: &[(&str, &Rows)],
    tag: impl Fn(usize) -> String,
) -> anyhow::Result<()> {
    let names: Vec<String> = runs
        .iter()
        .enumerate()
        .map(|(i, (name, _))| {
            if runs.iter().filter(|(n, _)| n == name).count() > 1 {
                format!("{name} ({})", tag(i))
            } else {
                name.to_string()
            }
        })
        .collect();
    let signals: Vec<Signals> = runs.iter().map(|(_, rows)| Signals::of(rows)).collect();

    // The desired paths once each: runs of one trajectory share theirs.
    let mut series: Vec<Series> = (names.iter().zip(&signals))
        .map(|(name, s)| Series::solid(name, &s.x, &s.y))
        .collect();
    let desired_labels: Vec<String> = names.iter().map(|n| format!("desired ({n})")).collect();
    for (k, s) in signals.iter().enumerate() {
        let seen = signals[..k]
            .iter()
            .any(|p| p.x_d == s.x_d && p.y_d == s.y_d);
        if !seen {
            let label = if k == 0 && signals.iter().all(|p| p.x_d == s.x_d && p.y_d == s.y_d) {
                "desired"
            } else {
                &desired_labels[k]
            };
            series.push(Series::dashed(label, &s.x_d, &s.y_d));
        }
    }
    plot::line_chart(
        out,
        "compare_path",
        &LineChart {
            title: &title("platform paths", &names),
            x_label: "x [m]",
            y_label: "y [m]",
            series,
            equal_aspect: true,
            log_y: false,
        },
    )?;

    for (stem, what, unit, pick) in [
        (
            "compare_position_error",
            "position error",
            "position error [m]",
            (|s: &Signals| &s.position) as fn(&Signals) -> &Vec<f64>,
        ),
        (
            "compare_joint_error",
            "|e_q|",
            "|e_q| [rad]",
            |s: &Signals| &s.joints,
        ),
    ] {
        plot::line_chart(
            out,
            stem,
            &LineChart {
                title: &title(what, &names),
                x_label: "t [s]",
                y_label: unit,
                series: names
                    .iter()
                    .zip(&signals)
                    .map(|(n, s)| Series::solid(n, &s.t, pick(s)))
                    .collect(),
                equal_aspect: false,
                log_y: true,
            },
        )?;
    }

    let from = signals.iter().map(|s| settled(&s.t)).max().unwrap_or(0);
    // One legend, beside the top panel: the panels share their runs.
    let panel = |label: &'static str, pick: fn(&Signals) -> &Vec<f64>, legend: bool| {
        let all: Vec<&[f64]> = signals.iter().map(|s| pick(s).as_slice()).collect();
        let (range, _) = range_from(from, &all);
        Panel {
            y_label: label,
            series: names
                .iter()
                .zip(&signals)
                .map(|(n, s)| Series::solid(if legend { n } else { "" }, &s.t, pick(s)))
                .collect(),
            y_range: Some(range),
        }
    };
    plot::panels(
        out,
        "compare_torques",
        &Panels {
            title: &title("torques (scaled after the first 1 %)", &names),
            x_label: "t [s]",
            panels: vec![
                panel("u1 [N·m]", |s| &s.u1, true),
                panel("u2 [N·m]", |s| &s.u2, false),
                panel("|τ| [N·m]", |s| &s.tau, false),
            ],
        },
    )
}

#[cfg(test)]
mod tests {
    use super::title;

    #[test]
    fn a_title_names_the_runs_while_they_fit_on_its_line() {
        let two = ["paper-circle".to_string(), "rival-circle".to_string()];
        assert_eq!(
            title("platform paths", &two),
            "platform paths: paper-circle vs rival-circle"
        );
        let eight: Vec<String> = (0..8).map(|k| format!("terrain-mismatch-{k}")).collect();
        assert_eq!(title("platform paths", &eight), "platform paths: 8 runs");
    }
}
