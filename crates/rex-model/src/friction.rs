//! The terrain behind a trait, and the smooth Coulomb model (docs/model.md, Platform, "Terrain").

use std::fmt::Debug;

use nalgebra::{SMatrix, SVector};

use crate::params::{non_negative, positive};
use crate::{Error, Heading, PlatformParams, Vector3};

/// What the ground does to the platform: gravity and the generalized resistance `F` of the
/// wheels' contact, on the platform's pose coordinates `(x, y, θ)` (its wheel entries are zero:
/// the contact forces do no work on the wheel angles, docs/model.md, Platform).
///
/// `F` stands on the left-hand side of the dynamics; a physical terrain dissipates,
/// `Fᵀ q̇ ≥ 0`.
pub trait Terrain: Debug + Send + Sync {
    /// Gravitational acceleration `g` [m/s²], pointing along −z.
    fn gravity(&self) -> f64;

    /// `F` at the position `(x, y)` and `heading`, for the pose velocity `velocity = (ẋ, ẏ, θ̇)`
    /// and a total mass `mass` resting on the wheels.
    fn resistance(
        &self,
        platform: &PlatformParams,
        mass: f64,
        position: [f64; 2],
        heading: Heading,
        velocity: &Vector3,
    ) -> Vector3;
}

/// A terrain whose resistance is linear in `P` parameters, `F = Y(q, q̇) p`, as an adaptive
/// controller needs it: [`LinearInParameters::regressor`] gives `Y`, and
/// `regressor(..) * parameters()` equals [`Terrain::resistance`].
pub trait LinearInParameters<const P: usize>: Terrain {
    /// The parameters `p` of this terrain.
    fn parameters(&self) -> SVector<f64, P>;

    /// The regressor `Y` (3 × P) at the same arguments as [`Terrain::resistance`].
    fn regressor(
        &self,
        platform: &PlatformParams,
        mass: f64,
        position: [f64; 2],
        heading: Heading,
        velocity: &Vector3,
    ) -> SMatrix<f64, 3, P>;
}

/// The default terrain (docs/model.md): static normal loads, Coulomb friction with the smooth sign
/// `tanh(v/ε)`, the same coefficients everywhere. Its fields are the keys of `[terrain]`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct CoulombTerrain {
    /// Gravitational acceleration `g` [m/s²].
    pub gravity: f64,
    /// Longitudinal (rolling) resistance coefficient `μ`.
    pub longitudinal_friction: f64,
    /// Lateral sliding friction coefficient `f`.
    pub lateral_friction: f64,
    /// Velocity scale `ε` of the smooth sign `tanh(v/ε)` [m/s].
    pub sign_smoothing: f64,
}

impl Default for CoulombTerrain {
    fn default() -> Self {
        Self {
            gravity: 9.81,
            longitudinal_friction: 0.1,
            lateral_friction: 0.5,
            sign_smoothing: 0.01,
        }
    }
}

impl CoulombTerrain {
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

    /// The two columns of the regressor: the resistance per unit `μ` and per unit `f`.
    ///
    /// The wheel at `(x_i, y_i)` slips by `v_x − ω y_i` along the platform and `v_y + ω x_i`
    /// across it: both wheels of a side slip alike along, both of an axle alike across, so four
    /// smooth signs serve the four wheels.
    pub(crate) fn unit_resistances(
        &self,
        p: &PlatformParams,
        mass: f64,
        heading: Heading,
        velocity: &Vector3,
    ) -> [Vector3; 2] {
        let (s, c) = (heading.sin, heading.cos);
        let (v_x, v_y, omega) = (
            c * velocity[0] + s * velocity[1],
            -s * velocity[0] + c * velocity[1],
            velocity[2],
        );
        let (n_front, n_rear) = self.normal_loads(p, mass);
        let (a_f, a_r, half) = (p.front_axle_distance, p.rear_axle_distance, p.half_width);
        let side = |y: f64| (n_front + n_rear) * self.smooth_sign(v_x - omega * y);
        let axle = |x: f64, n: f64| 2.0 * n * self.smooth_sign(v_y + omega * x);
        let (f_left, f_right) = (side(half), side(-half));
        let (f_front, f_rear) = (axle(a_f, n_front), axle(-a_r, n_rear));
        // In the world frame, with the moment about the centre of mass.
        let along = f_left + f_right;
        let across = f_front + f_rear;
        [
            Vector3::new(c * along, s * along, -half * (f_left - f_right)),
            Vector3::new(-s * across, c * across, a_f * f_front - a_r * f_rear),
        ]
    }

    fn smooth_sign(&self, v: f64) -> f64 {
        (v / self.sign_smoothing).tanh()
    }
}

impl Terrain for CoulombTerrain {
    fn gravity(&self) -> f64 {
        self.gravity
    }

    fn resistance(
        &self,
        platform: &PlatformParams,
        mass: f64,
        _position: [f64; 2],
        heading: Heading,
        velocity: &Vector3,
    ) -> Vector3 {
        let [y_mu, y_f] = self.unit_resistances(platform, mass, heading, velocity);
        y_mu * self.longitudinal_friction + y_f * self.lateral_friction
    }
}

impl LinearInParameters<2> for CoulombTerrain {
    /// `(μ, f)`: `longitudinal_friction`, `lateral_friction`.
    fn parameters(&self) -> SVector<f64, 2> {
        SVector::<f64, 2>::new(self.longitudinal_friction, self.lateral_friction)
    }

    fn regressor(
        &self,
        platform: &PlatformParams,
        mass: f64,
        _position: [f64; 2],
        heading: Heading,
        velocity: &Vector3,
    ) -> SMatrix<f64, 3, 2> {
        let [y_mu, y_f] = self.unit_resistances(platform, mass, heading, velocity);
        SMatrix::<f64, 3, 2>::from_columns(&[y_mu, y_f])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_regressor_reproduces_the_resistance() {
        let p = PlatformParams::default();
        let terrain = CoulombTerrain {
            longitudinal_friction: 0.37,
            lateral_friction: 0.81,
            ..CoulombTerrain::default()
        };
        for (theta, v) in [
            (0.3, [0.4, -0.2, 0.7]),
            (-2.0, [1e-3, 0.5, -0.1]),
            (5.0, [0.0; 3]),
        ] {
            let heading = Heading::new(theta);
            let v = Vector3::from(v);
            let f = terrain.resistance(&p, 70.0, [1.0, 2.0], heading, &v);
            let y = terrain.regressor(&p, 70.0, [1.0, 2.0], heading, &v);
            assert!((y * terrain.parameters() - f).norm() <= 1e-12 * (1.0 + f.norm()));
        }
    }
}
