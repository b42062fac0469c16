//! The MJCF text: the platform on a free joint, its four wheels on hinges, the arm, the motors
//! and the initial state (docs/contact.md, The robot).

use std::fmt::Write as _;

use mobman_scenario::Scenario;
use mobman_scenario::mobman_urdf::{Chain, Inertia, JointKind};
use nalgebra::{Isometry3, Vector3};

use crate::arm::{Group, groups};
use crate::contact::Contact;

/// `writeln!` into the document, a `String`, which takes any text.
macro_rules! out {
    ($w:expr, $($arg:tt)*) => {
        writeln!($w, $($arg)*).expect("a String takes any text")
    };
}

/// The wheels in mobman's contact-point order (docs/model.md, Platform: 1 front-left,
/// 2 front-right, 3 rear-left, 4 rear-right): name, front (true) or rear, left (true) or right.
pub(crate) const WHEELS: [(&str, bool, bool); 4] = [
    ("wheel_fl", true, true),
    ("wheel_fr", true, false),
    ("wheel_rl", false, true),
    ("wheel_rr", false, false),
];

/// The names the export gives its own elements; the arm's may not take them.
pub(crate) const OWN_NAMES: [&str; 6] = [
    "platform", "floor", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr",
];

/// A number as MJCF reads it back exactly (Rust's shortest round-trip form, with an exponent
/// for very small or large magnitudes).
fn n(x: f64) -> String {
    format!("{x:?}")
}

fn v3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", n(v.x), n(v.y), n(v.z))
}

/// `pos` and `quat` (w x y z) of a frame, leaving out what is the identity.
fn placement(pose: &Isometry3<f64>) -> String {
    let mut out = String::new();
    let t = pose.translation.vector;
    if t != Vector3::zeros() {
        write!(out, " pos=\"{}\"", v3(&t)).unwrap();
    }
    let q = pose.rotation.quaternion();
    if pose.rotation != nalgebra::UnitQuaternion::identity() {
        write!(out, " quat=\"{} {} {} {}\"", n(q.w), n(q.i), n(q.j), n(q.k)).unwrap();
    }
    out
}

/// Text for an attribute value.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `<inertial>` of a body given about its frame's origin: the centre of mass and the inertia
/// about it (`I_c = I_O − m (|c|² 1 − c cᵀ)`, parallel axes); `None` without mass or inertia.
fn inertial(body: &Inertia) -> Option<String> {
    if *body == Inertia::ZERO {
        return None;
    }
    let c = body.centre_of_mass().unwrap_or_else(Vector3::zeros);
    let shift = nalgebra::Matrix3::identity() * c.norm_squared() - c * c.transpose();
    let i = body.rotational - shift * body.mass;
    let i = (i + i.transpose()) / 2.0;
    // MuJoCo requires `pos`, even at the origin.
    let pos = format!(" pos=\"{}\"", v3(&c));
    let diagonal = i[(0, 1)] == 0.0 && i[(0, 2)] == 0.0 && i[(1, 2)] == 0.0;
    let inertia = if diagonal {
        format!(
            "diaginertia=\"{} {} {}\"",
            n(i[(0, 0)]),
            n(i[(1, 1)]),
            n(i[(2, 2)])
        )
    } else {
        format!(
            "fullinertia=\"{} {} {} {} {} {}\"",
            n(i[(0, 0)]),
            n(i[(1, 1)]),
            n(i[(2, 2)]),
            n(i[(0, 1)]),
            n(i[(0, 2)]),
            n(i[(1, 2)])
        )
    };
    Some(format!(
        "<inertial{pos} mass=\"{}\" {inertia}/>",
        n(body.mass)
    ))
}

