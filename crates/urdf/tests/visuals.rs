//! The links' `<visual>` elements on the chain: each on the body its link rides on, its origin
//! composed with the fixed joints between, its colour inline or from a robot-level material;
//! bad visuals are errors naming the link.

use std::path::Path;

use mobman_dynamics::Arm;
use mobman_urdf::{Chain, ChainSpec, Geometry, UrdfArm};
use nalgebra::{SVector, Vector3};

const ARM: &str = r#"<robot name="v">
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base"><visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.1" length="0.2"/></geometry>
    <material name="blue"/></visual></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial><visual><origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
    <geometry><mesh filename="package://p/arm.stl" scale="2 2 2"/></geometry></visual></link>
  <link name="tool"><visual><geometry><box size="0.1 0.2 0.3"/></geometry>
    <material name="red"><color rgba="1 0 0 1"/></material></visual></link>
  <joint name="turn" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="fix" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0.5 0 0"/></joint>
</robot>"#;

fn spec() -> ChainSpec {
    ChainSpec {
        mount: [0.1, 0.0, 0.3],
        tip_link: Some("tool".into()),
        ..ChainSpec::default()
    }
}

/// Each visual's pose, put on its body's link frame, is where the link's frame and origin put
/// it: the platform's base cylinder at the mount, the tool's box at the tip frame.
#[test]
fn visuals_ride_on_their_bodies() {
    let chain = Chain::parse(ARM, Path::new("v.urdf"), &spec()).unwrap();
    let v = &chain.visuals;
    assert_eq!(v.len(), 3);
    assert_eq!((v[0].link.as_str(), v[0].body), ("base", None));
    assert_eq!(v[0].color, Some([0.0, 0.0, 1.0, 1.0]));
    assert!((v[0].origin.translation.vector - Vector3::new(0.1, 0.0, 0.4)).norm() < 1e-15);
    assert_eq!((v[1].link.as_str(), v[1].body), ("arm", Some(0)));
    assert_eq!(
        v[1].geometry,
        Geometry::Mesh {
            mesh: "package://p/arm.stl".into(),
            scale: [2.0; 3]
        }
    );
    assert_eq!(v[1].color, None);
    assert_eq!((v[2].link.as_str(), v[2].body), ("tool", Some(0)));
    assert_eq!(v[2].color, Some([1.0, 0.0, 0.0, 1.0]));
    // At q = 0.7, the box (on body 0, the arm's link frame 1) is at the tool point.
    let arm = UrdfArm::<1, 4>::new(chain.clone()).unwrap();
    let q = SVector::<f64, 1>::new(0.7);
    let frames = arm.link_frames(&q);
    let at = frames[1] * v[2].origin;
    assert!((at.translation.vector - arm.tool_point(&q)).norm() < 1e-15);
}

fn error(text: &str) -> String {
    Chain::parse(text, Path::new("v.urdf"), &spec())
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_visuals_name_their_link() {
    let e = error(&ARM.replace(r#"<material name="blue"/>"#, r#"<material name="green"/>"#));
    assert!(
        e.contains("link \"base\" <visual> 1")
            && e.contains("name=\"green\"")
            && e.contains("defined there: blue"),
        "{e}"
    );
    let e = error(&ARM.replace("rgba=\"1 0 0 1\"", "rgba=\"2 0 0 1\""));
    assert!(
        e.contains("link \"tool\"") && e.contains("four numbers in 0 to 1"),
        "{e}"
    );
    let e = error(&ARM.replace("size=\"0.1 0.2 0.3\"", "size=\"0.1 -0.2 0.3\""));
    assert!(e.contains("<box>") && e.contains(">= 0"), "{e}");
    let e = error(&ARM.replace("scale=\"2 2 2\"", "scale=\"2 inf 2\""));
    assert!(e.contains("link \"arm\"") && e.contains("scale"), "{e}");
}
