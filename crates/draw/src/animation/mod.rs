//! `animation.html`: the run in 3D, one self-contained file that opens from disk with no
//! network. The viewer (three.js and our `assets/viewer/src/viewer.js`, bundled by
//! `assets/viewer/build.sh` and committed, so the Rust build needs no Node) and the run's scene
//! are inlined into `assets/viewer/template.html`.
//!
//! The scene holds, per frame (at most `[output] animation_frames` samples, evenly spread: a long
//! run's page stays small), the platform pose, the wheel angles, the arm's link frames and
//! the tool point in the platform frame, all computed in Rust from the arm trait; the viewer
//! places them and draws cylinders between consecutive frames plus each link's primitive
//! visuals (boxes, cylinders, capsules, spheres), for any number of joints. A URDF arm's `<visual>` elements, meshes
//! included, are drawn instead of the cylinders of their links.

mod gif;
mod scene;
mod visuals;

use std::io::{self, Write};
use std::path::Path;

use mobman_scenario::{Built, Scenario};
use nalgebra::UnitQuaternion;
use serde::Serialize;

use crate::atomic::write_atomic;
use crate::frames::Drawn;
use scene::{ArmDrawing, Origin, Shape, Visual};

/// The file name of the animation in a run directory.
pub const FILE: &str = "animation.html";

/// The files [`write()`] writes: the page and the top-view GIF.
pub const FILES: [&str; 2] = [FILE, gif::FILE];

const TEMPLATE: &str = include_str!("../../assets/viewer/template.html");
const VIEWER: &str = include_str!("../../assets/viewer/dist/viewer.js");

/// How the scenario's arm is drawn: the 5R's gripper box on its last frame, centred half its
/// length along the last link (its far end is the tool point), and cylinders a little thinner
/// than the box. An arm from a URDF file has cylinders here; its `<visual>` elements come from
/// [`visuals::load`].
fn drawing(scenario: &Scenario) -> ArmDrawing {
    if scenario.arm.urdf.is_some() {
        return ArmDrawing {
            visuals: Vec::new(),
            radius: 0.03,
        };
    }
    let [bx, by, bz] = scenario.arm.gripper_box;
    ArmDrawing {
        visuals: vec![Visual {
            link: 4,
            shape: Shape::Box { size: [bx, by, bz] },
            origin: Origin::new([bx / 2.0, 0.0, 0.0], UnitQuaternion::identity()),
            color: None,
        }],
        radius: (0.25 * by.min(bz)).clamp(0.005, 0.05),
    }
}

/// Escapes text for an HTML element's content.
fn escape_html(text: &str) -> String {
    // `&` first, so that the entities added after are not escaped again.
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A writer that passes JSON on with every `<` written as `\u003c`, which means the same in a
/// JSON string (the only place a `<` can be): inside `<script>`, "</script" would end the
/// element.
struct ScriptSafe<W>(W);

impl<W: Write> Write for ScriptSafe<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let mut rest = buf;
        while let Some(i) = rest.iter().position(|&b| b == b'<') {
            self.0.write_all(&rest[..i])?;
            self.0.write_all(b"\\u003c")?;
            rest = &rest[i + 1..];
        }
        self.0.write_all(rest)?;
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.0.flush()
    }
}

/// Writes the page for scenario `title` showing `scene` to `out`, the scene serialized
/// straight into it.
fn write_page(out: &mut dyn Write, title: &str, scene: &impl Serialize) -> anyhow::Result<()> {
    // One pass over the template: a placeholder's text inside the data is not replaced again.
    let mut rest = TEMPLATE;
    while let Some(start) = rest.find("__") {
        out.write_all(&rest.as_bytes()[..start])?;
        let after = &rest[start..];
        let len = if after.starts_with("__TITLE__") {
            out.write_all(escape_html(title).as_bytes())?;
            "__TITLE__".len()
        } else if after.starts_with("__DATA__") {
            serde_json::to_writer(ScriptSafe(&mut *out), scene)?;
            "__DATA__".len()
        } else if after.starts_with("__VIEWER__") {
            out.write_all(VIEWER.as_bytes())?;
            "__VIEWER__".len()
        } else {
            out.write_all(b"__")?;
            2
        };
        rest = &after[len..];
    }
    out.write_all(rest.as_bytes())?;
    Ok(())
}

/// Writes `dir/animation.html` and `dir/animation.gif` of `scenario`, built as `built`, from
/// its drawn samples `drawn`, of a run that diverged at `diverged_at` if it did (the time is
/// marked on the slider).
pub fn write(
    dir: &Path,
    scenario: &Scenario,
    built: &Built,
    drawn: &Drawn,
    diverged_at: Option<f64>,
) -> anyhow::Result<()> {
    anyhow::ensure!(
        drawn.rows.columns().same_signals(&built.layout()),
        "the samples drawn are not laid out as the run's"
    );
    // Warnings go to stderr even with --quiet: the page shows less than the URDF says.
    let visuals = visuals::load(built.chain(), &scenario.arm.package_dirs, &mut |w| {
        eprintln!("warning: {w}")
    });
    let drawing = drawing(scenario);
    let scene = scene::scene(
        &scenario.name,
        built,
        &drawing,
        visuals.as_ref(),
        drawn,
        diverged_at,
    )?;
    write_atomic(&dir.join(FILE), |out| {
        write_page(out, &scenario.name, &scene)
    })?;
    gif::write(dir, &scenario.name, built, visuals.as_ref(), &drawn.rows)
}

/// The number of samples the scenario's animation and plots draw at most
/// (`[output] animation_frames`, checked when the scenario was read).
pub fn frame_count(scenario: &Scenario) -> usize {
    usize::try_from(scenario.output.animation_frames).unwrap_or(usize::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_inlines_data_that_cannot_end_its_script() {
        let scene = serde_json::json!({"name": "</script><b>", "x": [1.0]});
        let mut page = Vec::new();
        write_page(&mut page, "a<b & \"c\"", &scene).unwrap();
        let page = String::from_utf8(page).unwrap();
        assert!(page.contains("<title>mobman: a&lt;b &amp; &quot;c&quot;</title>"));
        let data_start = page.find("id=\"mobman-data\"").unwrap();
        let data = &page[data_start..];
        let data = &data[data.find('>').unwrap() + 1..data.find("</script>").unwrap()];
        let back: serde_json::Value = serde_json::from_str(data).unwrap();
        assert_eq!(back, scene);
        // The template's placeholders are all filled, and only once.
        for placeholder in ["__TITLE__", "__DATA__", "__VIEWER__"] {
            assert!(!page.contains(placeholder), "{placeholder}");
        }
        assert_eq!(page.matches("<script").count(), 2);
    }

    #[test]
    fn the_bundle_is_safe_inside_a_script_element() {
        assert!(!VIEWER.to_ascii_lowercase().contains("</script"));
        // three.js's MIT licence travels with it.
        assert!(VIEWER.starts_with("/* mobman viewer, bundling three.js"));
        assert!(VIEWER.contains("Permission is hereby granted, free of charge"));
    }
}
