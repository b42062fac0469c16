//! `animation.gif`: the run seen from above, for READMEs and slides: the desired path, the
//! travelled path up to the frame's time, the platform's outline with its wheels, and the arm's
//! projection on the ground (its link frames' origins and the tool point, from the arm trait);
//! a URDF arm's visuals are drawn as their outlines from above (the convex hull of a shape's or
//! a mesh's projected points), higher ones over lower ones, instead of their links' sticks.

use std::path::Path;

use anyhow::Context;
use mobman_scenario::Built;
use nalgebra::Vector3;
use plotters::prelude::*;

use super::visuals::{self, Visuals};
use crate::atomic::write_atomic_via_path;
use crate::frames::{Rows, spread};
use crate::plot::{FONT, register_embedded_font};

/// The file name in a run directory.
pub const FILE: &str = "animation.gif";
/// Width and height in pixels.
const SIZE: u32 = 320;
/// At most this many frames, spread evenly over the run.
const FRAMES: usize = 48;
/// Time between frames; a GIF stores hundredths of a second, so a frame shows 0.13 s and 48
/// frames play in 6.24 s.
const DELAY_MS: u32 = 125;

/// The sample of each frame: evenly spaced over `n` samples, the first and the last included.
pub fn frame_samples(n: usize) -> Vec<usize> {
    match n {
        0 => Vec::new(),
        1 => vec![0],
        _ => {
            let frames = FRAMES.min(n);
            (0..frames).map(|k| spread(k, n, frames)).collect()
        }
    }
}

/// `p` in the platform frame to the world's ground plane at pose `(x, y, θ)`.
fn world((x, y, theta): (f64, f64, f64), p: (f64, f64)) -> (f64, f64) {
    let (sin, cos) = theta.sin_cos();
    (x + cos * p.0 - sin * p.1, y + sin * p.0 + cos * p.1)
}

/// A rectangle centred at `c` with half sides `h` in the platform frame, as world corners.
fn rectangle(pose: (f64, f64, f64), c: (f64, f64), h: (f64, f64)) -> Vec<(f64, f64)> {
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|(sx, sy)| world(pose, (c.0 + sx * h.0, c.1 + sy * h.1)))
        .collect()
}

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
fn hull(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let turn = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(2 * points.len());
    for pass in [
        &points[..],
        &points.iter().rev().copied().collect::<Vec<_>>()[..],
    ] {
        let floor = out.len();
        for &p in pass {
            while out.len() >= floor + 2 && turn(out[out.len() - 2], out[out.len() - 1], p) <= 0.0 {
                out.pop();
            }
            out.push(p);
        }
        out.pop();
    }
    out
}

/// A polygon on the ground, in world coordinates.
type Outline = Vec<(f64, f64)>;

