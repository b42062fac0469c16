//! A URDF arm's `<visual>` elements in `animation.html` and `animation.gif`: meshes found
//! through relative paths, `package_dirs` and `ROS_PACKAGE_PATH`, embedded in the page; a mesh
//! that cannot be found or read is a warning, not a failed run; the UR5 and the Panda of
//! example-robot-data with all their meshes stay under 15 MB.

use std::path::{Path, PathBuf};

use serde_json::Value;

mod common;
use common::{example_robot_data, stderr};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A binary STL file of one triangle.
fn triangle_stl() -> Vec<u8> {
    let mut out = vec![0u8; 80];
    out.extend(1u32.to_le_bytes());
    out.extend([0u8; 12]);
    for v in [[0.0f32, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]] {
        for c in v {
            out.extend(c.to_le_bytes());
        }
    }
    out.extend([0u8; 2]);
    out
}

/// `scenarios/<base>` for one second, its `urdf` replaced by `urdf` and `arm_keys` added, run
/// in `dir` (with `env` set, ROS_PACKAGE_PATH removed unless given): the scene and stderr.
fn run(
    dir: &Path,
    base: &str,
    urdf: Option<&Path>,
    arm_keys: &str,
    env: &[(&str, &Path)],
) -> (Value, String, u64) {
    let mut text = std::fs::read_to_string(repo().join("scenarios").join(base))
        .unwrap()
        .replace("duration = 60.0", "duration = 1.0")
        .replace("urdf = \"../", &format!("urdf = \"{}/", repo().display()));
    if let Some(urdf) = urdf {
        let start = text.find("urdf = \"").unwrap();
        let end = start + text[start..].find('\n').unwrap();
        text.replace_range(
            start..end,
            &format!("urdf = {:?}", urdf.display().to_string()),
        );
    }
    let text = text.replacen("\n[arm]", &format!("\n[arm]\n{arm_keys}\n#"), 1);
    std::fs::write(
        dir.join("s.toml"),
        format!("{text}\n[output]\nsample_period = 0.1\n"),
    )
    .unwrap();
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_mobman"));
    command
        .args(["run", "s.toml", "--out", "res", "--quiet"])
        .current_dir(dir)
        .env_remove("ROS_PACKAGE_PATH");
    for (k, v) in env {
        command.env(k, v);
    }
    let out = command.output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let page_path = dir.join("res/animation.html");
    let page = std::fs::read_to_string(&page_path).unwrap();
    let open = r#"<script id="mobman-data" type="application/json">"#;
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    let gif = std::fs::read(dir.join("res/animation.gif")).unwrap();
    assert!(gif.starts_with(b"GIF89a"));
    (
        serde_json::from_str(&page[start..end]).unwrap(),
        stderr(&out),
        std::fs::metadata(&page_path).unwrap().len(),
    )
}

