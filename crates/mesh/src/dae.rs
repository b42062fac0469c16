//! COLLADA 1.4/1.5: the visual scene's nodes (`<matrix>`, `<translate>`, `<rotate>`, `<scale>`,
//! nested and instanced nodes) placing `<instance_geometry>` meshes of `<triangles>`,
//! `<polylist>` and `<polygons>`, coloured by their bound materials' diffuse colour; the asset's
//! `<unit meter>` and `<up_axis>` bring the result to metres and z up (URDF's frame: a Y_UP
//! file is turned +90° about x, an X_UP file −90° about y).

use std::collections::HashMap;

use nalgebra::{Matrix3, Matrix4, Rotation3, Unit, Vector3};

use crate::xml::{self, Element};
use crate::{Builder, TriMesh, numbers, tokens};

struct Document<'a> {
    by_id: HashMap<&'a str, &'a Element>,
}

impl<'a> Document<'a> {
    /// The element a `#id` URL points to.
    fn get(&self, url: &str) -> Option<&'a Element> {
        self.by_id
            .get(url.strip_prefix('#').unwrap_or(url))
            .copied()
    }
}

pub(crate) fn parse(text: &str) -> Result<TriMesh, String> {
    let root = xml::parse(text)?;
    if root.name != "COLLADA" {
        return Err(format!(
            "the root element is <{}>, not <COLLADA>",
            root.name
        ));
    }
    let mut by_id = HashMap::new();
    root.walk(&mut |e| {
        if let Some(id) = e.attribute("id") {
            by_id.insert(id, e);
        }
    });
    let doc = Document { by_id };
    let asset = root.child("asset");
    let meter = match asset
        .and_then(|a| a.child("unit"))
        .and_then(|u| u.attribute("meter"))
    {
        Some(m) => m
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|m| m.is_finite() && *m > 0.0)
            .ok_or_else(|| format!("<unit meter=\"{m}\"> must be a number > 0"))?,
        None => 1.0,
    };
    let up = asset
        .and_then(|a| a.child("up_axis"))
        .map_or("Y_UP", |u| u.text.trim());
    let turn =
        match up {
            "Z_UP" => Matrix3::identity(),
            "Y_UP" => *Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
                .matrix(),
            "X_UP" => *Rotation3::from_axis_angle(&Vector3::y_axis(), -std::f64::consts::FRAC_PI_2)
                .matrix(),
            other => return Err(format!("<up_axis> is `{other}`; allowed: X_UP, Y_UP, Z_UP")),
        };
    let mut top = Matrix4::identity();
    top.fixed_view_mut::<3, 3>(0, 0).copy_from(&(turn * meter));
    let scene = match root
        .child("scene")
        .and_then(|s| s.child("instance_visual_scene"))
        .and_then(|i| i.attribute("url"))
    {
        Some(url) => doc
            .get(url)
            .ok_or_else(|| format!("<instance_visual_scene url=\"{url}\"> names no element"))?,
        None => root
            .child("library_visual_scenes")
            .and_then(|l| l.child("visual_scene"))
            .ok_or("there is no <visual_scene>")?,
    };
    let mut mesh = Builder::default();
    for node in scene.all("node") {
        place(&doc, node, &top, &mut mesh, 0)?;
    }
    Ok(mesh.finish())
}

