//! Figures for people to look at: line charts, stacked panels, heat maps and scatter plots.
//!
//! Every function writes `<stem>.png` (1000 × 700 px) and a matching `<stem>.svg` into a
//! directory, both atomically. The look follows MATLAB's defaults: a boxed white plot with a
//! light grid, tick labels and axis labels outside, a legend in whichever corner hides the least
//! data, and a fixed ten-colour palette (matplotlib's tab10). Non-finite values are skipped (a
//! line breaks there); empty or constant data still gives a readable, if empty, figure.
//!
//! Text uses DejaVu Sans, embedded in the binary (`assets/`), so no system fonts are needed.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{Context, Result, ensure};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, FontTransform, register_font};

use crate::atomic;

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

/// A single set of axes with any number of curves.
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
}

/// One panel of a [`Panels`] figure.
pub struct Panel<'a> {
    /// Vertical axis label of this panel.
    pub y_label: &'a str,
    /// The curves of this panel, coloured in order from the palette.
    pub series: Vec<Series<'a>>,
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
    /// Cell centres along x, increasing.
    pub xs: &'a [f64],
    /// Cell centres along y, increasing.
    pub ys: &'a [f64],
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
    for (name, grid) in [("x", map.xs), ("y", map.ys)] {
        ensure!(
            grid.iter().all(|v| usable(*v)) && grid.windows(2).all(|w| w[0] < w[1]),
            "heat map '{}': the {name} grid must be finite and strictly increasing",
            map.title
        );
    }
    save(dir, stem, map)
}

/// Writes `dir/<stem>.png` and `dir/<stem>.svg` with a scatter plot.
pub fn scatter(dir: &Path, stem: &str, scatter: &Scatter) -> Result<()> {
    save(dir, stem, scatter)
}

const SIZE: (u32, u32) = (1000, 700);
const FONT: &str = "sans-serif";
const TITLE_PX: u32 = 26;
const AXIS_PX: u32 = 20;
const TICK_PX: u32 = 16;
const LEGEND_PX: u32 = 16;
const MARGIN: u32 = 12;
/// Room for the last x tick label, which is centred on the right edge of the plot.
const MARGIN_RIGHT: u32 = 30;
const X_LABEL_AREA: u32 = 60;
/// Width of the colour bar with its ticks and label, and of the part holding ticks and label.
const COLORBAR_W: u32 = 135;
const COLORBAR_LABEL_AREA: u32 = 100;
const LINE_WIDTH: u32 = 2;
/// At most this many x tick labels.
const X_TICKS: usize = 10;
/// At most this many y tick labels on a full-size plot, and on each of stacked panels.
const Y_TICKS: usize = 8;
const PANEL_Y_TICKS: usize = 4;
const GRID: RGBColor = RGBColor(220, 220, 220);
const FAILED_GREY: RGBColor = RGBColor(190, 190, 190);
/// matplotlib's tab10.
const PALETTE: [RGBColor; 10] = [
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
/// Larger values are skipped like infinities: a span between them could overflow, and
/// plotters' tick search never ends on an infinite span.
const MAX_ABS: f64 = 1e300;

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A plotters backend whose errors can become `anyhow` errors.
trait Backend: DrawingBackend<ErrorType: 'static> {}

impl<DB: DrawingBackend<ErrorType: 'static>> Backend for DB {}

/// A figure that can be drawn on any backend; [`save`] draws it twice, as SVG and as PNG.
trait Figure {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

fn save(dir: &Path, stem: &str, figure: &impl Figure) -> Result<()> {
    register_embedded_font()?;

    let svg_path = dir.join(format!("{stem}.svg"));
    let mut svg = String::new();
    let render = |svg: &mut String| -> Result<()> {
        let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        Ok(root.present()?)
    };
    render(&mut svg).with_context(|| format!("cannot draw {}", svg_path.display()))?;
    atomic::write_bytes_atomic(&svg_path, svg.as_bytes())?;

    // plotters encodes a PNG only into a file it opens itself, picking the format from the
    // extension; the temporary path keeps it.
    atomic::write_atomic_via_path(&dir.join(format!("{stem}.png")), |tmp| {
        let root = BitMapBackend::new(tmp, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root)?;
        root.present()?;
        Ok(())
    })
}

fn register_embedded_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        let bytes = include_bytes!("../assets/DejaVuSans.ttf");
        register_font(FONT, FontStyle::Normal, bytes).is_ok()
    });
    ensure!(ok, "the embedded font DejaVuSans.ttf could not be loaded");
    Ok(())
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

