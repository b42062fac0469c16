//! From checked tables to the library objects: robot, references, controllers, solver and the
//! simulation. The libraries check the ranges of what they build; their errors come back keyed
//! by the scenario's dotted keys.

use std::sync::Arc;

use arm5r_model::ArmParams;
use mobman_controllers as ctl;
use mobman_dynamics::{Arm5R, Robot5R};
use mobman_ode::OdeError;
use mobman_sim::{
    Controllers, Initial, InvalidSetting, Noise, References, Sensing, SimError, Simulation, Solver,
};
use nalgebra::SVector;
use rex_model::{CoulombTerrain, PatchedTerrain, PlatformParams, Terrain};

use crate::error::Number;
use crate::sections::overridden;
use crate::{Arm, Dynamic, Error, Kinematic, Scenario, SolverSection, Trajectory};

/// The closed-loop simulation of a scenario whose other values [`crate::check`] has checked.
pub(crate) fn simulation(s: &Scenario) -> Result<Simulation<5, 8>, Error> {
    let ground = robot(&s.platform, &s.arm, &s.terrain.ground(), "")?;
    let plant = with_patches(ground.clone(), s)?;
    // The controller never sees patches: without a model of its own it believes the ground.
    let model = match controller_robot(s)? {
        None if !s.terrain.patch.is_empty() => Some(ground),
        model => model,
    };
    let believed = model.as_ref().unwrap_or(&plant);
    let platform: Box<dyn ctl::PlatformTrajectory> = match s.trajectory {
        Trajectory::Circle { radius, rate } => {
            Box::new(ctl::Circle::new(radius, rate).map_err(keyed("trajectory"))?)
        }
        Trajectory::Square { side, speed } => {
            Box::new(ctl::Square::new(side, speed).map_err(keyed("trajectory"))?)
        }
        Trajectory::Line { speed } => Box::new(ctl::Line::new(speed).map_err(keyed("trajectory"))?),
    };
    let a = &s.arm_trajectory;
    let joints = Box::new(ctl::SineArm::<5> {
        offset: a.offset.into(),
        amplitude: a.amplitude.into(),
        frequency: a.frequency.into(),
    });
    let c = &s.controller;
    let Kinematic::Samson { k1, k2 } = c.kinematic;
    let samson = ctl::Samson::new(k1, k2, believed.platform().params().half_width)
        .map_err(keyed("controller"))?;
    let (kinematic, dynamic): (
        Box<dyn ctl::KinematicController>,
        Box<dyn ctl::DynamicController<5, 8>>,
    ) = match c.dynamic {
        Dynamic::FactitiousForce { kd } => (
            Box::new(samson),
            Box::new(ctl::FactitiousForce::new(kd).map_err(keyed("controller"))?),
        ),
        Dynamic::ArtificialConstraint { kd, x0 } => (
            Box::new(ctl::PointAhead::new(samson, x0).map_err(keyed("controller"))?),
            Box::new(ctl::ArtificialConstraint::new(kd, x0).map_err(keyed("controller"))?),
        ),
        Dynamic::AdaptiveFactitiousForce {
            kd,
            adaptation_gain,
            estimate_bounds,
            leakage,
        } => (
            Box::new(samson),
            adaptive(s, kd, adaptation_gain, estimate_bounds, leakage)?,
        ),
    };
    let controllers = Controllers {
        kinematic,
        arm: Box::new(ctl::SlotineLi::new(c.lambda).map_err(keyed("controller"))?),
        dynamic,
    };
    let mut q = SVector::<f64, 8>::zeros();
    q.fixed_rows_mut::<3>(0).copy_from_slice(&s.initial.pose);
    q.fixed_rows_mut::<5>(3).copy_from_slice(&s.initial.arm);
    let initial = Initial::at_rest(q);
    let solver = match s.solver {
        SolverSection::Rk4 { step } => Solver::Rk4 { step },
        SolverSection::Bdf {
            rtol,
            atol,
            max_step,
        } => Solver::Bdf {
            rtol,
            atol,
            max_step,
        },
    };
    let n = &s.sensing;
    let sensing = n.rate.map(|rate| Sensing {
        rate,
        noise: Noise {
            position: n.position,
            heading: n.heading,
            joints: n.joints,
            velocities: n.velocities,
        },
        seed: n.seed,
    });
    Ok(Simulation {
        plant,
        model,
        references: References { platform, joints },
        controllers,
        initial,
        duration: s.duration,
        solver,
        sample_period: s.output.sample_period,
        sensing,
    })
}

/// An error of the simulation's settings, keyed as in the scenario file (the names of
/// [`mobman_sim::InvalidSetting`] are the scenario's keys; the solver's options are keys of
/// `[solver]`).
pub(crate) fn setting(e: SimError) -> Error {
    match e {
        SimError::Invalid(InvalidSetting {
            name,
            value,
            allowed,
        }) => Error::invalid(name, Number(value), allowed),
        SimError::Options(OdeError::InvalidOption {
            name,
            value,
            expected,
        }) => Error::invalid(format!("solver.{name}"), Number(value), expected),
        other => Error::invalid("solver", "(this choice)", &other.to_string()),
    }
}

