//! The MJCF documents are well-formed XML with the expected bodies, masses, motors and initial
//! state; scenarios MuJoCo cannot represent are refused by key. (That MuJoCo loads them and
//! agrees with mobman's terms is tested from Python: crates/python/tests/test_mjcf.py.)

use std::collections::HashMap;
use std::path::Path;

use mobman_mjcf::{Error, to_mjcf};
use mobman_scenario::Scenario;
use quick_xml::Reader;
use quick_xml::events::Event;

/// One element: its tag, its attributes and the names of the bodies it sits in.
#[derive(Debug)]
struct Element {
    tag: String,
    attributes: HashMap<String, String>,
    bodies: Vec<String>,
}

/// Every element of `xml`, in order; panics unless it is well formed (tags matched).
fn elements(xml: &str) -> Vec<Element> {
    let mut reader = Reader::from_str(xml);
    let mut out = Vec::new();
    let mut open: Vec<(String, Option<String>)> = Vec::new();
    loop {
        let event = reader.read_event().expect("well-formed XML");
        let (start, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::End(_) => {
                open.pop().expect("an open element");
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let e = start.expect("a start tag");
        let tag = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
        let attributes: HashMap<String, String> = e
            .attributes()
            .map(|a| {
                let a = a.expect("a well-formed attribute");
                (
                    String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                    String::from_utf8(a.value.to_vec()).unwrap(),
                )
            })
            .collect();
        let bodies = open.iter().filter_map(|(_, b)| b.clone()).collect();
        let body = (tag == "body").then(|| attributes["name"].clone());
        out.push(Element {
            tag: tag.clone(),
            attributes,
            bodies,
        });
        if !empty {
            open.push((tag, body));
        }
    }
    assert!(open.is_empty(), "unclosed elements: {open:?}");
    out
}

fn named<'e>(elements: &'e [Element], tag: &str) -> Vec<&'e Element> {
    elements.iter().filter(|e| e.tag == tag).collect()
}

fn names(elements: &[Element], tag: &str) -> Vec<String> {
    named(elements, tag)
        .iter()
        .map(|e| e.attributes["name"].clone())
        .collect()
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect()
}

fn total_mass(elements: &[Element]) -> f64 {
    named(elements, "inertial")
        .iter()
        .map(|e| e.attributes["mass"].parse::<f64>().unwrap())
        .sum()
}

fn ur5() -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/ur5-circle.toml");
    Scenario::load(&dir).unwrap()
}

#[test]
fn the_5r_on_rex_has_its_bodies_joints_and_motors() {
    let scenario = Scenario::default();
    let xml = to_mjcf(&scenario).unwrap();
    let e = elements(&xml);
    assert_eq!(
        names(&e, "body"),
        [
            "platform", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr", "link1", "link2", "link3",
            "gripper"
        ]
    );
    // Nested as the chain: the gripper (joints q4 and q5) under link3 under link2 ...
    let gripper = named(&e, "body").into_iter().last().unwrap();
    assert_eq!(gripper.bodies, ["platform", "link1", "link2", "link3"]);
    assert_eq!(
        names(&e, "joint"),
        [
            "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr", "q1", "q2", "q3", "q4", "q5"
        ]
    );
    assert_eq!(names(&e, "freejoint"), ["platform"]);
    assert_eq!(
        names(&e, "motor"),
        [
            "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr", "q1", "q2", "q3", "q4", "q5"
        ]
    );
    for motor in &named(&e, "motor")[..4] {
        assert_eq!(motor.attributes["gear"], "0.5");
    }
    assert_eq!(names(&e, "site"), ["tool"]);
    // m_p + 4 m_k + the arm's 7 kg.
    let p = &scenario.platform;
    let expected = p.mass + 4.0 * p.wheel_mass + 7.0;
    assert!(
        (total_mass(&e) - expected).abs() < 1e-12,
        "{}",
        total_mass(&e)
    );
    // The wheels at the contact points, turning about their axles.
    let wheel = |name: &str| {
        named(&e, "body")
            .into_iter()
            .find(|b| b.attributes["name"] == name)
            .unwrap()
    };
    assert_eq!(
        numbers(&wheel("wheel_rr").attributes["pos"]),
        [-0.365, -0.387, 0.0]
    );
    let spin = 0.5 * p.wheel_mass * p.wheel_radius * p.wheel_radius;
    let wheel_inertial = named(&e, "inertial")
        .into_iter()
        .find(|i| i.bodies.last().map(String::as_str) == Some("wheel_fl"))
        .unwrap();
    assert_eq!(
        numbers(&wheel_inertial.attributes["diaginertia"]),
        [0.15, spin, 0.15]
    );
    // The initial state: the platform at (0.5, -0.5) on its wheels, heading 0, the arm at 0.
    let key = &named(&e, "key")[0].attributes["qpos"];
    let mut qpos = vec![0.5, -0.5, 0.127, 1.0, 0.0, 0.0, 0.0];
    qpos.extend([0.0; 9]);
    assert_eq!(numbers(key), qpos);
    // Friction: sliding f, no torsion and no rolling friction in the contact (condim 3), on
    // the floor and on every wheel; the rolling resistance μ N r on each wheel's hinge, N the
    // static load of 58.52 kg on four equally loaded wheels.
    let surfaces: Vec<_> = named(&e, "geom")
        .into_iter()
        .filter(|g| g.attributes.get("contype").map(String::as_str) == Some("1"))
        .collect();
    assert_eq!(surfaces.len(), 5);
    for g in surfaces {
        assert_eq!(numbers(&g.attributes["friction"]), [0.5, 0.0, 0.0]);
        assert_eq!(g.attributes["condim"], "3");
    }
    let wheels: Vec<_> = named(&e, "joint")
        .into_iter()
        .filter(|j| j.attributes["name"].starts_with("wheel_"))
        .collect();
    assert_eq!(wheels.len(), 4);
    for j in wheels {
        let loss = numbers(&j.attributes["frictionloss"])[0];
        assert!(
            (loss - 0.1 * 58.52 * 9.81 / 4.0 * 0.127).abs() < 1e-12,
            "{loss}"
        );
    }
}