/// Draws `title` centred at the top of `root` and returns the area below it.
fn titled<DB: Backend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>> {
    // plotters draws ab_glyph text about a quarter of its size above its layout box: without
    // the extra margin, capitals touch the top edge of the PNG.
    let area = root.margin(8, 0, 0, 0);
    if title.is_empty() {
        Ok(area)
    } else {
        Ok(area.titled(title, (FONT, TITLE_PX))?)
    }
}

impl Figure for LineChart<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let mut paths: Vec<_> = self.series.iter().map(|s| finite_runs(s.x, s.y)).collect();
        let x = padded_range(paths.iter().flatten().flatten().map(|p| p.0));
        let y = padded_range(paths.iter().flatten().flatten().map(|p| p.1));
        let (x, y) = if self.equal_aspect {
            // Tick labels of the unwidened y range estimate the width of the plot.
            let y_area = y_label_area(&area, &[&Axis::new("", y.clone())], Y_TICKS)?;
            let (w, h) = area.dim_in_pixel();
            let plot_w = w.saturating_sub(MARGIN + MARGIN_RIGHT + y_area).max(1);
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
        let mut chart = build_axes(&area, &axes, y_area, Y_TICKS)?;
        draw_series(&mut chart, &self.series, &paths)?;
        finish(
            &mut chart,
            &axes,
            &legend_labels(&self.series),
            &paths.concat(),
        )
    }
}

impl Figure for Panels<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let empty = [Panel {
            y_label: "",
            series: Vec::new(),
        }];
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
                let y = padded_range(runs.iter().flatten().flatten().map(|p| p.1));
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
        for (axes, runs) in all_axes.iter().zip(&mut paths) {
            axes.rescale(runs.iter_mut().flatten().flatten());
        }
        // One width for all y label areas keeps the panels aligned.
        let ys: Vec<&Axis> = all_axes.iter().map(|a| &a.y).collect();
        let y_area = y_label_area(&area, &ys, PANEL_Y_TICKS)?;

        // Equal plot heights: the bottom panel also holds the shared x axis labels.
        let n = panels.len() as u32;
        let panel_h = area.dim_in_pixel().1.saturating_sub(X_LABEL_AREA) / n;
        let breaks: Vec<u32> = (1..n).map(|k| k * panel_h).collect();
        let areas = area.split_by_breakpoints([] as [u32; 0], &breaks);
        for (((panel, sub), axes), runs) in panels.iter().zip(&areas).zip(&all_axes).zip(&paths) {
            let mut chart = build_axes(sub, axes, y_area, PANEL_Y_TICKS)?;
            draw_series(&mut chart, &panel.series, runs)?;
            finish(
                &mut chart,
                axes,
                &legend_labels(&panel.series),
                &runs.concat(),
            )?;
        }
        Ok(())
    }
}

impl Figure for Scatter<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let usable_point = |p: &&(f64, f64)| usable(p.0) && usable(p.1);
        let mut ok: Vec<_> = self.points.iter().filter(usable_point).copied().collect();
        let mut failed: Vec<_> = self.failed.iter().filter(usable_point).copied().collect();
        let x = padded_range(ok.iter().chain(&failed).map(|p| p.0));
        let y = padded_range(ok.iter().chain(&failed).map(|p| p.1));
        let axes = Axes {
            x: Axis::new(self.x_label, x),
            y: Axis::new(self.y_label, y),
            x_ticks: true,
        };
        axes.rescale(ok.iter_mut().chain(&mut failed));
        let y_area = y_label_area(&area, &[&axes.y], Y_TICKS)?;
        let mut chart = build_axes(&area, &axes, y_area, Y_TICKS)?;

        // A legend only when there is something to tell apart.
        let mut legend = Vec::new();
        let blue = PALETTE[0].filled();
        let dots = chart.draw_series(ok.iter().map(|&p| Circle::new(p, 4, blue)))?;
        if !failed.is_empty() && !ok.is_empty() {
            dots.label("succeeded")
                .legend(move |c| Circle::new(c, 4, blue));
            legend.push("succeeded");
        }
        let red = PALETTE[3].stroke_width(LINE_WIDTH);
        let crosses = chart.draw_series(failed.iter().map(|&p| Cross::new(p, 6, red)))?;
        if !failed.is_empty() {
            crosses
                .label("failed")
                .legend(move |c| Cross::new(c, 6, red));
            legend.push("failed");
        }
        let singles: Vec<_> = ok.iter().chain(&failed).map(|&p| vec![p]).collect();
        finish(&mut chart, &axes, &legend, &singles)
    }
}

