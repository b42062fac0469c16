//! A sample as one row of named numbers: the columns of `trajectory.csv`, for any arm.

use nalgebra::Vector3;

use crate::Sample;

/// Where each signal sits in a sample row of an arm of [`Columns::joints`] joints: time,
/// generalized coordinates, reduced velocities, the controller's state, the desired pose, the
/// platform errors, the joint errors, the inputs, the joint torques and the tool point in the
/// world frame. Its accessors are indices into a row; joint and input numbers count from 1,
/// as the columns are named (`q1`, `tau1`, `u1`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Columns {
    joints: usize,
    state: Vec<&'static str>,
    /// Columns after the tool point: an outside plant's own signals ([`Columns::with_extra`]).
    extra: Vec<String>,
}

impl Columns {
    /// The row of an arm of `joints` joints whose dynamic controller names its state `state`.
    pub fn new(joints: usize, state: &[&'static str]) -> Self {
        Self {
            joints,
            state: state.to_vec(),
            extra: Vec::new(),
        }
    }

    /// The same row followed by the columns `names` (the slips and the signals of a plant
    /// stepped elsewhere, [`crate::ExternalRun`]).
    pub fn with_extra(mut self, names: impl IntoIterator<Item = String>) -> Self {
        self.extra.extend(names);
        self
    }

    /// Whether `other` has the same signals at the same places up to the tool point (its
    /// extra columns aside).
    pub fn same_signals(&self, other: &Columns) -> bool {
        self.joints == other.joints && self.state == other.state
    }

    /// The number of arm joints.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// The number of entries of a row.
    pub fn len(&self) -> usize {
        self.tool() + 3 + self.extra.len()
    }

    /// Whether a row is empty (never: it has at least the time).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time \[s\].
    pub fn t(&self) -> usize {
        0
    }

    /// Platform position x \[m\].
    pub fn x(&self) -> usize {
        1
    }

    /// Platform position y \[m\].
    pub fn y(&self) -> usize {
        2
    }

    /// Heading θ \[rad\].
    pub fn theta(&self) -> usize {
        3
    }

    /// Wheel angle `i` (1 or 2) \[rad\].
    pub fn phi(&self, i: usize) -> usize {
        debug_assert!((1..=2).contains(&i));
        3 + i
    }

    /// Joint coordinate `i` (1 to [`Columns::joints`]) \[rad\].
    pub fn q(&self, i: usize) -> usize {
        debug_assert!((1..=self.joints).contains(&i));
        5 + i
    }

    /// Reduced platform velocity `i` (1 to 3).
    pub fn eta(&self, i: usize) -> usize {
        debug_assert!((1..=3).contains(&i));
        5 + self.joints + i
    }

    /// Joint velocity `i` \[rad/s\].
    pub fn dq(&self, i: usize) -> usize {
        8 + self.joints + i
    }

    /// The dynamic controller's state entry `name` (`eta3r`, `mu_hat`), if it has one.
    pub fn state(&self, name: &str) -> Option<usize> {
        let at = self.state.iter().position(|s| *s == name)?;
        Some(9 + 2 * self.joints + at)
    }

    /// The desired x \[m\].
    pub fn x_d(&self) -> usize {
        9 + 2 * self.joints + self.state.len()
    }

    /// The desired y \[m\].
    pub fn y_d(&self) -> usize {
        self.x_d() + 1
    }

    /// The desired heading \[rad\].
    pub fn theta_d(&self) -> usize {
        self.x_d() + 2
    }

    /// The platform's x error \[m\].
    pub fn x_e(&self) -> usize {
        self.x_d() + 3
    }

    /// The platform's y error \[m\].
    pub fn y_e(&self) -> usize {
        self.x_d() + 4
    }

    /// The heading error \[rad\].
    pub fn theta_e(&self) -> usize {
        self.x_d() + 5
    }

    /// Joint error `i` \[rad\].
    pub fn e_q(&self, i: usize) -> usize {
        self.x_d() + 5 + i
    }

    /// Input `i` (1 to 3: the side torques and the factitious input).
    pub fn u(&self, i: usize) -> usize {
        debug_assert!((1..=3).contains(&i));
        self.x_d() + 5 + self.joints + i
    }

    /// Joint torque `i` \[N·m\].
    pub fn tau(&self, i: usize) -> usize {
        self.u(3) + i
    }

    /// The tool point's x in the world frame (its y and z follow) \[m\].
    pub fn tool(&self) -> usize {
        self.u(3) + self.joints + 1
    }

    /// The names of a row's entries, the header of `trajectory.csv`.
    pub fn names(&self) -> Vec<String> {
        let names = |prefix: &'static str| (1..=self.joints).map(move |i| format!("{prefix}{i}"));
        let fixed = |names: &[&str]| names.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let mut c = fixed(&["t", "x", "y", "theta", "phi1", "phi2"]);
        c.extend(names("q"));
        c.extend(fixed(&["eta1", "eta2", "eta3"]));
        c.extend(names("dq"));
        c.extend(fixed(&self.state));
        c.extend(fixed(&["x_d", "y_d", "theta_d", "x_e", "y_e", "theta_e"]));
        c.extend(names("e_q"));
        c.extend(fixed(&["u1", "u2", "u3"]));
        c.extend(names("tau"));
        c.extend(fixed(&["x_ee", "y_ee", "z_ee"]));
        c.extend(self.extra.iter().cloned());
        c
    }
}

impl<const N: usize, const W: usize> Sample<N, W> {
    /// Writes this sample into `row` (cleared first) in the order of [`Columns`], with the tool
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
        let columns = Columns::new(2, &["eta3r"]).names();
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

    #[test]
    fn every_accessor_is_the_index_of_its_name() {
        for (joints, state) in [(2, &["eta3r"][..]), (7, &["eta3r", "mu_hat", "f_hat"])] {
            let layout = Columns::new(joints, state);
            let names = layout.names();
            assert_eq!(names.len(), layout.len());
            let at = |name: String| names.iter().position(|c| *c == name).unwrap();
            let fixed = [
                ("t", layout.t()),
                ("x", layout.x()),
                ("y", layout.y()),
                ("theta", layout.theta()),
                ("x_d", layout.x_d()),
                ("y_d", layout.y_d()),
                ("theta_d", layout.theta_d()),
                ("x_e", layout.x_e()),
                ("y_e", layout.y_e()),
                ("theta_e", layout.theta_e()),
                ("x_ee", layout.tool()),
            ];
            for (name, index) in fixed {
                assert_eq!(at(name.into()), index, "{name}");
            }
            for i in 1..=joints {
                assert_eq!(at(format!("q{i}")), layout.q(i));
                assert_eq!(at(format!("dq{i}")), layout.dq(i));
                assert_eq!(at(format!("e_q{i}")), layout.e_q(i));
                assert_eq!(at(format!("tau{i}")), layout.tau(i));
            }
            for i in 1..=3 {
                assert_eq!(at(format!("eta{i}")), layout.eta(i));
                assert_eq!(at(format!("u{i}")), layout.u(i));
            }
            assert_eq!(at("phi2".into()), layout.phi(2));
            for name in state {
                assert_eq!(Some(at(name.to_string())), layout.state(name));
            }
            assert_eq!(layout.state("nothing"), None);
        }
    }
}
