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
    /// MuJoCo's rolling friction: 0. mobman's rolling resistance is the wheels' joint friction
    /// instead ([`Contact::wheel_friction`]): MuJoCo's rolling friction shares the elliptic cone
    /// with sliding, and a rolling wheel keeps it at its bound, which leaves the wheel a
    /// longitudinal creep in proportion to its speed (0.29 m/s at 1.08 m/s, measured; docs/contact.md).
    pub rolling: f64,
    /// Contact dimensionality: 3 (normal and two sliding directions): the friction circle of
    /// Coulomb's law, without torsion or rolling.
    pub condim: u8,
    /// The rolling resistance of each wheel as the Coulomb friction of its hinge
    /// (`frictionloss`) \[N m\], front and rear: μ N r with mobman's static normal load N of
    /// that wheel, the torque of mobman's `F_xi = μ N_i s(v_xi)` about the axle.
    pub wheel_friction: (f64, f64),
    /// `solref`: (time constant \[s\], damping ratio) of the contact's spring-damper.
    pub solref: [f64; 2],
    /// `solimp`: MuJoCo's default impedance (0.9 to 0.95 over the first millimetre).
    pub solimp: [f64; 5],
    /// The step \[s\]: the largest ≤ [`MAX_TIMESTEP`] that divides the controller's tick
    /// (`sensing.rate`), so that the held commands change on a step.
    pub timestep: f64,
}

impl Contact {
    /// The contact of `scenario`'s terrain under its robot of `total_mass` \[kg\]
    /// ([`mobman_scenario::Built::total_mass`]); an error names a key that MuJoCo cannot
    /// represent.
    pub fn of(scenario: &Scenario, total_mass: f64) -> Result<Self, Error> {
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
        let (n_front, n_rear) = t.ground().normal_loads(&scenario.platform, total_mass);
        let mu = t.longitudinal_friction;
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
            rolling: 0.0,
            condim: 3,
            wheel_friction: (mu * n_front * r, mu * n_rear * r),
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
        let mass = s.build().unwrap().total_mass();
        s.sensing.rate = Some(1000.0);
        assert_eq!(Contact::of(&s, mass).unwrap().timestep, 5e-4);
        s.sensing.rate = Some(300.0);
        let dt = Contact::of(&s, mass).unwrap().timestep;
        assert!(dt <= MAX_TIMESTEP && ((1.0 / 300.0) / dt - 7.0).abs() < 1e-12);
        s.sensing.rate = Some(20_000.0);
        assert_eq!(Contact::of(&s, mass).unwrap().timestep, 5e-5);
        s.sensing.rate = None;
        assert_eq!(Contact::of(&s, mass).unwrap().timestep, MAX_TIMESTEP);
    }

    #[test]
    fn rolling_resistance_is_mu_n_r_on_each_wheel_hinge() {
        let s = Scenario::default();
        let c = Contact::of(&s, s.build().unwrap().total_mass()).unwrap();
        assert_eq!((c.rolling, c.sliding, c.condim), (0.0, 0.5, 3));
        // REX + 5R: 58.52 kg on four equally loaded wheels (a_f = a_r).
        let n = 58.52 * 9.81 / 4.0;
        assert!((c.wheel_friction.0 - 0.1 * n * 0.127).abs() < 1e-12);
        assert_eq!(c.wheel_friction.0, c.wheel_friction.1);
    }
}
