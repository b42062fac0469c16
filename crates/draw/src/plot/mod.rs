//! Figures for people to look at: line charts, stacked panels, heat maps and scatter plots.
//!
//! Every function writes `<stem>.png` (1000 × 700 px) and a matching `<stem>.svg` into a
//! directory, both atomically. The look follows MATLAB's defaults: a boxed white plot with a
//! light grid, tick labels and axis labels outside, a legend right of the plot (so it hides no
//! data), and a fixed ten-colour palette (matplotlib's tab10). Non-finite values are skipped (a
//! line breaks there); empty or constant data still gives a readable, if empty, figure.
//!
//! Text uses DejaVu Sans, embedded in the library (`assets/`), so no system fonts are needed.

mod axis;
mod colormap;
mod draw;
mod legend;
mod save;

use std::path::Path;

use anyhow::{Context, Result, ensure};

use save::save;
pub(crate) use save::{FONT, register_embedded_font};

/// One curve: `y[i]` over `x[i]`.
pub struct Series<'a> {
    /// Legend text; an empty label keeps the series out of the legend.
    pub label: &'a str,
    /// Abscissae, as many as `y`.
    pub x: &'a [f64],
    /// Ordinates.
    pub y: &'a [f64],
    /// Dashed, for desired or reference curves.
    pub dashed: bool,
}

impl<'a> Series<'a> {
    /// A solid curve.
    pub fn solid(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Self {
        Self {
            label,
            x,
            y,
            dashed: false,
        }
    }

    /// A dashed curve.
    pub fn dashed(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Self {
        Self {
            dashed: true,
            ..Self::solid(label, x, y)
        }
    }
}

/// A single set of axes with any number of curves.
#[derive(Default)]
pub struct LineChart<'a> {
    /// Caption above the plot.
    pub title: &'a str,
    /// Horizontal axis label, with unit.
    pub x_label: &'a str,
    /// Vertical axis label, with unit.
    pub y_label: &'a str,
    /// The curves, coloured in order from the palette.
    pub series: Vec<Series<'a>>,
    /// Same scale on both axes, for paths in the plane.
    pub equal_aspect: bool,
    /// A log y axis (values that are not positive break the line); ignores `equal_aspect`.
    pub log_y: bool,
}

/// One panel of a [`Panels`] figure.
pub struct Panel<'a> {
    /// Vertical axis label of this panel.
    pub y_label: &'a str,
    /// The curves of this panel, coloured in order from the palette.
    pub series: Vec<Series<'a>>,
    /// The y range shown, instead of the data's; what lies beyond is drawn at the edge.
    pub y_range: Option<std::ops::Range<f64>>,
}

impl<'a> Panel<'a> {
    /// A panel of `series` over the data's y range.
    pub fn new(y_label: &'a str, series: Vec<Series<'a>>) -> Self {
        Self {
            y_label,
            series,
            y_range: None,
        }
    }
}

/// Panels stacked top to bottom sharing one x axis, e.g. the five joint errors.
pub struct Panels<'a> {
    /// Caption above the top panel.
    pub title: &'a str,
    /// Label of the shared horizontal axis, shown under the bottom panel.
    pub x_label: &'a str,
    /// The panels, top first.
    pub panels: Vec<Panel<'a>>,
}

/// A colour map of `values[iy][ix]` over the grid `xs × ys` (cell centres, increasing).
pub struct Heatmap<'a> {
    /// Caption above the plot.
    pub title: &'a str,
    /// Horizontal axis label.
    pub x_label: &'a str,
    /// Vertical axis label.
    pub y_label: &'a str,
    /// The cells' labels along x, left to right (equal cells, whatever the values' spacing).
    pub xs: &'a [String],
    /// The cells' labels along y, bottom to top.
    pub ys: &'a [String],
    /// One row per `ys` entry, one value per `xs` entry; NaN marks a failed cell (drawn grey).
    pub values: &'a [Vec<f64>],
    /// Label of the colour bar.
    pub colorbar_label: &'a str,
}

