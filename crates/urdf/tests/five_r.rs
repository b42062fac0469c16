//! `robots/rex-5r.urdf` through the numeric model equals the paper's 5R through its generated
//! symbolic model (`mobman_dynamics::Arm5R`): two independent routes, one answer.

use std::path::{Path, PathBuf};

use arm5r_model::ArmParams;
use mobman_dynamics::{Arm, Arm5R};
use mobman_urdf::{Chain, ChainSpec, UrdfArm};
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use rex_model::Heading;

fn file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/rex-5r.urdf")
}

/// The 5R of `p` as URDF text, written from docs/model.md, The arm (as robots/rex-5r.urdf is).
fn urdf(p: &ArmParams) -> String {
    let [l1, l2, l3, _] = p.link_lengths;
    let [m1, m2, m3, m4] = p.link_masses;
    let [bx, by, bz] = p.gripper_box;
    let link = |name: &str, com: [f64; 3], m: f64, i: [f64; 3]| {
        format!(
            r#"<link name="{name}"><inertial><origin xyz="{} {} {}"/><mass value="{m}"/>
            <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial></link>"#,
            com[0], com[1], com[2], i[0], i[1], i[2]
        )
    };
    let joint = |name: &str, parent: &str, child: &str, at: [f64; 3], axis: &str| {
        format!(
            r#"<joint name="{name}" type="continuous"><origin xyz="{} {} {}"/>
            <parent link="{parent}"/><child link="{child}"/><axis xyz="{axis}"/></joint>"#,
            at[0], at[1], at[2]
        )
    };
    let rod = |m: f64, l: f64| m * l * l / 12.0;
    [
        r#"<robot name="5r"><link name="base_link"/>"#.to_string(),
        link(
            "l1",
            [0.0, 0.0, l1 / 2.0],
            m1,
            [rod(m1, l1), rod(m1, l1), 0.0],
        ),
        link(
            "l2",
            [l2 / 2.0, 0.0, 0.0],
            m2,
            [0.0, rod(m2, l2), rod(m2, l2)],
        ),
        link(
            "l3",
            [l3 / 2.0, 0.0, 0.0],
            m3,
            [0.0, rod(m3, l3), rod(m3, l3)],
        ),
        r#"<link name="wrist"/>"#.into(),
        link(
            "gripper",
            [bx / 2.0, 0.0, 0.0],
            m4,
            [by * by + bz * bz, bx * bx + bz * bz, bx * bx + by * by].map(|s| m4 / 12.0 * s),
        ),
        r#"<link name="tool"/>"#.into(),
        joint("q1", "base_link", "l1", [0.0; 3], "0 0 1"),
        joint("q2", "l1", "l2", [0.0, 0.0, l1], "0 -1 0"),
        joint("q3", "l2", "l3", [l2, 0.0, 0.0], "0 -1 0"),
        joint("q4", "l3", "wrist", [l3, 0.0, 0.0], "0 -1 0"),
        joint("q5", "wrist", "gripper", [0.0; 3], "1 0 0"),
        format!(
            r#"<joint name="tool" type="fixed"><origin xyz="{bx} 0 0"/><parent link="gripper"/>
            <child link="tool"/></joint></robot>"#
        ),
    ]
    .concat()
}

fn assert_same(urdf: &UrdfArm<5, 8>, symbolic: &Arm5R, q: [f64; 8], dq: [f64; 8]) {
    let (q, dq) = (SVector::from(q), SVector::from(dq));
    let g = 9.81;
    let a = urdf.dynamics(g, Heading::new(q[2]), &q, &dq);
    let b = symbolic.dynamics(g, Heading::new(q[2]), &q, &dq);
    let scale = 1.0 + b.m.amax() + b.c.amax() + b.d.amax();
    for (name, err) in [
        ("M", (a.m - b.m).amax()),
        ("C", (a.c - b.c).amax()),
        ("D", (a.d - b.d).amax()),
        (
            "V",
            (urdf.potential_energy(g, &q) - symbolic.potential_energy(g, &q)).abs(),
        ),
    ] {
        assert!(
            err < 1e-12 * scale,
            "{name}: {err:e} at q = {q:?}, dq = {dq:?}"
        );
    }
    let joints = q.fixed_rows::<5>(3).into_owned();
    let tool = (urdf.tool_point(&joints) - symbolic.tool_point(&joints)).amax();
    assert!(tool < 1e-14, "tool point off by {tool:e}");
    // The N body frames of the URDF arm are the 5R's five frames, between the mount and the tip.
    let frames = urdf.link_frames(&joints);
    assert_eq!(frames.len(), 7);
    for (u, s) in frames[1..6].iter().zip(symbolic.link_frames(&joints)) {
        assert!((u.to_homogeneous() - s.to_homogeneous()).amax() < 1e-14);
    }
    assert!((urdf.mass() - symbolic.mass()).abs() < 1e-14);
}

fn state() -> impl Strategy<Value = ([f64; 8], [f64; 8])> {
    (
        prop::array::uniform8(-3.0..3.0f64),
        prop::array::uniform8(-2.0..2.0f64),
    )
}

#[test]
fn the_shipped_file_is_the_paper_s_arm() {
    let spec = ChainSpec::default();
    let chain = Chain::load(&file(), &spec).unwrap();
    assert_eq!(chain.base_link, "base_link");
    assert_eq!(chain.tip_link, "tool");
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["q1", "q2", "q3", "q4", "q5"]);
    let arm = UrdfArm::<5, 8>::new(chain).unwrap();
    let five_r = Arm5R::default();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    for _ in 0..200 {
        let (q, dq) = state().new_tree(&mut runner).unwrap().current();
        assert_same(&arm, &five_r, q, dq);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_5r_with_any_mount_matches_the_symbolic_model(
        l in prop::array::uniform4(0.2..1.5f64),
        m in prop::array::uniform4(0.3..4.0f64),
        b in prop::array::uniform3(0.1..0.6f64),
        mount in prop::array::uniform3(-0.3..0.3f64),
        (q, dq) in state(),
    ) {
        let params = ArmParams { mount, link_lengths: l, link_masses: m, gripper_box: b };
        let spec = ChainSpec { mount, ..ChainSpec::default() };
        let chain = Chain::parse(&urdf(&params), Path::new("5r.urdf"), &spec).unwrap();
        let arm = UrdfArm::<5, 8>::new(chain).unwrap();
        assert_same(&arm, &Arm5R::new(params).unwrap(), q, dq);
    }
}
