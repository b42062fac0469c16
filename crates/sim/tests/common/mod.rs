//! The paper's setup (spec §8), shared by tests and benches.

use mobman_controllers::{FactitiousForce, PlatformTrajectory, Samson, SineArm, SlotineLi};
use mobman_dynamics::Robot;
use mobman_sim::{Controllers, References, Simulation, Solver, State};
use rex_model::Vector5;

/// The paper's robot, gains, arm reference and initial state on `platform`.
pub fn paper(platform: Box<dyn PlatformTrajectory>, solver: Solver) -> Simulation {
    let plant = Robot::default();
    let c = plant.platform().params().half_width;
    let mut initial = State::zeros();
    initial[0] = 0.5;
    initial[1] = -0.5;
    Simulation {
        references: References {
            platform,
            joints: Box::new(SineArm {
                offset: Vector5::new(0.0, 0.5, 0.1, 0.1, 0.3),
                amplitude: Vector5::new(3.0, 0.0, 0.0, 0.0, 0.0),
                frequency: Vector5::new(0.5, 0.0, 0.0, 0.0, 0.0),
            }),
        },
        controllers: Controllers {
            kinematic: Box::new(Samson::new(1.0, 1.0, c).unwrap()),
            arm: SlotineLi::new(1.0).unwrap(),
            dynamic: Box::new(FactitiousForce::new(300.0).unwrap()),
        },
        plant,
        model: None,
        initial,
        duration: 60.0,
        solver,
        sample_period: 0.01,
        sensing: None,
    }
}