/// The gripper body of the 5R carries its payload (a point mass at the tool point here): the
/// plant MuJoCo simulates is the one mobman's dynamics integrate.
#[test]
fn the_5r_gripper_carries_the_payload() {
    let loaded = Scenario::parse("[arm]\npayload = { mass = 1.0 }\n").unwrap();
    let e = elements(&to_mjcf(&loaded).unwrap());
    let plain = elements(&to_mjcf(&Scenario::default()).unwrap());
    assert!((total_mass(&e) - total_mass(&plain) - 1.0).abs() < 1e-12);
    let gripper = |e: &[Element]| -> (f64, Vec<f64>) {
        let inertial = named(e, "inertial").into_iter().last().unwrap();
        assert_eq!(inertial.bodies.last().unwrap(), "gripper");
        let mass = inertial.attributes["mass"].parse().unwrap();
        (mass, numbers(&inertial.attributes["pos"]))
    };
    // The box (1 kg, centre 0.25 m along) and the payload (1 kg at the tool, 0.5 m).
    assert_eq!(gripper(&plain), (1.0, vec![0.25, 0.0, 0.0]));
    assert_eq!(gripper(&e), (2.0, vec![0.375, 0.0, 0.0]));
}

#[test]
fn the_ur5_keeps_its_links_joints_and_effort_limits() {
    let scenario = ur5();
    let xml = to_mjcf(&scenario).unwrap();
    let e = elements(&xml);
    let links = [
        "shoulder_link",
        "upper_arm_link",
        "forearm_link",
        "wrist_1_link",
        "wrist_2_link",
        "wrist_3_link",
    ];
    let bodies = names(&e, "body");
    assert_eq!(
        bodies[..6],
        [
            "platform",
            "wheel_fl",
            "wheel_fr",
            "wheel_rl",
            "wheel_rr",
            "base_link"
        ]
    );
    assert_eq!(bodies[6..], links);
    let joints = names(&e, "joint");
    assert_eq!(
        joints[4..],
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    let ranges: Vec<Vec<f64>> = named(&e, "motor")[4..]
        .iter()
        .map(|m| numbers(&m.attributes["ctrlrange"]))
        .collect();
    assert_eq!(ranges[0], [-150.0, 150.0]);
    assert_eq!(ranges[5], [-28.0, 28.0]);
    let built = scenario.build().unwrap();
    let chain = built.chain().unwrap();
    let p = &scenario.platform;
    let expected = p.mass + 4.0 * p.wheel_mass + chain.total_mass;
    assert!((total_mass(&e) - expected).abs() < 1e-12);
    assert_eq!(names(&e, "site"), ["tool0"]);
    let key = numbers(&named(&e, "key")[0].attributes["qpos"]);
    assert_eq!(key[11..], scenario.initial.arm.as_deref().unwrap()[..]);
}

fn refused(scenario: &Scenario) -> String {
    match to_mjcf(scenario) {
        Err(e @ Error::NotRepresentable { .. }) => e.to_string(),
        other => panic!("expected NotRepresentable, got {other:?}"),
    }
}

#[test]
fn what_mujoco_cannot_represent_is_refused_by_key() {
    let mut patched = Scenario::parse(
        "[[terrain.patch]]\nx = [1.0, 2.0]\ny = [-1.0, 1.0]\nlongitudinal_friction = 0.3\nlateral_friction = 0.2\nblend = 0.5\n",
    )
    .unwrap();
    assert!(refused(&patched).starts_with("`terrain.patch` = (1 patches)"));
    patched.terrain.patch.clear();
    assert!(to_mjcf(&patched).is_ok());

    let mut flat = Scenario::default();
    flat.platform.wheel_inertia_z = 0.001;
    assert!(refused(&flat).starts_with("`platform.wheel_inertia_z` = 0.001"));

    // An invalid scenario gives the scenario's own error.
    let mut bad = Scenario::default();
    bad.platform.mass = -1.0;
    assert!(matches!(to_mjcf(&bad), Err(Error::Scenario(_))));
}
