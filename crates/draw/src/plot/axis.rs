//! Axis ranges, ticks and scaled units: what the data span becomes on an axis, and how its
//! tick labels read.

use std::ops::Range;

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;

/// Larger values are skipped like infinities: a span between them could overflow, and
/// plotters' tick search never ends on an infinite span.
const MAX_ABS: f64 = 1e300;

/// False for NaN, infinities and values too large to plot.
pub(super) fn usable(v: f64) -> bool {
    v.abs() <= MAX_ABS
}

/// The runs of consecutive usable points; an unusable value breaks the line, as in MATLAB.
pub(super) fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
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
pub(super) fn padded_range(values: impl Iterator<Item = f64>) -> Range<f64> {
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
pub(super) fn equal_scale(
    x: Range<f64>,
    y: Range<f64>,
    (w, h): (u32, u32),
) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(w), f64::from(h));
    let per_px = ((x.end - x.start) / w).max((y.end - y.start) / h);
    let widen = |r: Range<f64>, px: f64| {
        let (mid, half) = (r.start / 2.0 + r.end / 2.0, per_px * px / 2.0);
        mid - half..mid + half
    };
    (widen(x, w), widen(y, h))
}

/// One axis as plotted: the data divided by `10^exponent`, like matplotlib's multiplier. Besides
/// short labels, this keeps plotters' tick search away from tiny spans, which it treats as a
/// single point (below `f64::EPSILON`).
#[derive(Clone)]
pub(super) struct Axis<'s> {
    pub(super) label: &'s str,
    /// The range shown, in units of `10^exponent`.
    pub(super) range: Range<f64>,
    pub(super) exponent: i32,
    /// A log axis: `range` is in decades (log10 of the data), labelled as powers of ten.
    pub(super) log: bool,
    /// An axis of cells: cell `i` is centred at `i` and its tick labelled `cells[i]`.
    pub(super) cells: Option<&'s [String]>,
}

impl<'s> Axis<'s> {
    /// An axis over `range` (data units) with its own exponent.
    pub(super) fn new(label: &'s str, range: Range<f64>) -> Axis<'s> {
        let exponent = exponent_of(&range);
        Axis::with_exponent(label, range, exponent)
    }

    pub(super) fn with_exponent(label: &'s str, range: Range<f64>, exponent: i32) -> Axis<'s> {
        let unit = 10f64.powi(exponent);
        Axis {
            label,
            range: range.start / unit..range.end / unit,
            exponent,
            log: false,
            cells: None,
        }
    }

    /// An axis of one cell per label, in order (a heat map's swept values as written).
    pub(super) fn cells(label: &'s str, cells: &'s [String]) -> Axis<'s> {
        Axis {
            cells: Some(cells),
            ..Axis::with_exponent(label, -0.5..cells.len() as f64 - 0.5, 0)
        }
    }

    /// A log axis over `decades` (log10 of the data).
    pub(super) fn log(label: &'s str, decades: Range<f64>) -> Axis<'s> {
        Axis {
            log: true,
            ..Axis::with_exponent(label, decades, 0)
        }
    }

    /// How many ticks to ask plotters for, at most `ticks`: for cells no more than there are
    /// cells, so that the ticks fall on the cells' centres (whole numbers).
    pub(super) fn ticks(&self, ticks: usize) -> usize {
        self.cells.map_or(ticks, |c| ticks.min(c.len()).max(1))
    }

    /// The label of the tick at `v` (plot units), `format` giving that of a linear axis.
    pub(super) fn tick_label(&self, format: TickFormat, v: f64) -> String {
        if let Some(cells) = self.cells {
            let i = v.round();
            let on_a_cell = (v - i).abs() < 1e-6 && i >= 0.0;
            on_a_cell
                .then(|| cells.get(i as usize).cloned())
                .flatten()
                .unwrap_or_default()
        } else if !self.log {
            format.label(v)
        } else if (v - v.round()).abs() < 1e-6 {
            format!("1e{}", v.round())
        } else {
            format!("{:.1e}", 10f64.powf(v))
        }
    }

    fn scale(&self, v: f64) -> f64 {
        v / 10f64.powi(self.exponent)
    }

    /// `values` in decades for a log axis: NaN (a break in the line) where not positive.
    pub(super) fn decades(values: &[f64]) -> Vec<f64> {
        values
            .iter()
            .map(|&v| if v > 0.0 { v.log10() } else { f64::NAN })
            .collect()
    }

    /// The power of ten the labels are divided by, as MATLAB shows it (`×10⁻⁵`).
    pub(super) fn multiplier(&self) -> Option<String> {
        const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
        let digit = |c: char| c.to_digit(10).map_or('⁻', |d| SUPERSCRIPT[d as usize]);
        let exponent = self.exponent.to_string();
        (self.exponent != 0).then(|| "×10".chars().chain(exponent.chars().map(digit)).collect())
    }
}

/// Zero for magnitudes in `[1e-3, 1e5)`, otherwise the magnitude's power of ten.
pub(super) fn exponent_of(range: &Range<f64>) -> i32 {
    let magnitude = range.start.abs().max(range.end.abs());
    if (1e-3..1e5).contains(&magnitude) {
        0
    } else {
        magnitude.log10().floor() as i32
    }
}

/// What one set of axes shows.
pub(super) struct Axes<'s> {
    pub(super) x: Axis<'s>,
    pub(super) y: Axis<'s>,
    /// Tick labels under the x axis (off for all but the bottom panel).
    pub(super) x_ticks: bool,
}

impl Axes<'_> {
    /// Converts `points` from data to plot units.
    pub(super) fn rescale<'p>(&self, points: impl IntoIterator<Item = &'p mut (f64, f64)>) {
        for p in points {
            *p = (self.x.scale(p.0), self.y.scale(p.1));
        }
    }
}

