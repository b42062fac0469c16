//! The natural quintic spline through samples `(t_i, y_i)`: piecewise quintic, four times
//! continuously differentiable, `y''' = y'''' = 0` at both ends (docs/model.md, Controllers:
//! Paths and tables).
//!
//! Quintic because the kinematic controller differentiates the desired motion three times:
//! `ω̇_d` needs the path's third derivative, and a C⁴ spline keeps that continuous (and its
//! rate too), so the closed loop's right-hand side has no jump at a knot. Natural ends because
//! they need nothing beyond the samples and, for the quintic, bend the end pieces far less
//! than the cubic's natural ends do (the error there is of order `h³ y'''`, not `h² y''`).
//!
//! Built once (a block-tridiagonal solve for the knots' first and second derivatives);
//! evaluated without allocation.

use nalgebra::{Matrix2, Vector2};

use crate::Error;

/// A natural quintic spline; outside its knots it continues its end pieces.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct QuinticSpline {
    /// The knots `t_0 < … < t_{n−1}`.
    knots: Vec<f64>,
    /// Per piece, the coefficients of `y(t_i + s) = Σ_k c_k s^k`.
    pieces: Vec<[f64; 6]>,
}

/// The quintic on `[0, h]` with value, slope and curvature `(y0, m0, k0)` at 0 and
/// `(y1, m1, k1)` at `h`, as coefficients of `s^0..s^5`.
fn hermite(h: f64, [y0, m0, k0]: [f64; 3], [y1, m1, k1]: [f64; 3]) -> [f64; 6] {
    let d0 = y1 - y0 - m0 * h - k0 * h * h / 2.0;
    let d1 = m1 - m0 - k0 * h;
    let d2 = k1 - k0;
    let (h2, h3) = (h * h, h * h * h);
    [
        y0,
        m0,
        k0 / 2.0,
        10.0 * d0 / h3 - 4.0 * d1 / h2 + d2 / (2.0 * h),
        -15.0 * d0 / (h3 * h) + 7.0 * d1 / h3 - d2 / h2,
        6.0 * d0 / (h3 * h2) - 3.0 * d1 / (h3 * h) + d2 / (2.0 * h3),
    ]
}

/// `(y''', y'''')` at `s` of the piece `c`.
fn high(c: &[f64; 6], s: f64) -> Vector2<f64> {
    Vector2::new(
        6.0 * c[3] + 24.0 * c[4] * s + 60.0 * c[5] * s * s,
        24.0 * c[4] + 120.0 * c[5] * s,
    )
}

/// How `(y''', y'''')` at the start (`at_end = false`) or the end of a piece of length `h`
/// depend on the unknown `(m, k)` at its start and at its end, and what the values alone give.
fn linear(h: f64, y: [f64; 2], at_end: bool) -> (Matrix2<f64>, Matrix2<f64>, Vector2<f64>) {
    let s = if at_end { h } else { 0.0 };
    let column = |start: [f64; 3], end: [f64; 3]| high(&hermite(h, start, end), s);
    let base = column([y[0], 0.0, 0.0], [y[1], 0.0, 0.0]);
    let unit = |start, end| column(start, end) - base;
    let start = Matrix2::from_columns(&[
        unit([y[0], 1.0, 0.0], [y[1], 0.0, 0.0]),
        unit([y[0], 0.0, 1.0], [y[1], 0.0, 0.0]),
    ]);
    let end = Matrix2::from_columns(&[
        unit([y[0], 0.0, 0.0], [y[1], 1.0, 0.0]),
        unit([y[0], 0.0, 0.0], [y[1], 0.0, 1.0]),
    ]);
    (start, end, base)
}

