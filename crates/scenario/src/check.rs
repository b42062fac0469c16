//! The checks of values that no library makes (the name, finite references and initial state,
//! the scenario's ranges of the tolerances, noise without a rate); the libraries check the rest
//! when [`crate::build`] builds them, the simulation's settings (duration, sampling, step,
//! controller rate) included.

use crate::error::Number;
use crate::{ArmTrajectory, Error, Output, Scenario, SensingSection, SolverSection};

fn check(key: &str, value: f64, ok: bool, allowed: &str) -> Result<(), Error> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::invalid(key, Number(value), allowed))
    }
}

fn positive(key: &str, value: f64) -> Result<(), Error> {
    check(key, value, value > 0.0, "a finite number > 0")
}

/// Each entry of `values` finite, an error keyed `key.i`.
pub(crate) fn finite_all(key: &str, values: &[f64]) -> Result<(), Error> {
    for (i, &v) in values.iter().enumerate() {
        check(&format!("{key}.{i}"), v, true, "a finite number")?;
    }
    Ok(())
}

/// The name names the default output directory `out/<name>`: a plain file name keeps every
/// output inside `out/` (a downloaded scenario cannot write elsewhere).
fn plain_name(name: &str) -> Result<(), Error> {
    let plain =
        !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0']);
    if plain {
        Ok(())
    } else {
        Err(Error::invalid(
            "name",
            format!("{name:?}"),
            "a plain file name (it names the output directory out/<name>): not empty, not `.` \
             or `..`, without `/`, `\\` or NUL",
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
    finite_all("initial.pose", &s.initial.pose)?;
    finite_all("initial.arm", written(&s.initial.arm))?;
    if let SolverSection::Bdf {
        rtol,
        atol,
        max_step,
    }
    | SolverSection::Dopri5 {
        rtol,
        atol,
        max_step,
    }
    | SolverSection::Rk43 {
        rtol,
        atol,
        max_step,
    } = s.solver
    {
        let rtol_ok = (1e-13..1.0).contains(&rtol);
        check("solver.rtol", rtol, rtol_ok, "a number in [1e-13, 1)")?;
        positive("solver.atol", atol)?;
        positive("solver.max_step", max_step)?;
    }
    let frames = s.output.animation_frames;
    if !Output::ANIMATION_FRAMES.contains(&frames) {
        let allowed = "an integer in [2, 100000]";
        return Err(Error::invalid("output.animation_frames", frames, allowed));
    }
    sensing(&s.sensing)
}

fn sensing(s: &SensingSection) -> Result<(), Error> {
    let noise = [
        ("position", s.position),
        ("heading", s.heading),
        ("joints", s.joints),
        ("velocities", s.velocities),
    ];
    for (name, v) in noise {
        check(
            &format!("sensing.{name}"),
            v,
            v >= 0.0,
            "a finite number ≥ 0",
        )?;
    }
    if s.rate.is_none() && noise.iter().any(|&(_, v)| v != 0.0) {
        let allowed = "0 unless `sensing.rate` is given: noise is drawn at the controller's ticks";
        return Err(Error::invalid("sensing", "(noise without a rate)", allowed));
    }
    Ok(())
}
