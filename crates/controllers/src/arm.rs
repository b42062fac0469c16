//! The arm's reference motion behind a trait, and Slotine-Li (docs/model.md, Controllers: Slotine-Li).

use nalgebra::SVector;

use crate::{Error, JointReference, gain};

/// What the arm's reference gives the dynamic controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmReference<const N: usize> {
    /// `e_q = q_r − q_rd`.
    pub e_q: SVector<f64, N>,
    /// The reference joint rates `q̇_ref` the dynamic controller tracks.
    pub dq_ref: SVector<f64, N>,
    /// Their exact time derivative `q̈_ref`.
    pub ddq_ref: SVector<f64, N>,
}

/// A law that turns the desired joint motion and the measured joints into the reference rates
/// the dynamic controller tracks.
pub trait ArmReferenceLaw<const N: usize>: Send + Sync {
    /// The reference at measured joint angles `q_r` and rates `dq_r`.
    fn reference(
        &self,
        desired: &JointReference<N>,
        q_r: &SVector<f64, N>,
        dq_r: &SVector<f64, N>,
    ) -> ArmReference<N>;
}

/// The Slotine-Li reference `q̇_ref = q̇_rd − Λ e_q`, `q̈_ref = q̈_rd − Λ (q̇_r − q̇_rd)` with
/// `Λ = λ I`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlotineLi {
    lambda: f64,
}

impl SlotineLi {
    /// `lambda` in [`crate::GAIN_RANGE`].
    pub fn new(lambda: f64) -> Result<Self, Error> {
        Ok(Self {
            lambda: gain("lambda", lambda)?,
        })
    }
}

impl<const N: usize> ArmReferenceLaw<N> for SlotineLi {
    fn reference(
        &self,
        d: &JointReference<N>,
        q_r: &SVector<f64, N>,
        dq_r: &SVector<f64, N>,
    ) -> ArmReference<N> {
        let e_q = q_r - d.q;
        ArmReference {
            e_q,
            dq_ref: d.dq - self.lambda * e_q,
            ddq_ref: d.ddq - self.lambda * (dq_r - d.dq),
        }
    }
}
