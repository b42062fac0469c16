//! Rigid-body inertia and the few spatial (6-D) operations the model needs.
//!
//! Spatial vectors are `(angular, linear)`: a motion `(ω, v_O)` with `v_O` the velocity of the
//! body point at the frame's origin, a force `(n_O, f)` with the moment about that origin.

use nalgebra::{Isometry3, Matrix3, SMatrix, SVector, Vector3};

/// A spatial vector, `(angular, linear)`.
pub(crate) type Vector6 = SVector<f64, 6>;
/// A spatial matrix.
pub(crate) type Matrix6 = SMatrix<f64, 6, 6>;

/// The mass properties of a rigid body about a frame's origin, in that frame: mass `m`, first
/// moment `h = m c` (c the centre of mass) and the rotational inertia `i` about the origin.
/// Kept as the first moment rather than the centre of mass so that massless bodies (and sums of
/// them) need no division.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass \[kg\].
    pub mass: f64,
    /// First moment of mass `m c` about the origin \[kg m\].
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the origin \[kg m²\].
    pub rotational: Matrix3<f64>,
}

impl Inertia {
    /// No mass.
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        first_moment: Vector3::new(0.0, 0.0, 0.0),
        rotational: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// A body of mass `mass` with inertia `about_com` about its centre of mass, the centre of
    /// mass at the origin.
    pub fn at_centre(mass: f64, about_com: Matrix3<f64>) -> Self {
        Inertia {
            mass,
            first_moment: Vector3::zeros(),
            rotational: about_com,
        }
    }

    /// The centre of mass, if the body has mass.
    pub fn centre_of_mass(&self) -> Option<Vector3<f64>> {
        (self.mass > 0.0).then(|| self.first_moment / self.mass)
    }

    /// The same body in the frame in which `pose` is this body's frame: rotated by the
    /// rotation, then the reference point moved by the translation (parallel axes:
    /// `I_A = I_B − ĥ d̂ − d̂ ĥ − m d̂ d̂` for `B = A + d`).
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix();
        let r = r.matrix();
        let h = r * self.first_moment;
        let i = r * self.rotational * r.transpose();
        let d = pose.translation.vector;
        let (hx, dx) = (h.cross_matrix(), d.cross_matrix());
        Inertia {
            mass: self.mass,
            first_moment: h + self.mass * d,
            rotational: i - hx * dx - dx * hx - self.mass * dx * dx,
        }
    }

    /// The 6×6 spatial inertia `[[I, ĥ], [ĥᵀ, m 1]]` that maps a motion to a momentum.
    pub(crate) fn matrix(&self) -> Matrix6 {
        let hx = self.first_moment.cross_matrix();
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotational);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&Matrix3::from_diagonal_element(self.mass));
        out
    }
}

impl std::ops::Add for Inertia {
    type Output = Inertia;

    fn add(self, other: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + other.mass,
            first_moment: self.first_moment + other.first_moment,
            rotational: self.rotational + other.rotational,
        }
    }
}

impl std::ops::AddAssign for Inertia {
    fn add_assign(&mut self, other: Inertia) {
        *self = *self + other;
    }
}

/// The motion cross product `v ×` as a matrix: `(v ×) s` is the rate of a motion vector `s`
/// carried by a body moving with `v`.
pub(crate) fn cross_motion(v: &Vector6) -> Matrix6 {
    let w = Vector3::new(v[0], v[1], v[2]).cross_matrix();
    let l = Vector3::new(v[3], v[4], v[5]).cross_matrix();
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&l);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    out
}

