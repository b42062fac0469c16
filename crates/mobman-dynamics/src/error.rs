//! Errors of the assembled model.

/// What can go wrong when building the parts of a [`crate::Robot`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An arm parameter is not finite or outside its physical range.
    #[error("arm: `{name}[{index}]` = {value} is not allowed: it must be {allowed}")]
    InvalidArmParameter {
        /// The parameter's name, as in the scenario file (`link_masses`, ...).
        name: &'static str,
        /// The index in that array, from 0.
        index: usize,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

#[cfg(test)]
mod tests {
    use crate::Arm5R;
    use arm5r_model::ArmParams;

    #[test]
    fn an_invalid_arm_parameter_names_its_key_value_and_range() {
        let mut params = ArmParams::default();
        params.link_masses[2] = -1.5;
        let Err(e) = Arm5R::new(params) else {
            panic!("a negative mass is refused")
        };
        assert_eq!(
            e.to_string(),
            "arm: `link_masses[2]` = -1.5 is not allowed: it must be a finite number > 0"
        );
        params = ArmParams::default();
        params.mount[1] = f64::NAN;
        let Err(e) = Arm5R::new(params) else {
            panic!("a NaN mount is refused")
        };
        assert_eq!(
            e.to_string(),
            "arm: `mount[1]` = NaN is not allowed: it must be a finite number"
        );
    }
}
