//! Random URDF chains for the property tests: random joint types, origins, axes and inertias,
//! fixed joints on the chain, a locked branch off it, links fixed to base_link, tiny masses.

#![allow(dead_code)]

use proptest::prelude::*;

/// One random link's inertial: mass, centre of mass, orientation, principal moments.
#[derive(Clone, Debug)]
pub struct Body {
    pub mass: f64,
    pub com: [f64; 3],
    pub rpy: [f64; 3],
    pub moments: [f64; 3],
}

#[derive(Clone, Debug)]
pub struct Joint {
    /// 0 revolute, 1 continuous, 2 prismatic.
    pub kind: u8,
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    pub axis: [f64; 3],
    /// A fixed joint and a massive link after this joint's link, on the chain.
    pub fixed_after: Option<([f64; 3], Body)>,
    /// A locked revolute branch hanging off this joint's link.
    pub branch: Option<([f64; 3], Body)>,
}

fn body() -> impl Strategy<Value = Body> {
    (
        prop_oneof![1e-4..1e-3f64, 0.1..3.0f64],
        prop::array::uniform3(-0.3..0.3f64),
        prop::array::uniform3(-3.0..3.0f64),
        // Principal moments of a physical body obey the triangle inequality: from a random
        // (a, b, c) ≥ 0 of second moments, I = (b + c, a + c, a + b).
        prop::array::uniform3(0.0..0.05f64),
    )
        .prop_map(|(mass, com, rpy, s)| Body {
            mass,
            com,
            rpy,
            moments: [s[1] + s[2], s[0] + s[2], s[0] + s[1]].map(|x| x * mass),
        })
}

fn axis() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-1.0..1.0f64).prop_filter("a usable axis", |a| {
        a.iter().map(|x| x * x).sum::<f64>() > 0.05
    })
}

fn joint() -> impl Strategy<Value = Joint> {
    (
        0u8..3,
        prop::array::uniform3(-0.4..0.4f64),
        prop::array::uniform3(-3.0..3.0f64),
        axis(),
        prop::option::of((prop::array::uniform3(-0.3..0.3f64), body())),
        prop::option::of((prop::array::uniform3(-0.3..0.3f64), body())),
    )
        .prop_map(|(kind, xyz, rpy, axis, fixed_after, branch)| Joint {
            kind,
            xyz,
            rpy,
            axis,
            fixed_after,
            branch,
        })
}

/// A random chain of `n` movable joints with its bodies, plus a body fixed to base_link.
pub fn chain(n: usize) -> impl Strategy<Value = (Vec<Joint>, Vec<Body>, Body)> {
    (
        prop::collection::vec(joint(), n),
        prop::collection::vec(body(), n),
        body(),
    )
}

fn v3(v: [f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

fn link(name: &str, b: &Body) -> String {
    let [ixx, iyy, izz] = b.moments;
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{}" rpy="{}"/><mass value="{}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link>"#,
        v3(b.com),
        v3(b.rpy),
        b.mass
    )
}

/// The URDF text of a chain; its tip link is `tip`. Link and joint names overlap on purpose
/// (`j0` is both), as real files do.
pub fn urdf(joints: &[Joint], bodies: &[Body], on_base: &Body) -> String {
    let mut out = vec![
        r#"<robot name="random"><link name="base"/>"#.to_string(),
        link("base_plate", on_base),
        r#"<joint name="plate" type="fixed"><origin xyz="0.1 0 -0.05"/><parent link="base"/><child link="base_plate"/></joint>"#.into(),
    ];
    let mut parent = "base".to_string();
    for (k, (j, b)) in joints.iter().zip(bodies).enumerate() {
        let kind = ["revolute", "continuous", "prismatic"][j.kind as usize];
        let name = format!("j{k}");
        out.push(link(&name, b));
        out.push(format!(
            r#"<joint name="{name}" type="{kind}"><origin xyz="{}" rpy="{}"/><parent link="{parent}"/><child link="{name}"/><axis xyz="{}"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>"#,
            v3(j.xyz),
            v3(j.rpy),
            v3(j.axis)
        ));
        parent = name.clone();
        if let Some((at, body)) = &j.fixed_after {
            let child = format!("{name}_fixed");
            out.push(link(&child, body));
            out.push(format!(
                r#"<joint name="{child}" type="fixed"><origin xyz="{}" rpy="0.3 -0.2 0.1"/><parent link="{parent}"/><child link="{child}"/></joint>"#,
                v3(*at)
            ));
            parent = child;
        }
        if let Some((at, body)) = &j.branch {
            let child = format!("{name}_branch");
            out.push(link(&child, body));
            out.push(format!(
                r#"<joint name="{child}" type="revolute"><origin xyz="{}"/><parent link="{parent}"/><child link="{child}"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
                v3(*at)
            ));
        }
    }
    out.push(format!(
        r#"<link name="tip"/><joint name="tip" type="fixed"><origin xyz="0 0 0.1"/><parent link="{parent}"/><child link="tip"/></joint></robot>"#
    ));
    out.concat()
}
