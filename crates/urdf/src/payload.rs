//! Payloads at the tip, and the paper's 5R as a chain so that it can carry one (docs/model.md,
//! Payloads).
//!
//! A payload is a point mass fixed in the tip link's frame. On a chain it joins the last
//! joint's body exactly: masses and first moments add, the rotational inertia gains the point's
//! parallel-axis term ([`Inertia::transformed`]). The 5R's generated dynamics are those of a box
//! gripper with its centre on the last link's axis, which a point mass off that axis is not; so
//! a loaded 5R is the same arm written as a chain ([`five_r_chain`]), its gripper body with the
//! payload, and [`LoadedFiveR`] draws and points like the 5R.

use arm5r_model::ArmParams;
use mobman_dynamics::{Arm, Arm5R, ArmTerms};
use nalgebra::{Isometry3, Matrix3, SVector, Translation3, Unit, Vector3};
use rex_model::Heading;

use crate::{Chain, ChainJoint, Inertia, JointKind, UrdfArm};

/// A point mass at the tip: `mass` \[kg\] at `com` \[m\] in the tip link's frame, whose origin
/// is the tool point (for the 5R, the gripper's far end, the axes the gripper body's: x along
/// the gripper).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    /// Its mass \[kg\], ≥ 0.
    pub mass: f64,
    /// Its position in the tip link's frame \[m\].
    pub com: [f64; 3],
}

impl Payload {
    /// The payload as a body in the last joint's body frame of `chain`.
    fn inertia(&self, chain: &Chain) -> Inertia {
        let at = chain.tip * Translation3::from(Vector3::from(self.com));
        Inertia::at_centre(self.mass, Matrix3::zeros()).transformed(&at)
    }
}

impl Chain {
    /// The chain with `payload` fixed to its tip link: the last body and the total mass gain
    /// it.
    pub fn with_payload(mut self, payload: &Payload) -> Chain {
        let body = payload.inertia(&self);
        if let Some(last) = self.joints.last_mut() {
            last.body += body;
        }
        self.total_mass += payload.mass;
        self
    }
}

/// The 5R of `p` (docs/model.md, The arm) as a chain: the joints of
/// [`arm5r_model::link_frames`], the rods and the gripper box as its bodies, the tip at the
/// gripper's far end; named as in `robots/rex-5r.urdf` (joints `q1`..`q5`, links `link1`,
/// `link2`, `link3`, `wrist`, `gripper`, the tool point `tool`).
pub fn five_r_chain(p: &ArmParams) -> Chain {
    let [l1, l2, l3, _] = p.link_lengths;
    let [m1, m2, m3, m4] = p.link_masses;
    let [bx, by, bz] = p.gripper_box;
    let rod = |mass: f64, length: f64, along: Vector3<f64>| {
        let across = mass * length * length / 12.0;
        let about_centre = Matrix3::from_diagonal(&(Vector3::repeat(across) - along * across));
        Inertia::at_centre(mass, about_centre)
            .transformed(&Isometry3::from(Translation3::from(along * length / 2.0)))
    };
    let gripper = Inertia::at_centre(
        m4,
        Matrix3::from_diagonal(&Vector3::new(
            by * by + bz * bz,
            bx * bx + bz * bz,
            bx * bx + by * by,
        )) * (m4 / 12.0),
    )
    .transformed(&Isometry3::from(Translation3::new(bx / 2.0, 0.0, 0.0)));
    let (pitch, up, along) = (-Vector3::y_axis(), Vector3::z(), Vector3::x());
    let joint =
        |k: usize, origin: Vector3<f64>, axis: Unit<Vector3<f64>>, body: Inertia| ChainJoint {
            name: format!("q{k}"),
            kind: JointKind::Continuous,
            origin: Isometry3::from(Translation3::from(origin)),
            axis,
            limits: None,
            effort: None,
            link: ["link1", "link2", "link3", "wrist", "gripper"][k - 1].into(),
            body,
        };
    let mount = Vector3::from(p.mount);
    Chain {
        file: "(the 5R arm)".into(),
        base_link: "mount".into(),
        tip_link: "tool".into(),
        mount: Isometry3::from(Translation3::from(mount)),
        platform_body: Inertia::ZERO,
        // The 5R is drawn as its stick figure, not from visuals.
        visuals: Vec::new(),
        // Joint 2 sits l1 up from joint 1, each next one a link's length along the last.
        joints: vec![
            joint(1, mount, Vector3::z_axis(), rod(m1, l1, up)),
            joint(2, up * l1, pitch, rod(m2, l2, along)),
            joint(3, along * l2, pitch, rod(m3, l3, along)),
            joint(4, along * l3, pitch, Inertia::ZERO),
            joint(5, Vector3::zeros(), Vector3::x_axis(), gripper),
        ],
        tip: Isometry3::from(Translation3::new(bx, 0.0, 0.0)),
        total_mass: p.total_mass(),
    }
}

/// The 5R carrying a payload: its dynamics those of [`five_r_chain`] with the payload, drawn
/// and pointed (link frames, tool point) as the 5R.
#[derive(Clone, Debug)]
pub struct LoadedFiveR {
    drawing: Arm5R,
    model: UrdfArm<5, 8>,
}

