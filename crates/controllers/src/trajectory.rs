//! Desired motions with exact derivatives (docs/model.md, Controllers: Desired motions, `[trajectory]`, `[arm_trajectory]`).

use std::f64::consts::FRAC_PI_2;

use nalgebra::SVector;

use crate::{Error, check, positive};

/// Desired unicycle motion at one instant: pose, velocities and their rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Unicycle {
    /// Desired x \[m\].
    pub x: f64,
    /// Desired y \[m\].
    pub y: f64,
    /// Desired heading θ_d \[rad\], continuous (not wrapped).
    pub theta: f64,
    /// Desired forward speed v_d [m/s].
    pub v: f64,
    /// Desired turning rate ω_d [rad/s].
    pub omega: f64,
    /// Rate of v_d [m/s²].
    pub v_dot: f64,
    /// Rate of ω_d [rad/s²].
    pub omega_dot: f64,
}

/// A desired platform motion, smooth between declared discontinuity times.
pub trait PlatformTrajectory: Send + Sync {
    /// The desired motion at time `t` on smooth piece `piece` (0 before the first
    /// discontinuity, `k` after the k-th), so that a piece's end is evaluated with that piece's
    /// formulas.
    fn desired(&self, t: f64, piece: usize) -> Unicycle;

    /// [`Self::desired`] with `(sin θ_d, cos θ_d)`, for a kinematic law that needs them. A
    /// motion that computes them anyway (the circle's `Ωt`) overrides it.
    fn desired_with_heading(&self, t: f64, piece: usize) -> (Unicycle, (f64, f64)) {
        let desired = self.desired(t, piece);
        (desired, desired.theta.sin_cos())
    }

    /// The times in `(0, t_end]` at which the motion jumps; an integrator restarts there, and
    /// a sample at such a time (even at `t_end`) belongs to the new piece.
    fn discontinuities(&self, t_end: f64) -> Vec<f64> {
        let _ = t_end;
        Vec::new()
    }
}

/// The paper's circle: `x_d = R sin Ωt`, `y_d = R (1 − cos Ωt)`, `θ_d = Ωt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    radius: f64,
    rate: f64,
}

impl Circle {
    /// A circle of radius `radius` > 0 driven at angular rate `rate` ≠ 0 (a negative rate
    /// drives the same formulas backwards).
    pub fn new(radius: f64, rate: f64) -> Result<Self, Error> {
        positive("radius", radius)?;
        let allowed = "a finite number ≠ 0";
        check("rate", rate, rate.is_finite() && rate != 0.0, allowed)?;
        Ok(Self { radius, rate })
    }
}

impl PlatformTrajectory for Circle {
    fn desired(&self, t: f64, piece: usize) -> Unicycle {
        self.desired_with_heading(t, piece).0
    }

    fn desired_with_heading(&self, t: f64, _piece: usize) -> (Unicycle, (f64, f64)) {
        let (r, w) = (self.radius, self.rate);
        let (s, c) = (w * t).sin_cos();
        let desired = Unicycle {
            x: r * s,
            y: r * (1.0 - c),
            theta: w * t,
            v: r * w,
            omega: w,
            ..Default::default()
        };
        (desired, (s, c))
    }
}

/// A straight line from the origin along +x at speed `V`: `x_d = V t`, `y_d = 0`, `θ_d = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    speed: f64,
}

impl Line {
    /// A line driven at `speed` > 0.
    pub fn new(speed: f64) -> Result<Self, Error> {
        Ok(Self {
            speed: positive("speed", speed)?,
        })
    }
}

impl PlatformTrajectory for Line {
    fn desired(&self, t: f64, _piece: usize) -> Unicycle {
        Unicycle {
            x: self.speed * t,
            v: self.speed,
            ..Default::default()
        }
    }
}

/// The paper's square: side `L` at speed `V` from the origin heading +x, turning left by π/2
/// every `L/V` seconds, repeating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Square {
    side: f64,
    speed: f64,
}

impl Square {
    /// A square of side `side` > 0 driven at `speed` > 0.
    pub fn new(side: f64, speed: f64) -> Result<Self, Error> {
        Ok(Self {
            side: positive("side", side)?,
            speed: positive("speed", speed)?,
        })
    }

    fn period(&self) -> f64 {
        self.side / self.speed
    }
}

impl PlatformTrajectory for Square {
    fn desired(&self, t: f64, piece: usize) -> Unicycle {
        // Corners and directions of the four sides, exact (no cos(kπ/2) round-off).
        const CORNERS: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        const DIRECTIONS: [(f64, f64); 4] = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
        let side = piece % 4;
        let travelled = self.speed * (t - piece as f64 * self.period());
        let (cx, cy) = CORNERS[side];
        let (dx, dy) = DIRECTIONS[side];
        Unicycle {
            x: self.side * cx + travelled * dx,
            y: self.side * cy + travelled * dy,
            theta: piece as f64 * FRAC_PI_2,
            v: self.speed,
            ..Default::default()
        }
    }

    fn discontinuities(&self, t_end: f64) -> Vec<f64> {
        (1..)
            .map(|k| k as f64 * self.period())
            .take_while(|&t| t <= t_end)
            .collect()
    }
}

