//! The arm as a chain of bodies, whatever its kind: the 5R from its parameters (docs/model.md,
//! The arm) in the form a URDF arm already has ([`Chain`]), so that one writer serves both.

use mobman_scenario::mobman_urdf::{Chain, ChainJoint, Inertia, JointKind};
use nalgebra::{Isometry3, Matrix3, Unit, Vector3};

/// The 5R of docs/model.md, The arm, named as in `robots/rex-5r.urdf` (joints `q1`..`q5`, links
/// `link1`, `link2`, `link3`, `wrist`, `gripper`, the tool point `tool`).
pub(crate) fn five_r(arm: &mobman_scenario::Arm) -> Chain {
    let [l1, l2, l3, _] = arm.link_lengths;
    let [m1, m2, m3, m4] = arm.link_masses;
    let [bx, by, bz] = arm.gripper_box;
    let at = |x: f64, y: f64, z: f64| Isometry3::translation(x, y, z);
    // A body of mass m with inertia `about_com` about its centre `com`, in the joint's frame.
    let body = |m: f64, about_com: [f64; 3], com: Isometry3<f64>| {
        Inertia::at_centre(m, Matrix3::from_diagonal(&Vector3::from(about_com))).transformed(&com)
    };
    // Thin homogeneous rods: m l² / 12 across, nothing along.
    let rod_z = body(
        m1,
        [m1 * l1 * l1 / 12.0, m1 * l1 * l1 / 12.0, 0.0],
        at(0.0, 0.0, l1 / 2.0),
    );
    let rod_x = |m: f64, l: f64| {
        body(
            m,
            [0.0, m * l * l / 12.0, m * l * l / 12.0],
            at(l / 2.0, 0.0, 0.0),
        )
    };
    let gripper = body(
        m4,
        [
            m4 / 12.0 * (by * by + bz * bz),
            m4 / 12.0 * (bx * bx + bz * bz),
            m4 / 12.0 * (bx * bx + by * by),
        ],
        at(bx / 2.0, 0.0, 0.0),
    );
    let minus_y = -Vector3::y_axis();
    let joint = |name: &str, origin, axis: Unit<Vector3<f64>>, link: &str, body| ChainJoint {
        name: name.into(),
        kind: JointKind::Continuous,
        origin,
        axis,
        limits: None,
        effort: None,
        link: link.into(),
        body,
    };
    let [px, py, pz] = arm.mount;
    Chain {
        file: "(the 5R of [arm])".into(),
        base_link: "mount".into(),
        tip_link: "tool".into(),
        mount: at(px, py, pz),
        platform_body: Inertia::ZERO,
        joints: vec![
            joint("q1", at(px, py, pz), Vector3::z_axis(), "link1", rod_z),
            joint("q2", at(0.0, 0.0, l1), minus_y, "link2", rod_x(m2, l2)),
            joint("q3", at(l2, 0.0, 0.0), minus_y, "link3", rod_x(m3, l3)),
            joint("q4", at(l3, 0.0, 0.0), minus_y, "wrist", Inertia::ZERO),
            joint(
                "q5",
                Isometry3::identity(),
                Vector3::x_axis(),
                "gripper",
                gripper,
            ),
        ],
        tip: at(bx, 0.0, 0.0),
        total_mass: m1 + m2 + m3 + m4,
        visuals: Vec::new(),
    }
}

/// Bodies of the MJCF tree: consecutive chain joints whose first body is massless and whose
/// second joint sits at the first's frame (the 5R's wrist pitch and roll) share one body, with
/// their joints in order, as MuJoCo allows; MuJoCo refuses a moving body without mass.
pub(crate) struct Group<'c> {
    /// The body's frame in its parent's: the first joint's origin.
    pub origin: Isometry3<f64>,
    /// The joints, first the one nearest the platform.
    pub joints: Vec<&'c ChainJoint>,
}

impl Group<'_> {
    /// The last joint: its link names the body and its body is the group's.
    pub fn last(&self) -> &ChainJoint {
        self.joints.last().expect("a group has a joint")
    }
}

/// The chain's joints grouped into bodies.
pub(crate) fn groups(chain: &Chain) -> Vec<Group<'_>> {
    let mut out: Vec<Group<'_>> = Vec::new();
    for joint in &chain.joints {
        match out.last_mut() {
            Some(group)
                if group.last().body == Inertia::ZERO && joint.origin == Isometry3::identity() =>
            {
                group.joints.push(joint);
            }
            _ => out.push(Group {
                origin: joint.origin,
                joints: vec![joint],
            }),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_5r_wrist_shares_the_grippers_body() {
        let chain = five_r(&mobman_scenario::Arm::default());
        let groups = groups(&chain);
        let names: Vec<Vec<&str>> = groups
            .iter()
            .map(|g| g.joints.iter().map(|j| j.name.as_str()).collect())
            .collect();
        assert_eq!(
            names,
            [vec!["q1"], vec!["q2"], vec!["q3"], vec!["q4", "q5"]]
        );
        assert_eq!(groups[3].last().link, "gripper");
        assert_eq!(chain.total_mass, 7.0);
    }
}
