//! Drawing line charts, stacked panels and scatter plots, and the titles, axes, grid and tick
//! labels that every figure shares.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{
    Axes, Axis, TickFormat, equal_scale, exponent_of, finite_runs, padded_range, usable,
};
use super::legend::{Entry, Mark, entries, finish, legend_width, right_margin};
use super::save::{Backend, FONT, Figure};
use super::{LineChart, Panel, Panels, Scatter, Series};

const TITLE_PX: u32 = 26;
pub(super) const AXIS_PX: u32 = 20;
pub(super) const TICK_PX: u32 = 16;
pub(super) const LEGEND_PX: u32 = 16;
pub(super) const MARGIN: u32 = 12;
pub(super) const X_LABEL_AREA: u32 = 60;
pub(super) const LINE_WIDTH: u32 = 2;
/// The shortest step of a drawn line, in pixels: the line's width.
const MIN_STEP_PX: f64 = LINE_WIDTH as f64;
/// At most this many x tick labels.
const X_TICKS: usize = 10;
/// At most this many y tick labels on a full-size plot, and on each of stacked panels.
pub(super) const Y_TICKS: usize = 8;
const PANEL_Y_TICKS: usize = 4;
const GRID: RGBColor = RGBColor(220, 220, 220);
/// matplotlib's tab10.
pub(super) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The palette entries of scatter groups: all but red, which marks failed runs.
const DOT_COLOURS: [usize; 9] = [0, 1, 2, 4, 5, 6, 7, 8, 9];

pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `title` centred at the top of `root` and returns the area below it. A title wider
/// than the figure is wrapped at spaces into as many lines as it needs.
pub(super) fn titled<DB: Backend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>> {
    // plotters draws ab_glyph text about a quarter of its size above its layout box: without
    // the extra margin, capitals touch the top edge of the PNG.
    let mut area = root.margin(8, 0, 0, 0);
    if title.is_empty() {
        return Ok(area);
    }
    let font = TextStyle::from((FONT, TITLE_PX));
    let width = area.dim_in_pixel().0.saturating_sub(2 * MARGIN);
    for line in text_lines(&area, title, &font, width)? {
        area = area.titled(&line, font.clone())?;
    }
    Ok(area)
}

/// `text` in lines broken at spaces, each at most `max_w` pixels wide in `font` on `area` (a
/// word wider than that has a line of its own).
pub(super) fn text_lines<DB: Backend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    font: &TextStyle,
    max_w: u32,
) -> Result<Vec<String>> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(line) if area.estimate_text_size(&format!("{line} {word}"), font)?.0 <= max_w => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    Ok(lines)
}

impl Figure for LineChart<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let mut paths: Vec<_> = self
            .series
            .iter()
            .map(|s| {
                if self.log_y {
                    finite_runs(s.x, &Axis::decades(s.y))
                } else {
                    finite_runs(s.x, s.y)
                }
            })
            .collect();
        let x = padded_range(paths.iter().flatten().flatten().map(|p| p.0));
        let y = padded_range(paths.iter().flatten().flatten().map(|p| p.1));
        let legend = entries(&self.series);
        let legend_w = legend_width(&area, &legend)?;
        let (x, y) = if self.log_y {
            (Axis::new(self.x_label, x), Axis::log(self.y_label, y))
        } else if self.equal_aspect {
            // Tick labels of the unwidened y range estimate the width of the plot.
            let y_area = y_label_area(&area, &[&Axis::new("", y.clone())], Y_TICKS)?;
            let (w, h) = area.dim_in_pixel();
            let plot_w = w
                .saturating_sub(MARGIN + right_margin(legend_w) + y_area)
                .max(1);
            let plot_h = h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1);
            let (x, y) = equal_scale(x, y, (plot_w, plot_h));
            let exponent = exponent_of(&x).max(exponent_of(&y));
            (
                Axis::with_exponent(self.x_label, x, exponent),
                Axis::with_exponent(self.y_label, y, exponent),
            )
        } else {
            (Axis::new(self.x_label, x), Axis::new(self.y_label, y))
        };
        let axes = Axes {
            x,
            y,
            x_ticks: true,
        };
        axes.rescale(paths.iter_mut().flatten().flatten());
        let y_area = y_label_area(&area, &[&axes.y], Y_TICKS)?;
        let mut chart = build_axes(&area, &axes, y_area, legend_w, Y_TICKS)?;
        draw_series(&mut chart, &self.series, &paths)?;
        finish(&area, &mut chart, &axes, &legend)
    }
}

