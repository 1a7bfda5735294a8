//! CodedPointSet back to PointSet (docs/coded-format.md §15): the type name and the
//! Coordinate's `point` are rewritten, `version`, `pos` and `data` removed; `color` stays.

use super::{problem, Context, DecodeProblem, Decoded};
use crate::coded::kind::CodedKind;
use crate::coded::read::{read_coded_point_set, CodedPointSetFields};
use crate::coded::write::{indent_at, remove_field, rename_type, replace_value, vector_list};
use crate::extract::Found;
use crate::syntax_view::NodeView;
use wrl_codec::interpolators::{CodedNumber, DecodeError};
use wrl_codec::points::decode_point_set;

pub(super) fn decode_all(ctx: &Context<'_>, out: &mut Decoded) {
    ctx.decode_each(CodedKind::PointSet.coded(), out, |found| {
        decode_one(ctx, found)
    });
}

/// The points a CodedPointSet decodes to, each error on the field it is about: a character of
/// `data` that is not base64 at that character, any other error of the stream or of a point
/// unpacked from it at `data`.
pub(crate) fn decoded_points(
    view: &NodeView<'_>,
    fields: &CodedPointSetFields<'_>,
) -> Result<Vec<[f32; 3]>, DecodeProblem> {
    let span = (view.0.start(), view.0.end());
    let field_span = |name: &str| view.field(name).map_or(span, |f| (f.0.start(), f.0.end()));
    let anchor: Vec<CodedNumber> = fields.anchor.iter().map(|&x| CodedNumber::Raw(x)).collect();
    let data = fields.data.as_ref().map_or("", |(t, _)| t.as_str());
    decode_point_set(fields.version as i32, &anchor, fields.pos, data).map_err(|e| {
        match (&e, &fields.data) {
            (DecodeError::Data { at: Some(at), .. }, Some((_, start))) => {
                let at = start + *at as u32;
                problem((at, at + 1), e.to_string())
            }
            (DecodeError::Data { .. } | DecodeError::Unpacked(_), Some(_)) => {
                problem(field_span("data"), e.to_string())
            }
            (DecodeError::BadLength { .. }, _) => problem(field_span("coord"), e.to_string()),
            (DecodeError::BadStep { .. }, _) => problem(field_span("pos"), e.to_string()),
            (DecodeError::UnknownVersion(_), _) => problem(field_span("version"), e.to_string()),
            _ => problem(span, e.to_string()),
        }
    })
}

fn decode_one(
    ctx: &Context<'_>,
    found: &Found<'_>,
) -> Result<Vec<crate::edit::TextEdit>, DecodeProblem> {
    let view = found.node;
    let span = (view.0.start(), view.0.end());
    let from_read = |e: crate::coded::read::ReadError| problem((e.start, e.end), e.message);
    let fields = read_coded_point_set(&view).map_err(from_read)?;
    let points = decoded_points(&view, &fields)?;
    let coordinate = fields
        .coord
        .as_ref()
        .ok_or_else(|| problem(span, "it has no Coordinate node"))?;
    let point_field = coordinate
        .node
        .field("point")
        .ok_or_else(|| problem(span, "its Coordinate has no point field"))?;
    let text = ctx.tree.text();
    let flat: Vec<f32> = points.iter().flatten().copied().collect();
    let indent = format!("{}  ", indent_at(text, point_field.0.start() as usize));
    let mut edits = vec![
        rename_type(&view, CodedKind::PointSet.plain())
            .ok_or_else(|| problem(span, "no type name"))?,
        replace_value(
            &point_field,
            vector_list(&flat, 3, 6, &indent, ctx.line_end),
        )
        .ok_or_else(|| problem(span, "point has no value"))?,
    ];
    for f in view.fields().filter(|f| {
        f.name()
            .is_some_and(|n| matches!(n.text(), b"version" | b"pos" | b"data"))
    }) {
        edits.push(remove_field(text, &f));
    }
    Ok(edits)
}
