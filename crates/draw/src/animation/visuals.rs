//! A URDF arm's `<visual>` elements for the page and the GIF: primitive shapes and meshes on
//! the arm's link frames, the meshes read here (STL, OBJ, COLLADA; `mobman-mesh`) and embedded in
//! the page as base64 arrays, so that it stays one file that needs no network.
//!
//! What cannot be drawn is not a failed run: a mesh file that cannot be found or read is a
//! warning and its link keeps the stick between its frames; meshes past the page's budget
//! ([`BUDGET`]) are drawn as their bounding boxes, with a warning saying so.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use mobman_mesh::TriMesh;
use mobman_scenario::mobman_urdf::{Chain, Geometry, resolve_mesh};
use nalgebra::{Isometry3, Point3, Vector3};
use serde::Serialize;

use super::scene::{Origin, Shape, Visual};

/// The most bytes of mesh data (base64) one page embeds, so that a UR5 or a Panda with its
/// meshes stays well under 15 MB (docs/performance.md gives their sizes).
pub const BUDGET: usize = 12_000_000;

/// The visuals of a URDF arm: shapes on link frames and the meshes they use.
#[derive(Debug, Default, Serialize)]
pub struct Visuals {
    /// Every shape drawn, on the index of its link frame.
    pub parts: Vec<Visual>,
    /// The meshes, which [`Shape::Mesh`] parts index.
    pub meshes: Vec<Mesh>,
    /// For the GIF, each mesh's vertices \[m\] (unscaled, in the mesh file's frame), one per
    /// centimetre cell.
    #[serde(skip)]
    pub points: Vec<Vec<Point3<f64>>>,
}

/// A mesh as the viewer reads it: little-endian arrays in base64.
#[derive(Debug, Serialize)]
pub struct Mesh {
    /// `i16` x, y, z per vertex: the position is `centre + half * v / 32767` (a UR5 link's
    /// vertices to a few micrometres, in half the bytes of `f32`).
    pub positions: String,
    /// The centre of the box around the vertices \[m\].
    pub centre: [f64; 3],
    /// Half the box's longest side \[m\] (1 for a mesh of one point).
    pub half: f64,
    /// `i8` x, y, z per vertex: the unit normal times 127.
    pub normals: String,
    /// Three indices per triangle: `u16` if `wide` is false, else `u32`.
    pub indices: String,
    /// Whether the indices are `u32`.
    pub wide: bool,
    /// `[first triangle, triangles, colour or null]`: a null colour takes the visual's.
    pub groups: Vec<(usize, usize, Option<[f32; 4]>)>,
}

/// Base64 (RFC 4648, with padding) of `bytes`.
fn base64(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(DIGITS[(n >> (18 - 6 * k)) as usize & 63] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

impl Mesh {
    /// The page's form of `mesh`: positions to `i16`, normals to `i8`, and the corners that are
    /// then the same vertex (the same position, the same normal) shared, as COLLADA files that give
    /// every corner its own normal (the Panda's) would otherwise triple the vertices.
    fn new(mesh: &TriMesh) -> Self {
        let (lo, hi) = mesh.bounds().unwrap_or_default();
        let centre: [f64; 3] = std::array::from_fn(|a| (f64::from(lo[a]) + f64::from(hi[a])) / 2.0);
        let half = (0..3)
            .map(|a| (f64::from(hi[a]) - f64::from(lo[a])) / 2.0)
            .fold(0.0, f64::max);
        let half = if half > 0.0 { half } else { 1.0 };
        let mut shared: HashMap<([i16; 3], [i8; 3]), u32> = HashMap::new();
        let (mut positions, mut normals) = (Vec::new(), Vec::new());
        let mut index = Vec::with_capacity(mesh.positions.len());
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let p: [i16; 3] = std::array::from_fn(|a| {
                ((f64::from(p[a]) - centre[a]) / half * 32767.0)
                    .round()
                    .clamp(-32767.0, 32767.0) as i16
            });
            let n = n.map(|v| (v * 127.0).round().clamp(-127.0, 127.0) as i8);
            let next = shared.len() as u32;
            let i = *shared.entry((p, n)).or_insert_with(|| {
                positions.extend(p.iter().flat_map(|v| v.to_le_bytes()));
                normals.extend(n.map(|v| v as u8));
                next
            });
            index.push(i);
        }
        let wide = shared.len() > usize::from(u16::MAX);
        let indices: Vec<u8> = mesh
            .triangles
            .iter()
            .flatten()
            .flat_map(|&i| {
                let i = index[i as usize];
                if wide {
                    i.to_le_bytes().to_vec()
                } else {
                    (i as u16).to_le_bytes().to_vec()
                }
            })
            .collect();
        Mesh {
            positions: base64(&positions),
            centre,
            half,
            normals: base64(&normals),
            indices: base64(&indices),
            wide,
            groups: mesh
                .groups
                .iter()
                .map(|g| (g.start, g.count, g.color))
                .collect(),
        }
    }

    /// Bytes in the page.
    fn size(&self) -> usize {
        self.positions.len() + self.normals.len() + self.indices.len()
    }
}

/// The folders where `package://` meshes are looked for: `package_dirs` (`[arm]
/// package_dirs`), then those of `ROS_PACKAGE_PATH`.
fn search_path(package_dirs: &[String]) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = package_dirs.iter().map(PathBuf::from).collect();
    if let Some(path) = std::env::var_os("ROS_PACKAGE_PATH") {
        dirs.extend(std::env::split_paths(&path).filter(|d| !d.as_os_str().is_empty()));
    }
    dirs
}

