//! Platform parameters and the inertias derived from them (docs/model.md, Platform).

use crate::{Error, Matrix5};

/// Physical parameters of the platform. Defaults are Table 1 of the paper.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct PlatformParams {
    /// Mass of the chassis `m_p` \[kg\].
    pub mass: f64,
    /// Mass of one wheel `m_k` \[kg\].
    pub wheel_mass: f64,
    /// Inertia of the chassis about z `I_z` [kg m²].
    pub inertia_z: f64,
    /// Inertia of one wheel about the vertical axis `I_zz` [kg m²].
    pub wheel_inertia_z: f64,
    /// Wheel radius `r` \[m\].
    pub wheel_radius: f64,
    /// Half track `c` \[m\].
    pub half_width: f64,
    /// Distance from the centre of mass to the front axle `a_f` \[m\].
    pub front_axle_distance: f64,
    /// Distance from the centre of mass to the rear axle `a_r` \[m\].
    pub rear_axle_distance: f64,
}

impl Default for PlatformParams {
    fn default() -> Self {
        Self {
            mass: 42.0,
            wheel_mass: 2.38,
            inertia_z: 5.0,
            wheel_inertia_z: 0.15,
            wheel_radius: 0.127,
            half_width: 0.387,
            front_axle_distance: 0.365,
            rear_axle_distance: 0.365,
        }
    }
}

/// `Ok` if `value` is finite and `ok`, else [`Error::InvalidParameter`] saying what is `allowed`.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), Error> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), Error> {
    check(name, value, value > 0.0, "a finite number > 0")
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), Error> {
    check(name, value, value >= 0.0, "a finite number ≥ 0")
}

/// Checks that `value` is > 0 and within [`PARAMETER_RANGE`]: far beyond, products of the parameters
/// overflow or lose their precision (a wheel radius of 1e300 makes `B_e*` singular in floating
/// point), and the column checks would fail with a message that names no parameter.
fn size(name: &'static str, value: f64) -> Result<(), Error> {
    positive(name, value)?;
    let allowed = "a number in [1e-6, 1e6] (SI units)";
    check(name, value, PARAMETER_RANGE.contains(&value), allowed)
}

/// The range of every platform parameter, in SI units: twelve orders of magnitude.
pub const PARAMETER_RANGE: std::ops::RangeInclusive<f64> = 1e-6..=1e6;

impl PlatformParams {
    /// Checks every parameter: all must be finite, > 0 and within [`PARAMETER_RANGE`]. The error names
    /// the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        size("mass", self.mass)?;
        size("wheel_mass", self.wheel_mass)?;
        size("inertia_z", self.inertia_z)?;
        size("wheel_inertia_z", self.wheel_inertia_z)?;
        size("wheel_radius", self.wheel_radius)?;
        size("half_width", self.half_width)?;
        size("front_axle_distance", self.front_axle_distance)?;
        size("rear_axle_distance", self.rear_axle_distance)
    }

    /// Total platform mass `m_t = m_p + 4 m_k`.
    pub fn m_t(&self) -> f64 {
        self.mass + 4.0 * self.wheel_mass
    }

    /// Platform inertia about the centre of mass `I_p = I_z + 4 I_zz + m_k Σ d_i²`.
    pub fn i_p(&self) -> f64 {
        let c2 = self.half_width.powi(2);
        let front = self.front_axle_distance.powi(2) + c2;
        let rear = self.rear_axle_distance.powi(2) + c2;
        self.inertia_z + 4.0 * self.wheel_inertia_z + self.wheel_mass * 2.0 * (front + rear)
    }

    /// Spin inertia attached to each wheel angle, `I_w = ½ m_k r²` (erratum 7 of docs/model.md).
    pub fn i_w(&self) -> f64 {
        0.5 * self.wheel_mass * self.wheel_radius.powi(2)
    }

    /// The platform's mass matrix `M_p = diag(m_t, m_t, I_p, I_w, I_w)` (paper eq. (3)).
    pub fn mass_matrix(&self) -> Matrix5 {
        let (m_t, i_w) = (self.m_t(), self.i_w());
        Matrix5::from_diagonal(&[m_t, m_t, self.i_p(), i_w, i_w].into())
    }

    /// The four contact points `(x_i, y_i)` in the platform frame: front-left, front-right,
    /// rear-left, rear-right (docs/model.md, Platform, "Terrain").
    pub fn contact_points(&self) -> [(f64, f64); 4] {
        let (f, r, c) = (
            self.front_axle_distance,
            self.rear_axle_distance,
            self.half_width,
        );
        [(f, c), (f, -c), (-r, c), (-r, -c)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_inertias_match_table_1() {
        let p = PlatformParams::default();
        assert!((p.m_t() - 51.52).abs() < 1e-12);
        // 5 + 0.6 + 2.38 · 2 · 2 · (0.365² + 0.387²)
        assert!((p.i_p() - 8.294_102_88).abs() < 1e-12, "{}", p.i_p());
        assert!((p.i_w() - 0.019_193_51).abs() < 1e-12);
    }

    #[test]
    fn validation_names_the_parameter() {
        let p = PlatformParams {
            half_width: -1.0,
            ..Default::default()
        };
        let err = p.validate().unwrap_err();
        assert!(
            matches!(
                err,
                Error::InvalidParameter {
                    name: "half_width",
                    ..
                }
            ),
            "{err}"
        );
        let p = PlatformParams {
            mass: f64::NAN,
            ..Default::default()
        };
        assert!(p.validate().is_err());
    }

    #[test]
    fn sizes_beyond_twelve_orders_of_magnitude_are_named() {
        for wheel_radius in [1e300, 1e7, 1e-7] {
            let p = PlatformParams {
                wheel_radius,
                ..Default::default()
            };
            let Err(err) = crate::Platform::new(p) else {
                panic!("{wheel_radius} accepted");
            };
            assert!(
                matches!(
                    err,
                    Error::InvalidParameter {
                        name: "wheel_radius",
                        ..
                    }
                ),
                "{err}"
            );
            assert!(err.to_string().contains("[1e-6, 1e6]"), "{err}");
        }
        // The ends of the range build: the column checks hold there.
        for wheel_radius in [*PARAMETER_RANGE.start(), *PARAMETER_RANGE.end()] {
            let p = PlatformParams {
                wheel_radius,
                ..Default::default()
            };
            assert!(crate::Platform::new(p).is_ok(), "{wheel_radius}");
        }
    }
}
