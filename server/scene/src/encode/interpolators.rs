//! PositionInterpolator → CodedPositionInterpolator and OrientationInterpolator →
//! CodedOrientationInterpolator, by edits inside the node: its type name, the values of `key`
//! and `keyValue`, and the new `ks` and step fields after them.

use super::meshes::{step_text, version_edit};
use super::version_3::{smaller_form, Version3};
use super::{Coded, Context, Encoded, NodeOutcome};
use crate::coded::format::CODED_TOKENS_PER_LINE;
use crate::coded::kind::CodedKind;
use crate::coded::write::{insert_field_after, rename_type, replace_value, token_list};
use crate::extract::{
    extract_interpolator, find_nodes_in, not_held_by_f32, Found, InterpolatorArrays, Refusal,
};
use crate::syntax_view::FieldView;
use wrl_codec::interpolators::{
    encode_orientation_interpolator, encode_position_interpolator, format_f32, packed,
    packed::VERSION_3, CodedNumber, KeyOptions, OrientationOptions, OrientationValues,
    PositionOptions, PositionValues, PrintedNumber,
};

pub(super) fn encode_all(ctx: &Context<'_>, out: &mut Encoded) {
    for kind in CodedKind::INTERPOLATORS {
        let (plain, coded, per) = (
            kind.plain(),
            kind.coded(),
            kind.values_per_key().expect("an interpolator"),
        );
        for found in find_nodes_in(ctx.tree, plain, ctx.selection) {
            if !ctx.steps.next() {
                return;
            }
            let result =
                encode_one(ctx, &found, per).and_then(|(edits, coded_summary, version_3)| {
                    super::shrinks(ctx, &edits)?;
                    out.edits.extend(edits);
                    Ok((coded_summary, version_3))
                });
            let result = result.map(|((detail, max_error), version_3)| Coded {
                coded_type: coded,
                version_3,
                detail,
                max_error,
            });
            out.nodes.push(NodeOutcome {
                start: found.node.0.start(),
                end: found.node.0.end(),
                type_name: plain,
                def_name: found.node.def_name().map(|t| t.text_lossy().into_owned()),
                result,
            });
        }
    }
}

fn key_options(ctx: &Context<'_>) -> KeyOptions {
    if ctx.options.lossless {
        KeyOptions::lossless()
    } else {
        KeyOptions::default()
    }
}

type Edits = Vec<crate::edit::TextEdit>;