impl Figure for Heatmap<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let (x_edges, y_edges) = (cell_edges(self.xs), cell_edges(self.ys));
        let span = |e: &[f64]| e.first().zip(e.last()).map_or(0.0..1.0, |(a, b)| *a..*b);
        let axes = Axes {
            x: Axis::new(self.x_label, span(&x_edges)),
            y: Axis::new(self.y_label, span(&y_edges)),
            x_ticks: true,
        };
        let finite = || self.values.iter().flatten().copied().filter(|v| usable(*v));
        // The colour scale ends at the extreme values, unless they are equal.
        let c = match (finite().reduce(f64::min), finite().reduce(f64::max)) {
            (Some(lo), Some(hi)) if lo < hi => lo..hi,
            _ => padded_range(finite()),
        };

        let (main, bar) = area.split_horizontally(area.dim_in_pixel().0.saturating_sub(COLORBAR_W));
        let y_area = y_label_area(&main, &[&axes.y], Y_TICKS)?;
        let mut chart = build_axes(&main, &axes, y_area, Y_TICKS)?;
        let cells = self
            .values
            .iter()
            .enumerate()
            .flat_map(|(iy, row)| row.iter().enumerate().map(move |(ix, &v)| (ix, iy, v)));
        chart.draw_series(cells.map(|(ix, iy, v)| {
            let color = if usable(v) {
                viridis((v - c.start) / (c.end - c.start))
            } else {
                FAILED_GREY
            };
            let lower = axes.point((x_edges[ix], y_edges[iy]));
            let upper = axes.point((x_edges[ix + 1], y_edges[iy + 1]));
            Rectangle::new([lower, upper], color.filled())
        }))?;
        finish(&mut chart, &axes, &[], &[])?;
        let any_failed = self.values.iter().flatten().any(|v| !usable(*v));
        colorbar(&bar, &Axis::new(self.colorbar_label, c), any_failed)
    }
}

/// A vertical colour bar over `c` with ticks and label on its right, aligned with the plot to
/// its left, and a grey "failed" swatch under it if some cells failed.
fn colorbar<DB: Backend>(area: &DrawingArea<DB, Shift>, c: &Axis, any_failed: bool) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_left(0)
        .margin_right(0)
        .x_label_area_size(X_LABEL_AREA)
        .right_y_label_area_size(COLORBAR_LABEL_AREA)
        .build_cartesian_2d(0.0..1.0, c.range.clone())?;
    let format = TickFormat::new(&c.range, Y_TICKS);
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        // plotters scales tick marks with the plot, which leaves a thin bar almost none.
        .set_tick_mark_size(LabelAreaPosition::Right, 5)
        .y_labels(Y_TICKS)
        .y_label_formatter(&|v| format.label(*v))
        .label_style((FONT, TICK_PX))
        .draw()?;
    const STEPS: usize = 128;
    let (lo, step) = (c.range.start, (c.range.end - c.range.start) / STEPS as f64);
    chart.draw_series((0..STEPS).map(|i| {
        let color = viridis((i as f64 + 0.5) / STEPS as f64);
        let (y0, y1) = (lo + i as f64 * step, lo + (i + 1) as f64 * step);
        Rectangle::new([(0.0, y0), (1.0, y1)], color.filled())
    }))?;
    chart.draw_series([Rectangle::new(
        [(0.0, c.range.start), (1.0, c.range.end)],
        BLACK,
    )])?;

    // plotters would draw a right-hand axis label rotated the other way, and past the edge.
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from((FONT, AXIS_PX))
        .transform(FontTransform::Rotate270)
        .pos(Pos::new(HPos::Center, VPos::Top));
    let middle = (MARGIN + h.saturating_sub(2 * MARGIN + X_LABEL_AREA) / 2) as i32;
    area.draw(&Text::new(
        c.label,
        (w as i32 - AXIS_PX as i32 - 6, middle),
        style,
    ))?;
    if let Some(m) = c.multiplier() {
        let style = TextStyle::from((FONT, TICK_PX)).pos(Pos::new(HPos::Left, VPos::Bottom));
        area.draw(&Text::new(m, (0, MARGIN as i32 - 4), style))?;
    }
    if any_failed {
        // Under the bar, in the band that holds the x tick labels of the heat map.
        let y = h.saturating_sub(MARGIN + X_LABEL_AREA) as i32 + 30;
        let swatch = [(0, y - 8), (16, y + 8)];
        area.draw(&Rectangle::new(swatch, FAILED_GREY.filled()))?;
        let style = TextStyle::from((FONT, LEGEND_PX)).pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new("failed", (22, y), style))?;
    }
    Ok(())
}

