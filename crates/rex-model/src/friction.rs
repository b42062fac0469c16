//! Terrain resistance with static normal loads and a smooth sign (spec §2, "Friction").

use crate::params::{non_negative, positive};
use crate::{Error, PlatformParams, Vector5};

/// Terrain and gravity: what resists the platform's motion.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct Terrain {
    /// Gravitational acceleration `g` [m/s²].
    pub gravity: f64,
    /// Longitudinal (rolling) resistance coefficient `μ`.
    pub longitudinal_friction: f64,
    /// Lateral sliding friction coefficient `f`.
    pub lateral_friction: f64,
    /// Velocity scale `ε` of the smooth sign `tanh(v/ε)` [m/s].
    pub sign_smoothing: f64,
}

impl Default for Terrain {
    fn default() -> Self {
        Self {
            gravity: 9.81,
            longitudinal_friction: 0.1,
            lateral_friction: 0.5,
            sign_smoothing: 0.01,
        }
    }
}

impl Terrain {
    /// Checks that gravity and smoothing are finite and > 0, frictions finite and ≥ 0.
    pub fn validate(&self) -> Result<(), Error> {
        positive("gravity", self.gravity)?;
        non_negative("longitudinal_friction", self.longitudinal_friction)?;
        non_negative("lateral_friction", self.lateral_friction)?;
        positive("sign_smoothing", self.sign_smoothing)
    }

    /// Static normal loads per wheel, front and rear, for a total mass `mass` (platform and
    /// everything it carries).
    pub fn normal_loads(&self, p: &PlatformParams, mass: f64) -> (f64, f64) {
        let (a_f, a_r) = (p.front_axle_distance, p.rear_axle_distance);
        let w = mass * self.gravity / (2.0 * (a_f + a_r));
        (w * a_r, w * a_f)
    }

    /// The generalized resistance `F` on the platform coordinates `(x, y, θ, φ1, φ2)` at heading
    /// `theta` and velocity `dq_m`, with `mass` the total mass resting on the wheels. The wheel
    /// entries are zero. It stands on the left-hand side of the dynamics and dissipates:
    /// `Fᵀ q̇_m ≥ 0`.
    pub fn resistance(&self, p: &PlatformParams, mass: f64, theta: f64, dq_m: &Vector5) -> Vector5 {
        self.resistance_with_heading(p, mass, theta.sin_cos(), dq_m)
    }

    /// [`Self::resistance`] for a caller that has `(sin θ, cos θ)` already.
    pub fn resistance_with_heading(
        &self,
        p: &PlatformParams,
        mass: f64,
        (s, c): (f64, f64),
        dq_m: &Vector5,
    ) -> Vector5 {
        let (v_x, v_y, omega) = (
            c * dq_m[0] + s * dq_m[1],
            -s * dq_m[0] + c * dq_m[1],
            dq_m[2],
        );
        let (n_front, n_rear) = self.normal_loads(p, mass);
        let (a_f, a_r, half) = (p.front_axle_distance, p.rear_axle_distance, p.half_width);
        // The wheel at (x_i, y_i) slips by v_x − ω y_i along the platform and v_y + ω x_i across
        // it: both wheels of a side slip alike along, both of an axle alike across, so four
        // smooth signs serve the four wheels.
        let side = |y: f64| {
            self.longitudinal_friction * (n_front + n_rear) * self.smooth_sign(v_x - omega * y)
        };
        let axle =
            |x: f64, n: f64| 2.0 * self.lateral_friction * n * self.smooth_sign(v_y + omega * x);
        let (f_left, f_right) = (side(half), side(-half));
        let (f_front, f_rear) = (axle(a_f, n_front), axle(-a_r, n_rear));
        let (f_x, f_y) = (f_left + f_right, f_front + f_rear);
        let m_r = a_f * f_front - a_r * f_rear - half * (f_left - f_right);
        Vector5::new(c * f_x - s * f_y, s * f_x + c * f_y, m_r, 0.0, 0.0)
    }

    fn smooth_sign(&self, v: f64) -> f64 {
        (v / self.sign_smoothing).tanh()
    }
}
