//! Paths of one's own: through waypoints at a speed, or along a table of times and positions;
//! and joint motions from a table (docs/model.md, Controllers: Paths and tables).
//!
//! Both platform paths are a natural quintic spline `p(u) = (x(u), y(u))` in a parameter `u`
//! and a timing `u(t)`: the arc length run at the given speed for waypoints, the time itself
//! for a table. The desired unicycle follows by the chain rule, with `θ_d` the tangent's
//! direction (or the table's θ column), so `v_d, ω_d` and their rates are exact.

use std::f64::consts::PI;

use crate::samson::wrap_angle;
use crate::spline::{MIN_SAMPLES, QuinticSpline, check_samples};
use crate::{Error, JointReference, JointTrajectory, PlatformTrajectory, Unicycle, positive};

/// A platform path: a quintic spline in `u`, its heading, and how `u` runs in time.
#[derive(Clone, Debug, PartialEq)]
pub struct SplinePath {
    x: QuinticSpline,
    y: QuinticSpline,
    heading: Heading,
    timing: Timing,
}

/// Where `θ_d` comes from.
#[derive(Clone, Debug, PartialEq)]
enum Heading {
    /// The tangent's direction; per piece, the continuous heading at its start (so that
    /// `θ_d` does not wrap).
    Tangent(Vec<f64>),
    /// A table's θ column, unwrapped, as its own spline.
    Given(QuinticSpline),
}

/// `u(t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Timing {
    /// `u = t`.
    Clock,
    /// `u` the arc length, run at `speed`, speeding up from rest over `ramp_up` seconds and
    /// slowing down to rest at `length` over `ramp_down` seconds from `brake` on.
    Cruise {
        speed: f64,
        length: f64,
        ramp_up: f64,
        ramp_down: f64,
        brake: f64,
    },
}

/// The smooth step `h(τ) = 10τ³ − 15τ⁴ + 6τ⁵` (0 → 1, with `h'` and `h''` zero at both
/// ends), its integral from 0 and its derivative, at `τ` clamped to [0, 1].
fn smooth_step(tau: f64) -> [f64; 3] {
    let t = tau.clamp(0.0, 1.0);
    let t2 = t * t;
    [
        t2 * t2 * (2.5 - 3.0 * t + t2),
        t2 * t * (10.0 - 15.0 * t + 6.0 * t2),
        30.0 * t2 * (1.0 - t) * (1.0 - t),
    ]
}

/// The peak of `h'`: a ramp of duration T to speed V accelerates at most by `1.875 V / T`.
const PEAK_SLOPE: f64 = 1.875;

impl Timing {
    /// `(u, u̇, ü)` at `t`.
    fn at(&self, t: f64) -> [f64; 3] {
        let Timing::Cruise {
            speed: v,
            length,
            ramp_up,
            ramp_down,
            brake,
        } = *self
        else {
            return [t, 1.0, 0.0];
        };
        if ramp_up > 0.0 && t < ramp_up {
            let [big, h, dh] = smooth_step(t / ramp_up);
            [v * ramp_up * big, v * h, v * dh / ramp_up]
        } else if t < brake {
            [v * (ramp_up / 2.0 + t - ramp_up), v, 0.0]
        } else {
            let [big, h, dh] = smooth_step((brake + ramp_down - t) / ramp_down);
            [length - v * ramp_down * big, v * h, -v * dh / ramp_down]
        }
    }
}

/// Gauss–Legendre nodes and weights on [0, 1], five points.
const GAUSS: [(f64, f64); 5] = [
    (0.046_910_077_030_668, 0.118_463_442_528_094_5),
    (0.230_765_344_947_158_5, 0.239_314_335_249_683_2),
    (0.5, 0.284_444_444_444_444_4),
    (0.769_234_655_052_841_5, 0.239_314_335_249_683_2),
    (0.953_089_922_969_332, 0.118_463_442_528_094_5),
];

/// Samples per piece of the chord-length spline from which the path is fitted again by arc
/// length.
const SUBDIVISION: usize = 16;