/// The visuals of a URDF arm's `chain` (`None` for the 5R), their `package://` meshes looked
/// for in `package_dirs` and `ROS_PACKAGE_PATH`; `None` for the 5R or an arm whose links have
/// no `<visual>`. What cannot be drawn is told to `warn`.
pub fn load(
    chain: Option<&Chain>,
    package_dirs: &[String],
    warn: &mut dyn FnMut(String),
) -> Option<Visuals> {
    let chain = chain?;
    let dirs = search_path(package_dirs);
    let mut visuals = Visuals::default();
    // Each file read once (the Panda's two fingers share one), by its index or `None` if it
    // could not be read or is past the budget (then its bounding box, if known).
    let mut files: HashMap<PathBuf, Result<usize, Option<TriMesh>>> = HashMap::new();
    for v in &chain.visuals {
        // Link frame 0 is the mount: a visual riding on the platform is placed from there.
        let (link, origin) = match v.body {
            Some(k) => (k + 1, v.origin),
            None => (0, chain.mount.inverse() * v.origin),
        };
        let drawn = match &v.geometry {
            // A primitive names no mesh.
            Geometry::Box { .. }
            | Geometry::Cylinder { .. }
            | Geometry::Capsule { .. }
            | Geometry::Sphere { .. } => Some((v.geometry.clone().with_mesh(0), origin)),
            Geometry::Mesh {
                mesh: filename,
                scale,
            } => {
                let where_ = format!("URDF file {}: link \"{}\"", chain.file.display(), v.link);
                match resolve_mesh(filename, &chain.file, &dirs) {
                    Ok(path) => {
                        let entry = files
                            .entry(path.clone())
                            .or_insert_with(|| embed(&mut visuals, &path, &where_, warn));
                        match entry {
                            Ok(mesh) => Some((
                                Shape::Mesh {
                                    mesh: *mesh,
                                    scale: *scale,
                                },
                                origin,
                            )),
                            Err(Some(over)) => Some(bounding_box(over, *scale, origin)),
                            Err(None) => None,
                        }
                    }
                    Err(e) => {
                        warn(format!("{where_}: mesh {e}; the link is drawn as a stick"));
                        None
                    }
                }
            }
        };
        if let Some((shape, origin)) = drawn {
            visuals.parts.push(Visual {
                link,
                shape,
                origin: Origin::new(origin.translation.vector.into(), origin.rotation),
                color: v.color,
            });
        }
    }
    (!visuals.parts.is_empty()).then_some(visuals)
}

