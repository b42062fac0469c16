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
        let (s, c) = theta.sin_cos();
        let (v_x, v_y, omega) = (
            c * dq_m[0] + s * dq_m[1],
            -s * dq_m[0] + c * dq_m[1],
            dq_m[2],
        );
        let (n_front, n_rear) = self.normal_loads(p, mass);
        let (mut f_x, mut f_y, mut m_r) = (0.0, 0.0, 0.0);
        for (i, (x_i, y_i)) in p.contact_points().into_iter().enumerate() {
            let n_i = if i < 2 { n_front } else { n_rear };
            let f_xi = self.longitudinal_friction * n_i * self.smooth_sign(v_x - omega * y_i);
            let f_yi = self.lateral_friction * n_i * self.smooth_sign(v_y + omega * x_i);
            f_x += f_xi;
            f_y += f_yi;
            m_r += x_i * f_yi - y_i * f_xi;
        }
        Vector5::new(c * f_x - s * f_y, s * f_x + c * f_y, m_r, 0.0, 0.0)
    }

    fn smooth_sign(&self, v: f64) -> f64 {
        (v / self.sign_smoothing).tanh()
    }
}