impl Figure for Panels<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let empty = [Panel::new("", Vec::new())];
        let panels = if self.panels.is_empty() {
            &empty[..]
        } else {
            &self.panels[..]
        };
        let mut paths: Vec<Vec<_>> = panels
            .iter()
            .map(|p| p.series.iter().map(|s| finite_runs(s.x, s.y)).collect())
            .collect();
        let x = Axis::new(
            self.x_label,
            padded_range(paths.iter().flatten().flatten().flatten().map(|p| p.0)),
        );
        let all_axes: Vec<Axes> = panels
            .iter()
            .zip(&paths)
            .enumerate()
            .map(|(k, (panel, runs))| {
                let bottom = k + 1 == panels.len();
                let y = panel
                    .y_range
                    .clone()
                    .unwrap_or_else(|| padded_range(runs.iter().flatten().flatten().map(|p| p.1)));
                let x = Axis {
                    label: if bottom { x.label } else { "" },
                    ..x.clone()
                };
                Axes {
                    x,
                    y: Axis::new(panel.y_label, y),
                    x_ticks: bottom,
                }
            })
            .collect();
        for ((axes, runs), panel) in all_axes.iter().zip(&mut paths).zip(panels) {
            if let Some(r) = &panel.y_range {
                // Off scale is drawn at the edge, inside the plot.
                for p in runs.iter_mut().flatten().flatten() {
                    p.1 = p.1.clamp(r.start, r.end);
                }
            }
            axes.rescale(runs.iter_mut().flatten().flatten());
        }
        // One width for all y label areas keeps the panels aligned.
        let ys: Vec<&Axis> = all_axes.iter().map(|a| &a.y).collect();
        let y_area = y_label_area(&area, &ys, PANEL_Y_TICKS)?;
        let legends: Vec<Vec<Entry>> = panels.iter().map(|p| entries(&p.series)).collect();
        let legend_w = legend_width(&area, &legends.concat())?;

        // Equal plot heights: the bottom panel also holds the shared x axis labels.
        let n = panels.len() as u32;
        let panel_h = area.dim_in_pixel().1.saturating_sub(X_LABEL_AREA) / n;
        let breaks: Vec<u32> = (1..n).map(|k| k * panel_h).collect();
        let areas = area.split_by_breakpoints([] as [u32; 0], &breaks);
        let drawn = panels.iter().zip(&areas).zip(&all_axes).zip(&paths);
        for ((((panel, sub), axes), runs), legend) in drawn.zip(&legends) {
            let mut chart = build_axes(sub, axes, y_area, legend_w, PANEL_Y_TICKS)?;
            draw_series(&mut chart, &panel.series, runs)?;
            // On the whole figure: a legend taller than its panel goes on down the column.
            finish(&area, &mut chart, axes, legend)?;
        }
        Ok(())
    }
}

impl Figure for Scatter<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let usable_point = |p: &(f64, f64)| usable(p.0) && usable(p.1);
        // Each point with its group (all in group 0 without groups).
        let (mut ok, groups): (Vec<(f64, f64)>, Vec<usize>) = self
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| (*p, self.group_of.get(i).copied().unwrap_or(0)))
            .filter(|(p, _)| usable_point(p))
            .unzip();
        let mut failed: Vec<_> = self
            .failed
            .iter()
            .filter(|p| usable_point(p))
            .copied()
            .collect();
        let x = padded_range(ok.iter().chain(&failed).map(|p| p.0));
        let y = padded_range(ok.iter().chain(&failed).map(|p| p.1));
        let axes = Axes {
            x: Axis::new(self.x_label, x),
            y: Axis::new(self.y_label, y),
            x_ticks: true,
        };
        axes.rescale(ok.iter_mut().chain(&mut failed));

        // A legend only when there is something to tell apart: the groups (when there are
        // several, up to the palette's size) and the failed runs.
        let n_groups = groups.iter().max().map_or(0, |g| g + 1);
        let named = n_groups > 1 && n_groups <= DOT_COLOURS.len();
        let colour = |g: usize| PALETTE[DOT_COLOURS[g % DOT_COLOURS.len()]];
        let mut legend: Vec<Entry> = (0..n_groups)
            .filter_map(|g| {
                let label = if named {
                    self.group_labels.get(g).map(String::as_str)
                } else if !failed.is_empty() && g == 0 {
                    Some("succeeded")
                } else {
                    None
                };
                label.map(|label| Entry {
                    label,
                    mark: Mark::Dot,
                    colour: colour(g),
                })
            })
            .collect();
        let red = PALETTE[3];
        if !failed.is_empty() {
            legend.push(Entry {
                label: "failed",
                mark: Mark::Cross,
                colour: red,
            });
        }
        let legend_w = legend_width(&area, &legend)?;
        let y_area = y_label_area(&area, &[&axes.y], Y_TICKS)?;
        let mut chart = build_axes(&area, &axes, y_area, legend_w, Y_TICKS)?;
        for g in 0..n_groups {
            let mine = ok.iter().zip(&groups).filter(|(_, k)| **k == g);
            let dot = colour(g).filled();
            chart.draw_series(mine.map(|(&p, _)| Circle::new(p, 4, dot)))?;
        }
        let cross = red.stroke_width(LINE_WIDTH);
        chart.draw_series(failed.iter().map(|&p| Cross::new(p, 6, cross)))?;
        finish(&area, &mut chart, &axes, &legend)
    }
}