/// Reads the mesh file `path` and adds it to `visuals` if it fits in the budget: its index;
/// else the mesh itself (past the budget) or `None` (not read), told to `warn` (`where_` names
/// the URDF file and link).
fn embed(
    visuals: &mut Visuals,
    path: &Path,
    where_: &str,
    warn: &mut dyn FnMut(String),
) -> Result<usize, Option<TriMesh>> {
    let mesh = match mobman_mesh::read(path) {
        Ok(mesh) => mesh,
        Err(e) => {
            warn(format!("{where_}: {e}; the link is drawn as a stick"));
            return Err(None);
        }
    };
    let encoded = Mesh::new(&mesh);
    let embedded: usize = visuals.meshes.iter().map(Mesh::size).sum();
    if embedded + encoded.size() > BUDGET {
        warn(format!(
            "{where_}: mesh {} would bring the page's meshes to {:.1} MB, over the budget of {:.0} MB; it is drawn as its bounding box",
            path.display(),
            (embedded + encoded.size()) as f64 / 1e6,
            BUDGET as f64 / 1e6
        ));
        return Err(Some(mesh));
    }
    visuals.meshes.push(encoded);
    // The GIF's outlines need no more than a point per centimetre (a pixel there is several).
    let mut cells = std::collections::HashSet::new();
    visuals.points.push(
        mesh.positions
            .iter()
            .filter(|p| cells.insert(p.map(|v| (v * 100.0).round() as i64)))
            .map(|p| Point3::from(p.map(f64::from)))
            .collect(),
    );
    Ok(visuals.meshes.len() - 1)
}

/// A box in place of `mesh` (scaled by `scale`, at `origin`): the box around its vertices.
fn bounding_box(
    mesh: &TriMesh,
    scale: [f64; 3],
    origin: Isometry3<f64>,
) -> (Shape, Isometry3<f64>) {
    let (lo, hi) = mesh.bounds().expect("a mesh read has triangles");
    let (lo, hi) = (
        Vector3::from(lo.map(f64::from)),
        Vector3::from(hi.map(f64::from)),
    );
    let s = Vector3::from(scale);
    let centre = (lo + hi).component_mul(&s) / 2.0;
    let size = (hi - lo).component_mul(&s).abs();
    (
        Shape::Box { size: size.into() },
        origin * Isometry3::translation(centre.x, centre.y, centre.z),
    )
}

/// The points whose hull is `visual`'s outline seen from above, in its link's frame, and the
/// radius of a disc drawn around each (spheres and capsules: their outline is the hull of discs).
pub fn outline(visuals: &Visuals, visual: &Visual) -> (Vec<Point3<f64>>, f64) {
    let pose = visual.origin.isometry();
    let place = |points: Vec<Point3<f64>>| points.into_iter().map(|p| pose * p).collect();
    match visual.shape {
        Shape::Box { size } => {
            let h = Vector3::from(size) / 2.0;
            let corners = (0..8)
                .map(|k| {
                    let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                    Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
                })
                .collect();
            (place(corners), 0.0)
        }
        Shape::Cylinder { radius, length } => {
            let rims = (0..32)
                .map(|k| {
                    let a = std::f64::consts::TAU * f64::from(k % 16) / 16.0;
                    let z = if k < 16 { -length / 2.0 } else { length / 2.0 };
                    Point3::new(radius * a.cos(), radius * a.sin(), z)
                })
                .collect();
            (place(rims), 0.0)
        }
        Shape::Capsule { radius, length } => (
            place(vec![
                Point3::new(0.0, 0.0, -length / 2.0),
                Point3::new(0.0, 0.0, length / 2.0),
            ]),
            radius,
        ),
        Shape::Sphere { radius } => (place(vec![Point3::origin()]), radius),
        Shape::Mesh { mesh, scale } => {
            let s = Vector3::from(scale);
            let points = visuals.points[mesh]
                .iter()
                .map(|p| Point3::from(p.coords.component_mul(&s)))
                .collect();
            (place(points), 0.0)
        }
    }
}

/// The colour `visual` is drawn with in the GIF: its URDF colour, else its mesh's first, else
/// `None` (the default).
pub fn color(visuals: &Visuals, visual: &Visual) -> Option<[f64; 4]> {
    visual.color.or_else(|| match visual.shape {
        Shape::Mesh { mesh, .. } => visuals.meshes[mesh]
            .groups
            .iter()
            .find_map(|g| g.2)
            .map(|c| c.map(f64::from)),
        _ => None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_pads_as_rfc_4648_says() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(&[0xff, 0xfe]), "//4=");
    }
}
