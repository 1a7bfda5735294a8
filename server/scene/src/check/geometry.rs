//! Index checks of IndexedFaceSet, IndexedLineSet and PointSet: every index must name an
//! existing point, colour, normal or texture coordinate, and the per-corner index fields
//! must have the face structure of `coordIndex`.

use crate::diagnostic::Diagnostic;
use crate::node_table::NodeDef;
use crate::syntax_view::{NodeView, Value};
use wrl_syntax::{numbers, TokenKind};

/// Numbers written in a value, as (offset in the text, integer), or `None` when they are not
/// all integers (a type error reported elsewhere).
fn ints_of(value: &Value<'_>) -> Option<Vec<(u32, i64)>> {
    let (start, text) = match value {
        Value::NumArray(t) => (t.start(), t.text()),
        Value::Sf(n) | Value::Mf(n) => (n.start(), n.text()),
        _ => return None,
    };
    numbers::words(text).map(|(at, w)| numbers::parse_int(w).map(|v| (start + at as u32, v))).collect()
}

/// How many numbers a value holds (without parsing them).
pub(super) fn count_numbers(value: &Value<'_>) -> usize {
    match value {
        Value::NumArray(t) => t.array_info().count as usize,
        Value::Sf(n) | Value::Mf(n) => n.significant_tokens().filter(|t| t.kind() == TokenKind::Number).count(),
        _ => 0,
    }
}

fn field_ints(view: &NodeView<'_>, name: &str) -> Option<Vec<(u32, i64)>> {
    ints_of(&view.field(name)?.value()?)
}

fn flag(view: &NodeView<'_>, name: &str) -> bool {
    match view.field(name).and_then(|f| f.value()) {
        Some(Value::Sf(n)) => n.significant_tokens().next().is_none_or(|t| t.kind() != TokenKind::KwFalse),
        _ => true,
    }
}

/// Number of values in a property node's array (`Coordinate.point` and the like), or `None`
/// when the field holds no node or the node cannot be found.
fn property_count<'a>(
    view: &NodeView<'a>,
    field: &str,
    array: &str,
    per: usize,
    resolve: &dyn Fn(&Value<'a>) -> Option<NodeView<'a>>,
) -> Option<usize> {
    let node = resolve(&view.field(field)?.value()?)?;
    let count = node.field(array).and_then(|f| f.value()).map(|v| count_numbers(&v)).unwrap_or(0);
    Some(count / per)
}

type Faces = Vec<std::ops::Range<usize>>;

/// Splits an index list at `-1` into ranges of positions.
fn faces(idx: &[(u32, i64)]) -> Faces {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &(_, v)) in idx.iter().enumerate() {
        if v == -1 {
            out.push(start..i);
            start = i + 1;
        }
    }
    if start < idx.len() {
        out.push(start..idx.len());
    }
    out
}

fn range_error(idx: &[(u32, i64)], limit: usize, field: &str, what: &str, out: &mut Vec<Diagnostic>) {
    let bad: Vec<&(u32, i64)> = idx.iter().filter(|&&(_, v)| v < -1 || v >= limit as i64).collect();
    if let Some(&&(at, v)) = bad.first() {
        let len = numbers_len(v);
        let more = if bad.len() > 1 { format!(" ({} indices out of range in all)", bad.len()) } else { String::new() };
        out.push(Diagnostic::error(
            "index-range",
            at,
            at + len,
            format!("{field} index {v} is out of range: there {} {limit} {what}{more}", if limit == 1 { "is" } else { "are" }),
        ));
    }
}

fn numbers_len(v: i64) -> u32 {
    v.to_string().len() as u32
}

pub fn check<'a>(
    def: &NodeDef,
    view: &NodeView<'a>,
    resolve: &dyn Fn(&Value<'a>) -> Option<NodeView<'a>>,
    out: &mut Vec<Diagnostic>,
) {
    match def.name {
        "IndexedFaceSet" => indexed(view, resolve, true, out),
        "IndexedLineSet" => indexed(view, resolve, false, out),
        "PointSet" => {
            let points = property_count(view, "coord", "point", 3, resolve);
            let colors = property_count(view, "color", "color", 3, resolve);
            if let (Some(p), Some(c), Some(f)) = (points, colors, view.field("color")) {
                if c < p {
                    out.push(Diagnostic::error("index-range", f.0.start(), f.0.end(), format!("PointSet has {p} points but only {c} colors")));
                }
            }
        }
        _ => {}
    }
}

