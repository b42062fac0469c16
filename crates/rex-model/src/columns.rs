//! The pluggable third column of `G` and the factitious input direction `B3` (docs/model.md, Platform).

use std::fmt::Debug;

use crate::{Heading, PlatformParams, Vector5};

/// A choice of the third kinematic column `G3(θ)` and of the factitious input direction
/// `B3(θ)`. Both may depend on the heading θ only, as `A` does.
///
/// A choice is checked when a [`crate::Platform`] is built with it: `A G3 = 0`, rank `G` = 3,
/// `det B_e* ≠ 0`, the solvability condition of docs/model.md, Controllers: Factitious force on the platform's own inertia, and the
/// consistency of [`FactitiousColumns::g3_dtheta`] with `g3`.
pub trait FactitiousColumns: Debug + Send + Sync {
    /// The third column of `G` at heading `theta`.
    fn g3(&self, p: &PlatformParams, theta: f64) -> Vector5;
    /// Its derivative with respect to θ (needed for the exact `Ġ`).
    fn g3_dtheta(&self, p: &PlatformParams, theta: f64) -> Vector5;
    /// The direction `B3` in which the factitious force acts.
    fn b3(&self, p: &PlatformParams, theta: f64) -> Vector5;

    /// `(G3, ∂G3/∂θ, B3)` at once; override it when the three share work, such as the
    /// trigonometry of the heading, which the platform has computed already.
    fn all(&self, p: &PlatformParams, heading: Heading) -> [Vector5; 3] {
        let theta = heading.theta;
        [
            self.g3(p, theta),
            self.g3_dtheta(p, theta),
            self.b3(p, theta),
        ]
    }
}

/// The paper's choice: `G3 = (-sinθ, cosθ, 0, 0, 0)`, so η3 is the lateral velocity of the
/// centre of mass in the platform frame, and `B3 = (sinθ, -cosθ, 0, 0, 0)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PaperColumns;

impl FactitiousColumns for PaperColumns {
    fn g3(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        Vector5::new(-s, c, 0.0, 0.0, 0.0)
    }

    fn g3_dtheta(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        Vector5::new(-c, -s, 0.0, 0.0, 0.0)
    }

    fn b3(&self, _: &PlatformParams, theta: f64) -> Vector5 {
        let (s, c) = theta.sin_cos();
        Vector5::new(s, -c, 0.0, 0.0, 0.0)
    }

    fn all(&self, _: &PlatformParams, heading: Heading) -> [Vector5; 3] {
        let (s, c) = (heading.sin, heading.cos);
        [
            Vector5::new(-s, c, 0.0, 0.0, 0.0),
            Vector5::new(-c, -s, 0.0, 0.0, 0.0),
            Vector5::new(s, -c, 0.0, 0.0, 0.0),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_combined_evaluation_matches_the_single_ones() {
        let p = PlatformParams::default();
        for theta in [-3.0, -0.4, 0.0, 1.2, 2.9] {
            let [g3, dg3, b3] = PaperColumns.all(&p, Heading::new(theta));
            assert_eq!(g3, PaperColumns.g3(&p, theta));
            assert_eq!(dg3, PaperColumns.g3_dtheta(&p, theta));
            assert_eq!(b3, PaperColumns.b3(&p, theta));
        }
    }
}
