//! Terrain that changes under the robot: rectangular patches of other friction on the
//! smooth Coulomb terrain, blended smoothly at their edges (docs/model.md, Platform, "Terrain patches").

use crate::params::{check, non_negative, positive};
use crate::{CoulombTerrain, Error, Heading, PlatformParams, Terrain, Vector3};

/// A rectangle of the ground with its own friction coefficients. Inside it the coefficients
/// are the patch's; over `blend` metres outside each edge they change to the surrounding
/// ground's along a quintic `6t⁵ − 15t⁴ + 10t³`, which has zero first and second derivatives at
/// both ends: the resistance stays twice differentiable in the position, as the stiff solver
/// wants it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Patch {
    /// `[min, max]` of x in the world frame \[m\].
    pub x: [f64; 2],
    /// `[min, max]` of y in the world frame \[m\].
    pub y: [f64; 2],
    /// Longitudinal (rolling) resistance coefficient μ on the patch.
    pub longitudinal_friction: f64,
    /// Lateral sliding friction coefficient f on the patch.
    pub lateral_friction: f64,
    /// Width of the band outside the edges over which the coefficients change \[m\], > 0.
    pub blend: f64,
}

impl Patch {
    /// Checks the rectangle (finite, min < max), the coefficients (finite, ≥ 0) and the blend
    /// (finite, > 0: a sharp edge would make the dynamics discontinuous). Errors carry `index`.
    pub fn validate(&self, index: usize) -> Result<(), Error> {
        let at = |e: Error| match e {
            Error::InvalidParameter {
                name,
                value,
                allowed,
            } => Error::InvalidPatch {
                index,
                name,
                value,
                allowed,
            },
            other => other,
        };
        for (min, max, [lo, hi]) in [("x.0", "x.1", self.x), ("y.0", "y.1", self.y)] {
            check(min, lo, true, "a finite number").map_err(at)?;
            check(max, hi, hi > lo, "a finite number greater than the minimum").map_err(at)?;
        }
        non_negative("longitudinal_friction", self.longitudinal_friction).map_err(at)?;
        non_negative("lateral_friction", self.lateral_friction).map_err(at)?;
        positive("blend", self.blend).map_err(at)
    }

    /// How much of the patch is felt at `(x, y)`: 1 inside, 0 beyond the blend band, the
    /// product of the two edges' quintics in between.
    pub fn weight(&self, position: [f64; 2]) -> f64 {
        let edge = |v: f64, [lo, hi]: [f64; 2]| {
            let outside = (lo - v).max(v - hi).max(0.0);
            let t = (1.0 - outside / self.blend).max(0.0);
            t * t * t * (t * (6.0 * t - 15.0) + 10.0)
        };
        edge(position[0], self.x) * edge(position[1], self.y)
    }
}

/// The smooth Coulomb terrain ([`CoulombTerrain`]) with patches of other friction: at each position the
/// coefficients are the ground's, then each patch in turn pulls them towards its own by its
/// weight (a later patch lies on top of an earlier one). Gravity and the smooth sign are the
/// ground's everywhere. The coefficients stay ≥ 0, so the terrain still dissipates.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchedTerrain {
    ground: CoulombTerrain,
    patches: Vec<Patch>,
}

impl PatchedTerrain {
    /// The ground and its patches, each checked.
    pub fn new(ground: CoulombTerrain, patches: Vec<Patch>) -> Result<Self, Error> {
        ground.validate()?;
        for (i, p) in patches.iter().enumerate() {
            p.validate(i)?;
        }
        Ok(Self { ground, patches })
    }

    /// The coefficients `(μ, f)` at `position`.
    pub fn coefficients(&self, position: [f64; 2]) -> [f64; 2] {
        let mut mu = self.ground.longitudinal_friction;
        let mut f = self.ground.lateral_friction;
        for p in &self.patches {
            let w = p.weight(position);
            // As (1 − w) a + w b, so that w = 1 gives the patch's value exactly.
            mu = (1.0 - w) * mu + w * p.longitudinal_friction;
            f = (1.0 - w) * f + w * p.lateral_friction;
        }
        [mu, f]
    }
}

impl Terrain for PatchedTerrain {
    fn gravity(&self) -> f64 {
        self.ground.gravity
    }

    fn resistance(
        &self,
        platform: &PlatformParams,
        mass: f64,
        position: [f64; 2],
        heading: Heading,
        velocity: &Vector3,
    ) -> Vector3 {
        let [y_mu, y_f] = self
            .ground
            .unit_resistances(platform, mass, heading, velocity);
        let [mu, f] = self.coefficients(position);
        y_mu * mu + y_f * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn patch() -> Patch {
        Patch {
            x: [2.0, 6.0],
            y: [-1.0, 3.0],
            longitudinal_friction: 0.02,
            lateral_friction: 0.1,
            blend: 0.5,
        }
    }

    #[test]
    fn inside_outside_and_in_the_band() {
        let t = PatchedTerrain::new(CoulombTerrain::default(), vec![patch()]).unwrap();
        assert_eq!(t.coefficients([4.0, 1.0]), [0.02, 0.1]);
        assert_eq!(
            t.coefficients([2.0, -1.0]),
            [0.02, 0.1],
            "the corner is inside"
        );
        assert_eq!(
            t.coefficients([1.5, 1.0]),
            [0.1, 0.5],
            "the band's outer edge"
        );
        assert_eq!(t.coefficients([10.0, 10.0]), [0.1, 0.5]);
        // Half-way through the band the quintic is ½: the mean of the two.
        let [mu, f] = t.coefficients([6.25, 1.0]);
        assert!(
            (mu - 0.06).abs() < 1e-15 && (f - 0.3).abs() < 1e-15,
            "{mu} {f}"
        );
        // A quarter of the band outside the edge the patch weighs q(0.75) = 0.896484375.
        let [_, f] = t.coefficients([4.0, 3.125]);
        let q = 0.896484375;
        assert!((f - (0.5 + q * (0.1 - 0.5))).abs() < 1e-15, "{f}");
    }

    #[test]
    fn a_later_patch_lies_on_top() {
        let mut top = patch();
        top.x = [3.0, 4.0];
        top.lateral_friction = 0.9;
        let t = PatchedTerrain::new(CoulombTerrain::default(), vec![patch(), top]).unwrap();
        assert_eq!(t.coefficients([3.5, 1.0])[1], 0.9);
        assert_eq!(t.coefficients([5.0, 1.0])[1], 0.1);
    }

    #[test]
    fn bad_patches_are_named_with_their_index() {
        type Spoil = fn(&mut Patch);
        let cases: [(Spoil, &str); 5] = [
            (|p| p.x = [1.0, 1.0], "x.1"),
            (|p| p.y = [f64::NAN, 1.0], "y.0"),
            (|p| p.lateral_friction = -0.1, "lateral_friction"),
            (|p| p.blend = 0.0, "blend"),
            (
                |p| p.longitudinal_friction = f64::INFINITY,
                "longitudinal_friction",
            ),
        ];
        for (spoil, key) in cases {
            let mut p = patch();
            spoil(&mut p);
            let e = PatchedTerrain::new(CoulombTerrain::default(), vec![patch(), p]).unwrap_err();
            assert!(
                matches!(e, Error::InvalidPatch { index: 1, name, .. } if name == key),
                "{e:?}"
            );
        }
    }
}
