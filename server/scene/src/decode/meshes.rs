//! CodedIndexedFaceSet back to IndexedFaceSet: the type name, `coord.point`, `coordIndex`,
//! texture coordinates and their index, and permuted colors and normals are rewritten; the
//! step, `pred`, `iso`, `dup` and `nrm` fields are removed.

use super::{Context, DecodeProblem, Decoded};
use crate::coded::format::INTS_PER_LINE;
use crate::coded::kind::CodedKind;
use crate::coded::read::{float_token, read_coded_ifs, CodedArray, CodedIfsFields, PropertyNode};
use crate::coded::write::{
    indent_at, remove_field, rename_type, replace_value, set_index_list, token_list, vector_list,
};
use crate::edit::TextEdit;
use crate::extract::Found;
use crate::syntax_view::{FieldView, NodeView, Value};
use wrl_codec::mesh::{decode_mesh, v3, Attribute, CodedMesh, CodedPoints, DecodeError};

pub(super) fn decode_all(ctx: &Context<'_>, out: &mut Decoded) {
    ctx.decode_each(CodedKind::IndexedFaceSet.coded(), out, |found| {
        decode_one(ctx, found)
    });
}

fn whole(at: (u32, u32), message: impl Into<String>) -> DecodeProblem {
    DecodeProblem {
        start: at.0,
        end: at.1,
        message: message.into(),
    }
}

/// Splits a coded array into the point structure the codec takes.
fn coded_points<const D: usize>(
    a: &CodedArray,
    step: f32,
    field: &'static str,
    at: (u32, u32),
) -> Result<CodedPoints<D>, DecodeProblem> {
    if !a.ints.len().is_multiple_of(D) {
        return Err(whole(
            at,
            format!(
                "{field}: {} residual numbers, not a multiple of {D}",
                a.ints.len()
            ),
        ));
    }
    let residuals = a
        .ints
        .chunks_exact(D)
        .map(|c| {
            let mut r = [0i32; D];
            for (x, &v) in r.iter_mut().zip(c) {
                *x = i32::try_from(v)
                    .map_err(|_| whole(at, format!("{field}: residual {v} is too large")))?;
            }
            Ok(r)
        })
        .collect::<Result<Vec<_>, DecodeProblem>>()?;
    let raw_values = if step == 0.0 { &a.raw } else { &a.anchor };
    if raw_values.len() % D != 0 {
        return Err(whole(
            at,
            format!(
                "{field}: {} raw numbers, not a multiple of {D}",
                raw_values.len()
            ),
        ));
    }
    let raw: Vec<[f32; D]> = raw_values
        .chunks_exact(D)
        .map(|c| std::array::from_fn(|i| c[i]))
        .collect();
    CodedPoints::from_fields(step, residuals, raw, field).map_err(|e| whole(at, e.to_string()))
}

fn attribute(
    prop: &Option<PropertyNode<'_>>,
    array: &str,
    index: &[i64],
    per_vertex: bool,
    at: (u32, u32),
) -> Result<Option<Attribute>, DecodeProblem> {
    let Some(p) = prop else { return Ok(None) };
    let values = match p.node.field(array).and_then(|f| f.value()) {
        None => Vec::new(),
        Some(v) => f32_values(&v, array, at)?,
    };
    if values.len() % 3 != 0 {
        return Err(whole(
            at,
            format!(
                "{array} holds {} numbers, not a multiple of 3",
                values.len()
            ),
        ));
    }
    let index = index
        .iter()
        .map(|&v| i32::try_from(v).map_err(|_| whole(at, format!("index {v} is too large"))))
        .collect::<Result<_, _>>()?;
    Ok(Some(Attribute {
        values: values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        index,
        per_vertex,
    }))
}

/// The numbers of a float-typed value, each the f32 nearest to its text (not through f64,
/// whose rounding could move a number to the other f32 neighbour).
fn f32_values(
    value: &crate::syntax_view::Value<'_>,
    array: &str,
    at: (u32, u32),
) -> Result<Vec<f32>, DecodeProblem> {
    let text = match value {
        crate::syntax_view::Value::NumArray(t) => t.text(),
        crate::syntax_view::Value::Sf(n) | crate::syntax_view::Value::Mf(n) => n.text(),
        _ => return Err(whole(at, format!("{array} must hold numbers"))),
    };
    wrl_syntax::numbers::words(text)
        .map(|(_, w)| {
            float_token(w).ok_or_else(|| {
                whole(
                    at,
                    format!("'{}' is not a number", String::from_utf8_lossy(w)),
                )
            })
        })
        .collect()
}