/// One axis as plotted: the data divided by `10^exponent`, like matplotlib's multiplier. Besides
/// short labels, this keeps plotters' tick search away from tiny spans, which it treats as a
/// single point (below `f64::EPSILON`).
#[derive(Clone)]
struct Axis<'s> {
    label: &'s str,
    /// The range shown, in units of `10^exponent`.
    range: Range<f64>,
    exponent: i32,
}

impl<'s> Axis<'s> {
    /// An axis over `range` (data units) with its own exponent.
    fn new(label: &'s str, range: Range<f64>) -> Axis<'s> {
        let exponent = exponent_of(&range);
        Axis::with_exponent(label, range, exponent)
    }

    fn with_exponent(label: &'s str, range: Range<f64>, exponent: i32) -> Axis<'s> {
        let unit = 10f64.powi(exponent);
        Axis {
            label,
            range: range.start / unit..range.end / unit,
            exponent,
        }
    }

    fn scale(&self, v: f64) -> f64 {
        v / 10f64.powi(self.exponent)
    }

    /// The power of ten the labels are divided by, as MATLAB shows it (`×10⁻⁵`).
    fn multiplier(&self) -> Option<String> {
        const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
        let digit = |c: char| c.to_digit(10).map_or('⁻', |d| SUPERSCRIPT[d as usize]);
        let exponent = self.exponent.to_string();
        (self.exponent != 0).then(|| "×10".chars().chain(exponent.chars().map(digit)).collect())
    }
}

/// Zero for magnitudes in `[1e-3, 1e5)`, otherwise the magnitude's power of ten.
fn exponent_of(range: &Range<f64>) -> i32 {
    let magnitude = range.start.abs().max(range.end.abs());
    if (1e-3..1e5).contains(&magnitude) {
        0
    } else {
        magnitude.log10().floor() as i32
    }
}

/// What one set of axes shows.
struct Axes<'s> {
    x: Axis<'s>,
    y: Axis<'s>,
    /// Tick labels under the x axis (off for all but the bottom panel).
    x_ticks: bool,
}

impl Axes<'_> {
    /// A data point in plot units.
    fn point(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (self.x.scale(x), self.y.scale(y))
    }

    /// Converts `points` from data to plot units.
    fn rescale<'p>(&self, points: impl IntoIterator<Item = &'p mut (f64, f64)>) {
        for p in points {
            *p = self.point(*p);
        }
    }
}

fn build_axes<'a, DB: Backend>(
    area: &'a DrawingArea<DB, Shift>,
    axes: &Axes,
    y_label_area: u32,
    y_ticks: usize,
) -> Result<Chart<'a, DB>> {
    let x_area = if axes.x_ticks { X_LABEL_AREA } else { 0 };
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(x_area)
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(axes.x.range.clone(), axes.y.range.clone())?;
    let x_format = TickFormat::new(&axes.x.range, X_TICKS);
    let y_format = TickFormat::new(&axes.y.range, y_ticks);
    chart
        .configure_mesh()
        .x_labels(X_TICKS)
        .y_labels(y_ticks)
        .x_label_formatter(&|v| x_format.label(*v))
        .y_label_formatter(&|v| y_format.label(*v))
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
            let anno = chart.draw_series(dashes)?;
            if !s.label.is_empty() {
                anno.label(s.label).legend(move |(x, y)| {
                    DashedPathElement::new([(x, y), (x + 24, y)], 10, 6, style)
                });
            }
        } else {
            let anno = chart.draw_series(lines.map(|r| PathElement::new(r.clone(), style)))?;
            if !s.label.is_empty() {
                anno.label(s.label)
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], style));
            }
        }
        let singles = runs.iter().filter(|r| r.len() == 1);
        chart.draw_series(singles.map(|r| Circle::new(r[0], 3, color.filled())))?;
    }
    Ok(())
}

/// Frames the plot (MATLAB's "box on") and draws the legend with the `legend` entries where it
/// hides the least of `paths` (plot units).
fn finish<'a, DB: Backend + 'a>(
    chart: &mut Chart<'a, DB>,
    axes: &Axes,
    legend: &[&str],
    paths: &[Vec<(f64, f64)>],
) -> Result<()> {
    let (x, y) = (&axes.x.range, &axes.y.range);
    chart.draw_series([Rectangle::new([(x.start, y.start), (x.end, y.end)], BLACK)])?;
    if legend.is_empty() {
        return Ok(());
    }
    let font = TextStyle::from((FONT, LEGEND_PX));
    let plot = chart.plotting_area();
    let mut text_w = 0;
    for label in legend {
        text_w = text_w.max(plot.estimate_text_size(label, &font)?.0);
    }
    // The box plotters draws: a 30 px sample, 10 px margins, lines 1.25 font sizes apart, 5 px
    // from the plot's edges.
    let box_w = f64::from(text_w + 30 + 2 * 10 + 5);
    let box_h = legend.len() as f64 * 1.25 * f64::from(LEGEND_PX) + f64::from(2 * 10 + 5);
    let (w, h) = plot.dim_in_pixel();
    let size = (box_w / f64::from(w.max(1)), box_h / f64::from(h.max(1)));
    chart
        .configure_series_labels()
        .position(legend_corner(paths, x, y, size))
        .label_font(font)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.6))
        .draw()?;
    Ok(())
}

