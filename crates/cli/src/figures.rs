//! The figures of one run (the paper's Figs. 5-8 and the signals behind them).

use std::path::Path;

use mobman_sim::Sample;

use crate::plot::{self, LineChart, Panel, Panels, Series};

/// One signal over all samples.
fn signal(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Vec<f64> {
    samples.iter().map(f).collect()
}

fn solid<'a>(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Series<'a> {
    Series {
        label,
        x,
        y,
        dashed: false,
    }
}

/// Writes every figure of a run into `dir` as PNG and SVG.
pub fn write_all(dir: &Path, samples: &[Sample]) -> anyhow::Result<()> {
    let t = signal(samples, |s| s.t);
    let (x, y) = (signal(samples, |s| s.q[0]), signal(samples, |s| s.q[1]));
    let (x_d, y_d) = (
        signal(samples, |s| s.desired.x),
        signal(samples, |s| s.desired.y),
    );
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

    let e_q: Vec<Vec<f64>> = (0..5).map(|i| signal(samples, |s| s.e_q[i])).collect();
    let labels = [
        "e_q1 [rad]",
        "e_q2 [rad]",
        "e_q3 [rad]",
        "e_q4 [rad]",
        "e_q5 [rad]",
    ];
    plot::panels(
        dir,
        "joint_errors",
        &Panels {
            title: "Joint errors (paper Figs. 6, 8)",
            x_label: "t [s]",
            panels: (0..5)
                .map(|i| Panel {
                    y_label: labels[i],
                    series: vec![solid("", &t, &e_q[i])],
                })
                .collect(),
        },
    )?;

    let errors: Vec<Vec<f64>> = (0..3)
        .map(|i| signal(samples, |s| s.platform_errors[i]))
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

    let u: Vec<Vec<f64>> = (0..3).map(|i| signal(samples, |s| s.u[i])).collect();
    let tau: Vec<Vec<f64>> = (0..5).map(|i| signal(samples, |s| s.tau[i])).collect();
    let tau_labels = ["τ1", "τ2", "τ3", "τ4", "τ5"];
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
                    series: (0..5).map(|i| solid(tau_labels[i], &t, &tau[i])).collect(),
                },
            ],
        },
    )?;

    let eta3 = signal(samples, |s| s.w[2]);
    let eta3r = signal(samples, |s| s.eta3r);
    plot::line_chart(
        dir,
        "eta3",
        &LineChart {
            title: "Lateral velocity η3 and its reference η3r",
            x_label: "t [s]",
            y_label: "η3 [m/s]",
            series: vec![
                solid("η3", &t, &eta3),
                Series {
                    label: "η3r",
                    x: &t,
                    y: &eta3r,
                    dashed: true,
                },
            ],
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