/// Adds the geometry of `node` and its descendants, `parent` being the node's parent's frame.
fn place(
    doc: &Document<'_>,
    node: &Element,
    parent: &Matrix4<f64>,
    mesh: &mut Builder,
    depth: usize,
) -> Result<(), String> {
    if depth > 64 {
        return Err("nodes nest (or instance each other) more than 64 deep".into());
    }
    let mut frame = *parent;
    for c in &node.children {
        let v = || numbers(&c.text, &format!("<{}>", c.name));
        let step = match c.name.as_str() {
            "matrix" => {
                let m = v()?;
                if m.len() != 16 {
                    return Err(format!("<matrix> has {} numbers, not 16", m.len()));
                }
                Matrix4::from_row_iterator(m.iter().map(|&x| f64::from(x)))
            }
            "translate" => {
                let [x, y, z] = three(&v()?, "translate")?;
                Matrix4::new_translation(&Vector3::new(x, y, z))
            }
            "scale" => {
                let [x, y, z] = three(&v()?, "scale")?;
                Matrix4::new_nonuniform_scaling(&Vector3::new(x, y, z))
            }
            "rotate" => match v()?[..] {
                [x, y, z, degrees] => match Unit::try_new(Vector3::new(x, y, z).cast::<f64>(), 0.0)
                {
                    Some(axis) => {
                        Rotation3::from_axis_angle(&axis, f64::from(degrees).to_radians())
                            .to_homogeneous()
                    }
                    None => Matrix4::identity(),
                },
                _ => return Err("<rotate> needs 4 numbers (axis and degrees)".into()),
            },
            "lookat" | "skew" => {
                return Err(format!("<{}> transforms are not read", c.name));
            }
            _ => continue,
        };
        frame *= step;
    }
    for c in &node.children {
        match c.name.as_str() {
            "instance_geometry" => instance(doc, c, &frame, mesh)?,
            "node" => place(doc, c, &frame, mesh, depth + 1)?,
            "instance_node" => {
                let url = c.attribute("url").unwrap_or("");
                let target = doc
                    .get(url)
                    .ok_or_else(|| format!("<instance_node url=\"{url}\"> names no element"))?;
                place(doc, target, &frame, mesh, depth + 1)?;
            }
            _ => {}
        }
    }
    Ok(())
}

fn three(v: &[f32], what: &str) -> Result<[f64; 3], String> {
    match v[..] {
        [x, y, z] => Ok([x, y, z].map(f64::from)),
        _ => Err(format!("<{what}> has {} numbers, not 3", v.len())),
    }
}

/// The diffuse colour of material `id` (through its effect), if it has one.
fn material_color(doc: &Document<'_>, id: &str) -> Option<[f32; 4]> {
    let material = doc.get(id)?;
    let effect = doc.get(material.child("instance_effect")?.attribute("url")?)?;
    let technique = effect.child("profile_COMMON")?.child("technique")?;
    let shading = technique
        .children
        .iter()
        .find(|c| matches!(c.name.as_str(), "phong" | "lambert" | "blinn" | "constant"))?;
    let channel = shading
        .child("diffuse")
        .or_else(|| shading.child("emission"))?;
    match numbers(&channel.child("color")?.text, "").ok()?[..] {
        [r, g, b, a] => Some([r, g, b, a]),
        [r, g, b] => Some([r, g, b, 1.0]),
        _ => None,
    }
}

/// A `<source>`'s numbers and how many make one item.
fn source<'a>(doc: &Document<'a>, url: &str) -> Result<(Vec<f32>, usize), String> {
    let s = doc
        .get(url)
        .ok_or_else(|| format!("source \"{url}\" names no element"))?;
    let values = s
        .child("float_array")
        .ok_or_else(|| format!("source \"{url}\" has no <float_array>"))?;
    let stride = s
        .child("technique_common")
        .and_then(|t| t.child("accessor"))
        .and_then(|a| a.attribute("stride"))
        .map_or(Ok(3), |t| t.trim().parse::<usize>())
        .map_err(|_| format!("source \"{url}\": the accessor's stride is not an integer"))?;
    if stride < 3 {
        return Err(format!(
            "source \"{url}\": stride {stride}; 3 or more are needed"
        ));
    }
    Ok((numbers(&values.text, &format!("source \"{url}\""))?, stride))
}

