//! The tables of a scenario file as serde types (docs/cli.md, Scenario files). The kinds are tagged enums, so the
//! names and keys a table allows are written once, here, and serde's errors list them.

pub use crate::arm::{Arm, Payload};
use mobman_sim::Solver;
use serde::de::value::MapAccessDeserializer;
use serde::de::{self, Error as _, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};

use crate::document::{Part, replay};

/// A tagged table's enum (docs/cli.md, Scenario files): `Serialize` writes the tag's value
/// (`kind = "circle"`) before the kind's keys; `Deserialize` reads the tag first and then the
/// kind's own keys, each with its path ([`crate::document::tagged`]), through a twin of the
/// enum that serde reads externally tagged, with `deny_unknown_fields`. A kind's keys are its
/// variant's fields, or those of the one struct it holds (keys that several kinds share).
macro_rules! tagged {
    (
        $tag:literal,
        $(#[$meta:meta])*
        pub enum $name:ident {
            $( $(#[$vmeta:meta])* $variant:ident $body:tt ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Serialize)]
        #[serde(tag = $tag)]
        pub enum $name {
            $( $(#[$vmeta])* $variant $body ),*
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                #[derive(Deserialize)]
                #[serde(deny_unknown_fields)]
                enum Kinds {
                    $( $(#[$vmeta])* $variant $body ),*
                }
                Ok(match crate::document::tagged(d, &[$tag])? {
                    $(
                        tagged!(@kind Kinds $variant keys $body)
                            => tagged!(@kind $name $variant keys $body)
                    ),*
                })
            }
        }
    };
    // A kind as a pattern and a value: its fields by their names, or the struct it holds as
    // `keys`.
    (
        @kind $enum:ident $variant:ident $keys:ident
        { $( $(#[$fmeta:meta])* $field:ident : $ty:ty ),* $(,)? }
    ) => {
        $enum::$variant { $($field),* }
    };
    (@kind $enum:ident $variant:ident $keys:ident ( $ty:ty )) => {
        $enum::$variant($keys)
    };
}

/// `[terrain]`: the keys of [`rex_model::CoulombTerrain`] for the ground, and `[[terrain.patch]]`
/// rectangles of other friction ([`rex_model::Patch`]) that only the plant drives on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TerrainSection {
    /// Gravitational acceleration `g` [m/s²].
    pub gravity: f64,
    /// Longitudinal (rolling) resistance coefficient μ.
    pub longitudinal_friction: f64,
    /// Lateral sliding friction coefficient f.
    pub lateral_friction: f64,
    /// Velocity scale ε of the smooth sign \[m/s\].
    pub sign_smoothing: f64,
    /// Patches of other friction, in the order they lie on the ground (a later one on top).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub patch: Vec<rex_model::Patch>,
}

impl TerrainSection {
    /// The ground without its patches (what a controller may believe).
    pub fn ground(&self) -> rex_model::CoulombTerrain {
        rex_model::CoulombTerrain {
            gravity: self.gravity,
            longitudinal_friction: self.longitudinal_friction,
            lateral_friction: self.lateral_friction,
            sign_smoothing: self.sign_smoothing,
        }
    }

    /// The plant's terrain: the ground with its patches laid on it.
    pub fn plant(&self) -> Result<rex_model::PatchedTerrain, rex_model::Error> {
        rex_model::PatchedTerrain::new(self.ground(), self.patch.clone())
    }
}

impl Default for TerrainSection {
    fn default() -> Self {
        let g = rex_model::CoulombTerrain::default();
        Self {
            gravity: g.gravity,
            longitudinal_friction: g.longitudinal_friction,
            lateral_friction: g.lateral_friction,
            sign_smoothing: g.sign_smoothing,
            patch: Vec::new(),
        }
    }
}

tagged! {
"kind",
/// `[trajectory]`: the desired platform motion, by `kind`.
#[derive(Clone, Debug, PartialEq)]
pub enum Trajectory {
    /// `kind = "circle"`: radius R \[m\] > 0, angular rate Ω [rad/s] ≠ 0.
    #[serde(rename = "circle")]
    Circle {
        /// R \[m\].
        radius: f64,
        /// Ω [rad/s]; negative drives the circle backwards.
        rate: f64,
    },
    /// `kind = "square"`: side L \[m\] and speed V [m/s].
    #[serde(rename = "square")]
    Square {
        /// L \[m\].
        side: f64,
        /// V [m/s].
        speed: f64,
    },
    /// `kind = "line"`: along +x from the origin at `speed` [m/s].
    #[serde(rename = "line")]
    Line {
        /// V [m/s].
        speed: f64,
    },
    /// `kind = "waypoints"`: a smooth path through `points` at `speed` (docs/model.md,
    /// Controllers: Paths and tables).
    #[serde(rename = "waypoints")]
    Waypoints {
        /// `[[x, y], ...]` \[m\], at least three, consecutive ones distinct.
        #[serde(deserialize_with = "points")]
        points: Vec<[f64; 2]>,
        /// V [m/s], > 0.
        speed: f64,
        /// Whether the path starts at rest (and speeds up to V).
        #[serde(default = "yes")]
        start_at_rest: bool,
        /// Whether the path ends at rest at the last point (and stays there).
        #[serde(default = "yes")]
        end_at_rest: bool,
        /// The peak acceleration of speeding up and slowing down [m/s²], > 0.
        #[serde(default = "acceleration")]
        acceleration: f64,
    },
    /// `kind = "table"`: a CSV file with the columns `t, x, y` and optionally `theta`.
    #[serde(rename = "table")]
    Table {
        /// The CSV file; relative paths are relative to the scenario file, like `[arm] urdf`.
        file: String,
    },
}
}

fn yes() -> bool {
    true
}

fn acceleration() -> f64 {
    0.5
}

/// `trajectory.points`: an array of `[x, y]` pairs, each of exactly two numbers.
fn points<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    rows.iter()
        .enumerate()
        .map(|(i, row)| {
            <[f64; 2]>::try_from(row.as_slice()).map_err(|_| {
                D::Error::custom(format!(
                    "point {i} has {} numbers, expected [x, y]",
                    row.len()
                ))
            })
        })
        .collect()
}

impl Default for Trajectory {
    fn default() -> Self {
        Trajectory::Circle {
            radius: 10.0,
            rate: 0.1,
        }
    }
}

tagged! {
"kind",
/// `[arm_trajectory]`: the desired joint motion, by `kind` (default `"sine"`).
#[derive(Clone, Debug, PartialEq)]
pub enum ArmTrajectory {
    /// `kind = "sine"`: `q_rd,i(t) = offset_i + amplitude_i sin(frequency_i t)`, one entry per
    /// arm joint (the arrays' length is checked against the arm when the simulation is built).
    /// `None`: not written. Only the 5R has defaults (its [`Default`], filled in when a file
    /// with the 5R leaves a key out); for an arm from a URDF file every key is required.
    #[serde(rename = "sine")]
    Sine {
        /// Offsets \[rad\].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        offset: Option<Vec<f64>>,
        /// Amplitudes \[rad\].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        amplitude: Option<Vec<f64>>,
        /// Angular frequencies [rad/s].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        frequency: Option<Vec<f64>>,
    },
    /// `kind = "table"`: a CSV file with the columns `t, q1..qn`.
    #[serde(rename = "table")]
    Table {
        /// The CSV file; relative paths are relative to the scenario file.
        file: String,
    },
}
}

impl ArmTrajectory {
    /// The sine with no key written.
    pub fn unwritten() -> Self {
        ArmTrajectory::Sine {
            offset: None,
            amplitude: None,
            frequency: None,
        }
    }

    /// The 5R's values for the sine's keys not written.
    pub(crate) fn fill_five_r(&mut self) {
        let (
            ArmTrajectory::Sine {
                offset,
                amplitude,
                frequency,
            },
            ArmTrajectory::Sine {
                offset: o,
                amplitude: a,
                frequency: f,
            },
        ) = (self, Self::default())
        else {
            return;
        };
        *offset = offset.take().or(o);
        *amplitude = amplitude.take().or(a);
        *frequency = frequency.take().or(f);
    }
}

/// The 5R's: the paper's circle.
impl Default for ArmTrajectory {
    fn default() -> Self {
        ArmTrajectory::Sine {
            offset: Some(vec![0.0, 0.5, 0.1, 0.1, 0.3]),
            amplitude: Some(vec![3.0, 0.0, 0.0, 0.0, 0.0]),
            frequency: Some(vec![0.5, 0.0, 0.0, 0.0, 0.0]),
        }
    }
}

/// `[initial]`: the initial pose and joint angles; all velocities start at zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// `(x, y, θ)` [m, m, rad].
    #[serde(default = "Initial::default_pose", deserialize_with = "exact")]
    pub pose: [f64; 3],
    /// Joint angles \[rad\], one per arm joint (checked against the arm when the simulation
    /// is built); `None`: not written, which only the 5R allows (as [`ArmTrajectory`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<Vec<f64>>,
}

impl Initial {
    fn default_pose() -> [f64; 3] {
        [0.5, -0.5, 0.0]
    }

    /// The default pose, the joint angles not written.
    pub fn unwritten() -> Self {
        Self {
            pose: Self::default_pose(),
            arm: None,
        }
    }

    /// The 5R's joint angles if they are not written.
    pub(crate) fn fill_five_r(&mut self) {
        self.arm = self.arm.take().or(Self::default().arm);
    }
}

/// The 5R's: at the paper's initial pose, the arm straight.
impl Default for Initial {
    fn default() -> Self {
        Self {
            pose: Self::default_pose(),
            arm: Some(vec![0.0; 5]),
        }
    }
}

/// `[controller]`: one table holding the kinematic controller's keys (tag `kinematic`), the
/// dynamic controller's (tag `dynamic`) and the arm reference's `lambda`.
///
/// Its keys are read part by part: the kinematic controller (tag first), `lambda`, then the
/// dynamic controller (tag first), which takes the remaining keys (so a key of neither is an
/// unknown key of the dynamic controller's kind).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Controller {
    /// The platform-level controller.
    #[serde(flatten)]
    pub kinematic: Kinematic,
    /// The dynamic-level controller.
    #[serde(flatten)]
    pub dynamic: Dynamic,
    /// Arm reference gain `Λ = lambda I_5`, > 0.
    pub lambda: f64,
}

tagged! {
"kinematic",
/// `[controller] kinematic`.
#[derive(Clone, Debug, PartialEq)]
pub enum Kinematic {
    /// Samson's unicycle controller (docs/model.md, Controllers: Samson).
    #[serde(rename = "samson")]
    Samson {
        /// Gain on the longitudinal error, > 0.
        #[serde(default = "one")]
        k1: f64,
        /// Gain on the heading error, > 0.
        #[serde(default = "one")]
        k2: f64,
    },
}
}

tagged! {
"dynamic",
/// `[controller] dynamic`.
#[derive(Clone, Debug, PartialEq)]
pub enum Dynamic {
    /// The paper's controller with the factitious force (docs/model.md, Controllers: Factitious force).
    #[serde(rename = "factitious-force")]
    FactitiousForce {
        /// Velocity-error gain `K_d = kd I` or `diag(kd)`; the paper's 300 when neither `kd`
        /// nor `kd_inertia` is given.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kd: Option<Kd>,
        /// `K_d = κ M_c*(q)` with κ = `kd_inertia` [1/s], > 0; instead of `kd`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kd_inertia: Option<f64>,
    },
    /// The rival with an artificial constraint (docs/rival-controller.md).
    #[serde(rename = "artificial-constraint")]
    ArtificialConstraint {
        /// Velocity-error gain, > 0 (a number only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kd: Option<Kd>,
        /// Refused with a message: the rival's law has no inertia-shaped gain.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kd_inertia: Option<f64>,
        /// The assumed longitudinal offset of the instantaneous centre of rotation, and of the
        /// tracked point \[m\].
        #[serde(default = "x0")]
        x0: f64,
    },
    /// The factitious force on terrain coefficients estimated online (docs/adaptive.md).
    #[serde(rename = "adaptive-factitious-force")]
    AdaptiveFactitiousForce {
        /// Velocity-error gain, as for `factitious-force`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kd: Option<Kd>,
        /// `K_d = κ M_c*(q)`, as for `factitious-force`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kd_inertia: Option<f64>,
        /// `Γ = diag(γ_μ, γ_f)`, each ≥ 0 (0 freezes that estimate).
        #[serde(default = "adaptation_gain", deserialize_with = "exact")]
        adaptation_gain: [f64; 2],
        /// `[[μ_min, μ_max], [f_min, f_max]]`, `0 ≤ min < max`, holding the initial estimate.
        #[serde(default = "estimate_bounds", deserialize_with = "exact_pairs")]
        estimate_bounds: [[f64; 2]; 2],
        /// σ of the σ-modification, ≥ 0; 0 (the default) is the plain Lyapunov-based law.
        #[serde(default)]
        leakage: f64,
    },
}
}

/// The default adaptation gains `(γ_μ, γ_f)` (docs/adaptive.md, Gains).
pub const ADAPTATION_GAIN: [f64; 2] = [1e-2, 1e-2];

fn adaptation_gain() -> [f64; 2] {
    ADAPTATION_GAIN
}

fn estimate_bounds() -> [[f64; 2]; 2] {
    [[0.0, 2.0], [0.0, 2.0]]
}

fn one() -> f64 {
    1.0
}

/// The paper's `kd`.
pub const KD: f64 = 300.0;

/// `controller.kd`: a number (`K_d = kd I`) or an array of 3 + n numbers (a diagonal `K_d`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Kd {
    /// `K_d = kd I`.
    Scalar(f64),
    /// `K_d = diag(kd)`, one entry per reduced velocity `(η1, η2, η3, q̇1..q̇n)`.
    Diagonal(Vec<f64>),
}

impl<'de> Deserialize<'de> for Kd {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;

        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Kd;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(
                    f,
                    "a number or an array of numbers (one per reduced velocity)"
                )
            }

            fn visit_f64<E>(self, v: f64) -> Result<Kd, E> {
                Ok(Kd::Scalar(v))
            }

            fn visit_i64<E>(self, v: i64) -> Result<Kd, E> {
                Ok(Kd::Scalar(v as f64))
            }

            fn visit_u64<E>(self, v: u64) -> Result<Kd, E> {
                Ok(Kd::Scalar(v as f64))
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> Result<Kd, A::Error> {
                numbers(seq).map(Kd::Diagonal)
            }
        }

        d.deserialize_any(Visitor)
    }
}

impl Dynamic {
    /// `kd` and `kd_inertia` as given, the paper's `kd` filled in when neither is; both given
    /// is an error.
    fn with_default_gain(mut self) -> Result<Self, String> {
        let (Dynamic::FactitiousForce { kd, kd_inertia }
        | Dynamic::ArtificialConstraint { kd, kd_inertia, .. }
        | Dynamic::AdaptiveFactitiousForce { kd, kd_inertia, .. }) = &mut self;
        match (&kd, &kd_inertia) {
            (Some(_), Some(_)) => {
                return Err(
                    "`kd` and `kd_inertia` are both given: give exactly one (`kd` for \
                            K_d = kd I or diag(kd), `kd_inertia` for K_d = kd_inertia M_c*)"
                        .into(),
                );
            }
            (None, None) => *kd = Some(Kd::Scalar(KD)),
            _ => {}
        }
        Ok(self)
    }
}

fn x0() -> f64 {
    0.2
}

impl Default for Controller {
    fn default() -> Self {
        Self {
            kinematic: Kinematic::Samson { k1: 1.0, k2: 1.0 },
            dynamic: Dynamic::FactitiousForce {
                kd: Some(Kd::Scalar(KD)),
                kd_inertia: None,
            },
            lambda: one(),
        }
    }
}

/// `[controller]`'s keys other than those of the dynamic controller's kind, in the order they
/// are read: the kinematic controller's tag and keys, the arm reference's, the dynamic
/// controller's tag (its kind's keys follow).
pub(crate) const CONTROLLER_KEYS: &[&str] = &["kinematic", "k1", "k2", "lambda", "dynamic"];

impl<'de> Deserialize<'de> for Controller {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct("controller", CONTROLLER_KEYS, ControllerVisitor(false))
    }
}

/// The visitor of `[controller]`; whether the table is handed out again, in order
/// ([`crate::document::replay`]).
struct ControllerVisitor(bool);

impl<'de> Visitor<'de> for ControllerVisitor {
    type Value = Controller;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a table")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Controller, A::Error> {
        let first = map.next_key::<String>()?;
        if let Some(key) = first
            .as_ref()
            .filter(|k| !self.0 && *k != CONTROLLER_KEYS[0])
        {
            return replay(key.clone(), map, CONTROLLER_KEYS, ControllerVisitor(true));
        }
        let mut part = Part {
            map,
            pending: first,
            only: &CONTROLLER_KEYS[..3],
        };
        let kinematic = Kinematic::deserialize(MapAccessDeserializer::new(&mut part))?;
        let lambda = match part.pending.take_if(|k| k == "lambda") {
            Some(_) => part.next_value()?,
            None => one(),
        };
        part.only = &[];
        let dynamic = Dynamic::deserialize(MapAccessDeserializer::new(&mut part))?
            .with_default_gain()
            .map_err(de::Error::custom)?;
        Ok(Controller {
            kinematic,
            dynamic,
            lambda,
        })
    }
}

tagged! {
"method",
/// `[solver]`: the integration method, by `method`.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverSection {
    /// `method = "bdf"`: adaptive, stiff-capable.
    #[serde(rename = "bdf")]
    Bdf(Tolerances),
    /// `method = "dopri5"`: explicit Dormand–Prince 5(4) with error control.
    #[serde(rename = "dopri5")]
    Dopri5(Tolerances),
    /// `method = "rk43"`: classic RK4 with error control (a third-order embedded solution from
    /// an FSAL stage); the default with `[sensing] rate` (the plant alone between two ticks is
    /// not stiff).
    #[serde(rename = "rk43")]
    Rk43(Tolerances),
    /// `method = "rk4"`: fixed step, for comparison.
    #[serde(rename = "rk4")]
    Rk4 {
        /// Step \[s\], > 0 and at most the duration.
        #[serde(default = "step")]
        step: f64,
    },
}
}