/// The curve `(x(u), y(u))` again, fitted through [`SUBDIVISION`] samples per piece at their
/// arc lengths (Gauss–Legendre between samples): a spline in the arc length `s`, so that
/// `|p'(s)|` is 1 to the fit's accuracy (1e-6 on the figure eight of `scenarios/`), still
/// through the knots (the waypoints), which are among the samples.
fn by_arc_length(
    x: &QuinticSpline,
    y: &QuinticSpline,
) -> Result<(QuinticSpline, QuinticSpline), Error> {
    let knots = x.knots();
    let pieces = knots.len() - 1;
    let count = pieces * SUBDIVISION + 1;
    // Sample k: the j-th of piece i (the last one the end of the last piece).
    let at = |k: usize| {
        let (i, j) = if k + 1 == count {
            (pieces - 1, SUBDIVISION)
        } else {
            (k / SUBDIVISION, k % SUBDIVISION)
        };
        knots[i] + (knots[i + 1] - knots[i]) * j as f64 / SUBDIVISION as f64
    };
    let mut arc = vec![0.0; count];
    for k in 1..count {
        let (a, h) = (at(k - 1), at(k) - at(k - 1));
        let length: f64 = GAUSS
            .iter()
            .map(|&(s, w)| w * h * x.eval(a + s * h)[1].hypot(y.eval(a + s * h)[1]))
            .sum();
        arc[k] = arc[k - 1] + length;
    }
    let sampled = |spline: &QuinticSpline| -> Vec<f64> {
        (0..count).map(|k| spline.eval(at(k))[0]).collect()
    };
    Ok((
        QuinticSpline::natural(&arc, &sampled(x))?,
        QuinticSpline::natural(&arc, &sampled(y))?,
    ))
}

impl SplinePath {
    /// The path through `points` (at least three, consecutive ones distinct) at `speed` > 0,
    /// starting and ending at rest if asked, with ramps whose acceleration peaks at
    /// `acceleration` > 0.
    pub fn waypoints(
        points: &[[f64; 2]],
        speed: f64,
        start_at_rest: bool,
        end_at_rest: bool,
        acceleration: f64,
    ) -> Result<Self, Error> {
        positive("speed", speed)?;
        positive("acceleration", acceleration)?;
        if points.len() < MIN_SAMPLES {
            return Err(Error::TooFewSamples {
                got: points.len(),
                needed: MIN_SAMPLES,
            });
        }
        for (index, p) in points.iter().enumerate() {
            if let Some(column) = p.iter().position(|v| !v.is_finite()) {
                return Err(Error::NotFiniteSample { index, column });
            }
        }
        let xs: Vec<f64> = points.iter().map(|p| p[0]).collect();
        let ys: Vec<f64> = points.iter().map(|p| p[1]).collect();
        let mut knots = vec![0.0];
        for (index, w) in points.windows(2).enumerate() {
            let chord = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            if chord == 0.0 {
                return Err(Error::RepeatedPoint { index: index + 1 });
            }
            knots.push(knots[index] + chord);
        }
        let (x, y) = by_arc_length(
            &QuinticSpline::natural(&knots, &xs)?,
            &QuinticSpline::natural(&knots, &ys)?,
        )?;
        let (_, length) = x.span();
        let ramp = |at_rest: bool| {
            if at_rest {
                PEAK_SLOPE * speed / acceleration
            } else {
                0.0
            }
        };
        let (ramp_up, ramp_down) = (ramp(start_at_rest), ramp(end_at_rest));
        let needed = speed * (ramp_up + ramp_down) / 2.0;
        if needed > length {
            return Err(Error::TooShort { length, needed });
        }
        let brake = if end_at_rest {
            ramp_up + (length - needed) / speed
        } else {
            f64::INFINITY
        };
        // A piece of the re-fitted spline is a sixteenth of one between two waypoints.
        let heading = tangent_headings(&x, &y).map_err(|e| match e {
            Error::TurnsTooFast { piece } => Error::TurnsTooFast {
                piece: piece / SUBDIVISION,
            },
            other => other,
        })?;
        let heading = Heading::Tangent(heading);
        Ok(Self {
            x,
            y,
            heading,
            timing: Timing::Cruise {
                speed,
                length,
                ramp_up,
                ramp_down,
                brake,
            },
        })
    }

