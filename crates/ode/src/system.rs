//! The right-hand side interface [`OdeSystem`], its default finite-difference Jacobian, and the
//! closure adapter [`FnSystem`].

use nalgebra::DMatrix;
use std::convert::Infallible;

/// A first-order system `y' = f(t, y)` whose state size is fixed when an integrator is made
/// (the length of its initial state), smooth in `t` and `y` between the restarts the driver
/// declares.
///
/// Only [`rhs`](OdeSystem::rhs) is required. Override [`jacobian`](OdeSystem::jacobian) when an
/// analytic `∂f/∂y` is cheaper or more accurate than `n` extra right-hand side calls; only the
/// implicit method [`Bdf`](crate::Bdf) asks for it, and rarely (see its docs).
///
/// The methods take `&mut self` so that a system can keep scratch space or counters; it must
/// still be a function of `(t, y)` alone between restarts: the integrators evaluate it at trial
/// points out of time order and discard rejected ones.
pub trait OdeSystem {
    /// Why the right-hand side could not be evaluated (say, a mass matrix that is not positive
    /// definite). The integrators stop at the first error and return it in
    /// [`OdeError::Rhs`](crate::OdeError::Rhs) together with the time of the failing call.
    type Error;

    /// Writes the derivative `f(t, y)` into `dy`; `y.len() == dy.len()` is the state size.
    ///
    /// # Errors
    /// Whatever the model reports; it is propagated to the caller unchanged.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error>;

    /// Writes the Jacobian `∂f/∂y` at `(t, y)` into `jac` (column-major, `n × n`, already
    /// sized), where `f = f(t, y)` is already known.
    ///
    /// `y` is lent mutably so that the default, [`finite_difference_jacobian`], can perturb it
    /// in place instead of allocating a copy; an implementation may change it during the call
    /// but must leave it as it found it, bit for bit.
    ///
    /// The default takes `n` calls of [`rhs`](OdeSystem::rhs). The implicit solver only needs
    /// an approximation (it is used in a simplified Newton iteration, never in the error
    /// estimate), so a cheap, slightly inaccurate Jacobian costs at most a few extra
    /// iterations.
    ///
    /// # Errors
    /// Errors of [`rhs`](OdeSystem::rhs), propagated.
    fn jacobian(
        &mut self,
        t: f64,
        y: &mut [f64],
        f: &[f64],
        jac: &mut DMatrix<f64>,
    ) -> Result<(), Self::Error> {
        finite_difference_jacobian(self, t, y, f, jac)
    }

    /// After the driver changed the system at `t` and restarts there warm
    /// ([`Stepper::restart_warm`](crate::Stepper::restart_warm)): turns `f`, the old system's
    /// slope at `(t, y)`, into the new one's in place, when the system knows the jump more
    /// cheaply than a new evaluation (a held input that enters affinely, say). Returns whether
    /// it did; the default does not, and the stepper evaluates `f(t, y)` afresh.
    ///
    /// # Errors
    /// Whatever the model reports, as for [`rhs`](OdeSystem::rhs).
    fn shift_slope(&mut self, t: f64, y: &[f64], f: &mut [f64]) -> Result<bool, Self::Error> {
        let _ = (t, y, f);
        Ok(false)
    }
}

/// Forward-difference approximation of `∂f/∂y` at `(t, y)` given `f = f(t, y)`, into `jac`
/// (`n × n`). `y` is perturbed one entry at a time and restored exactly, also on an error.
///
/// Column `j` uses the increment `δ_j = √ε · max(|y_j|, 1)`, rounded so that `y_j + δ_j` is
/// exactly representable (the usual trick that removes the representation error of the
/// increment from the quotient). This balances truncation (∝ δ) against cancellation
/// (∝ ε/δ) for states of order one and larger; tiny states get an absolute increment of
/// `√ε ≈ 1.5e-8`, which suits models written in SI units. The perturbed derivative is written
/// straight into column `j` (contiguous in column-major storage), so nothing is allocated.
///
/// # Errors
/// The first error of `sys.rhs`.
///
/// # Panics
/// If `jac` is not `n × n` for `n = y.len()`.
pub fn finite_difference_jacobian<S>(
    sys: &mut S,
    t: f64,
    y: &mut [f64],
    f: &[f64],
    jac: &mut DMatrix<f64>,
) -> Result<(), S::Error>
where
    S: OdeSystem + ?Sized,
{
    let n = y.len();
    assert_eq!(jac.shape(), (n, n), "the Jacobian must be n × n");
    let sqrt_eps = f64::EPSILON.sqrt();
    for j in 0..n {
        let y_j = y[j];
        y[j] = y_j + sqrt_eps * y_j.abs().max(1.0);
        let delta = y[j] - y_j;
        let column = &mut jac.as_mut_slice()[j * n..(j + 1) * n];
        let result = sys.rhs(t, y, column);
        y[j] = y_j;
        result?;
        for (jac_ij, f_i) in column.iter_mut().zip(f) {
            *jac_ij = (*jac_ij - f_i) / delta;
        }
    }
    Ok(())
}

/// Adapter that turns a closure `|t, y, dy|` writing `y'` into `dy` into an infallible
/// [`OdeSystem`].
///
/// ```
/// use mobman_ode::{FnSystem, OdeSystem};
///
/// let mut decay = FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0]);
/// let mut dy = [0.0];
/// decay.rhs(0.0, &[2.0], &mut dy).unwrap();
/// assert_eq!(dy[0], -2.0);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct FnSystem<F>(pub F);

impl<F> OdeSystem for FnSystem<F>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    type Error = Infallible;

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        (self.0)(t, y, dy);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A nonlinear pendulum-like system with a hand-derived Jacobian.
    fn rhs(y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1] * y[1] + y[0];
        dy[1] = -3.0 * y[0].sin() + 1e3 * y[1];
    }

    fn exact_jacobian(y: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[1.0, 2.0 * y[1], -3.0 * y[0].cos(), 1e3])
    }

    #[test]
    fn finite_differences_match_the_analytic_jacobian() {
        let mut sys = FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| rhs(y, dy));
        for y in [[0.3, -2.0], [1e3, 1e-9], [0.0, 0.0]] {
            let mut f = [0.0; 2];
            sys.rhs(0.0, &y, &mut f).unwrap();
            let mut jac = DMatrix::zeros(2, 2);
            let mut y_lent = y;
            sys.jacobian(0.0, &mut y_lent, &f, &mut jac).unwrap();
            assert_eq!(y_lent, y, "y is restored");
            let exact = exact_jacobian(&y);
            let err = (&jac - &exact).abs().max();
            assert!(
                err < 1e-5 * exact.abs().max().max(1.0),
                "y = {y:?}: {jac} vs {exact}"
            );
        }
    }

    #[test]
    fn finite_differences_propagate_rhs_errors_and_restore_y() {
        struct Failing;
        impl OdeSystem for Failing {
            type Error = &'static str;
            fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), &'static str> {
                if y[0] > 1.0 {
                    Err("too big")
                } else {
                    dy.copy_from_slice(y);
                    Ok(())
                }
            }
        }
        let mut y = [1.0];
        let mut jac = DMatrix::zeros(1, 1);
        assert_eq!(
            Failing.jacobian(0.0, &mut y, &[1.0], &mut jac),
            Err("too big")
        );
        assert_eq!(y, [1.0]);
    }
}
