//! The figures of one run (the paper's Figs. 5-8 and the signals behind them).

use std::ops::Range;
use std::path::Path;

use rex_model::PatchedTerrain;

use crate::frames::Rows;
use crate::plot::{self, LineChart, Panel, Panels, Series};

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
    let pad = 0.05 * (hi - lo).max(1e-12 * lo.abs().max(hi.abs()));
    // A span of zero (or subnormal) is widened to ±1, as the other axes are at zero: plotters'
    // tick search never ends on a subnormal span.
    let pad = if pad.is_normal() { pad } else { 1.0 };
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
    let run = Run::of(name, rows);
    run.path(dir)?;
    run.joint_angles(dir)?;
    run.joint_errors(dir)?;
    run.errors(dir)?;
    run.torques(dir)?;
    run.eta3(dir)?;
    run.estimates(dir, terrain)?;
    run.factitious_force(dir)
}

/// The signals that several figures of one run show.
struct Run<'a> {
    name: &'a str,
    rows: &'a Rows,
    t: Vec<f64>,
    /// The joint errors, one signal per joint.
    e_q: Vec<Vec<f64>>,
    /// The platform errors x_e, y_e, θ_e.
    platform: [Vec<f64>; 3],
    /// The inputs u1, u2, u3.
    u: [Vec<f64>; 3],
}

impl<'a> Run<'a> {
    fn of(name: &'a str, rows: &'a Rows) -> Self {
        let c = rows.columns();
        Self {
            name,
            rows,
            t: rows.signal(c.t()),
            e_q: (1..=c.joints()).map(|i| rows.signal(c.e_q(i))).collect(),
            platform: [c.x_e(), c.y_e(), c.theta_e()].map(|k| rows.signal(k)),
            u: [1, 2, 3].map(|i| rows.signal(c.u(i))),
        }
    }

    fn title(&self, what: &str) -> String {
        format!("{}: {what}", self.name)
    }

    /// The joint signals `column(i)` for every joint i.
    fn per_joint(&self, column: impl Fn(usize) -> usize) -> Vec<Vec<f64>> {
        (1..=self.e_q.len())
            .map(|i| self.rows.signal(column(i)))
            .collect()
    }

    fn path(&self, dir: &Path) -> anyhow::Result<()> {
        let (c, rows) = (self.rows.columns(), self.rows);
        let (x, y) = (rows.signal(c.x()), rows.signal(c.y()));
        let (x_d, y_d) = (rows.signal(c.x_d()), rows.signal(c.y_d()));
        plot::line_chart(
            dir,
            "path",
            &LineChart {
                title: &self.title("platform path (paper Figs. 5, 7)"),
                x_label: "x [m]",
                y_label: "y [m]",
                series: vec![
                    Series::solid("platform", &x, &y),
                    Series::dashed("desired", &x_d, &y_d),
                ],
                equal_aspect: true,
                log_y: false,
            },
        )
    }

    fn joint_angles(&self, dir: &Path) -> anyhow::Result<()> {
        let (t, c) = (&self.t, self.rows.columns());
        let q = self.per_joint(|i| c.q(i));
        // e_q = q − q_rd (docs/model.md, Controllers: Slotine-Li), so the reference is q − e_q.
        let q_ref: Vec<Vec<f64>> = q
            .iter()
            .zip(&self.e_q)
            .map(|(q, e)| q.iter().zip(e).map(|(q, e)| q - e).collect())
            .collect();
        let labels: Vec<String> = (1..=q.len()).map(|i| format!("q{i} [rad]")).collect();
        plot::panels(
            dir,
            "joint_angles",
            &Panels {
                title: &self.title("joint angles and their references"),
                x_label: "t [s]",
                panels: (0..q.len())
                    .map(|i| {
                        // One legend, beside the top panel: the panels share their series.
                        let (q_label, ref_label) =
                            if i == 0 { ("q", "reference") } else { ("", "") };
                        let series = vec![
                            Series::solid(q_label, t, &q[i]),
                            Series::dashed(ref_label, t, &q_ref[i]),
                        ];
                        Panel::new(&labels[i], series)
                    })
                    .collect(),
            },
        )
    }

    fn joint_errors(&self, dir: &Path) -> anyhow::Result<()> {
        let labels: Vec<String> = (1..=self.e_q.len())
            .map(|i| format!("e_q{i} [rad]"))
            .collect();
        plot::panels(
            dir,
            "joint_errors",
            &Panels {
                title: &self.title("joint errors (paper Figs. 6, 8)"),
                x_label: "t [s]",
                panels: labels
                    .iter()
                    .zip(&self.e_q)
                    .map(|(label, e)| Panel::new(label, vec![Series::solid("", &self.t, e)]))
                    .collect(),
            },
        )
    }

    /// `errors_log` and `platform_errors`.
    fn errors(&self, dir: &Path) -> anyhow::Result<()> {
        let t = &self.t;
        let joint_norm: Vec<f64> = (0..t.len())
            .map(|k| self.e_q.iter().map(|e| e[k] * e[k]).sum::<f64>().sqrt())
            .collect();
        let [x_e, y_e, _] = &self.platform;
        let position: Vec<f64> = x_e.iter().zip(y_e).map(|(a, b)| a.hypot(*b)).collect();
        plot::line_chart(
            dir,
            "errors_log",
            &LineChart {
                title: &self
                    .title("|e_q| and position error (a line where they decay like exp(−λt))"),
                x_label: "t [s]",
                y_label: "|e_q| [rad], position error [m]",
                series: vec![
                    Series::solid("|e_q| [rad]", t, &joint_norm),
                    Series::solid("position error [m]", t, &position),
                ],
                equal_aspect: false,
                log_y: true,
            },
        )?;
        plot::panels(
            dir,
            "platform_errors",
            &Panels {
                title: &self.title("platform errors in the platform frame"),
                x_label: "t [s]",
                panels: ["x_e [m]", "y_e [m]", "θ_e [rad]"]
                    .iter()
                    .zip(&self.platform)
                    .map(|(label, e)| Panel::new(label, vec![Series::solid("", t, e)]))
                    .collect(),
            },
        )
    }