/// Desired motion of `N` joints with its first two derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference<const N: usize> {
    /// `q_rd`.
    pub q: SVector<f64, N>,
    /// `q̇_rd`.
    pub dq: SVector<f64, N>,
    /// `q̈_rd`.
    pub ddq: SVector<f64, N>,
}

impl<const N: usize> Default for JointReference<N> {
    fn default() -> Self {
        Self {
            q: SVector::zeros(),
            dq: SVector::zeros(),
            ddq: SVector::zeros(),
        }
    }
}

/// A desired motion of `N` joints.
pub trait JointTrajectory<const N: usize>: Send + Sync {
    /// The desired joint angles, rates and accelerations at time `t`.
    fn desired(&self, t: f64) -> JointReference<N>;
}

/// `q_rd,i(t) = offset_i + amplitude_i sin(frequency_i t)` (docs/cli.md, Scenario files, `[arm_trajectory]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SineArm<const N: usize> {
    /// Offsets \[rad\].
    pub offset: SVector<f64, N>,
    /// Amplitudes \[rad\].
    pub amplitude: SVector<f64, N>,
    /// Angular frequencies \[rad/s\].
    pub frequency: SVector<f64, N>,
}

impl<const N: usize> JointTrajectory<N> for SineArm<N> {
    fn desired(&self, t: f64) -> JointReference<N> {
        let mut r = JointReference {
            q: self.offset,
            ..Default::default()
        };
        for i in 0..N {
            let (a, w) = (self.amplitude[i], self.frequency[i]);
            if a == 0.0 {
                continue;
            }
            let (s, c) = (w * t).sin_cos();
            r.q[i] += a * s;
            r.dq[i] = a * w * c;
            r.ddq[i] = -a * w * w * s;
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_visits_its_corners_and_jumps_its_heading() {
        let sq = Square::new(10.0, 1.0).unwrap();
        assert_eq!(
            sq.discontinuities(60.0),
            vec![10.0, 20.0, 30.0, 40.0, 50.0, 60.0]
        );
        let end_of_first = sq.desired(10.0, 0);
        let start_of_second = sq.desired(10.0, 1);
        assert_eq!(
            (end_of_first.x, end_of_first.y, end_of_first.theta),
            (10.0, 0.0, 0.0)
        );
        assert_eq!((start_of_second.x, start_of_second.y), (10.0, 0.0));
        assert_eq!(start_of_second.theta, FRAC_PI_2);
        let back_home = sq.desired(40.0, 3);
        assert!(back_home.x.abs() < 1e-12 && back_home.y.abs() < 1e-12);
        let mid = sq.desired(25.0, 2);
        assert!((mid.x - 5.0).abs() < 1e-12 && (mid.y - 10.0).abs() < 1e-12);
    }

    #[test]
    fn desired_motions_are_consistent_unicycles() {
        let trajectories: [(&dyn PlatformTrajectory, f64); 4] = [
            (&Circle::new(10.0, 0.1).unwrap(), 3.7),
            (&Circle::new(2.0, -0.5).unwrap(), 1.3),
            (&Square::new(10.0, 1.0).unwrap(), 23.0),
            (&Line::new(0.7).unwrap(), 4.0),
        ];
        for (traj, t) in trajectories {
            let piece = traj.discontinuities(t).len();
            let d = traj.desired(t, piece);
            let h = 1e-6;
            let (a, b) = (traj.desired(t - h, piece), traj.desired(t + h, piece));
            let (dx, dy, dth) = (
                (b.x - a.x) / (2.0 * h),
                (b.y - a.y) / (2.0 * h),
                (b.theta - a.theta) / (2.0 * h),
            );
            assert!((dx - d.v * d.theta.cos()).abs() < 1e-7, "ẋ_d = {dx}");
            assert!((dy - d.v * d.theta.sin()).abs() < 1e-7, "ẏ_d = {dy}");
            assert!((dth - d.omega).abs() < 1e-7, "θ̇_d = {dth}");
        }
    }

    #[test]
    fn sine_arm_derivatives_are_exact() {
        let arm = SineArm {
            offset: SVector::<f64, 5>::new(0.0, 0.5, 0.1, 0.1, 0.3),
            amplitude: SVector::<f64, 5>::new(3.0, 0.2, 0.0, 0.0, 0.1),
            frequency: SVector::<f64, 5>::new(0.5, 1.0, 0.0, 0.0, 2.0),
        };
        let (t, h) = (1.7, 1e-5);
        let r = arm.desired(t);
        let fd = (arm.desired(t + h).q - arm.desired(t - h).q) / (2.0 * h);
        let fdd = (arm.desired(t + h).dq - arm.desired(t - h).dq) / (2.0 * h);
        assert!((fd - r.dq).norm() < 1e-8 && (fdd - r.ddq).norm() < 1e-8);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(Circle::new(0.0, 0.1).is_err());
        assert!(Circle::new(10.0, 0.0).is_err());
        assert!(Circle::new(10.0, f64::NAN).is_err());
        assert!(Square::new(10.0, -1.0).is_err());
    }
}
