//! Embedded explicit Runge–Kutta pairs with error control, [`EmbeddedRk`] on a [`Pair`],
//! for non-stiff problems and for pieces so short that a restart must cost nothing (the plant
//! between two ticks of a sampled-data controller). The code is written for any FSAL pair;
//! Bogacki–Shampine 3(2) was measured and not kept (docs/performance.md).

use crate::options::invalid;
use crate::support::{
    InitialStepScratch, all_finite, check_before_stop, check_start, check_step, eval, rms_scaled,
    select_initial_step, step_floor,
};
use crate::{OdeError, OdeSystem, Stats, Stepper, Tolerances};

/// An embedded explicit Runge–Kutta pair whose last stage is evaluated at the new solution
/// (FSAL: it is the next step's first stage, and the error estimate uses it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pair {
    /// Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, Table II.5.2; SciPy's
    /// `RK45`): 7 stages, 6 new a step.
    DormandPrince54,
    /// The classic fourth-order Runge–Kutta method with a fifth, FSAL stage `f(t + h, y_new)`
    /// and the third-order embedded solution `b̂ = (1/6, 1/3, 1/3, 0, 1/6)`, which takes that
    /// stage in place of the fourth (order conditions in docs/model.md, Closed loop and
    /// integration): 5 stages, 4 new a step.
    Rk4Fsal43,
}

/// The coefficients of a [`Pair`].
struct Tableau {
    /// The order of the solution kept (the higher of the pair; local extrapolation).
    order: u32,
    /// `c_2 .. c_s`.
    c: &'static [f64],
    /// The rows `a_2 .. a_s` of the lower triangle; the last row is the solution's weights.
    a: &'static [&'static [f64]],
    /// The kept minus the embedded solution's weights, stages 1 to s.
    e: &'static [f64],
}

