//! Forward kinematics of the link frames (docs/model.md, The arm), for drawing the arm and for its tool point.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::ArmParams;

/// The frames of the five bodies that the joints `q1..q5` turn, in the platform frame.
///
/// Frame `k` sits at joint `k` and is turned by joints `1..=k`; in the zero configuration all
/// are parallel to the platform frame. Frame 1 (at the mount) carries the vertical rod along
/// its z axis, frames 2 and 3 the rods along their x axes, frame 4 is the massless wrist and
/// frame 5 the gripper box, which extends from its origin to `(b_x, 0, 0)`. Joints 2, 3 and 4
/// pitch about their local −y axis, so positive angles raise the arm; joint 5 rolls about x.
/// The same chain as the one `derive/derive.py` differentiates; the tests check that the two
/// agree through the mass matrix.
pub fn link_frames(p: &ArmParams, joints: &[f64; 5]) -> [Isometry3<f64>; 5] {
    let [q1, q2, q3, q4, q5] = *joints;
    let [l1, l2, l3, _] = p.link_lengths;
    // A rotation about −y by `angle` is one about +y by −angle.
    let pitch = |x: f64, z: f64, angle: f64| {
        Isometry3::from_parts(
            Translation3::new(x, 0.0, z),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -angle),
        )
    };
    let f1 = Isometry3::from_parts(
        Translation3::from(Vector3::from(p.mount)),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q1),
    );
    let f2 = f1 * pitch(0.0, l1, q2);
    let f3 = f2 * pitch(l2, 0.0, q3);
    let f4 = f3 * pitch(l3, 0.0, q4);
    let f5 = f4 * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), q5);
    [f1, f2, f3, f4, f5]
}

/// The tool point, the far end `(b_x, 0, 0)` of the gripper box, in the platform frame.
pub fn tool_point(p: &ArmParams, joints: &[f64; 5]) -> Vector3<f64> {
    let gripper = link_frames(p, joints)[4];
    (gripper * Point3::new(p.gripper_box[0], 0.0, 0.0)).coords
}

#[cfg(test)]
mod tests {
    use std::f64::consts::FRAC_PI_2;

    use super::*;

    fn assert_close(a: Vector3<f64>, b: [f64; 3]) {
        let err = (a - Vector3::from(b)).amax();
        assert!(err < 1e-15, "{a:?} vs {b:?}");
    }

    fn origins(p: &ArmParams, joints: &[f64; 5]) -> [Vector3<f64>; 5] {
        link_frames(p, joints).map(|f| f.translation.vector)
    }

    #[test]
    fn stretched_out_default_arm_lies_along_x_at_the_height_l1() {
        let p = ArmParams::default();
        let o = origins(&p, &[0.0; 5]);
        let expected = [
            [0.0; 3],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [1.5, 0.0, 1.0],
            [1.5, 0.0, 1.0],
        ];
        for (o, e) in o.into_iter().zip(expected) {
            assert_close(o, e);
        }
        for f in link_frames(&p, &[0.0; 5]) {
            assert_eq!(f.rotation, UnitQuaternion::identity());
        }
        assert_close(tool_point(&p, &[0.0; 5]), [2.0, 0.0, 1.0]);
    }

    #[test]
    fn joint_1_at_a_right_angle_points_the_arm_along_y() {
        let p = ArmParams::default();
        assert_close(
            tool_point(&p, &[FRAC_PI_2, 0.0, 0.0, 0.0, 0.0]),
            [0.0, 2.0, 1.0],
        );
    }

    #[test]
    fn positive_pitch_raises_the_arm() {
        let p = ArmParams::default();
        // Joint 2 upright: everything above joint 2, l2 + l3 + b_x = 2 higher.
        assert_close(
            tool_point(&p, &[0.0, FRAC_PI_2, 0.0, 0.0, 0.0]),
            [0.0, 0.0, 3.0],
        );
        // Joint 3 upright: link 3 and the gripper rise above joint 3 at (1, 0, 1).
        assert_close(
            tool_point(&p, &[0.0, 0.0, FRAC_PI_2, 0.0, 0.0]),
            [1.0, 0.0, 2.0],
        );
        // Wrist pitched down: the gripper hangs below joint 4 at (1.5, 0, 1).
        assert_close(
            tool_point(&p, &[0.0, 0.0, 0.0, -FRAC_PI_2, 0.0]),
            [1.5, 0.0, 0.5],
        );
    }

    #[test]
    fn roll_turns_the_gripper_about_its_own_axis() {
        let p = ArmParams::default();
        let frames = link_frames(&p, &[0.0, 0.0, 0.0, 0.0, FRAC_PI_2]);
        assert_close(
            tool_point(&p, &[0.0, 0.0, 0.0, 0.0, FRAC_PI_2]),
            [2.0, 0.0, 1.0],
        );
        // The gripper's y axis now points up.
        assert_close(frames[4] * Vector3::y(), [0.0, 0.0, 1.0]);
    }

    #[test]
    fn the_mount_offsets_every_frame() {
        let p = ArmParams {
            mount: [0.2, -0.1, 0.3],
            ..ArmParams::default()
        };
        let joints = [0.4, -0.3, 0.7, 0.2, 1.1];
        let base = origins(&ArmParams::default(), &joints);
        for (o, b) in origins(&p, &joints).into_iter().zip(base) {
            assert_close(o - b, p.mount);
        }
    }
}
