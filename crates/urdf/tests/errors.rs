//! Every rejected URDF gets an error naming the file, the element and what is allowed.

use std::path::Path;

use mobman_urdf::{Chain, ChainSpec, Error, UrdfArm};

const FILE: &str = "arm.urdf";

/// base → a (revolute) → b (`joint_b` of type `kind`) → c, with c's extra text.
fn two_joints(kind: &str, extra: &str) -> String {
    format!(
        r#"<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
        <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="jb" type="{kind}"><parent link="a"/><child link="b"/>{extra}</joint>
        </robot>"#
    )
}

fn error(text: &str, spec: &ChainSpec) -> String {
    let e = Chain::parse(text, Path::new(FILE), spec).unwrap_err();
    let message = e.to_string();
    assert!(message.contains(FILE), "the file is not named: {message}");
    message
}

fn tip(name: &str) -> ChainSpec {
    ChainSpec {
        tip_link: Some(name.into()),
        ..ChainSpec::default()
    }
}

fn assert_contains(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "{part:?} not in: {message}");
    }
}

#[test]
fn not_a_urdf() {
    let xacro = r#"<robot xmlns:xacro="http://ros.org/wiki/xacro" name="r">
        <xacro:include filename="arm.xacro"/><link name="a"/></robot>"#;
    assert_contains(
        &error(xacro, &tip("a")),
        &["unexpanded xacro", "expand xacro"],
    );
    assert_contains(&error("hello", &tip("a")), &["no <robot> element"]);
    assert_contains(
        &error("<robot name=\"r\"></robot>", &tip("a")),
        &["no <link>"],
    );
    assert_contains(
        &error("<robot name=\"r\"><link", &tip("a")),
        &["not a URDF robot"],
    );
}

#[test]
fn a_missing_file_is_named() {
    let e = Chain::load(Path::new("/nonexistent/arm.urdf"), &ChainSpec::default()).unwrap_err();
    assert!(matches!(e, Error::Read { .. }));
    assert!(e.to_string().contains("/nonexistent/arm.urdf"), "{e}");
}

