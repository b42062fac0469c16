//! The arm of docs/model.md, The arm as plain data, and small 3-vector helpers generic over the scalar.
//!
//! Written from the specification, independently of `derive/derive.py`: the base is a chain of
//! two prismatic joints (x, y) and a revolute joint (θ), and every rotation is built from its
//! axis with Rodrigues' formula rather than from elementary rotation matrices. Coordinates are
//! the arm's eight, `(x, y, θ, q1..q5)`.

use super::dual::Scalar;
use arm5r_model::ArmParams;

pub type V3<S> = [S; 3];
pub type M3<S> = [[S; 3]; 3];

#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Prismatic,
    Revolute,
}

/// Mass, centre of mass and principal inertia about it, all in the link's own frame.
#[derive(Clone, Copy, Debug)]
pub struct Inertia {
    pub mass: f64,
    pub com: [f64; 3],
    pub diagonal: [f64; 3],
}

/// One joint: a fixed translation in the parent frame, then a motion along/about `axis`
/// (in the link frame) by coordinate `coord`; optionally a body rigidly attached after it.
#[derive(Clone, Copy, Debug)]
pub struct Link {
    pub offset: [f64; 3],
    pub kind: Kind,
    pub axis: [f64; 3],
    pub coord: usize,
    pub body: Option<Inertia>,
}

pub fn chain(p: &ArmParams) -> Vec<Link> {
    use Kind::{Prismatic, Revolute};
    let [l1, l2, l3, _] = p.link_lengths;
    let [m1, m2, m3, m4] = p.link_masses;
    let [bx, by, bz] = p.gripper_box;
    let (ex, ey, ez, minus_ey) = (
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0],
    );
    let zero = [0.0; 3];
    let body = |mass, com, diagonal| {
        Some(Inertia {
            mass,
            com,
            diagonal,
        })
    };
    let rod = |m: f64, l: f64| m * l * l / 12.0;
    let box_ = |a: f64, b: f64| m4 / 12.0 * (a * a + b * b);
    let link = |offset, kind, axis, coord, body| Link {
        offset,
        kind,
        axis,
        coord,
        body,
    };
    vec![
        link(zero, Prismatic, ex, 0, None),
        link(zero, Prismatic, ey, 1, None),
        link(zero, Revolute, ez, 2, None),
        link(
            p.mount,
            Revolute,
            ez,
            3,
            body(m1, [0.0, 0.0, l1 / 2.0], [rod(m1, l1), rod(m1, l1), 0.0]),
        ),
        link(
            [0.0, 0.0, l1],
            Revolute,
            minus_ey,
            4,
            body(m2, [l2 / 2.0, 0.0, 0.0], [0.0, rod(m2, l2), rod(m2, l2)]),
        ),
        link(
            [l2, 0.0, 0.0],
            Revolute,
            minus_ey,
            5,
            body(m3, [l3 / 2.0, 0.0, 0.0], [0.0, rod(m3, l3), rod(m3, l3)]),
        ),
        // The wrist pitch carries no mass; the roll joint sits at the same point.
        link([l3, 0.0, 0.0], Revolute, minus_ey, 6, None),
        link(
            zero,
            Revolute,
            ex,
            7,
            body(
                m4,
                [bx / 2.0, 0.0, 0.0],
                [box_(by, bz), box_(bx, bz), box_(bx, by)],
            ),
        ),
    ]
}

pub fn constant<S: Scalar>(v: [f64; 3]) -> V3<S> {
    v.map(S::from_f64)
}

pub fn add<S: Scalar>(a: V3<S>, b: V3<S>) -> V3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub<S: Scalar>(a: V3<S>, b: V3<S>) -> V3<S> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale<S: Scalar>(s: S, a: V3<S>) -> V3<S> {
    [s * a[0], s * a[1], s * a[2]]
}

pub fn dot<S: Scalar>(a: V3<S>, b: V3<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross<S: Scalar>(a: V3<S>, b: V3<S>) -> V3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn mat_vec<S: Scalar>(m: &M3<S>, v: V3<S>) -> V3<S> {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

pub fn transpose_vec<S: Scalar>(m: &M3<S>, v: V3<S>) -> V3<S> {
    std::array::from_fn(|j| m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2])
}

pub fn mat_mul<S: Scalar>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

pub fn identity<S: Scalar>() -> M3<S> {
    std::array::from_fn(|i| std::array::from_fn(|j| S::from_f64(if i == j { 1.0 } else { 0.0 })))
}

/// Rotation by `angle` about the unit vector `axis` (Rodrigues: I + sin K + (1 - cos) K²).
pub fn rotation<S: Scalar>(axis: [f64; 3], angle: S) -> M3<S> {
    let k = [
        [0.0, -axis[2], axis[1]],
        [axis[2], 0.0, -axis[0]],
        [-axis[1], axis[0], 0.0],
    ];
    let (s, c) = (angle.sin(), angle.cos());
    let one_minus_c = S::from_f64(1.0) - c;
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let k2: f64 = (0..3).map(|n| k[i][n] * k[n][j]).sum();
            S::from_f64(if i == j { 1.0 } else { 0.0 })
                + s * S::from_f64(k[i][j])
                + one_minus_c * S::from_f64(k2)
        })
    })
}