fn encode_one(
    ctx: &Context<'_>,
    found: &Found<'_>,
    per: usize,
) -> Result<(Edits, (String, f64), bool), Refusal> {
    let arrays = extract_interpolator(found, &ctx.usage, per)?;
    let view = found.node;
    let (key_field, value_field) = match (view.field("key"), view.field("keyValue")) {
        (Some(k), Some(v)) => (k, v),
        _ => return Err(Refusal::NoKeyOrValue),
    };
    if ctx.options.lossless {
        digits_held(&key_field, "key")?;
        digits_held(&value_field, "keyValue")?;
    }
    let keys: Vec<PrintedNumber<'_>> = arrays
        .keys
        .iter()
        .map(|k| PrintedNumber::new(k.text.as_str(), k.value))
        .collect();
    let mut coding = if per == 3 {
        code_positions(ctx, &keys, &arrays)?
    } else {
        code_orientations(ctx, &keys, &arrays)?
    };
    if coding.max_error == 0.0 {
        // Every value's f32 comes back: what is lost is what the f32 loses of the digits.
        let lost = print_error(&value_field, &arrays.values, per);
        if lost > 0.0 {
            coding.max_error = lost;
            let unit = if per == 3 { "" } else { "°" };
            coding.detail = format!(
                "{}, largest error {lost:.3e}{unit} (digits beyond a float's)",
                coding
                    .detail
                    .rsplit_once(", largest error")
                    .map_or(&*coding.detail, |(d, _)| d)
            );
        }
    }
    let text = ctx.tree.text();
    // Continued lines of coded lists start at column 0 (as for meshes).
    let list = |values: &[CodedNumber]| token_list(values, CODED_TOKENS_PER_LINE, "", ctx.line_end);
    let node_edits = |key: &[CodedNumber],
                      key_value: &[CodedNumber],
                      data: Option<&str>|
     -> Result<Edits, Refusal> {
        let mut edits = vec![
            rename_type(
                &view,
                if per == 3 {
                    CodedKind::PositionInterpolator.coded()
                } else {
                    CodedKind::OrientationInterpolator.coded()
                },
            )
            .ok_or(Refusal::MissingText("no type name"))?,
            replace_value(&key_field, list(key)).ok_or(Refusal::MissingText("no key value"))?,
            replace_value(&value_field, list(key_value))
                .ok_or(Refusal::MissingText("no keyValue value"))?,
            insert_field_after(
                text,
                key_field.0.end() as usize,
                "ks",
                &coding.ks.to_string(),
                ctx.line_end,
            ),
        ];
        if data.is_some() {
            edits.push(
                version_edit(&view, text, VERSION_3, ctx.line_end)
                    .ok_or(Refusal::MissingText("no field"))?,
            );
        }
        for (name, step) in &coding.steps {
            // A lossless step is the integer -d (`pos -6`), as for meshes.
            edits.push(insert_field_after(
                text,
                value_field.0.end() as usize,
                name,
                &step_text(*step),
                ctx.line_end,
            ));
        }
        if let Some(d) = data {
            edits.push(insert_field_after(
                text,
                value_field.0.end() as usize,
                "data",
                &format!("\"{d}\""),
                ctx.line_end,
            ));
        }
        // Two fields inserted at one offset must come out in order: merge them.
        merge_inserts(&mut edits);
        Ok(edits)
    };
    let plain = || node_edits(&coding.key, &coding.key_value, None);
    let packed = || {
        coding
            .packed
            .as_ref()
            .map(|(k, v, d)| node_edits(k, v, Some(d)))
    };
    let declared = ctx.interpolators_version_3_declared[if per == 3 { 0 } else { 1 }];
    let (edits, version_3) = match Version3::for_format(declared, ctx.options.format) {
        Version3::Never => (plain()?, false),
        // Version 3 wherever it shrinks the node; a small node that only its version 1 form
        // shrinks stays coded in version 1 (else `--format 3` would leave it plain, and code
        // fewer nodes than `auto`).
        Version3::Always => match packed().transpose()? {
            Some(three) if super::shrinks(ctx, &three).is_ok() => (three, true),
            _ => (plain()?, false),
        },
        Version3::IfSmaller => match packed().transpose()? {
            None => (plain()?, false),
            Some(three) => smaller_form(ctx, &view, plain()?, three),
        },
    };
    Ok((edits, (coding.detail, coding.max_error), version_3))
}

/// `--lossless` (docs/coded-format.md §11.7): every key and value must come back as the decimal
/// value written; a number with more digits than an f32 holds cannot, and is the refusal.
fn digits_held(field: &FieldView<'_>, name: &str) -> Result<(), Refusal> {
    match field
        .value()
        .and_then(|v| not_held_by_f32(&v).into_iter().next())
    {
        Some((_, word, decoded)) => Err(Refusal::DigitsBeyondFloat {
            field: name.to_string(),
            word,
            decoded,
        }),
        None => Ok(()),
    }
}

/// The largest error between the key values as written and their f32 values as printed: the
/// distance for positions (`per` 3), the angle in degrees between the two rotations for
/// orientations (`per` 4).
fn print_error(field: &FieldView<'_>, written: &[f64], per: usize) -> f64 {
    let Some(value) = field.value() else {
        return 0.0;
    };
    let mut decoded = written.to_vec();
    let mut changed = vec![false; written.len() / per];
    for (i, _, back) in not_held_by_f32(&value) {
        if let (Some(d), Ok(b)) = (decoded.get_mut(i), back.parse::<f64>()) {
            *d = b;
            if let Some(c) = changed.get_mut(i / per) {
                *c = true;
            }
        }
    }
    let mut worst = 0f64;
    for (k, _) in changed.iter().enumerate().filter(|(_, &c)| c) {
        let (a, b) = (
            &written[k * per..(k + 1) * per],
            &decoded[k * per..(k + 1) * per],
        );
        worst = worst.max(if per == 3 {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        } else {
            rotation_angle_between(a, b)
        });
    }
    worst
}

/// The angle, in degrees, of the rotation between two axis-angle rotations.
fn rotation_angle_between(a: &[f64], b: &[f64]) -> f64 {
    let quat = |r: &[f64]| {
        let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let (s, c) = (r[3] / 2.0).sin_cos();
        if n == 0.0 {
            [c, 0.0, 0.0, 0.0]
        } else {
            [c, s * r[0] / n, s * r[1] / n, s * r[2] / n]
        }
    };
    let (p, q) = (quat(a), quat(b));
    let dot: f64 = p.iter().zip(&q).map(|(x, y)| x * y).sum();
    (2.0 * dot.abs().min(1.0).acos()).to_degrees()
}

