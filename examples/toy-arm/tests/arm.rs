//! The planar arm's model against what `mobman_dynamics::Arm` promises, each fact checked by a
//! computation independent of the one under test: `M` symmetric and positive semidefinite,
//! `Ṁ − 2C` skew-symmetric with `Ṁ` from differences of `M`, the Coriolis vector of Lagrange's
//! equations, `M` from the kinetic energy of the point masses placed by `link_frames` and
//! `tool_point`, and `D = ∂V/∂q`.

use mobman_dynamics::{Arm, ArmTerms};
use nalgebra::{Isometry3, Point3, SMatrix, SVector, Vector3};
use proptest::prelude::*;
use rex_model::Heading;
use toy_arm::PlanarArm;

type Coords = SVector<f64, 5>;

const GRAVITY: f64 = 9.81;
const H: f64 = 1e-6;

fn arm() -> PlanarArm {
    PlanarArm {
        lengths: [0.6, 0.4],
        masses: [3.0, 2.0],
    }
}

fn terms(arm: &PlanarArm, q: &Coords, dq: &Coords) -> ArmTerms<5> {
    arm.dynamics(GRAVITY, Heading::new(q[2]), q, dq)
}

fn mass_matrix(arm: &PlanarArm, q: &Coords) -> SMatrix<f64, 5, 5> {
    terms(arm, q, &Coords::zeros()).m
}

/// The world positions of the two point masses at body coordinates `q`: the end of link 1 is
/// the origin of the second link's frame, the end of link 2 the tool point.
fn masses_at(arm: &PlanarArm, q: &Coords) -> [Vector3<f64>; 2] {
    let joints = SVector::<f64, 2>::new(q[3], q[4]);
    let base = Isometry3::new(Vector3::new(q[0], q[1], 0.0), Vector3::z() * q[2]);
    let elbow = arm.link_frames(&joints)[1].translation.vector;
    let tool = arm.tool_point(&joints);
    [elbow, tool].map(|p| base.transform_point(&Point3::from(p)).coords)
}

/// `½ Σ m |ṗ|²` with the velocities `ṗ` by central differences of the positions along `dq`.
fn kinetic_energy(arm: &PlanarArm, q: &Coords, dq: &Coords) -> f64 {
    let (ahead, behind) = (masses_at(arm, &(q + dq * H)), masses_at(arm, &(q - dq * H)));
    (0..2)
        .map(|k| 0.5 * arm.masses[k] * ((ahead[k] - behind[k]) / (2.0 * H)).norm_squared())
        .sum()
}

fn coords() -> impl Strategy<Value = Coords> {
    prop::array::uniform5(-3.0..3.0f64).prop_map(Coords::from)
}

fn rates() -> impl Strategy<Value = Coords> {
    prop::array::uniform5(-2.0..2.0f64).prop_map(Coords::from)
}

proptest! {
    #[test]
    fn the_mass_matrix_is_symmetric_positive_semidefinite(q in coords()) {
        let m = mass_matrix(&arm(), &q);
        prop_assert!((m - m.transpose()).norm() < 1e-14 * m.norm(), "M − Mᵀ = {}", m - m.transpose());
        let lambda_min = m.symmetric_eigenvalues().min();
        prop_assert!(lambda_min > -1e-12 * m.norm(), "λ_min(M) = {lambda_min:e}");
        // The base's translation carries the whole mass of the arm.
        prop_assert!((m[(0, 0)] - 5.0).abs() < 1e-14 && (m[(1, 1)] - 5.0).abs() < 1e-14);
    }

    #[test]
    fn m_dot_minus_2c_is_skew_symmetric(q in coords(), dq in rates()) {
        let arm = arm();
        let m_dot = (mass_matrix(&arm, &(q + dq * H)) - mass_matrix(&arm, &(q - dq * H))) / (2.0 * H);
        let skew = m_dot - 2.0 * terms(&arm, &q, &dq).c;
        let asymmetry = (skew + skew.transpose()).norm();
        prop_assert!(asymmetry < 1e-7 * (1.0 + m_dot.norm()), "Ṁ − 2C + (Ṁ − 2C)ᵀ = {}", skew + skew.transpose());
    }

    /// `C q̇ = Ṁ q̇ − ∂T/∂q` with `T = ½ q̇ᵀ M(q) q̇` (Lagrange's equations without forces):
    /// skew-symmetry alone leaves `C q̇` free by a skew term.
    #[test]
    fn the_coriolis_vector_is_lagranges(q in coords(), dq in rates()) {
        let arm = arm();
        let energy = |q: &Coords| 0.5 * dq.dot(&(mass_matrix(&arm, q) * dq));
        let m_dot = (mass_matrix(&arm, &(q + dq * H)) - mass_matrix(&arm, &(q - dq * H))) / (2.0 * H);
        let d_energy = Coords::from_fn(|i, _| {
            let e = Coords::from_fn(|j, _| if i == j { H } else { 0.0 });
            (energy(&(q + e)) - energy(&(q - e))) / (2.0 * H)
        });
        let expected = m_dot * dq - d_energy;
        let coriolis = terms(&arm, &q, &dq).c * dq;
        prop_assert!((coriolis - expected).norm() < 1e-6 * (1.0 + expected.norm()), "C q̇ = {coriolis}, Lagrange {expected}");
    }

    #[test]
    fn the_mass_matrix_is_the_point_masses_kinetic_energy(q in coords(), dq in rates()) {
        let arm = arm();
        let quadratic = 0.5 * dq.dot(&(mass_matrix(&arm, &q) * dq));
        let kinetic = kinetic_energy(&arm, &q, &dq);
        prop_assert!((quadratic - kinetic).abs() < 1e-7 * (1.0 + kinetic), "½ q̇ᵀ M q̇ = {quadratic}, ½ Σ m |ṗ|² = {kinetic}");
    }

    /// The arm stays in the platform's plane, so gravity does no work: `V` is constant and
    /// `D = ∂V/∂q` vanishes, as the model says.
    #[test]
    fn gravity_is_the_gradient_of_the_potential(q in coords()) {
        let arm = arm();
        let d = terms(&arm, &q, &Coords::zeros()).d;
        let gradient = Coords::from_fn(|i, _| {
            let e = Coords::from_fn(|j, _| if i == j { H } else { 0.0 });
            (arm.potential_energy(GRAVITY, &(q + e)) - arm.potential_energy(GRAVITY, &(q - e))) / (2.0 * H)
        });
        prop_assert!((d - gradient).norm() < 1e-9, "D = {d}, ∂V/∂q = {gradient}");
        prop_assert!(masses_at(&arm, &q).iter().all(|p| p.z == 0.0));
    }
}

#[test]
fn the_arm_weighs_its_point_masses() {
    assert_eq!(arm().mass(), 5.0);
}