/// A controller library's error, keyed under `table`.
fn keyed(table: &'static str) -> impl Fn(ctl::Error) -> Error {
    move |e| match e {
        ctl::Error::InvalidParameter {
            name,
            value,
            allowed,
        } => Error::invalid(format!("{table}.{name}"), Number(value), allowed),
        other => Error::invalid(table, "(this choice)", &other.to_string()),
    }
}

/// A robot from its three descriptions; errors are keyed under `prefix` (`""` for the plant).
pub(crate) fn robot(
    platform: &PlatformParams,
    arm: &Arm,
    terrain: &CoulombTerrain,
    prefix: &str,
) -> Result<Robot5R, Error> {
    let keyed = |table: &str, e: &rex_model::Error| match e {
        rex_model::Error::InvalidParameter {
            name,
            value,
            allowed,
        } => Error::invalid(format!("{prefix}{table}.{name}"), Number(*value), allowed),
        other => Error::invalid(
            format!("{prefix}{table}"),
            "(this choice)",
            &other.to_string(),
        ),
    };
    let platform = rex_model::Platform::new(platform.clone()).map_err(|e| keyed("platform", &e))?;
    terrain.validate().map_err(|e| keyed("terrain", &e))?;
    let arm = Arm5R::new(ArmParams {
        mount: arm.mount,
        link_lengths: arm.link_lengths,
        link_masses: arm.link_masses,
        gripper_box: arm.gripper_box,
    })
    .map_err(|e| match e {
        mobman_dynamics::Error::InvalidArmParameter {
            name,
            index,
            value,
            allowed,
        } => Error::invalid(
            format!("{prefix}arm.{name}.{index}"),
            Number(value),
            allowed,
        ),
        other => Error::invalid(format!("{prefix}arm"), "(this choice)", &other.to_string()),
    })?;
    Ok(Robot5R::new(
        platform,
        Arc::new(arm),
        Arc::new(terrain.clone()),
    ))
}

/// The controller's model of the robot: the plant's description with the overrides of
/// `[controller_model]`; `None` without that table (the controller then uses the plant).
pub(crate) fn controller_robot(s: &Scenario) -> Result<Option<Robot5R>, Error> {
    let Some(o) = &s.controller_model else {
        return Ok(None);
    };
    let platform = overridden(&s.platform, o.platform.as_ref(), "platform")?;
    let arm = overridden(&s.arm, o.arm.as_ref(), "arm")?;
    let terrain = overridden(&s.terrain.ground(), o.terrain.as_ref(), "terrain")?;
    robot(&platform, &arm, &terrain, "controller_model.").map(Some)
}

/// The adaptive factitious force on the controller's terrain (`[controller_model.terrain]`
/// over `[terrain]`), whose coefficients are its initial estimate; an initial estimate outside
/// `controller.estimate_bounds` is keyed where that coefficient was written.
fn adaptive(
    s: &Scenario,
    kd: f64,
    gain: [f64; 2],
    bounds: [[f64; 2]; 2],
    leakage: f64,
) -> Result<Box<dyn ctl::DynamicController<5, 8>>, Error> {
    let overrides = s.controller_model.as_ref().and_then(|o| o.terrain.as_ref());
    let terrain = overridden(&s.terrain.ground(), overrides, "terrain")?;
    let controller = ctl::AdaptiveFactitiousForce::new(kd, Arc::new(terrain), gain, bounds)
        .and_then(|c| c.with_leakage(leakage));
    controller
        .map(|c| Box::new(c) as Box<dyn ctl::DynamicController<5, 8>>)
        .map_err(|e| match e {
            ctl::Error::InvalidParameter {
                name: name @ ("longitudinal_friction" | "lateral_friction"),
                value,
                ..
            } => {
                let table = if overrides.is_some_and(|o| o.contains_key(name)) {
                    "controller_model.terrain"
                } else {
                    "terrain"
                };
                Error::invalid(
                    format!("{table}.{name}"),
                    Number(value),
                    "within `controller.estimate_bounds` (it is the adaptive controller's \
                     initial estimate)",
                )
            }
            other => keyed("controller")(other),
        })
}

/// The plant on the ground with `[[terrain.patch]]` laid on it (the robot itself when there are
/// none); errors are keyed `terrain.patch.<index>.<key>`.
pub(crate) fn with_patches(plant: Robot5R, s: &Scenario) -> Result<Robot5R, Error> {
    if s.terrain.patch.is_empty() {
        return Ok(plant);
    }
    let terrain =
        PatchedTerrain::new(s.terrain.ground(), s.terrain.patch.clone()).map_err(|e| match e {
            rex_model::Error::InvalidPatch {
                index,
                name,
                value,
                allowed,
            } => Error::invalid(
                format!("terrain.patch.{index}.{name}"),
                Number(value),
                allowed,
            ),
            other => Error::invalid("terrain.patch", "(this choice)", &other.to_string()),
        })?;
    let terrain: Arc<dyn Terrain> = Arc::new(terrain);
    Ok(plant.with_terrain(terrain))
}
