//! From checked tables to the library objects: robot, references, controllers, solver and the
//! simulation. The libraries check the ranges of what they build; their errors come back keyed
//! by the scenario's dotted keys.

use std::path::Path;
use std::sync::Arc;

use arm5r_model::ArmParams;
use mobman_controllers as ctl;
use mobman_dynamics::{Arm5R, Robot};
use mobman_sim::{Controllers, Initial, Noise, Pair, References, Sensing, Simulation, Solver};
use mobman_urdf::{Chain, ChainSpec, LoadedFiveR, Payload, UrdfArm};
use nalgebra::SVector;
use rex_model::{CoulombTerrain, PlatformParams, Terrain};

use crate::check::{advice, check, setting};
use crate::error::Number;
use crate::sections::overridden;
use crate::{
    Arm, Built, Dynamic, Error, JointTorque, Kd, Kinematic, Scenario, SolverSection, Tolerances,
    WithRobot,
};

/// The arm of an `[arm]` table, read and checked, its number of joints known only at run time.
pub(crate) enum ArmModel {
    /// The paper's 5R.
    FiveR(Arm5R),
    /// The 5R with a payload.
    LoadedFiveR(Box<LoadedFiveR>),
    /// A chain from a URDF file (boxed: much larger than the 5R).
    Urdf(Box<Chain>),
}

impl ArmModel {
    /// The number of joints.
    pub(crate) fn joints(&self) -> usize {
        match self {
            ArmModel::FiveR(_) | ArmModel::LoadedFiveR(_) => 5,
            ArmModel::Urdf(chain) => chain.len(),
        }
    }
}

/// Types an arm read at run time as the arm of `N` joints, errors keyed under the prefix.
/// Chosen where the size dispatch makes `N` a literal ([`dispatch`]): the 5R is an arm of
/// `N` joints only when `N` is 5.
type Typing<const N: usize, const W: usize> =
    fn(ArmModel, &str) -> Result<Arc<dyn mobman_dynamics::Arm<N, W>>, Error>;

/// A URDF arm as the arm of `N` joints; the 5R (whose size is not `N`) is an error keyed
/// `{prefix}arm`.
fn urdf_arm<const N: usize, const W: usize>(
    arm: ArmModel,
    prefix: &str,
) -> Result<Arc<dyn mobman_dynamics::Arm<N, W>>, Error> {
    let ArmModel::Urdf(chain) = arm else {
        return Err(Error::invalid(
            format!("{prefix}arm"),
            "(the 5R arm, 5 joints)",
            &format!("an arm of {N} joints, as the plant's"),
        ));
    };
    let file = chain.file.clone();
    let arm = UrdfArm::<N, W>::new(*chain).map_err(|source| Error::Urdf {
        file: None,
        key: format!("{prefix}arm.urdf"),
        urdf: file,
        cause: Box::new(source),
    })?;
    Ok(Arc::new(arm))
}

/// Any arm as the arm of 5 joints: the 5R itself, or a URDF arm ([`urdf_arm`]).
fn five_joint_arm(
    arm: ArmModel,
    prefix: &str,
) -> Result<Arc<dyn mobman_dynamics::Arm<5, 8>>, Error> {
    match arm {
        ArmModel::FiveR(arm) => Ok(Arc::new(arm)),
        ArmModel::LoadedFiveR(arm) => Ok(Arc::new(*arm)),
        urdf @ ArmModel::Urdf(_) => urdf_arm::<5, 8>(urdf, prefix),
    }
}

/// A scenario's plant typed by its arm's number of joints `N` (`W = N + 3`).
pub(crate) struct Plant<const N: usize, const W: usize> {
    /// The robot of `[platform]`, `[arm]` and `[terrain]` with its patches.
    pub(crate) robot: Robot<N, W>,
    /// The arm's URDF chain (`None` for the 5R), as read once.
    pub(crate) chain: Option<Chain>,
    /// How another arm (the controller's model of it) is typed at this size.
    typing: Typing<N, W>,
}

