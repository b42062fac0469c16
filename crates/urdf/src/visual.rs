//! The links' `<visual>` elements, placed on the chain's bodies: what a viewer draws instead of
//! sticks between joint frames. Meshes are named here, not read: [`resolve_mesh`] finds their
//! files, and a viewer reads them.

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde::Serialize;

use crate::Error;
use crate::chain::pose;
use crate::tree::{Tree, finite};

/// A link's `<visual>`, placed on the rigid body it rides on.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkVisual {
    /// The URDF link it belongs to.
    pub link: String,
    /// The body it moves with: `Some(k)` the k-th movable joint's (the arm's link frame k + 1
    /// of [`mobman_dynamics::Arm::link_frames`]), `None` the platform's.
    pub body: Option<usize>,
    /// The shape's frame in the body's frame (the platform frame for `None`).
    pub origin: Isometry3<f64>,
    /// The shape.
    pub geometry: Geometry,
    /// RGBA in 0..=1 (sRGB, as RViz shows it), from the `<material>`'s `<color>` or the
    /// robot-level material it names; `None` without a colour (a mesh's own colours apply,
    /// else a default).
    pub color: Option<[f64; 4]>,
}

/// A visual's shape, as URDF gives it, centred on its origin (a mesh: in its file's frame).
/// A mesh is named by `M`: its file name as written in the URDF file, or, once a viewer has
/// read it, the viewer's reference to it ([`Geometry::with_mesh`]). It serializes as a viewer
/// reads it: `{"shape": "box", "size": [...]}`, `{"shape": "mesh", "mesh": ..., "scale": ...}`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum Geometry<M = String> {
    /// Sides along x, y, z \[m\].
    Box {
        /// Sides \[m\].
        size: [f64; 3],
    },
    /// Along the origin's z axis.
    Cylinder {
        /// Radius \[m\].
        radius: f64,
        /// Length \[m\].
        length: f64,
    },
    /// A cylinder along z with hemispherical ends (URDF 1.1 `<capsule>`).
    Capsule {
        /// Radius \[m\].
        radius: f64,
        /// Length of the cylindrical part \[m\].
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius \[m\].
        radius: f64,
    },
    /// A mesh, scaled along its x, y, z.
    Mesh {
        /// The file name as written (`package://NAME/...`, `file://...`, or a path relative to
        /// the URDF file: see [`resolve_mesh`]), or a viewer's reference to the mesh read.
        mesh: M,
        /// Scale factors (1 where not given).
        scale: [f64; 3],
    },
}

impl<M> Geometry<M> {
    /// The same shape with its mesh, if it is one, named `mesh` instead (the primitives are
    /// kept as they are).
    pub fn with_mesh<T>(self, mesh: T) -> Geometry<T> {
        match self {
            Geometry::Box { size } => Geometry::Box { size },
            Geometry::Cylinder { radius, length } => Geometry::Cylinder { radius, length },
            Geometry::Capsule { radius, length } => Geometry::Capsule { radius, length },
            Geometry::Sphere { radius } => Geometry::Sphere { radius },
            Geometry::Mesh { scale, .. } => Geometry::Mesh { mesh, scale },
        }
    }
}