fn step() -> f64 {
    5e-5
}

/// The keys of `[solver]` for a method with error control.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    /// Relative tolerance, in [1e-13, 1).
    pub rtol: f64,
    /// Absolute tolerance, > 0.
    pub atol: f64,
    /// Largest step \[s\], > 0.
    pub max_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: Solver::DEFAULT_RTOL,
            atol: Solver::DEFAULT_ATOL,
            max_step: Solver::DEFAULT_MAX_STEP,
        }
    }
}

impl Default for SolverSection {
    fn default() -> Self {
        SolverSection::Bdf(Tolerances::default())
    }
}

/// `[sensing]`: Gaussian noise on what the controller measures (standard deviations per group)
/// and the controller's rate. Without `rate` the controller is continuous and exact.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingSection {
    /// Controller rate \[Hz\]; absent: continuous control.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// Noise on x, y \[m\].
    pub position: f64,
    /// Noise on θ \[rad\].
    pub heading: f64,
    /// Noise on the joint angles \[rad\].
    pub joints: f64,
    /// Noise on the reduced velocities `(η, q̇_r)` [m/s, rad/s].
    pub velocities: f64,
    /// Seed of the noise.
    pub seed: u64,
}

/// `[limits]`: symmetric limits on the commands the drives receive; the plant gets the clamped
/// commands (docs/model.md, Controllers: Actuator limits).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsSection {
    /// `|u1|, |u2| ≤ side_torque` [N m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side_torque: Option<f64>,
    /// `|τ_i| ≤` one limit per joint [N m], or `"urdf"`: the URDF arm's effort limits.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_torque: Option<JointTorque>,
    /// What the controller's integrated states do while a command is clamped: `"freeze"`
    /// (held) or `"off"`.
    pub anti_windup: mobman_controllers::AntiWindup,
}

