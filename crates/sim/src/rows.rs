//! A sample as one row of named numbers: the columns of `trajectory.csv`, for any arm.

use nalgebra::Vector3;

use crate::Sample;

/// The columns of a sample row for an arm of `joints` joints whose dynamic controller names its
/// state `controller_state`, in order: time, generalized coordinates, reduced velocities, the
/// controller's state, the desired pose, the platform errors, the joint errors, the inputs, the
/// joint torques and the tool point in the world frame.
pub fn columns(joints: usize, controller_state: &[&str]) -> Vec<String> {
    let names = |prefix: &'static str| (1..=joints).map(move |i| format!("{prefix}{i}"));
    let fixed = |names: &[&str]| names.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let mut c = fixed(&["t", "x", "y", "theta", "phi1", "phi2"]);
    c.extend(names("q"));
    c.extend(fixed(&["eta1", "eta2", "eta3"]));
    c.extend(names("dq"));
    c.extend(fixed(controller_state));
    c.extend(fixed(&["x_d", "y_d", "theta_d", "x_e", "y_e", "theta_e"]));
    c.extend(names("e_q"));
    c.extend(fixed(&["u1", "u2", "u3"]));
    c.extend(names("tau"));
    c.extend(fixed(&["x_ee", "y_ee", "z_ee"]));
    c
}

impl<const N: usize, const W: usize> Sample<N, W> {
    /// Writes this sample into `row` (cleared first) in the order of [`columns`], with the tool
    /// point `tool` (world frame).
    pub fn write_row(&self, tool: &Vector3<f64>, row: &mut Vec<f64>) {
        let q = self.q.as_slice();
        let d = &self.desired;
        row.clear();
        row.push(self.t);
        row.extend_from_slice(&q[..3]);
        row.extend_from_slice(&self.wheels);
        row.extend_from_slice(&q[3..]);
        row.extend_from_slice(self.w.as_slice());
        row.extend_from_slice(&self.controller_state);
        row.extend_from_slice(&[d.x, d.y, d.theta]);
        row.extend_from_slice(&self.platform_errors);
        row.extend_from_slice(self.e_q.as_slice());
        row.extend_from_slice(self.u.as_slice());
        row.extend_from_slice(self.tau.as_slice());
        row.extend_from_slice(tool.as_slice());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_has_a_number_for_every_column() {
        let sample = Sample::<2, 5> {
            t: 0.5,
            q: nalgebra::SVector::from_fn(|i, _| i as f64),
            wheels: [10.0, 11.0],
            w: nalgebra::SVector::from_fn(|i, _| 20.0 + i as f64),
            controller_state: vec![7.0],
            desired: Default::default(),
            platform_errors: [0.0; 3],
            e_q: nalgebra::SVector::zeros(),
            u: Vector3::zeros(),
            tau: nalgebra::SVector::repeat(3.0),
            w_r: nalgebra::SVector::zeros(),
        };
        let columns = columns(2, &["eta3r"]);
        let mut row = Vec::new();
        sample.write_row(&Vector3::new(1.0, 2.0, 3.0), &mut row);
        assert_eq!(row.len(), columns.len());
        let at = |name: &str| row[columns.iter().position(|c| c == name).unwrap()];
        assert_eq!(
            (at("x"), at("theta"), at("phi2"), at("q1"), at("q2")),
            (0.0, 2.0, 11.0, 3.0, 4.0)
        );
        assert_eq!(
            (at("eta1"), at("dq2"), at("eta3r"), at("tau2"), at("z_ee")),
            (20.0, 24.0, 7.0, 3.0, 3.0)
        );
    }
}
