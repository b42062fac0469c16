//! STL, binary or ASCII: binary when the size is the one its triangle count gives (an 80-byte
//! header, a u32 count, 50 bytes per triangle), ASCII otherwise (binary files may begin with
//! `solid` too).

use crate::{Builder, TriMesh, numbers};

pub(crate) fn parse(bytes: &[u8]) -> Result<TriMesh, String> {
    let mut mesh = Builder::default();
    if let Some(count) = binary_count(bytes) {
        for k in 0..count {
            let facet = &bytes[84 + 50 * k..84 + 50 * (k + 1)];
            let v = |i: usize| -> [f32; 3] {
                std::array::from_fn(|a| {
                    let at = 12 * i + 4 * a;
                    f32::from_le_bytes(facet[at..at + 4].try_into().expect("4 bytes"))
                })
            };
            // The facet normal is ignored, as most readers do: it is often zero or stale; the
            // corners' order gives the outward face.
            mesh.polygon(&[(v(1), None), (v(2), None), (v(3), None)])
                .map_err(|e| format!("triangle {k}: {e}"))?;
        }
        return Ok(mesh.finish());
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        "neither binary STL (its size is not 84 + 50 × its triangle count) nor ASCII STL (not text)"
            .to_string()
    })?;
    if !text.trim_start().starts_with("solid") {
        return Err(
            "neither binary STL (its size is not 84 + 50 × its triangle count) nor ASCII STL (it does not begin with `solid`)"
                .into(),
        );
    }
    let mut corners = Vec::with_capacity(3);
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix("vertex") {
            let v = numbers(rest, &format!("line {}", k + 1))?;
            let [x, y, z] = v[..] else {
                return Err(format!(
                    "line {}: a vertex has 3 numbers, not {}",
                    k + 1,
                    v.len()
                ));
            };
            corners.push(([x, y, z], None));
        } else if line.starts_with("endloop") {
            mesh.polygon(&corners)
                .map_err(|e| format!("line {}: {e}", k + 1))?;
            corners.clear();
        }
    }
    Ok(mesh.finish())
}

/// The triangle count of a binary STL file, if `bytes` has the size it gives.
fn binary_count(bytes: &[u8]) -> Option<usize> {
    let count = u32::from_le_bytes(bytes.get(80..84)?.try_into().ok()?) as usize;
    (bytes.len() == 84 + 50 * count).then_some(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut out = b"solid but binary".to_vec();
        out.resize(80, 0);
        out.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            out.extend([0u8; 12]);
            for v in t {
                for c in v {
                    out.extend(c.to_le_bytes());
                }
            }
            out.extend([0u8; 2]);
        }
        out
    }

    #[test]
    fn binary_and_ascii_give_the_same_mesh() {
        let square = [
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
            [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        ];
        let from_binary = parse(&binary(&square)).unwrap();
        let mut ascii = String::from("solid square\n");
        for t in &square {
            ascii.push_str("  facet normal 0 0 1\n    outer loop\n");
            for v in t {
                ascii.push_str(&format!("      vertex {} {} {}\n", v[0], v[1], v[2]));
            }
            ascii.push_str("    endloop\n  endfacet\n");
        }
        ascii.push_str("endsolid square\n");
        let from_ascii = parse(ascii.as_bytes()).unwrap();
        assert_eq!(from_binary, from_ascii);
        // Two triangles sharing two corners (same position, same normal): four vertices.
        assert_eq!(from_binary.positions.len(), 4);
        assert_eq!(from_binary.triangles.len(), 2);
        assert!(from_binary.normals.iter().all(|n| *n == [0.0, 0.0, 1.0]));
    }

    #[test]
    fn a_truncated_binary_file_is_refused() {
        let mut bytes = binary(&[[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]);
        bytes.pop();
        bytes[0] = 0xff; // not "solid": not ASCII either
        let e = parse(&bytes).unwrap_err();
        assert!(e.contains("84 + 50"), "{e}");
    }
}