fn ints32(values: &[i64], field: &str, at: (u32, u32)) -> Result<Vec<i32>, DecodeProblem> {
    values
        .iter()
        .map(|&v| i32::try_from(v).map_err(|_| whole(at, format!("{field}: {v} is too large"))))
        .collect()
}

/// The codec's fields of a CodedIndexedFaceSet as read, each error on the field it is about;
/// colors and normals only with `attributes` (they change no position, texture coordinate or
/// face: a summary of the node can leave them out).
pub(crate) fn coded_mesh(
    view: &crate::syntax_view::NodeView<'_>,
    f: &CodedIfsFields<'_>,
    attributes: bool,
) -> Result<CodedMesh, DecodeProblem> {
    let span = |name: &str| {
        view.field(name)
            .map_or((view.0.start(), view.0.end()), |x| (x.0.start(), x.0.end()))
    };
    let shared_coord = f.plain.iter().any(|p| p == "coord");
    let coord = match &f.coord {
        // A plain coord (§7.3) is not read: no points are coded.
        None if shared_coord => CodedPoints::Raw(Vec::new()),
        Some(_) => coded_points::<3>(&f.points, f.pos, "coord.point", span("coord"))?,
        None => {
            return Err(whole(
                span("coord"),
                "a CodedIndexedFaceSet needs a Coordinate node",
            ))
        }
    };
    let tex_coord = match &f.tex_coord {
        Some(_) => Some(coded_points::<2>(
            &f.tex_points,
            f.tex,
            "texCoord.point",
            span("texCoord"),
        )?),
        None => None,
    };
    let mut coded = CodedMesh {
        version: f.version as i32,
        coord_index: ints32(&f.coord_index, "coordIndex", span("coordIndex"))?,
        coord,
        pred: i32::try_from(f.pred).map_err(|_| whole(span("pred"), "pred is out of range"))?,
        tex_coord,
        tex_coord_index: ints32(&f.tex_coord_index, "texCoordIndex", span("texCoordIndex"))?,
        iso: i32::try_from(f.iso).map_err(|_| whole(span("iso"), "iso is out of range"))?,
        dup: ints32(&f.dup, "dup", span("dup"))?,
        color: if attributes {
            attribute(
                &f.color,
                "color",
                &f.color_index,
                f.color_per_vertex,
                span("color"),
            )?
        } else {
            None
        },
        normal: if attributes {
            attribute(
                &f.normal,
                "vector",
                &f.normal_index,
                f.normal_per_vertex,
                span("normal"),
            )?
        } else {
            None
        },
        nrm: i32::try_from(f.nrm).map_err(|_| whole(span("nrm"), "nrm is out of range"))?,
        order: ints32(&f.order, "order", span("order"))?,
        // Bounded by the shared Coordinate where the caller can find it (`decode_one`).
        shared_coord: shared_coord.then_some(usize::MAX),
    };
    match (&f.data, coded.version) {
        (Some((data, at)), 3) => {
            v3::from_version_3(&mut coded, data, attributes).map_err(|e| {
                match (e.field, e.index) {
                    ("data", Some(i)) => whole((at + i as u32, at + i as u32 + 1), e.to_string()),
                    ("data", None) => whole(span("data"), e.to_string()),
                    (field, _) => whole(
                        span(field.split('.').next().unwrap_or(field)),
                        e.to_string(),
                    ),
                }
            })?;
        }
        (None, 3) => {
            return Err(whole(
                span("version"),
                "a version 3 node needs its data field",
            ))
        }
        (Some(_), _) => {
            return Err(whole(
                span("data"),
                "only a version 3 node has a data field",
            ))
        }
        _ => {}
    }
    Ok(coded)
}