/// The Christoffel-consistent body Coriolis matrix of a body with spatial inertia `i` (6×6)
/// moving with `v`, after Echeandia & Wensing (2021):
/// `B = ½ ((v ×*) I − I (v ×) + (I v) ×̄*)`, where `(f ×̄*) s = s ×* f`. Its properties, used by
/// the model: `B v = v ×* (I v)` (the bias force) and `B + Bᵀ = İ = (v ×*) I − I (v ×)`, since
/// `(f ×̄*)` is skew-symmetric.
pub(crate) fn body_coriolis(i: &Matrix6, v: &Vector6) -> Matrix6 {
    // By 3×3 blocks, with I = [[Ī, ĥ], [ĥᵀ, m 1]], (v ×) = [[ω̂, 0], [v̂, ω̂]] and
    // (v ×*) = [[ω̂, v̂], [0, ω̂]]: half the work of the 6×6 products.
    let block = |r: usize, c: usize| i.fixed_view::<3, 3>(r, c).into_owned();
    let (ib, h) = (block(0, 0), block(0, 3));
    let m = i[(3, 3)];
    let w = Vector3::new(v[0], v[1], v[2]).cross_matrix();
    let l = Vector3::new(v[3], v[4], v[5]).cross_matrix();
    let f = i * v;
    let n = Vector3::new(f[0], f[1], f[2]).cross_matrix();
    let fl = Vector3::new(f[3], f[4], f[5]).cross_matrix();
    let (wh, hw) = (w * h, h * w);
    // s ×* f = (ω × n + v × f_l, ω × f_l) = (−n̂ ω − f̂ v, −f̂ ω) for s = (ω, v): the (I v) ×̄* term.
    let top_left = w * ib - ib * w + l * h.transpose() - h * l - n;
    let top_right = wh - hw + m * l - fl;
    let bottom_left = w * h.transpose() - h.transpose() * w - m * l - fl;
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(0.5 * top_left));
    out.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(0.5 * top_right));
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(0.5 * bottom_left));
    // m ω̂ − m ω̂ = 0: the bottom-right block vanishes.
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn body() -> Inertia {
        let about_com = Matrix3::new(0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.25);
        Inertia::at_centre(2.0, about_com).transformed(&Isometry3::from_parts(
            Translation3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5),
        ))
    }

    #[test]
    fn parallel_axes_move_the_centre_of_mass_and_add_m_d_squared() {
        let b = Inertia::at_centre(2.0, Matrix3::identity());
        let d = Vector3::new(0.0, 0.0, 0.5);
        let moved = b.transformed(&Isometry3::translation(d.x, d.y, d.z));
        assert_eq!(moved.centre_of_mass(), Some(d));
        // About x and y the lever arm 0.5 adds m d² = 0.5; about z nothing.
        let expected = Matrix3::from_diagonal(&Vector3::new(1.5, 1.5, 1.0));
        assert!((moved.rotational - expected).amax() < 1e-15);
    }

    #[test]
    fn transforming_twice_is_transforming_by_the_product() {
        let a = Isometry3::from_parts(
            Translation3::new(0.4, 0.1, -0.3),
            UnitQuaternion::from_euler_angles(-0.7, 0.2, 1.1),
        );
        let b = Isometry3::from_parts(
            Translation3::new(-0.2, 0.5, 0.1),
            UnitQuaternion::from_euler_angles(0.1, 0.9, -0.4),
        );
        let twice = body().transformed(&b).transformed(&a);
        let once = body().transformed(&(a * b));
        assert!((twice.rotational - once.rotational).amax() < 1e-14);
        assert!((twice.first_moment - once.first_moment).amax() < 1e-15);
    }

    #[test]
    fn kinetic_energy_of_a_point_mass_is_half_m_v_squared() {
        // A point mass 3 kg at (1, 0, 0) turning about z at 2 rad/s: speed 2 m/s.
        let p = Inertia::at_centre(3.0, Matrix3::zeros())
            .transformed(&Isometry3::translation(1.0, 0.0, 0.0));
        let v = Vector6::new(0.0, 0.0, 2.0, 0.0, 0.0, 0.0);
        let energy = 0.5 * v.dot(&(p.matrix() * v));
        assert!((energy - 6.0).abs() < 1e-15);
    }

    #[test]
    fn body_coriolis_gives_the_bias_force_and_the_inertia_rate() {
        let i = body().matrix();
        let v = Vector6::new(0.3, -1.2, 0.7, 0.5, 0.1, -0.4);
        let b = body_coriolis(&i, &v);
        let vx = cross_motion(&v);
        let bias = -vx.transpose() * (i * v);
        assert!((b * v - bias).amax() < 1e-14);
        let rate = -vx.transpose() * i - i * vx;
        assert!((b + b.transpose() - rate).amax() < 1e-14);
    }
}