    /// The path along a table: positions `(x, y)` at `times` (at least three, strictly
    /// increasing), with the heading `theta` if given (unwrapped here) or else the direction of
    /// motion (which must not stop).
    pub fn table(
        times: &[f64],
        x: &[f64],
        y: &[f64],
        theta: Option<&[f64]>,
    ) -> Result<Self, Error> {
        let mut columns = vec![x, y];
        columns.extend(theta);
        check_samples(times, &columns)?;
        let (x, y) = (
            QuinticSpline::natural(times, x)?,
            QuinticSpline::natural(times, y)?,
        );
        let heading = match theta {
            Some(theta) => {
                let mut unwrapped = theta.to_vec();
                for i in 1..unwrapped.len() {
                    unwrapped[i] = unwrapped[i - 1] + wrap_angle(theta[i] - theta[i - 1]);
                }
                Heading::Given(QuinticSpline::natural(times, &unwrapped)?)
            }
            None => Heading::Tangent(tangent_headings(&x, &y)?),
        };
        Ok(Self {
            x,
            y,
            heading,
            timing: Timing::Clock,
        })
    }

    /// The times for which the path is defined: a table's first and last time; for waypoints
    /// from 0 to the time the last point is reached, or for ever when it is reached at rest (the
    /// path then stays there).
    pub fn span(&self) -> (f64, f64) {
        match self.timing {
            Timing::Clock => self.x.span(),
            Timing::Cruise {
                speed,
                length,
                ramp_up,
                brake,
                ..
            } => {
                let end = if brake.is_finite() {
                    f64::INFINITY
                } else {
                    ramp_up + (length - speed * ramp_up / 2.0) / speed
                };
                (0.0, end)
            }
        }
    }
}

/// Per piece of `(x, y)`, the continuous heading of the tangent at its start; an error where
/// the speed vanishes or a piece turns by half a turn or more.
fn tangent_headings(x: &QuinticSpline, y: &QuinticSpline) -> Result<Vec<f64>, Error> {
    const SAMPLES: usize = 16;
    let knots = x.knots();
    let speed_at = |u: f64| x.eval(u)[1].hypot(y.eval(u)[1]);
    let direction = |u: f64| y.eval(u)[1].atan2(x.eval(u)[1]);
    let fastest = knots.iter().map(|&u| speed_at(u)).fold(0.0, f64::max);
    let mut starts = Vec::with_capacity(knots.len() - 1);
    let mut previous = direction(knots[0]);
    for piece in 0..knots.len() - 1 {
        let start = previous + wrap_angle(direction(knots[piece]) - previous);
        let mut heading = start;
        for k in 0..=SAMPLES {
            let u = knots[piece] + (knots[piece + 1] - knots[piece]) * k as f64 / SAMPLES as f64;
            if !(speed_at(u) > 1e-9 * fastest) {
                return Err(Error::Stops { at: u });
            }
            heading += wrap_angle(direction(u) - heading);
            if (heading - start).abs() >= PI {
                return Err(Error::TurnsTooFast { piece });
            }
        }
        starts.push(start);
        previous = heading;
    }
    Ok(starts)
}

