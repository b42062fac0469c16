//! Fixed-size conveniences for the tests, which state their problems with nalgebra's
//! `SVector`: a closure adapter and the one-interval integrators with `SVector` states. They
//! only copy between the vectors and the slices of the crate's API.
#![allow(dead_code)]

use mobman_ode::{BdfOptions, OdeError, OdeSystem, Stats};
use nalgebra::SVector;
use std::convert::Infallible;
use std::ops::ControlFlow;

/// A closure `|t, &y| -> y'` on `SVector<f64, N>` as an infallible [`OdeSystem`].
pub struct Fixed<const N: usize, F>(pub F);

impl<const N: usize, F> OdeSystem for Fixed<N, F>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    type Error = Infallible;

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy.copy_from_slice((self.0)(t, &SVector::from_column_slice(y)).as_slice());
        Ok(())
    }
}

type Solution<const N: usize, E> = Result<(SVector<f64, N>, Stats), OdeError<E>>;

/// [`mobman_ode::bdf`] with `SVector` states.
pub fn bdf<const N: usize, S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    samples: &[f64],
    opts: &BdfOptions,
    mut on_sample: impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Solution<N, S::Error> {
    let (y, stats) = mobman_ode::bdf(sys, t0, y0.as_slice(), t1, samples, opts, |t, y| {
        on_sample(t, &SVector::from_column_slice(y))
    })?;
    Ok((SVector::from_column_slice(&y), stats))
}

/// [`mobman_ode::rk4_fixed`] with `SVector` states.
pub fn rk4_fixed<const N: usize, S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    dt: f64,
    samples: &[f64],
    mut on_sample: impl FnMut(f64, &SVector<f64, N>) -> ControlFlow<()>,
) -> Solution<N, S::Error> {
    let (y, stats) = mobman_ode::rk4_fixed(sys, t0, y0.as_slice(), t1, dt, samples, |t, y| {
        on_sample(t, &SVector::from_column_slice(y))
    })?;
    Ok((SVector::from_column_slice(&y), stats))
}
