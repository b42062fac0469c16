//! What the controller measures, and when: Gaussian sensor noise and a sampled-data controller
//! with zero-order hold.

use rand::rngs::ChaCha8Rng;
use rand::{Rng, RngExt, SeedableRng};

use crate::{InvalidSetting, Layout};

/// Standard deviations of the noise on each measured group (0 = exact).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Noise {
    /// Platform position x, y \[m\].
    pub position: f64,
    /// Platform heading θ \[rad\].
    pub heading: f64,
    /// Joint angles \[rad\].
    pub joints: f64,
    /// Reduced velocities `w = (η, q̇_r)` [m/s, rad/s].
    pub velocities: f64,
}

/// A sampled-data controller: it runs at `rate` Hz on noisy measurements and its command is held
/// constant between ticks, while the plant is integrated continuously.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensing {
    /// Controller rate \[Hz\].
    pub rate: f64,
    /// Measurement noise.
    pub noise: Noise,
    /// Seed of the noise; tick `k` draws from stream `k`, so the noise of a tick does not depend
    /// on how the integration went before it.
    pub seed: u64,
}

/// A standard normal draw (Box-Muller; `1 − u` lies in (0, 1], so the logarithm is finite).
pub fn standard_normal(rng: &mut impl Rng) -> f64 {
    let (u1, u2) = (1.0 - rng.random::<f64>(), rng.random::<f64>());
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl Sensing {
    /// Checks the rate and the deviations, named by their paths in a
    /// [`Simulation`](crate::Simulation) (`sensing.rate`, `sensing.noise.joints`, ...).
    ///
    /// # Errors
    /// The first value out of its range.
    pub fn check(&self) -> Result<(), InvalidSetting> {
        let rate = self.rate;
        InvalidSetting::check("sensing.rate", rate, rate > 0.0, "a finite number > 0 [Hz]")?;
        let n = &self.noise;
        for (name, std) in [
            ("sensing.noise.position", n.position),
            ("sensing.noise.heading", n.heading),
            ("sensing.noise.joints", n.joints),
            ("sensing.noise.velocities", n.velocities),
        ] {
            InvalidSetting::check(name, std, std >= 0.0, "a finite number ≥ 0")?;
        }
        Ok(())
    }

    /// What the controller measures at tick `k` when the state is `z` (laid out as `layout`
    /// says). The controller's own state and the wheel angles are not measured and carry no
    /// noise; a group with zero deviation is passed through exactly.
    pub fn measure(&self, z: &[f64], layout: Layout, k: u64, measured: &mut Vec<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(k);
        let n = &self.noise;
        let groups: [(std::ops::Range<usize>, f64); 4] = [
            (0..2, n.position),
            (2..3, n.heading),
            (5..layout.w(), n.joints),
            (layout.w()..layout.controller_start(), n.velocities),
        ];
        measured.clear();
        measured.extend_from_slice(z);
        for (range, std) in groups {
            if std > 0.0 {
                for i in range {
                    measured[i] += std * standard_normal(&mut rng);
                }
            }
        }
    }
}