/// The whole document.
pub(crate) fn document(scenario: &Scenario, contact: &Contact, chain: &Chain) -> String {
    let p = &scenario.platform;
    let r = p.wheel_radius;
    let mut w = String::new();
    let name = escape(&scenario.name);
    out!(
        w,
        "<!-- The robot of mobman scenario \"{name}\" for MuJoCo, written by `mobman mjcf` \
         (Scenario.to_mjcf() in Python); docs/contact.md gives the mapping and its reasons. -->"
    );
    out!(w, "<mujoco model=\"{name}\">");
    // Every inertia is given; thin rods have none about their axis and a massless body may be
    // left between joints, which MuJoCo refuses in a moving body: the bounds lift them to 1e-12.
    out!(
        w,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" boundmass=\"1e-12\" boundinertia=\"1e-12\"/>"
    );
    out!(
        w,
        "  <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"implicitfast\" cone=\"elliptic\"/>",
        n(contact.timestep),
        n(-contact.gravity)
    );
    let surface = format!(
        "contype=\"1\" conaffinity=\"1\" condim=\"{}\" friction=\"{} {} {}\" solref=\"{} {}\" solimp=\"{}\" group=\"0\"",
        contact.condim,
        n(contact.sliding),
        n(contact.torsional),
        n(contact.rolling),
        n(contact.solref[0]),
        n(contact.solref[1]),
        contact.solimp.map(n).join(" ")
    );
    out!(w, "  <default>");
    out!(
        w,
        "    <geom contype=\"0\" conaffinity=\"0\" group=\"1\" rgba=\"0.6 0.6 0.7 1\"/>"
    );
    out!(w, "  </default>");
    out!(w, "  <worldbody>");
    out!(
        w,
        "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" {surface} rgba=\"0.8 0.8 0.8 1\"/>"
    );
    let [x0, y0, theta0] = scenario.initial.pose;
    // The platform frame's origin (the centre of mass) at the wheels' axle height.
    out!(
        w,
        "    <body name=\"platform\" pos=\"{} {} {}\" quat=\"{} 0 0 {}\">",
        n(x0),
        n(y0),
        n(r),
        n((theta0 / 2.0).cos()),
        n((theta0 / 2.0).sin())
    );
    out!(w, "      <freejoint name=\"platform\"/>");
    let [ix, iy] = platform_roll_pitch(scenario);
    out!(
        w,
        "      <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
        n(p.mass),
        n(ix),
        n(iy),
        n(p.inertia_z)
    );
    let (af, ar, c) = (p.front_axle_distance, p.rear_axle_distance, p.half_width);
    out!(
        w,
        "      <geom type=\"box\" pos=\"{} 0 0\" size=\"{} {} {}\"/>",
        n((af - ar) / 2.0),
        n((af + ar) / 2.0),
        n((c - r).max(c / 2.0)),
        n(r / 2.0)
    );
    // Wheel: spin inertia I_w = ½ m_k r² about the axle (y), I_zz about the vertical and, by
    // the wheel's symmetry about its axle, about the other diameter (x) too.
    let spin = 0.5 * p.wheel_mass * r * r;
    for (wheel, front, left) in WHEELS {
        let xw = if front { af } else { -ar };
        let yw = if left { c } else { -c };
        out!(
            w,
            "      <body name=\"{wheel}\" pos=\"{} {} 0\">",
            n(xw),
            n(yw)
        );
        let friction = if front {
            contact.wheel_friction.0
        } else {
            contact.wheel_friction.1
        };
        out!(
            w,
            "        <joint name=\"{wheel}\" type=\"hinge\" axis=\"0 1 0\" frictionloss=\"{}\"/>",
            n(friction)
        );
        out!(
            w,
            "        <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
            n(p.wheel_mass),
            n(p.wheel_inertia_z),
            n(spin),
            n(p.wheel_inertia_z)
        );
        out!(
            w,
            "        <geom name=\"{wheel}\" type=\"sphere\" size=\"{}\" {surface} rgba=\"0.2 0.2 0.2 1\"/>",
            n(r)
        );
        out!(w, "      </body>");
    }
    if let Some(inertial) = inertial(&chain.platform_body) {
        // The links that ride on the platform (base_link and what is fixed to it).
        out!(w, "      <body name=\"{}\">", escape(&chain.base_link));
        out!(w, "        {inertial}");
        out!(w, "      </body>");
    }
    arm(&mut w, chain);
    out!(w, "    </body>");
    out!(w, "  </worldbody>");
    actuators(&mut w, chain);
    // The scenario's initial state, all at rest: platform (x, y, z, quaternion), the four
    // wheels, the joints.
    let mut qpos = vec![
        x0,
        y0,
        r,
        (theta0 / 2.0).cos(),
        0.0,
        0.0,
        (theta0 / 2.0).sin(),
    ];
    qpos.extend([0.0; 4]);
    // Validated: an arm that needs `initial.arm` has it (only the 5R may leave it out, and its
    // default is filled in when the file is read).
    qpos.extend(scenario.initial.arm.iter().flatten());
    out!(w, "  <keyframe>");
    out!(
        w,
        "    <key name=\"initial\" qpos=\"{}\"/>",
        qpos.into_iter().map(n).collect::<Vec<_>>().join(" ")
    );
    out!(w, "  </keyframe>");
    out!(w, "</mujoco>");
    w
}