/// What is built on a scenario's plant, whatever its arm's size ([`dispatch`]).
pub(crate) trait Build: Sized {
    /// What is built.
    type Output;

    /// Builds on the plant.
    fn build<const N: usize, const W: usize>(
        self,
        plant: Plant<N, W>,
    ) -> Result<Self::Output, Error>;
}

/// Reads the arm of `arm`; errors are keyed under `prefix`.
pub(crate) fn arm_model(arm: &Arm, prefix: &str) -> Result<ArmModel, Error> {
    let payload = payload(arm, prefix)?;
    let Some(urdf) = &arm.urdf else {
        let five_r = five_r(arm, prefix)?;
        return Ok(match payload {
            Some(p) => ArmModel::LoadedFiveR(Box::new(LoadedFiveR::new(five_r, &p))),
            None => ArmModel::FiveR(five_r),
        });
    };
    // The mount is the scenario's, not the URDF file's: its errors are keyed here.
    crate::check::finite_all(&format!("{prefix}arm.mount"), &arm.mount)?;
    crate::check::finite_all(&format!("{prefix}arm.mount_rpy"), &arm.mount_rpy)?;
    let spec = ChainSpec {
        base_link: arm.base_link.clone(),
        tip_link: arm.tip_link.clone(),
        mount: arm.mount,
        mount_rpy: arm.mount_rpy,
    };
    Chain::load(Path::new(urdf), &spec)
        .map(|chain| match payload {
            Some(p) => chain.with_payload(&p),
            None => chain,
        })
        .map(|chain| ArmModel::Urdf(Box::new(chain)))
        .map_err(|source| Error::Urdf {
            file: None,
            key: format!("{prefix}arm.urdf"),
            urdf: urdf.into(),
            cause: Box::new(source),
        })
}

/// The payload of `arm`, checked; `None` without one or with mass 0 (so that a payload of 0
/// is no payload, bit for bit).
fn payload(arm: &Arm, prefix: &str) -> Result<Option<Payload>, Error> {
    let Some(p) = arm.payload else {
        return Ok(None);
    };
    let key = format!("{prefix}arm.payload");
    let allowed = "a finite number ≥ 0 [kg]";
    check(&format!("{key}.mass"), p.mass, p.mass >= 0.0, allowed)?;
    for (i, &v) in p.com.iter().enumerate() {
        check(&format!("{key}.com.{i}"), v, true, "a finite number [m]")?;
    }
    Ok((p.mass > 0.0).then_some(Payload {
        mass: p.mass,
        com: p.com,
    }))
}

/// Builds `b` on the plant of `s` (`[platform]`, `[arm]`, `[terrain]` with its patches) typed
/// by its number of joints: the one place where the run-time size becomes the const `N` (1 to
/// 7), by a match that calls the generic [`Build::build`].
pub(crate) fn dispatch<B: Build>(s: &Scenario, b: B) -> Result<B::Output, Error> {
    let arm = arm_model(&s.arm, "")?;
    let chain = match &arm {
        ArmModel::Urdf(chain) => Some(Chain::clone(chain)),
        ArmModel::FiveR(_) | ArmModel::LoadedFiveR(_) => None,
    };
    macro_rules! sizes {
        ($($n:literal => $w:literal),*) => {
            match arm.joints() {
                5 => b.build(plant(s, arm, chain, five_joint_arm)?),
                $($n => b.build(plant::<$n, $w>(s, arm, chain, urdf_arm::<$n, $w>)?),)*
                n => unreachable!("mobman-urdf gives 1 to {} joints, not {n}", mobman_urdf::MAX_JOINTS),
            }
        };
    }
    sizes!(1 => 4, 2 => 5, 3 => 6, 4 => 7, 6 => 9, 7 => 10)
}

/// The plant of `s` with the arm `arm` typed by `typing`.
fn plant<const N: usize, const W: usize>(
    s: &Scenario,
    arm: ArmModel,
    chain: Option<Chain>,
    typing: Typing<N, W>,
) -> Result<Plant<N, W>, Error> {
    let robot = robot(&s.platform, arm, typing, &s.terrain.ground(), "")?;
    Ok(Plant {
        robot: with_patches(robot, s)?,
        chain,
        typing,
    })
}

