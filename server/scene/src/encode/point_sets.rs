//! PointSet → CodedPointSet (docs/coded-format.md §15), by edits inside the node: its type
//! name, the Coordinate's `point` cut to the anchor, and `version`, `pos` and `data` after
//! `coord`. `color` stays as written.

use super::meshes::{step_text, OWN_SIZE_TOLERANCE};
use super::{Coded, Context, Encoded, MeshFormat, NodeOutcome};
use crate::coded::kind::CodedKind;
use crate::coded::write::{insert_field_after, rename_type, replace_value};
use crate::extract::{extract_point_set, find_nodes_in, not_held_by_f32, Found, Refusal};
use wrl_codec::interpolators::{format_f32, PositionValues};
use wrl_codec::points::{encode_point_set, VERSION};

pub(super) fn encode_all(ctx: &Context<'_>, out: &mut Encoded) {
    let kind = CodedKind::PointSet;
    for found in find_nodes_in(ctx.tree, kind.plain(), ctx.selection) {
        if !ctx.steps.next() {
            return;
        }
        let result = encode_one(ctx, &found).and_then(|(edits, detail, max_error)| {
            super::shrinks(ctx, &edits)?;
            out.edits.extend(edits);
            Ok(Coded {
                coded_type: kind.coded(),
                version_3: true,
                detail,
                max_error,
            })
        });
        out.nodes.push(NodeOutcome {
            start: found.node.0.start(),
            end: found.node.0.end(),
            type_name: kind.plain(),
            def_name: found.node.def_name().map(|t| t.text_lossy().into_owned()),
            result,
        });
    }
}

/// The edits, the report line and the largest error of one PointSet.
fn encode_one(
    ctx: &Context<'_>,
    found: &Found<'_>,
) -> Result<(Vec<crate::edit::TextEdit>, String, f64), Refusal> {
    // The integers travel in `data` only (there is no text form to write instead).
    if matches!(
        ctx.options.format,
        MeshFormat::Version1 | MeshFormat::Version2
    ) || !ctx.point_sets_declared
    {
        return Err(Refusal::NeedsVersion3);
    }
    let arrays = extract_point_set(found, &ctx.usage)?;
    let point_field = arrays
        .coordinate
        .field("point")
        .ok_or(Refusal::MissingText("no point field"))?;
    if ctx.options.lossless {
        if let Some((_, word, decoded)) = point_field
            .value()
            .and_then(|v| not_held_by_f32(&v).into_iter().next())
        {
            return Err(Refusal::DigitsBeyondFloat {
                field: "coord.point".into(),
                word,
                decoded,
            });
        }
    }
    let values = if ctx.options.lossless {
        PositionValues::Lossless
    } else {
        match ctx.options.pos_bits {
            Some(b) => PositionValues::Bits(b),
            None => PositionValues::Tolerance(tolerance(ctx, &arrays.points)),
        }
    };
    let (coded, report) = encode_point_set(&arrays.points, &values)?;
    let view = found.node;
    let coord_field = view
        .field("coord")
        .ok_or(Refusal::MissingText("no coord field"))?;
    let text = ctx.tree.text();
    let anchor = coded.anchor.map(format_f32).join(" ");
    let at = coord_field.0.end() as usize;
    let mut fields = String::new();
    for (name, value) in [
        ("version", VERSION.to_string()),
        ("pos", step_text(coded.pos)),
        ("data", format!("\"{}\"", coded.data)),
    ] {
        fields.push_str(
            &String::from_utf8(insert_field_after(text, at, name, &value, ctx.line_end).insert)
                .expect("the fields are ASCII"),
        );
    }
    let edits = vec![
        rename_type(&view, CodedKind::PointSet.coded())
            .ok_or(Refusal::MissingText("no type name"))?,
        replace_value(&point_field, format!("[{anchor}]"))
            .ok_or(Refusal::MissingText("no point value"))?,
        crate::edit::TextEdit::insert_at(at, fields),
    ];
    let detail = format!(
        "{} points, position step {}{}, largest error {:.3e}",
        arrays.points.len(),
        step_text(coded.pos),
        report
            .bits
            .map(|b| format!(" ({b} bits)"))
            .unwrap_or_default(),
        report.max_error
    );
    Ok((edits, detail, report.max_error))
}

/// The position tolerance of a point set: the scene's, but no coarser than what a mesh of the
/// same extent gets (`OWN_SIZE_TOLERANCE` of its own diagonal), so that a small cloud in a
/// large scene keeps its shape.
fn tolerance(ctx: &Context<'_>, points: &[[f64; 3]]) -> f64 {
    let diagonal = (0..3)
        .map(|c| {
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p[c]), hi.max(p[c]))
                });
            (hi - lo).powi(2)
        })
        .sum::<f64>()
        .sqrt();
    let scene = ctx.options.tolerance * ctx.diagonal;
    let own = diagonal * OWN_SIZE_TOLERANCE;
    // A single point, or all at one place: any positive tolerance codes it exactly.
    [scene, own]
        .into_iter()
        .filter(|t| *t > 0.0)
        .fold(f64::INFINITY, f64::min)
        .min(f64::MAX)
}
