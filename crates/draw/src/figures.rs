//! The figures of one run (the paper's Figs. 5-8 and the signals behind them).

use std::ops::Range;
use std::path::Path;

use rex_model::PatchedTerrain;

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

    /// The names of the columns.
    pub fn columns(&self) -> &[String] {
        &self.columns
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

fn dashed<'a>(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Series<'a> {
    Series {
        dashed: true,
        ..solid(label, x, y)
    }
}

/// The figures [`write_all`] writes, each as `<stem>.png` and `<stem>.svg`.
const STEMS: [&str; 8] = [
    "path",
    "joint_angles",
    "joint_errors",
    "errors_log",
    "platform_errors",
    "torques",
    "eta3",
    "factitious_force",
];

/// The figure [`write_all`] adds for a controller that estimates the terrain (the columns
/// `mu_hat`, `f_hat` of `dynamic = "adaptive-factitious-force"`).
const ESTIMATES: &str = "terrain_estimates";

/// The names of the files [`write_all`] may write.
pub fn file_names() -> impl Iterator<Item = String> {
    STEMS
        .iter()
        .chain([&ESTIMATES])
        .flat_map(|stem| ["png", "svg"].map(|ext| format!("{stem}.{ext}")))
}

/// The start of the run's samples that set the torque plots' y range: the first 1 % of the
/// run (at least its first sample) is left out, where the controller answers the initial error
/// with a spike that would flatten everything after it.
pub(crate) fn settled(t: &[f64]) -> usize {
    let (Some(first), Some(last)) = (t.first(), t.last()) else {
        return 0;
    };
    let from = first + 0.01 * (last - first);
    t.iter().position(|&v| v > from).unwrap_or(t.len()).max(1)
}

/// The y range of `signals` set by their samples from index `from` on, and whether an earlier
/// sample lies beyond it.
pub(crate) fn range_from(from: usize, signals: &[&[f64]]) -> (Range<f64>, bool) {
    let later = signals.iter().flat_map(|s| s.iter().skip(from)).copied();
    let (lo, hi) = later
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (-1.0..1.0, false);
    }
    let pad = 0.05
        * (hi - lo)
            .max(1e-12 * lo.abs().max(hi.abs()))
            .max(f64::MIN_POSITIVE);
    let range = lo - pad..hi + pad;
    let off = signals
        .iter()
        .flat_map(|s| s.iter().take(from))
        .any(|v| v.is_finite() && !range.contains(v));
    (range, off)
}

