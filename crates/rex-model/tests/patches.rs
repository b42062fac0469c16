//! Terrain patches: the patched terrain dissipates everywhere, its coefficients stay between
//! the ground's and the patch's, and they change smoothly with the position (no jump in the
//! value or the slope anywhere, the blend band's edges included).

use proptest::prelude::*;
use rex_model::{CoulombTerrain, Heading, Patch, PatchedTerrain, PlatformParams, Terrain, Vector3};

fn patched(mu: f64, f: f64, blend: f64) -> PatchedTerrain {
    let patch = Patch {
        x: [2.0, 6.0],
        y: [-1.0, 3.0],
        longitudinal_friction: mu,
        lateral_friction: f,
        blend,
    };
    let mut second = patch.clone();
    second.x = [5.0, 9.0];
    second.lateral_friction = 0.5 * f;
    PatchedTerrain::new(CoulombTerrain::default(), vec![patch, second]).unwrap()
}

proptest! {
    #[test]
    fn patched_terrain_dissipates(
        x in -2.0..12.0f64, y in -4.0..6.0f64, theta in -4.0..4.0f64,
        v in prop::array::uniform3(-2.0..2.0f64),
        mu in 0.0..1.5f64, f in 0.0..1.5f64, blend in 0.01..2.0f64,
    ) {
        let t = patched(mu, f, blend);
        let dq = Vector3::from(v);
        let fr = t.resistance(&PlatformParams::default(), 70.0, [x, y], Heading::new(theta), &dq);
        prop_assert!(fr.dot(&dq) >= 0.0, "Fᵀq̇ = {}", fr.dot(&dq));
    }

    #[test]
    fn coefficients_lie_between_ground_and_patches(
        x in -2.0..12.0f64, y in -4.0..6.0f64, mu in 0.0..1.5f64, f in 0.0..1.5f64, blend in 0.01..2.0f64,
    ) {
        let [m, l] = patched(mu, f, blend).coefficients([x, y]);
        prop_assert!(m >= mu.min(0.1) - 1e-15 && m <= mu.max(0.1) + 1e-15, "μ = {m}");
        prop_assert!(l >= (0.5 * f).min(0.5) - 1e-15 && l <= f.max(0.5) + 1e-15, "f = {l}");
    }

    /// Along any line through the plane the coefficients are continuous with a continuous
    /// slope: over a step h the value changes by at most L h and the slope by at most L' h,
    /// with L, L' the quintic's bounds (15/8 and 10/√3 per blend, per blend²).
    #[test]
    fn coefficients_change_smoothly(
        x in -2.0..12.0f64, y in -4.0..6.0f64, angle in 0.0..6.3f64, blend in 0.05..2.0f64,
    ) {
        let t = patched(0.02, 1.2, blend);
        let (dx, dy) = (angle.cos(), angle.sin());
        let f = |s: f64| t.coefficients([x + s * dx, y + s * dy])[1];
        let h = 1e-4 * blend;
        // Two factors (x and y edges) and two stacked patches: a generous constant 4.
        let spread = 1.2 - 0.1;
        let slope_bound = 4.0 * 15.0 / 8.0 * spread / blend;
        let curvature_bound = 4.0 * 2.0 * 10.0 / 3.0_f64.sqrt() * spread / (blend * blend);
        let (a, b, c) = (f(-h), f(0.0), f(h));
        prop_assert!((c - b).abs() <= slope_bound * h * (1.0 + 1e-9), "jump {}", c - b);
        prop_assert!((c - 2.0 * b + a).abs() <= curvature_bound * h * h + 1e-14, "kink {}", c - 2.0 * b + a);
    }
}

/// Where a piecewise blend would kink: the band's inner and outer edges, at every side and
/// corner. The second difference over a step h stays O(h²) there (a linear ramp would give
/// O(h)), and the first difference is O(h²) too: the slope vanishes at both edges.
#[test]
fn no_kink_at_the_band_edges() {
    let blend = 0.5;
    let patch = Patch {
        x: [2.0, 6.0],
        y: [-1.0, 3.0],
        longitudinal_friction: 0.02,
        lateral_friction: 0.1,
        blend,
    };
    let t = PatchedTerrain::new(CoulombTerrain::default(), vec![patch]).unwrap();
    let h = 1e-4;
    for (x, y, dx, dy) in [
        (2.0, 1.0, 1.0, 0.0),
        (2.0 - blend, 1.0, 1.0, 0.0),
        (6.0, 1.0, 1.0, 0.0),
        (6.0 + blend, 1.0, 1.0, 0.0),
        (4.0, -1.0, 0.0, 1.0),
        (4.0, 3.0 + blend, 0.0, 1.0),
        (2.0 - blend, 3.0 + blend, 0.6, 0.8),
    ] {
        let f = |s: f64| t.coefficients([x + s * dx, y + s * dy])[1];
        let (a, b, c) = (f(-h), f(0.0), f(h));
        assert!(
            (c - 2.0 * b + a).abs() < 1e-9,
            "kink at ({x}, {y}): {}",
            c - 2.0 * b + a
        );
        assert!(
            (c - a).abs() < 1e-9,
            "slope at ({x}, {y}): {}",
            (c - a) / (2.0 * h)
        );
    }
}