    fn torques(&self, dir: &Path) -> anyhow::Result<()> {
        let (t, u, c) = (&self.t, &self.u, self.rows.columns());
        let tau = self.per_joint(|i| c.tau(i));
        let labels: Vec<String> = (1..=tau.len()).map(|i| format!("τ{i}")).collect();
        let from = settled(t);
        let (side_range, side_off) = range_from(from, &[&u[0], &u[1]]);
        let tau_refs: Vec<&[f64]> = tau.iter().map(Vec::as_slice).collect();
        let (tau_range, tau_off) = range_from(from, &tau_refs);
        let start = t.get(from).copied().unwrap_or(0.0);
        let title = if side_off || tau_off {
            self.title(&format!(
                "side and joint torques (t < {start:.2} s off scale)"
            ))
        } else {
            self.title("side and joint torques")
        };
        plot::panels(
            dir,
            "torques",
            &Panels {
                title: &title,
                x_label: "t [s]",
                panels: vec![
                    Panel {
                        y_label: "side torque [N·m]",
                        series: vec![
                            Series::solid("u1 (left)", t, &u[0]),
                            Series::solid("u2 (right)", t, &u[1]),
                        ],
                        y_range: Some(side_range),
                    },
                    Panel {
                        y_label: "joint torque [N·m]",
                        series: labels
                            .iter()
                            .zip(&tau)
                            .map(|(label, tau)| Series::solid(label, t, tau))
                            .collect(),
                        y_range: Some(tau_range),
                    },
                ],
            },
        )
    }

    fn eta3(&self, dir: &Path) -> anyhow::Result<()> {
        let (t, c) = (&self.t, self.rows.columns());
        let eta3 = self.rows.signal(c.eta(3));
        // η3r is the factitious force's state; a controller without it has no reference to show.
        let eta3r = c.state("eta3r").map(|k| self.rows.signal(k));
        let mut series = vec![Series::solid("η3", t, &eta3)];
        let what = match &eta3r {
            None => "lateral velocity η3",
            Some(eta3r) => {
                series.push(Series::dashed("η3r", t, eta3r));
                "lateral velocity η3 and its reference η3r"
            }
        };
        plot::line_chart(
            dir,
            "eta3",
            &LineChart {
                title: &self.title(what),
                x_label: "t [s]",
                y_label: "η3 [m/s]",
                series,
                ..Default::default()
            },
        )
    }

    /// The terrain estimates, for a controller that has them.
    fn estimates(&self, dir: &Path, terrain: &PatchedTerrain) -> anyhow::Result<()> {
        let (t, c, rows) = (&self.t, self.rows.columns(), self.rows);
        let (Some(mu_hat), Some(f_hat)) = (c.state("mu_hat"), c.state("f_hat")) else {
            return Ok(());
        };
        let (mu_hat, f_hat) = (rows.signal(mu_hat), rows.signal(f_hat));
        // What the estimates converge to where the excitation allows: the coefficients of the
        // ground under the platform at each sample (patches included).
        let (mu, f): (Vec<f64>, Vec<f64>) = rows
            .iter()
            .map(|row| terrain.coefficients([row[c.x()], row[c.y()]]).into())
            .unzip();
        plot::panels(
            dir,
            ESTIMATES,
            &Panels {
                title: &self.title("terrain estimates and the plant's terrain under the platform"),
                x_label: "t [s]",
                panels: vec![
                    Panel::new(
                        "longitudinal friction μ",
                        vec![
                            Series::solid("estimate", t, &mu_hat),
                            Series::dashed("plant", t, &mu),
                        ],
                    ),
                    Panel::new(
                        "lateral friction f",
                        vec![
                            Series::solid("estimate", t, &f_hat),
                            Series::dashed("plant", t, &f),
                        ],
                    ),
                ],
            },
        )
    }

    fn factitious_force(&self, dir: &Path) -> anyhow::Result<()> {
        // u3 is a force along B3 = (sin θ, −cos θ, 0, …), a unit vector in the plane.
        plot::line_chart(
            dir,
            "factitious_force",
            &LineChart {
                title: &self.title("factitious input u3 (must stay zero)"),
                x_label: "t [s]",
                y_label: "u3 [N]",
                series: vec![Series::solid("u3", &self.t, &self.u[2])],
                ..Default::default()
            },
        )
    }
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
            let columns = mobman_sim::Columns::new(5, state);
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

    /// A run whose every signal is zero is drawn (a zero span once never ended plotters' tick
    /// search), its torques on ±1.
    #[test]
    fn a_run_of_zeros_is_drawn() {
        let terrain = PatchedTerrain::new(Default::default(), Vec::new()).unwrap();
        let columns = mobman_sim::Columns::new(2, &["eta3r"]);
        let mut rows = Rows::new(columns.clone(), 3);
        for _ in 0..3 {
            rows.push(&vec![0.0; columns.len()]);
        }
        let dir = tempfile::tempdir().unwrap();
        write_all(dir.path(), "zeros", &rows, &terrain).unwrap();
        assert!(dir.path().join("errors_log.svg").exists());
        assert_eq!(range_from(1, &[&[0.0, 0.0]]), (-1.0..1.0, false));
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
