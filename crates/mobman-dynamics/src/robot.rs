//! The robot description and its full model in generalized coordinates (docs/model.md, Full and reduced model).

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, SVector, Vector3};
use rex_model::{CoulombTerrain, Heading, Platform, PlatformParams, Terrain};

use crate::{Arm, Arm5R};

/// The platform, the arm it carries and the terrain it drives on. Immutable, `Sync` and cheap
/// to clone (the arm and the terrain are shared), so simulations running in parallel share one.
///
/// `N` is the number of arm joints and `W = N + 3` the number of body coordinates
/// `(x, y, θ, q1..qN)` and of reduced velocities `w = (η1, η2, η3, q̇1..q̇N)`. The generalized
/// coordinates of docs/model.md, Frames and coordinates are `(x, y, θ, φ1, φ2, q1..qN)`; the wheel angles φ are cyclic (no
/// term depends on them), so the model's functions take the body coordinates and the wheels
/// appear only in the full model and the velocities.
#[derive(Clone, Debug)]
pub struct Robot<const N: usize, const W: usize> {
    platform: Platform,
    arm: Arc<dyn Arm<N, W>>,
    terrain: Arc<dyn Terrain>,
    total_mass: f64,
}

/// The full model at one state in the generalized coordinates of docs/model.md, Frames and coordinates,
/// `M q̈ + C q̇ + D + F = B_e u ⊕ u_r + Aᵀλ`; sized at run time (5 + N), for inspection and
/// checks, not for the loop.
#[derive(Clone, Debug, PartialEq)]
pub struct FullModel {
    /// Inertia `M(q)`: the arm on the moving base plus `blockdiag(M_p, 0)`.
    pub m: DMatrix<f64>,
    /// Coriolis matrix `C(q, q̇)` from the Christoffel symbols, so `Ṁ = C + Cᵀ`.
    pub c: DMatrix<f64>,
    /// Gravity `D(q)`.
    pub d: DVector<f64>,
    /// Terrain resistance `F(q, q̇)`.
    pub f: DVector<f64>,
}

impl FullModel {
    /// Zero terms for `coordinates` generalized coordinates (`5 + N`), to be filled by
    /// [`Robot::full_into`].
    pub fn zeros(coordinates: usize) -> Self {
        Self {
            m: DMatrix::zeros(coordinates, coordinates),
            c: DMatrix::zeros(coordinates, coordinates),
            d: DVector::zeros(coordinates),
            f: DVector::zeros(coordinates),
        }
    }
}

impl Default for Robot<5, 8> {
    /// The paper's robot: Table 1 platform, the 5R arm and the terrain of docs/model.md.
    fn default() -> Self {
        let platform =
            Platform::new(PlatformParams::default()).expect("the default platform is valid");
        Self::new(
            platform,
            Arc::new(Arm5R::default()),
            Arc::new(CoulombTerrain::default()),
        )
    }
}

impl<const N: usize, const W: usize> Robot<N, W> {
    /// Joins a platform, an arm and a terrain, each checked by its own constructor.
    pub fn new(platform: Platform, arm: Arc<dyn Arm<N, W>>, terrain: Arc<dyn Terrain>) -> Self {
        const { assert!(W == N + 3, "W must be N + 3") };
        let total_mass = platform.params().m_t() + arm.mass();
        Self {
            platform,
            arm,
            terrain,
            total_mass,
        }
    }

    /// The same arm and terrain on another platform.
    pub fn with_platform(&self, platform: Platform) -> Self {
        Self::new(platform, self.arm.clone(), self.terrain.clone())
    }

    /// The same platform and arm on another terrain.
    pub fn with_terrain(&self, terrain: Arc<dyn Terrain>) -> Self {
        Self::new(self.platform.clone(), self.arm.clone(), terrain)
    }

    /// Whether `other` is this very robot (a clone of it: the same platform, arm and terrain
    /// objects), so that its model gives the same bits; a controller on the plant's own model
    /// shares the plant's evaluation.
    pub fn is(&self, other: &Robot<N, W>) -> bool {
        self.platform.is(&other.platform)
            && Arc::ptr_eq(&self.arm, &other.arm)
            && Arc::ptr_eq(&self.terrain, &other.terrain)
    }

    /// The platform model.
    pub fn platform(&self) -> &Platform {
        &self.platform
    }

    /// The arm.
    pub fn arm(&self) -> &dyn Arm<N, W> {
        self.arm.as_ref()
    }

    /// The terrain.
    pub fn terrain(&self) -> &dyn Terrain {
        self.terrain.as_ref()
    }

    /// Total mass resting on the wheels, `m_t` plus the arm's.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// The body coordinates `(x, y, θ, q1..qN)` of generalized coordinates
    /// `q = (x, y, θ, φ1, φ2, q1..qN)` (a slice of `5 + N` entries or more).
    pub fn body(q: &[f64]) -> SVector<f64, W> {
        SVector::from_fn(|i, _| if i < 3 { q[i] } else { q[i + 2] })
    }

    /// The generalized velocity `(ẋ, ẏ, θ̇, φ̇1, φ̇2, q̇1..q̇N)` of reduced velocities `w` at
    /// heading θ, `q̇ = T(θ) w` with `T = blockdiag(G(θ), I_N)`.
    pub fn velocity(&self, theta: f64, w: &SVector<f64, W>) -> DVector<f64> {
        self.velocity_map(theta) * w
    }

