//! The scene of `animation.html` as JSON: what the viewer draws at every frame (a drawn sample,
//! [`crate::frames`]), computed here from the run's samples and the robot, so that the viewer
//! needs no model of its own.

use anyhow::bail;
use mobman_scenario::Built;
use mobman_scenario::mobman_urdf::Geometry;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

use super::visuals::Visuals;
use crate::frames::Drawn;

/// A primitive shape fixed to one link's frame, as URDF `<visual>` elements give them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Visual {
    /// Index of the link frame (in [`mobman_dynamics::Arm::link_frames`]) the shape moves with.
    pub link: usize,
    /// The shape and its size.
    #[serde(flatten)]
    pub shape: Shape,
    /// The shape's pose in the link's frame.
    pub origin: Origin,
    /// RGBA in 0..=1, sRGB (a URDF material's); `None`: the viewer's default, or a mesh's own
    /// colours.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<[f64; 4]>,
}

/// A shape as the page draws it: a URDF visual's geometry, a mesh named by its index in the
/// scene's `visuals.meshes`.
pub type Shape = Geometry<usize>;

/// A pose: translation and rotation as a unit quaternion `[x, y, z, w]` (three.js's order).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Origin {
    /// Translation \[m\].
    pub xyz: [f64; 3],
    /// Rotation `[x, y, z, w]`.
    pub quat: [f64; 4],
}

impl Origin {
    /// The pose with translation `xyz` and rotation `rotation`.
    pub fn new(xyz: [f64; 3], rotation: UnitQuaternion<f64>) -> Self {
        let q = rotation.quaternion();
        Self {
            xyz,
            quat: [q.i, q.j, q.k, q.w],
        }
    }

    /// The pose as an isometry.
    pub fn isometry(&self) -> nalgebra::Isometry3<f64> {
        let [x, y, z, w] = self.quat;
        nalgebra::Isometry3::from_parts(
            Vector3::from(self.xyz).into(),
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(w, x, y, z)),
        )
    }
}

/// How an arm is drawn besides the cylinders between its frames: its visuals and the
/// cylinders' radius.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmDrawing {
    /// Primitive shapes on the links.
    pub visuals: Vec<Visual>,
    /// Radius of the cylinders between consecutive link frames \[m\].
    pub radius: f64,
}

/// Visual-only numbers are rounded to a micrometre (or 1e-6 of a unit quaternion) to keep the
/// file small; what the tests compare (times, platform pose, tool point) is written exactly.
fn visual(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// Numbers shown as text, rounded to 6 significant digits: an error decaying like exp(−λt)
/// keeps its magnitude (the overlay prints 3).
fn shown(v: f64) -> f64 {
    if v.is_finite() {
        format!("{v:.5e}").parse().unwrap_or(v)
    } else {
        v
    }
}

/// A planar path: positions and headings, one per frame.
#[derive(Serialize)]
struct Path2 {
    x: Vec<f64>,
    y: Vec<f64>,
    theta: Vec<f64>,
}

/// A path in space, one point per frame.
#[derive(Serialize)]
struct Path3 {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

/// The platform's size, as the viewer draws it \[m\].
#[derive(Serialize)]
struct PlatformSize {
    wheel_radius: f64,
    half_width: f64,
    front_axle_distance: f64,
    rear_axle_distance: f64,
}

/// The wheel angles, one per frame \[rad\].
#[derive(Serialize)]
struct Wheels {
    phi1: Vec<f64>,
    phi2: Vec<f64>,
}

/// The arm at every frame: `links` frames of 7 numbers each (position, quaternion `[x, y, z,
/// w]`) per frame, in the platform frame; the tool point; how it is drawn.
#[derive(Serialize)]
struct ArmScene<'a> {
    links: usize,
    frames: Vec<f64>,
    tool: Path3,
    visuals: &'a [Visual],
    radius: f64,
}

/// The numbers the overlay prints, one per frame.
#[derive(Serialize)]
struct Overlay {
    position_error: Vec<f64>,
    heading_error: Vec<f64>,
    joint_error: Vec<f64>,
    u1: Vec<f64>,
    u2: Vec<f64>,
}

/// A time marked on the slider.
#[derive(Serialize)]
struct Mark {
    t: f64,
    label: String,
}

/// What the viewer draws, written straight into the page as JSON.
#[derive(Serialize)]
pub struct Scene<'a> {
    version: u32,
    name: &'a str,
    /// The time of every frame.
    t: Vec<f64>,
    platform: PlatformSize,
    platform_path: Path2,
    wheels: Wheels,
    desired: Path2,
    tool_path: Path3,
    arm: ArmScene<'a>,
    overlay: Overlay,
    marks: Vec<Mark>,
    /// A URDF arm's visuals; absent without them.
    #[serde(skip_serializing_if = "Option::is_none")]
    visuals: Option<&'a Visuals>,
}