fn legend_labels<'a>(series: &[Series<'a>]) -> Vec<&'a str> {
    series
        .iter()
        .map(|s| s.label)
        .filter(|l| !l.is_empty())
        .collect()
}

/// False for NaN, infinities and values too large to plot.
fn usable(v: f64) -> bool {
    v.abs() <= MAX_ABS
}

/// The runs of consecutive usable points; an unusable value breaks the line, as in MATLAB.
fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if usable(a) && usable(b) {
            run.push((a, b));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// The range of the usable `values` with 5 % of its span added on each side. A constant `v`
/// (to 12 digits) gets `v ± 10 %`, or `± 1` at zero, and no usable value at all gives `0..1`.
fn padded_range(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values
        .filter(|v| usable(*v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return 0.0..1.0;
    }
    let span = hi - lo;
    if !span.is_normal() || span <= 1e-12 * lo.abs().max(hi.abs()) {
        let mid = lo / 2.0 + hi / 2.0;
        let pad = 0.1 * mid.abs();
        let pad = if pad.is_normal() { pad } else { 1.0 };
        return mid - pad..mid + pad;
    }
    lo - 0.05 * span..hi + 0.05 * span
}

/// Widens the narrower of `x` and `y` about its centre so that a unit spans as many pixels on
/// both axes of a `w × h` px plot.
fn equal_scale(x: Range<f64>, y: Range<f64>, (w, h): (u32, u32)) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(w), f64::from(h));
    let per_px = ((x.end - x.start) / w).max((y.end - y.start) / h);
    let widen = |r: Range<f64>, px: f64| {
        let (mid, half) = (r.start / 2.0 + r.end / 2.0, per_px * px / 2.0);
        mid - half..mid + half
    };
    (widen(x, w), widen(y, h))
}

/// Tick labels for an axis over `range` (plot units) with at most `ticks` labels, at the
/// positions plotters picks. As in matplotlib, every label has the same number of decimals,
/// the fewest that show all of them exactly.
#[derive(Clone, Copy)]
struct TickFormat {
    decimals: usize,
    /// Ticks closer to zero than this are zero: plotters may place one at 1e-17.
    zero: f64,
}

impl TickFormat {
    fn new(range: &Range<f64>, ticks: usize) -> TickFormat {
        let points = RangedCoordf64::from(range.clone()).key_points(ticks);
        let step = points
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(range.end - range.start, f64::min);
        let format = TickFormat {
            decimals: 12,
            zero: step * 1e-6,
        };
        let exact = |f: TickFormat, p: f64| {
            let shown: Option<f64> = f.label(p).parse().ok();
            shown.is_some_and(|q| (q - p).abs() <= step * 1e-3)
        };
        let decimals = (0..12).find(|&decimals| {
            points
                .iter()
                .all(|&p| exact(TickFormat { decimals, ..format }, p))
        });
        TickFormat {
            decimals: decimals.unwrap_or(12),
            ..format
        }
    }

    fn label(self, v: f64) -> String {
        let v = if v.abs() < self.zero { 0.0 } else { v };
        format!("{v:.*}", self.decimals)
    }
}

/// Width of a y label area that fits the widest tick label of any of `axes`, the rotated axis
/// label and the gaps plotters leaves.
fn y_label_area<DB: Backend>(
    area: &DrawingArea<DB, Shift>,
    axes: &[&Axis],
    ticks: usize,
) -> Result<u32> {
    let style = TextStyle::from((FONT, TICK_PX));
    let mut widest = 0;
    for axis in axes {
        let format = TickFormat::new(&axis.range, ticks);
        for v in RangedCoordf64::from(axis.range.clone()).key_points(ticks) {
            widest = widest.max(area.estimate_text_size(&format.label(v), &style)?.0);
        }
    }
    Ok(widest + AXIS_PX + 22)
}