/// A [`WithRobot`] visitor as a build on the plant's robot alone.
pub(crate) struct Visit<V>(pub(crate) V);

impl<V: WithRobot> Build for Visit<V> {
    type Output = Result<V::Output, V::Error>;

    fn build<const N: usize, const W: usize>(
        self,
        plant: Plant<N, W>,
    ) -> Result<Self::Output, Error> {
        Ok(self.0.with(plant.robot))
    }
}

/// The build of [`Scenario::build`].
pub(crate) struct Simulate<'s>(pub(crate) &'s Scenario);

impl Build for Simulate<'_> {
    type Output = Built;

    fn build<const N: usize, const W: usize>(self, plant: Plant<N, W>) -> Result<Built, Error> {
        let chain = plant.chain.clone();
        let platform = plant.robot.platform().params().clone();
        let total_mass = plant.robot.total_mass();
        Ok(Built::new(
            Box::new(validated(self.0, plant)?),
            chain,
            platform,
            total_mass,
        ))
    }
}

/// The build of [`Scenario::controller`]: the stepped controller.
pub(crate) struct Stepping<'s>(pub(crate) &'s Scenario);

impl Build for Stepping<'_> {
    type Output = Box<dyn ctl::StepController>;

    fn build<const N: usize, const W: usize>(
        self,
        plant: Plant<N, W>,
    ) -> Result<Box<dyn ctl::StepController>, Error> {
        let simulation = validated(self.0, plant)?;
        let rate = simulation.sensing.map_or(f64::NAN, |s| s.rate);
        let stepped = ctl::Stepped::new(simulation.controller, rate).map_err(keyed("sensing"))?;
        Ok(Box::new(stepped))
    }
}

/// The build of [`Scenario::plant`]: the plant for an outside controller.
pub(crate) struct Outside<'s>(pub(crate) &'s Scenario);

impl Build for Outside<'_> {
    type Output = Box<dyn mobman_sim::PlantStep>;

    fn build<const N: usize, const W: usize>(
        self,
        plant: Plant<N, W>,
    ) -> Result<Box<dyn mobman_sim::PlantStep>, Error> {
        Ok(Box::new(mobman_sim::PlantRun::new(validated(
            self.0, plant,
        )?)))
    }
}

/// The build of [`Scenario::external`]: the controller, sensing and report for an outside
/// plant, with its extra columns.
pub(crate) struct External<'s>(pub(crate) &'s Scenario, pub(crate) Vec<String>);

impl Build for External<'_> {
    type Output = Box<dyn mobman_sim::ExternalStep>;

    fn build<const N: usize, const W: usize>(
        self,
        plant: Plant<N, W>,
    ) -> Result<Box<dyn mobman_sim::ExternalStep>, Error> {
        let run =
            mobman_sim::ExternalRun::new(validated(self.0, plant)?, self.1).map_err(setting)?;
        Ok(Box::new(run))
    }
}

/// The build of [`Scenario::plant_joints`].
pub(crate) struct Joints;

impl Build for Joints {
    type Output = usize;

    fn build<const N: usize, const W: usize>(self, _: Plant<N, W>) -> Result<usize, Error> {
        Ok(N)
    }
}

/// The simulation of `s` on `plant`, its settings checked: what every visitor builds on.
fn validated<const N: usize, const W: usize>(
    s: &Scenario,
    plant: Plant<N, W>,
) -> Result<Simulation<N, W>, Error> {
    let simulation = simulation(s, plant)?;
    simulation.validate().map_err(setting)?;
    Ok(simulation)
}