impl LoadedFiveR {
    /// The 5R `arm` with `payload` at its gripper.
    pub fn new(arm: Arm5R, payload: &Payload) -> Self {
        let chain = five_r_chain(arm.params()).with_payload(payload);
        let model = UrdfArm::new(chain).expect("the 5R's chain has 5 joints");
        Self {
            drawing: arm,
            model,
        }
    }
}

impl Arm<5, 8> for LoadedFiveR {
    fn dynamics(
        &self,
        gravity: f64,
        heading: Heading,
        q: &SVector<f64, 8>,
        dq: &SVector<f64, 8>,
    ) -> ArmTerms<8> {
        self.model.dynamics(gravity, heading, q, dq)
    }

    fn potential_energy(&self, gravity: f64, q: &SVector<f64, 8>) -> f64 {
        self.model.potential_energy(gravity, q)
    }

    fn mass(&self) -> f64 {
        self.model.mass()
    }

    fn link_frames(&self, joints: &SVector<f64, 5>) -> Vec<Isometry3<f64>> {
        self.drawing.link_frames(joints)
    }

    fn tool_point(&self, joints: &SVector<f64, 5>) -> Vector3<f64> {
        self.drawing.tool_point(joints)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn state() -> impl Strategy<Value = (SVector<f64, 8>, SVector<f64, 8>)> {
        (
            proptest::collection::vec(-3.0f64..3.0, 8),
            proptest::collection::vec(-2.0f64..2.0, 8),
        )
            .prop_map(|(q, dq)| (SVector::from_vec(q), SVector::from_vec(dq)))
    }

    fn odd_arm() -> ArmParams {
        ArmParams {
            mount: [0.1, -0.2, 0.3],
            link_lengths: [0.9, 1.1, 0.6, 0.5],
            link_masses: [3.0, 2.5, 1.2, 0.8],
            gripper_box: [0.4, 0.25, 0.2],
        }
    }

    proptest! {
        /// Two independent routes: SymPy's generated terms and the chain's spatial algebra.
        #[test]
        fn the_5r_chain_has_the_generated_dynamics((q, dq) in state()) {
            let p = odd_arm();
            let generated = Arm5R::new(p.clone()).unwrap();
            let chain = UrdfArm::<5, 8>::new(five_r_chain(&p)).unwrap();
            let heading = Heading::new(q[2]);
            let (a, b) = (generated.dynamics(9.81, heading, &q, &dq), chain.dynamics(9.81, heading, &q, &dq));
            prop_assert!((a.m - b.m).amax() < 1e-11, "M: {}", (a.m - b.m).amax());
            prop_assert!((a.c - b.c).amax() < 1e-11, "C: {}", (a.c - b.c).amax());
            prop_assert!((a.d - b.d).amax() < 1e-10, "D: {}", (a.d - b.d).amax());
            let joints = q.fixed_rows::<5>(3).into_owned();
            let tips = (generated.tool_point(&joints), chain.tool_point(&joints));
            prop_assert!((tips.0 - tips.1).amax() < 1e-14);
        }

        /// The payload adds `m Jᵀ J` to M and `m g ∂z/∂q` to D, J the Jacobian of its world
        /// position (by central differences of the 5R's own link frames).
        #[test]
        fn a_payload_adds_its_point_mass_terms((q, dq) in state()) {
            let p = odd_arm();
            let payload = Payload { mass: 2.0, com: [0.3, 0.05, -0.1] };
            let arm = Arm5R::new(p.clone()).unwrap();
            let loaded = LoadedFiveR::new(arm.clone(), &payload);
            let heading = Heading::new(q[2]);
            let (a, b) = (arm.dynamics(9.81, heading, &q, &dq), loaded.dynamics(9.81, heading, &q, &dq));
            let world = |q: &SVector<f64, 8>| {
                let joints = q.fixed_rows::<5>(3).into_owned();
                let gripper = arm.link_frames(&joints)[4];
                let com = Vector3::from(payload.com) + Vector3::new(p.gripper_box[0], 0.0, 0.0);
                let point = gripper * nalgebra::Point3::from(com);
                let (s, c) = q[2].sin_cos();
                Vector3::new(q[0] + c * point.x - s * point.y, q[1] + s * point.x + c * point.y, point.z)
            };
            let h = 1e-6;
            let jacobian = nalgebra::SMatrix::<f64, 3, 8>::from_fn(|r, k| {
                let mut e = SVector::<f64, 8>::zeros();
                e[k] = h;
                (world(&(q + e))[r] - world(&(q - e))[r]) / (2.0 * h)
            });
            let added = jacobian.transpose() * jacobian * payload.mass;
            prop_assert!((b.m - a.m - added).amax() < 1e-7, "M: {}", (b.m - a.m - added).amax());
            let gravity = jacobian.row(2).transpose() * payload.mass * 9.81;
            prop_assert!((b.d - a.d - gravity).amax() < 1e-6, "D: {}", (b.d - a.d - gravity).amax());
            prop_assert_eq!(loaded.mass(), arm.mass() + 2.0);
        }
    }
}
