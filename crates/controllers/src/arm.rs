//! The arm's reference motion: Slotine-Li (spec §6.2).

use rex_model::Vector5;

use crate::{Error, JointReference, positive};

/// What the arm's reference gives the dynamic controller.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArmReference {
    /// `e_q = q_r − q_rd`.
    pub e_q: Vector5,
    /// `q̇_ref = q̇_rd − Λ e_q`.
    pub dq_ref: Vector5,
    /// `q̈_ref = q̈_rd − Λ (q̇_r − q̇_rd)`.
    pub ddq_ref: Vector5,
}

/// The Slotine-Li reference with `Λ = λ I_5`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlotineLi {
    lambda: f64,
}

impl SlotineLi {
    /// `lambda > 0`.
    pub fn new(lambda: f64) -> Result<Self, Error> {
        Ok(Self {
            lambda: positive("lambda", lambda)?,
        })
    }

    /// The reference at measured joint angles `q_r` and rates `dq_r`.
    pub fn reference(&self, d: &JointReference, q_r: &Vector5, dq_r: &Vector5) -> ArmReference {
        let e_q = q_r - d.q;
        ArmReference {
            e_q,
            dq_ref: d.dq - self.lambda * e_q,
            ddq_ref: d.ddq - self.lambda * (dq_r - d.dq),
        }
    }
}
