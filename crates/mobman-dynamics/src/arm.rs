//! The arm behind a trait, and the paper's 5R as one implementation.

use std::fmt::Debug;

pub use arm5r_model::ArmTerms;
use arm5r_model::{ArmParams, Coefficients};
use nalgebra::{Isometry3, SMatrix, SVector, Vector3};
use rex_model::Heading;

use crate::Error;

/// A serial arm of `N` joints on the moving base, `W = N + 3`: what the assembled model needs of
/// it. The wheel angles are the platform's business; the arm sees only the body coordinates
/// `q = (x, y, θ, q1..qN)`.
///
/// Implementations must be pure functions of their arguments (the integrator evaluates them at
/// trial states out of time order) and must not allocate in [`Arm::dynamics`], which runs at
/// every right-hand side.
pub trait Arm<const N: usize, const W: usize>: Debug + Send + Sync {
    /// M, C, D at body coordinates `q` and velocities `dq`, for gravity `gravity` along −z;
    /// `heading` is θ = `q[2]` with its trigonometry.
    fn dynamics(
        &self,
        gravity: f64,
        heading: Heading,
        q: &SVector<f64, W>,
        dq: &SVector<f64, W>,
    ) -> ArmTerms<W>;

    /// The mass matrix alone at body coordinates `q` (what a jump of the inputs meets).
    /// Default: [`Arm::dynamics`] at rest.
    fn mass_matrix(&self, heading: Heading, q: &SVector<f64, W>) -> SMatrix<f64, W, W> {
        self.dynamics(0.0, heading, q, &SVector::zeros()).m
    }

    /// The potential energy `V(q)`, zero at the height of the platform frame's origin.
    fn potential_energy(&self, gravity: f64, q: &SVector<f64, W>) -> f64;

    /// The arm's total mass (it loads the wheels, docs/model.md, Platform).
    fn mass(&self) -> f64;

    /// The frames of the arm's bodies in the platform frame at joint angles `joints`, from the
    /// base outwards; for drawing the arm.
    fn link_frames(&self, joints: &SVector<f64, N>) -> Vec<Isometry3<f64>>;

    /// The tool point in the platform frame. Default: the origin of the last body's frame.
    fn tool_point(&self, joints: &SVector<f64, N>) -> Vector3<f64> {
        self.link_frames(joints)
            .last()
            .map_or_else(Vector3::zeros, |frame| frame.translation.vector)
    }
}

/// The paper's 5R arm (docs/model.md, The arm), its dynamics generated symbolically by `arm5r-model`.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm5R {
    params: ArmParams,
    /// The parameters combined into the coefficients of the generated terms, once; boxed, so
    /// that whoever holds an arm by value stays small.
    coefficients: Box<Coefficients>,
}

impl Default for Arm5R {
    /// The arm of the paper.
    fn default() -> Self {
        let params = ArmParams::default();
        Self {
            coefficients: Box::new(Coefficients::new(&params)),
            params,
        }
    }
}

impl Arm5R {
    /// The arm of `params`, checked: lengths, masses and box sides finite and > 0, the mount
    /// finite.
    pub fn new(params: ArmParams) -> Result<Self, Error> {
        // What each array's entries must be, besides finite.
        type Rule = (fn(f64) -> bool, &'static str);
        let positive: Rule = (|v| v > 0.0, "a finite number > 0");
        let finite: Rule = (|_| true, "a finite number");
        let checks: [(_, &[f64], Rule); 4] = [
            ("link_lengths", &params.link_lengths, positive),
            ("link_masses", &params.link_masses, positive),
            ("gripper_box", &params.gripper_box, positive),
            ("mount", &params.mount, finite),
        ];
        for (name, values, (ok, allowed)) in checks {
            let bad = values
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && ok(**v)));
            if let Some((index, &value)) = bad {
                return Err(Error::InvalidArmParameter {
                    name,
                    index,
                    value,
                    allowed,
                });
            }
        }
        Ok(Self {
            coefficients: Box::new(Coefficients::new(&params)),
            params,
        })
    }

    /// The arm's parameters.
    pub fn params(&self) -> &ArmParams {
        &self.params
    }
}

impl Arm<5, 8> for Arm5R {
    #[inline]
    fn dynamics(
        &self,
        gravity: f64,
        heading: Heading,
        q: &SVector<f64, 8>,
        dq: &SVector<f64, 8>,
    ) -> ArmTerms<8> {
        self.coefficients
            .dynamics(gravity, q, dq, (heading.sin, heading.cos))
    }

    fn mass_matrix(&self, _heading: Heading, q: &SVector<f64, 8>) -> SMatrix<f64, 8, 8> {
        self.coefficients.mass_matrix(q)
    }

    fn potential_energy(&self, gravity: f64, q: &SVector<f64, 8>) -> f64 {
        arm5r_model::potential_energy(&self.params, gravity, q)
    }

    fn mass(&self) -> f64 {
        self.params.total_mass()
    }

    fn link_frames(&self, joints: &SVector<f64, 5>) -> Vec<Isometry3<f64>> {
        arm5r_model::link_frames(&self.params, &joints.clone_owned().into()).to_vec()
    }

    fn tool_point(&self, joints: &SVector<f64, 5>) -> Vector3<f64> {
        arm5r_model::tool_point(&self.params, &joints.clone_owned().into())
    }
}
