//! The adaptive factitious force: the factitious-force law with the terrain's coefficients
//! estimated online (docs/adaptive.md).
//!
//! The terrain's resistance is linear in its coefficients, `F_pose = Y(q, q̇) θ` with
//! `θ = (μ, f)` ([`rex_model::LinearInParameters`]), so the reduced model's resistance is
//! `F_c* = (G_pᵀ F_pose, 0) = Y_c θ` with the mapped regressor `Y_c = (G_pᵀ Y, 0)` (`G_p` the
//! pose rows of `G`). The law uses `F̂_c* = Y_c θ̂` in the torques and in the `η̇3r` equation
//! that keeps `u3 = 0`; the closed loop is then `M_c* ė + C_c* e + K_d e = Y_c θ̃`,
//! `θ̃ = θ̂ − θ`. With `V = ½ eᵀ M_c* e + ½ θ̃ᵀ Γ⁻¹ θ̃` and `Ṁ_c* = C_c* + C_c*ᵀ`,
//! `V̇ = −eᵀ K_d e + θ̃ᵀ (Y_cᵀ e + Γ⁻¹ θ̂̇)`, so the update `θ̂̇ = −Γ Y_cᵀ e` leaves
//! `V̇ = −eᵀ K_d e`; a projection keeps `θ̂` within its bounds without spoiling the sign.

use std::sync::Arc;

use nalgebra::{SMatrix, SVector, Vector2};
use rex_model::LinearInParameters;

use crate::{
    ControlInput, ControlOutput, DynamicController, Error, FactitiousForce, check, non_negative,
};

/// The width of the projection's boundary layer, as a share of a bound's interval: the update
/// fades linearly to zero over this layer when it points outwards.
pub const BOUNDARY_LAYER: f64 = 0.01;

/// The factitious-force law on estimated terrain coefficients `θ̂ = (μ̂, f̂)`, updated by
/// `θ̂̇ = Proj(−Γ Y_cᵀ e)` with `e = w − w_r`. Its state is `(η3r, μ̂, f̂)`.
///
/// The projection, per coefficient with bounds `[lo, hi]` and layer `δ = BOUNDARY_LAYER
/// (hi − lo)`: an update `ν` pointing outwards is scaled by `clamp((hi − θ̂)/δ, 0, 1)` (or
/// `(θ̂ − lo)/δ` at the lower bound); an update pointing inwards is left alone. The estimate
/// never leaves `[lo, hi]`, the rate is Lipschitz in the state (the stiff solver needs no
/// switching), and while the truth lies in `[lo + δ, hi − δ]` the projection only adds a
/// non-positive term `θ̃ᵢ (Proj − ν)ᵢ / γᵢ` to `V̇`.
#[derive(Clone, Debug)]
pub struct AdaptiveFactitiousForce {
    law: FactitiousForce,
    terrain: Arc<dyn LinearInParameters<2>>,
    gain: [f64; 2],
    bounds: [[f64; 2]; 2],
    initial: [f64; 2],
    leakage: f64,
}

impl AdaptiveFactitiousForce {
    /// The factitious-force law `law` (any gain, [`FactitiousForce::with_damping`]) on the
    /// believed terrain `terrain` (its regressor, and its parameters as the initial estimate),
    /// with adaptation gains `Γ = diag(gain)` (finite, ≥ 0; 0 freezes that estimate) and
    /// `bounds` `[[μ_min, μ_max], [f_min, f_max]]` (finite, `0 ≤ min < max`, holding the
    /// initial estimate).
    pub fn new(
        law: FactitiousForce,
        terrain: Arc<dyn LinearInParameters<2>>,
        gain: [f64; 2],
        bounds: [[f64; 2]; 2],
    ) -> Result<Self, Error> {
        const GAIN: [&str; 2] = ["adaptation_gain.0", "adaptation_gain.1"];
        const LOWER: [&str; 2] = ["estimate_bounds.0.0", "estimate_bounds.1.0"];
        const UPPER: [&str; 2] = ["estimate_bounds.0.1", "estimate_bounds.1.1"];
        const INITIAL: [&str; 2] = ["longitudinal_friction", "lateral_friction"];
        let initial: [f64; 2] = terrain.parameters().into();
        for i in 0..2 {
            non_negative(GAIN[i], gain[i])?;
            let [lo, hi] = bounds[i];
            non_negative(LOWER[i], lo)?;
            let above = "a finite number greater than the lower bound";
            check(UPPER[i], hi, hi.is_finite() && hi > lo, above)?;
            let within = "within its `estimate_bounds` (the initial estimate)";
            let start = initial[i];
            check(INITIAL[i], start, (lo..=hi).contains(&start), within)?;
        }
        Ok(Self {
            law,
            terrain,
            gain,
            bounds,
            initial,
            leakage: 0.0,
        })
    }