impl PlatformTrajectory for SplinePath {
    fn desired(&self, t: f64, _piece: usize) -> Unicycle {
        let [u, du, ddu] = self.timing.at(t);
        let ([x, x1, x2, x3], [y, y1, y2, y3]) = (self.x.eval(u), self.y.eval(u));
        // θ_d, its first two derivatives in u, and a = dv_d/du̇ = p'·(cos θ_d, sin θ_d) with
        // its derivative in u.
        let (theta, th1, th2, a, a1) = match &self.heading {
            Heading::Tangent(starts) => {
                let start = starts[self.x.piece_of(u)];
                let sigma2 = x1 * x1 + y1 * y1;
                let sigma = sigma2.sqrt();
                let (cross, dot) = (x1 * y2 - y1 * x2, x1 * x2 + y1 * y2);
                let cross3 = x1 * y3 - y1 * x3;
                (
                    start + wrap_angle(y1.atan2(x1) - start),
                    cross / sigma2,
                    cross3 / sigma2 - 2.0 * cross * dot / (sigma2 * sigma2),
                    sigma,
                    dot / sigma,
                )
            }
            Heading::Given(spline) => {
                let [th, th1, th2, _] = spline.eval(u);
                let (s, c) = th.sin_cos();
                let a = x1 * c + y1 * s;
                (th, th1, th2, a, x2 * c + y2 * s + th1 * (y1 * c - x1 * s))
            }
        };
        Unicycle {
            x,
            y,
            theta,
            v: a * du,
            omega: th1 * du,
            v_dot: a1 * du * du + a * ddu,
            omega_dot: th2 * du * du + th1 * ddu,
        }
    }

    /// The ends of the ramps: there the timing's fourth derivative jumps (the rates the
    /// controller uses stay smooth; a restart costs little and keeps the solver's steps
    /// honest).
    fn discontinuities(&self, t_end: f64) -> Vec<f64> {
        let Timing::Cruise {
            ramp_up,
            ramp_down,
            brake,
            ..
        } = self.timing
        else {
            return Vec::new();
        };
        let mut ends: Vec<f64> = [ramp_up, brake, brake + ramp_down]
            .into_iter()
            .filter(|&t| t > 0.0 && t <= t_end)
            .collect();
        ends.dedup();
        ends
    }
}

/// Joint motions from a table `t, q1..qN`, each joint a natural quintic spline in time.
#[derive(Clone, Debug, PartialEq)]
pub struct TableArm<const N: usize> {
    joints: Vec<QuinticSpline>,
}

impl<const N: usize> TableArm<N> {
    /// The joints' values `columns[i]` at `times` (at least three, strictly increasing); one
    /// column per joint.
    pub fn new(times: &[f64], columns: &[Vec<f64>]) -> Result<Self, Error> {
        assert_eq!(columns.len(), N, "one column per joint");
        let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
        check_samples(times, &slices)?;
        let joints = columns
            .iter()
            .map(|c| QuinticSpline::natural(times, c))
            .collect::<Result<_, _>>()?;
        Ok(Self { joints })
    }

    /// The table's first and last time.
    pub fn span(&self) -> (f64, f64) {
        self.joints[0].span()
    }
}

