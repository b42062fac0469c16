//! Integrators for small fixed-size systems `y' = f(t, y)` with `N` states, stiff or not.
//!
//! * [`bdf`]: variable-order (1–5), variable-step NDF/BDF method with error control, for
//!   stiff systems. A port of SciPy's `solve_ivp(method="BDF")`
//!   (`scipy/integrate/_ivp/bdf.py`), which implements the numerical differentiation formulas
//!   of L. F. Shampine and M. W. Reichelt, "The MATLAB ODE Suite", *SIAM J. Sci. Comput.*
//!   18(1):1–22, 1997: quasi-constant step size in backward-difference form, simplified
//!   Newton iteration with a reused Jacobian and LU factorization, Jacobian refresh only when
//!   Newton converges slowly, order selection from the differences, and dense output from the
//!   interpolating polynomial.
//! * [`dopri5`]: adaptive explicit Dormand–Prince 5(4), for non-stiff cross-checks.
//! * [`rk4_fixed`]: fixed-step classic Runge–Kutta, for comparisons (stable only below the
//!   stiffness limit of `dt`).
//!
//! A system implements [`OdeSystem`] (one required method; the Jacobian defaults to finite
//! differences), or wraps a closure in [`FnSystem`]. States are `SVector<f64, N>` and all
//! work happens on the stack: no integrator allocates. Each call integrates one smooth
//! segment `[t0, t1]` from scratch, reports the solution at caller-chosen sample times through
//! a callback (which may stop the run), and returns the state at `t1` with the work counters
//! [`Stats`]. A driver restarts at every discontinuity of `f`.
//!
//! Failures are values, never panics: [`OdeError`] says when and why (bad options, model
//! error, divergence, step size collapse).
//!
//! # Example
//! The Prothero–Robinson problem `y' = −λ (y − cos t) − sin t`, `y(0) = 1`, exact solution
//! `y = cos t`, is stiff for large `λ`: an explicit method needs `λ·t1/3` steps, the BDF a
//! few hundred.
//! ```
//! use mobman_sim::ode::{BdfOptions, FnSystem, Tolerances, bdf};
//! use nalgebra::SVector;
//! use std::ops::ControlFlow;
//!
//! let lambda = 1e4;
//! let mut sys = FnSystem(|t: f64, y: &SVector<f64, 1>| {
//!     SVector::from([-lambda * (y[0] - t.cos()) - t.sin()])
//! });
//! let opts = BdfOptions::new(Tolerances::new(1e-8, 1e-10));
//! let samples = [0.0, 2.5, 5.0, 7.5, 10.0];
//! let mut worst = 0.0_f64;
//! let (y, stats) = bdf(&mut sys, 0.0, SVector::from([1.0]), 10.0, &samples, &opts, |t, y| {
//!     worst = worst.max((y[0] - t.cos()).abs());
//!     ControlFlow::Continue(())
//! })?;
//! assert!((y[0] - 10f64.cos()).abs() < 1e-7 && worst < 1e-7);
//! assert!(stats.steps < 2000, "{stats:?}");
//! # Ok::<(), mobman_sim::ode::OdeError<std::convert::Infallible>>(())
//! ```

mod bdf;
mod error;
mod explicit;
mod lu;
mod ndf;
mod options;
mod support;
mod system;

pub use bdf::bdf;
pub use error::OdeError;
pub use explicit::{RK4_MAX_STEPS, dopri5, rk4_fixed};
pub use options::{AdaptiveOptions, BdfOptions, MIN_RTOL, Stats, Tolerances};
pub use system::{FnSystem, OdeSystem, finite_difference_jacobian};
