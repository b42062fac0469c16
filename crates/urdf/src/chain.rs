//! From a URDF robot (a tree of links and joints) to the serial chain base_link → tip_link with
//! everything else merged into the chain's rigid bodies.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::JointType;

use crate::tree::{Tree, finite, type_name};
use crate::{Error, Inertia, LinkVisual};

/// The most movable joints on a chain (the workspace's arms have 1 to 7).
pub const MAX_JOINTS: usize = 7;

/// Where the chain starts and ends and where it sits on the platform (the `[arm]` keys of a
/// scenario file).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChainSpec {
    /// The first link of the arm; `None`: the URDF's root link. It must hang from the root by
    /// fixed joints.
    pub base_link: Option<String>,
    /// The last link; `None`: the only leaf below base_link (an error if there are several).
    pub tip_link: Option<String>,
    /// base_link's origin in the platform frame \[m\].
    pub mount: [f64; 3],
    /// base_link's orientation in the platform frame, URDF roll-pitch-yaw \[rad\].
    pub mount_rpy: [f64; 3],
}

/// How a chain joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// About its axis, within position limits.
    Revolute,
    /// About its axis, without position limits.
    Continuous,
    /// Along its axis.
    Prismatic,
}

/// One movable joint of the chain and the rigid body it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainJoint {
    /// The URDF joint's name.
    pub name: String,
    /// Its type.
    pub kind: JointKind,
    /// The joint frame in the frame of the body before it (the platform frame for the first
    /// joint): the fixed joints between the two are folded in.
    pub origin: Isometry3<f64>,
    /// The unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Position limits `(lower, upper)` \[rad or m\], if the URDF gives a non-empty range
    /// (never for `continuous`).
    pub limits: Option<(f64, f64)>,
    /// Effort limit \[N m or N\], if the URDF gives one > 0.
    pub effort: Option<f64>,
    /// The URDF link the joint moves (its child); the body's frame.
    pub link: String,
    /// The body it moves: its child link and everything rigidly attached to it (fixed joints,
    /// off-chain joints locked at zero), in the child link's frame.
    pub body: Inertia,
}

/// A serial chain read from a URDF: the platform's share, the movable joints in order, the tip.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The file it was read from (`(text)` for a string).
    pub file: PathBuf,
    /// The first link.
    pub base_link: String,
    /// The last link.
    pub tip_link: String,
    /// base_link's frame in the platform frame (the mount).
    pub mount: Isometry3<f64>,
    /// The links that ride on the platform (base_link, everything fixed to it or above it, and
    /// off-chain branches hanging from them), in the platform frame.
    pub platform_body: Inertia,
    /// The movable joints from base_link to tip_link.
    pub joints: Vec<ChainJoint>,
    /// tip_link's frame in the last joint's body frame.
    pub tip: Isometry3<f64>,
    /// The mass of every link of the URDF \[kg\].
    pub total_mass: f64,
    /// Every link's `<visual>` elements, on the body each rides on.
    pub visuals: Vec<LinkVisual>,
}

/// A pose from URDF `xyz` and `rpy` (roll about x, then pitch about y, then yaw about z, all
/// about fixed axes).
pub fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(xyz)),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

impl Chain {
    /// Reads the URDF file `path` and extracts the chain of `spec`.
    pub fn load(path: &Path, spec: &ChainSpec) -> Result<Chain, Error> {
        let text = std::fs::read_to_string(path).map_err(|io| Error::Read {
            file: path.to_path_buf(),
            io,
        })?;
        Self::parse(&text, path, spec)
    }

    /// Extracts the chain of `spec` from URDF text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path, spec: &ChainSpec) -> Result<Chain, Error> {
        let not_urdf = |message: String| Error::NotUrdf {
            file: file.to_path_buf(),
            message,
        };
        if let Some(xacro) = crate::xacro::find(text) {
            return Err(Error::Xacro {
                file: file.to_path_buf(),
                line: xacro.line,
                found: xacro.found,
            });
        }
        if !text.contains("<robot") {
            return Err(not_urdf("there is no <robot> element".into()));
        }
        let robot = urdf_rs::read_from_string(text).map_err(|e| not_urdf(e.to_string()))?;
        if robot.links.is_empty() {
            return Err(not_urdf("the robot has no <link> elements".into()));
        }
        Tree::new(&robot, file)?.chain(spec)
    }

    /// The number of movable joints.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// Whether the chain has no movable joint (never, for a loaded chain).
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }
}

