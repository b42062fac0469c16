//! A third-party arm and controller written against mobman's public traits only: what a user
//! does to put their own arm on the skid-steering platform and to try their own controller.
//!
//! - [`PlanarArm`] implements [`mobman_dynamics::Arm`] for a planar 2R arm with point masses.
//! - [`CostTracking`] implements [`mobman_controllers::DynamicController`] with a state of two
//!   entries: the factitious force's η3r and the running tracking cost `∫ |w − w_r|² dt`.
//!
//! The closed loop runs them with the paper's platform and terrain; see `tests/closed_loop.rs`
//! (and `tests/arm.rs` for the checks an arm's model should pass).
//!
//! ```
//! use std::sync::Arc;
//!
//! use mobman_dynamics::Robot;
//! use nalgebra::SVector;
//! use rex_model::{CoulombTerrain, Platform, PlatformParams};
//! use toy_arm::PlanarArm;
//!
//! let arm = PlanarArm { lengths: [0.6, 0.4], masses: [3.0, 2.0] };
//! let platform = Platform::new(PlatformParams::default())?;
//! let robot = Robot::<2, 5>::new(platform, Arc::new(arm), Arc::new(CoulombTerrain::default()));
//! // Body coordinates (x, y, θ, q1, q2): the arm stretched out along the platform's x axis.
//! let q = SVector::from([1.0, 2.0, 0.0, 0.0, 0.0]);
//! assert!((robot.tool_point(&q) - nalgebra::Vector3::new(2.0, 2.0, 0.0)).norm() < 1e-12);
//! assert!(robot.reduced(&q, &SVector::zeros()).m_c.cholesky().is_some());
//! # Ok::<(), rex_model::Error>(())
//! ```
#![deny(missing_docs)]

mod arm;

pub use arm::PlanarArm;

use mobman_controllers::{ControlInput, ControlOutput, DynamicController, Error, FactitiousForce};

/// The factitious-force law, integrating besides η3r the running cost `∫ |e|² dt` of the
/// velocity error `e = w − w_r`.
#[derive(Clone, Debug, PartialEq)]
pub struct CostTracking {
    /// The law it wraps.
    pub inner: FactitiousForce,
}

impl<const N: usize, const W: usize> DynamicController<N, W> for CostTracking {
    fn control(
        &self,
        input: &ControlInput<'_, N, W>,
        state_dot: &mut [f64],
    ) -> Result<ControlOutput<N, W>, Error> {
        let (out, eta3r_dot) = self.inner.law(input, input.state[0], &input.model.f_c)?;
        state_dot[0] = eta3r_dot;
        state_dot[1] = (input.w - out.w_r).norm_squared();
        Ok(out)
    }

    fn state_names(&self) -> &[&'static str] {
        &["eta3r", "cost"]
    }
}
