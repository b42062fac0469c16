//! The figures of one run (the paper's Figs. 5-8 and the signals behind them).

use std::path::Path;

use crate::plot::{self, LineChart, Panel, Panels, Series};

/// The samples of a run as rows of named columns (those of `trajectory.csv`).
pub struct Rows {
    columns: Vec<String>,
    values: Vec<f64>,
}

impl Rows {
    /// No rows yet, room for `capacity` of them.
    pub fn new(columns: Vec<String>, capacity: usize) -> Self {
        let values = Vec::with_capacity(columns.len() * capacity);
        Self { columns, values }
    }

    /// Appends a row, one value per column.
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.values.extend_from_slice(row);
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.values
            .len()
            .checked_div(self.columns.len())
            .unwrap_or(0)
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The position of column `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The rows, in order.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.columns.len().max(1))
    }

    /// The column `name` over all rows; empty if there is no such column.
    pub fn signal(&self, name: &str) -> Vec<f64> {
        let Some(k) = self.columns.iter().position(|c| c == name) else {
            return Vec::new();
        };
        self.values
            .chunks_exact(self.columns.len())
            .map(|row| row[k])
            .collect()
    }

    /// The number of arm joints: the columns `q1, q2, ...`.
    pub fn joints(&self) -> usize {
        (1..)
            .take_while(|i| self.columns.iter().any(|c| *c == format!("q{i}")))
            .count()
    }
}

fn solid<'a>(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Series<'a> {
    Series {
        label,
        x,
        y,
        dashed: false,
    }
}

/// The figures [`write_all`] writes, each as `<stem>.png` and `<stem>.svg`.
pub const STEMS: [&str; 6] = [
    "path",
    "joint_errors",
    "platform_errors",
    "torques",
    "eta3",
    "factitious_force",
];

/// The names of the files [`write_all`] writes.
pub fn file_names() -> impl Iterator<Item = String> {
    STEMS
        .iter()
        .flat_map(|stem| ["png", "svg"].map(|ext| format!("{stem}.{ext}")))
}

/// Writes every figure of a run into `dir` as PNG and SVG.
pub fn write_all(dir: &Path, rows: &Rows) -> anyhow::Result<()> {
    let t = rows.signal("t");
    let (x, y) = (rows.signal("x"), rows.signal("y"));
    let (x_d, y_d) = (rows.signal("x_d"), rows.signal("y_d"));
    let joints = rows.joints();
    plot::line_chart(
        dir,
        "path",
        &LineChart {
            title: "Platform path (paper Figs. 5, 7)",
            x_label: "x [m]",
            y_label: "y [m]",
            series: vec![
                solid("platform", &x, &y),
                Series {
                    label: "desired",
                    x: &x_d,
                    y: &y_d,
                    dashed: true,
                },
            ],
            equal_aspect: true,
        },
    )?;

    let e_q: Vec<Vec<f64>> = (1..=joints)
        .map(|i| rows.signal(&format!("e_q{i}")))
        .collect();
    let labels: Vec<String> = (1..=joints).map(|i| format!("e_q{i} [rad]")).collect();
    plot::panels(
        dir,
        "joint_errors",
        &Panels {
            title: "Joint errors (paper Figs. 6, 8)",
            x_label: "t [s]",
            panels: (0..joints)
                .map(|i| Panel {
                    y_label: &labels[i],
                    series: vec![solid("", &t, &e_q[i])],
                })
                .collect(),
        },
    )?;

    let errors: Vec<Vec<f64>> = ["x_e", "y_e", "theta_e"]
        .iter()
        .map(|name| rows.signal(name))
        .collect();
    plot::panels(
        dir,
        "platform_errors",
        &Panels {
            title: "Platform errors in the platform frame",
            x_label: "t [s]",
            panels: ["x_e [m]", "y_e [m]", "θ_e [rad]"]
                .iter()
                .zip(&errors)
                .map(|(label, e)| Panel {
                    y_label: label,
                    series: vec![solid("", &t, e)],
                })
                .collect(),
        },
    )?;

    let u: Vec<Vec<f64>> = ["u1", "u2", "u3"]
        .iter()
        .map(|name| rows.signal(name))
        .collect();
    let tau: Vec<Vec<f64>> = (1..=joints)
        .map(|i| rows.signal(&format!("tau{i}")))
        .collect();
    let tau_labels: Vec<String> = (1..=joints).map(|i| format!("τ{i}")).collect();
    plot::panels(
        dir,
        "torques",
        &Panels {
            title: "Side torques and joint torques",
            x_label: "t [s]",
            panels: vec![
                Panel {
                    y_label: "side torque [N·m]",
                    series: vec![
                        solid("u1 (left)", &t, &u[0]),
                        solid("u2 (right)", &t, &u[1]),
                    ],
                },
                Panel {
                    y_label: "joint torque [N·m]",
                    series: (0..joints)
                        .map(|i| solid(&tau_labels[i], &t, &tau[i]))
                        .collect(),
                },
            ],
        },
    )?;

    let eta3 = rows.signal("eta3");
    // η3r is the factitious force's state; a controller without it has no reference to show.
    let eta3r = rows.signal("eta3r");
    let mut series = vec![solid("η3", &t, &eta3)];
    if !eta3r.is_empty() {
        series.push(Series {
            label: "η3r",
            x: &t,
            y: &eta3r,
            dashed: true,
        });
    }
    plot::line_chart(
        dir,
        "eta3",
        &LineChart {
            title: "Lateral velocity η3 and its reference η3r",
            x_label: "t [s]",
            y_label: "η3 [m/s]",
            series,
            equal_aspect: false,
        },
    )?;

    plot::line_chart(
        dir,
        "factitious_force",
        &LineChart {
            title: "Factitious input u3 (must stay zero)",
            x_label: "t [s]",
            y_label: "u3",
            series: vec![solid("u3", &t, &u[2])],
            equal_aspect: false,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names the run removes as stale are the names it writes.
    #[test]
    fn the_files_written_are_the_file_names() {
        let dir = tempfile::tempdir().unwrap();
        let columns = mobman_sim::columns(5, &["eta3r"]);
        let mut rows = Rows::new(columns.clone(), 3);
        for t in [0.0, 0.5, 1.0] {
            let row: Vec<f64> = (0..columns.len()).map(|i| t * i as f64).collect();
            rows.push(&row);
        }
        write_all(dir.path(), &rows).unwrap();
        let mut written: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        written.sort();
        let mut expected: Vec<String> = file_names().collect();
        expected.sort();
        assert_eq!(written, expected);
    }
}
