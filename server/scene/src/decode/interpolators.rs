//! CodedPositionInterpolator / CodedOrientationInterpolator back to the plain interpolators:
//! the type name, `key` and `keyValue` are rewritten, `ks` and the steps removed.

use super::{problem, Context, DecodeProblem, Decoded};
use crate::coded::format::INTS_PER_LINE;
use crate::coded::kind::CodedKind;
use crate::coded::read::{
    float_token, read_coded_interpolator, CodedInterpolatorFields, ReadError,
};
use crate::coded::write::{
    indent_at, plain_f32, remove_field, rename_type, replace_value, token_list, vector_list,
};
use crate::extract::Found;
use crate::syntax_view::NodeView;
use wrl_codec::interpolators::{
    decode_orientation_interpolator, decode_position_interpolator, packed, CodedNumber,
    CodedOrientationInterpolator, CodedPositionInterpolator, DecodeError,
};

pub(super) fn decode_all(ctx: &Context<'_>, out: &mut Decoded) {
    for kind in CodedKind::INTERPOLATORS {
        let (plain, orientation) = (kind.plain(), kind == CodedKind::OrientationInterpolator);
        ctx.decode_each(kind.coded(), out, |found| {
            decode_one(ctx, found, plain, orientation)
        });
    }
}

fn from_read(e: ReadError) -> DecodeProblem {
    DecodeProblem {
        start: e.start,
        end: e.end,
        message: e.message,
    }
}

fn numbers(
    texts: &[String],
    field: &str,
    at: (u32, u32),
) -> Result<Vec<CodedNumber>, DecodeProblem> {
    texts
        .iter()
        // (A hexadecimal integer, which CodedNumber does not read, as the mesh reader does.)
        .map(|t| {
            CodedNumber::parse(t)
                .or_else(|| float_token(t.as_bytes()).map(CodedNumber::Raw))
                .ok_or_else(|| problem(at, format!("{field}: '{t}' is not a number")))
        })
        .collect()
}

/// The keys and the values (flat, 4 or 3 numbers each) a coded interpolator decodes to, each
/// error on the field it is about: in version 3 a character of `data` that is not base64 at
/// that character, any other error of the stream or of an entry unpacked from it at `data`.
pub(crate) fn decoded_values(
    view: &NodeView<'_>,
    fields: &CodedInterpolatorFields,
    orientation: bool,
) -> Result<(Vec<f32>, Vec<f32>, usize), DecodeProblem> {
    let span = (view.0.start(), view.0.end());
    let field_span = |name: &str| view.field(name).map_or(span, |f| (f.0.start(), f.0.end()));
    let key = numbers(&fields.key, "key", field_span("key"))?;
    let key_value = numbers(&fields.key_value, "keyValue", field_span("keyValue"))?;
    let version = fields.version as i32;
    let ks = i32::try_from(fields.ks).map_err(|_| problem(field_span("ks"), "ks is too large"))?;
    let version_3 =
        version == packed::VERSION_3 || fields.data.as_ref().is_some_and(|(t, _)| !t.is_empty());
    let data = fields.data.as_ref().map_or("", |(t, _)| t.as_str());
    let located = |e: DecodeError| match (&e, &fields.data) {
        (DecodeError::Data { at: Some(at), .. }, Some((_, start))) => {
            let at = start + *at as u32;
            problem((at, at + 1), e.to_string())
        }
        (DecodeError::Data { .. } | DecodeError::Unpacked(_), Some(_)) => {
            problem(field_span("data"), e.to_string())
        }
        _ => problem(span, e.to_string()),
    };
    if orientation {
        let coded = CodedOrientationInterpolator {
            version,
            key,
            ks,
            key_value,
            axs: fields.steps[0],
            ang: fields.steps[1],
        };
        let (k, v) = if version_3 {
            packed::decode_orientation_version_3(&coded, data)
        } else {
            decode_orientation_interpolator(&coded)
        }
        .map_err(located)?;
        Ok((k, v.into_iter().flatten().collect(), 4))
    } else {
        let coded = CodedPositionInterpolator {
            version,
            key,
            ks,
            key_value,
            pos: fields.steps[0],
        };
        let (k, v) = if version_3 {
            packed::decode_position_version_3(&coded, data)
        } else {
            decode_position_interpolator(&coded)
        }
        .map_err(located)?;
        Ok((k, v.into_iter().flatten().collect(), 3))
    }
}

fn decode_one(
    ctx: &Context<'_>,
    found: &Found<'_>,
    plain: &str,
    orientation: bool,
) -> Result<Vec<crate::edit::TextEdit>, DecodeProblem> {
    let view = found.node;
    let span = (view.0.start(), view.0.end());
    let fields = read_coded_interpolator(&view, orientation).map_err(from_read)?;
    let (keys, values, dims) = decoded_values(&view, &fields, orientation)?;
    let text = ctx.tree.text();
    let mut edits = vec![rename_type(&view, plain).ok_or_else(|| problem(span, "no type name"))?];
    for (name, values, dims, per_line) in [
        ("key", &keys, 1, INTS_PER_LINE / 2),
        ("keyValue", &values, dims, 4),
    ] {
        let indent = |f: &crate::syntax_view::FieldView<'_>| {
            format!("{}  ", indent_at(text, f.0.start() as usize))
        };
        match view.field(name) {
            Some(f) => {
                let list = if dims == 1 {
                    let texts: Vec<String> = values.iter().map(|v| plain_f32(*v)).collect();
                    token_list(&texts, per_line, &indent(&f), ctx.line_end)
                } else {
                    vector_list(values, dims, per_line, &indent(&f), ctx.line_end)
                };
                edits.push(
                    replace_value(&f, list)
                        .ok_or_else(|| problem(span, format!("{name} has no value")))?,
                )
            }
            None if values.is_empty() => {}
            None => return Err(problem(span, format!("{name} is missing"))),
        }
    }
    let step_names: &[&str] = if orientation {
        &["ks", "axs", "ang", "version", "data"]
    } else {
        &["ks", "pos", "version", "data"]
    };
    for name in step_names {
        for f in view
            .fields()
            .filter(|f| f.name().is_some_and(|n| n.text() == name.as_bytes()))
        {
            edits.push(remove_field(text, &f));
        }
    }
    Ok(edits)
}