/// Cell boundaries around increasing cell centres: the midpoints, and half a spacing beyond the
/// first and last centre.
fn cell_edges(centres: &[f64]) -> Vec<f64> {
    match centres {
        [] => Vec::new(),
        [c] => {
            let r = padded_range(std::iter::once(*c));
            vec![r.start, r.end]
        }
        _ => {
            let n = centres.len();
            let mut edges = vec![centres[0] - (centres[1] - centres[0]) / 2.0];
            edges.extend(centres.windows(2).map(|w| w[0] / 2.0 + w[1] / 2.0));
            edges.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
            edges
        }
    }
}

/// matplotlib's viridis at `t` in `[0, 1]`, interpolated between nine samples.
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (72, 40, 120),
        (62, 73, 137),
        (49, 104, 142),
        (38, 130, 142),
        (31, 158, 137),
        (53, 183, 121),
        (110, 206, 88),
        (253, 231, 37),
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * 8.0;
    let i = (t.floor() as usize).min(7);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let ((r0, g0, b0), (r1, g1, b1)) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(r0, r1), mix(g0, g1), mix(b0, b1))
}

/// The corner of the plot `x × y` where a legend of `size` (fractions of the plot's width and
/// height) covers the fewest segments and points of `paths`; ties go to upper right, upper
/// left, lower right, lower left.
fn legend_corner(
    paths: &[Vec<(f64, f64)>],
    x: &Range<f64>,
    y: &Range<f64>,
    (w, h): (f64, f64),
) -> SeriesLabelPosition {
    use SeriesLabelPosition::{LowerLeft, LowerRight, UpperLeft, UpperRight};
    let frac = |(px, py): (f64, f64)| {
        (
            (px - x.start) / (x.end - x.start),
            (py - y.start) / (y.end - y.start),
        )
    };
    let hidden = |x0: f64, y0: f64| -> usize {
        let boxed = (x0, y0, x0 + w, y0 + h);
        let hits = |path: &Vec<(f64, f64)>| match path.as_slice() {
            [p] => usize::from(segment_hits(frac(*p), frac(*p), boxed)),
            _ => path
                .windows(2)
                .filter(|s| segment_hits(frac(s[0]), frac(s[1]), boxed))
                .count(),
        };
        paths.iter().map(hits).sum()
    };
    let corners = [
        (UpperRight, 1.0 - w, 1.0 - h),
        (UpperLeft, 0.0, 1.0 - h),
        (LowerRight, 1.0 - w, 0.0),
        (LowerLeft, 0.0, 0.0),
    ];
    corners
        .into_iter()
        .min_by_key(|&(_, x0, y0)| hidden(x0, y0))
        .map_or(UpperRight, |(corner, _, _)| corner)
}