    /// [`Self::velocity`] into `dq` (`5 + N` entries), without allocating: what a sampled-data
    /// loop measures at every tick.
    pub fn velocity_into(&self, theta: f64, w: &SVector<f64, W>, dq: &mut [f64]) {
        let eta = w.fixed_rows::<3>(0).into_owned();
        dq[..5].copy_from_slice(self.platform.velocity(theta, &eta).as_slice());
        dq[5..].copy_from_slice(&w.as_slice()[3..]);
    }

    /// `T(θ) = blockdiag(G(θ), I_N)`, `(5 + N) × (3 + N)`, so that `q̇ = T w`.
    pub fn velocity_map(&self, theta: f64) -> DMatrix<f64> {
        let mut t = DMatrix::zeros(N + 5, W);
        t.view_mut((0, 0), (5, 3))
            .copy_from(&self.platform.kinematics(theta));
        t.view_mut((5, 3), (N, N)).fill_with_identity();
        t
    }

    /// The terrain's resistance on the pose `(x, y, θ)` at body coordinates `q` and body
    /// velocities `dq` (its wheel entries are zero).
    pub(crate) fn resistance(
        &self,
        q: &SVector<f64, W>,
        heading: Heading,
        dq: &SVector<f64, W>,
    ) -> Vector3<f64> {
        self.terrain.resistance(
            self.platform.params(),
            self.total_mass,
            [q[0], q[1]],
            heading,
            &dq.fixed_rows::<3>(0).into_owned(),
        )
    }

    /// M, C, D and F in the generalized coordinates `(x, y, θ, φ1, φ2, q1..qN)` at `(q, q̇)`,
    /// slices of `5 + N` entries. Allocates the terms; [`Self::full_into`] reuses them.
    pub fn full(&self, q: &[f64], dq: &[f64]) -> FullModel {
        let mut full = FullModel::zeros(N + 5);
        self.full_into(q, dq, &mut full);
        full
    }

    /// [`Self::full`] written into `full` (made by `FullModel::zeros(5 + N)`), so that a caller
    /// evaluating many states allocates once, as with Pinocchio's `Data`.
    ///
    /// # Panics
    /// If `full` is not sized for `5 + N` coordinates.
    pub fn full_into(&self, q: &[f64], dq: &[f64], full: &mut FullModel) {
        let n = N + 5;
        assert!(
            full.m.shape() == (n, n) && full.c.shape() == (n, n),
            "FullModel sized for {} coordinates, the robot has {n}",
            full.m.nrows()
        );
        let (body_q, body_dq) = (Self::body(q), Self::body(dq));
        let heading = Heading::new(q[2]);
        let arm = self
            .arm
            .dynamics(self.terrain.gravity(), heading, &body_q, &body_dq);
        let f_pose = self.resistance(&body_q, heading, &body_dq);
        // A body column's entries in a generalized column: the wheels sit at 3 and 4, whose rows
        // and columns are zero but for the wheels' inertia. Filled and copied as slices (both
        // column-major): nalgebra's `fill` and indexing on a `DMatrix` go through its strided
        // iterator and bounds checks (2.6 k of this function's 5.9 k instructions, now 0.2 k).
        let place = |to: &mut [f64], from: &[f64]| {
            to[..3].copy_from_slice(&from[..3]);
            to[3..5].fill(0.0);
            to[5..].copy_from_slice(&from[3..]);
        };
        for (to, from) in [(&mut full.m, &arm.m), (&mut full.c, &arm.c)] {
            let to = to.as_mut_slice();
            to[3 * n..5 * n].fill(0.0);
            for (j, from) in from.as_slice().chunks_exact(W).enumerate() {
                let at = if j < 3 { j } else { j + 2 };
                place(&mut to[at * n..][..n], from);
            }
        }
        place(full.d.as_mut_slice(), arm.d.as_slice());
        let m_p = self.platform.mass_matrix();
        for i in 0..5 {
            full.m[(i, i)] += m_p[(i, i)];
        }
        let f = full.f.as_mut_slice();
        f.fill(0.0);
        f[..3].copy_from_slice(f_pose.as_slice());
    }

    /// Total mechanical energy `½ q̇ᵀ M q̇ + V(q)` at body coordinates `q` and reduced
    /// velocities `w`.
    pub fn energy(&self, q: &SVector<f64, W>, w: &SVector<f64, W>) -> f64 {
        let mut generalized = vec![0.0; N + 5];
        generalized[..3].copy_from_slice(&q.as_slice()[..3]);
        generalized[5..].copy_from_slice(&q.as_slice()[3..]);
        let dq = self.velocity(q[2], w);
        let m = self.full(&generalized, dq.as_slice()).m;
        let kinetic = 0.5 * dq.dot(&(&m * &dq));
        kinetic + self.arm.potential_energy(self.terrain.gravity(), q)
    }

    /// The tool point in the world frame at body coordinates `q` (the platform frame's origin
    /// at z = 0).
    pub fn tool_point(&self, q: &SVector<f64, W>) -> Vector3<f64> {
        let p = self.arm.tool_point(&q.fixed_rows::<N>(3).into_owned());
        let heading = Heading::new(q[2]);
        Vector3::new(
            q[0] + heading.cos * p.x - heading.sin * p.y,
            q[1] + heading.sin * p.x + heading.cos * p.y,
            p.z,
        )
    }
}
