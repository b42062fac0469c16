//! The robot's links and joints, indexed and checked to form one tree (one root, one parent
//! per link, no cycle, unique names, physical inertials): what chain extraction walks.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Matrix3};
use urdf_rs::JointType;

use crate::chain::pose;
use crate::{Error, Inertia};

/// The robot's links and joints, indexed, checked to form one tree.
pub(crate) struct Tree<'r> {
    pub(crate) robot: &'r urdf_rs::Robot,
    pub(crate) file: &'r Path,
    pub(crate) link_index: HashMap<&'r str, usize>,
    /// For each link, the index of the joint whose child it is.
    pub(crate) parent_joint: Vec<Option<usize>>,
    /// For each link, the joints whose parent it is.
    pub(crate) child_joints: Vec<Vec<usize>>,
    /// For each joint, (parent link, child link).
    pub(crate) ends: Vec<(usize, usize)>,
    pub(crate) root: usize,
}

pub(crate) fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

pub(crate) fn type_name(t: &JointType) -> &'static str {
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

/// Why a movable joint's `<limit>` is not one, if it is not: finite bounds with `lower` at most
/// `upper` (both 0, URDF's default, is no position limit) and a finite `effort` ≥ 0 (0: none).
fn unphysical_limit(limit: &urdf_rs::JointLimit) -> Option<String> {
    let (lower, upper, effort) = (limit.lower, limit.upper, limit.effort);
    let bounds = lower.is_finite() && upper.is_finite() && lower <= upper;
    (!(bounds && effort.is_finite() && effort >= 0.0)).then(|| {
        format!(
            "lower = {lower}, upper = {upper}, effort = {effort} are not allowed: the bounds must be finite numbers with lower <= upper, the effort a finite number >= 0"
        )
    })
}

/// Why a link's `<inertial>` is not a rigid body's, if it is not: a finite mass ≥ 0, a finite
/// origin, and a finite inertia `[ixx, ixy, ixz, iyy, iyz, izz]` about its centre of mass that
/// a body can have. A body's principal moments are
/// `I1 = b + c`, `I2 = a + c`, `I3 = a + b` for its second moments `a, b, c ≥ 0` along the
/// principal axes: each is ≥ 0 and at most the sum of the other two. Zero moments (a point
/// mass) and equality (a thin rod or plate, as the 5R's links) are bodies too, so the checks
/// allow a violation of 1e-5 of the moments' sum: a file's rounding (a thin rod turned by 10°,
/// written to 6 decimals, has a smallest moment of −1.1e-6 of the sum), far below a wrong sign
/// or a swapped entry.
fn unphysical_inertia(inertial: &urdf_rs::Inertial) -> Option<String> {
    let (mass, i, origin) = (inertial.mass.value, &inertial.inertia, &inertial.origin);
    let numbers = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    let finite_origin = finite(&origin.xyz.0) && finite(&origin.rpy.0);
    if !(mass.is_finite() && mass >= 0.0 && finite(&numbers) && finite_origin) {
        return Some(format!(
            "mass {mass} and inertia {numbers:?} are not allowed: the mass must be a finite number >= 0, the inertia and origin finite"
        ));
    }
    if numbers.iter().all(|&v| v == 0.0) {
        return None;
    }
    if mass == 0.0 {
        return Some(format!(
            "mass 0 with inertia {numbers:?} is not allowed: a massless link has zero inertia (give its <mass>, or zeros in <inertia>)"
        ));
    }
    let mut moments: Vec<f64> = inertia_matrix(i)
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .collect();
    moments.sort_by(f64::total_cmp);
    let tolerance = 1e-5 * moments.iter().map(|m| m.abs()).sum::<f64>();
    let shown = moments
        .iter()
        .map(|m| format!("{m:.6e}"))
        .collect::<Vec<_>>()
        .join(", ");
    if moments[0] < -tolerance {
        return Some(format!(
            "inertia {numbers:?} is not allowed: its principal moments [{shown}] must be >= 0 (the inertia matrix positive semi-definite)"
        ));
    }
    // With the moments sorted, the largest against the sum of the others is the one check.
    if moments[0] + moments[1] < moments[2] - tolerance {
        return Some(format!(
            "inertia {numbers:?} is not allowed: its principal moments [{shown}] violate the triangle inequality: each must be at most the sum of the other two (here {:.6e} + {:.6e} < {:.6e})",
            moments[0], moments[1], moments[2]
        ));
    }
    None
}

/// The symmetric matrix of URDF's six inertia numbers.
fn inertia_matrix(i: &urdf_rs::Inertia) -> Matrix3<f64> {
    Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    )
}

impl<'r> Tree<'r> {
    pub(crate) fn new(robot: &'r urdf_rs::Robot, file: &'r Path) -> Result<Self, Error> {
        let invalid = |element: String, message: String| Error::invalid(file, element, message);
        let mut link_index = HashMap::new();
        for (i, link) in robot.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(invalid(
                    format!("link \"{}\"", link.name),
                    "two links have this name; link names must be unique".into(),
                ));
            }
            if let Some(message) = unphysical_inertia(&link.inertial) {
                return Err(invalid(
                    format!("link \"{}\" <inertial>", link.name),
                    message,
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
            let movable = !matches!(joint.joint_type, JointType::Fixed);
            if let Some(message) = unphysical_limit(&joint.limit).filter(|_| movable) {
                return Err(invalid(format!("{} <limit>", element()), message));
            }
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
    pub(crate) fn walk(&self, link: usize, visit: &mut impl FnMut(usize)) {
        let mut stack = vec![link];
        while let Some(l) = stack.pop() {
            visit(l);
            stack.extend(self.child_joints[l].iter().rev().map(|&j| self.ends[j].1));
        }
    }

    pub(crate) fn link(&self, name: &str, key: &str) -> Result<usize, Error> {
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

    pub(crate) fn name(&self, link: usize) -> &'r str {
        &self.robot.links[link].name
    }

    /// The joints from `link` up to `ancestor`, nearest first, or `None` if `ancestor` is not
    /// above `link`.
    pub(crate) fn path_up(&self, mut link: usize, ancestor: usize) -> Option<Vec<usize>> {
        let mut path = Vec::new();
        while link != ancestor {
            let j = self.parent_joint[link]?;
            path.push(j);
            link = self.ends[j].0;
        }
        Some(path)
    }

    pub(crate) fn origin(&self, joint: usize) -> Isometry3<f64> {
        let o = &self.robot.joints[joint].origin;
        pose(o.xyz.0, o.rpy.0)
    }

    /// The link's own inertia in its frame.
    pub(crate) fn inertia(&self, link: usize) -> Inertia {
        let inertial = &self.robot.links[link].inertial;
        Inertia::at_centre(inertial.mass.value, inertia_matrix(&inertial.inertia))
            .transformed(&pose(inertial.origin.xyz.0, inertial.origin.rpy.0))
    }
}