impl QuinticSpline {
    /// The natural quintic spline through `(knots[i], values[i])`: at least [`MIN_SAMPLES`], knots
    /// strictly increasing, everything finite.
    pub(crate) fn natural(knots: &[f64], values: &[f64]) -> Result<Self, Error> {
        assert_eq!(knots.len(), values.len(), "one value per knot");
        check_samples(knots, &[values])?;
        let n = knots.len();
        // Row i: y''' and y'''' continuous at interior knot i; rows 0 and n − 1 the natural
        // ends. Unknowns z_i = (y'_i, y''_i); row i is a_i z_{i−1} + b_i z_i + c_i z_{i+1} = r_i.
        let mut a = vec![Matrix2::zeros(); n];
        let mut b = vec![Matrix2::zeros(); n];
        let mut c = vec![Matrix2::zeros(); n];
        let mut r = vec![Vector2::zeros(); n];
        for i in 0..n {
            if i > 0 {
                let h = knots[i] - knots[i - 1];
                let (start, end, base) = linear(h, [values[i - 1], values[i]], true);
                a[i] = start;
                b[i] = end;
                r[i] = -base;
            }
            if i + 1 < n {
                let h = knots[i + 1] - knots[i];
                let (start, end, base) = linear(h, [values[i], values[i + 1]], false);
                // Interior: the left piece's end minus the right piece's start is zero.
                let sign = if i > 0 { -1.0 } else { 1.0 };
                b[i] += start * sign;
                c[i] = end * sign;
                r[i] -= base * sign;
            }
        }
        // Block Thomas: forward elimination, back substitution. The pivots are singular only
        // where the knots' spacing under- or overflows; the spline is then NaN.
        let mut cp = vec![Matrix2::zeros(); n];
        let mut rp = vec![Vector2::zeros(); n];
        for i in 0..n {
            let (pivot, rhs) = if i == 0 {
                (b[0], r[0])
            } else {
                (b[i] - a[i] * cp[i - 1], r[i] - a[i] * rp[i - 1])
            };
            let inv = pivot.try_inverse().unwrap_or(Matrix2::repeat(f64::NAN));
            cp[i] = inv * c[i];
            rp[i] = inv * rhs;
        }
        let mut z = vec![Vector2::zeros(); n];
        z[n - 1] = rp[n - 1];
        for i in (0..n - 1).rev() {
            z[i] = rp[i] - cp[i] * z[i + 1];
        }
        let pieces = (0..n - 1)
            .map(|i| {
                let h = knots[i + 1] - knots[i];
                hermite(
                    h,
                    [values[i], z[i][0], z[i][1]],
                    [values[i + 1], z[i + 1][0], z[i + 1][1]],
                )
            })
            .collect();
        Ok(Self {
            knots: knots.to_vec(),
            pieces,
        })
    }

    /// The knots.
    pub(crate) fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The first and the last knot.
    pub(crate) fn span(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// The piece that holds `t` (the first before the first knot, the last after the last).
    pub(crate) fn piece_of(&self, t: f64) -> usize {
        self.knots[1..self.knots.len() - 1].partition_point(|&k| k <= t)
    }

    /// `y, y', y'', y'''` at `t`.
    pub(crate) fn eval(&self, t: f64) -> [f64; 4] {
        let i = self.piece_of(t);
        let d = self.on_piece(i, t - self.knots[i]);
        [d[0], d[1], d[2], d[3]]
    }

    /// `y .. y''''` of piece `i` at `s` from its start.
    fn on_piece(&self, i: usize, s: f64) -> [f64; 5] {
        let c = &self.pieces[i];
        [
            c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5])))),
            c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5]))),
            2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5])),
            6.0 * c[3] + s * (24.0 * c[4] + s * 60.0 * c[5]),
            24.0 * c[4] + s * 120.0 * c[5],
        ]
    }
}

/// The natural quintic spline takes at least three samples: through two, every parabola has
/// `y''' = y'''' = 0`.
pub(crate) const MIN_SAMPLES: usize = 3;

