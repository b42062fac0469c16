//! The checks of values that no library makes (the name, the package folders, finite
//! references, the animation's frames, noise without a rate), and the scenario's keys of the
//! simulation's settings: the libraries check the rest when [`crate::build`] builds them (the
//! solver's tolerances, the duration, sampling, step, controller rate and noise, the initial
//! state), each once, and [`setting`] names their errors as the scenario file does, as
//! [`advice`] words what a divergence's message advises.

use mobman_ode::OdeError;
use mobman_sim::{Advice, InvalidSetting, Sensing, SimError, Solver};

use crate::error::Number;
use crate::{ArmTrajectory, Error, Output, Scenario, SensingSection, SolverSection};

/// What a scenario's `solver.max_step` may be.
const MAX_STEP: &str = "a finite number > 0";

/// `value` finite and `ok`, else an error keyed `key` saying what is `allowed`.
pub(crate) fn check(key: &str, value: f64, ok: bool, allowed: &str) -> Result<(), Error> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::invalid(key, Number(value), allowed))
    }
}

/// Each entry of `values` finite, an error keyed `key.i`.
pub(crate) fn finite_all(key: &str, values: &[f64]) -> Result<(), Error> {
    for (i, &v) in values.iter().enumerate() {
        check(&format!("{key}.{i}"), v, true, "a finite number")?;
    }
    Ok(())
}

/// The name names the default output directory `out/<name>`: a plain file name keeps every
/// output inside `out/` (a downloaded scenario cannot write elsewhere), and one that every file
/// system takes (255 bytes, no control characters) fails here rather than when a run writes.
fn plain_name(name: &str) -> Result<(), Error> {
    let plain = !name.is_empty()
        && name.len() <= 255
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\'])
        && !name.contains(char::is_control);
    if plain {
        Ok(())
    } else {
        Err(Error::invalid(
            "name",
            format!("{name:?}"),
            "a plain file name (it names the output directory out/<name>): not empty, not `.` \
             or `..`, at most 255 bytes, without `/`, `\\`, NUL or other control characters",
        ))
    }
}

/// Checks every value these tables hold, naming the first bad key.
pub(crate) fn values(s: &Scenario) -> Result<(), Error> {
    plain_name(&s.name)?;
    for (i, folder) in s.arm.package_dirs.iter().enumerate() {
        if !std::path::Path::new(folder).is_dir() {
            return Err(Error::invalid(
                format!("arm.package_dirs.{i}"),
                format!("\"{folder}\" (no such folder)"),
                "a folder holding ROS packages (`package://NAME/...` is looked up as \
                 FOLDER/NAME/...), relative to the scenario file",
            ));
        }
    }
    // A key not written is checked when the simulation is built, against the arm.
    fn written(values: &Option<Vec<f64>>) -> &[f64] {
        values.as_deref().unwrap_or_default()
    }
    if let ArmTrajectory::Sine {
        offset,
        amplitude,
        frequency,
    } = &s.arm_trajectory
    {
        finite_all("arm_trajectory.offset", written(offset))?;
        finite_all("arm_trajectory.amplitude", written(amplitude))?;
        finite_all("arm_trajectory.frequency", written(frequency))?;
    }
    // The solver may step without a limit, but summary.json records the scenario, and JSON has
    // no infinity: a scenario's largest step is finite (its range, > 0, is the solver's).
    if let SolverSection::Bdf(t) | SolverSection::Dopri5(t) | SolverSection::Rk43(t) = s.solver {
        check("solver.max_step", t.max_step, true, MAX_STEP)?;
    }
    let frames = s.output.animation_frames;
    if !Output::ANIMATION_FRAMES.contains(&frames) {
        let allowed = "an integer in [2, 100000]";
        return Err(Error::invalid("output.animation_frames", frames, allowed));
    }
    sensing(&s.sensing)
}

