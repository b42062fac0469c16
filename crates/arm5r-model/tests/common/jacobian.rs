//! M and V from forward kinematics and geometric Jacobians, generic over the scalar so that
//! dual numbers give their exact derivatives.

use super::N;
use super::chain::{
    Inertia, Kind, M3, V3, add, chain, constant, cross, dot, mat_mul, mat_vec, rotation, sub,
    transpose_vec,
};
use super::dual::Scalar;
use arm5r_model::ArmParams;

/// A joint placed in the world: its kind, world axis, a point on that axis, its coordinate.
struct PlacedJoint<S> {
    kind: Kind,
    axis: V3<S>,
    point: V3<S>,
    coord: usize,
}

/// A body placed in the world, with the number of joints (from the base) that move it.
struct PlacedBody<S> {
    inertia: Inertia,
    com: V3<S>,
    rotation: M3<S>,
    moved_by: usize,
}

/// The chain placed in the world: its joints, its bodies and the frame (origin, rotation) of
/// every link after its joint's motion.
type Placed<S> = (Vec<PlacedJoint<S>>, Vec<PlacedBody<S>>, Vec<(V3<S>, M3<S>)>);

fn place<S: Scalar>(p: &ArmParams, q: &[S; N]) -> Placed<S> {
    let mut r = super::chain::identity::<S>();
    let mut o = constant::<S>([0.0; 3]);
    let (mut joints, mut bodies, mut frames) = (Vec::new(), Vec::new(), Vec::new());
    for link in chain(p) {
        o = add(o, mat_vec(&r, constant(link.offset)));
        let axis = mat_vec(&r, constant(link.axis));
        let angle = q[link.coord];
        joints.push(PlacedJoint {
            kind: link.kind,
            axis,
            point: o,
            coord: link.coord,
        });
        match link.kind {
            Kind::Prismatic => o = add(o, [axis[0] * angle, axis[1] * angle, axis[2] * angle]),
            Kind::Revolute => r = mat_mul(&r, &rotation(link.axis, angle)),
        }
        frames.push((o, r));
        if let Some(inertia) = link.body {
            let com = add(o, mat_vec(&r, constant(inertia.com)));
            bodies.push(PlacedBody {
                inertia,
                com,
                rotation: r,
                moved_by: joints.len(),
            });
        }
    }
    (joints, bodies, frames)
}

/// The frames of the links that q1..q5 turn (the chain's last five), in the world.
pub fn link_frames(p: &ArmParams, q: &[f64; N]) -> Vec<(V3<f64>, M3<f64>)> {
    let (_, _, frames) = place(p, q);
    frames[frames.len() - 5..].to_vec()
}

/// M_arm(q) = Σ m Jvᵀ Jv + Jωᵀ R I Rᵀ Jω with the geometric Jacobians: a revolute joint with
/// axis a through point o moves a point c at a × (c − o) and turns it at a; a prismatic joint
/// moves it at a.
pub fn mass_matrix<S: Scalar>(p: &ArmParams, q: &[S; N]) -> [[S; N]; N] {
    let zero = S::from_f64(0.0);
    let mut m = [[zero; N]; N];
    let (joints, bodies, _) = place(p, q);
    for body in &bodies {
        let mut jv = [[zero; 3]; N];
        let mut jw_body = [[zero; 3]; N];
        for joint in &joints[..body.moved_by] {
            match joint.kind {
                Kind::Prismatic => jv[joint.coord] = joint.axis,
                Kind::Revolute => {
                    jv[joint.coord] = cross(joint.axis, sub(body.com, joint.point));
                    jw_body[joint.coord] = transpose_vec(&body.rotation, joint.axis);
                }
            }
        }
        let mass = S::from_f64(body.inertia.mass);
        let diag = constant::<S>(body.inertia.diagonal);
        for i in 0..N {
            for j in 0..N {
                let rot = [0, 1, 2].map(|n| diag[n] * jw_body[i][n] * jw_body[j][n]);
                m[i][j] = m[i][j] + mass * dot(jv[i], jv[j]) + rot[0] + rot[1] + rot[2];
            }
        }
    }
    m
}

/// V(q) = g Σ m z_com.
pub fn potential_energy<S: Scalar>(p: &ArmParams, gravity: f64, q: &[S; N]) -> S {
    let (_, bodies, _) = place(p, q);
    bodies.iter().fold(S::from_f64(0.0), |v, b| {
        v + S::from_f64(gravity * b.inertia.mass) * b.com[2]
    })
}