/// Each visual's outline from above in the world at pose `pose` with the arm's link `frames`,
/// with its colour and height (the mean z of its points), lowest first.
fn outlines(
    visuals: &Visuals,
    pose: (f64, f64, f64),
    frames: &[nalgebra::Isometry3<f64>],
) -> Vec<(Outline, RGBColor)> {
    let mut out: Vec<(f64, Outline, RGBColor)> = visuals
        .parts
        .iter()
        .map(|part| {
            let (points, radius) = visuals::outline(visuals, part);
            let placed: Vec<_> = points.iter().map(|p| frames[part.link] * p).collect();
            let height = placed.iter().map(|p| p.z).sum::<f64>() / placed.len().max(1) as f64;
            let mut ground = Vec::new();
            for p in &placed {
                if radius > 0.0 {
                    ground.extend((0..24).map(|k| {
                        let a = std::f64::consts::TAU * f64::from(k) / 24.0;
                        (p.x + radius * a.cos(), p.y + radius * a.sin())
                    }));
                } else {
                    ground.push((p.x, p.y));
                }
            }
            let ground = ground.into_iter().map(|p| world(pose, p)).collect();
            let [r, g, b, _] = visuals::color(visuals, part).unwrap_or([0.53, 0.56, 0.59, 1.0]);
            let byte = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
            (height, hull(ground), RGBColor(byte(r), byte(g), byte(b)))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.into_iter().map(|(_, h, c)| (h, c)).collect()
}

/// Writes `dir/animation.gif` of the run `built` whose samples are `rows`, a URDF arm with
/// its `visuals` if it has them.
pub fn write(
    dir: &Path,
    name: &str,
    built: &Built,
    visuals: Option<&Visuals>,
    rows: &Rows,
) -> anyhow::Result<()> {
    register_embedded_font()?;
    let l = rows.columns();
    let [t, x, y, theta, x_d, y_d] =
        [l.t(), l.x(), l.y(), l.theta(), l.x_d(), l.y_d()].map(|k| rows.signal(k));
    let p = built.platform();

    // A square view over both paths and the arm's reach around them.
    let lo_hi = |a: &[f64], b: &[f64]| {
        a.iter()
            .chain(b)
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            })
    };
    let ((x0, x1), (y0, y1)) = (lo_hi(&x, &x_d), lo_hi(&y, &y_d));
    let (x0, x1, y0, y1) = if x0 <= x1 && y0 <= y1 {
        (x0, x1, y0, y1)
    } else {
        (-1.0, 1.0, -1.0, 1.0)
    };
    let half = 0.5 * (x1 - x0).max(y1 - y0) + 2.5;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (xr, yr) = (cx - half..cx + half, cy - half..cy + half);

    let path = dir.join(FILE);
    write_atomic_via_path(&path, |tmp| {
        let root = BitMapBackend::gif(tmp, (SIZE, SIZE), DELAY_MS)?.into_drawing_area();
        let desired: Vec<(f64, f64)> = x_d.iter().copied().zip(y_d.iter().copied()).collect();
        let travelled: Vec<(f64, f64)> = x.iter().copied().zip(y.iter().copied()).collect();
        for i in frame_samples(t.len()) {
            root.fill(&WHITE)?;
            let mut chart = ChartBuilder::on(&root)
                .margin(4)
                .build_cartesian_2d(xr.clone(), yr.clone())?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .disable_y_mesh()
                .x_labels(0)
                .y_labels(0)
                .draw()?;
            let area = chart.plotting_area();
            area.draw(&PathElement::new(desired.clone(), RGBColor(44, 123, 229)))?;
            let orange = RGBColor(232, 89, 12).stroke_width(2);
            area.draw(&PathElement::new(travelled[..=i].to_vec(), orange))?;
            let pose = (x[i], y[i], theta[i]);
            let (front, rear, c, r) = (
                p.front_axle_distance,
                p.rear_axle_distance,
                p.half_width,
                p.wheel_radius,
            );
            let body = rectangle(
                pose,
                (0.5 * (front - rear), 0.0),
                (0.5 * (front + rear + r), c),
            );
            area.draw(&Polygon::new(
                body,
                RGBColor(92, 102, 112).mix(0.8).filled(),
            ))?;
            for (wx, wy) in [(front, c), (front, -c), (-rear, c), (-rear, -c)] {
                let wheel = rectangle(pose, (wx, wy), (r, 0.3 * r));
                area.draw(&Polygon::new(wheel, BLACK.filled()))?;
            }
            let nose = world(pose, (front + 0.5 * r, 0.0));
            area.draw(&Circle::new(nose, 3, RGBColor(250, 176, 5).filled()))?;
            // The arm's projection: its frames' origins and the tool point.
            let row = rows.iter().nth(i).expect("a frame is a sample");
            let joints: Vec<f64> = (1..=l.joints()).map(|j| row[l.q(j)]).collect();
            let frames = built.link_frames(&joints);
            let mut points: Vec<Vector3<f64>> =
                frames.iter().map(|f| f.translation.vector).collect();
            points.push(built.tool_point(&joints));
            let projected: Vec<(f64, f64)> =
                points.iter().map(|v| world(pose, (v.x, v.y))).collect();
            let red = RGBColor(201, 42, 42).stroke_width(3);
            match visuals {
                None => area.draw(&PathElement::new(projected.clone(), red))?,
                Some(v) => {
                    // Sticks for the links without visuals, under the visuals' outlines.
                    for k in (0..frames.len()).filter(|&k| v.parts.iter().all(|p| p.link != k)) {
                        area.draw(&PathElement::new(projected[k..k + 2].to_vec(), red))?;
                    }
                    for (outline, colour) in outlines(v, pose, &frames) {
                        area.draw(&Polygon::new(outline.clone(), colour.mix(0.75).filled()))?;
                        let mut closed = outline;
                        closed.extend(closed.first().copied());
                        area.draw(&PathElement::new(closed, BLACK.mix(0.6)))?;
                    }
                }
            }
            if let Some(&tool) = projected.last() {
                area.draw(&Circle::new(tool, 4, RGBColor(47, 158, 68).filled()))?;
            }
            root.draw(&Text::new(
                format!("{name}   t = {:.1} s", t[i]),
                (10, 8),
                (FONT, 16),
            ))?;
            root.present()?;
        }
        Ok(())
    })
    .with_context(|| format!("cannot write {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_cover_the_run_from_first_to_last_sample() {
        assert!(frame_samples(0).is_empty());
        assert_eq!(frame_samples(1), [0]);
        assert_eq!(frame_samples(3), [0, 1, 2]);
        let f = frame_samples(6001);
        assert_eq!(f.len(), FRAMES);
        assert_eq!((f[0], f[FRAMES - 1]), (0, 6000));
        assert!(f.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn the_hull_keeps_the_corners_only() {
        let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let mut points = square.to_vec();
        points.extend([(0.5, 0.5), (0.5, 0.0), (0.2, 0.7), (1.0, 1.0)]);
        assert_eq!(hull(points), square);
        assert_eq!(hull(vec![(1.0, 2.0), (1.0, 2.0)]), [(1.0, 2.0)]);
    }

    #[test]
    fn the_platform_frame_turns_with_the_heading() {
        let (a, b) = world((1.0, 2.0, std::f64::consts::FRAC_PI_2), (1.0, 0.0));
        assert!((a - 1.0).abs() < 1e-12 && (b - 3.0).abs() < 1e-12);
    }
}