impl LimitsSection {
    /// No limit set and the default anti-windup: the table is left out when written.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// `limits.joint_torque`: numbers, or the URDF's effort limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum JointTorque {
    /// One limit per joint [N m].
    Values(Vec<f64>),
    /// `"urdf"`: each joint's `<limit effort>`.
    Urdf(UrdfWord),
}

/// The word `"urdf"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum UrdfWord {
    /// `"urdf"`.
    #[serde(rename = "urdf")]
    Urdf,
}

impl<'de> Deserialize<'de> for JointTorque {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;

        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = JointTorque;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "an array of numbers (one per joint) or \"urdf\"")
            }

            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<JointTorque, E> {
                match v {
                    "urdf" => Ok(JointTorque::Urdf(UrdfWord::Urdf)),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<JointTorque, A::Error> {
                numbers(seq).map(JointTorque::Values)
            }
        }

        d.deserialize_any(Visitor)
    }
}

/// `[output]`: sampling of the written trajectory, and how many of its samples the animation
/// and the plots show.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Samples are written at every multiple of this period \[s\].
    pub sample_period: f64,
    /// At most this many samples, evenly spread over the run, are drawn in `animation.html` and
    /// the plots; in [`Output::ANIMATION_FRAMES`].
    pub animation_frames: u64,
}

