//! The frame around a plot and its legend, which stands in a column right of the plot (as
//! matplotlib's `legend(bbox_to_anchor=(1.02, 1), loc="upper left")`), so that it hides no data
//! whatever the data are.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::Series;
use super::axis::Axes;
use super::draw::{Chart, LEGEND_PX, LINE_WIDTH, MARGIN, PALETTE, text_lines};
use super::save::{Backend, FONT};

/// Room for the last x tick label, which is centred on the right edge of the plot.
const MARGIN_RIGHT: u32 = 30;
/// Between the plot's right edge and its legend.
const GAP: u32 = 10;
/// The room for an entry's sample before its label, the sample's length, and the margin inside
/// the legend's border.
const SAMPLE_W: u32 = 30;
const SAMPLE_LEN: i32 = 24;
const PADDING: u32 = 10;
/// From one line of text to the next, 1.25 font sizes (plotters' spacing).
const LINE_H: u32 = LEGEND_PX * 5 / 4;

/// How a legend entry shows its series.
#[derive(Clone, Copy)]
pub(super) enum Mark {
    Line,
    Dashed,
    Dot,
    Cross,
}

/// One entry of a legend: a sample of its series and the label.
#[derive(Clone, Copy)]
pub(super) struct Entry<'a> {
    pub(super) label: &'a str,
    pub(super) mark: Mark,
    pub(super) colour: RGBColor,
}

/// The entries of the labelled `series`, each in its colour of the palette.
pub(super) fn entries<'a>(series: &[Series<'a>]) -> Vec<Entry<'a>> {
    series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty())
        .map(|(i, s)| Entry {
            label: s.label,
            mark: if s.dashed { Mark::Dashed } else { Mark::Line },
            colour: PALETTE[i % PALETTE.len()],
        })
        .collect()
}

/// The lines of each entry's label, wrapped at spaces to fit a third of `area`'s width (a
/// word longer than that stands alone on its line), and the width of the widest line.
fn wrap<DB: Backend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(Vec<Vec<String>>, u32)> {
    let font = TextStyle::from((FONT, LEGEND_PX));
    let max_w = (area.dim_in_pixel().0 / 3).saturating_sub(SAMPLE_W + 2 * PADDING);
    let mut widest = 0;
    let mut all = Vec::with_capacity(entries.len());
    for entry in entries {
        let lines = text_lines(area, entry.label, &font, max_w)?;
        for line in &lines {
            widest = widest.max(area.estimate_text_size(line, &font)?.0);
        }
        all.push(lines);
    }
    Ok((all, widest))
}

/// The width of a legend box holding `entries`, or 0 for none; figures of several panels pass
/// all their panels' entries, so that every panel leaves the same column and the panels align.
pub(super) fn legend_width<DB: Backend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<u32> {
    if entries.is_empty() {
        return Ok(0);
    }
    Ok(wrap(area, entries)?.1 + SAMPLE_W + 2 * PADDING)
}

/// The margin right of a plot whose legend is `legend_w` wide (0: no legend): the legend's
/// column, or room for the last x tick label.
pub(super) fn right_margin(legend_w: u32) -> u32 {
    if legend_w == 0 {
        MARGIN_RIGHT
    } else {
        (GAP + legend_w + MARGIN).max(MARGIN_RIGHT)
    }
}