/// Tick labels for an axis over `range` (plot units) with at most `ticks` labels, at the
/// positions plotters picks. As in matplotlib, every label has the same number of decimals,
/// the fewest that show all of them exactly.
#[derive(Clone, Copy)]
pub(super) struct TickFormat {
    decimals: usize,
    /// Ticks closer to zero than this are zero: plotters may place one at 1e-17.
    zero: f64,
}

impl TickFormat {
    pub(super) fn new(range: &Range<f64>, ticks: usize) -> TickFormat {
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

    pub(super) fn label(self, v: f64) -> String {
        let v = if v.abs() < self.zero { 0.0 } else { v };
        format!("{v:.*}", self.decimals)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A heat map's axis shows the swept values as written, one on each cell's centre, and
    /// plotters' ticks fall on the centres for any number of cells.
    #[test]
    fn cell_axes_label_each_cell_with_its_value() {
        let values: Vec<String> = ["30", "100", "300", "1e3", "3e3"].map(String::from).into();
        let axis = Axis::cells("controller.kd", &values);
        let format = TickFormat::new(&axis.range, 10);
        assert_eq!(axis.tick_label(format, 1.0), "100");
        assert_eq!(axis.tick_label(format, 4.0), "3e3");
        assert_eq!(axis.tick_label(format, 0.5), "");
        assert_eq!(axis.tick_label(format, 5.0), "");
        for n in [1, 2, 3, 5, 8, 12, 25] {
            let values: Vec<String> = (0..n).map(|i| i.to_string()).collect();
            let axis = Axis::cells("k", &values);
            let ticks = RangedCoordf64::from(axis.range.clone()).key_points(axis.ticks(10));
            assert!(!ticks.is_empty(), "{n} cells");
            for t in ticks {
                assert!((t - t.round()).abs() < 1e-9, "{n} cells: a tick at {t}");
            }
        }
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
    fn log_axes_label_decades_and_break_at_non_positive_values() {
        let axis = Axis::log("e", -8.0..0.0);
        let format = TickFormat::new(&axis.range, 5);
        assert_eq!(axis.tick_label(format, -6.0), "1e-6");
        assert_eq!(axis.tick_label(format, 0.0), "1e0");
        assert_eq!(axis.tick_label(format, 2f64.log10()), "2.0e0");
        let d = Axis::decades(&[100.0, 0.0, -1.0, 1e-3]);
        assert_eq!(d[0], 2.0);
        assert!(d[1].is_nan() && d[2].is_nan());
        assert!((d[3] + 3.0).abs() < 1e-12);
    }

    #[test]
    fn equal_scale_gives_both_axes_the_same_units_per_pixel() {
        let (x, y) = equal_scale(0.0..4.0, 0.0..1.0, (800, 400));
        assert_eq!(x, 0.0..4.0);
        assert_eq!(y, -0.5..1.5);
        let (x, y) = equal_scale(0.0..1.0, 0.0..4.0, (800, 400));
        assert_eq!((x, y), (-3.5..4.5, 0.0..4.0));
    }
}