impl Output {
    /// The allowed range of [`Output::animation_frames`]: 100,000 frames make a page of about
    /// 60 MB.
    pub const ANIMATION_FRAMES: std::ops::RangeInclusive<u64> = 2..=100_000;
}

impl Default for Output {
    fn default() -> Self {
        Self {
            sample_period: 0.01,
            // A 200 s run at the default sample period is drawn whole; a page of about 12 MB.
            animation_frames: 20_000,
        }
    }
}

/// `[controller_model]`: parts of the robot's description the controller believes differently
/// from the plant, e.g. `[controller_model.terrain] lateral_friction = 0.3`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelOverrides {
    /// Keys of `[platform]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platform: Option<toml::Table>,
    /// Keys of `[arm]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<toml::Table>,
    /// Keys of `[terrain]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terrain: Option<toml::Table>,
}

/// The numbers of an array, in the visitors of keys that take a number or an array, or a word
/// or an array.
fn numbers<'de, A: serde::de::SeqAccess<'de>>(mut seq: A) -> Result<Vec<f64>, A::Error> {
    let mut values = Vec::new();
    while let Some(v) = seq.next_element::<f64>()? {
        values.push(v);
    }
    Ok(values)
}

/// An array of exactly `N` numbers: serde's arrays take the first `N` entries of a longer one and
/// drop the rest without a word.
pub(crate) fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    struct Exact<const N: usize>;

    impl<'de, const N: usize> serde::de::Visitor<'de> for Exact<N> {
        type Value = [f64; N];

        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "an array of {N} numbers")
        }

        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
            let mut out = [0.0; N];
            let mut len = 0;
            while let Some(x) = seq.next_element::<f64>()? {
                if let Some(slot) = out.get_mut(len) {
                    *slot = x;
                }
                len += 1;
            }
            if len == N {
                Ok(out)
            } else {
                Err(A::Error::invalid_length(len, &self))
            }
        }
    }

    d.deserialize_seq(Exact::<N>)
}