/// Joins insertions at the same offset, in the order given.
fn merge_inserts(edits: &mut Edits) {
    let mut merged: Edits = Vec::with_capacity(edits.len());
    for e in edits.drain(..) {
        match merged
            .iter_mut()
            .find(|m| m.start == e.start && m.end == e.start && e.end == e.start)
        {
            Some(m) => m.insert.extend_from_slice(&e.insert),
            None => merged.push(e),
        }
    }
    *edits = merged;
}

/// A coded interpolator's fields, its version 3 form (`key`, `keyValue`, `data`; `None` when
/// nothing would move into `data`), and what the report says.
struct Coding {
    key: Vec<CodedNumber>,
    ks: i32,
    key_value: Vec<CodedNumber>,
    steps: Vec<(&'static str, f32)>,
    packed: Option<(Vec<CodedNumber>, Vec<CodedNumber>, String)>,
    detail: String,
    max_error: f64,
}

fn code_positions(
    ctx: &Context<'_>,
    keys: &[PrintedNumber<'_>],
    arrays: &InterpolatorArrays,
) -> Result<Coding, Refusal> {
    let values: Vec<[f64; 3]> = arrays
        .values
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let opts = if ctx.options.lossless {
        PositionOptions::lossless()
    } else {
        let values_opt = match ctx.options.pos_bits {
            Some(b) => PositionValues::Bits(b),
            None if ctx.diagonal > 0.0 => {
                PositionValues::Tolerance(ctx.options.tolerance * ctx.diagonal)
            }
            None => PositionValues::Bits(12),
        };
        PositionOptions {
            keys: key_options(ctx),
            values: values_opt,
        }
    };
    let enc = encode_position_interpolator(keys, &values, &opts)?;
    let r = &enc.report;
    let detail = format!(
        "{} keys, key scale {}{}, position step {}{}, largest error {:.3e}",
        keys.len(),
        r.keys.scale,
        repaired(&r.keys.repaired.len()),
        step_text(r.step),
        r.bits.map(|b| format!(" ({b} bits)")).unwrap_or_default(),
        r.max_error
    );
    let c = enc.coded;
    let packed = packed::position_to_version_3(&c).map(|(v3, d)| (v3.key, v3.key_value, d));
    Ok(Coding {
        key: c.key,
        ks: c.ks,
        key_value: c.key_value,
        steps: vec![("pos", c.pos)],
        packed,
        detail,
        max_error: r.max_error,
    })
}

/// The rotation error of an OrientationInterpolator is the angle tolerance divided by this
/// (docs/coded-format.md §11): rotations compose along a Transform hierarchy, so a limb's end
/// turns by the sum of its joints' errors; a quarter keeps a chain of four animated joints (an
/// H-Anim leg: hip, knee, ankle, toes) within the angle tolerance, which is what a normal may turn.
pub const ROTATION_CHAIN: f64 = 4.0;

fn code_orientations(
    ctx: &Context<'_>,
    keys: &[PrintedNumber<'_>],
    arrays: &InterpolatorArrays,
) -> Result<Coding, Refusal> {
    let values: Vec<[f64; 4]> = arrays
        .values
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect();
    let opts = if ctx.options.lossless {
        OrientationOptions::lossless()
    } else {
        OrientationOptions {
            keys: key_options(ctx),
            values: OrientationValues::Tolerance {
                degrees: ctx.options.angle_tolerance / ROTATION_CHAIN,
            },
        }
    };
    let enc = encode_orientation_interpolator(keys, &values, &opts)?;
    let r = &enc.report;
    let c = enc.coded;
    let max_error = r
        .values
        .max_key_error_deg
        .max(r.values.max_interpolated_error_deg);
    let detail = format!(
        "{} keys, key scale {}{}, axis step {}, angle step {}, largest error {:.3}°",
        keys.len(),
        r.keys.scale,
        repaired(&r.keys.repaired.len()),
        format_f32(c.axs),
        format_f32(c.ang),
        max_error
    );
    let packed = packed::orientation_to_version_3(&c).map(|(v3, d)| (v3.key, v3.key_value, d));
    Ok(Coding {
        key: c.key,
        ks: c.ks,
        key_value: c.key_value,
        steps: vec![("axs", c.axs), ("ang", c.ang)],
        packed,
        detail,
        max_error,
    })
}

fn repaired(n: &usize) -> String {
    if *n == 0 {
        String::new()
    } else {
        format!(" ({n} keys repaired)")
    }
}