impl<const N: usize> JointTrajectory<N> for TableArm<N> {
    fn desired(&self, t: f64) -> JointReference<N> {
        let mut r = JointReference::default();
        for (i, spline) in self.joints.iter().enumerate() {
            let [q, dq, ddq, _] = spline.eval(t);
            r.q[i] = q;
            r.dq[i] = dq;
            r.ddq[i] = ddq;
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Circle;

    /// A figure eight of radius 5 through 9 points.
    fn figure_eight() -> Vec<[f64; 2]> {
        (0..=8)
            .map(|k| {
                let s = k as f64 * PI / 4.0;
                [5.0 * (2.0 * s).sin(), 5.0 * s.sin()]
            })
            .collect()
    }

    /// `ẋ_d = v cos θ`, `ẏ_d = v sin θ`, `θ̇_d = ω`, and `v̇_d`, `ω̇_d` against central
    /// differences.
    fn assert_consistent(path: &dyn PlatformTrajectory, t: f64) {
        let h = 1e-5;
        let (a, b, d) = (
            path.desired(t - h, 0),
            path.desired(t + h, 0),
            path.desired(t, 0),
        );
        let fd = |f: fn(&Unicycle) -> f64| (f(&b) - f(&a)) / (2.0 * h);
        let checks = [
            ("ẋ", fd(|u| u.x), d.v * d.theta.cos()),
            ("ẏ", fd(|u| u.y), d.v * d.theta.sin()),
            ("θ̇", fd(|u| u.theta), d.omega),
            ("v̇", fd(|u| u.v), d.v_dot),
            ("ω̇", fd(|u| u.omega), d.omega_dot),
        ];
        for (name, fd, exact) in checks {
            assert!(
                (fd - exact).abs() < 1e-6 * exact.abs().max(1.0),
                "{name} at t = {t}: {fd} vs {exact}"
            );
        }
    }

    #[test]
    fn a_waypoint_path_is_a_consistent_unicycle_on_its_ramps_and_between() {
        let path = SplinePath::waypoints(&figure_eight(), 1.0, true, true, 0.5).unwrap();
        let (_, end) = path.span();
        assert_eq!(end, f64::INFINITY);
        let stops = path.discontinuities(1e3);
        assert_eq!(stops.len(), 3);
        for t in [
            0.3,
            1.9,
            3.7,
            5.0,
            11.1,
            17.3,
            stops[1] + 0.4,
            stops[2] - 0.2,
        ] {
            assert_consistent(&path, t);
        }
        // At rest at both ends, through the first and the last point.
        let (start, last) = (path.desired(0.0, 0), path.desired(stops[2] + 1.0, 0));
        assert_eq!((start.v, start.omega, start.v_dot), (0.0, 0.0, 0.0));
        assert_eq!(
            (last.v, last.omega, last.v_dot, last.omega_dot),
            (0.0, 0.0, 0.0, 0.0)
        );
        assert!(start.x.abs() < 1e-12 && start.y.abs() < 1e-12);
        assert!(last.x.hypot(last.y) < 1e-9, "back at the origin: {last:?}");
    }

    #[test]
    fn a_waypoint_path_passes_its_points_at_nearly_its_speed() {
        let points = figure_eight();
        let path = SplinePath::waypoints(&points, 0.8, false, false, 1.0).unwrap();
        for (p, &u) in points
            .iter()
            .zip(path.x.knots().iter().step_by(SUBDIVISION))
        {
            let (x, y) = (path.x.eval(u)[0], path.y.eval(u)[0]);
            assert!((x - p[0]).hypot(y - p[1]) < 1e-12, "{p:?}");
        }
        let (_, end) = path.span();
        let mut slowest = f64::INFINITY;
        let mut fastest = 0.0f64;
        for k in 0..=1000 {
            let v = path.desired(end * k as f64 / 1000.0, 0).v;
            slowest = slowest.min(v);
            fastest = fastest.max(v);
        }
        assert!(
            slowest > 0.99 * 0.8 && fastest < 1.01 * 0.8,
            "speed in [{slowest}, {fastest}]"
        );
        assert!(path.discontinuities(end).is_empty());
    }

    #[test]
    fn the_heading_and_the_turning_rate_are_continuous_at_the_knots() {
        let path = SplinePath::waypoints(&figure_eight(), 1.0, false, false, 1.0).unwrap();
        for &u in &path.x.knots()[1..40] {
            let (a, b) = (path.desired(u - 1e-9, 0), path.desired(u + 1e-9, 0));
            assert!((a.theta - b.theta).abs() < 1e-8, "θ at u = {u}");
            assert!((a.omega - b.omega).abs() < 1e-7, "ω at u = {u}");
            assert!((a.omega_dot - b.omega_dot).abs() < 1e-6, "ω̇ at u = {u}");
        }
    }

    #[test]
    fn a_table_of_the_circle_is_the_circle() {
        let circle = Circle::new(10.0, 0.1).unwrap();
        let times: Vec<f64> = (0..=600).map(|k| k as f64 / 10.0).collect();
        let at = |f: fn(&Unicycle) -> f64| -> Vec<f64> {
            times.iter().map(|&t| f(&circle.desired(t, 0))).collect()
        };
        let (x, y, theta) = (at(|u| u.x), at(|u| u.y), at(|u| u.theta));
        let wrapped: Vec<f64> = theta.iter().map(|&t| wrap_angle(t)).collect();
        let tangent = SplinePath::table(&times, &x, &y, None).unwrap();
        let given = SplinePath::table(&times, &x, &y, Some(&wrapped)).unwrap();
        assert_eq!(tangent.span(), (0.0, 60.0));
        for path in [&tangent, &given] {
            for t in [0.0, 0.05, 13.37, 42.0, 59.99, 60.0] {
                let (d, c) = (path.desired(t, 0), circle.desired(t, 0));
                // The natural ends bend the rates a little (of order h³ v'''), the pose not.
                let pose = [d.x - c.x, d.y - c.y, d.theta - c.theta];
                let rates = [d.v - c.v, d.omega - c.omega];
                assert!(pose.iter().all(|e| e.abs() < 1e-6), "t = {t}: {pose:?}");
                assert!(rates.iter().all(|e| e.abs() < 1e-4), "t = {t}: {rates:?}");
                let ends = if (1.0..59.0).contains(&t) { 1e-6 } else { 1e-3 };
                assert!(
                    d.v_dot.abs() < ends && d.omega_dot.abs() < ends,
                    "t = {t}: {d:?}"
                );
            }
            assert_consistent(path, 21.05);
        }
    }

    #[test]
    fn a_joint_table_interpolates_its_joints() {
        let times = [0.0, 1.0, 2.0, 3.5];
        let columns = vec![vec![0.0, 1.0, 0.0, -1.0], vec![0.5; 4]];
        let arm = TableArm::<2>::new(&times, &columns).unwrap();
        assert_eq!(arm.span(), (0.0, 3.5));
        let r = arm.desired(1.0);
        assert!((r.q[0] - 1.0).abs() < 1e-12 && (r.q[1] - 0.5).abs() < 1e-12);
        assert!(r.dq[1].abs() < 1e-12 && r.ddq[1].abs() < 1e-12);
        let h = 1e-6;
        let fd = (arm.desired(2.3 + h).q[0] - arm.desired(2.3 - h).q[0]) / (2.0 * h);
        assert!((fd - arm.desired(2.3).dq[0]).abs() < 1e-7);
    }

    #[test]
    fn bad_paths_are_named() {
        let err = |r: Result<SplinePath, Error>| r.unwrap_err();
        let twice = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]];
        assert_eq!(
            err(SplinePath::waypoints(&twice, 1.0, false, false, 1.0)),
            Error::RepeatedPoint { index: 2 }
        );
        assert_eq!(
            err(SplinePath::waypoints(&[[0.0, 0.0]], 1.0, false, false, 1.0)),
            Error::TooFewSamples { got: 1, needed: 3 }
        );
        let short = [[0.0, 0.0], [0.5, 0.1], [1.0, 0.0]];
        assert!(matches!(
            err(SplinePath::waypoints(&short, 2.0, true, true, 0.5)),
            Error::TooShort { .. }
        ));
        assert!(matches!(
            err(SplinePath::waypoints(&short, 0.0, false, false, 0.5)),
            Error::InvalidParameter { name: "speed", .. }
        ));
        let nan = [[0.0, 0.0], [f64::NAN, 1.0], [2.0, 0.0]];
        assert_eq!(
            err(SplinePath::waypoints(&nan, 1.0, false, false, 1.0)),
            Error::NotFiniteSample {
                index: 1,
                column: 0
            }
        );
        // A table that stands still has no heading.
        let still = SplinePath::table(&[0.0, 1.0, 2.0], &[0.0; 3], &[0.0; 3], None);
        assert!(matches!(err(still), Error::Stops { .. }));
        let back = SplinePath::table(&[0.0, 2.0, 1.0], &[0.0, 1.0, 2.0], &[0.0; 3], None);
        assert!(matches!(err(back), Error::NotIncreasing { index: 2, .. }));
        // Back and forth along x: the tangent turns by half a turn at once.
        let reverse = SplinePath::table(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], &[0.0; 3], None);
        assert!(matches!(
            err(reverse),
            Error::TurnsTooFast { .. } | Error::Stops { .. }
        ));
    }
}
