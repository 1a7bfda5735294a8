//! An IndexedFaceSet as Draco takes it: triangles over points that carry every attribute.
//!
//! VRML indexes positions, texture coordinates, normals and colours separately, per corner or
//! per face; DracoPy takes one index per corner into arrays of equal length. Each distinct
//! combination of a corner's indices becomes one point (Draco merges equal positions again
//! before coding, so a texture seam costs what it costs in Draco). Polygons are cut into fans
//! of triangles from their first corner; a triangle that repeats a VRML vertex is dropped (it
//! covers nothing).

use std::collections::HashMap;

use wrl_scene::extract::IfsArrays;

/// What one mesh hands to tools/draco/compare.py.
#[derive(Debug, Default)]
pub struct DracoInput {
    pub positions: Vec<[f32; 3]>,
    pub tex: Option<Vec<[f32; 2]>>,
    pub normals: Option<Vec<[f32; 3]>>,
    pub colors: Option<Vec<[f32; 3]>>,
    pub triangles: Vec<[u32; 3]>,
    /// Points of the VRML Coordinate node, the denominator of bits per vertex.
    pub vrml_vertices: usize,
}

/// Which index of `values` a corner takes for one attribute, VRML97's rules: per vertex it is
/// `index[corner]`, or the coordinate index when `index` is empty; per face `index[face]`, or
/// the face number.
fn attribute_index(
    index: &[i32],
    per_vertex: bool,
    corner: usize,
    face: usize,
    coord: i32,
) -> Option<i32> {
    match (per_vertex, index.is_empty()) {
        (true, true) => Some(coord),
        (true, false) => index.get(corner).copied(),
        (false, true) => i32::try_from(face).ok(),
        (false, false) => index.get(face).copied(),
    }
}

fn checked(i: Option<i32>, len: usize, what: &str) -> Result<u32, String> {
    match i {
        Some(i) if i >= 0 && (i as usize) < len => Ok(i as u32),
        _ => Err(format!("{what} index {i:?} out of range (0..{len})")),
    }
}

fn f32s<const N: usize>(v: &[f64; N]) -> [f32; N] {
    std::array::from_fn(|i| v[i] as f32)
}

/// The triangles and points of `ifs`, or why it cannot be handed to Draco.
pub fn draco_input(ifs: &IfsArrays) -> Result<DracoInput, String> {
    let mut out = DracoInput {
        vrml_vertices: ifs.points.len(),
        tex: ifs.tex_points.as_ref().map(|_| Vec::new()),
        normals: ifs.normals.as_ref().map(|_| Vec::new()),
        colors: ifs.colors.as_ref().map(|_| Vec::new()),
        ..DracoInput::default()
    };
    // (coord, tex, normal, color) indices, u32::MAX where the mesh has no such attribute.
    let mut points: HashMap<[u32; 4], u32> = HashMap::new();
    let mut face = 0usize;
    let mut corners: Vec<(usize, u32)> = Vec::new();
    let mut ids: Vec<u32> = Vec::new();
    for (k, &c) in ifs
        .coord_index
        .iter()
        .chain(std::iter::once(&-1))
        .enumerate()
    {
        if c >= 0 {
            corners.push((k, checked(Some(c), ifs.points.len(), "coord")?));
            continue;
        }
        if corners.is_empty() {
            continue;
        }
        ids.clear();
        for &(corner, coord) in &corners {
            let mut key = [coord, u32::MAX, u32::MAX, u32::MAX];
            if let Some(tex) = &ifs.tex_points {
                let i = attribute_index(&ifs.tex_index, true, corner, face, coord as i32);
                key[1] = checked(i, tex.len(), "texCoord")?;
            }
            if let Some(normals) = &ifs.normals {
                let i = attribute_index(
                    &ifs.normal_index,
                    ifs.normal_per_vertex,
                    corner,
                    face,
                    coord as i32,
                );
                key[2] = checked(i, normals.len(), "normal")?;
            }
            if let Some(colors) = &ifs.colors {
                let i = attribute_index(
                    &ifs.color_index,
                    ifs.color_per_vertex,
                    corner,
                    face,
                    coord as i32,
                );
                key[3] = checked(i, colors.len(), "color")?;
            }
            let next = points.len() as u32;
            let id = *points.entry(key).or_insert_with(|| {
                out.positions.push(f32s(&ifs.points[key[0] as usize]));
                if let (Some(t), Some(v)) = (&mut out.tex, &ifs.tex_points) {
                    t.push(f32s(&v[key[1] as usize]));
                }
                if let (Some(n), Some(v)) = (&mut out.normals, &ifs.normals) {
                    n.push(f32s(&v[key[2] as usize]));
                }
                if let (Some(c), Some(v)) = (&mut out.colors, &ifs.colors) {
                    c.push(f32s(&v[key[3] as usize]));
                }
                next
            });
            ids.push(id);
        }
        for i in 1..corners.len().saturating_sub(1) {
            let (a, b, c) = (corners[0].1, corners[i].1, corners[i + 1].1);
            if a != b && b != c && a != c {
                out.triangles.push([ids[0], ids[i], ids[i + 1]]);
            }
        }
        corners.clear();
        face += 1;
    }
    if out.triangles.is_empty() {
        return Err("no triangle".into());
    }
    Ok(out)
}

/// The `.bin` layout that compare.py reads: positions, then the attributes the mesh has
/// (texture coordinates, normals, colours), then the triangles, all 32-bit little endian.
pub fn to_bin(mesh: &DracoInput) -> Vec<u8> {
    let mut out = Vec::new();
    let mut floats = |values: &mut dyn Iterator<Item = f32>| {
        for v in values {
            out.extend_from_slice(&v.to_le_bytes());
        }
    };
    floats(&mut mesh.positions.iter().flatten().copied());
    if let Some(t) = &mesh.tex {
        floats(&mut t.iter().flatten().copied());
    }
    if let Some(n) = &mesh.normals {
        floats(&mut n.iter().flatten().copied());
    }
    if let Some(c) = &mesh.colors {
        floats(&mut c.iter().flatten().copied());
    }
    for v in mesh.triangles.iter().flatten() {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}
