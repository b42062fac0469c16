//! The fixed-step classic Runge–Kutta stepper [`Rk4`], for non-stiff problems and comparisons:
//! on a stiff system its step is bounded by stability, not accuracy.

use crate::options::invalid;
use crate::support::{all_finite, check_before_stop, check_start, eval};
use crate::{OdeError, OdeSystem, Stats, Stepper};

/// Classic fourth-order Runge–Kutta (Hairer, Nørsett & Wanner, *Solving ODEs I*, Table II.1.2,
/// "the" Runge–Kutta method) on the grid `t_0 + i·dt` from the last (re)start `t_0`.
///
/// A step ends at the next grid point, or at the stop time if that comes first; such a short
/// step does not move the grid, so stopping at sample times leaves the global `O(dt⁴)` error
/// unchanged. Grid points are computed, not accumulated, so rounding does not drift. Stable
/// only for `dt·|λ| ≲ 2.8` for every eigenvalue `λ` of the Jacobian. Its buffers are
/// allocated in [`new`](Rk4::new); stepping allocates nothing.
pub struct Rk4 {
    dt: f64,
    t: f64,
    t_stop: f64,
    /// The grid's origin (the last (re)start) and the index of the last grid point reached.
    origin: f64,
    grid_index: u64,
    y: Vec<f64>,
    /// The last step, for dense output: its start, its size and its four stages.
    y_prev: Vec<f64>,
    h_last: f64,
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
    stats: Stats,
}

impl Rk4 {
    /// A stepper at `(t0, y0)` with step `dt`; no stop time is set. Evaluates nothing.
    ///
    /// # Errors
    /// [`OdeError::InvalidOption`] for `dt` not finite and `> 0`; [`OdeError::InvalidInterval`]
    /// for a `t0` that is not finite; [`OdeError::NonFinite`] for a `y0` that is not.
    pub fn new<E>(t0: f64, y0: &[f64], dt: f64) -> Result<Self, OdeError<E>> {
        Self::check_step(dt)?;
        let n = y0.len();
        let mut stepper = Self {
            dt,
            t: t0,
            t_stop: f64::INFINITY,
            origin: t0,
            grid_index: 0,
            y: vec![0.0; n],
            y_prev: vec![0.0; n],
            h_last: 0.0,
            k: std::array::from_fn(|_| vec![0.0; n]),
            stage: vec![0.0; n],
            stats: Stats::default(),
        };
        stepper.start(t0, y0)?;
        Ok(stepper)
    }

    /// Checks the step `dt` of [`new`](Rk4::new) alone (for a caller that checks its settings
    /// before it makes the stepper).
    ///
    /// # Errors
    /// [`OdeError::InvalidOption`] named `dt` for `dt` not finite and `> 0`.
    pub fn check_step<E>(dt: f64) -> Result<(), OdeError<E>> {
        if dt > 0.0 && dt.is_finite() {
            Ok(())
        } else {
            Err(invalid("dt", dt, "a finite step > 0"))
        }
    }

    fn start<E>(&mut self, t: f64, y: &[f64]) -> Result<(), OdeError<E>> {
        check_start(t, y, self.y.len(), self.t_stop)?;
        self.t = t;
        self.origin = t;
        self.grid_index = 0;
        self.h_last = 0.0;
        self.y.copy_from_slice(y);
        Ok(())
    }
}