const DORMAND_PRINCE_54: Tableau = Tableau {
    order: 5,
    c: &[1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    a: &[
        &[1.0 / 5.0],
        &[3.0 / 40.0, 9.0 / 40.0],
        &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
        &[
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
        ],
        &[
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
        ],
        &[
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ],
    e: &[
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ],
};

const RK4_FSAL_43: Tableau = Tableau {
    order: 4,
    c: &[0.5, 0.5, 1.0, 1.0],
    a: &[
        &[0.5],
        &[0.0, 0.5],
        &[0.0, 0.0, 1.0],
        &[1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    ],
    e: &[0.0, 0.0, 0.0, 1.0 / 6.0, -1.0 / 6.0],
};

impl Pair {
    fn tableau(self) -> &'static Tableau {
        match self {
            Pair::DormandPrince54 => &DORMAND_PRINCE_54,
            Pair::Rk4Fsal43 => &RK4_FSAL_43,
        }
    }
}

/// Step-size control: safety factor and the bounds of the change per step.
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// An embedded explicit Runge–Kutta pair with error control on the tableau `T`: local
/// extrapolation (the higher-order solution is kept), the error of the embedded one controlled
/// in the weighted RMS norm of `atol + rtol max(|y|, |y_new|)` (as SciPy's `RK45`, `RK23`),
/// and a cubic Hermite dense output from the step's ends and slopes.
///
/// A [`restart`](Stepper::restart) chooses a fresh first step (one extra right-hand side); a
/// [`restart_warm`](Stepper::restart_warm) keeps the last step size and only evaluates the new
/// slope: after a small jump of `f` (a new held command) that is all a one-step method needs.
/// Explicit, so stable only for `h |λ|` of order 2-3: it suits non-stiff problems. Its buffers
/// are allocated in [`new`](EmbeddedRk::new); stepping allocates nothing.
pub struct EmbeddedRk {
    tableau: &'static Tableau,
    tol: Tolerances,
    max_step: f64,
    t: f64,
    t_stop: f64,
    /// The next trial step.
    h: f64,
    y: Vec<f64>,
    /// The slope at `(t, y)`.
    f: Vec<f64>,
    /// The last step, for dense output: its start, slope there and size.
    y_prev: Vec<f64>,
    f_prev: Vec<f64>,
    h_last: f64,
    /// Stages 2 to s (the last is the slope at the trial solution), the trial solution, the
    /// error weights and estimate.
    k: Vec<Vec<f64>>,
    y_new: Vec<f64>,
    scale: Vec<f64>,
    error: Vec<f64>,
    scratch: InitialStepScratch,
    stats: Stats,
}

impl EmbeddedRk {
    /// A stepper at `(t0, y0)` with tolerances `tol` and a largest step `max_step` (`> 0`,
    /// `f64::INFINITY` for none); evaluates `f(t0, y0)` and chooses the first step (two
    /// right-hand sides). No stop time is set.
    ///
    /// # Errors
    /// [`OdeError::InvalidOption`] for bad tolerances or `max_step`; [`OdeError::InvalidInterval`]
    /// for a `t0` that is not finite; [`OdeError::NonFinite`] for a `y0` that is not;
    /// [`OdeError::Rhs`].
    pub fn new<S: OdeSystem>(
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        pair: Pair,
        tol: Tolerances,
        max_step: f64,
    ) -> Result<Self, OdeError<S::Error>> {
        tol.validate()?;
        if !(max_step > 0.0) {
            return Err(invalid("max_step", max_step, "a step > 0"));
        }
        let n = y0.len();
        let zeros = || vec![0.0; n];
        let tableau = pair.tableau();
        let mut stepper = Self {
            tableau,
            tol,
            max_step,
            t: t0,
            t_stop: f64::INFINITY,
            h: 0.0,
            y: zeros(),
            f: zeros(),
            y_prev: zeros(),
            f_prev: zeros(),
            h_last: 0.0,
            k: tableau.a.iter().map(|_| zeros()).collect(),
            y_new: zeros(),
            scale: zeros(),
            error: zeros(),
            scratch: InitialStepScratch::new(n),
            stats: Stats::default(),
        };
        stepper.start(sys, t0, y0, None)?;
        Ok(stepper)
    }

    /// Moves to `(t, y)`, evaluates the slope there and takes `h` as the next trial step, or
    /// chooses one when `h` is `None`.
    fn start<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        h: Option<f64>,
    ) -> Result<(), OdeError<S::Error>> {
        check_start(t, y, self.y.len(), self.t_stop)?;
        self.t = t;
        self.h_last = 0.0;
        self.y.copy_from_slice(y);
        eval(sys, t, &self.y, &mut self.f, &mut self.stats)?;
        self.h = match h {
            Some(h) if h > 0.0 => h,
            _ => select_initial_step(
                sys,
                t,
                &self.y,
                &self.f,
                f64::INFINITY,
                self.max_step,
                self.tableau.order - 1,
                &self.tol,
                &mut self.scratch,
                &mut self.stats,
            )?,
        };
        Ok(())
    }

    /// One attempt with step `h` from `(t, y)`: the trial solution into `y_new` and its slope
    /// into the last stage; returns the error norm (infinite for a non-finite trial).
    fn attempt<S: OdeSystem>(&mut self, sys: &mut S, h: f64) -> Result<f64, OdeError<S::Error>> {
        let n = self.y.len();
        let tableau = self.tableau;
        for (stage, row) in tableau.a.iter().enumerate() {
            // Stage `stage + 2` from the slope at y (stage 1) and the stages before it.
            let (before, rest) = self.k.split_at_mut(stage);
            let target = if stage + 1 == tableau.a.len() {
                &mut self.y_new
            } else {
                &mut self.error
            };
            for i in 0..n {
                let mut sum = row[0] * self.f[i];
                for (a, k) in row[1..].iter().zip(before.iter()) {
                    sum += a * k[i];
                }
                target[i] = self.y[i] + h * sum;
            }
            if stage + 1 == tableau.a.len() && !all_finite(&self.y_new) {
                return Ok(f64::INFINITY);
            }
            let point = if stage + 1 == tableau.a.len() {
                &self.y_new
            } else {
                &self.error
            };
            eval(
                sys,
                self.t + tableau.c[stage] * h,
                point,
                &mut rest[0],
                &mut self.stats,
            )?;
        }
        for (i, s) in self.scale.iter_mut().enumerate() {
            *s = self.tol.atol + self.tol.rtol * self.y[i].abs().max(self.y_new[i].abs());
        }
        for i in 0..n {
            let mut sum = tableau.e[0] * self.f[i];
            for (e, k) in tableau.e[1..].iter().zip(&self.k) {
                sum += e * k[i];
            }
            self.error[i] = h * sum;
        }
        Ok(rms_scaled(&self.error, &self.scale))
    }
}

impl Stepper for EmbeddedRk {
    fn t(&self) -> f64 {
        self.t
    }

    fn state(&self) -> &[f64] {
        &self.y
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn set_stop_time(&mut self, t_stop: f64) {
        self.t_stop = t_stop;
    }

    /// One accepted step, at most to the stop time; returns the new time.
    ///
    /// # Errors
    /// [`OdeError::InvalidInterval`] at or after the stop time; [`OdeError::Rhs`];
    /// [`OdeError::StepSizeTooSmall`] when the error test cannot be met above
    /// `10 ε max(|t|, |t_stop|)`, [`OdeError::NonFinite`] when NaN or infinite values made the
    /// step shrink below it.
    fn step<S: OdeSystem>(&mut self, sys: &mut S) -> Result<f64, OdeError<S::Error>> {
        let t = self.t;
        check_before_stop(t, self.t_stop)?;
        let min_step = step_floor(t, self.t_stop, 0.0);
        let mut h = self.h.min(self.max_step);
        let mut rejected = false;
        let mut non_finite = false;
        loop {
            let to_stop = self.t_stop - t;
            // A step that would leave a sliver before the stop ends there instead.
            let last = h >= to_stop || h > 0.99 * to_stop;
            let h_try = if last { to_stop } else { h };
            check_step(t, h_try, min_step, non_finite)?;
            let error = self.attempt(sys, h_try)?;
            if error <= 1.0 {
                let factor = if error == 0.0 {
                    MAX_FACTOR
                } else {
                    (SAFETY * error.powf(-1.0 / f64::from(self.tableau.order)))
                        .clamp(MIN_FACTOR, MAX_FACTOR)
                };
                // No growth right after a rejection (Hairer's rule).
                let factor = if rejected { factor.min(1.0) } else { factor };
                self.h = (h_try * factor).min(self.max_step);
                // Keep the step size the error allows, not the one the stop cut short.
                if last && h_try < h {
                    self.h = self.h.max(h);
                }
                std::mem::swap(&mut self.y_prev, &mut self.y);
                std::mem::swap(&mut self.f_prev, &mut self.f);
                std::mem::swap(&mut self.y, &mut self.y_new);
                let last_stage = self.k.last_mut().expect("a pair has stages");
                std::mem::swap(&mut self.f, last_stage);
                self.h_last = h_try;
                self.t = if last { self.t_stop } else { t + h_try };
                self.stats.steps += 1;
                return Ok(self.t);
            }
            self.stats.rejected += 1;
            rejected = true;
            non_finite = !error.is_finite();
            let factor = if non_finite {
                MIN_FACTOR
            } else {
                (SAFETY * error.powf(-1.0 / f64::from(self.tableau.order))).max(MIN_FACTOR)
            };
            h = h_try * factor;
        }
    }

    /// The cubic Hermite interpolant of the last step from its ends and slopes (third order,
    /// continuous with the step ends), exactly the state at [`t`](Stepper::t).
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if t == self.t || self.h_last == 0.0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let h = self.h_last;
        let s = (t - (self.t - h)) / h;
        let (h00, h10) = (
            (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s),
            s * (1.0 - s) * (1.0 - s),
        );
        let (h01, h11) = (s * s * (3.0 - 2.0 * s), s * s * (s - 1.0));
        for (i, out) in out.iter_mut().enumerate() {
            *out = h00 * self.y_prev[i]
                + h10 * h * self.f_prev[i]
                + h01 * self.y[i]
                + h11 * h * self.f[i];
        }
    }

    /// Starts afresh at `(t, y)`: the slope there and a new first step (two right-hand sides).
    fn restart<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError<S::Error>> {
        self.start(sys, t, y, None)
    }

    /// Starts at `(t, y)` with the last step size: only the new slope is evaluated (one
    /// right-hand side), or, at the end of the last step, shifted from the old one when the
    /// system can ([`OdeSystem::shift_slope`]; no right-hand side).
    fn restart_warm<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError<S::Error>> {
        let h = self.h;
        if t == self.t && y == self.y.as_slice() {
            check_start(t, y, self.y.len(), self.t_stop)?;
            self.h_last = 0.0;
            if sys
                .shift_slope(t, &self.y, &mut self.f)
                .map_err(|source| OdeError::Rhs { t, source })?
            {
                return Ok(());
            }
        }
        self.start(sys, t, y, Some(h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;

    const PAIRS: [Pair; 2] = [Pair::DormandPrince54, Pair::Rk4Fsal43];

    fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
        FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = -y[0];
            dy[1] = y[0] - 2.0 * y[1];
        })
    }

    #[test]
    fn it_meets_its_tolerance_on_an_exact_solution() {
        // y1 = e^-t, y2 = e^-t − e^-2t from (1, 0).
        for (pair, rtol) in PAIRS
            .into_iter()
            .flat_map(|p| [(p, 1e-4), (p, 1e-7), (p, 1e-10)])
        {
            let mut sys = decay();
            let tol = Tolerances::new(rtol, rtol * 1e-3);
            let mut m =
                EmbeddedRk::new(&mut sys, 0.0, &[1.0, 0.0], pair, tol, f64::INFINITY).unwrap();
            m.set_stop_time(5.0);
            let mut worst = 0.0_f64;
            let mut y = [0.0; 2];
            while m.t() < 5.0 {
                let t = m.step(&mut sys).unwrap();
                let mid = t - 0.5 * m.h_last;
                m.interpolate(mid, &mut y);
                let exact = [(-mid).exp(), (-mid).exp() - (-2.0 * mid).exp()];
                worst = worst
                    .max((y[0] - exact[0]).abs())
                    .max((y[1] - exact[1]).abs());
            }
            assert_eq!(m.t(), 5.0);
            let exact = [(-5.0f64).exp(), (-5.0f64).exp() - (-10.0f64).exp()];
            let end = (m.state()[0] - exact[0])
                .abs()
                .max((m.state()[1] - exact[1]).abs());
            assert!(
                end < 20.0 * rtol,
                "{pair:?}, rtol {rtol}: end error {end:e}"
            );
            assert!(
                worst < 50.0 * rtol,
                "{pair:?}, rtol {rtol}: dense output error {worst:e}"
            );
        }
    }

    #[test]
    fn each_pair_has_its_order_on_fixed_steps() {
        // With a loose tolerance and max_step as the step, halving the step divides the end
        // error by about 2^p.
        for (pair, expected) in [
            (Pair::DormandPrince54, 25.0..40.0),
            (Pair::Rk4Fsal43, 13.0..19.0),
        ] {
            let error = |h: f64| {
                let mut sys = decay();
                let tol = Tolerances::new(0.5, 1.0);
                let mut m = EmbeddedRk::new(&mut sys, 0.0, &[1.0, 0.0], pair, tol, h).unwrap();
                m.h = h;
                m.set_stop_time(1.0);
                while m.t() < 1.0 {
                    m.step(&mut sys).unwrap();
                }
                (m.state()[0] - (-1.0f64).exp()).abs()
            };
            let ratio = error(0.1) / error(0.05);
            assert!(expected.contains(&ratio), "{pair:?}: ratio {ratio}");
        }
    }

    #[test]
    fn the_embedded_estimate_has_the_lower_order() {
        // One step of size h from y = 1 of y' = -y: the estimate is the local error of the
        // embedded solution, O(h^5) for Dormand–Prince's fourth-order one and O(h^4) for
        // RK4's third-order companion.
        for (pair, expected) in [
            (Pair::DormandPrince54, 28.0..36.0),
            (Pair::Rk4Fsal43, 14.0..18.0),
        ] {
            let estimate = |h: f64| {
                let mut sys = FnSystem(|_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0]);
                let tol = Tolerances::new(0.5, 1.0);
                let mut m = EmbeddedRk::new(&mut sys, 0.0, &[1.0], pair, tol, h).unwrap();
                m.attempt(&mut sys, h).unwrap()
            };
            let ratio = estimate(0.1) / estimate(0.05);
            assert!(expected.contains(&ratio), "{pair:?}: ratio {ratio}");
        }
    }

    #[test]
    fn a_warm_restart_keeps_the_step_and_costs_one_slope() {
        for pair in PAIRS {
            let mut sys = decay();
            let tol = Tolerances::new(1e-8, 1e-11);
            let mut m =
                EmbeddedRk::new(&mut sys, 0.0, &[1.0, 0.0], pair, tol, f64::INFINITY).unwrap();
            m.set_stop_time(0.5);
            while m.t() < 0.5 {
                m.step(&mut sys).unwrap();
            }
            let (h, evals) = (m.h, m.stats().rhs_evals);
            let y = m.state().to_vec();
            m.restart_warm(&mut sys, 0.5, &y).unwrap();
            assert_eq!((m.h, m.stats().rhs_evals), (h, evals + 1));
            m.restart(&mut sys, 0.5, &y).unwrap();
            assert_eq!(m.stats().rhs_evals, evals + 3);
        }
    }

    /// y' = -y + u with a held input u that the driver changes: the jump of `f` is the
    /// change of `u`, which the system adds to the old slope.
    struct Held {
        u: f64,
        previous: Option<f64>,
    }

    impl OdeSystem for Held {
        type Error = std::convert::Infallible;

        fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error> {
            dy[0] = -y[0] + self.u;
            Ok(())
        }

        fn shift_slope(&mut self, _t: f64, _y: &[f64], f: &mut [f64]) -> Result<bool, Self::Error> {
            Ok(match self.previous.take() {
                Some(u) => {
                    f[0] += self.u - u;
                    true
                }
                None => false,
            })
        }
    }

    #[test]
    fn a_shifted_slope_costs_no_evaluation_and_takes_the_same_steps() {
        for pair in PAIRS {
            let run = |shift: bool| {
                let mut sys = Held {
                    u: 0.0,
                    previous: None,
                };
                let tol = Tolerances::new(1e-8, 1e-11);
                let mut m =
                    EmbeddedRk::new(&mut sys, 0.0, &[1.0], pair, tol, f64::INFINITY).unwrap();
                for tick in 1..=10 {
                    let t = 0.1 * f64::from(tick);
                    m.set_stop_time(t);
                    while m.t() < t {
                        m.step(&mut sys).unwrap();
                    }
                    sys.previous = shift.then_some(sys.u);
                    sys.u = f64::from(tick).sin();
                    let y = m.state().to_vec();
                    m.restart_warm(&mut sys, t, &y).unwrap();
                }
                (m.state()[0], m.stats())
            };
            let ((shifted, with), (fresh, without)) = (run(true), run(false));
            assert_eq!(with.steps, without.steps);
            assert_eq!(with.rhs_evals + 10, without.rhs_evals);
            assert!(
                (shifted - fresh).abs() < 1e-15,
                "{pair:?}: {shifted} vs {fresh}"
            );
        }
    }
}
