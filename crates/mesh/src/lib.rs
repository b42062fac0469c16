//! Triangle meshes from the files URDF visuals name: STL (binary and ASCII), Wavefront OBJ (with
//! its `.mtl` colours) and COLLADA (`.dae`, with its materials' diffuse colours, node transforms,
//! `<unit>` and `<up_axis>`), read into one [`TriMesh`]: indexed triangles with a unit normal
//! per vertex, in groups of one colour, in the file's frame and metres.
//!
//! The reader is for drawing: what a viewer needs (positions, normals, colours) is kept;
//! textures, animations and skins are not read. A file that cannot be read, or that uses what is
//! not read in a way that changes the shape (a `<tristrips>` element, say), is an [`Error`]
//! naming the file and what is wrong, so that a caller can fall back to another drawing.
//!
//! ```
//! // One triangle, as an ASCII STL file.
//! let stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
//!            vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("t.stl");
//! std::fs::write(&path, stl)?;
//! let mesh = mobman_mesh::read(&path)?;
//! assert_eq!(mesh.triangles, [[0, 1, 2]]);
//! assert_eq!(mesh.normals[0], [0.0, 0.0, 1.0]);
//! assert_eq!(mesh.groups[0].color, None); // STL has no colour: the URDF's applies
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod dae;
mod obj;
mod stl;
mod xml;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use nalgebra::Vector3;

/// A triangle mesh: vertices with unit normals, triangles indexing them, and groups of
/// consecutive triangles sharing one colour.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions \[m\], in the file's frame.
    pub positions: Vec<[f32; 3]>,
    /// A unit normal per vertex.
    pub normals: Vec<[f32; 3]>,
    /// Vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Consecutive ranges of `triangles`, covering them all in order.
    pub groups: Vec<Group>,
}

/// Triangles `start..start + count` of a mesh and their colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// First triangle.
    pub start: usize,
    /// Number of triangles.
    pub count: usize,
    /// The file's colour, RGBA in 0..=1 as written (sRGB, as three.js reads it); `None` where
    /// the file gives none (STL, an OBJ face without a material, a textured material).
    pub color: Option<[f32; 4]>,
}

/// Why a mesh file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file could not be opened or read.
    #[error("cannot read mesh file {}: {io}", .file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// The operating system's reason, in the message (not a `source`: a chain printer,
        /// anyhow's `{:#}`, would say it twice).
        io: std::io::Error,
    },
    /// The file's name does not end in a format this crate reads.
    #[error(
        "mesh file {}: not a format that is read; allowed: .stl (binary or ASCII), .obj, .dae \
         (COLLADA)",
        .file.display()
    )]
    Format {
        /// The file.
        file: PathBuf,
    },
    /// The file's content is not what its format allows, or uses what is not read.
    #[error("mesh file {}: {message}", .file.display())]
    Invalid {
        /// The file.
        file: PathBuf,
        /// What is wrong, and where if known.
        message: String,
    },
}

/// Reads the mesh file `path`, its format told by its extension (`.stl`, `.obj`, `.dae`, in any
/// case).
pub fn read(path: &Path) -> Result<TriMesh, Error> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let bytes = || {
        std::fs::read(path).map_err(|io| Error::Read {
            file: path.to_path_buf(),
            io,
        })
    };
    let invalid = |message: String| Error::Invalid {
        file: path.to_path_buf(),
        message,
    };
    let text = |bytes: Vec<u8>| {
        String::from_utf8(bytes).map_err(|e| invalid(format!("not UTF-8 text: {e}")))
    };
    let mesh = match extension.as_deref() {
        Some("stl") => stl::parse(&bytes()?),
        Some("obj") => obj::parse(&text(bytes()?)?, path),
        Some("dae") => dae::parse(&text(bytes()?)?),
        _ => {
            return Err(Error::Format {
                file: path.to_path_buf(),
            });
        }
    }
    .map_err(invalid)?;
    if mesh.triangles.is_empty() {
        return Err(invalid("it has no triangles".into()));
    }
    Ok(mesh)
}