/// The scene of scenario `name` built as `built`, whose drawn samples are `drawn`, with the arm drawn as `drawing` says and, for a URDF arm, its
/// `visuals` (the scene's `visuals` key, absent without them); a run that diverged at
/// `diverged_at` has that time marked (at its last sample if the time is later).
pub fn scene<'a>(
    name: &'a str,
    built: &Built,
    drawing: &'a ArmDrawing,
    visuals: Option<&'a Visuals>,
    drawn: &Drawn,
    diverged_at: Option<f64>,
) -> anyhow::Result<Scene<'a>> {
    let rows = &drawn.rows;
    let c = rows.columns();
    // The entry `k` of every row, rounded as `round` says.
    let signal = |k: usize, round: fn(f64) -> f64| -> Vec<f64> {
        rows.iter().map(|row| round(row[k])).collect()
    };
    let t = rows.signal(c.t());
    let n = t.len();
    let links = built.link_frames(&vec![0.0; c.joints()]).len();
    let parts = visuals.map(|v| v.parts.as_slice()).unwrap_or_default();
    for v in drawing.visuals.iter().chain(parts) {
        if v.link >= links {
            bail!(
                "a visual is on link {} but the arm has {links} link frames",
                v.link
            );
        }
    }
    let mut frames = Vec::with_capacity(7 * links * n);
    let mut tool: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut q = vec![0.0; c.joints()];
    for row in rows.iter() {
        for (i, q) in q.iter_mut().enumerate() {
            *q = row[c.q(i + 1)];
        }
        let f = built.link_frames(&q);
        debug_assert_eq!(f.len(), links);
        for frame in &f {
            let p = frame.translation.vector;
            let r = frame.rotation.quaternion();
            frames.extend([p.x, p.y, p.z, r.i, r.j, r.k, r.w].map(visual));
        }
        let p: Vector3<f64> = built.tool_point(&q);
        for (axis, v) in tool.iter_mut().zip(p.iter()) {
            axis.push(*v);
        }
    }

    let position_error: Vec<f64> = rows
        .iter()
        .map(|row| shown(row[c.x_e()].hypot(row[c.y_e()])))
        .collect();
    let joint_error: Vec<f64> = rows
        .iter()
        .map(|row| {
            let e = (1..=c.joints()).map(|i| row[c.e_q(i)] * row[c.e_q(i)]);
            shown(e.sum::<f64>().sqrt())
        })
        .collect();
    let last = t.last().copied().unwrap_or(0.0);
    let corners = drawn.corners.iter().map(|&t| Mark {
        t,
        label: "corner".into(),
    });
    let divergence = diverged_at.map(|t_d| {
        // The slider ends at the last sample; a later divergence is marked there.
        let label = if t_d > last {
            format!("diverged at t = {t_d} s, after this sample")
        } else {
            "diverged".to_string()
        };
        Mark {
            t: t_d.min(last),
            label,
        }
    });
    let p = built.platform();
    let [tool_x, tool_y, tool_z] = tool;
    let path = |[x, y, theta]: [usize; 3], round: fn(f64) -> f64| Path2 {
        x: signal(x, round),
        y: signal(y, round),
        theta: signal(theta, round),
    };
    Ok(Scene {
        version: 1,
        name,
        platform: PlatformSize {
            wheel_radius: p.wheel_radius,
            half_width: p.half_width,
            front_axle_distance: p.front_axle_distance,
            rear_axle_distance: p.rear_axle_distance,
        },
        platform_path: path([c.x(), c.y(), c.theta()], std::convert::identity),
        wheels: Wheels {
            phi1: signal(c.phi(1), visual),
            phi2: signal(c.phi(2), visual),
        },
        desired: path([c.x_d(), c.y_d(), c.theta_d()], visual),
        tool_path: Path3 {
            x: signal(c.tool(), visual),
            y: signal(c.tool() + 1, visual),
            z: signal(c.tool() + 2, visual),
        },
        arm: ArmScene {
            links,
            frames,
            tool: Path3 {
                x: tool_x,
                y: tool_y,
                z: tool_z,
            },
            visuals: &drawing.visuals,
            radius: drawing.radius,
        },
        overlay: Overlay {
            position_error,
            heading_error: signal(c.theta_e(), shown),
            joint_error,
            u1: signal(c.u(1), shown),
            u2: signal(c.u(2), shown),
        },
        marks: corners.chain(divergence).collect(),
        visuals,
        t,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::is_corner;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn corners_are_heading_jumps_not_smooth_turns() {
        // A smooth turn through ±π (no jump), then a quarter turn left at t = 4.
        let theta = [3.0, 3.1, -3.1, -3.05, -3.05 + FRAC_PI_2, -1.45];
        let corners: Vec<usize> = (1..theta.len())
            .filter(|&i| is_corner(theta[i - 1], theta[i]))
            .collect();
        assert_eq!(corners, [4]);
    }

    #[test]
    fn origins_keep_three_js_quaternion_order() {
        let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2);
        let o = Origin::new([1.0, 2.0, 3.0], r);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        for (a, b) in o.quat.iter().zip([0.0, 0.0, h, h]) {
            assert!((a - b).abs() < 1e-15);
        }
    }
}
