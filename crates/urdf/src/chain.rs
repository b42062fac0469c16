//! From a URDF robot (a tree of links and joints) to the serial chain base_link → tip_link with
//! everything else merged into the chain's rigid bodies.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::JointType;

use crate::{Error, Inertia};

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
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path, spec)
    }

    /// Extracts the chain of `spec` from URDF text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path, spec: &ChainSpec) -> Result<Chain, Error> {
        let not_urdf = |message: String| Error::NotUrdf {
            file: file.to_path_buf(),
            message,
        };
        if text.contains("<xacro:") || text.contains("${") {
            return Err(not_urdf(
                "it holds unexpanded xacro (`<xacro:` or `${`)".into(),
            ));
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

/// The robot's links and joints, indexed, checked to form one tree.
struct Tree<'r> {
    robot: &'r urdf_rs::Robot,
    file: &'r Path,
    link_index: HashMap<&'r str, usize>,
    /// For each link, the index of the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
    /// For each link, the joints whose parent it is.
    child_joints: Vec<Vec<usize>>,
    /// For each joint, (parent link, child link).
    ends: Vec<(usize, usize)>,
    root: usize,
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

fn type_name(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

impl<'r> Tree<'r> {
    fn new(robot: &'r urdf_rs::Robot, file: &'r Path) -> Result<Self, Error> {
        let invalid = |element: String, message: String| Error::invalid(file, element, message);
        let mut link_index = HashMap::new();
        for (i, link) in robot.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(invalid(
                    format!("link \"{}\"", link.name),
                    "two links have this name; link names must be unique".into(),
                ));
            }
            let inertial = &link.inertial;
            let i = &inertial.inertia;
            let numbers = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
            let physical = inertial.mass.value.is_finite()
                && inertial.mass.value >= 0.0
                && finite(&numbers)
                && finite(&inertial.origin.xyz.0)
                && finite(&inertial.origin.rpy.0);
            if !physical {
                return Err(invalid(
                    format!("link \"{}\" <inertial>", link.name),
                    format!(
                        "mass {} and inertia {numbers:?} are not allowed: the mass must be a finite number >= 0, the inertia and origin finite",
                        inertial.mass.value
                    ),
                ));
            }
        }
        let mut joint_names = HashMap::new();
        let mut parent_joint = vec![None; robot.links.len()];
        let mut child_joints = vec![Vec::new(); robot.links.len()];
        let mut ends = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            let element = || format!("joint \"{}\"", joint.name);
            if joint_names.insert(joint.name.as_str(), j).is_some() {
                return Err(invalid(
                    element(),
                    "two joints have this name; joint names must be unique".into(),
                ));
            }
            let link = |name: &str, role: &str| {
                link_index.get(name).copied().ok_or_else(|| {
                    invalid(
                        element(),
                        format!("its {role} link \"{name}\" is not a <link> of the robot"),
                    )
                })
            };
            let parent = link(&joint.parent.link, "parent")?;
            let child = link(&joint.child.link, "child")?;
            if let Some(other) = parent_joint[child] {
                let other: &urdf_rs::Joint = &robot.joints[other];
                return Err(invalid(
                    element(),
                    format!(
                        "its child link \"{}\" is already the child of joint \"{}\"; a URDF is a tree: every link has at most one parent joint",
                        joint.child.link, other.name
                    ),
                ));
            }
            if !finite(&joint.origin.xyz.0) || !finite(&joint.origin.rpy.0) {
                return Err(invalid(
                    element(),
                    "its <origin> must have finite xyz and rpy".into(),
                ));
            }
            parent_joint[child] = Some(j);
            child_joints[parent].push(j);
            ends.push((parent, child));
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots[..] {
            [root] => root,
            [] => {
                return Err(invalid(
                    "the joints".into(),
                    "form a cycle: no link is the root; a URDF is a tree with one root link".into(),
                ));
            }
            _ => {
                let names: Vec<String> = roots
                    .iter()
                    .map(|&l| format!("\"{}\"", robot.links[l].name))
                    .collect();
                return Err(invalid(
                    "the links".into(),
                    format!(
                        "{} have no parent joint; a URDF is one tree with one root link (a cycle elsewhere also leaves two roots)",
                        names.join(", ")
                    ),
                ));
            }
        };
        let tree = Tree {
            robot,
            file,
            link_index,
            parent_joint,
            child_joints,
            ends,
            root,
        };
        // With one parent per link and one root, a link the root does not reach lies on a cycle.
        let mut reached = vec![false; robot.links.len()];
        tree.walk(root, &mut |l| reached[l] = true);
        if let Some(l) = reached.iter().position(|r| !r) {
            return Err(invalid(
                format!("link \"{}\"", robot.links[l].name),
                "lies on a cycle of joints; a URDF is a tree".into(),
            ));
        }
        Ok(tree)
    }

    /// Calls `visit` on `link` and every link below it, parents before children.
    fn walk(&self, link: usize, visit: &mut impl FnMut(usize)) {
        let mut stack = vec![link];
        while let Some(l) = stack.pop() {
            visit(l);
            stack.extend(self.child_joints[l].iter().rev().map(|&j| self.ends[j].1));
        }
    }

    fn link(&self, name: &str, key: &str) -> Result<usize, Error> {
        self.link_index.get(name).copied().ok_or_else(|| {
            let mut names: Vec<&str> = self.link_index.keys().copied().collect();
            names.sort_unstable();
            Error::invalid(
                self.file,
                format!("{key} \"{name}\""),
                format!("no link of this name; the links are {}", names.join(", ")),
            )
        })
    }

    fn name(&self, link: usize) -> &'r str {
        &self.robot.links[link].name
    }

    /// The joints from `link` up to `ancestor`, nearest first, or `None` if `ancestor` is not
    /// above `link`.
    fn path_up(&self, mut link: usize, ancestor: usize) -> Option<Vec<usize>> {
        let mut path = Vec::new();
        while link != ancestor {
            let j = self.parent_joint[link]?;
            path.push(j);
            link = self.ends[j].0;
        }
        Some(path)
    }

    fn origin(&self, joint: usize) -> Isometry3<f64> {
        let o = &self.robot.joints[joint].origin;
        pose(o.xyz.0, o.rpy.0)
    }

    /// The link's own inertia in its frame.
    fn inertia(&self, link: usize) -> Inertia {
        let inertial = &self.robot.links[link].inertial;
        let i = &inertial.inertia;
        let about_com = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        Inertia::at_centre(inertial.mass.value, about_com)
            .transformed(&pose(inertial.origin.xyz.0, inertial.origin.rpy.0))
    }

    fn chain(&self, spec: &ChainSpec) -> Result<Chain, Error> {
        let invalid =
            |element: String, message: String| Error::invalid(self.file, element, message);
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
            return Err(invalid(
                format!("joint \"{}\"", joint.name),
                format!(
                    "is `{}` but lies between the root link \"{}\" and base_link \"{}\"; base_link must hang from the root by fixed joints",
                    type_name(&joint.joint_type),
                    self.name(self.root),
                    self.name(base)
                ),
            ));
        }
        let tip = match &spec.tip_link {
            Some(name) => {
                let tip = self.link(name, "tip_link")?;
                if self.path_up(tip, base).is_none() {
                    return Err(invalid(
                        format!("tip_link \"{name}\""),
                        format!("is not below base_link \"{}\"", self.name(base)),
                    ));
                }
                tip
            }
            None => {
                let mut leaves = Vec::new();
                self.walk(base, &mut |l| {
                    if self.child_joints[l].is_empty() {
                        leaves.push(l);
                    }
                });
                match leaves[..] {
                    [leaf] => leaf,
                    _ => {
                        let names: Vec<String> = leaves
                            .iter()
                            .map(|&l| format!("\"{}\"", self.name(l)))
                            .collect();
                        return Err(invalid(
                            "tip_link (missing)".into(),
                            format!(
                                "the tree below base_link \"{}\" has several leaves ({}): name the chain's end as tip_link",
                                self.name(base),
                                names.join(", ")
                            ),
                        ));
                    }
                }
            }
        };
        let chain_name = format!("\"{}\" → \"{}\"", self.name(base), self.name(tip));
        let mut on_chain = self.path_up(tip, base).expect("checked above");
        on_chain.reverse();
        // Which body each link rides on: `Some(k)` the k-th movable chain joint's, `None` the
        // platform's; and the link's frame in that body's frame.
        let mut movable = Vec::new();
        for &j in &on_chain {
            let joint = &self.robot.joints[j];
            let element = || format!("joint \"{}\"", joint.name);
            match joint.joint_type {
                JointType::Fixed => continue,
                JointType::Revolute | JointType::Continuous | JointType::Prismatic => {}
                ref other => {
                    return Err(invalid(
                        element(),
                        format!(
                            "is `{}` on the chain {chain_name}; allowed on the chain: revolute, continuous, prismatic, fixed",
                            type_name(other)
                        ),
                    ));
                }
            }
            if let Some(mimic) = &joint.mimic {
                return Err(invalid(
                    element(),
                    format!(
                        "mimics joint \"{}\" on the chain {chain_name}; mimic joints are allowed only off the chain (where they are locked at zero)",
                        mimic.joint
                    ),
                ));
            }
            let axis = Vector3::from(joint.axis.xyz.0);
            if !(finite(&axis.data.0[0]) && axis.norm() > 0.0) {
                return Err(invalid(
                    element(),
                    format!(
                        "<axis xyz> {:?} is not allowed: it must be finite and non-zero",
                        axis.data.0[0]
                    ),
                ));
            }
            movable.push(j);
        }
        if movable.is_empty() || movable.len() > MAX_JOINTS {
            return Err(Error::JointCount {
                file: self.file.to_path_buf(),
                chain: chain_name,
                found: movable.len(),
                allowed: format!("1 to {MAX_JOINTS}"),
            });
        }
        if !(finite(&spec.mount) && finite(&spec.mount_rpy)) {
            return Err(invalid(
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
        let root_frame = mount * base_in_root.inverse();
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
        let mut platform_body = Inertia::ZERO;
        let mut bodies = vec![Inertia::ZERO; movable.len()];
        let mut total_mass = 0.0;
        for l in 0..n_links {
            let inertia = self.inertia(l).transformed(&frame[l]);
            total_mass += inertia.mass;
            match owner[l] {
                Some(k) => bodies[k] += inertia,
                None => platform_body += inertia,
            }
        }
        let joints = movable
            .iter()
            .zip(bodies)
            .map(|(&j, body)| {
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
                let effort =
                    (limit.effort.is_finite() && limit.effort > 0.0).then_some(limit.effort);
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
            })
            .collect();
        Ok(Chain {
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
}