/// The UR5's file with its visual meshes replaced: base by a relative STL path, shoulder by a
/// package that is nowhere, upper arm by a file that is not STL, forearm by `package://mine/`
/// (in `share/mine`), the rest by cylinders; a material on the forearm.
fn edited_ur5(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir.join("robot/meshes")).unwrap();
    std::fs::create_dir_all(dir.join("share/mine")).unwrap();
    std::fs::write(dir.join("robot/meshes/base.stl"), triangle_stl()).unwrap();
    std::fs::write(dir.join("robot/meshes/bad.stl"), "solid? no").unwrap();
    std::fs::write(dir.join("share/mine/forearm.stl"), triangle_stl()).unwrap();
    let mesh = |part: &str| {
        format!(
            r#"<mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/{part}.dae"/>"#
        )
    };
    let mut text = std::fs::read_to_string(repo().join("robots/ur5.urdf"))
        .unwrap()
        .replace(&mesh("base"), r#"<mesh filename="meshes/base.stl" scale="2 2 2"/>"#)
        .replace(&mesh("shoulder"), r#"<mesh filename="package://nowhere/shoulder.dae"/>"#)
        .replace(&mesh("upperarm"), r#"<mesh filename="meshes/bad.stl"/>"#)
        .replace(
            &format!("{}\n      </geometry>", mesh("forearm")),
            "<mesh filename=\"package://mine/forearm.stl\"/>\n      </geometry>\n      <material name=\"orange\"><color rgba=\"1 0.5 0 1\"/></material>",
        );
    for part in ["wrist1", "wrist2", "wrist3"] {
        text = text.replace(&mesh(part), r#"<cylinder radius="0.04" length="0.1"/>"#);
    }
    let path = dir.join("robot/ur5.urdf");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn meshes_are_found_embedded_and_unreadable_ones_are_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = edited_ur5(dir.path());
    let share = dir.path().join("share");
    let (scene, err, _) = run(
        dir.path(),
        "ur5-circle.toml",
        Some(&urdf),
        "",
        &[("ROS_PACKAGE_PATH", &share)],
    );
    // Two warnings, each naming the file, the link and what happens; the run goes on.
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning:")).collect();
    assert_eq!(warnings.len(), 2, "{err}");
    assert!(
        warnings[0].contains("link \"shoulder_link\"") && warnings[0].contains("package `nowhere`"),
        "{err}"
    );
    assert!(
        warnings[1].contains("link \"upper_arm_link\"")
            && warnings[1].contains("bad.stl")
            && warnings[1].contains("drawn as a stick"),
        "{err}"
    );
    let parts = scene["visuals"]["parts"].as_array().unwrap();
    let links: Vec<u64> = parts.iter().map(|p| p["link"].as_u64().unwrap()).collect();
    // base_link on the mount (frame 0), forearm on body 3 (frame 3), the wrists' cylinders.
    assert_eq!(links, [0, 3, 4, 5, 6]);
    assert_eq!(parts[0]["shape"], "mesh");
    assert_eq!(common::numbers(&parts[0]["scale"]), [2.0; 3]);
    assert_eq!(common::numbers(&parts[1]["color"]), [1.0, 0.5, 0.0, 1.0]);
    assert_eq!(parts[4]["shape"], "cylinder");
    // The two STL files are one triangle each: 3 vertices of 3 int16 (18 bytes, 24 in base64).
    let meshes = scene["visuals"]["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 2);
    assert_eq!(meshes[0]["positions"].as_str().unwrap().len(), 24);
    assert_eq!(meshes[0]["groups"], serde_json::json!([[0, 1, null]]));

    // Without ROS_PACKAGE_PATH, `[arm] package_dirs` finds the forearm's package.
    let again = tempfile::tempdir().unwrap();
    let keys = format!("package_dirs = [{:?}]", share.display().to_string());
    let (scene, err, _) = run(again.path(), "ur5-circle.toml", Some(&urdf), &keys, &[]);
    assert_eq!(
        err.lines().filter(|l| l.starts_with("warning:")).count(),
        2,
        "{err}"
    );
    assert_eq!(scene["visuals"]["meshes"].as_array().unwrap().len(), 2);
}

/// The 5R's scene has no `visuals`; a UR5 whose meshes are nowhere keeps its sticks, with one
/// warning per mesh.
#[test]
fn without_visuals_the_scene_is_as_before() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, err, _) = run(dir.path(), "paper-circle.toml", None, "", &[]);
    assert!(scene.get("visuals").is_none());
    assert!(err.is_empty(), "{err}");
    let (scene, err, _) = run(dir.path(), "ur5-circle.toml", None, "", &[]);
    assert!(scene.get("visuals").is_none());
    assert_eq!(
        err.lines().filter(|l| l.starts_with("warning:")).count(),
        7,
        "{err}"
    );
}

/// The UR5 (7 COLLADA meshes) and the Panda (10 files, its two fingers sharing one) of
/// example-robot-data: every mesh embedded, no warning, the page under 15 MB.
#[test]
fn the_ur5_and_the_panda_come_with_all_their_meshes() {
    let Some(data) = example_robot_data() else {
        return;
    };
    let keys = format!("package_dirs = [{:?}]", data.display().to_string());
    for (base, meshes, parts) in [("ur5-circle.toml", 7, 7), ("panda-square.toml", 10, 11)] {
        let dir = tempfile::tempdir().unwrap();
        let (scene, err, size) = run(dir.path(), base, None, &keys, &[]);
        assert!(err.is_empty(), "{base}: {err}");
        assert_eq!(
            scene["visuals"]["meshes"].as_array().unwrap().len(),
            meshes,
            "{base}"
        );
        assert_eq!(
            scene["visuals"]["parts"].as_array().unwrap().len(),
            parts,
            "{base}"
        );
        assert!(size < 15_000_000, "{base}: {size} bytes");
    }
}