/// Whether the segment `a`–`b` meets the box `(x0, y0, x1, y1)` (Liang–Barsky clipping).
fn segment_hits(a: (f64, f64), b: (f64, f64), (x0, y0, x1, y1): (f64, f64, f64, f64)) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    t0 <= t1
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;
    use std::path::PathBuf;

    /// A fresh, empty directory under the system temp directory, removed on drop.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(name: &str) -> TempDir {
            let dir =
                std::env::temp_dir().join(format!("mobman-plot-{name}-{}", std::process::id()));
            let _ = fs::remove_dir_all(&dir);
            fs::create_dir_all(&dir).unwrap();
            TempDir(dir)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    /// Both files exist and look like what they claim to be, and nothing else is left.
    fn assert_written(dir: &TempDir, stem: &str) {
        let png = fs::read(dir.0.join(format!("{stem}.png"))).unwrap();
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
        let svg = fs::read_to_string(dir.0.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg"
        );
        let mut names: Vec<_> = fs::read_dir(&dir.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n.contains(stem))
            .collect();
        names.sort();
        assert_eq!(names, [format!("{stem}.png"), format!("{stem}.svg")]);
    }

    fn series<'a>(label: &'a str, x: &'a [f64], y: &'a [f64]) -> Series<'a> {
        Series {
            label,
            x,
            y,
            dashed: false,
        }
    }

    fn chart<'a>(series: Vec<Series<'a>>) -> LineChart<'a> {
        LineChart {
            title: "Title",
            x_label: "t [s]",
            y_label: "q [rad]",
            series,
            equal_aspect: false,
        }
    }

    #[test]
    fn line_chart_writes_png_and_svg_with_labels_and_legend() {
        let dir = TempDir::new("line");
        let t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.05).collect();
        let q: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let qd: Vec<f64> = t.iter().map(|t| t.cos()).collect();
        let mut desired = series("q desired", &t, &qd);
        desired.dashed = true;
        line_chart(&dir.0, "q", &chart(vec![series("q", &t, &q), desired])).unwrap();
        assert_written(&dir, "q");
        let svg = fs::read_to_string(dir.0.join("q.svg")).unwrap();
        for text in ["Title", "t [s]", "q [rad]", "q desired"] {
            assert!(svg.contains(text), "{text} missing from the SVG");
        }
        // The first two palette colours, and many dashes for the dashed series.
        assert!(svg.contains("#1F77B4") && svg.contains("#FF7F0E"));
        assert!(svg.matches("#FF7F0E").count() > 20);
    }

    #[test]
    fn degenerate_series_give_files_without_panicking() {
        let dir = TempDir::new("degenerate");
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
            line_chart(&dir.0, stem, &chart(vec![series(stem, x, y)])).unwrap();
            assert_written(&dir, stem);
            let mut path = chart(vec![series(stem, x, y)]);
            path.equal_aspect = true;
            let stem = format!("{stem}-path");
            line_chart(&dir.0, &stem, &path).unwrap();
            assert_written(&dir, &stem);
        }
        line_chart(&dir.0, "none", &chart(Vec::new())).unwrap();
        assert_written(&dir, "none");
    }

    #[test]
    fn mismatched_series_lengths_are_an_error() {
        let dir = TempDir::new("mismatch");
        let err = line_chart(
            &dir.0,
            "bad",
            &chart(vec![series("q", &[1.0, 2.0], &[1.0])]),
        );
        assert!(format!("{:#}", err.unwrap_err()).contains("2 x values but 1 y values"));
        assert_eq!(fs::read_dir(&dir.0).unwrap().count(), 0);
    }

    #[test]
    fn panels_write_files_also_when_degenerate() {
        let dir = TempDir::new("panels");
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
            series: vec![series("e", &t, &e[j])],
        };
        let five = Panels {
            title: "Errors",
            x_label: "t [s]",
            panels: (0..5).map(panel).collect(),
        };
        panels(&dir.0, "five", &five).unwrap();
        assert_written(&dir, "five");

        let odd = vec![
            Panel {
                y_label: "empty",
                series: Vec::new(),
            },
            Panel {
                y_label: "point",
                series: vec![series("", &[1.0], &[f64::NAN])],
            },
        ];
        panels(
            &dir.0,
            "odd",
            &Panels {
                title: "",
                x_label: "",
                panels: odd,
            },
        )
        .unwrap();
        assert_written(&dir, "odd");
        panels(
            &dir.0,
            "none",
            &Panels {
                title: "None",
                x_label: "t",
                panels: Vec::new(),
            },
        )
        .unwrap();
        assert_written(&dir, "none");
    }

    #[test]
    fn heatmap_writes_files_and_checks_its_grid() {
        let dir = TempDir::new("heatmap");
        let xs = [1.0, 2.0, 4.0];
        let ys = [0.1, 0.2];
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
        heatmap(&dir.0, "map", &map(&xs, &ys, &values)).unwrap();
        assert_written(&dir, "map");
        assert!(
            fs::read_to_string(dir.0.join("map.svg"))
                .unwrap()
                .contains("failed")
        );

        let all_failed = vec![vec![f64::NAN; 3]; 2];
        heatmap(&dir.0, "failed", &map(&xs, &ys, &all_failed)).unwrap();
        assert_written(&dir, "failed");
        let one = [vec![1e-9]];
        heatmap(&dir.0, "cell", &map(&[5.0], &[0.0], &one)).unwrap();
        assert_written(&dir, "cell");
        heatmap(&dir.0, "empty", &map(&[], &[], &[])).unwrap();
        assert_written(&dir, "empty");

        assert!(heatmap(&dir.0, "short", &map(&xs, &ys, &values[..1])).is_err());
        assert!(heatmap(&dir.0, "unsorted", &map(&[2.0, 1.0, 3.0], &ys, &values)).is_err());
    }

    #[test]
    fn scatter_writes_files_for_any_mix_of_points() {
        let dir = TempDir::new("scatter");
        let ok = [(1.0, 2.0), (2.0, 3.0), (f64::NAN, 1.0)];
        let failed = [(1.5, 2.5)];
        let plot = |points, failed| Scatter {
            title: "Sweep",
            x_label: "m",
            y_label: "t",
            points,
            failed,
        };
        scatter(&dir.0, "both", &plot(&ok, &failed)).unwrap();
        assert_written(&dir, "both");
        let svg = fs::read_to_string(dir.0.join("both.svg")).unwrap();
        assert!(svg.contains("succeeded") && svg.contains("failed"));
        scatter(&dir.0, "failed", &plot(&[], &failed)).unwrap();
        assert_written(&dir, "failed");
        scatter(&dir.0, "none", &plot(&[], &[])).unwrap();
        assert_written(&dir, "none");
    }

    #[test]
    fn ranges_are_padded_and_never_empty() {
        assert_eq!(padded_range([0.0, 10.0].into_iter()), -0.5..10.5);
        assert_eq!(padded_range([2.0, 2.0].into_iter()), 1.8..2.2);
        assert_eq!(padded_range([0.0].into_iter()), -1.0..1.0);
        assert_eq!(
            padded_range([f64::NAN, f64::INFINITY].into_iter()),
            0.0..1.0
        );
        assert_eq!(padded_range([1.0, f64::NAN, 3.0].into_iter()), 0.9..3.1);
        let r = padded_range([-1e300, 1e300].into_iter());
        assert!(r.start.is_finite() && r.end.is_finite() && r.start < r.end);
    }

    #[test]
    fn non_finite_values_break_lines() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [0.0, 1.0, f64::NAN, 3.0, f64::INFINITY, 5.0];
        assert_eq!(
            finite_runs(&x, &y),
            [
                vec![(0.0, 0.0), (1.0, 1.0)],
                vec![(3.0, 3.0)],
                vec![(5.0, 5.0)]
            ]
        );
    }

    #[test]
    fn tick_labels_share_their_decimals_and_scale_small_numbers() {
        let labels = |range: Range<f64>, ticks| {
            let format = TickFormat::new(&range, ticks);
            RangedCoordf64::from(range)
                .key_points(ticks)
                .into_iter()
                .map(|v| format.label(v))
                .collect::<Vec<_>>()
        };
        assert_eq!(labels(-1.1..1.1, 5), ["-1.0", "-0.5", "0.0", "0.5", "1.0"]);
        assert_eq!(labels(-0.5..10.5, 10), ["0", "2", "4", "6", "8", "10"]);
        let axis = Axis::new("e", -7e-5..3e-5);
        assert_eq!(axis.multiplier().as_deref(), Some("×10⁻⁵"));
        assert!((axis.range.start + 7.0).abs() < 1e-12 && (axis.range.end - 3.0).abs() < 1e-12);
        assert_eq!(
            Axis::new("x", 0.0..2e6).multiplier().as_deref(),
            Some("×10⁶")
        );
        assert_eq!(Axis::new("x", -1.0..1.0).multiplier(), None);
    }

    #[test]
    fn equal_scale_gives_both_axes_the_same_units_per_pixel() {
        let (x, y) = equal_scale(0.0..4.0, 0.0..1.0, (800, 400));
        assert_eq!(x, 0.0..4.0);
        assert_eq!(y, -0.5..1.5);
        let (x, y) = equal_scale(0.0..1.0, 0.0..4.0, (800, 400));
        assert_eq!((x, y), (-3.5..4.5, 0.0..4.0));
    }

    #[test]
    fn legend_goes_to_the_emptiest_corner() {
        let (x, y) = (0.0..1.0, 0.0..1.0);
        // A line along the top: the legend goes below it, to the lower right.
        let top = vec![vec![(0.0, 0.95), (1.0, 0.95)]];
        assert!(matches!(
            legend_corner(&top, &x, &y, (0.3, 0.2)),
            SeriesLabelPosition::LowerRight
        ));
        // A rising diagonal hides under the upper right and lower left corners.
        let diagonal = vec![vec![(0.0, 0.0), (1.0, 1.0)]];
        assert!(matches!(
            legend_corner(&diagonal, &x, &y, (0.3, 0.2)),
            SeriesLabelPosition::UpperLeft
        ));
        assert!(matches!(
            legend_corner(&[], &x, &y, (0.3, 0.2)),
            SeriesLabelPosition::UpperRight
        ));
    }

    #[test]
    fn segments_and_boxes() {
        let unit = (0.0, 0.0, 1.0, 1.0);
        assert!(segment_hits((-1.0, 0.5), (2.0, 0.5), unit));
        assert!(segment_hits((0.5, 0.5), (0.5, 0.5), unit));
        assert!(!segment_hits((2.0, 2.0), (2.0, 2.0), unit));
        assert!(!segment_hits((-1.0, 1.5), (2.0, 1.5), unit));
        assert!(!segment_hits((1.5, -1.0), (3.0, 0.5), unit));
    }

    #[test]
    fn cells_are_bounded_halfway_between_centres() {
        assert_eq!(cell_edges(&[1.0, 2.0, 4.0]), [0.5, 1.5, 3.0, 5.0]);
        assert_eq!(cell_edges(&[2.0]), [1.8, 2.2]);
        assert!(cell_edges(&[]).is_empty());
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }
}