/// Adds `<instance_geometry>` `instance` placed at `frame`.
fn instance(
    doc: &Document<'_>,
    instance: &Element,
    frame: &Matrix4<f64>,
    mesh: &mut Builder,
) -> Result<(), String> {
    let url = instance.attribute("url").unwrap_or("");
    let geometry = doc
        .get(url)
        .ok_or_else(|| format!("<instance_geometry url=\"{url}\"> names no element"))?;
    let Some(data) = geometry.child("mesh") else {
        // Splines and other non-mesh geometry are not surfaces to draw.
        return Ok(());
    };
    let bound: HashMap<&str, &str> = instance
        .child("bind_material")
        .and_then(|b| b.child("technique_common"))
        .map(|t| {
            t.all("instance_material")
                .filter_map(|m| Some((m.attribute("symbol")?, m.attribute("target")?)))
                .collect()
        })
        .unwrap_or_default();
    let linear = frame.fixed_view::<3, 3>(0, 0).into_owned();
    let normal_map = linear.try_inverse().map(|m| m.transpose());
    let point = |v: [f32; 3]| -> [f32; 3] {
        let p = frame.transform_point(&v.map(f64::from).into());
        [p.x as f32, p.y as f32, p.z as f32]
    };
    let normal = |n: [f32; 3]| -> Option<[f32; 3]> {
        let n = normal_map? * Vector3::from(n.map(f64::from));
        Some([n.x as f32, n.y as f32, n.z as f32])
    };
    for primitive in &data.children {
        let name = primitive.name.as_str();
        match name {
            "triangles" | "polylist" | "polygons" => {}
            "tristrips" | "trifans" => {
                return Err(format!(
                    "<{name}> primitives are not read (triangles, polylist and polygons are)"
                ));
            }
            _ => continue,
        }
        let symbol = primitive.attribute("material");
        let color = symbol.and_then(|s| material_color(doc, bound.get(s).copied().unwrap_or(s)));
        mesh.group(color);
        // Inputs: the position and normal sources and their offsets in each corner's indices.
        let mut stride = 1;
        let (mut positions, mut normals) = (None, None);
        for input in primitive.all("input") {
            let offset: usize = input
                .attribute("offset")
                .unwrap_or("0")
                .trim()
                .parse()
                .map_err(|_| format!("<{name}>: an input's offset is not an integer"))?;
            stride = stride.max(offset + 1);
            let src = input.attribute("source").unwrap_or("");
            match input.attribute("semantic") {
                Some("VERTEX") => {
                    let vertices = doc.get(src).ok_or_else(|| {
                        format!("<{name}>: VERTEX source \"{src}\" names no element")
                    })?;
                    for v in vertices.all("input") {
                        let s = v.attribute("source").unwrap_or("");
                        match v.attribute("semantic") {
                            Some("POSITION") => positions = Some((source(doc, s)?, offset)),
                            Some("NORMAL") if normals.is_none() => {
                                normals = Some((source(doc, s)?, offset))
                            }
                            _ => {}
                        }
                    }
                }
                Some("NORMAL") => normals = Some((source(doc, src)?, offset)),
                _ => {}
            }
        }
        let ((pos, pos_stride), pos_offset) =
            positions.ok_or_else(|| format!("<{name}> has no VERTEX input with a POSITION"))?;
        let corner = |indices: &[usize]| -> Result<([f32; 3], Option<[f32; 3]>), String> {
            let read = |values: &[f32], item_stride: usize, i: usize, what: &str| {
                values
                    .get(i * item_stride..i * item_stride + 3)
                    .map(|v| [v[0], v[1], v[2]])
                    .ok_or_else(|| format!("<{name}>: {what} index {i} is out of range"))
            };
            let p = point(read(&pos, pos_stride, indices[pos_offset], "position")?);
            let n = match &normals {
                Some(((values, s), offset)) => {
                    normal(read(values, *s, indices[*offset], "normal")?)
                }
                None => None,
            };
            Ok((p, n))
        };
        let indices = |p: &Element| -> Result<Vec<usize>, String> {
            let v: Vec<usize> = tokens(&p.text, &format!("<{name}> <p>"), "an index")?;
            if v.len() % stride != 0 {
                return Err(format!(
                    "<{name}> <p>: {} indices is not a multiple of {stride} inputs",
                    v.len()
                ));
            }
            Ok(v)
        };
        let polygon = |mesh: &mut Builder, corners: &[usize]| -> Result<(), String> {
            let c = corners
                .chunks_exact(stride)
                .map(corner)
                .collect::<Result<Vec<_>, _>>()?;
            mesh.polygon(&c)
        };
        match name {
            "triangles" => {
                if let Some(p) = primitive.child("p") {
                    for t in indices(p)?.chunks_exact(3 * stride) {
                        polygon(mesh, t)?;
                    }
                }
            }
            "polylist" => {
                let counts: Vec<usize> = primitive
                    .child("vcount")
                    .map_or(Ok(Vec::new()), |v| tokens(&v.text, "<vcount>", "a count"))?;
                let all = primitive.child("p").map_or(Ok(Vec::new()), indices)?;
                let mut at = 0;
                for n in counts {
                    let end = at + n * stride;
                    let corners = all
                        .get(at..end)
                        .ok_or("<polylist>: <vcount> counts more corners than <p> has")?;
                    polygon(mesh, corners)?;
                    at = end;
                }
            }
            _ => {
                for p in primitive.all("p") {
                    polygon(mesh, &indices(p)?)?;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit square in the xy plane, in a Y_UP file in centimetres, its node moved 100 units
    /// along x, red.
    const SQUARE: &str = r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.01"/><up_axis>Y_UP</up_axis></asset>
  <library_effects><effect id="red-fx"><profile_COMMON><technique sid="c"><lambert>
    <diffuse><color>1 0 0 1</color></diffuse></lambert></technique></profile_COMMON></effect>
  </library_effects>
  <library_materials><material id="red"><instance_effect url="#red-fx"/></material></library_materials>
  <library_geometries><geometry id="sq"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3"/></technique_common></source>
    <source id="n"><float_array id="na" count="3">0 0 1</float_array></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <polylist material="m" count="1"><input semantic="VERTEX" source="#v" offset="0"/>
      <input semantic="NORMAL" source="#n" offset="1"/><vcount>4</vcount>
      <p>0 0 1 0 2 0 3 0</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node><translate>100 0 0</translate>
    <instance_geometry url="#sq"><bind_material><technique_common>
      <instance_material symbol="m" target="#red"/></technique_common></bind_material>
    </instance_geometry></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##;

    #[test]
    fn units_up_axis_nodes_and_materials_are_applied() {
        let mesh = parse(SQUARE).unwrap();
        assert_eq!(mesh.triangles.len(), 2);
        assert_eq!(mesh.groups.len(), 1);
        assert_eq!(mesh.groups[0].color, Some([1.0, 0.0, 0.0, 1.0]));
        // (1, 1, 0) cm in the node, moved to x = 101 cm; y up becomes z up.
        let expected = [1.01, 0.0, 0.01];
        assert!(mesh.positions.iter().any(|p| {
            p.iter()
                .zip(expected)
                .all(|(a, b)| (f64::from(*a) - b).abs() < 1e-6)
        }));
        // The file's normal +z (in Y_UP) is −y in z up.
        for n in &mesh.normals {
            assert!(
                (n[1] + 1.0).abs() < 1e-6 && n[0].abs() < 1e-6 && n[2].abs() < 1e-6,
                "{n:?}"
            );
        }
    }

    #[test]
    fn an_index_past_its_source_is_refused() {
        let bad = SQUARE.replace("0 0 1 0 2 0 3 0", "0 0 1 0 2 0 9 0");
        let e = parse(&bad).unwrap_err();
        assert!(e.contains("position index 9 is out of range"), "{e}");
    }
}