impl Tree<'_> {
    /// The chain of `spec`: its base and tip links, its movable joints with the bodies that ride
    /// on them, and the links' visuals.
    pub(crate) fn chain(&self, spec: &ChainSpec) -> Result<Chain, Error> {
        let (base, above_base) = self.base(spec)?;
        let tip = self.tip(spec, base)?;
        let chain_name = format!("\"{}\" → \"{}\"", self.name(base), self.name(tip));
        let movable = self.movable(base, tip, &chain_name)?;
        if !(finite(&spec.mount) && finite(&spec.mount_rpy)) {
            return Err(Error::invalid(
                self.file,
                "mount".into(),
                format!(
                    "{:?} / mount_rpy {:?}: both must be finite",
                    spec.mount, spec.mount_rpy
                ),
            ));
        }
        let mount = pose(spec.mount, spec.mount_rpy);
        // The root's frame in the platform frame: base_link sits at the mount.
        let base_in_root = above_base
            .iter()
            .rev()
            .fold(Isometry3::identity(), |t, &j| t * self.origin(j));
        let (owner, frame) = self.riders(mount * base_in_root.inverse(), &movable);
        let mut platform_body = Inertia::ZERO;
        let mut bodies = vec![Inertia::ZERO; movable.len()];
        let mut total_mass = 0.0;
        for (l, frame) in frame.iter().enumerate() {
            let inertia = self.inertia(l).transformed(frame);
            total_mass += inertia.mass;
            match owner[l] {
                Some(k) => bodies[k] += inertia,
                None => platform_body += inertia,
            }
        }
        let joints = movable
            .iter()
            .zip(bodies)
            .map(|(&j, body)| self.chain_joint(j, &frame, body))
            .collect();
        Ok(Chain {
            visuals: self.visuals(&owner, &frame)?,
            file: self.file.to_path_buf(),
            base_link: self.name(base).to_string(),
            tip_link: self.name(tip).to_string(),
            mount,
            platform_body,
            joints,
            tip: frame[tip],
            total_mass,
        })
    }

    /// The base link of `spec` (the root if none is named) and the joints above it, which must
    /// all be fixed.
    fn base(&self, spec: &ChainSpec) -> Result<(usize, Vec<usize>), Error> {
        let base = match &spec.base_link {
            Some(name) => self.link(name, "base_link")?,
            None => self.root,
        };
        let above_base = self
            .path_up(base, self.root)
            .expect("the root is above every link");
        if let Some(&j) = above_base
            .iter()
            .find(|&&j| self.robot.joints[j].joint_type != JointType::Fixed)
        {
            let joint = &self.robot.joints[j];
            return Err(Error::invalid(
                self.file,
                format!("joint \"{}\"", joint.name),
                format!(
                    "is `{}` but lies between the root link \"{}\" and base_link \"{}\"; base_link must hang from the root by fixed joints",
                    type_name(&joint.joint_type),
                    self.name(self.root),
                    self.name(base)
                ),
            ));
        }
        Ok((base, above_base))
    }

    /// The tip link of `spec` below `base`, or the one leaf of the tree below it.
    fn tip(&self, spec: &ChainSpec, base: usize) -> Result<usize, Error> {
        let invalid =
            |element: String, message: String| Error::invalid(self.file, element, message);
        if let Some(name) = &spec.tip_link {
            let tip = self.link(name, "tip_link")?;
            if self.path_up(tip, base).is_none() {
                return Err(invalid(
                    format!("tip_link \"{name}\""),
                    format!("is not below base_link \"{}\"", self.name(base)),
                ));
            }
            return Ok(tip);
        }
        let mut leaves = Vec::new();
        self.walk(base, &mut |l| {
            if self.child_joints[l].is_empty() {
                leaves.push(l);
            }
        });
        match leaves[..] {
            [leaf] => Ok(leaf),
            _ => {
                let names: Vec<String> = leaves
                    .iter()
                    .map(|&l| format!("\"{}\"", self.name(l)))
                    .collect();
                Err(invalid(
                    "tip_link (missing)".into(),
                    format!(
                        "the tree below base_link \"{}\" has several leaves ({}): name the chain's end as tip_link",
                        self.name(base),
                        names.join(", ")
                    ),
                ))
            }
        }
    }

    /// The movable joints from `base` to `tip`, in order, each checked: a kind the model has,
    /// no mimic, a finite non-zero axis; 1 to [`MAX_JOINTS`] of them.
    fn movable(&self, base: usize, tip: usize, chain_name: &str) -> Result<Vec<usize>, Error> {
        let mut on_chain = self.path_up(tip, base).expect("checked in tip");
        on_chain.reverse();
        let mut movable = Vec::new();
        for &j in &on_chain {
            let joint = &self.robot.joints[j];
            let invalid = |message: String| {
                Error::invalid(self.file, format!("joint \"{}\"", joint.name), message)
            };
            match joint.joint_type {
                JointType::Fixed => continue,
                JointType::Revolute | JointType::Continuous | JointType::Prismatic => {}
                ref other => {
                    return Err(invalid(format!(
                        "is `{}` on the chain {chain_name}; allowed on the chain: revolute, continuous, prismatic, fixed",
                        type_name(other)
                    )));
                }
            }
            if let Some(mimic) = &joint.mimic {
                return Err(invalid(format!(
                    "mimics joint \"{}\" on the chain {chain_name}; mimic joints are allowed only off the chain (where they are locked at zero)",
                    mimic.joint
                )));
            }
            let axis = Vector3::from(joint.axis.xyz.0);
            if !(finite(&axis.data.0[0]) && axis.norm() > 0.0) {
                return Err(invalid(format!(
                    "<axis xyz> {:?} is not allowed: it must be finite and non-zero",
                    axis.data.0[0]
                )));
            }
            movable.push(j);
        }
        if movable.is_empty() || movable.len() > MAX_JOINTS {
            return Err(Error::JointCount {
                file: self.file.to_path_buf(),
                chain: chain_name.to_string(),
                found: movable.len(),
                allowed: format!("1 to {MAX_JOINTS}"),
            });
        }
        Ok(movable)
    }

    /// Which body each link rides on (`Some(k)` the k-th of the `movable` joints', `None` the
    /// platform's) and the link's frame in that body's frame, the root's being `root_frame`.
    fn riders(
        &self,
        root_frame: Isometry3<f64>,
        movable: &[usize],
    ) -> (Vec<Option<usize>>, Vec<Isometry3<f64>>) {
        let n_links = self.robot.links.len();
        let mut owner: Vec<Option<usize>> = vec![None; n_links];
        let mut frame = vec![Isometry3::identity(); n_links];
        frame[self.root] = root_frame;
        let mut order = Vec::with_capacity(n_links);
        self.walk(self.root, &mut |l| order.push(l));
        for &l in &order {
            for &j in &self.child_joints[l] {
                let child = self.ends[j].1;
                if let Some(k) = movable.iter().position(|&m| m == j) {
                    owner[child] = Some(k);
                    frame[child] = Isometry3::identity();
                } else {
                    // Fixed, or off the chain and locked at zero.
                    owner[child] = owner[l];
                    frame[child] = frame[l] * self.origin(j);
                }
            }
        }
        (owner, frame)
    }

    /// The chain joint of URDF joint `j`, carrying `body`, the links' frames being `frame`.
    fn chain_joint(&self, j: usize, frame: &[Isometry3<f64>], body: Inertia) -> ChainJoint {
        let joint = &self.robot.joints[j];
        let (parent, child) = self.ends[j];
        let kind = match joint.joint_type {
            JointType::Revolute => JointKind::Revolute,
            JointType::Continuous => JointKind::Continuous,
            _ => JointKind::Prismatic,
        };
        let limit = &joint.limit;
        let limits = (kind != JointKind::Continuous
            && limit.lower.is_finite()
            && limit.upper.is_finite()
            && limit.lower < limit.upper)
            .then_some((limit.lower, limit.upper));
        let effort = (limit.effort.is_finite() && limit.effort > 0.0).then_some(limit.effort);
        ChainJoint {
            name: joint.name.clone(),
            kind,
            origin: frame[parent] * self.origin(j),
            axis: Unit::new_normalize(Vector3::from(joint.axis.xyz.0)),
            limits,
            effort,
            link: self.name(child).to_string(),
            body,
        }
    }
}