/// Writes every figure of the run of scenario `name` into `dir` as PNG and SVG. `terrain` is
/// the plant's: the estimates figure shows its coefficients under the platform.
pub fn write_all(
    dir: &Path,
    name: &str,
    rows: &Rows,
    terrain: &PatchedTerrain,
) -> anyhow::Result<()> {
    let title = |what: &str| format!("{name}: {what}");
    let t = rows.signal("t");
    let (x, y) = (rows.signal("x"), rows.signal("y"));
    let (x_d, y_d) = (rows.signal("x_d"), rows.signal("y_d"));
    let joints = rows.joints();
    plot::line_chart(
        dir,
        "path",
        &LineChart {
            title: &title("platform path (paper Figs. 5, 7)"),
            x_label: "x [m]",
            y_label: "y [m]",
            series: vec![solid("platform", &x, &y), dashed("desired", &x_d, &y_d)],
            equal_aspect: true,
            log_y: false,
        },
    )?;

    let q: Vec<Vec<f64>> = (1..=joints)
        .map(|i| rows.signal(&format!("q{i}")))
        .collect();
    let e_q: Vec<Vec<f64>> = (1..=joints)
        .map(|i| rows.signal(&format!("e_q{i}")))
        .collect();
    // e_q = q − q_rd (docs/model.md, Controllers: Slotine-Li), so the reference is q − e_q.
    let q_ref: Vec<Vec<f64>> = q
        .iter()
        .zip(&e_q)
        .map(|(q, e)| q.iter().zip(e).map(|(q, e)| q - e).collect())
        .collect();
    let angle_labels: Vec<String> = (1..=joints).map(|i| format!("q{i} [rad]")).collect();
    plot::panels(
        dir,
        "joint_angles",
        &Panels {
            title: &title("joint angles and their references"),
            x_label: "t [s]",
            panels: (0..joints)
                .map(|i| Panel {
                    y_label: &angle_labels[i],
                    // One legend, beside the top panel: the panels share their series.
                    series: if i == 0 {
                        vec![solid("q", &t, &q[i]), dashed("reference", &t, &q_ref[i])]
                    } else {
                        vec![solid("", &t, &q[i]), dashed("", &t, &q_ref[i])]
                    },
                    y_range: None,
                })
                .collect(),
        },
    )?;

    let labels: Vec<String> = (1..=joints).map(|i| format!("e_q{i} [rad]")).collect();
    plot::panels(
        dir,
        "joint_errors",
        &Panels {
            title: &title("joint errors (paper Figs. 6, 8)"),
            x_label: "t [s]",
            panels: (0..joints)
                .map(|i| Panel {
                    y_label: &labels[i],
                    series: vec![solid("", &t, &e_q[i])],
                    y_range: None,
                })
                .collect(),
        },
    )?;

    let errors: Vec<Vec<f64>> = ["x_e", "y_e", "theta_e"]
        .iter()
        .map(|name| rows.signal(name))
        .collect();
    let joint_norm: Vec<f64> = (0..t.len())
        .map(|k| e_q.iter().map(|e| e[k] * e[k]).sum::<f64>().sqrt())
        .collect();
    let position: Vec<f64> = errors[0]
        .iter()
        .zip(&errors[1])
        .map(|(a, b)| a.hypot(*b))
        .collect();
    plot::line_chart(
        dir,
        "errors_log",
        &LineChart {
            title: &title("|e_q| and position error (a line where they decay like exp(−λt))"),
            x_label: "t [s]",
            y_label: "|e_q| [rad], position error [m]",
            series: vec![
                solid("|e_q| [rad]", &t, &joint_norm),
                solid("position error [m]", &t, &position),
            ],
            equal_aspect: false,
            log_y: true,
        },
    )?;

    plot::panels(
        dir,
        "platform_errors",
        &Panels {
            title: &title("platform errors in the platform frame"),
            x_label: "t [s]",
            panels: ["x_e [m]", "y_e [m]", "θ_e [rad]"]
                .iter()
                .zip(&errors)
                .map(|(label, e)| Panel {
                    y_label: label,
                    series: vec![solid("", &t, e)],
                    y_range: None,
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
    let from = settled(&t);
    let (side_range, side_off) = range_from(from, &[&u[0], &u[1]]);
    let tau_refs: Vec<&[f64]> = tau.iter().map(Vec::as_slice).collect();
    let (tau_range, tau_off) = range_from(from, &tau_refs);
    let start = t.get(from).copied().unwrap_or(0.0);
    let torques_title = if side_off || tau_off {
        title(&format!(
            "side and joint torques (t < {start:.2} s off scale)"
        ))
    } else {
        title("side and joint torques")
    };
    plot::panels(
        dir,
        "torques",
        &Panels {
            title: &torques_title,
            x_label: "t [s]",
            panels: vec![
                Panel {
                    y_label: "side torque [N·m]",
                    series: vec![
                        solid("u1 (left)", &t, &u[0]),
                        solid("u2 (right)", &t, &u[1]),
                    ],
                    y_range: Some(side_range),
                },
                Panel {
                    y_label: "joint torque [N·m]",
                    series: (0..joints)
                        .map(|i| solid(&tau_labels[i], &t, &tau[i]))
                        .collect(),
                    y_range: Some(tau_range),
                },
            ],
        },
    )?;

    let eta3 = rows.signal("eta3");
    // η3r is the factitious force's state; a controller without it has no reference to show.
    let eta3r = rows.signal("eta3r");
    let mut series = vec![solid("η3", &t, &eta3)];
    let what = if eta3r.is_empty() {
        "lateral velocity η3"
    } else {
        series.push(dashed("η3r", &t, &eta3r));
        "lateral velocity η3 and its reference η3r"
    };
    plot::line_chart(
        dir,
        "eta3",
        &LineChart {
            title: &title(what),
            x_label: "t [s]",
            y_label: "η3 [m/s]",
            series,
            equal_aspect: false,
            log_y: false,
        },
    )?;

    let (mu_hat, f_hat) = (rows.signal("mu_hat"), rows.signal("f_hat"));
    if !mu_hat.is_empty() && !f_hat.is_empty() {
        // What the estimates converge to where the excitation allows: the coefficients of the
        // ground under the platform at each sample (patches included).
        let (mu, f): (Vec<f64>, Vec<f64>) = x
            .iter()
            .zip(&y)
            .map(|(&x, &y)| terrain.coefficients([x, y]).into())
            .unzip();
        plot::panels(
            dir,
            ESTIMATES,
            &Panels {
                title: &title("terrain estimates and the plant's terrain under the platform"),
                x_label: "t [s]",
                panels: vec![
                    Panel {
                        y_label: "longitudinal friction μ",
                        series: vec![solid("estimate", &t, &mu_hat), dashed("plant", &t, &mu)],
                        y_range: None,
                    },
                    Panel {
                        y_label: "lateral friction f",
                        series: vec![solid("estimate", &t, &f_hat), dashed("plant", &t, &f)],
                        y_range: None,
                    },
                ],
            },
        )?;
    }

    // u3 is a force along B3 = (sin θ, −cos θ, 0, …), a unit vector in the plane.
    plot::line_chart(
        dir,
        "factitious_force",
        &LineChart {
            title: &title("factitious input u3 (must stay zero)"),
            x_label: "t [s]",
            y_label: "u3 [N]",
            series: vec![solid("u3", &t, &u[2])],
            equal_aspect: false,
            log_y: false,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names the run removes as stale are the names it writes: all of them for the
    /// adaptive controller's state, all but the estimates for the factitious force's.
    #[test]
    fn the_files_written_are_the_file_names() {
        let terrain = PatchedTerrain::new(Default::default(), Vec::new()).unwrap();
        for state in [&["eta3r"][..], &["eta3r", "mu_hat", "f_hat"]] {
            let dir = tempfile::tempdir().unwrap();
            let columns = mobman_sim::columns(5, state);
            let mut rows = Rows::new(columns.clone(), 3);
            for t in [0.0, 0.5, 1.0] {
                let row: Vec<f64> = (0..columns.len()).map(|i| t * i as f64).collect();
                rows.push(&row);
            }
            write_all(dir.path(), "test", &rows, &terrain).unwrap();
            let mut written: Vec<String> = std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            written.sort();
            let adaptive = state.contains(&"mu_hat");
            let mut expected: Vec<String> = file_names()
                .filter(|f| adaptive || !f.starts_with(ESTIMATES))
                .collect();
            expected.sort();
            assert_eq!(written, expected, "state {state:?}");
        }
    }

    /// The first 1 % of the run does not set the range, and is said to be off scale only if
    /// it lies beyond the rest.
    #[test]
    fn a_spike_at_the_start_is_off_scale() {
        let t: Vec<f64> = (0..=200).map(|i| f64::from(i) * 0.5).collect();
        assert_eq!(settled(&t), 3, "t = 1.5 s is the first sample after 1 s");
        assert_eq!(settled(&[0.0]), 1);
        assert_eq!(settled(&[]), 0);
        let spike = [400.0, 1.0, -1.0, 0.5];
        let (range, off) = range_from(1, &[&spike, &[0.0, 2.0, 0.0, 0.0]]);
        assert!(off);
        assert!((range.start + 1.15).abs() < 1e-12 && (range.end - 2.15).abs() < 1e-12);
        let (_, off) = range_from(1, &[&[0.5, 1.0, -1.0]]);
        assert!(!off);
        let (range, off) = range_from(1, &[&[3.0, 3.0]]);
        assert!(!off && range.contains(&3.0));
    }
}
