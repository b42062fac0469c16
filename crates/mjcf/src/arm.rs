//! The arm as a chain of bodies, whatever its kind: the 5R from its parameters (docs/model.md,
//! The arm) in the form a URDF arm already has ([`Chain`]), so that one writer serves both.

use arm5r_model::ArmParams;
use mobman_scenario::mobman_urdf::{Chain, ChainJoint, Inertia, Payload, five_r_chain};
use nalgebra::Isometry3;

/// The 5R of `[arm]` with its payload: the chain its dynamics are built from
/// ([`five_r_chain`], which names it as `robots/rex-5r.urdf` does).
pub(crate) fn five_r(arm: &mobman_scenario::Arm) -> Chain {
    let chain = five_r_chain(&ArmParams {
        mount: arm.mount,
        link_lengths: arm.link_lengths,
        link_masses: arm.link_masses,
        gripper_box: arm.gripper_box,
    });
    match arm.payload {
        Some(p) => chain.with_payload(&Payload {
            mass: p.mass,
            com: p.com,
        }),
        None => chain,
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