/// The platform's roll and pitch inertias \[kg m²\], which mobman's planar model never uses: a
/// uniform box over the wheels' footprint (a_f + a_r long, 2c wide, a wheel's diameter 2r tall)
/// scaled to the given yaw inertia I_z, so that they are a real body's (the triangle
/// inequalities hold) with the platform's proportions.
pub(crate) fn platform_roll_pitch(scenario: &Scenario) -> [f64; 2] {
    let p = &scenario.platform;
    let (l, b, h) = (
        p.front_axle_distance + p.rear_axle_distance,
        2.0 * p.half_width,
        2.0 * p.wheel_radius,
    );
    let scale = p.inertia_z / (l * l + b * b);
    [scale * (b * b + h * h), scale * (l * l + h * h)]
}

/// The arm's bodies, nested under the platform.
fn arm(w: &mut String, chain: &Chain) {
    let groups = groups(chain);
    let mut indent = String::from("      ");
    for (k, group) in groups.iter().enumerate() {
        let Group { origin, joints } = group;
        let last = group.last();
        out!(
            w,
            "{indent}<body name=\"{}\"{}>",
            escape(&last.link),
            placement(origin)
        );
        indent.push_str("  ");
        for joint in joints {
            let kind = match joint.kind {
                JointKind::Revolute | JointKind::Continuous => "hinge",
                JointKind::Prismatic => "slide",
            };
            out!(
                w,
                "{indent}<joint name=\"{}\" type=\"{kind}\" axis=\"{}\"/>",
                escape(&joint.name),
                v3(&joint.axis)
            );
        }
        if let Some(inertial) = inertial(&last.body) {
            out!(w, "{indent}{inertial}");
        }
        // A capsule to the next body (or the tool point), to be seen only.
        let next = groups.get(k + 1).map_or(chain.tip.translation.vector, |g| {
            g.origin.translation.vector
        });
        if next.norm() > 1e-9 {
            out!(
                w,
                "{indent}<geom type=\"capsule\" fromto=\"0 0 0 {}\" size=\"0.02\"/>",
                v3(&next)
            );
        }
    }
    out!(
        w,
        "{indent}<site name=\"{}\"{}/>",
        escape(&chain.tip_link),
        placement(&chain.tip)
    );
    for _ in &groups {
        indent.truncate(indent.len() - 2);
        out!(w, "{indent}</body>");
    }
}

/// One motor per wheel and per joint. A wheel's control is its side's command u_i (u1 left,
/// u2 right) and its gear ½ hands half of it to the wheel; a joint's motor has gear 1 and, for
/// a URDF joint with an effort limit, that limit as its control range.
fn actuators(w: &mut String, chain: &Chain) {
    out!(w, "  <actuator>");
    for (wheel, _, _) in WHEELS {
        out!(
            w,
            "    <motor name=\"{wheel}\" joint=\"{wheel}\" gear=\"0.5\" ctrllimited=\"false\"/>"
        );
    }
    for joint in &chain.joints {
        let name = escape(&joint.name);
        let range = match joint.effort {
            Some(e) => format!("ctrllimited=\"true\" ctrlrange=\"{} {}\"", n(-e), n(e)),
            None => "ctrllimited=\"false\"".into(),
        };
        out!(
            w,
            "    <motor name=\"{name}\" joint=\"{name}\" gear=\"1\" {range}/>"
        );
    }
    out!(w, "  </actuator>");
}
