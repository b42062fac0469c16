//! Recursive Newton-Euler inverse dynamics of the arm in the world frame: an independent
//! route to M q̈ + C q̇ + D that never forms M or differentiates anything.

use super::N;
use super::chain::{
    Kind, V3, add, chain, cross, dot, identity, mat_mul, mat_vec, rotation, scale, sub,
};
use arm5r_model::ArmParams;

/// Generalized forces τ = M(q) q̈ + C(q, q̇) q̇ + D(q) of the arm alone (no platform inertia).
pub fn inverse_dynamics(
    p: &ArmParams,
    gravity: f64,
    q: &[f64; N],
    dq: &[f64; N],
    ddq: &[f64; N],
) -> [f64; N] {
    let links = chain(p);
    // Forward pass: frame origin o, its acceleration a, angular velocity w and acceleration
    // alpha. The base accelerates upwards at g, which is gravity acting on every body.
    let (mut r, mut o) = (identity::<f64>(), [0.0; 3]);
    let (mut a, mut w, mut alpha) = ([0.0, 0.0, gravity], [0.0; 3], [0.0; 3]);
    let mut frames = Vec::new();
    for link in &links {
        let offset = mat_vec(&r, link.offset);
        o = add(o, offset);
        a = add(a, add(cross(alpha, offset), cross(w, cross(w, offset))));
        let z = mat_vec(&r, link.axis);
        let (qi, dqi, ddqi) = (q[link.coord], dq[link.coord], ddq[link.coord]);
        match link.kind {
            Kind::Revolute => {
                alpha = add(alpha, add(scale(ddqi, z), cross(w, scale(dqi, z))));
                w = add(w, scale(dqi, z));
                r = mat_mul(&r, &rotation(link.axis, qi));
            }
            Kind::Prismatic => {
                let d = scale(qi, z);
                o = add(o, d);
                let coriolis = scale(2.0, cross(w, scale(dqi, z)));
                a = add(
                    a,
                    add(add(cross(alpha, d), cross(w, cross(w, d))), coriolis),
                );
                a = add(a, scale(ddqi, z));
            }
        }
        // Force and moment (about the frame origin) that the body needs.
        let (mut f, mut n) = ([0.0; 3], [0.0; 3]);
        if let Some(body) = link.body {
            let rc = mat_vec(&r, body.com);
            let a_com = add(a, add(cross(alpha, rc), cross(w, cross(w, rc))));
            let inertia_times = |v: V3<f64>| {
                let local =
                    [0, 1, 2].map(|i| body.diagonal[i] * dot([r[0][i], r[1][i], r[2][i]], v));
                mat_vec(&r, local)
            };
            f = scale(body.mass, a_com);
            n = add(
                add(inertia_times(alpha), cross(w, inertia_times(w))),
                cross(rc, f),
            );
        }
        frames.push((z, o, f, n));
    }
    // Backward pass: what each joint transmits to everything beyond it.
    let mut tau = [0.0; N];
    let (mut force, mut moment, mut child_origin) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for (link, &(z, o, f, n)) in links.iter().zip(&frames).rev() {
        moment = add(add(moment, cross(sub(child_origin, o), force)), n);
        force = add(force, f);
        child_origin = o;
        tau[link.coord] = match link.kind {
            Kind::Revolute => dot(z, moment),
            Kind::Prismatic => dot(z, force),
        };
    }
    tau
}