/// Whether the values a decode error is about came out of a version 3 node's `data` (§14.6),
/// so that the error points there and not at a field the text does not hold (or holds only
/// the anchor of).
fn unpacked_from_data(c: &CodedMesh, field: &str) -> bool {
    c.version == 3
        && match field {
            "coordIndex" | "texCoordIndex" => true,
            "coord.point" => matches!(c.coord, CodedPoints::Grid { .. }),
            "texCoord.point" => matches!(c.tex_coord, Some(CodedPoints::Grid { .. })),
            "normal" | "normal.vector" => c.nrm != 0,
            _ => false,
        }
}

/// Where a codec decode error points: the field it names, and the offending entry in it when
/// it names one.
fn locate(view: &crate::syntax_view::NodeView<'_>, e: &DecodeError) -> (u32, u32) {
    let (holder, field) = match e.field.split_once('.') {
        Some((node_field, array)) => (node_field, Some(array)),
        None => (e.field, None),
    };
    let field_view = match (view.field(holder), field) {
        (Some(f), Some(array)) => match f.value() {
            Some(crate::syntax_view::Value::Node(n)) => {
                crate::syntax_view::NodeView(n).field(array).or(Some(f))
            }
            _ => Some(f),
        },
        (f, _) => f,
    };
    let Some(f) = field_view else {
        return (view.0.start(), view.0.end());
    };
    let value = f.value();
    if let (Some(index), Some(v)) = (e.index, value) {
        let per = if field.is_some() {
            if holder == "texCoord" {
                2
            } else {
                3
            }
        } else {
            1
        };
        let text = &view.0.text()
            [(v.start() - view.0.start()) as usize..(v.end() - view.0.start()) as usize];
        if let Some((at, w)) = wrl_syntax::numbers::words(text).nth(index * per) {
            let s = v.start() + at as u32;
            return (s, s + w.len() as u32);
        }
    }
    (f.0.start(), f.0.end())
}

fn array_of<'a>(prop: &Option<PropertyNode<'a>>, array: &str) -> Option<FieldView<'a>> {
    prop.as_ref().and_then(|p| p.node.field(array))
}

/// How many points the Coordinate of a node with a plain coord has once decoded (§7.3): the
/// bound of its vertex map.
fn shared_point_count(
    ctx: &Context<'_>,
    view: &crate::syntax_view::NodeView<'_>,
) -> Result<usize, DecodeProblem> {
    let field = view.field("coord");
    let at = field.map_or((view.0.start(), view.0.end()), |f| (f.0.start(), f.0.end()));
    let coordinate = match field.and_then(|f| f.value()) {
        Some(Value::Node(n)) => Some(NodeView(n)),
        Some(Value::Use(u)) => {
            let names = ctx
                .names
                .get_or_init(|| crate::names::Index::build(ctx.tree));
            crate::shared_coord::coordinate_of_use(ctx.tree, names, u).map(|(c, _)| c)
        }
        _ => None,
    }
    .filter(|c| c.type_name().is_some_and(|t| t.text() == b"Coordinate"))
    .ok_or_else(|| whole(at, "a plain coord must hold or USE a Coordinate node"))?;
    crate::shared_coord::decoded_point_count(ctx.tree, coordinate).map_err(|m| whole(at, m))
}

