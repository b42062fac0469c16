//! Stepping integrators for systems `y' = f(t, y)` whose state size is known only at run time,
//! stiff or not. Usable alone: it depends on nalgebra (and thiserror for its error type) only.
//!
//! * [`Bdf`]: variable-order (1–5), variable-step NDF/BDF method with error control, for
//!   stiff systems. A port of SciPy's `solve_ivp(method="BDF")`
//!   (`scipy/integrate/_ivp/bdf.py`), which implements the numerical differentiation formulas
//!   of L. F. Shampine and M. W. Reichelt, "The MATLAB ODE Suite", *SIAM J. Sci. Comput.*
//!   18(1):1–22, 1997: quasi-constant step size in backward-difference form, simplified
//!   Newton iteration with a reused Jacobian and LU factorization, Jacobian refresh only when
//!   Newton converges slowly, order selection from the differences, and dense output from the
//!   interpolating polynomial.
//! * [`EmbeddedRk`]: explicit pairs with error control ([`Pair`]: Dormand–Prince 5(4), and
//!   classic RK4 with an FSAL stage and a third-order estimate), for non-stiff problems; a
//!   warm restart costs at most one right-hand side (none when the system can shift its old
//!   slope, [`OdeSystem::shift_slope`]), so they suit a plant integrated between the ticks of
//!   a sampled-data controller.
//! * [`Rk4`]: fixed-step classic Runge–Kutta, for comparisons (stable only below the
//!   stiffness limit of `dt`).
//!
//! A system implements [`OdeSystem`] (one required method, `rhs(t, y, dy)` on slices; the
//! Jacobian defaults to finite differences), or wraps a closure in [`FnSystem`]. The methods
//! are [`Stepper`]s, in the manner of diffsol's `OdeSolverMethod`: the caller owns the loop,
//! takes one accepted step at a time with [`Stepper::step`], reads the solution anywhere in
//! the last step with [`Stepper::interpolate`], ends steps exactly at the times it must stop
//! at with [`Stepper::set_stop_time`], and [`Stepper::restart`]s after a jump of `f`. A
//! stepper allocates its history, Jacobian, factorization and scratch once, when it is made;
//! stepping allocates nothing.
//!
//! Failures are values, never panics: [`OdeError`] says when and why (bad options, model
//! error, divergence, step size collapse). [`Stats`] counts the work.
//!
//! # Example
//! The Prothero–Robinson problem `y' = −λ (y − cos t) − sin t`, `y(0) = 1`, exact solution
//! `y = cos t`, is stiff for large `λ`: an explicit method needs `λ·t1/3` steps, the BDF a
//! few hundred. Here the right-hand side jumps at `t = 5` (the forcing `cos t` becomes
//! `cos t + 1`), so the driver stops there and restarts; samples come from the dense output.
//! ```
//! use mobman_ode::{Bdf, BdfOptions, FnSystem, Stepper, Tolerances};
//!
//! let lambda = 1e4;
//! let exact = |t: f64| t.cos() + if t >= 5.0 { 1.0 - (-lambda * (t - 5.0)).exp() } else { 0.0 };
//! let rhs = |offset: f64| {
//!     move |t: f64, y: &[f64], dy: &mut [f64]| {
//!         dy[0] = -lambda * (y[0] - t.cos() - offset) - t.sin()
//!     }
//! };
//! let options = BdfOptions::new(Tolerances::new(1e-8, 1e-10));
//! let mut sys = FnSystem(rhs(0.0));
//! let mut solver = Bdf::new(&mut sys, 0.0, &[1.0], &options)?;
//! let (mut samples, mut y, mut worst) = ((1..=40).map(|i| 0.25 * i as f64).peekable(), [0.0], 0.0_f64);
//! for (stop, next_offset) in [(5.0, Some(1.0)), (10.0, None)] {
//!     solver.set_stop_time(stop);
//!     while solver.t() < stop {
//!         let t = solver.step(&mut sys)?;
//!         // Every sample in the step just taken; one at the stop belongs to the next piece.
//!         while let Some(t_s) = samples.next_if(|&t_s| t_s <= t && t_s < stop) {
//!             solver.interpolate(t_s, &mut y);
//!             worst = worst.max((y[0] - exact(t_s)).abs());
//!         }
//!     }
//!     if let Some(offset) = next_offset {
//!         sys = FnSystem(rhs(offset));
//!         let y_stop = solver.state().to_vec();
//!         solver.restart(&mut sys, stop, &y_stop)?;
//!     }
//! }
//! assert!(worst < 1e-6, "{worst}");
//! assert!((solver.state()[0] - exact(10.0)).abs() < 1e-7);
//! assert!(solver.stats().steps < 2000, "{:?}", solver.stats());
//! # Ok::<(), mobman_ode::OdeError<std::convert::Infallible>>(())
//! ```
#![deny(missing_docs)]

mod bdf;
mod dopri;
mod error;
mod lu;
mod ndf;
mod options;
mod rk4;
mod support;
mod system;

pub use bdf::Bdf;
pub use dopri::{EmbeddedRk, Pair};
pub use error::OdeError;
pub use options::{BdfOptions, MIN_RTOL, Stats, Tolerances};
pub use rk4::Rk4;
pub use system::{FnSystem, OdeSystem, finite_difference_jacobian};

/// What a driver needs of a one-step method: [`Bdf`] and [`Rk4`] implement it (as inherent
/// methods too), so a loop over stop times, samples and restarts is written once.
pub trait Stepper {
    /// The time of the last accepted step (or of the start).
    fn t(&self) -> f64;
    /// The state at [`t`](Stepper::t).
    fn state(&self) -> &[f64];
    /// Work done since the stepper was made, over all restarts.
    fn stats(&self) -> Stats;
    /// Steps end exactly at `t_stop`, none goes past it; a step asked for at or after it is an
    /// error ([`OdeError::InvalidInterval`]).
    fn set_stop_time(&mut self, t_stop: f64);
    /// One accepted step; returns the new time.
    ///
    /// # Errors
    /// Those of the method ([`Bdf::step`], [`Rk4::step`]).
    fn step<S: OdeSystem>(&mut self, sys: &mut S) -> Result<f64, OdeError<S::Error>>;
    /// The state at `t` in the last step `[t_prev, t()]` into `out` (exactly the state at
    /// [`t`](Stepper::t)).
    fn interpolate(&self, t: f64, out: &mut [f64]);
    /// Starts afresh at `(t, y)` after a jump of `f`, keeping the buffers, the stop time and
    /// the statistics.
    ///
    /// # Errors
    /// Those of the method ([`Bdf::restart`], [`Rk4::restart`]).
    fn restart<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError<S::Error>>;
    /// A cheaper restart at `(t, y)` for a small jump of `f` (a sampled-data controller's new
    /// command): what the method can keep across it, it keeps. The default is
    /// [`restart`](Stepper::restart).
    ///
    /// # Errors
    /// Those of [`restart`](Stepper::restart).
    fn restart_warm<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError<S::Error>> {
        self.restart(sys, t, y)
    }
}