/// The axes, grid and tick labels of a plot in `area`, with a column `legend_w` wide (0: none)
/// left free on its right for the legend.
pub(super) fn build_axes<'a, DB: Backend>(
    area: &'a DrawingArea<DB, Shift>,
    axes: &Axes,
    y_label_area: u32,
    legend_w: u32,
    y_ticks: usize,
) -> Result<Chart<'a, DB>> {
    let x_area = if axes.x_ticks { X_LABEL_AREA } else { 0 };
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_right(right_margin(legend_w))
        .x_label_area_size(x_area)
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(axes.x.range.clone(), axes.y.range.clone())?;
    let (x_ticks, y_ticks) = (axes.x.ticks(X_TICKS), axes.y.ticks(y_ticks));
    let x_format = TickFormat::new(&axes.x.range, x_ticks);
    let y_format = TickFormat::new(&axes.y.range, y_ticks);
    chart
        .configure_mesh()
        .x_labels(x_ticks)
        .y_labels(y_ticks)
        .x_label_formatter(&|v| axes.x.tick_label(x_format, *v))
        .y_label_formatter(&|v| axes.y.tick_label(y_format, *v))
        .x_desc(axes.x.label)
        .y_desc(axes.y.label)
        .label_style((FONT, TICK_PX))
        .axis_desc_style((FONT, AXIS_PX))
        .bold_line_style(GRID)
        .max_light_lines(0)
        .set_all_tick_mark_size(5)
        .axis_style(BLACK)
        .draw()?;

    let (x0, y0) = area.get_base_pixel();
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let (left, top, right, bottom) = (xs.start - x0, ys.start - y0, xs.end - x0, ys.end - y0);
    let style = TextStyle::from((FONT, TICK_PX));
    if let Some(m) = axes.y.multiplier() {
        let style = style.pos(Pos::new(HPos::Left, VPos::Bottom));
        area.draw(&Text::new(m, (left, top - 4), style))?;
    }
    if let Some(m) = axes.x.multiplier().filter(|_| axes.x_ticks) {
        let style = style.pos(Pos::new(HPos::Right, VPos::Bottom));
        area.draw(&Text::new(
            m,
            (right, bottom + X_LABEL_AREA as i32 - 4),
            style,
        ))?;
    }
    Ok(chart)
}

/// Draws each series' runs (`paths[i]` for `series[i]`, plot units) as lines, and runs of one
/// point as dots.
fn draw_series<'a, DB: Backend + 'a>(
    chart: &mut Chart<'a, DB>,
    series: &[Series],
    paths: &[Vec<Vec<(f64, f64)>>],
) -> Result<()> {
    for (i, (s, runs)) in series.iter().zip(paths).enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = color.stroke_width(LINE_WIDTH);
        let lines = runs.iter().filter(|r| r.len() > 1);
        if s.dashed {
            let dashes = lines.map(|r| DashedPathElement::new(r.iter().copied(), 10, 6, style));
            chart.draw_series(dashes)?;
        } else {
            // plotters miters thick bitmap lines; at a near-reversal (a one-sample spike) the
            // miter point flies off across the image, so such paths are cut at the spike.
            let (x, y) = (chart.x_range(), chart.y_range());
            let (w, h) = chart.plotting_area().dim_in_pixel();
            let px = (
                (x.end - x.start) / f64::from(w.max(1)),
                (y.end - y.start) / f64::from(h.max(1)),
            );
            let pieces: Vec<Vec<(f64, f64)>> =
                lines.flat_map(|r| split_at_reversals(r, px)).collect();
            if rasterized::<DB>() {
                // plotters fills a thick bitmap line as one polygon, and leaves a long, nearly
                // vertical one hollow and broken into dashes (the square's x = 10 side); a thin
                // line, drawn pixel by pixel, fills it. The SVG's strokes need no help.
                let thin = color.stroke_width(1);
                chart.draw_series(pieces.iter().map(|r| PathElement::new(r.clone(), thin)))?;
            }
            chart.draw_series(pieces.into_iter().map(|r| PathElement::new(r, style)))?;
        }
        let singles = runs.iter().filter(|r| r.len() == 1);
        chart.draw_series(singles.map(|r| Circle::new(r[0], 3, color.filled())))?;
    }
    Ok(())
}

