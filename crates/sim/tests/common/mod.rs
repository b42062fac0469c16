//! The paper's setup (docs/model.md, Controllers: Desired motions), shared by tests and benches.

use mobman_controllers::{
    Controller, FactitiousForce, Limits, PlatformTrajectory, Samson, SineArm, SlotineLi,
};
use mobman_dynamics::Robot5R;
use mobman_sim::{Controllers, Initial, References, Simulation, Solver};
use nalgebra::SVector;
use rex_model::Vector5;

/// The paper's simulation: five joints, eight body coordinates.
pub type Paper = Simulation<5, 8>;

/// The paper's robot, gains, arm reference and initial state on `platform`.
pub fn paper(platform: Box<dyn PlatformTrajectory>, solver: Solver) -> Paper {
    let plant = Robot5R::default();
    let c = plant.platform().params().half_width;
    let mut q = SVector::<f64, 8>::zeros();
    q[0] = 0.5;
    q[1] = -0.5;
    let initial = Initial::at_rest(q);
    let duration = 60.0;
    let references = References {
        platform,
        joints: Box::new(SineArm {
            offset: Vector5::new(0.0, 0.5, 0.1, 0.1, 0.3),
            amplitude: Vector5::new(3.0, 0.0, 0.0, 0.0, 0.0),
            frequency: Vector5::new(0.5, 0.0, 0.0, 0.0, 0.0),
        }),
    };
    let laws = Controllers {
        kinematic: Box::new(Samson::new(1.0, 1.0, c).unwrap()),
        arm: Box::new(SlotineLi::new(1.0).unwrap()),
        dynamic: Box::new(FactitiousForce::new(300.0).unwrap()),
    };
    Simulation {
        controller: Controller::new(plant.clone(), references, laws, Limits::default(), duration),
        plant,
        initial,
        duration,
        solver,
        sample_period: 0.01,
        sensing: None,
        advice: Default::default(),
    }
}