impl Tree<'_> {
    /// Every link's visuals, placed by `owner` (the body each link rides on) and `frame` (its
    /// frame in that body's frame).
    pub(crate) fn visuals(
        &self,
        owner: &[Option<usize>],
        frame: &[Isometry3<f64>],
    ) -> Result<Vec<LinkVisual>, Error> {
        let mut out = Vec::new();
        for (l, link) in self.robot.links.iter().enumerate() {
            for (k, visual) in link.visual.iter().enumerate() {
                let element = || format!("link \"{}\" <visual> {}", link.name, k + 1);
                let invalid = |message: String| Error::invalid(self.file, element(), message);
                let o = &visual.origin;
                if !(finite(&o.xyz.0) && finite(&o.rpy.0)) {
                    return Err(invalid("its <origin> must have finite xyz and rpy".into()));
                }
                let sizes = |what: &str, values: &[f64]| {
                    if values.iter().all(|v| v.is_finite() && *v >= 0.0) {
                        Ok(())
                    } else {
                        Err(invalid(format!(
                            "<{what}> {values:?} is not allowed: sizes must be finite numbers >= 0"
                        )))
                    }
                };
                use urdf_rs::Geometry as G;
                let geometry = match &visual.geometry {
                    G::Box { size } => {
                        sizes("box", &size.0)?;
                        Geometry::Box { size: size.0 }
                    }
                    &G::Cylinder { radius, length } => {
                        sizes("cylinder", &[radius, length])?;
                        Geometry::Cylinder { radius, length }
                    }
                    &G::Capsule { radius, length } => {
                        sizes("capsule", &[radius, length])?;
                        Geometry::Capsule { radius, length }
                    }
                    &G::Sphere { radius } => {
                        sizes("sphere", &[radius])?;
                        Geometry::Sphere { radius }
                    }
                    G::Mesh { filename, scale } => {
                        let scale = scale.map_or([1.0; 3], |s| s.0);
                        if !finite(&scale) {
                            return Err(invalid(format!(
                                "<mesh scale> {scale:?} is not allowed: it must be finite"
                            )));
                        }
                        Geometry::Mesh {
                            mesh: filename.clone(),
                            scale,
                        }
                    }
                };
                out.push(LinkVisual {
                    link: link.name.clone(),
                    body: owner[l],
                    origin: frame[l] * pose(o.xyz.0, o.rpy.0),
                    geometry,
                    color: self.color(visual.material.as_ref()).map_err(invalid)?,
                });
            }
        }
        Ok(out)
    }

    /// The colour of a visual's material: its own `<color>`, else the robot-level material's of
    /// the same name (urdfdom's rule; a name defined nowhere is an error there too).
    fn color(&self, material: Option<&urdf_rs::Material>) -> Result<Option<[f64; 4]>, String> {
        let Some(material) = material else {
            return Ok(None);
        };
        let materials = &self.robot.materials;
        let rgba = match (&material.color, &material.texture) {
            (Some(c), _) => Some(c.rgba.0),
            (None, Some(_)) => None,
            (None, None) => match materials.iter().find(|m| m.name == material.name) {
                Some(m) => m.color.as_ref().map(|c| c.rgba.0),
                None => {
                    let mut names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
                    names.sort_unstable();
                    return Err(format!(
                        "<material name=\"{}\"> has no <color> or <texture> and is not defined at the robot's level (defined there: {})",
                        material.name,
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    ));
                }
            },
        };
        match rgba {
            Some(c) if !c.iter().all(|v| (0.0..=1.0).contains(v)) => Err(format!(
                "<material name=\"{}\"> <color rgba> {c:?} is not allowed: four numbers in 0 to 1",
                material.name
            )),
            other => Ok(other),
        }
    }
}

/// The file of a mesh's `filename` in the URDF file `urdf`: `package://NAME/REST` is
/// `DIR/NAME/REST` for the first of `package_dirs` that has it (or `DIR/REST` if DIR itself is
/// named NAME), ROS's convention for the folders of `ROS_PACKAGE_PATH`; `file://PATH` is PATH;
/// any other name is a path, relative to the URDF file's folder. The error says where a package
/// was looked for.
pub fn resolve_mesh(
    filename: &str,
    urdf: &Path,
    package_dirs: &[PathBuf],
) -> Result<PathBuf, String> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (name, path) = rest.split_once('/').unwrap_or((rest, ""));
        for dir in package_dirs {
            let inside = dir.join(name).join(path);
            if inside.exists() {
                return Ok(inside);
            }
            if dir.file_name().is_some_and(|n| n == name) && dir.join(path).exists() {
                return Ok(dir.join(path));
            }
        }
        let looked: Vec<String> = package_dirs
            .iter()
            .map(|d| d.display().to_string())
            .collect();
        return Err(format!(
            "{filename}: no folder `{name}` with `{path}` in the package folders ({}); name the folder holding package `{name}` in `[arm] package_dirs` or ROS_PACKAGE_PATH",
            if looked.is_empty() {
                "none given".to_string()
            } else {
                looked.join(", ")
            }
        ));
    }
    let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    Ok(urdf.parent().unwrap_or(Path::new("")).join(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_urls_are_found_in_the_package_folders() {
        let dir = tempfile::tempdir().unwrap();
        let share = dir.path().join("share");
        std::fs::create_dir_all(share.join("pkg/meshes")).unwrap();
        std::fs::write(share.join("pkg/meshes/a.stl"), "").unwrap();
        let urdf = dir.path().join("robots/arm.urdf");
        let none = dir.path().join("none");
        let found = resolve_mesh(
            "package://pkg/meshes/a.stl",
            &urdf,
            &[none.clone(), share.clone()],
        );
        assert_eq!(found.unwrap(), share.join("pkg/meshes/a.stl"));
        // A folder that is the package itself.
        let found = resolve_mesh("package://pkg/meshes/a.stl", &urdf, &[share.join("pkg")]);
        assert_eq!(found.unwrap(), share.join("pkg/meshes/a.stl"));
        let e =
            resolve_mesh("package://other/a.stl", &urdf, std::slice::from_ref(&none)).unwrap_err();
        assert!(
            e.contains("package `other`") && e.contains(&none.display().to_string()),
            "{e}"
        );
        assert_eq!(
            resolve_mesh("meshes/b.dae", &urdf, &[]).unwrap(),
            dir.path().join("robots/meshes/b.dae")
        );
        assert_eq!(
            resolve_mesh("file:///x/c.obj", &urdf, &[]).unwrap(),
            Path::new("/x/c.obj")
        );
    }
}
