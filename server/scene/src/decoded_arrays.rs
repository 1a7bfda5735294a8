//! The arrays one coded node decodes to, as numbers rather than text: what `wrlc decode` writes
//! into the plain node, before printing (so `-0` stays `-0`). For comparing other decoders with
//! this one value for value (server/cli/tests/js_decoders.rs checks the JavaScript decoders).

use crate::coded::kind::CodedKind;
use crate::decode::{coded_mesh, decoded_points, decoded_values, DecodeProblem};
use crate::syntax_view::{text_of, NodeView};
use wrl_codec::mesh::{decode_mesh, Attribute};

/// A decoded mesh: the fields of the plain IndexedFaceSet, flat. A `colorIndex` or
/// `normalIndex` without its Color or Normal node comes back as written, as `wrlc decode`
/// leaves it.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshArrays {
    /// `-1` after every face.
    pub coord_index: Vec<i32>,
    /// 3 numbers a point.
    pub coord: Vec<f32>,
    pub tex_coord: Option<Vec<f32>>,
    /// Empty when the texture coordinates are per vertex.
    pub tex_coord_index: Vec<i32>,
    pub color: Option<Vec<f32>>,
    pub color_index: Vec<i32>,
    pub normal: Option<Vec<f32>>,
    pub normal_index: Vec<i32>,
}

/// What a coded node decodes to.
#[derive(Clone, Debug, PartialEq)]
pub enum DecodedArrays {
    Mesh(MeshArrays),
    /// `key`, and `keyValue` flat (3 or 4 numbers a value).
    Interpolator {
        key: Vec<f32>,
        key_value: Vec<f32>,
    },
    /// The points of a PointSet, flat (3 numbers a point).
    Points(Vec<f32>),
}

fn flat<const D: usize>(v: &[[f32; D]]) -> Vec<f32> {
    v.iter().flatten().copied().collect()
}

fn split(a: Option<Attribute>) -> (Option<Vec<f32>>, Vec<i32>) {
    match a {
        Some(a) => (Some(flat(&a.values)), a.index),
        None => (None, Vec::new()),
    }
}

/// Decodes one coded node (CodedIndexedFaceSet, CodedPositionInterpolator,
/// CodedOrientationInterpolator or CodedPointSet) to its arrays. The checks that only concern the text edits
/// of `wrlc decode` (a field present to write into) are not made here: a node that
/// [`crate::decode::decode_tree`] rejects may still give arrays.
pub fn decoded_arrays(view: &NodeView<'_>) -> Result<DecodedArrays, DecodeProblem> {
    let ty = view.type_name().map(|t| text_of(&t)).unwrap_or_default();
    let from_read = |e: crate::coded::read::ReadError| DecodeProblem {
        start: e.start,
        end: e.end,
        message: e.message,
    };
    let whole = |message: String| DecodeProblem {
        start: view.0.start(),
        end: view.0.end(),
        message,
    };
    match CodedKind::from_coded(&ty) {
        Some(CodedKind::IndexedFaceSet) => {
            let fields = crate::coded::read::read_coded_ifs(view).map_err(from_read)?;
            let coded = coded_mesh(view, &fields, true)?;
            let mesh = decode_mesh(&coded).map_err(|e| whole(e.to_string()))?;
            // An index without its Color or Normal node stays in the plain node as written.
            let as_written = |v: &[i64]| v.iter().map(|&x| x as i32).collect::<Vec<i32>>();
            let (color, mut color_index) = split(mesh.color);
            if color.is_none() {
                color_index = as_written(&fields.color_index);
            }
            let (normal, mut normal_index) = split(mesh.normal);
            if normal.is_none() {
                normal_index = as_written(&fields.normal_index);
            }
            Ok(DecodedArrays::Mesh(MeshArrays {
                coord_index: mesh.coord_index,
                coord: flat(&mesh.points),
                tex_coord: mesh.tex_coords.map(|t| flat(&t)),
                tex_coord_index: mesh.tex_coord_index,
                color,
                color_index,
                normal,
                normal_index,
            }))
        }
        Some(CodedKind::PointSet) => {
            let fields = crate::coded::read::read_coded_point_set(view).map_err(from_read)?;
            Ok(DecodedArrays::Points(flat(&decoded_points(view, &fields)?)))
        }
        Some(kind) => {
            let orientation = kind == CodedKind::OrientationInterpolator;
            let fields = crate::coded::read::read_coded_interpolator(view, orientation)
                .map_err(from_read)?;
            let (key, key_value, _) = decoded_values(view, &fields, orientation)?;
            Ok(DecodedArrays::Interpolator { key, key_value })
        }
        None => Err(whole(format!("{ty} is not a coded node"))),
    }
}
