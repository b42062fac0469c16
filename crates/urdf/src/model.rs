//! The numeric model of a chain on the moving planar base: mass matrix (composite rigid
//! bodies), Christoffel-consistent Coriolis matrix and gravity, all in one pass over the chain.
//!
//! The base is three more joints in front of the arm's: prismatic along the world's x and y,
//! revolute about the world's z (the platform's pose `(x, y, θ)`). Every quantity is expressed
//! in a frame parallel to the world's whose origin is the platform's position: M, C and D do not
//! depend on x and y, and a frame that follows the platform keeps the lever arms short (no
//! round-off growing with the distance travelled).

use std::path::Path;

use mobman_dynamics::{Arm, ArmTerms};
use nalgebra::{Isometry3, SMatrix, SVector, Translation3, UnitQuaternion, Vector3};
use rex_model::Heading;

use crate::spatial::{Matrix6, Vector6, body_coriolis, cross_motion};
use crate::{Chain, ChainSpec, Error, Inertia, JointKind};

/// A serial arm of `N` movable joints read from a URDF, on the moving base (`W = N + 3` body
/// coordinates `(x, y, θ, q1..qN)`). Immutable after construction; [`Arm::dynamics`] works on
/// the stack, without allocation.
#[derive(Clone, Debug)]
pub struct UrdfArm<const N: usize, const W: usize> {
    chain: Chain,
    origins: [Isometry3<f64>; N],
    axes: [Vector3<f64>; N],
    prismatic: [bool; N],
    bodies: [Inertia; N],
}

/// The world-frame (platform-centred) state of the chain at one configuration.
struct Placed<const W: usize> {
    /// Motion subspaces `S_j`, base joints first.
    s: [Vector6; W],
    /// Spatial inertias of the bodies moved by joint j (the base's x and y joints move nothing:
    /// zero).
    inertia: [Matrix6; W],
}

impl<const N: usize, const W: usize> UrdfArm<N, W> {
    /// The arm of `chain`, which must have exactly `N` movable joints.
    pub fn new(chain: Chain) -> Result<Self, Error> {
        const { assert!(W == N + 3, "W must be N + 3") };
        if chain.len() != N {
            return Err(Error::JointCount {
                file: chain.file.clone(),
                chain: format!("\"{}\" → \"{}\"", chain.base_link, chain.tip_link),
                found: chain.len(),
                allowed: format!("{N} (the size asked for)"),
            });
        }
        let j = &chain.joints;
        // A joint that moves no mass is a zero row of M: M_c* would be singular at every q.
        if let Some(k) = (0..N).find(|&k| j[k..].iter().all(|b| b.body.mass == 0.0)) {
            return Err(Error::invalid(
                &chain.file,
                format!("joint \"{}\"", j[k].name),
                format!(
                    "the links it moves, \"{}\" to tip_link \"{}\", have no mass, so the mass matrix is singular; give one of them an <inertial> with a mass > 0",
                    j[k].link, chain.tip_link
                ),
            ));
        }
        Ok(Self {
            origins: std::array::from_fn(|k| j[k].origin),
            axes: std::array::from_fn(|k| j[k].axis.into_inner()),
            prismatic: std::array::from_fn(|k| j[k].kind == JointKind::Prismatic),
            bodies: std::array::from_fn(|k| j[k].body),
            chain,
        })
    }

    /// Reads the URDF file `path` and builds the arm of the chain `spec` names.
    pub fn load(path: &Path, spec: &ChainSpec) -> Result<Self, Error> {
        Self::new(Chain::load(path, spec)?)
    }

    /// The chain: joint names, kinds, limits.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The frames of the N moving bodies in the frame of `base` (the platform frame's pose).
    fn body_frames(&self, base: &Isometry3<f64>, joints: &SVector<f64, N>) -> [Isometry3<f64>; N] {
        let mut frames = [Isometry3::identity(); N];
        let mut previous = *base;
        for k in 0..N {
            frames[k] = previous * self.origins[k] * self.motion(k, joints[k]);
            previous = frames[k];
        }
        frames
    }

    fn motion(&self, k: usize, q: f64) -> Isometry3<f64> {
        let axis = self.axes[k];
        if self.prismatic[k] {
            Isometry3::from_parts(Translation3::from(axis * q), UnitQuaternion::identity())
        } else {
            // The axis is a unit vector: from_scaled_axis turns by |axis q| = |q| about it.
            Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_scaled_axis(axis * q),
            )
        }
    }

    /// Motion subspaces and body inertias in the platform-centred world frame.
    fn place(&self, heading: Heading, joints: &SVector<f64, N>) -> Placed<W> {
        let platform = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading.theta),
        );
        let mut s = [Vector6::zeros(); W];
        let mut inertia = [Matrix6::zeros(); W];
        s[0][3] = 1.0;
        s[1][4] = 1.0;
        // θ turns about the world's z axis through the platform's position, the frame's origin.
        s[2][2] = 1.0;
        inertia[2] = self.chain.platform_body.transformed(&platform).matrix();
        let mut previous = platform;
        for k in 0..N {
            let joint = previous * self.origins[k];
            let axis = joint.rotation * self.axes[k];
            let column = &mut s[k + 3];
            if self.prismatic[k] {
                column.fixed_rows_mut::<3>(3).copy_from(&axis);
            } else {
                // A revolute joint moves the body point at the origin with p × a.
                column.fixed_rows_mut::<3>(0).copy_from(&axis);
                column
                    .fixed_rows_mut::<3>(3)
                    .copy_from(&joint.translation.vector.cross(&axis));
            }
            previous = joint * self.motion(k, joints[k]);
            inertia[k + 3] = self.bodies[k].transformed(&previous).matrix();
        }
        Placed { s, inertia }
    }
}