    /// The σ-modification `θ̂̇ = Proj(−Γ (Y_cᵀ e + σ (θ̂ − θ̂(0))))` with `σ = leakage` (finite,
    /// ≥ 0; 0, the default, is the plain law): a pull back towards the initial estimate, for
    /// the studies of docs/adaptive.md. With σ > 0 `V̇ ≤ 0` no longer holds, only ultimate
    /// boundedness.
    pub fn with_leakage(mut self, leakage: f64) -> Result<Self, Error> {
        self.leakage = non_negative("leakage", leakage)?;
        Ok(self)
    }

    /// The mapped regressor `Y_c` on the η rows (3 × 2; the joint rows are zero) at the
    /// measured state, so that `Y_c θ` is `F_c*` of a terrain with coefficients `θ`.
    pub fn regressor<const N: usize, const W: usize>(
        &self,
        input: &ControlInput<'_, N, W>,
    ) -> SMatrix<f64, 3, 2> {
        let (g_p_t, y) = self.pose_regressor(input);
        g_p_t * y
    }

    /// `G_pᵀ` and the pose regressor `Y` at the measured state.
    fn pose_regressor<const N: usize, const W: usize>(
        &self,
        input: &ControlInput<'_, N, W>,
    ) -> (rex_model::Matrix3, SMatrix<f64, 3, 2>) {
        let (robot, q, dq) = (input.robot, input.q, &input.model.dq);
        let terms = robot.platform().heading_terms(q[2]);
        let y = self.terrain.regressor(
            robot.platform().params(),
            robot.total_mass(),
            [q[0], q[1]],
            terms.heading,
            &dq.fixed_rows::<3>(0).into_owned(),
        );
        (terms.g.fixed_rows::<3>(0).transpose(), y)
    }

    /// `F̂_c* = (G_pᵀ Y θ̂, 0)`, formed as the model forms `F_c*` (`Y θ̂` first, column by
    /// column as the terrain sums its parts), so that at the truth it is the same bits.
    fn estimated_resistance<const N: usize, const W: usize>(
        &self,
        input: &ControlInput<'_, N, W>,
        theta: &Vector2<f64>,
    ) -> (SVector<f64, W>, SMatrix<f64, 3, 2>) {
        let (g_p_t, y) = self.pose_regressor(input);
        let pose = y.column(0) * theta[0] + y.column(1) * theta[1];
        let mut f_c = SVector::<f64, W>::zeros();
        f_c.fixed_rows_mut::<3>(0).copy_from(&(g_p_t * pose));
        (f_c, g_p_t * y)
    }

    /// The projected update of coefficient `i` at estimate `value` for the raw rate `nu`.
    fn project(&self, i: usize, value: f64, nu: f64) -> f64 {
        let [lo, hi] = self.bounds[i];
        let layer = BOUNDARY_LAYER * (hi - lo);
        let room = if nu > 0.0 { hi - value } else { value - lo };
        nu * (room / layer).clamp(0.0, 1.0)
    }
}

impl<const N: usize, const W: usize> DynamicController<N, W> for AdaptiveFactitiousForce {
    fn control(
        &self,
        input: &ControlInput<'_, N, W>,
        state_dot: &mut [f64],
    ) -> Result<ControlOutput<N, W>, Error> {
        let theta = Vector2::new(input.state[1], input.state[2]);
        let (f_c, y_c) = self.estimated_resistance(input, &theta);
        let (out, eta3r_dot) = self.law.law(input, input.state[0], &f_c)?;
        let e = input.w - out.w_r;
        // θ̂̇ = Proj(−Γ Y_cᵀ e): Y_c acts on the η rows only.
        let drive = y_c.transpose() * e.fixed_rows::<3>(0);
        state_dot[0] = eta3r_dot;
        for i in 0..2 {
            let leak = self.leakage * (theta[i] - self.initial[i]);
            state_dot[1 + i] = self.project(i, theta[i], -self.gain[i] * (drive[i] + leak));
        }
        Ok(out)
    }

    fn state_names(&self) -> &[&'static str] {
        &["eta3r", "mu_hat", "f_hat"]
    }

    /// The estimates clamped into their bounds: the projection of the continuous law keeps
    /// them there, a rate held over a tick may not.
    fn project_state(&self, state: &mut [f64]) {
        for (i, [lo, hi]) in self.bounds.iter().enumerate() {
            state[1 + i] = state[1 + i].clamp(*lo, *hi);
        }
    }

    fn initial_state(&self, state: &mut [f64]) {
        state[0] = 0.0;
        state[1..3].copy_from_slice(&self.initial);
    }
}