/// Whether `DB` draws pixels (the PNG) rather than vector strokes (the SVG).
fn rasterized<DB>() -> bool {
    std::any::type_name::<DB>().contains("BitMapBackend")
}

/// `run` cut into paths that share their end points wherever the path turns back by more than
/// about 150° on screen (`px` = data units per pixel along x and y). Points closer than
/// [`MIN_STEP_PX`] to the last one kept are dropped first: the backend rounds to whole pixels,
/// so the direction of a shorter step is noise, which would cut a straight path into dashes,
/// or hide a spike two samples wide from the test so that its miter flies off the plot.
fn split_at_reversals(run: &[(f64, f64)], px: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let screen = |a: (f64, f64), b: (f64, f64)| ((b.0 - a.0) / px.0, (b.1 - a.1) / px.1);
    let mut kept = vec![run[0]];
    for &p in &run[1..] {
        let d = screen(*kept.last().expect("never empty"), p);
        if d.0.hypot(d.1) >= MIN_STEP_PX {
            kept.push(p);
        }
    }
    // The run ends where it ends: its last point replaces the kept one too close to it.
    let end = run[run.len() - 1];
    if kept[kept.len() - 1] != end {
        if kept.len() > 1 {
            let last = kept.len() - 1;
            kept[last] = end;
        } else {
            kept.push(end);
        }
    }
    let mut pieces = vec![vec![kept[0]]];
    let mut last_dir: Option<(f64, f64)> = None;
    for pair in kept.windows(2) {
        let d = screen(pair[0], pair[1]);
        let len = d.0.hypot(d.1);
        if len < 1e-9 {
            continue;
        }
        let dir = (d.0 / len, d.1 / len);
        if let Some(prev) = last_dir {
            if prev.0 * dir.0 + prev.1 * dir.1 < -0.87 {
                pieces.push(vec![pair[0]]);
            }
        }
        pieces.last_mut().expect("never empty").push(pair[1]);
        last_dir = Some(dir);
    }
    pieces.retain(|p| p.len() > 1);
    pieces
}

/// Width of a y label area that fits the widest tick label of any of `axes`, the rotated axis
/// label and the gaps plotters leaves.
pub(super) fn y_label_area<DB: Backend>(
    area: &DrawingArea<DB, Shift>,
    axes: &[&Axis],
    ticks: usize,
) -> Result<u32> {
    let style = TextStyle::from((FONT, TICK_PX));
    let mut widest = 0;
    for axis in axes {
        let ticks = axis.ticks(ticks);
        let format = TickFormat::new(&axis.range, ticks);
        for v in RangedCoordf64::from(axis.range.clone()).key_points(ticks) {
            let label = axis.tick_label(format, v);
            widest = widest.max(area.estimate_text_size(&label, &style)?.0);
        }
    }
    Ok(widest + AXIS_PX + 22)
}

#[cfg(test)]
mod tests {
    use super::split_at_reversals;

    #[test]
    fn a_spike_is_cut_and_a_smooth_path_is_not() {
        let spike = [(0.0, 0.0), (1.0, 0.0), (1.1, 100.0), (1.2, 0.0), (2.0, 0.0)];
        let pieces = split_at_reversals(&spike, (0.01, 0.1));
        assert_eq!(pieces.len(), 2);
        assert_eq!(pieces[0].last(), Some(&(1.1, 100.0)));
        assert_eq!(pieces[1][0], (1.1, 100.0));
        let smooth: Vec<(f64, f64)> = (0..100)
            .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
            .collect();
        assert_eq!(split_at_reversals(&smooth, (0.01, 0.01)).len(), 1);
    }

    /// A spike two samples wide, whose top step is less than a pixel, is cut at its top.
    #[test]
    fn a_two_sample_spike_is_cut() {
        let spike = [
            (0.0, 0.0),
            (1.0, 0.0),
            (1.01, 100.0),
            (1.02, 99.95),
            (1.03, 0.0),
        ];
        let pieces = split_at_reversals(&spike, (0.01, 0.1));
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        assert!(pieces[0].last().unwrap().1 > 99.0);
        assert_eq!(pieces[0].last(), pieces[1].first());
    }

    /// A straight path of sub-pixel steps with sub-pixel jitter across it stays one piece and
    /// keeps its end points.
    #[test]
    fn a_straight_path_of_tiny_noisy_steps_is_not_cut() {
        let path: Vec<(f64, f64)> = (0..1000)
            .map(|i| (10.0 + 1e-4 * f64::from(i % 3) - 1e-4, 0.001 * f64::from(i)))
            .collect();
        let pieces = split_at_reversals(&path, (0.02, 0.02));
        assert_eq!(pieces.len(), 1);
        assert_eq!(pieces[0][0], path[0]);
        assert_eq!(pieces[0].last(), path.last());
    }
}