impl TriMesh {
    /// The smallest box `(min, max)` holding every vertex; `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), p| {
            (
                std::array::from_fn(|a| lo[a].min(p[a])),
                std::array::from_fn(|a| hi[a].max(p[a])),
            )
        }))
    }
}

/// Builds a [`TriMesh`] from polygons, sharing a vertex between polygons that give it the same
/// position and normal.
#[derive(Default)]
pub(crate) struct Builder {
    mesh: TriMesh,
    shared: HashMap<[u32; 6], u32>,
}

impl Builder {
    /// Starts a group of colour `color` (merged into the previous group if the colour is the same).
    pub(crate) fn group(&mut self, color: Option<[f32; 4]>) {
        let start = self.mesh.triangles.len();
        match self.mesh.groups.last_mut() {
            // An empty group takes the new colour instead.
            Some(g) if g.count == 0 => g.color = color,
            Some(g) if g.color == color => {}
            _ => self.mesh.groups.push(Group {
                start,
                count: 0,
                color,
            }),
        }
    }

    /// Adds a polygon of `corners` (position, normal if the file gives one), fanned into
    /// triangles; a corner without a normal gets the polygon's. Polygons whose corners are not
    /// finite are an error; degenerate ones (no area) are left out.
    pub(crate) fn polygon(
        &mut self,
        corners: &[([f32; 3], Option<[f32; 3]>)],
    ) -> Result<(), String> {
        if corners.len() < 3 {
            return Err(format!(
                "a polygon has {} corners; at least 3 are needed",
                corners.len()
            ));
        }
        if corners
            .iter()
            .any(|(p, n)| !p.iter().chain(n.iter().flatten()).all(|v| v.is_finite()))
        {
            return Err("a vertex or normal is not a finite number".into());
        }
        if self.mesh.groups.is_empty() {
            self.group(None);
        }
        let a = Vector3::from(corners[0].0);
        for k in 1..corners.len() - 1 {
            let (b, c) = (Vector3::from(corners[k].0), Vector3::from(corners[k + 1].0));
            let Some(face) = unit((b - a).cross(&(c - a)).into()) else {
                continue;
            };
            let mut index = [0; 3];
            for (slot, &(p, n)) in index
                .iter_mut()
                .zip([&corners[0], &corners[k], &corners[k + 1]])
            {
                let n = n.and_then(unit).unwrap_or(face);
                *slot = self.vertex(p, n);
            }
            self.mesh.triangles.push(index);
            if let Some(g) = self.mesh.groups.last_mut() {
                g.count += 1;
            }
        }
        Ok(())
    }

    fn vertex(&mut self, p: [f32; 3], n: [f32; 3]) -> u32 {
        // +0.0 and -0.0 are one position.
        let key = [p[0], p[1], p[2], n[0], n[1], n[2]].map(|v| (v + 0.0).to_bits());
        let mesh = &mut self.mesh;
        *self.shared.entry(key).or_insert_with(|| {
            mesh.positions.push(p);
            mesh.normals.push(n);
            (mesh.positions.len() - 1) as u32
        })
    }

    pub(crate) fn finish(mut self) -> TriMesh {
        self.mesh.groups.retain(|g| g.count > 0);
        self.mesh
    }
}

/// `v / |v|`, or `None` for a zero (or not finite) vector.
fn unit(v: [f32; 3]) -> Option<[f32; 3]> {
    let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (norm > 0.0 && norm.is_finite()).then(|| v.map(|c| c / norm))
}

/// The numbers of whitespace-separated `text`, or an error naming `what`.
pub(crate) fn numbers(text: &str, what: &str) -> Result<Vec<f32>, String> {
    tokens(text, what, "a number")
}

/// The whitespace-separated tokens of `text` as `T`s, or an error naming `what` and saying
/// what a token must be (`kind`: `a number`, `an index`).
pub(crate) fn tokens<T: FromStr>(text: &str, what: &str, kind: &str) -> Result<Vec<T>, String> {
    text.split_ascii_whitespace()
        .map(|t| {
            t.parse()
                .map_err(|_| format!("{what}: `{t}` is not {kind}"))
        })
        .collect()
}