/// Points, with failed ones marked by red crosses.
pub struct Scatter<'a> {
    /// Caption above the plot.
    pub title: &'a str,
    /// Horizontal axis label.
    pub x_label: &'a str,
    /// Vertical axis label.
    pub y_label: &'a str,
    /// Successful points, drawn as dots.
    pub points: &'a [(f64, f64)],
    /// The group of each point (e.g. its grid point), coloured apart; empty: one group.
    pub group_of: &'a [usize],
    /// The groups' legend labels, shown when there are 2 to 9 groups.
    pub group_labels: &'a [String],
    /// Failed points, drawn as crosses.
    pub failed: &'a [(f64, f64)],
}

/// Writes `dir/<stem>.png` and `dir/<stem>.svg` with one set of axes.
pub fn line_chart(dir: &Path, stem: &str, chart: &LineChart) -> Result<()> {
    check_series(&chart.series)?;
    save(dir, stem, chart)
}

/// Writes `dir/<stem>.png` and `dir/<stem>.svg` with panels stacked over a shared x axis.
pub fn panels(dir: &Path, stem: &str, panels: &Panels) -> Result<()> {
    for panel in &panels.panels {
        check_series(&panel.series).with_context(|| format!("panel '{}'", panel.y_label))?;
    }
    save(dir, stem, panels)
}

/// Writes `dir/<stem>.png` and `dir/<stem>.svg` with a heat map and its colour bar.
pub fn heatmap(dir: &Path, stem: &str, map: &Heatmap) -> Result<()> {
    ensure!(
        map.values.len() == map.ys.len(),
        "heat map '{}': {} rows of values for {} y values",
        map.title,
        map.values.len(),
        map.ys.len()
    );
    for (iy, row) in map.values.iter().enumerate() {
        ensure!(
            row.len() == map.xs.len(),
            "heat map '{}': row {iy} has {} values for {} x values",
            map.title,
            row.len(),
            map.xs.len()
        );
    }
    save(dir, stem, map)
}

/// Writes `dir/<stem>.png` and `dir/<stem>.svg` with a scatter plot.
pub fn scatter(dir: &Path, stem: &str, scatter: &Scatter) -> Result<()> {
    save(dir, stem, scatter)
}

