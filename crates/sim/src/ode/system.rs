//! The right-hand side interface [`OdeSystem`], its default finite-difference Jacobian, and the
//! closure adapter [`FnSystem`].

use nalgebra::{SMatrix, SVector};
use std::convert::Infallible;

/// A first-order system `y' = f(t, y)` of `N` states, smooth in `t` and `y` on the interval
/// handed to an integrator.
///
/// Only [`rhs`](OdeSystem::rhs) is required. Override [`jacobian`](OdeSystem::jacobian) when an
/// analytic `∂f/∂y` is cheaper or more accurate than `N` extra right-hand side calls; only the
/// implicit method [`bdf`](super::bdf) asks for it, and rarely (see its docs).
///
/// The methods take `&mut self` so that a system can keep scratch space or counters; it must
/// still be a function of `(t, y)` alone: the integrators evaluate it at trial points out of
/// time order and discard rejected ones.
pub trait OdeSystem<const N: usize> {
    /// Why the right-hand side could not be evaluated (say, a mass matrix that is not positive
    /// definite). The integrators stop at the first error and return it in
    /// [`OdeError::Rhs`](super::OdeError::Rhs) together with the time of the failing call.
    type Error;

    /// The derivative `f(t, y)`.
    ///
    /// # Errors
    /// Whatever the model reports; it is propagated to the caller unchanged.
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> Result<SVector<f64, N>, Self::Error>;

    /// The Jacobian `∂f/∂y` at `(t, y)`, where `f = f(t, y)` is already known.
    ///
    /// The default is [`finite_difference_jacobian`]: forward differences, `N` calls of
    /// [`rhs`](OdeSystem::rhs). The implicit solver only needs an approximation (it is used in
    /// a simplified Newton iteration, never in the error estimate), so a cheap, slightly
    /// inaccurate Jacobian costs at most a few extra iterations.
    ///
    /// # Errors
    /// Errors of [`rhs`](OdeSystem::rhs), propagated.
    fn jacobian(
        &mut self,
        t: f64,
        y: &SVector<f64, N>,
        f: &SVector<f64, N>,
    ) -> Result<SMatrix<f64, N, N>, Self::Error> {
        finite_difference_jacobian(self, t, y, f)
    }
}

/// Forward-difference approximation of `∂f/∂y` at `(t, y)` given `f = f(t, y)`.
///
/// Column `j` uses the increment `δ_j = √ε · max(|y_j|, 1)`, rounded so that `y_j + δ_j` is
/// exactly representable (the usual trick that removes the representation error of the
/// increment from the quotient). This balances truncation (∝ δ) against cancellation
/// (∝ ε/δ) for states of order one and larger; tiny states get an absolute increment of
/// `√ε ≈ 1.5e-8`, which suits models written in SI units.
///
/// # Errors
/// The first error of `sys.rhs`.
pub fn finite_difference_jacobian<const N: usize, S>(
    sys: &mut S,
    t: f64,
    y: &SVector<f64, N>,
    f: &SVector<f64, N>,
) -> Result<SMatrix<f64, N, N>, S::Error>
where
    S: OdeSystem<N> + ?Sized,
{
    let sqrt_eps = f64::EPSILON.sqrt();
    let mut jac = SMatrix::<f64, N, N>::zeros();
    let mut y_pert = *y;
    for j in 0..N {
        let y_j = y[j];
        y_pert[j] = y_j + sqrt_eps * y_j.abs().max(1.0);
        let delta = y_pert[j] - y_j;
        let f_pert = sys.rhs(t, &y_pert)?;
        jac.set_column(j, &((f_pert - f) / delta));
        y_pert[j] = y_j;
    }
    Ok(jac)
}

/// Adapter that turns a closure `|t, &y| -> y'` into an infallible [`OdeSystem`].
///
/// ```
/// use mobman_sim::ode::{FnSystem, OdeSystem};
/// use nalgebra::SVector;
///
/// let mut decay = FnSystem(|_t: f64, y: &SVector<f64, 1>| -y);
/// let dy = decay.rhs(0.0, &SVector::from([2.0])).unwrap();
/// assert_eq!(dy[0], -2.0);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct FnSystem<F>(pub F);

impl<const N: usize, F> OdeSystem<N> for FnSystem<F>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    type Error = Infallible;

    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> Result<SVector<f64, N>, Infallible> {
        Ok((self.0)(t, y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    /// A nonlinear pendulum-like system with a hand-derived Jacobian.
    fn rhs(y: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(y[1] * y[1] + y[0], -3.0 * y[0].sin() + 1e3 * y[1])
    }

    fn exact_jacobian(y: &Vector2<f64>) -> Matrix2<f64> {
        Matrix2::new(1.0, 2.0 * y[1], -3.0 * y[0].cos(), 1e3)
    }

    #[test]
    fn finite_differences_match_the_analytic_jacobian() {
        let mut sys = FnSystem(|_t: f64, y: &Vector2<f64>| rhs(y));
        for y in [
            Vector2::new(0.3, -2.0),
            Vector2::new(1e3, 1e-9),
            Vector2::zeros(),
        ] {
            let f = sys.rhs(0.0, &y).unwrap();
            let jac = sys.jacobian(0.0, &y, &f).unwrap();
            let exact = exact_jacobian(&y);
            let err = (jac - exact).abs().max();
            assert!(
                err < 1e-5 * exact.abs().max().max(1.0),
                "y = {y}: {jac} vs {exact}"
            );
        }
    }

    #[test]
    fn finite_differences_propagate_rhs_errors() {
        struct Failing;
        impl OdeSystem<1> for Failing {
            type Error = &'static str;
            fn rhs(
                &mut self,
                _t: f64,
                y: &SVector<f64, 1>,
            ) -> Result<SVector<f64, 1>, &'static str> {
                if y[0] > 1.0 { Err("too big") } else { Ok(*y) }
            }
        }
        let y = SVector::from([1.0]);
        assert_eq!(Failing.jacobian(0.0, &y, &y), Err("too big"));
    }
}
