//! The frame around a plot and its legend, placed in the corner where it hides the least data.

use std::ops::Range;

use anyhow::Result;
use plotters::prelude::*;

use super::Series;
use super::axis::Axes;
use super::draw::{Chart, LEGEND_PX};
use super::save::{Backend, FONT};

/// Frames the plot (MATLAB's "box on") and draws the legend with the `legend` entries where it
/// hides the least of `paths` (plot units).
pub(super) fn finish<'a, DB: Backend + 'a>(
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

pub(super) fn legend_labels<'a>(series: &[Series<'a>]) -> Vec<&'a str> {
    series
        .iter()
        .map(|s| s.label)
        .filter(|l| !l.is_empty())
        .collect()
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
}
