//! A planar 2R arm (a SCARA-like pair of links turning about the platform's vertical) with a
//! point mass at the end of each link.

use mobman_dynamics::{Arm, ArmTerms};
use nalgebra::{Isometry3, SMatrix, SVector, Translation3, UnitQuaternion, Vector2, Vector3};
use rex_model::Heading;

/// Two horizontal links of lengths `l1`, `l2` with point masses `m1`, `m2` at their ends, both
/// joints turning about z, the first at the platform's origin. Gravity does no work on it.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarArm {
    /// Link lengths \[m\].
    pub lengths: [f64; 2],
    /// Point masses at the link ends \[kg\].
    pub masses: [f64; 2],
}

/// Body coordinates `(x, y, θ, q1, q2)`.
type Coords = SVector<f64, 5>;

impl PlanarArm {
    /// The world-frame Jacobians `∂p_k/∂(x, y, θ, q1, q2)` of the two masses and their time
    /// derivatives, at headings `φ1 = θ + q1`, `φ2 = θ + q1 + q2` with rates `dφ1`, `dφ2`.
    fn jacobians(&self, q: &Coords, dq: &Coords) -> [(SMatrix<f64, 2, 5>, SMatrix<f64, 2, 5>); 2] {
        let [l1, l2] = self.lengths;
        let (phi1, phi2) = (q[2] + q[3], q[2] + q[3] + q[4]);
        let (dphi1, dphi2) = (dq[2] + dq[3], dq[2] + dq[3] + dq[4]);
        let normal = |phi: f64| Vector2::new(-phi.sin(), phi.cos());
        let inward = |phi: f64| Vector2::new(-phi.cos(), -phi.sin());
        let (n1, n2) = (normal(phi1) * l1, normal(phi2) * l2);
        let (dn1, dn2) = (inward(phi1) * (l1 * dphi1), inward(phi2) * (l2 * dphi2));
        let mut j1 = SMatrix::<f64, 2, 5>::zeros();
        let mut j2 = SMatrix::<f64, 2, 5>::zeros();
        let (mut dj1, mut dj2) = (SMatrix::<f64, 2, 5>::zeros(), SMatrix::<f64, 2, 5>::zeros());
        for j in [&mut j1, &mut j2] {
            j[(0, 0)] = 1.0;
            j[(1, 1)] = 1.0;
        }
        for k in [2, 3] {
            j1.set_column(k, &n1);
            j2.set_column(k, &(n1 + n2));
            dj1.set_column(k, &dn1);
            dj2.set_column(k, &(dn1 + dn2));
        }
        j2.set_column(4, &n2);
        dj2.set_column(4, &dn2);
        [(j1, dj1), (j2, dj2)]
    }
}

impl Arm<2, 5> for PlanarArm {
    /// `M = Σ m Jᵀ J`, `C = Σ m Jᵀ J̇` (for point masses this is the Christoffel form: `Ṁ − 2C`
    /// is skew-symmetric), `D = 0` (the arm moves in a horizontal plane).
    fn dynamics(&self, _gravity: f64, _heading: Heading, q: &Coords, dq: &Coords) -> ArmTerms<5> {
        let mut terms = ArmTerms {
            m: SMatrix::zeros(),
            c: SMatrix::zeros(),
            d: SVector::zeros(),
        };
        for ((j, dj), m) in self.jacobians(q, dq).into_iter().zip(self.masses) {
            terms.m += j.transpose() * j * m;
            terms.c += j.transpose() * dj * m;
        }
        terms
    }

    fn potential_energy(&self, _gravity: f64, _q: &Coords) -> f64 {
        0.0
    }

    fn mass(&self) -> f64 {
        self.masses.iter().sum()
    }

    fn link_frames(&self, joints: &SVector<f64, 2>) -> Vec<Isometry3<f64>> {
        let [l1, _] = self.lengths;
        let turn = |angle: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
        let first = Isometry3::from_parts(Translation3::identity(), turn(joints[0]));
        let second =
            first * Isometry3::from_parts(Translation3::new(l1, 0.0, 0.0), turn(joints[1]));
        vec![first, second]
    }

    fn tool_point(&self, joints: &SVector<f64, 2>) -> Vector3<f64> {
        let frames = self.link_frames(joints);
        frames[1]
            .transform_point(&nalgebra::Point3::new(self.lengths[1], 0.0, 0.0))
            .coords
    }
}
