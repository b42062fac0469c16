//! The kinematic level: Samson's unicycle tracking law (docs/model.md, Controllers: Samson).

use std::f64::consts::{PI, TAU};

use crate::{Error, Unicycle, gain, positive};

/// The reference auxiliary velocities a kinematic controller asks of the dynamic one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KinematicReference {
    /// `(η1r, η2r) = ((v_r − c ω_r)/2, (v_r + c ω_r)/2)`: half the reference speeds of the left
    /// and right sides (`η1 = ½ r φ̇1`, so `v = η1 + η2`; docs/model.md, Platform).
    pub eta_r: [f64; 2],
    /// Their exact time derivatives.
    pub eta_r_dot: [f64; 2],
    /// Tracking errors in the platform frame `(x_e, y_e, θ_e)`, θ_e wrapped into (−π, π].
    pub errors: [f64; 3],
}

/// A kinematic controller: desired motion and measured platform motion → reference velocities.
pub trait KinematicController: Send + Sync {
    /// The reference at the measured pose `(x, y, θ)` and velocity `(ẋ, ẏ, θ̇)`.
    fn reference(
        &self,
        desired: &Unicycle,
        pose: &[f64; 3],
        velocity: &[f64; 3],
    ) -> KinematicReference;

    /// [`Self::reference`] for a caller that has `sin_cos_d = desired.theta.sin_cos()` and
    /// `sin_cos = pose[2].sin_cos()` already (the desired motion and the reduced model compute
    /// them); a law that needs them overrides it.
    fn reference_with_heading(
        &self,
        desired: &Unicycle,
        sin_cos_d: (f64, f64),
        pose: &[f64; 3],
        sin_cos: (f64, f64),
        velocity: &[f64; 3],
    ) -> KinematicReference {
        let _ = (sin_cos_d, sin_cos);
        self.reference(desired, pose, velocity)
    }
}

/// Samson's law: `v_r = k1 x_e + v_d cos θ_e`, `ω_r = ω_d + k2 θ_e + v_d y_e sinc θ_e`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Samson {
    k1: f64,
    k2: f64,
    half_width: f64,
}

impl Samson {
    /// Gains `k1, k2` in [`crate::GAIN_RANGE`]; `half_width` is the platform's `c`, which splits `(v_r, ω_r)` into
    /// side velocities.
    pub fn new(k1: f64, k2: f64, half_width: f64) -> Result<Self, Error> {
        Ok(Self {
            k1: gain("k1", k1)?,
            k2: gain("k2", k2)?,
            half_width: positive("half_width", half_width)?,
        })
    }
}

/// `θ` wrapped into (−π, π].
pub fn wrap_angle(theta: f64) -> f64 {
    let wrapped = theta - TAU * (theta / TAU).round();
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

/// `sin x / x` and its derivative from `x` and `(sin x, cos x)`, with series near zero.
fn sinc(x: f64, (s, c): (f64, f64)) -> (f64, f64) {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        (1.0 - x2 / 6.0, -x / 3.0 + x * x2 / 30.0)
    } else {
        (s / x, (x * c - s) / (x * x))
    }
}

impl KinematicController for Samson {
    fn reference(&self, d: &Unicycle, pose: &[f64; 3], velocity: &[f64; 3]) -> KinematicReference {
        self.reference_with_heading(d, d.theta.sin_cos(), pose, pose[2].sin_cos(), velocity)
    }

    fn reference_with_heading(
        &self,
        d: &Unicycle,
        (sd, cd): (f64, f64),
        pose: &[f64; 3],
        (s, c): (f64, f64),
        velocity: &[f64; 3],
    ) -> KinematicReference {
        let [x, y, theta] = *pose;
        let [dx, dy, dtheta] = *velocity;
        let (ex, ey) = (d.x - x, d.y - y);
        let (dex, dey) = (d.v * cd - dx, d.v * sd - dy);
        let x_e = c * ex + s * ey;
        let y_e = -s * ex + c * ey;
        let theta_e = wrap_angle(d.theta - theta);
        // Rates of the errors from the measured q̇_m = G η and the desired unicycle.
        let dx_e = dtheta * y_e + c * dex + s * dey;
        let dy_e = -dtheta * x_e - s * dex + c * dey;
        let dtheta_e = d.omega - dtheta;

        // sin and cos of θ_e = θ_d − θ (up to whole turns) from those of θ_d and θ.
        let (sin_e, cos_e) = (sd * c - cd * s, cd * c + sd * s);
        let (sc, dsc) = sinc(theta_e, (sin_e, cos_e));
        let v_r = self.k1 * x_e + d.v * cos_e;
        let omega_r = d.omega + self.k2 * theta_e + d.v * y_e * sc;
        let dv_r = self.k1 * dx_e + d.v_dot * cos_e - d.v * sin_e * dtheta_e;
        let domega_r = d.omega_dot
            + self.k2 * dtheta_e
            + d.v_dot * y_e * sc
            + d.v * dy_e * sc
            + d.v * y_e * dsc * dtheta_e;
        let hw = self.half_width;
        KinematicReference {
            eta_r: [(v_r - hw * omega_r) / 2.0, (v_r + hw * omega_r) / 2.0],
            eta_r_dot: [(dv_r - hw * domega_r) / 2.0, (dv_r + hw * domega_r) / 2.0],
            errors: [x_e, y_e, theta_e],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_lands_in_the_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
        assert!((wrap_angle(0.1 + 4.0 * TAU) - 0.1).abs() < 1e-9);
    }

    #[test]
    fn sinc_series_matches_the_closed_form_below_the_switch() {
        // The closed form of sinc' cancels badly for small x (error ≈ ε/x), hence x ≥ 3e-5.
        for x in [-0.99e-4, -3e-5, 5e-5, 0.99e-4] {
            let (s, ds) = sinc(x, x.sin_cos());
            let (sin, cos) = f64::sin_cos(x);
            assert!((s - sin / x).abs() < 1e-15, "sinc({x})");
            assert!((ds - (x * cos - sin) / (x * x)).abs() < 1e-10, "sinc'({x})");
        }
    }
}
