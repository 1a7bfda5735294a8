//! Colors and normals (spec §8.3). Arrays without an index are permuted with the vertices
//! (per vertex) or the decoded faces (per face). `colorIndex` / `normalIndex` are stored in
//! decoded face order (per face) or decoded corner order with `-1` after each face (per
//! corner). The values of an indexed Color/Normal node are left as they are.

use super::error::{DecodeError, Refusal, RefusalKind};
use super::facefixer_decode::Connectivity;
use super::numbering::Numbering;
use super::prepare::{face_runs, Prepared, Run};

/// A Color or Normal node with its index and `…PerVertex` flag, as in the IFS.
#[derive(Clone, Debug, PartialEq)]
pub struct Attribute {
    pub values: Vec<[f32; 3]>,
    pub index: Vec<i32>,
    pub per_vertex: bool,
}

/// Lays a per-corner index array (same face structure as `coordIndex`) over the positions of
/// `coordIndex`: entry p of the result belongs to the corner at `coordIndex[p]`.
pub fn align_to_coord_index(
    coord_runs: &[Run],
    coord_len: usize,
    other: &[i32],
    field: &str,
) -> Result<Vec<i32>, Refusal> {
    let runs = face_runs(other);
    let bad = || {
        Refusal::new(
            RefusalKind::IndexStructure,
            format!("{field} does not have the face structure of coordIndex"),
        )
    };
    if runs.len() != coord_runs.len() {
        return Err(bad());
    }
    let mut out = vec![-1; coord_len];
    for (a, b) in coord_runs.iter().zip(&runs) {
        if a.len != b.len {
            return Err(bad());
        }
        out[a.start as usize..(a.start + a.len) as usize]
            .copy_from_slice(&other[b.start as usize..(b.start + b.len) as usize]);
    }
    Ok(out)
}

fn check_index(field: &str, pos: usize, v: i32, count: usize) -> Result<(), Refusal> {
    if v < 0 || v as usize >= count {
        return Err(Refusal::new(
            RefusalKind::BadIndex,
            format!("{field}[{pos}] = {v} is not an index into the {count} values"),
        ));
    }
    Ok(())
}

/// Encoder side: the attribute as the coded node stores it.
pub fn encode(
    a: &Attribute,
    name: &str,
    coord_index: &[i32],
    coord_runs: &[Run],
    p: &Prepared,
    num: &Numbering,
    conn: &Connectivity,
) -> Result<Attribute, Refusal> {
    let (node, idx) = if name == "color" {
        ("Color", "colorIndex")
    } else {
        ("Normal", "normalIndex")
    };
    let too_few = |need: usize| {
        Refusal::new(
            RefusalKind::TooFewValues,
            format!(
                "the {node} node has {} values but {need} are needed",
                a.values.len()
            ),
        )
    };
    let nf = conn.num_faces();
    let face_src = |j: usize| p.face_source[num.face_internal[j] as usize] as usize;
    match (a.per_vertex, a.index.is_empty()) {
        (true, true) => {
            let need = num.source_points_needed();
            if a.values.len() < need {
                return Err(too_few(need));
            }
            let values = num
                .source_of_new
                .iter()
                .map(|&v| a.values[v as usize])
                .collect();
            Ok(Attribute {
                values,
                index: Vec::new(),
                per_vertex: true,
            })
        }
        (false, true) => {
            let need = (0..nf).map(|j| face_src(j) + 1).max().unwrap_or(0);
            if a.values.len() < need {
                return Err(too_few(need));
            }
            let values = (0..nf).map(|j| a.values[face_src(j)]).collect();
            Ok(Attribute {
                values,
                index: Vec::new(),
                per_vertex: false,
            })
        }
        (false, false) => {
            let mut index = Vec::with_capacity(nf);
            for j in 0..nf {
                let s = face_src(j);
                let v = *a.index.get(s).ok_or_else(|| {
                    Refusal::new(
                        RefusalKind::IndexStructure,
                        format!("{idx} has {} entries, fewer than the faces", a.index.len()),
                    )
                })?;
                check_index(idx, s, v, a.values.len())?;
                index.push(v);
            }
            Ok(Attribute {
                values: a.values.clone(),
                index,
                per_vertex: false,
            })
        }
        (true, false) => {
            let aligned = align_to_coord_index(coord_runs, coord_index.len(), &a.index, idx)?;
            let mut index = Vec::with_capacity(conn.face_verts.len() + nf);
            let mut k = 0;
            for j in 0..nf {
                for _ in conn.face(j) {
                    let pos = p.corner_source[num.corner_he[k] as usize] as usize;
                    check_index(idx, pos, aligned[pos], a.values.len())?;
                    index.push(aligned[pos]);
                    k += 1;
                }
                index.push(-1);
            }
            Ok(Attribute {
                values: a.values.clone(),
                index,
                per_vertex: true,
            })
        }
    }
}

