//! The UR5's and the Panda's visual meshes of the `example-robot-data` package (COLLADA
//! exported by Blender), and its UR5 collision meshes (binary STL), when the package is there:
//! `MOBMAN_EXAMPLE_ROBOT_DATA` names a folder holding `example-robot-data` (with pip, its
//! `cmeel.prefix/share`). CI installs it and sets MOBMAN_MESH_TEST=required, so that a missing
//! package fails there; elsewhere the test is skipped with a message.

use std::path::PathBuf;

fn robots() -> Option<PathBuf> {
    let dir = std::env::var_os("MOBMAN_EXAMPLE_ROBOT_DATA")
        .map(|d| PathBuf::from(d).join("example-robot-data/robots"))
        .filter(|d| d.is_dir());
    if dir.is_none() {
        let required = std::env::var("MOBMAN_MESH_TEST").is_ok_and(|v| v == "required");
        assert!(
            !required,
            "MOBMAN_EXAMPLE_ROBOT_DATA names no folder holding example-robot-data/robots"
        );
        eprintln!(
            "skipped: MOBMAN_EXAMPLE_ROBOT_DATA names no folder holding example-robot-data/robots (MOBMAN_MESH_TEST=required makes this fail)"
        );
    }
    dir
}

/// Every mesh reads, with unit normals, indices in range, groups covering the triangles, and
/// the size its file says (the `count` attributes of its `<triangles>`).
#[test]
fn the_ur5_and_panda_meshes_read() {
    let Some(robots) = robots() else { return };
    let mut read = 0;
    for folder in [
        "ur_description/meshes/ur5/visual",
        "ur_description/meshes/ur5/collision",
        "panda_description/meshes/visual",
    ] {
        for entry in std::fs::read_dir(robots.join(folder)).unwrap() {
            let path = entry.unwrap().path();
            let mesh = mobman_mesh::read(&path).unwrap_or_else(|e| panic!("{e}"));
            let n = mesh.positions.len() as u32;
            assert!(mesh.triangles.iter().flatten().all(|&i| i < n));
            for v in &mesh.normals {
                let norm = v.iter().map(|c| c * c).sum::<f32>().sqrt();
                assert!((norm - 1.0).abs() < 1e-4, "{}: {v:?}", path.display());
            }
            let covered: usize = mesh.groups.iter().map(|g| g.count).sum();
            assert_eq!(covered, mesh.triangles.len());
            if path.extension().is_some_and(|e| e == "dae") {
                let text = std::fs::read_to_string(&path).unwrap();
                let declared: usize = text
                    .split("<triangles ")
                    .skip(1)
                    .map(|t| {
                        let c = &t[t.find("count=\"").unwrap() + 7..];
                        c[..c.find('"').unwrap()].parse::<usize>().unwrap()
                    })
                    .sum();
                // Degenerate triangles (no area) are left out.
                let kept = mesh.triangles.len();
                assert!(
                    kept <= declared && kept * 100 >= declared * 99,
                    "{}: {kept} of {declared}",
                    path.display()
                );
                assert!(
                    mesh.groups.iter().all(|g| g.color.is_some()),
                    "{}",
                    path.display()
                );
            }
            // A UR5 or Panda part is tens of centimetres, in metres.
            let (lo, hi) = mesh.bounds().unwrap();
            let size = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f32::max);
            assert!(size > 0.03 && size < 1.0, "{}: {size}", path.display());
            read += 1;
        }
    }
    assert_eq!(read, 7 + 7 + 10);
}
