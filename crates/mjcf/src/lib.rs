//! A mobman scenario's robot as MJCF, the model format of the MuJoCo physics engine, so that
//! the same robot can be simulated on contact physics (docs/contact.md).
//!
//! [`to_mjcf`] writes the platform on a free joint (m_p, I_z, at its centre of mass), four
//! wheel bodies at mobman's contact points `(a_f, ±c)`, `(−a_r, ±c)` on hinges about their axles
//! (m_k, spin inertia `I_w = ½ m_k r²`, vertical inertia I_zz, a sphere of radius r touching the
//! ground), the arm at its mount (the 5R from its parameters, a URDF arm from its chain: links,
//! inertias, axes, origins, effort limits), one motor per wheel (a side's command `u_i`, half
//! to each of its wheels) and per joint, the terrain's friction as MuJoCo contact parameters
//! ([`Contact`]) and the scenario's initial state as the keyframe `initial`. Names: the body and
//! free joint `platform`, the wheels `wheel_fl`, `wheel_fr`, `wheel_rl`, `wheel_rr` (body, hinge,
//! geom and motor), the floor geom `floor`; the arm's joints and motors keep their names (the
//! 5R's `q1`..`q5`), its bodies their links', and the tool point is a site named after the tip
//! link (`tool` for the 5R).
//!
//! ```
//! use mobman_scenario::Scenario;
//!
//! let xml = mobman_mjcf::to_mjcf(&Scenario::default())?; // REX with the 5R
//! assert!(xml.contains("<body name=\"wheel_fl\" pos=\"0.365 0.387 0\">"));
//! assert!(xml.contains("<joint name=\"q5\" type=\"hinge\" axis=\"1.0 0.0 0.0\"/>"));
//!
//! // A scenario MuJoCo cannot represent is refused by key.
//! let mut slippery = Scenario::default();
//! slippery.terrain.lateral_friction = 0.0;
//! let err = mobman_mjcf::to_mjcf(&slippery).unwrap_err();
//! assert!(err.to_string().starts_with("`terrain.lateral_friction` = 0 cannot be represented"));
//! # Ok::<(), mobman_mjcf::Error>(())
//! ```
#![deny(missing_docs)]

mod arm;
mod contact;
mod error;
mod xml;

use mobman_scenario::Scenario;

pub use contact::{Contact, MAX_TIMESTEP, TIME_CONSTANT};
pub use error::Error;

/// The robot of `scenario` (its `[platform]`, `[arm]`, `[terrain]`, `[initial]` and the step
/// from `sensing.rate`) as an MJCF document. The scenario is checked as `mobman run` checks it;
/// an error names a key that MuJoCo cannot represent (`terrain.patch`, a zero
/// `terrain.lateral_friction`, a wheel too flat to be a body: `platform.wheel_inertia_z`).
pub fn to_mjcf(scenario: &Scenario) -> Result<String, Error> {
    let built = scenario.build()?;
    let contact = Contact::of(scenario, built.total_mass())?;
    let p = &scenario.platform;
    let spin = 0.5 * p.wheel_mass * p.wheel_radius * p.wheel_radius;
    // A body's inertias satisfy I_a + I_b ≥ I_c; the wheel's diameters both have I_zz.
    if 2.0 * p.wheel_inertia_z < spin {
        return Err(Error::NotRepresentable {
            file: None,
            key: "platform.wheel_inertia_z",
            value: p.wheel_inertia_z.to_string(),
            reason: format!(
                "at least ¼ m_k r² = {} kg m² (a thin disc's inertia about a diameter): the \
                 wheel is symmetric about its axle, so I_zz is also its inertia about the other \
                 diameter, and two of them must outweigh the spin inertia ½ m_k r²",
                spin / 2.0
            ),
        });
    }
    let chain = match built.chain() {
        Some(chain) => chain.clone(),
        None => scenario.arm.five_r_chain()?,
    };
    let arm_names = std::iter::once(("link", &chain.base_link))
        .chain(std::iter::once(("link", &chain.tip_link)))
        .chain(
            chain
                .joints
                .iter()
                .flat_map(|j| [("joint", &j.name), ("link", &j.link)]),
        );
    for (element, name) in arm_names {
        if xml::OWN_NAMES.contains(&name.as_str()) {
            return Err(Error::NameClash {
                element: format!("{element} \"{name}\""),
                name: name.clone(),
            });
        }
    }
    Ok(xml::document(scenario, &contact, &chain))
}
