//! Controllers for a skid-steering mobile manipulator, behind small traits (docs/model.md, Controllers).
//!
//! - [`KinematicController`]: desired unicycle motion and the measured platform motion give the
//!   reference auxiliary velocities `η1r, η2r` and their exact time derivatives. [`Samson`]
//!   implements it (docs/model.md, Controllers: Samson).
//! - [`ArmReferenceLaw`]: the joints' reference `q̇_ref, q̈_ref`; [`SlotineLi`] implements it
//!   (docs/model.md, Controllers: Slotine-Li).
//! - [`DynamicController`]: the reduced model, the controller's own state and the references
//!   give side torques, joint torques and the rate of that state, whose size the controller
//!   declares. [`FactitiousForce`] implements it (docs/model.md, Controllers: Factitious force), holding the factitious input `u3`
//!   at zero for any admissible `(G3, B3)`; its state is η3r. [`AdaptiveFactitiousForce`]
//!   is the same law on terrain coefficients it estimates online (docs/adaptive.md); its state
//!   is `(η3r, μ̂, f̂)`.
//!
//! Arm-level types are generic over the number of joints `N` and of reduced velocities
//! `W = N + 3`.
//! - [`ArtificialConstraint`] with [`PointAhead`]: the classic rival, designed on an artificial
//!   constraint on lateral slip (after Caracciolo, De Luca and Iannitti, 1999).
//! - Desired motions with exact derivatives: [`Circle`], [`Square`] for the platform
//!   ([`PlatformTrajectory`]), [`SineArm`] for the joints ([`JointTrajectory`]).
//!
//! ```
//! use mobman_controllers::{Circle, KinematicController, PlatformTrajectory, Samson};
//!
//! let circle = Circle::new(10.0, 0.1)?;
//! let samson = Samson::new(1.0, 1.0, 0.387)?;
//! let desired = circle.desired(0.0, 0);
//! // On the desired path, at the desired speed, the reference is the desired motion itself.
//! let r = samson.reference(&desired, &[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0]);
//! assert!((r.eta_r[0] + r.eta_r[1] - 1.0).abs() < 1e-12);
//! # Ok::<(), mobman_controllers::Error>(())
//! ```
#![deny(missing_docs)]

mod adaptive;
mod arm;
mod artificial;
mod controller;
mod error;
mod factitious;
mod path;
mod samson;
mod spline;
mod trajectory;

pub use adaptive::{AdaptiveFactitiousForce, BOUNDARY_LAYER};
pub use arm::{ArmReference, ArmReferenceLaw, SlotineLi};
pub use artificial::{ArtificialConstraint, PointAhead};
pub use controller::{
    AntiWindup, Command, Controller, ControllerState, Controllers, Limits, Reference, References,
    StepController, StepOutput, Stepped,
};
pub use error::Error;
pub use factitious::{ControlInput, ControlOutput, Damping, DynamicController, FactitiousForce};
pub use path::{SplinePath, TableArm};
pub use samson::{KinematicController, KinematicReference, Samson, wrap_angle};
pub use trajectory::{
    Circle, JointReference, JointTrajectory, Line, PlatformTrajectory, SineArm, Square, Unicycle,
};

/// `value` if `ok`, else [`Error::InvalidParameter`] naming `name` and saying what is `allowed`.
fn check(name: &'static str, value: f64, ok: bool, allowed: &'static str) -> Result<f64, Error> {
    if ok {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}

/// Checks every entry of the array parameter `name` with `check` (which fails only with
/// [`Error::InvalidParameter`]), naming the first that fails ([`Error::InvalidEntry`]).
fn each(
    name: &'static str,
    values: &[f64],
    check: impl Fn(&'static str, f64) -> Result<f64, Error>,
) -> Result<(), Error> {
    for (index, &v) in (0..).zip(values) {
        if let Err(Error::InvalidParameter { value, allowed, .. }) = check(name, v) {
            return Err(Error::InvalidEntry {
                name,
                index,
                value,
                allowed,
            });
        }
    }
    Ok(())
}

/// Checks that a parameter is finite.
fn finite(name: &'static str, value: f64) -> Result<f64, Error> {
    check(name, value, value.is_finite(), "a finite number")
}

/// The range of every feedback gain (`k1`, `k2`, `kd`, `kd_inertia`, `lambda`), in SI units:
/// twelve orders of magnitude around the paper's 1 and 300, as for the platform's parameters.
/// Beyond 1e6 the closed loop is faster than any drive (and than a double-precision
/// integration can follow in reasonable time).
pub const GAIN_RANGE: std::ops::RangeInclusive<f64> = 1e-6..=1e6;

/// Checks that a gain is within [`GAIN_RANGE`].
fn gain(name: &'static str, value: f64) -> Result<f64, Error> {
    let allowed = "a number in [1e-6, 1e6]";
    check(name, value, GAIN_RANGE.contains(&value), allowed)
}

/// Checks that a parameter is finite and > 0 (`allowed` says so, with its unit if any).
fn positive_in(name: &'static str, value: f64, allowed: &'static str) -> Result<f64, Error> {
    check(name, value, value.is_finite() && value > 0.0, allowed)
}

/// Checks that a parameter is finite and > 0.
fn positive(name: &'static str, value: f64) -> Result<f64, Error> {
    positive_in(name, value, "a finite number > 0")
}

/// Checks that a parameter is finite and ≥ 0.
fn non_negative(name: &'static str, value: f64) -> Result<f64, Error> {
    check(
        name,
        value,
        value.is_finite() && value >= 0.0,
        "a finite number ≥ 0",
    )
}