impl Stepper for Rk4 {
    /// Moves to `(t, y)` and starts the grid there; evaluates nothing (a step has no memory but
    /// the grid).
    ///
    /// # Errors
    /// [`OdeError::InvalidInterval`] / [`OdeError::NonFinite`] as for [`new`](Rk4::new).
    ///
    /// # Panics
    /// If `y.len()` is not the state size.
    fn restart<S: OdeSystem>(
        &mut self,
        _sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError<S::Error>> {
        self.start(t, y)
    }

    /// Steps end exactly at `t_stop`, none goes past it. A step asked for at or after the stop
    /// time is an error.
    fn set_stop_time(&mut self, t_stop: f64) {
        self.t_stop = t_stop;
    }

    /// The time reached.
    fn t(&self) -> f64 {
        self.t
    }

    /// The state at [`t`](Rk4::t).
    fn state(&self) -> &[f64] {
        &self.y
    }

    /// Work done since the stepper was made (no rejections, Jacobians or LUs).
    fn stats(&self) -> Stats {
        self.stats
    }

    /// One step to the next grid point or the stop time; returns the new time.
    ///
    /// # Errors
    /// [`OdeError::InvalidInterval`] at or after the stop time; [`OdeError::Rhs`];
    /// [`OdeError::NonFinite`] with the start time of a step whose result is NaN or infinite.
    fn step<S: OdeSystem>(&mut self, sys: &mut S) -> Result<f64, OdeError<S::Error>> {
        let t = self.t;
        check_before_stop(t, self.t_stop)?;
        let grid_next = self.origin + (self.grid_index + 1) as f64 * self.dt;
        let t_next = grid_next.min(self.t_stop);
        let h = t_next - t;
        let [k1, k2, k3, k4] = &mut self.k;
        let (y, stage, stats) = (&self.y, &mut self.stage, &mut self.stats);
        eval(sys, t, y, k1, stats)?;
        for ((s, y), k) in stage.iter_mut().zip(y).zip(&*k1) {
            *s = y + k * (0.5 * h);
        }
        eval(sys, t + 0.5 * h, stage, k2, stats)?;
        for ((s, y), k) in stage.iter_mut().zip(y).zip(&*k2) {
            *s = y + k * (0.5 * h);
        }
        eval(sys, t + 0.5 * h, stage, k3, stats)?;
        for ((s, y), k) in stage.iter_mut().zip(y).zip(&*k3) {
            *s = y + k * h;
        }
        eval(sys, t + h, stage, k4, stats)?;
        for (i, s) in stage.iter_mut().enumerate() {
            *s = y[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0);
        }
        if !all_finite(stage) {
            return Err(OdeError::NonFinite { t });
        }
        if t_next >= grid_next {
            self.grid_index += 1;
        }
        self.stats.steps += 1;
        std::mem::swap(&mut self.y_prev, &mut self.y);
        std::mem::swap(&mut self.y, &mut self.stage);
        self.h_last = h;
        self.t = t_next;
        Ok(t_next)
    }

    /// The state at `t` in the last step into `out`: exactly the state at [`t`](Rk4::t), else
    /// the third-order continuous extension of the step's stages (Hairer, Nørsett & Wanner,
    /// §II.6): `y + h Σ b_i(θ) k_i` with `b_1 = θ − 3θ²/2 + 2θ³/3`, `b_2 = b_3 = θ² − 2θ³/3`,
    /// `b_4 = −θ²/2 + 2θ³/3`.
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if t == self.t || self.h_last == 0.0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let h = self.h_last;
        let theta = (t - (self.t - h)) / h;
        let (theta2, theta3) = (theta * theta, theta * theta * theta);
        let b1 = theta - 1.5 * theta2 + theta3 * (2.0 / 3.0);
        let b23 = theta2 - theta3 * (2.0 / 3.0);
        let b4 = -0.5 * theta2 + theta3 * (2.0 / 3.0);
        let [k1, k2, k3, k4] = &self.k;
        for (i, out) in out.iter_mut().enumerate() {
            *out = self.y_prev[i] + h * (b1 * k1[i] + b23 * (k2[i] + k3[i]) + b4 * k4[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;

    #[test]
    fn dense_output_matches_the_step_ends_and_is_third_order() {
        // y' = cos t over one step of 0.3.
        let mut sys = FnSystem(|t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = t.cos());
        let mut rk4 = Rk4::new::<()>(0.0, &[0.0], 0.3).unwrap();
        rk4.set_stop_time(1.0);
        let t = rk4.step(&mut sys).unwrap();
        assert_eq!(t, 0.3);
        assert_eq!(rk4.stats().rhs_evals, 4);
        let mut y = [0.0];
        rk4.interpolate(0.0, &mut y);
        assert_eq!(y[0], 0.0);
        rk4.interpolate(0.3, &mut y);
        assert_eq!(y, [rk4.state()[0]]);
        // The extension at θ → 1 agrees with the step itself.
        rk4.interpolate(0.3 * (1.0 - 1e-12), &mut y);
        assert!((y[0] - rk4.state()[0]).abs() < 1e-12);
        rk4.interpolate(0.15, &mut y);
        assert!((y[0] - 0.15f64.sin()).abs() < 1e-5, "{}", y[0]);
    }

    #[test]
    fn a_stop_splits_a_grid_step_without_moving_the_grid() {
        let mut sys = FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0]);
        let mut rk4 = Rk4::new::<()>(0.0, &[1.0], 0.25).unwrap();
        rk4.set_stop_time(0.1);
        assert_eq!(rk4.step(&mut sys).unwrap(), 0.1);
        rk4.set_stop_time(1.0);
        let times: Vec<f64> = (0..4).map(|_| rk4.step(&mut sys).unwrap()).collect();
        assert_eq!(times, [0.25, 0.5, 0.75, 1.0]);
        assert!(matches!(
            rk4.step(&mut sys),
            Err(OdeError::InvalidInterval { .. })
        ));
        // A restart moves the grid.
        rk4.restart(&mut sys, 1.1, &[0.5]).unwrap();
        rk4.set_stop_time(2.0);
        assert_eq!(rk4.step(&mut sys).unwrap(), 1.1 + 0.25);
    }
}