fn check_series(series: &[Series]) -> Result<()> {
    for s in series {
        ensure!(
            s.x.len() == s.y.len(),
            "series '{}' has {} x values but {} y values",
            s.label,
            s.x.len(),
            s.y.len()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    /// Both files exist and look like what they claim to be, and nothing else is left.
    fn assert_written(dir: &Path, stem: &str) {
        let png = fs::read(dir.join(format!("{stem}.png"))).unwrap();
        assert!(
            png.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{stem}.png is not a PNG"
        );
        // IHDR: width and height, big-endian, right after the signature and chunk header.
        assert_eq!(
            png[16..24],
            [0, 0, 0x03, 0xe8, 0, 0, 0x02, 0xbc],
            "{stem}.png is not 1000x700"
        );
        let svg = fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg"
        );
        let mut names: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n.contains(stem))
            .collect();
        names.sort();
        assert_eq!(names, [format!("{stem}.png"), format!("{stem}.svg")]);
    }

    /// The texts an SVG draws, in order.
    fn texts(svg: &str) -> Vec<&str> {
        svg.split("<text")
            .skip(1)
            .filter_map(|e| e.split_once('>').map(|(_, rest)| rest))
            .filter_map(|rest| rest.split_once("</text>").map(|(text, _)| text.trim()))
            .collect()
    }

    fn chart<'a>(series: Vec<Series<'a>>) -> LineChart<'a> {
        LineChart {
            title: "Title",
            x_label: "t [s]",
            y_label: "q [rad]",
            series,
            equal_aspect: false,
            log_y: false,
        }
    }

    #[test]
    fn line_chart_writes_png_and_svg_with_labels_and_legend() {
        let dir = tempfile::tempdir().unwrap();
        let t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.05).collect();
        let q: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let qd: Vec<f64> = t.iter().map(|t| t.cos()).collect();
        let desired = Series::dashed("q desired", &t, &qd);
        line_chart(
            dir.path(),
            "q",
            &chart(vec![Series::solid("q", &t, &q), desired]),
        )
        .unwrap();
        assert_written(dir.path(), "q");
        let svg = fs::read_to_string(dir.path().join("q.svg")).unwrap();
        for text in ["Title", "t [s]", "q [rad]", "q desired"] {
            assert!(svg.contains(text), "{text} missing from the SVG");
        }
        // The first two palette colours, and many dashes for the dashed series.
        assert!(svg.contains("#1F77B4") && svg.contains("#FF7F0E"));
        assert!(svg.matches("#FF7F0E").count() > 20);
    }

    /// A title wider than the figure is wrapped at spaces: its words all drawn, in order, on
    /// lines that each fit (the SVG's text elements hold one line each).
    #[test]
    fn a_long_title_is_wrapped_not_cut() {
        let dir = tempfile::tempdir().unwrap();
        let words: Vec<String> = (0..40).map(|i| format!("word{i}")).collect();
        let title = words.join(" ");
        let t = [0.0, 1.0];
        let long = LineChart {
            title: &title,
            ..chart(vec![Series::solid("q", &t, &t)])
        };
        line_chart(dir.path(), "long", &long).unwrap();
        let svg = fs::read_to_string(dir.path().join("long.svg")).unwrap();
        let lines: Vec<&str> = texts(&svg)
            .into_iter()
            .filter(|text| text.starts_with("word"))
            .collect();
        assert!(lines.len() >= 2, "{lines:?}");
        assert_eq!(lines.join(" "), title);
        // 40 words of ~6 characters at 26 px are ~3300 px: no line holds more than a third.
        assert!(lines.iter().all(|l| l.split(' ').count() < 20), "{lines:?}");
    }

    #[test]
    fn degenerate_series_give_files_without_panicking() {
        let dir = tempfile::tempdir().unwrap();
        let nan = [f64::NAN, f64::NAN];
        let inf = [f64::INFINITY, f64::NEG_INFINITY, 1.0, f64::NAN, 2.0];
        let huge = [-1e300, 1e300];
        let beyond = [-f64::MAX, f64::MAX];
        let tiny = [1e-20, 1.000_000_001e-20, 1.1e-20];
        let constant = [3.0, 3.0, 3.0];
        let zeros = [0.0, 0.0];
        let cases: [(&str, &[f64], &[f64]); 9] = [
            ("empty", &[], &[]),
            ("single", &[1.0], &[2.0]),
            ("nan", &nan, &nan),
            ("inf", &[0.0, 1.0, 2.0, 3.0, 4.0], &inf),
            ("huge", &huge, &huge),
            ("beyond", &beyond, &beyond),
            ("tiny", &tiny, &tiny),
            ("constant", &[0.0, 1.0, 2.0], &constant),
            ("zeros", &zeros, &zeros),
        ];
        for (stem, x, y) in cases {
            line_chart(dir.path(), stem, &chart(vec![Series::solid(stem, x, y)])).unwrap();
            assert_written(dir.path(), stem);
            let mut path = chart(vec![Series::solid(stem, x, y)]);
            path.equal_aspect = true;
            let stem = format!("{stem}-path");
            line_chart(dir.path(), &stem, &path).unwrap();
            assert_written(dir.path(), &stem);
        }
        line_chart(dir.path(), "none", &chart(Vec::new())).unwrap();
        assert_written(dir.path(), "none");
    }

    #[test]
    fn mismatched_series_lengths_are_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let err = line_chart(
            dir.path(),
            "bad",
            &chart(vec![Series::solid("q", &[1.0, 2.0], &[1.0])]),
        );
        assert!(format!("{:#}", err.unwrap_err()).contains("2 x values but 1 y values"));
        assert_eq!(fs::read_dir(dir).unwrap().count(), 0);
    }

    #[test]
    fn panels_write_files_also_when_degenerate() {
        let dir = tempfile::tempdir().unwrap();
        let t: Vec<f64> = (0..100).map(f64::from).collect();
        let e: Vec<Vec<f64>> = (0..5)
            .map(|j| {
                t.iter()
                    .map(|t| (t * 0.1).sin() * 1e-3f64.powi(j))
                    .collect()
            })
            .collect();
        let panel = |j: usize| Panel {
            y_label: "e [rad]",
            series: vec![Series::solid("e", &t, &e[j])],
            y_range: None,
        };
        let five = Panels {
            title: "Errors",
            x_label: "t [s]",
            panels: (0..5).map(panel).collect(),
        };
        panels(dir.path(), "five", &five).unwrap();
        assert_written(dir.path(), "five");

        let odd = vec![
            Panel {
                y_label: "empty",
                series: Vec::new(),
                y_range: Some(-1.0..1.0),
            },
            Panel {
                y_label: "point",
                series: vec![Series::solid("", &[1.0], &[f64::NAN])],
                y_range: None,
            },
        ];
        panels(
            dir.path(),
            "odd",
            &Panels {
                title: "",
                x_label: "",
                panels: odd,
            },
        )
        .unwrap();
        assert_written(dir.path(), "odd");
        panels(
            dir.path(),
            "none",
            &Panels {
                title: "None",
                x_label: "t",
                panels: Vec::new(),
            },
        )
        .unwrap();
        assert_written(dir.path(), "none");
    }

    #[test]
    fn heatmap_writes_files_and_checks_its_grid() {
        let dir = tempfile::tempdir().unwrap();
        let labels = |v: &[&str]| -> Vec<String> { v.iter().map(|s| s.to_string()).collect() };
        let (xs, ys) = (labels(&["1", "2", "4"]), labels(&["0.1", "1e3"]));
        let values = vec![vec![1.0, f64::NAN, 3.0], vec![4.0, 5.0, 6.0]];
        let map = |xs, ys, values| Heatmap {
            title: "Sweep",
            x_label: "k_p",
            y_label: "k_d",
            xs,
            ys,
            values,
            colorbar_label: "error [m]",
        };
        heatmap(dir.path(), "map", &map(&xs, &ys, &values)).unwrap();
        assert_written(dir.path(), "map");
        assert!(
            fs::read_to_string(dir.path().join("map.svg"))
                .unwrap()
                .contains("failed")
        );

        let all_failed = vec![vec![f64::NAN; 3]; 2];
        heatmap(dir.path(), "failed", &map(&xs, &ys, &all_failed)).unwrap();
        assert_written(dir.path(), "failed");
        let (one, five, zero) = ([vec![1e-9]], labels(&["5"]), labels(&["0"]));
        heatmap(dir.path(), "cell", &map(&five, &zero, &one)).unwrap();
        assert_written(dir.path(), "cell");
        heatmap(dir.path(), "empty", &map(&[], &[], &[])).unwrap();
        assert_written(dir.path(), "empty");

        assert!(heatmap(dir.path(), "short", &map(&xs, &ys, &values[..1])).is_err());
        assert!(heatmap(dir.path(), "narrow", &map(&xs[..2], &ys, &values)).is_err());
        // The cells are labelled with the values as given.
        let svg = fs::read_to_string(dir.path().join("map.svg")).unwrap();
        let drawn = texts(&svg);
        for label in ["1", "2", "4", "0.1", "1e3"] {
            assert!(drawn.contains(&label), "{label} not in {drawn:?}");
        }
    }

    #[test]
    fn scatter_writes_files_for_any_mix_of_points() {
        let dir = tempfile::tempdir().unwrap();
        let ok = [(1.0, 2.0), (2.0, 3.0), (f64::NAN, 1.0)];
        let failed = [(1.5, 2.5)];
        let plot = |points, failed| Scatter {
            title: "Sweep",
            x_label: "m",
            y_label: "t",
            points,
            failed,
            group_of: &[],
            group_labels: &[],
        };
        scatter(dir.path(), "both", &plot(&ok, &failed)).unwrap();
        assert_written(dir.path(), "both");
        let svg = fs::read_to_string(dir.path().join("both.svg")).unwrap();
        assert!(svg.contains("succeeded") && svg.contains("failed"));
        scatter(dir.path(), "failed", &plot(&[], &failed)).unwrap();
        assert_written(dir.path(), "failed");
        scatter(dir.path(), "none", &plot(&[], &[])).unwrap();
        assert_written(dir.path(), "none");
        let labels = ["k = 1".to_string(), "k = 2".to_string()];
        let grouped = Scatter {
            group_of: &[0, 1, 1],
            group_labels: &labels,
            ..plot(&ok, &failed)
        };
        scatter(dir.path(), "grouped", &grouped).unwrap();
        let svg = fs::read_to_string(dir.path().join("grouped.svg")).unwrap();
        assert!(svg.contains("k = 1") && svg.contains("k = 2") && svg.contains("failed"));
        // The second group's colour (tab10's orange) marks its dots.
        assert!(svg.contains("#FF7F0E"));
    }
}