#[test]
fn joint_types_the_chain_cannot_take() {
    for kind in ["floating", "planar"] {
        let e = error(&two_joints(kind, ""), &tip("b"));
        assert_contains(
            &e,
            &[
                "joint \"jb\"",
                &format!("`{kind}`"),
                "allowed on the chain: revolute, continuous, prismatic, fixed",
            ],
        );
    }
    let mimic = two_joints("revolute", r#"<axis xyz="0 1 0"/><mimic joint="ja"/>"#);
    assert_contains(
        &error(&mimic, &tip("b")),
        &["joint \"jb\"", "mimics joint \"ja\"", "only off the chain"],
    );
    let zero = two_joints("revolute", r#"<axis xyz="0 0 0"/>"#);
    assert_contains(
        &error(&zero, &tip("b")),
        &["joint \"jb\"", "<axis xyz>", "non-zero"],
    );
}

#[test]
fn off_the_chain_a_floating_or_mimic_joint_is_locked() {
    // jb is off the chain base → a: allowed, its link rides on a.
    for (kind, extra) in [("floating", ""), ("revolute", r#"<mimic joint="ja"/>"#)] {
        let chain = Chain::parse(&two_joints(kind, extra), Path::new(FILE), &tip("a")).unwrap();
        assert_eq!(chain.len(), 1);
    }
}

#[test]
fn unknown_names() {
    let text = two_joints("revolute", "");
    assert_contains(
        &error(&text, &tip("hand")),
        &["tip_link \"hand\"", "no link of this name", "a, b, base"],
    );
    let spec = ChainSpec {
        base_link: Some("bsae".into()),
        ..tip("b")
    };
    assert_contains(&error(&text, &spec), &["base_link \"bsae\""]);
    let dangling = text.replace(r#"<child link="b"/>"#, r#"<child link="bb"/>"#);
    assert_contains(
        &error(&dangling, &tip("a")),
        &["joint \"jb\"", "child link \"bb\" is not a <link>"],
    );
}

#[test]
fn trees_only() {
    // b → base closes a cycle: no root.
    let cycle = two_joints("fixed", "").replace(
        "</robot>",
        r#"<joint name="back" type="fixed"><parent link="b"/><child link="base"/></joint></robot>"#,
    );
    assert_contains(&error(&cycle, &tip("b")), &["cycle"]);
    // A second parent for b.
    let two_parents = two_joints("fixed", "").replace(
        "</robot>",
        r#"<joint name="again" type="fixed"><parent link="base"/><child link="b"/></joint></robot>"#,
    );
    assert_contains(
        &error(&two_parents, &tip("b")),
        &[
            "joint \"again\"",
            "already the child of joint \"jb\"",
            "tree",
        ],
    );
    let twice = two_joints("fixed", "")
        .replace(r#"<link name="b"/>"#, r#"<link name="b"/><link name="b"/>"#);
    assert_contains(&error(&twice, &tip("b")), &["link \"b\"", "unique"]);
}

#[test]
fn where_the_chain_starts_and_ends() {
    let text = two_joints("revolute", r#"<axis xyz="0 1 0"/>"#).replace(
        "</robot>",
        r#"<link name="side"/><joint name="js" type="fixed"><parent link="a"/><child link="side"/></joint></robot>"#,
    );
    assert_contains(
        &error(&text, &ChainSpec::default()),
        &["tip_link (missing)", "several leaves", "\"b\"", "\"side\""],
    );
    let spec = ChainSpec {
        base_link: Some("a".into()),
        ..tip("b")
    };
    assert_contains(
        &error(&text, &spec),
        &[
            "joint \"ja\"",
            "`revolute`",
            "base_link must hang from the root by fixed joints",
        ],
    );
    let fixed = text.replace(r#"name="ja" type="revolute""#, r#"name="ja" type="fixed""#);
    let spec = ChainSpec {
        base_link: Some("a".into()),
        ..tip("base")
    };
    assert_contains(
        &error(&fixed, &spec),
        &["tip_link \"base\"", "not below base_link \"a\""],
    );
    // A chain of fixed joints only has nothing to move.
    let spec = ChainSpec {
        base_link: Some("side".into()),
        ..tip("side")
    };
    let e = Chain::parse(&fixed, Path::new(FILE), &spec);
    let e = e.unwrap_err();
    assert!(matches!(e, Error::JointCount { found: 0, .. }), "{e}");
    assert_contains(&e.to_string(), &["1 to 7"]);
}

#[test]
fn at_most_seven_joints_and_exactly_the_size_asked_for() {
    let mut text = String::from(r#"<robot name="r"><link name="l0"/>"#);
    for k in 1..=8 {
        text += &format!(
            r#"<link name="l{k}"/><joint name="j{k}" type="continuous"><parent link="l{}"/><child link="l{k}"/></joint>"#,
            k - 1
        );
    }
    text += "</robot>";
    let e = error(&text, &tip("l8"));
    assert_contains(&e, &["has 8 movable joints", "1 to 7"]);
    let chain = Chain::parse(&text, Path::new(FILE), &tip("l3")).unwrap();
    let e = UrdfArm::<2, 5>::new(chain).unwrap_err();
    assert_contains(
        &e.to_string(),
        &["has 3 movable joints", "2 (the size asked for)"],
    );
}

#[test]
fn bad_numbers() {
    let text = two_joints("fixed", "").replace(
        r#"<link name="a"/>"#,
        r#"<link name="a"><inertial><mass value="-1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#,
    );
    assert_contains(
        &error(&text, &tip("b")),
        &["link \"a\" <inertial>", "finite number >= 0"],
    );
    let text = two_joints("fixed", "").replace(r#"<link name="b"/>"#, r#"<link name="b"><inertial><mass value="x"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#);
    assert_contains(&error(&text, &tip("b")), &["not a URDF robot"]);
}