/// Decoder side: checks an attribute against the decoded mesh (N points, the decoded faces) of
/// a node of format `version`.
pub fn check(
    a: &Attribute,
    name: &'static str,
    num_points: usize,
    conn: &Connectivity,
    version: i32,
) -> Result<(), DecodeError> {
    let (node, idx): (&'static str, &'static str) = if name == "color" {
        ("color", "colorIndex")
    } else {
        ("normal", "normalIndex")
    };
    let nf = conn.num_faces();
    let count_err = |want: usize, what: &str| {
        DecodeError::whole(
            node,
            format!(
                "has {} values, expected {want} (one per {what})",
                a.values.len()
            ),
        )
    };
    let in_range = |pos: usize, v: i32| -> Result<(), DecodeError> {
        if v < 0 || v as usize >= a.values.len() {
            Err(DecodeError::at(
                idx,
                pos,
                format!("{v} is not an index into the {} values", a.values.len()),
            ))
        } else {
            Ok(())
        }
    };
    match (a.per_vertex, a.index.is_empty()) {
        (true, true) if a.values.len() != num_points => Err(count_err(num_points, "point")),
        (false, true) if a.values.len() != nf => Err(count_err(nf, "face")),
        (true, true) | (false, true) => Ok(()),
        (false, false) => {
            if a.index.len() != nf {
                return Err(DecodeError::whole(
                    idx,
                    format!(
                        "has {} entries, expected {nf} (one per face)",
                        a.index.len()
                    ),
                ));
            }
            a.index
                .iter()
                .enumerate()
                .try_for_each(|(p, &v)| in_range(p, v))
        }
        (true, false) => {
            let want = conn.face_verts.len() + nf;
            if a.index.len() != want {
                let or_per_face = if version >= 2 {
                    format!(", or {nf} (one per face, version 2)")
                } else {
                    String::new()
                };
                return Err(DecodeError::whole(
                    idx,
                    format!(
                        "has {} entries, expected {want} (corners and a -1 per face){or_per_face}",
                        a.index.len()
                    ),
                ));
            }
            let mut pos = 0;
            for j in 0..nf {
                for _ in conn.face(j) {
                    in_range(pos, a.index[pos])?;
                    pos += 1;
                }
                if a.index[pos] != -1 {
                    return Err(DecodeError::at(
                        idx,
                        pos,
                        format!("expected -1 at the end of face {j}"),
                    ));
                }
                pos += 1;
            }
            Ok(())
        }
    }
}

/// Decoder side, version 2: a per-vertex attribute whose index has one entry per face holds
/// the entry of all the face's corners (docs/coded-format.md §8.2); it is given back per corner.
pub fn expand_face_constant(a: &Attribute, version: i32, conn: &Connectivity) -> Attribute {
    let nf = conn.num_faces();
    if version < 2 || !a.per_vertex || nf == 0 || a.index.len() != nf {
        return a.clone();
    }
    let degrees = conn.face_start.windows(2).map(|w| (w[1] - w[0]) as usize);
    Attribute {
        values: a.values.clone(),
        index: super::normals::expand_faces(&a.index, degrees),
        per_vertex: true,
    }
}

/// Decoder side, version 2: the unit normals of stored grid vectors, which must be integers
/// no longer than about the scale.
pub fn normals_off_grid(values: &[[f32; 3]], scale: i32) -> Result<Vec<[f32; 3]>, DecodeError> {
    let limit = scale as f32 + 1.0;
    let mut grid = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        if v.iter().any(|x| x.fract() != 0.0 || x.abs() > limit) {
            return Err(DecodeError::at(
                "normal.vector",
                i,
                format!(
                    "{} {} {} is not a vector of integers on the grid of scale {scale}",
                    v[0], v[1], v[2]
                ),
            ));
        }
        grid.push(v.map(|x| x as i32));
    }
    Ok(super::normals::dequantize(&grid))
}
