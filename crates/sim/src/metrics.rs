//! How well a run tracked: errors and effort over its metric times
//! ([`crate::Simulation::metric_times`]: the samples, or a 0.01 s grid when the output is coarser).

use crate::Sample;

/// Root-mean-square, maximum and final value of one error signal.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// `sqrt(mean(e²))` over the samples.
    pub rms: f64,
    /// `max |e|`.
    pub max: f64,
    /// `|e|` at the last sample.
    pub last: f64,
    sum_sq: f64,
    count: usize,
}

impl ErrorStats {
    fn add(&mut self, e: f64) {
        let e = e.abs();
        self.sum_sq += e * e;
        self.count += 1;
        self.rms = (self.sum_sq / self.count as f64).sqrt();
        self.max = self.max.max(e);
        self.last = e;
    }
}

/// Tracking and effort metrics of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Metrics {
    /// Platform position error `sqrt(x_e² + y_e²)` \[m\].
    pub position: ErrorStats,
    /// Heading error `θ_e` \[rad\].
    pub heading: ErrorStats,
    /// Norm of the joint errors `|e_q|` \[rad\].
    pub joints: ErrorStats,
    /// Lateral slip velocity η3 [m/s].
    pub lateral_velocity: ErrorStats,
    /// Largest `|e_q,i|` of each joint \[rad\].
    pub joint_max: Vec<f64>,
    /// Largest side torque `max(|u1|, |u2|)` [N m].
    pub max_side_torque: f64,
    /// Largest joint torque `max |τ_i|` [N m].
    pub max_joint_torque: f64,
    /// Largest `|u3|`: the factitious input, zero up to round-off when the method works.
    pub max_factitious: f64,
    /// The smallest and largest angle (or position) of each joint over the samples
    /// \[rad or m\], to compare with a real arm's limits.
    pub joint_range: Vec<[f64; 2]>,
    /// Largest `|τ_i|` of each joint [N m or N], to compare with a real arm's effort limits.
    pub joint_torque_max: Vec<f64>,
    /// The limit of each actuator `(u1, u2, τ1..τN)` [N m], `None` where unlimited.
    pub limits: Vec<Option<f64>>,
    /// The share of the samples at which each actuator `(u1, u2, τ1..τN)` is at its limit.
    pub at_limit: Vec<f64>,
    at_limit_count: Vec<usize>,
    samples: usize,
}

impl Metrics {
    /// No samples yet, for an arm of `joints` joints and no actuator limits.
    pub fn new(joints: usize) -> Self {
        Self {
            joint_max: vec![0.0; joints],
            joint_range: vec![[f64::INFINITY, f64::NEG_INFINITY]; joints],
            joint_torque_max: vec![0.0; joints],
            limits: vec![None; joints + 2],
            at_limit: vec![0.0; joints + 2],
            at_limit_count: vec![0; joints + 2],
            ..Self::default()
        }
    }

    /// The same, counting the samples at which each actuator is at its limit.
    pub fn with_limits<const N: usize>(mut self, limits: &mobman_controllers::Limits<N>) -> Self {
        let joints = (0..N).map(|i| limits.joint_torque.map(|l| l[i]));
        self.limits = [limits.side_torque; 2].into_iter().chain(joints).collect();
        self
    }

    /// Takes one sample into account.
    pub fn add<const N: usize, const W: usize>(&mut self, s: &Sample<N, W>) {
        let [x_e, y_e, theta_e] = s.platform_errors;
        self.position.add(x_e.hypot(y_e));
        self.heading.add(theta_e);
        self.joints.add(s.e_q.norm());
        self.lateral_velocity.add(s.w[2]);
        for (max, e) in self.joint_max.iter_mut().zip(s.e_q.iter()) {
            *max = max.max(e.abs());
        }
        self.max_side_torque = self.max_side_torque.max(s.u[0].abs()).max(s.u[1].abs());
        self.max_joint_torque = self.max_joint_torque.max(s.tau.amax());
        self.max_factitious = self.max_factitious.max(s.u[2].abs());
        for (i, range) in self.joint_range.iter_mut().enumerate() {
            let q = s.q[3 + i];
            *range = [range[0].min(q), range[1].max(q)];
        }
        for (max, tau) in self.joint_torque_max.iter_mut().zip(s.tau.iter()) {
            *max = max.max(tau.abs());
        }
        self.samples += 1;
        let commands = s.u.iter().take(2).chain(s.tau.iter());
        for (i, (command, limit)) in commands.zip(&self.limits).enumerate() {
            // An unlimited actuator's share stays 0.
            let Some(limit) = limit else { continue };
            // A clamped command is the limit itself.
            if command.abs() >= *limit {
                self.at_limit_count[i] += 1;
            }
            self.at_limit[i] = self.at_limit_count[i] as f64 / self.samples as f64;
        }
    }
}
