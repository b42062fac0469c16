//! The terrain as MuJoCo contact parameters (docs/contact.md gives each choice its reason).

use mobman_scenario::Scenario;

use crate::Error;

/// The longest MuJoCo step \[s\]: the step at which a first MuJoCo model of REX ran this
/// controller, two steps per tick of a 1 kHz controller.
pub const MAX_TIMESTEP: f64 = 5e-4;

/// The contact's time constant \[s\] (`solref[0]`): ten steps of [`MAX_TIMESTEP`], four times
/// stiffer than MuJoCo's default 0.02 s (mobman's ground is rigid), five times MuJoCo's stability
/// floor of two steps.
pub const TIME_CONSTANT: f64 = 5e-3;

/// How the wheels touch the ground in MuJoCo, from `[terrain]` and `[sensing]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// Gravity along −z \[m/s²\] (`terrain.gravity`).
    pub gravity: f64,
    /// MuJoCo's sliding friction, the lateral coefficient f (`terrain.lateral_friction`). MuJoCo's
    /// is isotropic, so it is also the wheel's longitudinal grip (the traction limit f N).
    pub sliding: f64,
    /// MuJoCo's torsional friction: 0 (point contacts, as mobman's; MuJoCo raises it to 1e-5).
    pub torsional: f64,
    /// MuJoCo's rolling friction \[m\], μ r: a rolling resistance force μ N at the contact is
    /// the torque μ N r about the wheel's axle (`terrain.longitudinal_friction`).
    pub rolling: f64,
    /// Contact dimensionality: 6 (normal, two sliding, torsional and two rolling directions),
    /// the only one with rolling friction.
    pub condim: u8,
    /// `solref`: (time constant \[s\], damping ratio) of the contact's spring-damper.
    pub solref: [f64; 2],
    /// `solimp`: MuJoCo's default impedance (0.9 to 0.95 over the first millimetre).
    pub solimp: [f64; 5],
    /// The step \[s\]: the largest ≤ [`MAX_TIMESTEP`] that divides the controller's tick
    /// (`sensing.rate`), so that the held commands change on a step.
    pub timestep: f64,
}

impl Contact {
    /// The contact of `scenario`'s terrain; an error names a key that MuJoCo cannot represent.
    pub fn of(scenario: &Scenario) -> Result<Self, Error> {
        let t = &scenario.terrain;
        if !t.patch.is_empty() {
            return Err(Error::NotRepresentable {
                file: None,
                key: "terrain.patch",
                value: format!("({} patches)", t.patch.len()),
                reason: "no patches: MuJoCo's ground has one friction, and mobman's patches blend \
                         the coefficients felt at the platform's centre of mass, which no \
                         MuJoCo contact does; remove `[[terrain.patch]]`"
                    .into(),
            });
        }
        if !(t.lateral_friction > 0.0) {
            return Err(Error::NotRepresentable {
                file: None,
                key: "terrain.lateral_friction",
                value: t.lateral_friction.to_string(),
                reason: "> 0: MuJoCo's sliding friction is isotropic, so f is also the wheels' \
                         longitudinal grip, and with f = 0 no wheel could drive"
                    .into(),
            });
        }
        let r = scenario.platform.wheel_radius;
        let timestep = match scenario.sensing.rate {
            Some(rate) => {
                let tick = 1.0 / rate;
                // A hair below the ratio so that 1 kHz gives 2 steps, not 3.
                let steps = (tick / MAX_TIMESTEP - 1e-9).ceil().max(1.0);
                tick / steps
            }
            None => MAX_TIMESTEP,
        };
        Ok(Self {
            gravity: t.gravity,
            sliding: t.lateral_friction,
            torsional: 0.0,
            rolling: t.longitudinal_friction * r,
            condim: 6,
            solref: [TIME_CONSTANT, 1.0],
            solimp: [0.9, 0.95, 0.001, 0.5, 2.0],
            timestep,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_1khz_controller_gets_two_steps_a_tick() {
        let mut s = Scenario::default();
        s.sensing.rate = Some(1000.0);
        assert_eq!(Contact::of(&s).unwrap().timestep, 5e-4);
        s.sensing.rate = Some(300.0);
        let dt = Contact::of(&s).unwrap().timestep;
        assert!(dt <= MAX_TIMESTEP && ((1.0 / 300.0) / dt - 7.0).abs() < 1e-12);
        s.sensing.rate = Some(20_000.0);
        assert_eq!(Contact::of(&s).unwrap().timestep, 5e-5);
        s.sensing.rate = None;
        assert_eq!(Contact::of(&s).unwrap().timestep, MAX_TIMESTEP);
    }

    #[test]
    fn rolling_friction_is_mu_r() {
        let s = Scenario::default();
        let c = Contact::of(&s).unwrap();
        assert_eq!(c.rolling, 0.1 * 0.127);
        assert_eq!(c.sliding, 0.5);
    }
}
