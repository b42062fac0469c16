//! The link frames and the tool point against the independent chain of `common`, and through
//! finite differences against the generated mass matrix, which the other tests tie to
//! Pinocchio and Newton-Euler.

mod common;

use arm5r_model::{ArmParams, Matrix8, link_frames, mass_matrix, tool_point};
use common::{N, arm_params, chain, coordinates, jacobian, relative_error, vector};
use nalgebra::{Isometry3, Matrix3, Point3, SMatrix, Vector3};
use proptest::prelude::*;

fn joints_of(q: &[f64; N]) -> [f64; 5] {
    std::array::from_fn(|i| q[3 + i])
}

/// The bodies' frames in the world: the base pose (x, y, θ) composed with the link frames.
fn world_frames(p: &ArmParams, q: &[f64; N]) -> [Isometry3<f64>; 5] {
    let base = Isometry3::new(Vector3::new(q[0], q[1], 0.0), Vector3::z() * q[2]);
    link_frames(p, &joints_of(q)).map(|f| base * f)
}

/// M = Σ m Jvᵀ Jv + Jωᵀ R I Rᵀ Jω with the Jacobians taken by central differences of the
/// frames; the masses, centres and inertias are the chain's.
fn mass_matrix_of_frames(p: &ArmParams, q: &[f64; N]) -> Matrix8 {
    const H: f64 = 1e-6;
    let shifted = |k: usize, by: f64| {
        let mut q = *q;
        q[k] += by;
        world_frames(p, &q)
    };
    let (frames, plus, minus): (_, Vec<_>, Vec<_>) = (
        world_frames(p, q),
        (0..N).map(|k| shifted(k, H)).collect(),
        (0..N).map(|k| shifted(k, -H)).collect(),
    );
    let mut m = Matrix8::zeros();
    // Links 3.. of the chain are the ones q1..q5 turn, in order: frame index coord − 3.
    for link in chain::chain(p).into_iter().filter(|l| l.coord >= 3) {
        let Some(body) = link.body else { continue };
        let f = link.coord - 3;
        let com = Point3::from(body.com);
        let r = frames[f].rotation.to_rotation_matrix().into_inner();
        let mut jv = SMatrix::<f64, 3, N>::zeros();
        let mut jw = SMatrix::<f64, 3, N>::zeros();
        for k in 0..N {
            jv.set_column(k, &((plus[k][f] * com - minus[k][f] * com) / (2.0 * H)));
            let r_dot = (plus[k][f].rotation.to_rotation_matrix().into_inner()
                - minus[k][f].rotation.to_rotation_matrix().into_inner())
                / (2.0 * H);
            let w = r_dot * r.transpose(); // [ω]×
            jw.set_column(k, &Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]));
        }
        let inertia = r * Matrix3::from_diagonal(&Vector3::from(body.diagonal)) * r.transpose();
        m += body.mass * jv.transpose() * jv + jw.transpose() * inertia * jw;
    }
    m
}

proptest! {
    #[test]
    fn frames_match_the_independent_chain(p in arm_params(), q in coordinates()) {
        // With the base at the origin, the chain's world frames are platform frames.
        let mut q = q;
        q[..3].fill(0.0);
        let frames = link_frames(&p, &joints_of(&q));
        for (k, (f, (o, r))) in frames.iter().zip(jacobian::link_frames(&p, &q)).enumerate() {
            let r_chain = Matrix3::from_fn(|i, j| r[i][j]);
            let r_err = (f.rotation.to_rotation_matrix().into_inner() - r_chain).amax();
            let o_err = (f.translation.vector - Vector3::from(o)).amax();
            prop_assert!(r_err < 1e-14 && o_err < 1e-14, "frame {k}: |ΔR| {r_err:e}, |Δo| {o_err:e}");
            if k == 4 {
                let tip = Vector3::from(o) + r_chain * Vector3::new(p.gripper_box[0], 0.0, 0.0);
                let err = (tool_point(&p, &joints_of(&q)) - tip).amax();
                prop_assert!(err < 1e-14, "tool point off by {err:e}");
            }
        }
    }

    #[test]
    fn jacobians_of_the_frames_give_the_mass_matrix(p in arm_params(), q in coordinates()) {
        let expected = mass_matrix(&p, &vector(&q));
        let err = relative_error(&mass_matrix_of_frames(&p, &q), &expected);
        prop_assert!(err < 1e-7, "relative error {err:e}");
    }
}
