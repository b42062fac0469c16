//! Wavefront OBJ: `v`, `vn` and `f` (polygons of `v`, `v/vt`, `v//vn` or `v/vt/vn`, negative
//! indices counting back), colours from `usemtl` and the `Kd` of the `mtllib` files beside it.

use std::collections::HashMap;
use std::path::Path;

use crate::{Builder, TriMesh, numbers};

pub(crate) fn parse(text: &str, file: &Path) -> Result<TriMesh, String> {
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut normals: Vec<[f32; 3]> = Vec::new();
    let mut colors: HashMap<String, [f32; 4]> = HashMap::new();
    let mut mesh = Builder::default();
    let mut corners = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let at = || format!("line {}", k + 1);
        let line = line.split('#').next().unwrap_or("").trim();
        let (keyword, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let triple = |rest: &str| -> Result<[f32; 3], String> {
            let v = numbers(rest, &at())?;
            match v[..] {
                [x, y, z, ..] => Ok([x, y, z]),
                _ => Err(format!("{}: 3 numbers are needed, not {}", at(), v.len())),
            }
        };
        match keyword {
            "v" => positions.push(triple(rest)?),
            "vn" => normals.push(triple(rest)?),
            "f" => {
                corners.clear();
                for corner in rest.split_ascii_whitespace() {
                    let mut parts = corner.split('/');
                    let p =
                        index(parts.next(), positions.len(), "vertex", &at)?.ok_or_else(|| {
                            format!("{}: a face corner `{corner}` has no vertex", at())
                        })?;
                    let _texture = parts.next();
                    let n = index(parts.next(), normals.len(), "normal", &at)?;
                    corners.push((positions[p], n.map(|n| normals[n])));
                }
                mesh.polygon(&corners)
                    .map_err(|e| format!("{}: {e}", at()))?;
            }
            "mtllib" => {
                let dir = file.parent().unwrap_or(Path::new(""));
                // A missing or unreadable library leaves its materials without colour.
                if let Ok(library) = std::fs::read_to_string(dir.join(rest)) {
                    colors.extend(materials(&library));
                }
            }
            "usemtl" => mesh.group(colors.get(rest).copied()),
            _ => {}
        }
    }
    Ok(mesh.finish())
}

/// The 0-based index of an OBJ index (1-based, or negative from the end) among `len` items.
fn index(
    text: Option<&str>,
    len: usize,
    what: &str,
    at: &dyn Fn() -> String,
) -> Result<Option<usize>, String> {
    let Some(text) = text.filter(|t| !t.is_empty()) else {
        return Ok(None);
    };
    let i: i64 = text
        .parse()
        .map_err(|_| format!("{}: {what} index `{text}` is not an integer", at()))?;
    let resolved = if i > 0 { i - 1 } else { len as i64 + i };
    if i == 0 || resolved < 0 || resolved >= len as i64 {
        return Err(format!(
            "{}: {what} index {i} is out of range ({len} {what}s so far)",
            at()
        ));
    }
    Ok(Some(resolved as usize))
}

/// The diffuse colours (`Kd`, with `d` as alpha) of a `.mtl` library's materials.
fn materials(text: &str) -> HashMap<String, [f32; 4]> {
    let mut out = HashMap::new();
    let mut name: Option<String> = None;
    for line in text.lines() {
        let line = line.trim();
        let (keyword, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        match keyword {
            "newmtl" => name = Some(rest.trim().to_string()),
            "Kd" | "d" => {
                let Some(name) = &name else { continue };
                let Ok(v) = numbers(rest, "") else { continue };
                let color = out.entry(name.clone()).or_insert([0.8, 0.8, 0.8, 1.0]);
                match (keyword, &v[..]) {
                    ("Kd", [r, g, b, ..]) => color[..3].copy_from_slice(&[*r, *g, *b]),
                    ("d", [a, ..]) => color[3] = *a,
                    _ => {}
                }
            }
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_are_fanned_and_materials_give_colours() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("m.mtl"),
            "newmtl red\nKd 1 0 0\nnewmtl half\nKd 0 0 1\nd 0.5\n",
        )
        .unwrap();
        let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n\
                   usemtl red\nf 1//1 2//1 3//1 4//1\nusemtl half\nf -4 -2 -1\n";
        let mesh = parse(obj, &dir.path().join("m.obj")).unwrap();
        assert_eq!(mesh.triangles.len(), 3);
        assert_eq!(mesh.groups.len(), 2);
        assert_eq!(mesh.groups[0].color, Some([1.0, 0.0, 0.0, 1.0]));
        assert_eq!((mesh.groups[1].start, mesh.groups[1].count), (2, 1));
        assert_eq!(mesh.groups[1].color, Some([0.0, 0.0, 1.0, 0.5]));
        // The last face has no normals: it gets its own, +z by its corners' order.
        assert!(mesh.normals.iter().all(|n| *n == [0.0, 0.0, 1.0]));
    }

    #[test]
    fn an_index_out_of_range_names_its_line() {
        let e = parse("v 0 0 0\nv 1 0 0\nf 1 2 3\n", Path::new("x.obj")).unwrap_err();
        assert!(e.contains("line 3") && e.contains("out of range"), "{e}");
    }
}