impl<const N: usize, const W: usize> Arm<N, W> for UrdfArm<N, W> {
    fn dynamics(
        &self,
        gravity: f64,
        heading: Heading,
        q: &SVector<f64, W>,
        dq: &SVector<f64, W>,
    ) -> ArmTerms<W> {
        let joints: SVector<f64, N> = q.fixed_rows::<N>(3).into_owned();
        let Placed { s, inertia } = self.place(heading, &joints);
        // Forward: body velocities v_j = v_(j-1) + S_j q̇_j and the rates Ṡ_j = v_(j-1) × S_j
        // of the moving axes.
        let mut s_dot = [Vector6::zeros(); W];
        let mut v = Vector6::zeros();
        // Backward: composite inertias Ic_j = Σ_(l ≥ j) I_l and composite body Coriolis
        // matrices Bc_j = Σ_(l ≥ j) B(I_l, v_l) (Echeandia & Wensing 2021).
        let mut b = [Matrix6::zeros(); W];
        for j in 0..W {
            s_dot[j] = cross_motion(&v) * s[j];
            v += s[j] * dq[j];
            if inertia[j] != Matrix6::zeros() {
                b[j] = body_coriolis(&inertia[j], &v);
            }
        }
        let mut composite = inertia;
        for j in (0..W - 1).rev() {
            let (ic, bc) = (composite[j + 1], b[j + 1]);
            composite[j] += ic;
            b[j] += bc;
        }
        let mut m = SMatrix::<f64, W, W>::zeros();
        let mut c = SMatrix::<f64, W, W>::zeros();
        let mut d = SVector::<f64, W>::zeros();
        let up = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, gravity);
        for i in 0..W {
            // Row i with j ≤ i uses body i's composites; with j > i those of body j.
            let f = composite[i] * s[i];
            let row_ic = composite[i].tr_mul(&s[i]);
            let row_bc = b[i].tr_mul(&s[i]);
            for j in 0..=i {
                m[(i, j)] = f.dot(&s[j]);
                m[(j, i)] = m[(i, j)];
                c[(i, j)] = row_ic.dot(&s_dot[j]) + row_bc.dot(&s[j]);
            }
            // D_i = S_iᵀ Ic_i a_g, a_g = g e_z upwards (what holds the subtree against gravity);
            // Ic_i is symmetric, so (Ic_i S_i)·a_g is the same number.
            d[i] = f.dot(&up);
            let column = composite[i] * s_dot[i] + b[i] * s[i];
            for k in 0..i {
                c[(k, i)] = s[k].dot(&column);
            }
        }
        ArmTerms { m, c, d }
    }

    fn potential_energy(&self, gravity: f64, q: &SVector<f64, W>) -> f64 {
        let joints: SVector<f64, N> = q.fixed_rows::<N>(3).into_owned();
        let base = Isometry3::rotation(Vector3::z() * q[2]);
        let frames = self.body_frames(&base, &joints);
        let height = self.chain.platform_body.transformed(&base).first_moment.z
            + frames
                .iter()
                .zip(&self.bodies)
                .map(|(f, b)| b.transformed(f).first_moment.z)
                .sum::<f64>();
        gravity * height
    }

    fn mass(&self) -> f64 {
        self.chain.total_mass
    }

    /// The mount (base_link's frame), the N moving bodies' frames and tip_link's frame, in the
    /// platform frame: N + 2 frames.
    fn link_frames(&self, joints: &SVector<f64, N>) -> Vec<Isometry3<f64>> {
        let frames = self.body_frames(&Isometry3::identity(), joints);
        let tip = frames.last().copied().unwrap_or(self.chain.mount) * self.chain.tip;
        std::iter::once(self.chain.mount)
            .chain(frames)
            .chain([tip])
            .collect()
    }

    /// The origin of tip_link's frame in the platform frame.
    fn tool_point(&self, joints: &SVector<f64, N>) -> Vector3<f64> {
        let frames = self.body_frames(&Isometry3::identity(), joints);
        let last = frames.last().copied().unwrap_or(self.chain.mount);
        (last * self.chain.tip).translation.vector
    }
}