/// An array of exactly two arrays of exactly two numbers.
fn exact_pairs<'de, D: Deserializer<'de>>(d: D) -> Result<[[f64; 2]; 2], D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    let pair = |row: &Vec<f64>| <[f64; 2]>::try_from(row.as_slice()).ok();
    match rows.as_slice() {
        [a, b] => match (pair(a), pair(b)) {
            (Some(a), Some(b)) => Ok([a, b]),
            _ => Err(D::Error::custom(
                "invalid length, expected two arrays of 2 numbers each ([min, max])",
            )),
        },
        _ => Err(D::Error::invalid_length(
            rows.len(),
            &"two arrays [min, max]",
        )),
    }
}

/// `section` with the keys of `overrides` replaced; an error names the key as
/// `controller_model.<table>.<key>`.
pub(crate) fn overridden<T>(
    section: &T,
    overrides: Option<&toml::Table>,
    table: &str,
) -> Result<T, crate::Error>
where
    T: Clone + Serialize + de::DeserializeOwned,
{
    let Some(overrides) = overrides else {
        return Ok(section.clone());
    };
    let mut base = toml::Table::try_from(section).expect("a section is a TOML table");
    let mut read = section.clone();
    for (key, value) in overrides {
        if table == "terrain" && key == "patch" {
            let message = "the controller believes the ground alone (a `[[terrain.patch]]` is \
                           the plant's only): set the ground's keys here";
            let key = format!("controller_model.{table}.{key}");
            return Err(crate::Error::schema(key, None, message.into()));
        }
        // One key at a time, so that a fault of the table as a whole (a key of the other kind
        // of arm) is named by the key that made it.
        base.insert(key.clone(), value.clone());
        read =
            crate::document::read(toml::Value::Table(base.clone())).map_err(|(path, fault)| {
                let path = if path.is_empty() {
                    vec![key.clone()]
                } else {
                    path
                };
                // An unknown key of the table itself is one of [table]'s.
                let unknown =
                    path.len() == 1 && matches!(fault, crate::document::Fault::UnknownKey { .. });
                let doc = toml::Table::from_iter([(table.to_string(), overrides.clone().into())]);
                let doc = toml::Table::from_iter([("controller_model".into(), doc.into())]);
                let at = ["controller_model", table].map(String::from);
                let mut e =
                    crate::document::keyed(at.into_iter().chain(path).collect(), fault, &doc);
                if let (true, crate::Error::Schema { message, .. }) = (unknown, &mut e) {
                    message.push_str(&format!(" (a key of [{table}])"));
                }
                e
            })?;
    }
    Ok(read)
}
