//! A third-party arm and controller written against mobman's public traits only: what a user
//! does to put their own arm on the skid-steering platform and to try their own controller.
//!
//! - [`PlanarArm`] implements [`mobman_dynamics::Arm`] for a planar 2R arm with point masses.
//! - [`CostTracking`] implements [`mobman_controllers::DynamicController`] with a state of two
//!   entries: the factitious force's η3r and the running tracking cost `∫ |w − w_r|² dt`.
//!
//! The closed loop runs them with the paper's platform and terrain; see `tests/closed_loop.rs`.
#![deny(missing_docs)]

mod arm;

pub use arm::PlanarArm;

use mobman_controllers::{ControlInput, ControlOutput, DynamicController, Error, FactitiousForce};

/// The factitious-force law, integrating besides η3r the running cost `∫ |e|² dt` of the
/// velocity error `e = w − w_r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostTracking {
    /// The law it wraps.
    pub inner: FactitiousForce,
}

impl<const N: usize, const W: usize> DynamicController<N, W> for CostTracking {
    fn control(&self, input: &ControlInput<'_, N, W>) -> Result<ControlOutput<N, W>, Error> {
        let (mut out, eta3r_dot) = self.inner.law(input, input.state[0], &input.model.f_c)?;
        out.state_dot[0] = eta3r_dot;
        out.state_dot[1] = (input.w - out.w_r).norm_squared();
        Ok(out)
    }

    fn state_names(&self) -> &[&'static str] {
        &["eta3r", "cost"]
    }
}
