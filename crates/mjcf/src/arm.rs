//! The arm's chain of bodies as the bodies of the MJCF tree, whatever its kind (the 5R's from
//! `Arm::five_r_chain`, a URDF arm's from its file: both a [`Chain`]), so that one writer serves
//! both.

use mobman_scenario::mobman_urdf::{Chain, ChainJoint, Inertia};
use nalgebra::Isometry3;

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
        let chain = mobman_scenario::Arm::default().five_r_chain().unwrap();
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