/// At least [`MIN_SAMPLES`] samples, times strictly increasing, every number finite; `columns` are the
/// values sampled at `knots`.
pub(crate) fn check_samples(knots: &[f64], columns: &[&[f64]]) -> Result<(), Error> {
    if knots.len() < MIN_SAMPLES {
        return Err(Error::TooFewSamples {
            got: knots.len(),
            needed: MIN_SAMPLES,
        });
    }
    for (index, &t) in knots.iter().enumerate() {
        if !t.is_finite() {
            return Err(Error::NotFiniteSample { index, column: 0 });
        }
        if index > 0 && t <= knots[index - 1] {
            return Err(Error::NotIncreasing {
                index,
                value: t,
                previous: knots[index - 1],
            });
        }
    }
    for (k, column) in columns.iter().enumerate() {
        if let Some(index) = column.iter().position(|v| !v.is_finite()) {
            return Err(Error::NotFiniteSample {
                index,
                column: k + 1,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Knots with steps in [0.05, 5] (ratios up to 100) and values in [−10, 10].
    fn samples() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
        (3usize..40).prop_flat_map(|n| {
            (
                proptest::collection::vec(0.05f64..5.0, n - 1),
                proptest::collection::vec(-10.0f64..10.0, n),
            )
                .prop_map(|(steps, values)| {
                    let mut knots = vec![-1.0];
                    for h in steps {
                        knots.push(knots.last().unwrap() + h);
                    }
                    (knots, values)
                })
        })
    }

    proptest! {
        #[test]
        fn interpolates_with_four_continuous_derivatives((knots, values) in samples()) {
            let s = QuinticSpline::natural(&knots, &values).unwrap();
            let scale = values.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            // Derivative k scales like the values over the shortest step to the k.
            let shortest = knots.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
            for (i, (&t, &y)) in knots.iter().zip(&values).enumerate() {
                prop_assert!((s.eval(t)[0] - y).abs() <= 1e-9 * scale, "y({t})");
                if i == 0 || i + 1 == knots.len() {
                    continue;
                }
                let left = s.on_piece(i - 1, t - knots[i - 1]);
                let right = s.on_piece(i, 0.0);
                for k in 0..5 {
                    let size = left[k].abs().max(right[k].abs()).max(scale / shortest.powi(k as i32));
                    prop_assert!(
                        (left[k] - right[k]).abs() <= 1e-7 * size,
                        "derivative {k} jumps at knot {i}: {} vs {}", left[k], right[k]
                    );
                }
            }
            let first = s.on_piece(0, 0.0);
            let n = knots.len();
            let last = s.on_piece(n - 2, knots[n - 1] - knots[n - 2]);
            for (end, d) in [("start", first), ("end", last)] {
                let size = scale / shortest.powi(4);
                prop_assert!(d[3].abs() <= 1e-7 * size && d[4].abs() <= 1e-7 * size,
                    "natural {end}: y''' = {}, y'''' = {}", d[3], d[4]);
            }
        }

        #[test]
        fn derivatives_match_finite_differences((knots, values) in samples(), at in 0.0f64..1.0) {
            let s = QuinticSpline::natural(&knots, &values).unwrap();
            let n = knots.len();
            let t = knots[0] + at * (knots[n - 1] - knots[0]);
            let h = 1e-5;
            let (a, b, d) = (s.eval(t - h), s.eval(t + h), s.eval(t));
            for k in 0..3 {
                let fd = (b[k] - a[k]) / (2.0 * h);
                let size = d[k + 1].abs().max(1.0);
                prop_assert!((fd - d[k + 1]).abs() <= 1e-4 * size,
                    "derivative {}: {fd} vs {}", k + 1, d[k + 1]);
            }
        }
    }

    #[test]
    fn reproduces_a_quintic_free_of_third_and_fourth_derivative_at_the_ends() {
        // y = 2 − t + 3t² is its own natural quintic spline.
        let knots = [0.0, 0.3, 1.0, 1.1, 2.5, 4.0];
        let values = knots.map(|t| 2.0 - t + 3.0 * t * t);
        let s = QuinticSpline::natural(&knots, &values).unwrap();
        for t in [0.0, 0.7, 1.05, 3.9, 4.0] {
            let [y, dy, ddy, d3] = s.eval(t);
            assert!((y - (2.0 - t + 3.0 * t * t)).abs() < 1e-12, "y({t}) = {y}");
            assert!((dy - (-1.0 + 6.0 * t)).abs() < 1e-11, "y'({t}) = {dy}");
            assert!(
                (ddy - 6.0).abs() < 1e-10 && d3.abs() < 1e-9,
                "y''({t}) = {ddy}"
            );
        }
    }

    #[test]
    fn samples_must_be_enough_increasing_and_finite() {
        let too_few = QuinticSpline::natural(&[0.0, 1.0], &[1.0, 2.0]);
        assert_eq!(too_few, Err(Error::TooFewSamples { got: 2, needed: 3 }));
        let back = QuinticSpline::natural(&[0.0, 1.0, 1.0], &[0.0; 3]);
        assert_eq!(
            back,
            Err(Error::NotIncreasing {
                index: 2,
                value: 1.0,
                previous: 1.0
            })
        );
        let nan = QuinticSpline::natural(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 0.0]);
        assert_eq!(
            nan,
            Err(Error::NotFiniteSample {
                index: 1,
                column: 1
            })
        );
    }
}