/// `values` as a vector of the arm's `N` joints; an error names the key and both lengths, or
/// says that the key is required (`None`: not written, and the arm is not the 5R, whose
/// defaults [`crate::document`] fills in).
pub(crate) fn per_joint<const N: usize>(
    key: &str,
    values: Option<&[f64]>,
) -> Result<SVector<f64, N>, Error> {
    let Some(values) = values else {
        let message = format!(
            "required for this arm of {N} joints: an array of {N} numbers, one per joint (only the 5R's per-joint keys have defaults)"
        );
        return Err(Error::schema(key, None, message));
    };
    if values.len() == N {
        return Ok(SVector::from_column_slice(values));
    }
    Err(wrong_length(
        key,
        values,
        &format!("an array of {N} numbers (one per joint of the arm)"),
    ))
}

/// The array `values` of `key` has the wrong length: what was written and what is `expected`.
fn wrong_length(key: &str, values: &[f64], expected: &str) -> Error {
    let written: Vec<String> = values.iter().map(|v| Number(*v).to_string()).collect();
    let message = format!("invalid length {}, expected {expected}", values.len());
    Error::schema(key, Some(format!("[{}]", written.join(", "))), message)
}

/// The closed-loop simulation of a scenario whose other values [`crate::check`] has checked,
/// on its plant.
fn simulation<const N: usize, const W: usize>(
    s: &Scenario,
    Plant {
        robot: plant,
        chain,
        typing,
    }: Plant<N, W>,
) -> Result<Simulation<N, W>, Error> {
    let arm_initial = per_joint::<N>("initial.arm", s.initial.arm.as_deref())?;
    // The controller never sees patches: without a model of its own it believes the ground.
    let model = match controller_robot(s, typing)? {
        None if !s.terrain.patch.is_empty() => {
            Some(plant.with_terrain(Arc::new(s.terrain.ground())))
        }
        model => model,
    };
    let believed = model.as_ref().unwrap_or(&plant);
    let platform = crate::references::platform(s)?;
    let joints = crate::references::joints::<N>(s)?;
    let c = &s.controller;
    let Kinematic::Samson { k1, k2 } = c.kinematic;
    let samson = ctl::Samson::new(k1, k2, believed.platform().params().half_width)
        .map_err(keyed("controller"))?;
    let (kinematic, dynamic): (
        Box<dyn ctl::KinematicController>,
        Box<dyn ctl::DynamicController<N, W>>,
    ) = match &c.dynamic {
        Dynamic::FactitiousForce { kd, kd_inertia } => (
            Box::new(samson),
            Box::new(
                ctl::FactitiousForce::with_damping(damping::<W>(kd, *kd_inertia)?)
                    .map_err(keyed("controller"))?,
            ),
        ),
        Dynamic::ArtificialConstraint { kd, kd_inertia, x0 } => {
            let kd = match (kd, kd_inertia) {
                (Some(Kd::Scalar(kd)), None) => *kd,
                (_, Some(kappa)) => {
                    return Err(Error::invalid(
                        "controller.kd_inertia",
                        Number(*kappa),
                        "left out for dynamic = \"artificial-constraint\": its law acts on \
                         (v1, v2, q̇_r), and an inertia-shaped gain is derived only for the \
                         factitious force (docs/model.md, Controllers); give `kd`",
                    ));
                }
                _ => {
                    return Err(Error::invalid(
                        "controller.kd",
                        "(an array)",
                        "a number for dynamic = \"artificial-constraint\" (a diagonal K_d is \
                         for the factitious force)",
                    ));
                }
            };
            (
                Box::new(ctl::PointAhead::new(samson, *x0).map_err(keyed("controller"))?),
                Box::new(ctl::ArtificialConstraint::new(kd, *x0).map_err(keyed("controller"))?),
            )
        }
        Dynamic::AdaptiveFactitiousForce {
            kd,
            kd_inertia,
            adaptation_gain,
            estimate_bounds,
            leakage,
        } => (
            Box::new(samson),
            adaptive::<N, W>(
                s,
                damping::<W>(kd, *kd_inertia)?,
                *adaptation_gain,
                *estimate_bounds,
                *leakage,
            )?,
        ),
    };
    let controllers = Controllers {
        kinematic,
        arm: Box::new(ctl::SlotineLi::new(c.lambda).map_err(keyed("controller"))?),
        dynamic,
    };
    let limits = limits::<N>(s, chain.as_ref())?;
    let mut q = SVector::<f64, W>::zeros();
    q.fixed_rows_mut::<3>(0).copy_from_slice(&s.initial.pose);
    q.fixed_rows_mut::<N>(3).copy_from(&arm_initial);
    let initial = Initial::at_rest(q);
    let explicit = |pair, t: Tolerances| Solver::Explicit {
        pair,
        rtol: t.rtol,
        atol: t.atol,
        max_step: t.max_step,
    };
    let solver = match s.solver {
        SolverSection::Rk4 { step } => Solver::Rk4 { step },
        SolverSection::Dopri5(t) => explicit(Pair::DormandPrince54, t),
        SolverSection::Rk43(t) => explicit(Pair::Rk4Fsal43, t),
        SolverSection::Bdf(t) => Solver::Bdf {
            rtol: t.rtol,
            atol: t.atol,
            max_step: t.max_step,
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
    let references = References { platform, joints };
    let model = model.unwrap_or_else(|| plant.clone());
    Ok(Simulation {
        controller: ctl::Controller::new(model, references, controllers, limits, s.duration),
        plant,
        initial,
        duration: s.duration,
        solver,
        sample_period: s.output.sample_period,
        sensing,
        advice: advice(sensing.as_ref(), &solver),
    })
}

/// `K_d` from `controller.kd` (a number or 3 + N numbers) or `controller.kd_inertia`, one of
/// which is given ([`Dynamic`]'s reading fills in the paper's `kd`).
fn damping<const W: usize>(
    kd: &Option<Kd>,
    kd_inertia: Option<f64>,
) -> Result<ctl::Damping, Error> {
    Ok(match (kd, kd_inertia) {
        (_, Some(kappa)) => ctl::Damping::Inertia(kappa),
        (Some(Kd::Diagonal(values)), None) => {
            if values.len() != W {
                let expected = format!(
                    "a number or an array of {W} numbers (one per reduced velocity: η1, η2, η3 \
                     and the arm's {} joints)",
                    W - 3
                );
                return Err(wrong_length("controller.kd", values, &expected));
            }
            ctl::Damping::Diagonal(values.clone())
        }
        (Some(Kd::Scalar(kd)), None) => ctl::Damping::Scalar(*kd),
        (None, None) => ctl::Damping::Scalar(crate::sections::KD),
    })
}

/// The actuator limits of `[limits]`, `joint_torque = "urdf"` taken from the arm's URDF
/// `chain`.
fn limits<const N: usize>(s: &Scenario, chain: Option<&Chain>) -> Result<ctl::Limits<N>, Error> {
    let l = &s.limits;
    let joint_torque = match &l.joint_torque {
        None => None,
        Some(JointTorque::Values(values)) => {
            Some(per_joint::<N>("limits.joint_torque", Some(values))?)
        }
        Some(JointTorque::Urdf(_)) => {
            let not_urdf = || {
                Error::invalid(
                    "limits.joint_torque",
                    "\"urdf\"",
                    "one limit per joint for the 5R arm (\"urdf\" takes the effort limits of an \
                     arm from a URDF file)",
                )
            };
            let chain = chain.ok_or_else(not_urdf)?;
            let mut efforts = SVector::<f64, N>::zeros();
            for (limit, joint) in efforts.iter_mut().zip(&chain.joints) {
                *limit = joint.effort.ok_or_else(|| {
                    Error::invalid(
                        "limits.joint_torque",
                        "\"urdf\"",
                        &format!(
                            "numbers: joint `{}` of {} has no effort limit (a `<limit \
                             effort>` > 0)",
                            joint.name,
                            chain.file.display()
                        ),
                    )
                })?;
            }
            Some(efforts)
        }
    };
    ctl::Limits {
        side_torque: l.side_torque,
        joint_torque,
        anti_windup: l.anti_windup,
    }
    .checked()
    .map_err(keyed("limits"))
}

/// A controller library's error, keyed under `table`.
pub(crate) fn keyed(table: &'static str) -> impl Fn(ctl::Error) -> Error {
    move |e| match e {
        ctl::Error::InvalidParameter {
            name,
            value,
            allowed,
        } => Error::invalid(format!("{table}.{name}"), Number(value), allowed),
        ctl::Error::InvalidEntry {
            name,
            index,
            value,
            allowed,
        } => Error::invalid(format!("{table}.{name}.{index}"), Number(value), allowed),
        other => Error::invalid(table, "(this choice)", &other.to_string()),
    }
}

impl Arm {
    /// The 5R of this `[arm]` with its payload as a chain of bodies
    /// ([`mobman_urdf::five_r_chain`]): what the plant's dynamics integrate, for an exporter
    /// that needs the bodies (the MJCF). The parameters are checked as a build checks them.
    pub fn five_r_chain(&self) -> Result<Chain, Error> {
        let chain = mobman_urdf::five_r_chain(five_r(self, "")?.params());
        Ok(match payload(self, "")? {
            Some(p) => chain.with_payload(&p),
            None => chain,
        })
    }
}

/// The 5R arm of `arm`, checked; errors keyed under `prefix`.
fn five_r(arm: &Arm, prefix: &str) -> Result<Arm5R, Error> {
    Arm5R::new(ArmParams {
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
    })
}

/// A robot from its three descriptions, its arm typed by `typing`; errors are keyed under
/// `prefix` (`""` for the plant).
fn robot<const N: usize, const W: usize>(
    platform: &PlatformParams,
    arm: ArmModel,
    typing: Typing<N, W>,
    terrain: &CoulombTerrain,
    prefix: &str,
) -> Result<Robot<N, W>, Error> {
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
    let arm = typing(arm, prefix)?;
    Ok(Robot::new(platform, arm, Arc::new(terrain.clone())))
}

/// The controller's model of the robot: the plant's description with the overrides of
/// `[controller_model]`; `None` without that table (the controller then uses the plant). Its
/// arm must have the plant's `N` joints (`typing` is the plant's).
fn controller_robot<const N: usize, const W: usize>(
    s: &Scenario,
    typing: Typing<N, W>,
) -> Result<Option<Robot<N, W>>, Error> {
    let Some(o) = &s.controller_model else {
        return Ok(None);
    };
    let prefix = "controller_model.";
    let platform = overridden(&s.platform, o.platform.as_ref(), "platform")?;
    let arm = overridden(&s.arm, o.arm.as_ref(), "arm")?;
    let terrain = overridden(&s.terrain.ground(), o.terrain.as_ref(), "terrain")?;
    robot(
        &platform,
        arm_model(&arm, prefix)?,
        typing,
        &terrain,
        prefix,
    )
    .map(Some)
}

/// The adaptive factitious force on the controller's terrain (`[controller_model.terrain]`
/// over `[terrain]`), whose coefficients are its initial estimate; an initial estimate outside
/// `controller.estimate_bounds` is keyed where that coefficient was written.
fn adaptive<const N: usize, const W: usize>(
    s: &Scenario,
    damping: ctl::Damping,
    gain: [f64; 2],
    bounds: [[f64; 2]; 2],
    leakage: f64,
) -> Result<Box<dyn ctl::DynamicController<N, W>>, Error> {
    let overrides = s.controller_model.as_ref().and_then(|o| o.terrain.as_ref());
    let terrain = overridden(&s.terrain.ground(), overrides, "terrain")?;
    let controller = ctl::FactitiousForce::with_damping(damping)
        .and_then(|law| ctl::AdaptiveFactitiousForce::new(law, Arc::new(terrain), gain, bounds))
        .and_then(|c| c.with_leakage(leakage));
    controller
        .map(|c| Box::new(c) as Box<dyn ctl::DynamicController<N, W>>)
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
pub(crate) fn with_patches<const N: usize, const W: usize>(
    plant: Robot<N, W>,
    s: &Scenario,
) -> Result<Robot<N, W>, Error> {
    if s.terrain.patch.is_empty() {
        return Ok(plant);
    }
    let terrain = s.terrain.plant().map_err(|e| match e {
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