/// Noise is drawn at the controller's ticks: without a rate there is none (its ranges are the
/// simulation's, [`mobman_sim::Sensing::check`]).
fn sensing(s: &SensingSection) -> Result<(), Error> {
    let noise = [s.position, s.heading, s.joints, s.velocities];
    if s.rate.is_none() && noise.iter().any(|&v| v != 0.0) {
        let allowed = "0 unless `sensing.rate` is given: noise is drawn at the controller's ticks";
        return Err(Error::invalid("sensing", "(noise without a rate)", allowed));
    }
    Ok(())
}

/// What the message of a divergence of a run with `sensing` and `solver` advises: after a
/// blow-up, the stability limits of this setup (the sampled-data bound of the controller's
/// rate, docs/model.md, The gain K_d, and RK4's step); after a collapsed step, the tolerances.
pub(crate) fn advice(sensing: Option<&Sensing>, solver: &Solver) -> Advice {
    let mut blow_up = match sensing {
        // The 5R's lightest inertia, docs/model.md: λ_min(M_c*) = 0.0142 kg m².
        Some(&Sensing { rate, .. }) => format!(
            " (the controller holds each command for T = 1 / `sensing.rate` = {} s, which is \
             stable only if kd T / λ_min(M_c*) < 2 with `controller.kd` (the paper's 5R has \
             λ_min(M_c*) = 0.0142 kg m²: kd < {} at this rate) and κ T < 2 with \
             `controller.kd_inertia` = κ (docs/model.md, The gain K_d): lower the gain or raise \
             `sensing.rate`; else unstable gains or initial state",
            significant(1.0 / rate),
            significant(2.0 * 0.0142 * rate),
        ),
        None => " (unstable gains or initial state".to_string(),
    };
    if matches!(solver, Solver::Rk4 { .. }) {
        blow_up.push_str(
            "; or a `solver.step` above RK4's stability limit (about 1e-4 s for the paper's \
             gains in continuous control)",
        );
    }
    blow_up.push(')');
    Advice {
        blow_up,
        step_collapse: "; if the state below is still sound, loosen `solver.rtol` and \
                        `solver.atol`"
            .to_string(),
    }
}

/// `v` rounded to four significant digits, for a message (0.001, 28.4, 0.3333).
fn significant(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(3 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

/// An error of the simulation's settings, keyed as in the scenario file: the paths of
/// [`mobman_sim::Simulation`] are the scenario's keys, but for `output.sample_period` and the
/// noise, which `[sensing]` holds directly; the initial coordinates `q` are `initial.pose` and
/// `initial.arm`; the solver's options are keys of `[solver]` (RK4's `dt` is `solver.step`, and
/// `max_step` is finite, [`values`]).
pub(crate) fn setting(e: SimError) -> Error {
    match e {
        SimError::Invalid(InvalidSetting::Range {
            name,
            value,
            allowed,
        }) => {
            let key = match name {
                "sample_period" => "output.sample_period".to_string(),
                _ => name
                    .strip_prefix("sensing.noise.")
                    .map_or(name.to_string(), |group| format!("sensing.{group}")),
            };
            Error::invalid(key, Number(value), allowed)
        }
        SimError::Invalid(InvalidSetting::Initial { name, index, value }) => {
            let key = match (name, index) {
                ("q", 0..3) => format!("initial.pose.{index}"),
                ("q", _) => format!("initial.arm.{}", index - 3),
                _ => format!("initial.{name}.{index}"),
            };
            Error::invalid(key, Number(value), "a finite number")
        }
        SimError::Invalid(InvalidSetting::TooManySamples { duration }) => {
            let allowed = "at most 1e7 times `output.sample_period` (1e7 samples)";
            Error::invalid("duration", Number(duration), allowed)
        }
        SimError::Invalid(InvalidSetting::TooManyTicks { rate }) => {
            let allowed = "at most 1e8 / `duration` (1e8 controller ticks)";
            Error::invalid("sensing.rate", Number(rate), allowed)
        }
        SimError::Options(OdeError::InvalidOption {
            name,
            value,
            expected,
        }) => {
            let (name, expected) = match name {
                "dt" => ("step", expected),
                "max_step" => (name, MAX_STEP),
                _ => (name, expected),
            };
            Error::invalid(format!("solver.{name}"), Number(value), expected)
        }
        other => Error::invalid("solver", "(this choice)", &other.to_string()),
    }
}