/// Frames the plot of `chart` (MATLAB's "box on") and draws the legend of `entries` on `area`,
/// the chart's own, in the column [`right_margin`] left right of the plot, its top level with
/// the plot's. The legend is drawn on `area` rather than by plotters' `configure_series_labels`,
/// which clamps it into the plot.
pub(super) fn finish<'a, DB: Backend + 'a>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'a, DB>,
    axes: &Axes,
    entries: &[Entry],
) -> Result<()> {
    let (x, y) = (&axes.x.range, &axes.y.range);
    chart.draw_series([Rectangle::new([(x.start, y.start), (x.end, y.end)], BLACK)])?;
    if entries.is_empty() {
        return Ok(());
    }
    let (x0, y0) = area.get_base_pixel();
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let (left, top) = (xs.end - x0 + GAP as i32, ys.start - y0);
    let (labels, text_w) = wrap(area, entries)?;
    let w = (text_w + SAMPLE_W + 2 * PADDING) as i32;
    let n_lines: usize = labels.iter().map(Vec::len).sum();
    let h = (n_lines as u32 * LINE_H + 2 * PADDING) as i32;
    let corners = [(left, top), (left + w, top + h)];
    area.draw(&Rectangle::new(corners, WHITE.mix(0.85).filled()))?;
    area.draw(&Rectangle::new(corners, BLACK.mix(0.6)))?;
    let font = TextStyle::from((FONT, LEGEND_PX)).pos(Pos::new(HPos::Left, VPos::Center));
    let x = left + PADDING as i32;
    // The centre of the next line of text; an entry's sample stands by its first line.
    let mut y = top + (PADDING + LINE_H / 2) as i32;
    for (entry, lines) in entries.iter().zip(&labels) {
        let style = entry.colour.stroke_width(LINE_WIDTH);
        let middle = (x + SAMPLE_LEN / 2, y);
        let sample = [(x, y), (x + SAMPLE_LEN, y)];
        match entry.mark {
            Mark::Line => area.draw(&PathElement::new(sample, style))?,
            Mark::Dashed => area.draw(&DashedPathElement::new(sample, 10, 6, style))?,
            Mark::Dot => area.draw(&Circle::new(middle, 4, entry.colour.filled()))?,
            Mark::Cross => area.draw(&Cross::new(middle, 6, style))?,
        }
        for line in lines {
            area.draw(&Text::new(
                line.as_str(),
                (x + SAMPLE_W as i32, y),
                font.clone(),
            ))?;
            y += LINE_H as i32;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::MARGIN;
    use crate::plot::{self, LineChart, Panel, Panels, Scatter, Series};

    /// A box in SVG pixels: left, top, right, bottom.
    type Rect = (f64, f64, f64, f64);

    fn attr(tag: &str, name: &str) -> Option<f64> {
        let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
        tag[start..].split('"').next()?.parse().ok()
    }

    fn text_attr<'t>(tag: &'t str, name: &str) -> &'t str {
        tag.find(&format!(" {name}=\""))
            .and_then(|i| tag[i + name.len() + 3..].split('"').next())
            .unwrap_or("")
    }

    fn tags<'s>(svg: &'s str, element: &str) -> Vec<&'s str> {
        let open = format!("<{element} ");
        svg.match_indices(&open)
            .map(|(i, _)| &svg[i..i + svg[i..].find('>').expect("tags close")])
            .collect()
    }

    fn rect(tag: &str) -> Rect {
        let get = |n| attr(tag, n).unwrap_or_else(|| panic!("{n} of {tag}"));
        let (x, y) = (get("x"), get("y"));
        (x, y, x + get("width"), y + get("height"))
    }

    fn inside((x, y): (f64, f64), (x0, y0, x1, y1): Rect, slack: f64) -> bool {
        x0 - slack <= x && x <= x1 + slack && y0 - slack <= y && y <= y1 + slack
    }

    /// What `dir/stem.svg` draws: the plots' frames, the legend boxes and every mark of the
    /// data (the points of thick lines, dots, the ends of crosses).
    fn layout(dir: &Path, stem: &str) -> (Vec<Rect>, Vec<Rect>, Vec<(f64, f64)>) {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        let rects = tags(&svg, "rect");
        let frames = rects
            .iter()
            .filter(|t| text_attr(t, "fill") == "none" && text_attr(t, "opacity") == "1")
            .map(|t| rect(t))
            .collect();
        let legends = rects
            .iter()
            .filter(|t| text_attr(t, "opacity") == "0.85")
            .map(|t| rect(t))
            .collect();
        let mut marks = Vec::new();
        for t in tags(&svg, "polyline") {
            if text_attr(t, "stroke-width") == "2" && text_attr(t, "stroke") != "#000000" {
                for p in text_attr(t, "points").split_whitespace() {
                    let (x, y) = p.split_once(',').expect("x,y");
                    marks.push((x.parse().unwrap(), y.parse().unwrap()));
                }
            }
        }
        for t in tags(&svg, "circle") {
            marks.push((attr(t, "cx").unwrap(), attr(t, "cy").unwrap()));
        }
        for t in tags(&svg, "line") {
            if text_attr(t, "stroke") == "#D62728" {
                marks.push((attr(t, "x1").unwrap(), attr(t, "y1").unwrap()));
                marks.push((attr(t, "x2").unwrap(), attr(t, "y2").unwrap()));
            }
        }
        (frames, legends, marks)
    }

    /// Each legend lies in the image and beside every plot, and every mark lies in a plot or
    /// in a legend (the samples before the labels): no legend hides a mark.
    fn assert_legends_hide_nothing(dir: &Path, stem: &str, legends_expected: usize) {
        let (frames, legends, marks) = layout(dir, stem);
        assert!(!frames.is_empty(), "{stem}: no plot frame");
        assert_eq!(legends.len(), legends_expected, "{stem}: legends");
        for l in &legends {
            // Within the margin of the image's right edge: not cut off there.
            let right = f64::from(1000 - MARGIN);
            assert!(
                l.0 >= 0.0 && l.1 >= 0.0 && l.2 <= right && l.3 <= 700.0,
                "{stem}: {l:?}"
            );
            // Long labels are wrapped: the plot keeps two thirds of the width.
            assert!(l.2 - l.0 <= 1000.0 / 3.0, "{stem}: legend {l:?} too wide");
            for f in &frames {
                let apart = l.0 > f.2 || l.2 < f.0 || l.1 > f.3 || l.3 < f.1;
                assert!(apart, "{stem}: legend {l:?} meets the plot {f:?}");
            }
        }
        let in_plots = marks
            .iter()
            .filter(|m| frames.iter().any(|f| inside(**m, *f, 2.0)))
            .count();
        let in_legends = marks
            .iter()
            .filter(|m| legends.iter().any(|l| inside(**m, *l, 0.0)))
            .count();
        assert!(in_plots > 0, "{stem}: no data drawn");
        assert_eq!(in_plots + in_legends, marks.len(), "{stem}: marks astray");
    }

    /// Data in all four corners of every plot, and long labels: wherever a legend inside the
    /// plot stood, it would hide some.
    #[test]
    fn legends_hide_no_data_in_any_corner() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let x = [0.0, 1.0, 1.0, 0.0, 0.0, 1.0];
        let y = [1e-3, 1e-3, 1.0, 1.0, 1e-3, 1.0];
        let down = [1.0, 0.0];
        let series = || {
            vec![
                Series {
                    label: "around the corners",
                    x: &x,
                    y: &y,
                    dashed: false,
                },
                Series {
                    label: "the other diagonal, dashed, with a long label",
                    x: &down,
                    y: &down[..],
                    dashed: true,
                },
            ]
        };
        for (stem, equal_aspect, log_y) in [
            ("lines", false, false),
            ("path", true, false),
            ("log", false, true),
        ] {
            let chart = LineChart {
                title: stem,
                x_label: "x",
                y_label: "y",
                series: series(),
                equal_aspect,
                log_y,
            };
            plot::line_chart(d, stem, &chart).unwrap();
            assert_legends_hide_nothing(d, stem, 1);
        }

        // One solid line over the corners for each label ("" for a line without a legend).
        fn solid<'a>(labels: &'a [String], x: &'a [f64], y: &'a [f64]) -> Vec<Series<'a>> {
            labels
                .iter()
                .map(|label| Series {
                    label,
                    x,
                    y,
                    dashed: false,
                })
                .collect()
        }
        let lines = |labels| solid(labels, &x, &y);
        let taus: Vec<String> = (1..=5).map(|i| format!("τ{i}")).collect();
        let unlabelled = [String::new()];
        fn stacked<'a>(title: &'a str, panels: [Vec<Series<'a>>; 3]) -> Panels<'a> {
            Panels {
                title,
                x_label: "t",
                panels: panels
                    .into_iter()
                    .map(|series| Panel {
                        y_label: "y",
                        series,
                        y_range: None,
                    })
                    .collect(),
            }
        }
        let panels = stacked("panels", [series(), lines(&taus), lines(&unlabelled)]);
        plot::panels(d, "panels", &panels).unwrap();
        assert_legends_hide_nothing(d, "panels", 2);

        // A legend taller than its panel, as `mobman compare` of many runs draws.
        let runs: Vec<String> = (1..=12).map(|i| format!("run {i}")).collect();
        let tall = stacked(
            "tall",
            [lines(&runs), lines(&unlabelled), lines(&unlabelled)],
        );
        plot::panels(d, "tall", &tall).unwrap();
        assert_legends_hide_nothing(d, "tall", 1);

        let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.5, 0.5)];
        // As a sweep names its grid points.
        let labels = ["k = 1", "k = 2", "k = 3"]
            .map(|k| format!("{k}, controller.kd = 300, terrain.lateral_friction = 0.5"));
        let scatter = Scatter {
            title: "scatter",
            x_label: "x",
            y_label: "y",
            points: &corners,
            group_of: &[0, 1, 2, 0, 1],
            group_labels: &labels,
            failed: &[(1.0, 1.0), (0.0, 0.0)],
        };
        plot::scatter(d, "scatter", &scatter).unwrap();
        assert_legends_hide_nothing(d, "scatter", 1);
    }
}
