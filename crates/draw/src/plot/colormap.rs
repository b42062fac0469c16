//! Heat maps: coloured cells over a grid in matplotlib's viridis (plotters' `ViridisRGB`), and
//! the colour bar beside them.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontTransform;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::Heatmap;
use super::axis::{Axes, Axis, TickFormat, padded_range, usable};
use super::draw::{
    AXIS_PX, LEGEND_PX, MARGIN, TICK_PX, X_LABEL_AREA, Y_TICKS, build_axes, titled, y_label_area,
};
use super::legend::finish;
use super::save::{Backend, FONT, Figure};

/// Width of the colour bar with its ticks and label, and of the part holding ticks and label.
const COLORBAR_W: u32 = 135;
const COLORBAR_LABEL_AREA: u32 = 100;
const FAILED_GREY: RGBColor = RGBColor(190, 190, 190);

impl Figure for Heatmap<'_> {
    fn draw<DB: Backend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let area = titled(root, self.title)?;
        let axes = Axes {
            x: Axis::cells(self.x_label, self.xs),
            y: Axis::cells(self.y_label, self.ys),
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
        let mut chart = build_axes(&main, &axes, y_area, 0, Y_TICKS)?;
        let cells = self
            .values
            .iter()
            .enumerate()
            .flat_map(|(iy, row)| row.iter().enumerate().map(move |(ix, &v)| (ix, iy, v)));
        chart.draw_series(cells.map(|(ix, iy, v)| {
            let color = if usable(v) {
                ViridisRGB.get_color_normalized(v, c.start, c.end)
            } else {
                FAILED_GREY
            };
            let (x, y) = (ix as f64, iy as f64);
            Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], color.filled())
        }))?;
        finish(&main, &mut chart, &axes, &[])?;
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
        let color = ViridisRGB.get_color((i as f64 + 0.5) / STEPS as f64);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plotters_viridis_is_matplotlibs() {
        // matplotlib's viridis at 0, 0.1, ..., 1 (#440154 ... #fde725); plotters interpolates
        // between eight of its colours, within 13 of every channel here (the hand-written map
        // it replaced was 50 off at 0.9).
        let reference = [
            0x440154, 0x482475, 0x414487, 0x355f8d, 0x2a788e, 0x21918c, 0x22a884, 0x44bf70,
            0x7ad151, 0xbddf26, 0xfde725,
        ];
        for (i, hex) in reference.into_iter().enumerate() {
            let RGBColor(r, g, b) = ViridisRGB.get_color(i as f64 / 10.0);
            let channels = [(r, hex >> 16), (g, (hex >> 8) & 0xff), (b, hex & 0xff)];
            for (got, want) in channels {
                assert!(
                    got.abs_diff(want as u8) <= 13,
                    "at {i}/10: {r}, {g}, {b} vs {hex:06x}"
                );
            }
        }
        // Beyond the ends, the ends.
        assert_eq!(
            ViridisRGB.get_color(-0.5_f64),
            ViridisRGB.get_color(0.0_f64)
        );
        assert_eq!(ViridisRGB.get_color(1.5_f64), ViridisRGB.get_color(1.0_f64));
    }
}
