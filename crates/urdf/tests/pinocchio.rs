//! The UR5, the Kinova Jaco 2 (three continuous joints) and the Panda on the planar base against Pinocchio's own URDF parser and algorithms
//! (`crba`, `computeCoriolisMatrix`, `computeGeneralizedGravity`), from the fixtures that
//! `benches-baseline/pinocchio_urdf.py` writes, and the UR5 with a payload from
//! `benches-baseline/pinocchio_payload.py`: every term within 1e-9.

use std::path::{Path, PathBuf};

use mobman_dynamics::Arm;
use mobman_urdf::{Chain, ChainSpec, Payload, UrdfArm};
use nalgebra::{SMatrix, SVector};
use rex_model::Heading;
use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fixture(robot: &str) -> Value {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/pinocchio-{robot}.json"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn three(v: &Value) -> [f64; 3] {
    numbers(v).try_into().unwrap()
}

fn check<const N: usize, const W: usize>(robot: &str) {
    let f = fixture(robot);
    let spec = ChainSpec {
        base_link: Some(f["base_link"].as_str().unwrap().into()),
        tip_link: Some(f["tip_link"].as_str().unwrap().into()),
        mount: three(&f["mount"]),
        mount_rpy: three(&f["mount_rpy"]),
    };
    let mut chain = Chain::load(&root().join(f["urdf"].as_str().unwrap()), &spec).unwrap();
    if let Some(p) = f.get("payload") {
        let payload = Payload {
            mass: p["mass"].as_f64().unwrap(),
            com: three(&p["com"]),
        };
        chain = chain.with_payload(&payload);
    }
    let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
    let expected: Vec<&str> = f["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(names, expected);
    let arm = UrdfArm::<N, W>::new(chain).unwrap();
    assert!((arm.mass() - f["mass"].as_f64().unwrap()).abs() < 1e-12);
    let gravity = f["gravity"].as_f64().unwrap();
    let states = f["states"].as_array().unwrap();
    assert!(states.len() >= 5);
    for state in states {
        let q = SVector::<f64, W>::from_vec(numbers(&state["q"]));
        let dq = SVector::<f64, W>::from_vec(numbers(&state["dq"]));
        let matrix = |key: &str| {
            let rows: Vec<Vec<f64>> = state[key].as_array().unwrap().iter().map(numbers).collect();
            SMatrix::<f64, W, W>::from_fn(|i, j| rows[i][j])
        };
        let d = SVector::<f64, W>::from_vec(numbers(&state["d"]));
        let t = arm.dynamics(gravity, Heading::new(q[2]), &q, &dq);
        for (name, err) in [
            ("M", (t.m - matrix("m")).amax()),
            ("C", (t.c - matrix("c")).amax()),
            ("D", (t.d - d).amax()),
        ] {
            assert!(err < 1e-9, "{robot} {name}: off by {err:e} at q = {q:?}");
        }
    }
}

#[test]
fn ur5_matches_pinocchio() {
    check::<6, 9>("ur5");
}

/// A 2 kg point mass at tool0, written into the URDF for Pinocchio and given to mobman as
/// `Chain::with_payload` (`benches-baseline/pinocchio_payload.py`).
#[test]
fn ur5_with_a_payload_matches_pinocchio() {
    check::<6, 9>("ur5-payload");
}

#[test]
fn kinova_with_continuous_joints_matches_pinocchio() {
    check::<6, 9>("kinova");
}

#[test]
fn panda_matches_pinocchio() {
    check::<7, 10>("panda");
}