fn decode_one(ctx: &Context<'_>, found: &Found<'_>) -> Result<Vec<TextEdit>, DecodeProblem> {
    let view = found.node;
    let fields = read_coded_ifs(&view).map_err(|e| DecodeProblem {
        start: e.start,
        end: e.end,
        message: e.message,
    })?;
    let mut coded = coded_mesh(&view, &fields, true)?;
    if coded.shared_coord.is_some() {
        coded.shared_coord = Some(shared_point_count(ctx, &view)?);
    }
    let mesh = decode_mesh(&coded).map_err(|e| match view.field("data") {
        Some(data) if unpacked_from_data(&coded, e.field) => whole(
            (data.0.start(), data.0.end()),
            format!("data, unpacked {e}"),
        ),
        _ => whole(locate(&view, &e), e.to_string()),
    })?;
    let text = ctx.tree.text();
    let eol = ctx.line_end;
    let inner = |f: &FieldView<'_>| format!("{}  ", indent_at(text, f.0.start() as usize));
    let span = (view.0.start(), view.0.end());
    let mut edits = vec![rename_type(&view, CodedKind::IndexedFaceSet.plain())
        .ok_or_else(|| whole(span, "no type name"))?];

    let flat3: Vec<f32> = mesh.points.iter().flatten().copied().collect();
    if let Some(f) = array_of(&fields.coord, "point") {
        edits.push(
            replace_value(&f, vector_list(&flat3, 3, 6, &inner(&f), eol))
                .ok_or_else(|| whole(span, "coord.point has no value"))?,
        );
    }
    let index: Vec<i64> = mesh.coord_index.iter().map(|&v| v as i64).collect();
    match view.field("coordIndex") {
        Some(f) => edits.push(
            replace_value(&f, token_list(&index, INTS_PER_LINE, &inner(&f), eol))
                .ok_or_else(|| whole(span, "coordIndex has no value"))?,
        ),
        // Version 3 keeps its labels in `data`: the plain node gets its field back.
        None if coded.version == 3 => edits.push(
            set_index_list(
                text,
                &view,
                "coord",
                "coordIndex",
                |f| token_list(&index, INTS_PER_LINE, &inner(f), eol),
                eol,
            )
            .ok_or_else(|| whole(span, "coord has no value"))?,
        ),
        None => return Err(whole(span, "a CodedIndexedFaceSet needs coordIndex")),
    }
    if let (Some(tex), Some(f)) = (&mesh.tex_coords, array_of(&fields.tex_coord, "point")) {
        let flat2: Vec<f32> = tex.iter().flatten().copied().collect();
        edits.push(
            replace_value(&f, vector_list(&flat2, 2, 8, &inner(&f), eol))
                .ok_or_else(|| whole(span, "texCoord.point has no value"))?,
        );
    }
    let ti: Vec<i64> = mesh.tex_coord_index.iter().map(|&v| v as i64).collect();
    if view.field("texCoordIndex").is_some() || (!ti.is_empty() && fields.tex_coord.is_some()) {
        edits.push(
            set_index_list(
                text,
                &view,
                "texCoord",
                "texCoordIndex",
                |f| token_list(&ti, INTS_PER_LINE, &inner(f), eol),
                eol,
            )
            .ok_or_else(|| whole(span, "texCoordIndex has no value"))?,
        );
    }
    for (field, array, index_field, decoded, coded_attr) in [
        ("color", "color", "colorIndex", &mesh.color, &coded.color),
        (
            "normal",
            "vector",
            "normalIndex",
            &mesh.normal,
            &coded.normal,
        ),
    ] {
        let (Some(d), Some(c)) = (decoded, coded_attr) else {
            continue;
        };
        let prop = if field == "color" {
            &fields.color
        } else {
            &fields.normal
        };
        // Bit for bit: a `-0` that decodes to `0` (a normal on the grid) is a change.
        let same = d.values.len() == c.values.len()
            && d.values
                .iter()
                .flatten()
                .zip(c.values.iter().flatten())
                .all(|(a, b)| a.to_bits() == b.to_bits());
        if !same {
            let flat: Vec<f32> = d.values.iter().flatten().copied().collect();
            match (array_of(prop, array), prop) {
                (Some(f), _) => edits.push(
                    replace_value(&f, vector_list(&flat, 3, 8, &inner(&f), eol))
                        .ok_or_else(|| whole(span, "no value"))?,
                ),
                // A version 3 `Normal { }` whose grid vectors came from `data`.
                (None, Some(p)) => {
                    let close = p.node.0.end() as usize - 1;
                    edits.push(TextEdit::insert_at(
                        close,
                        format!("{array} {} ", vector_list(&flat, 3, 8, "", eol)),
                    ));
                }
                (None, None) => {}
            }
        }
        if d.index != c.index {
            let ix: Vec<i64> = d.index.iter().map(|&v| v as i64).collect();
            let list = |f: &FieldView<'_>| token_list(&ix, INTS_PER_LINE, &inner(f), eol);
            edits.push(
                set_index_list(text, &view, field, index_field, list, eol)
                    .ok_or_else(|| whole(span, "no value"))?,
            );
        }
    }
    for name in [
        "version", "pos", "pred", "tex", "iso", "dup", "nrm", "order", "plain", "data",
    ] {
        for f in view
            .fields()
            .filter(|f| f.name().is_some_and(|n| n.text() == name.as_bytes()))
        {
            edits.push(remove_field(text, &f));
        }
    }
    Ok(edits)
}