fn indexed<'a>(
    view: &NodeView<'a>,
    resolve: &dyn Fn(&Value<'a>) -> Option<NodeView<'a>>,
    is_face_set: bool,
    out: &mut Vec<Diagnostic>,
) {
    let Some(coord_index) = field_ints(view, "coordIndex") else { return };
    let coord_faces = faces(&coord_index);
    let points = property_count(view, "coord", "point", 3, resolve);
    // An empty Coordinate is often filled at run time by a Script; there is nothing to check.
    if let Some(p) = points.filter(|&p| p > 0) {
        range_error(&coord_index, p, "coordIndex", "points", out);
    }
    if is_face_set {
        let degenerate: Vec<&std::ops::Range<usize>> = coord_faces
            .iter()
            .filter(|f| {
                let mut v: Vec<i64> = coord_index[(*f).clone()].iter().map(|c| c.1).collect();
                v.sort_unstable();
                v.dedup();
                v.len() < 3
            })
            .collect();
        if let Some(f) = degenerate.first() {
            let at = coord_index.get(f.start).map(|c| c.0).unwrap_or(0);
            let more = if degenerate.len() > 1 { format!(" ({} such faces)", degenerate.len()) } else { String::new() };
            out.push(Diagnostic::warning("face-degenerate", at, at + 1, format!("face with fewer than 3 distinct vertices{more}")));
        }
        if let Some(tex_index) = field_ints(view, "texCoordIndex").filter(|t| !t.is_empty()) {
            per_corner(&tex_index, &coord_faces, "texCoordIndex", view, out);
            if let Some(t) = property_count(view, "texCoord", "point", 2, resolve).filter(|&t| t > 0) {
                range_error(&tex_index, t, "texCoordIndex", "texture coordinates", out);
            }
        }
    }
    let max_vertex = coord_index.iter().map(|c| c.1).max().unwrap_or(-1);
    let properties: &[(&str, &str, &str, &str, &str)] = if is_face_set {
        &[("color", "color", "colorIndex", "colorPerVertex", "colors"), ("normal", "vector", "normalIndex", "normalPerVertex", "normals")]
    } else {
        &[("color", "color", "colorIndex", "colorPerVertex", "colors")]
    };
    for &(field, array, index_field, per_vertex_flag, what) in properties {
        let Some(count) = property_count(view, field, array, 3, resolve) else { continue };
        if count == 0 {
            continue;
        }
        let per_vertex = flag(view, per_vertex_flag);
        let index = field_ints(view, index_field).unwrap_or_default();
        let place = view.field(field).map(|f| (f.0.start(), f.0.end())).unwrap_or((0, 0));
        if !index.is_empty() {
            if per_vertex {
                per_corner(&index, &coord_faces, index_field, view, out);
            } else if index.len() < coord_faces.len() {
                let f = view.field(index_field).expect("index field present");
                out.push(Diagnostic::error(
                    "index-structure",
                    f.0.start(),
                    f.0.end(),
                    format!("{index_field} has {} entries but there are {} faces ({per_vertex_flag} is FALSE)", index.len(), coord_faces.len()),
                ));
            }
            range_error(&index, count, index_field, what, out);
        } else if per_vertex {
            if max_vertex >= count as i64 {
                out.push(Diagnostic::error(
                    "index-range",
                    place.0,
                    place.1,
                    format!("coordIndex uses vertex {max_vertex} but there are only {count} {what} (one per vertex, no {index_field})"),
                ));
            }
        } else if count < coord_faces.len() {
            out.push(Diagnostic::error(
                "index-range",
                place.0,
                place.1,
                format!("there are {} faces but only {count} {what} (one per face, no {index_field})", coord_faces.len()),
            ));
        }
    }
}

/// A per-corner index must have one entry per corner of every face, with `-1` where
/// `coordIndex` has them.
fn per_corner(index: &[(u32, i64)], coord_faces: &Faces, name: &str, view: &NodeView<'_>, out: &mut Vec<Diagnostic>) {
    let its_faces = faces(index);
    let first_bad = its_faces
        .iter()
        .zip(coord_faces)
        .position(|(a, b)| a.len() != b.len())
        .or_else(|| (its_faces.len() != coord_faces.len()).then(|| its_faces.len().min(coord_faces.len())));
    if let Some(face) = first_bad {
        let f = view.field(name).expect("index field present");
        out.push(Diagnostic::error(
            "index-structure",
            f.0.start(),
            f.0.end(),
            format!(
                "{name} does not match the faces of coordIndex ({} faces against {}; first difference at face {face})",
                its_faces.len(),
                coord_faces.len()
            ),
        ));
    }
}
