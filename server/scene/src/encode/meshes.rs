//! IndexedFaceSet → CodedIndexedFaceSet by edits inside the node: its type name, the values of
//! `coord.point`, `coordIndex`, `texCoord.point`, `texCoordIndex` and of permuted colors and
//! normals, and the new step fields. Every other field, comment and DEF name stays.

use super::version_3::{smaller_form, Version3};
use super::{Coded, Context, Encoded, NodeOutcome};
use crate::coded::format::CODED_TOKENS_PER_LINE;
use crate::coded::kind::CodedKind;
use crate::coded::write::{
    indent_at, insert_field_after, plain_f32, rename_type, replace_value, set_index_list,
    token_list,
};
use crate::edit::TextEdit;
use crate::extract::{
    extract_ifs, extract_shared_coord_user, find_nodes_in, not_held_by_f32, Found, IfsArrays,
    Refusal,
};
use crate::syntax_view::{FieldView, NodeView, Value};
use wrl_codec::interpolators::format_f32;
use wrl_codec::mesh::{
    encode_mesh_report, normals, Attribute, CodedPoints, GeometryCoding, MeshInput, MeshOptions,
    PredictorChoice,
};

/// Fields an IndexedFaceSet may have that its coded node can hold.
const HOLDABLE: [&str; 14] = [
    "coord",
    "coordIndex",
    "texCoord",
    "texCoordIndex",
    "color",
    "colorIndex",
    "colorPerVertex",
    "normal",
    "normalIndex",
    "normalPerVertex",
    "ccw",
    "convex",
    "solid",
    "creaseAngle",
];

/// Which predictor to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Predictor {
    Delta,
    Parallelogram,
}

pub(super) fn encode_all(ctx: &Context<'_>, out: &mut Encoded) {
    for found in find_nodes_in(ctx.tree, CodedKind::IndexedFaceSet.plain(), ctx.selection) {
        if !ctx.steps.next() {
            return;
        }
        let result = encode_one(ctx, &found).and_then(|(edits, coded)| {
            super::shrinks(ctx, &edits)?;
            out.edits.extend(edits);
            Ok(coded)
        });
        out.nodes.push(NodeOutcome {
            start: found.node.0.start(),
            end: found.node.0.end(),
            type_name: CodedKind::IndexedFaceSet.plain(),
            def_name: found.node.def_name().map(|t| t.text_lossy().into_owned()),
            result,
        });
    }
}

fn f32s<const N: usize>(v: &[[f64; N]]) -> Vec<[f32; N]> {
    v.iter().map(|p| p.map(|x| x as f32)).collect()
}

fn attribute(values: &Option<Vec<[f64; 3]>>, index: &[i32], per_vertex: bool) -> Option<Attribute> {
    values.as_ref().map(|v| Attribute {
        values: f32s(v),
        index: index.to_vec(),
        per_vertex,
    })
}

pub(crate) fn mesh_input(a: &IfsArrays) -> MeshInput {
    MeshInput {
        points: f32s(&a.points),
        coord_index: a.coord_index.clone(),
        tex_coords: a.tex_points.as_ref().map(|t| f32s(t)),
        tex_coord_index: a.tex_index.clone(),
        color: attribute(&a.colors, &a.color_index, a.color_per_vertex),
        normal: attribute(&a.normals, &a.normal_index, a.normal_per_vertex),
    }
}

pub(crate) fn options(ctx: &Context<'_>, a: &IfsArrays) -> MeshOptions {
    options_and_bound(ctx, a).0
}

/// The options, and which rule bounds the position error when the tolerance chooses the bits.
fn options_and_bound(ctx: &Context<'_>, a: &IfsArrays) -> (MeshOptions, Option<Bound>) {
    let o = ctx.options;
    let (lossy, bound) = match o.pos_bits {
        Some(bits) => (GeometryCoding::Bits(bits), None),
        None if ctx.diagonal > 0.0 => {
            let (tolerance, bound) =
                position_tolerance(o.tolerance * ctx.diagonal, a, o.angle_tolerance);
            (GeometryCoding::AutoBits { tolerance }, Some(bound))
        }
        None => (GeometryCoding::Bits(12), None),
    };
    let positions = lossless_or(o.lossless, a.point_decimals, lossy);
    let tex_coords = lossless_or(
        o.lossless,
        a.tex_decimals,
        GeometryCoding::Bits(o.tex_bits.unwrap_or(10)),
    );
    let predictor = match o.predictor {
        Some(Predictor::Delta) => PredictorChoice::Delta,
        Some(Predictor::Parallelogram) => PredictorChoice::Parallelogram,
        None => PredictorChoice::Auto,
    };
    // Version 2 only where the file's declaration (if it has one) knows it; normals go on the
    // grid only where nothing else sees the Normal node, and not in lossless mode.
    let grid_normals = ctx.version_2_declared && !o.lossless && !o.raw_normals && a.normals_owned;
    let normal_scale = if grid_normals {
        normals::scale_for_angle(o.angle_tolerance)
    } else {
        0
    };
    let options = MeshOptions {
        positions,
        tex_coords,
        predictor,
        normal_scale,
        face_constant_indices: ctx.version_2_declared,
        keep_vertex_order: a.shared_coord.is_some() || !a.plain.is_empty(),
        shared_coord: a.coord_use.is_some(),
        // Lossless coding rewrites no indexed values (their digits are not checked), and
        // --raw-normals leaves the normals as written.
        values_per_face: [
            a.colors_owned && !o.lossless,
            a.normals_owned && !o.lossless && !o.raw_normals,
        ],
        ..MeshOptions::default()
    };
    (options, bound)
}

/// The largest position error of a mesh at the default (tolerance-driven) coding, as a fraction of
/// the diagonal of its own bounding box, whatever the scene's tolerance (docs/coded-format.md
/// §11.11): a small part of a large scene keeps its shape (a 2 cm box in a 10 m room moves its
/// corners by at most 1/1000 of its size), and so its generated normals and which of its edges
/// `creaseAngle` smooths; a Transform may scale it up.
pub const OWN_SIZE_TOLERANCE: f64 = 1e-3;

/// The most bits over its own extent that [`GENERATED_NORMAL_SHARE`]'s rule gives a mesh: the
/// paper's default precision, so that a dense mesh (whose short edges are tiny against its box)
/// is not driven to lossless by it.
pub const MAX_SHAPE_BITS: u32 = 12;

/// Which share of a mesh's edges (the shortest ones) may turn its faces by more than the angle
/// tolerance when the browser generates its normals: the 5th percentile of the edge lengths sets
/// the step, so a few sliver edges do not set it alone.
pub const GENERATED_NORMAL_SHARE: f64 = 0.05;

/// Which rule set a mesh's position tolerance (the encode report names it after the bits).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Bound {
    /// `--tolerance` times the scene's diagonal.
    Scene,
    /// [`OWN_SIZE_TOLERANCE`] of the mesh's own diagonal.
    OwnSize,
    /// The angle tolerance across the short edges of a mesh with generated normals.
    GeneratedNormals,
}

impl Bound {
    fn describe(self) -> &'static str {
        match self {
            Bound::Scene => "scene tolerance",
            Bound::OwnSize => "1/1000 of its own size",
            Bound::GeneratedNormals => "generated normals",
        }
    }
}

/// A mesh's position tolerance (docs/coded-format.md §11.11) and the rule that set it: the
/// scene's, but no coarser than [`OWN_SIZE_TOLERANCE`] of the diagonal of the mesh's own box;
/// and, where the browser generates the normals (no Normal node), no coarser than what turns a
/// face by the angle tolerance across its short edges (an error e across an edge of length l
/// turns the face by about e / l), down to what [`MAX_SHAPE_BITS`] bits over its largest extent
/// guarantee (half a step on each axis: sqrt(3)/2 of a step).
pub(crate) fn position_tolerance(
    scene_tolerance: f64,
    a: &IfsArrays,
    angle_degrees: f64,
) -> (f64, Bound) {
    let range = largest_extent(&a.points);
    if range <= 0.0 {
        return (scene_tolerance, Bound::Scene);
    }
    let step_tolerance = |bits: u32| range / ((1u64 << bits) - 1) as f64 * 3f64.sqrt() / 2.0;
    let own = own_diagonal(&a.points) * OWN_SIZE_TOLERANCE;
    let mut bound = if own < scene_tolerance {
        (own, Bound::OwnSize)
    } else {
        (scene_tolerance, Bound::Scene)
    };
    if a.normals.is_none() {
        if let Some(short) = short_edge(&a.points, &a.coord_index) {
            let shape =
                (short * angle_degrees.to_radians().sin()).max(step_tolerance(MAX_SHAPE_BITS));
            if shape < bound.0 {
                bound = (shape, Bound::GeneratedNormals);
            }
        }
    }
    bound
}

/// The diagonal of the box around the points.
fn own_diagonal(points: &[[f64; 3]]) -> f64 {
    (0..3)
        .map(|c| {
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p[c]), hi.max(p[c]))
                });
            if hi >= lo {
                (hi - lo).powi(2)
            } else {
                0.0
            }
        })
        .sum::<f64>()
        .sqrt()
}

/// The largest per-coordinate extent of the points.
fn largest_extent(points: &[[f64; 3]]) -> f64 {
    let mut range = 0f64;
    for c in 0..3 {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[c]), hi.max(p[c]))
            });
        if hi >= lo {
            range = range.max(hi - lo);
        }
    }
    range
}

/// The [`GENERATED_NORMAL_SHARE`] percentile of the lengths of the faces' edges (zero-length
/// ones left out: they make no face), or `None` when there is no such edge.
fn short_edge(points: &[[f64; 3]], coord_index: &[i32]) -> Option<f64> {
    let at = |i: i32| usize::try_from(i).ok().and_then(|i| points.get(i));
    let mut lengths = Vec::new();
    for face in coord_index.split(|&i| i < 0) {
        for (k, &i) in face.iter().enumerate() {
            let j = face[(k + 1) % face.len()];
            if let (Some(p), Some(q)) = (at(i), at(j)) {
                let l =
                    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
                if l > 0.0 {
                    lengths.push(l);
                }
            }
        }
    }
    if lengths.is_empty() {
        return None;
    }
    let k = ((lengths.len() as f64 * GENERATED_NORMAL_SHARE) as usize).min(lengths.len() - 1);
    let (_, short, _) = lengths.select_nth_unstable_by(k, f64::total_cmp);
    Some(*short)
}

/// How much larger (in the codec's estimate of the residual text's gzip size) the lossless
/// decimal grid may be than the lossy coding and still be chosen without `--lossless`
/// (docs/coded-format.md §11.11: 0 and 0.1 measure the same on the corpus, 0.25 is worse; 0.1
/// buys exactness for a little).
pub const LOSSLESS_MAX_GROWTH: f64 = 0.1;

/// With `--lossless`: the decimal grid when the node's numbers have at most 9 decimals, raw
/// floats otherwise. Without it: `lossy`, or the decimal grid when that is not much larger.
fn lossless_or(lossless: bool, decimals: Option<u32>, lossy: GeometryCoding) -> GeometryCoding {
    match (lossless, decimals.filter(|&d| d <= 9), lossy) {
        (true, Some(decimals), _) => GeometryCoding::Lossless { decimals },
        (true, None, _) => GeometryCoding::Raw,
        (false, Some(decimals), GeometryCoding::Bits(bits)) => GeometryCoding::PreferLossless {
            decimals,
            bits,
            max_growth: LOSSLESS_MAX_GROWTH,
        },
        (false, Some(decimals), GeometryCoding::AutoBits { tolerance }) => {
            GeometryCoding::PreferLosslessWithin {
                decimals,
                tolerance,
                max_growth: LOSSLESS_MAX_GROWTH,
            }
        }
        (false, _, lossy) => lossy,
    }
}

/// The text of a coded point array: residuals, then the raw anchor; or raw points.
pub(crate) fn points_text<const D: usize>(
    points: &CodedPoints<D>,
    indent: &str,
    line_end: &str,
) -> String {
    token_list(
        &points.point_tokens(),
        CODED_TOKENS_PER_LINE,
        indent,
        line_end,
    )
}

/// A step field's text: a float, or the integer -d of the decimal grid.
pub(crate) fn step_text(step: f32) -> String {
    if step < 0.0 {
        format!("{}", step as i32)
    } else {
        format_f32(step)
    }
}

/// Permuted colors or normals: the numbers as a plain file prints them (grid normals are
/// integers, which print so too), in long lines without `,` between vectors (that compresses
/// better after gzip, docs/coded-format.md §11.11).
fn vectors_text(values: &[[f32; 3]], indent: &str, line_end: &str) -> String {
    let tokens: Vec<String> = values.iter().flatten().map(|&x| plain_f32(x)).collect();
    token_list(&tokens, CODED_TOKENS_PER_LINE, indent, line_end)
}

/// The `version 2` field, written first in the node (coding-spec §8.4): before its first
/// field, on a line of its own when that field starts its line.
pub(super) fn version_edit(
    view: &NodeView<'_>,
    text: &[u8],
    version: i32,
    eol: &str,
) -> Option<TextEdit> {
    let first = view.fields().next()?;
    let at = first.0.start() as usize;
    let line_start = text[..at]
        .iter()
        .rposition(|&b| b == b'\n' || b == b'\r')
        .map_or(0, |i| i + 1);
    let starts_line = text[line_start..at]
        .iter()
        .all(|&b| b == b' ' || b == b'\t');
    let after = if starts_line {
        format!("{eol}{}", indent_at(text, at))
    } else {
        " ".to_string()
    };
    Some(TextEdit::insert_at(at, format!("version {version}{after}")))
}

fn encode_one(ctx: &Context<'_>, found: &Found<'_>) -> Result<(Vec<TextEdit>, Coded), Refusal> {
    let view = found.node;
    if let Some(f) = view
        .fields()
        .filter_map(|f| f.name())
        .find(|n| !HOLDABLE.iter().any(|h| h.as_bytes() == n.text()))
    {
        return Err(Refusal::UnholdableField {
            name: f.text_lossy().into_owned(),
        });
    }
    let arrays = match view.field("coord").and_then(|f| f.value()) {
        Some(Value::Use(u)) if ctx.plain_allowed => {
            let (coordinate, name) = crate::shared_coord::coordinate_of_use(
                ctx.tree, &ctx.names, u,
            )
            .ok_or(Refusal::SharedByUse {
                field: "coord".to_string(),
            })?;
            extract_shared_coord_user(found, &ctx.usage, coordinate, &name)?
        }
        _ => extract_ifs(found, &ctx.usage)?,
    };
    if let Some(name) = arrays.shared_coord.as_ref().filter(|_| !ctx.order_allowed) {
        return Err(Refusal::SharedOrRouted {
            field: "coord".to_string(),
            name: name.clone(),
        });
    }
    if !arrays.plain.is_empty() && !ctx.plain_allowed {
        return Err(Refusal::BoundWithIs {
            fields: Some(arrays.plain.join(", ")),
        });
    }
    if arrays.points.is_empty() {
        return Err(Refusal::NoPoints);
    }
    if ctx.options.lossless {
        digits_held(&view, &arrays)?;
    }
    let (options, bound) = options_and_bound(ctx, &arrays);
    let (coded, report) = encode_mesh_report(&mesh_input(&arrays), &options)?;
    let position_error = if report.position_error == 0.0 {
        print_error(&view, &arrays)
    } else {
        report.position_error
    };
    // A shared Coordinate keeps all its points in the text (version 3 would leave only the
    // anchor there, and the other users read the node as it is until it is decoded).
    let version_3 = match Version3::for_format(ctx.version_3_declared, ctx.options.format) {
        _ if arrays.shared_coord.is_some() || arrays.coord_use.is_some() => Version3::Never,
        choice => choice,
    };
    let (edits, version_3) = match version_3 {
        Version3::Never => (node_edits(ctx, &view, &arrays, &coded, None)?, false),
        Version3::Always => {
            let (c3, data) = wrl_codec::mesh::v3::to_version_3(&coded);
            (node_edits(ctx, &view, &arrays, &c3, Some(&data))?, true)
        }
        Version3::IfSmaller => {
            let plain = node_edits(ctx, &view, &arrays, &coded, None)?;
            let (c3, data) = wrl_codec::mesh::v3::to_version_3(&coded);
            let packed = node_edits(ctx, &view, &arrays, &c3, Some(&data))?;
            smaller_form(ctx, &view, plain, packed)
        }
    };
    let faces = report.face_source.len();
    if let Some(name) = &arrays.coord_use {
        let detail = format!(
            "{faces} faces, {} components, on the points of '{name}' (coord USE)",
            report.components
        );
        return Ok((
            edits,
            Coded {
                coded_type: CodedKind::IndexedFaceSet.coded(),
                version_3,
                detail,
                max_error: 0.0,
            },
        ));
    }
    let normals_note = if coded.nrm != 0 {
        format!(", normals within {:.2}°", report.normal_error)
    } else {
        String::new()
    };
    let detail = format!(
        "{} points, {} faces, {} components, {}, {}, largest error {:.3e}{normals_note}",
        coded.coord.len(),
        faces,
        report.components,
        match (report.position_bits, coded.coord.step_field()) {
            (Some(b), _) => match bound {
                Some(bound) => format!("{b} position bits ({})", bound.describe()),
                None => format!("{b} position bits"),
            },
            // The decimal grid (`pos -d`), or step 1 for integers (d = 0), when every number
            // comes back as written.
            (None, s) if s != 0.0 && position_error == 0.0 => "lossless".to_string(),
            (None, s) if s < 0.0 => format!("decimal grid 10^{}", s as i32),
            (None, s) if s != 0.0 => "integer grid".to_string(),
            _ => "raw positions".to_string(),
        },
        if coded.pred == 1 {
            "parallelogram"
        } else {
            "delta"
        },
        position_error
    );
    Ok((
        edits,
        Coded {
            coded_type: CodedKind::IndexedFaceSet.coded(),
            version_3,
            detail,
            max_error: position_error,
        },
    ))
}

/// The edits that turn the IFS into the coded node `coded`; with `data`, its version 3 form
/// (§14.6: the labels, residuals, texture bits and grid normals are in `data`).
fn node_edits(
    ctx: &Context<'_>,
    view: &NodeView<'_>,
    arrays: &IfsArrays,
    coded: &wrl_codec::mesh::CodedMesh,
    data: Option<&str>,
) -> Result<Vec<TextEdit>, Refusal> {
    let view = *view;
    let text = ctx.tree.text();
    let eol = ctx.line_end;
    // Continued lines of coded lists start at column 0: indentation there costs 2-3% after
    // gzip and helps nobody read residuals.
    let inner = |_: &FieldView<'_>| String::new();
    let mut edits = vec![rename_type(&view, CodedKind::IndexedFaceSet.coded())
        .ok_or(Refusal::MissingText("no type name"))?];
    if coded.version != 1 {
        edits.push(
            version_edit(&view, text, coded.version, eol)
                .ok_or(Refusal::MissingText("no field"))?,
        );
    }

    // A USE'd Coordinate (§7.3) stays as it is: its points are another node's.
    if arrays.coord_use.is_none() {
        let coord_point = property_array(&view, "coord", "point")
            .ok_or(Refusal::MissingText("its Coordinate has no point field"))?;
        edits.push(
            replace_value(
                &coord_point,
                points_text(&coded.coord, &inner(&coord_point), eol),
            )
            .ok_or(Refusal::MissingText("no point value"))?,
        );
    }
    let coord_index = view
        .field("coordIndex")
        .ok_or(Refusal::MissingText("it has no coordIndex"))?;
    let labels: Vec<i64> = coded.coord_index.iter().map(|&v| v as i64).collect();
    if data.is_none() {
        edits.push(
            replace_value(
                &coord_index,
                token_list(&labels, CODED_TOKENS_PER_LINE, &inner(&coord_index), eol),
            )
            .ok_or(Refusal::MissingText("no coordIndex value"))?,
        );
    }
    let mut after_index = match arrays.coord_use {
        Some(_) => String::new(),
        None => format!(
            "{eol}{}pos {}",
            indent_at(text, coord_index.0.start() as usize),
            step_text(coded.coord.step_field())
        ),
    };
    let mut more = |name: &str, value: String| {
        after_index.push_str(&format!(
            "{eol}{}{name} {value}",
            indent_at(text, coord_index.0.start() as usize)
        ));
    };
    if coded.pred != 0 {
        more("pred", coded.pred.to_string());
    }
    if coded.iso != 0 {
        more("iso", coded.iso.to_string());
    }
    if !coded.dup.is_empty() {
        let dup: Vec<i64> = coded.dup.iter().map(|&v| v as i64).collect();
        more(
            "dup",
            token_list(&dup, CODED_TOKENS_PER_LINE, &inner(&coord_index), eol),
        );
    }
    if !coded.order.is_empty() {
        let order: Vec<i64> = coded.order.iter().map(|&v| v as i64).collect();
        more(
            "order",
            token_list(&order, CODED_TOKENS_PER_LINE, &inner(&coord_index), eol),
        );
    }
    if !arrays.plain.is_empty() {
        let names: Vec<String> = arrays.plain.iter().map(|p| format!("\"{p}\"")).collect();
        more("plain", format!("[{}]", names.join(" ")));
    }
    edits.push(match data {
        None => TextEdit::insert_at(coord_index.0.end() as usize, after_index),
        // Version 3: `data` takes the place of coordIndex.
        Some(d) => TextEdit {
            start: coord_index.0.start() as usize,
            end: coord_index.0.end() as usize,
            insert: format!("data \"{d}\"{after_index}").into_bytes(),
        },
    });

    if let Some(tex) = &coded.tex_coord {
        let tex_point = property_array(&view, "texCoord", "point").ok_or(Refusal::MissingText(
            "its TextureCoordinate has no point field",
        ))?;
        edits.push(
            replace_value(&tex_point, points_text(tex, &inner(&tex_point), eol))
                .ok_or(Refusal::MissingText("no texCoord point value"))?,
        );
        let after = match view.field("texCoordIndex") {
            // Version 3: the bits are in `data`, and `tex` takes the place of the field.
            Some(ti) if data.is_some() => {
                edits.push(TextEdit {
                    start: ti.0.start() as usize,
                    end: ti.0.end() as usize,
                    insert: format!("tex {}", step_text(tex.step_field())).into_bytes(),
                });
                None
            }
            Some(ti) => {
                let bits: Vec<i64> = coded.tex_coord_index.iter().map(|&v| v as i64).collect();
                edits.push(
                    replace_value(
                        &ti,
                        token_list(&bits, CODED_TOKENS_PER_LINE, &inner(&ti), eol),
                    )
                    .ok_or(Refusal::MissingText("no texCoordIndex value"))?,
                );
                Some(ti.0.end())
            }
            None => Some(view.field("texCoord").expect("texCoord present").0.end()),
        };
        if let Some(after) = after {
            edits.push(insert_field_after(
                text,
                after as usize,
                "tex",
                &step_text(tex.step_field()),
                eol,
            ));
        }
    }
    for (field, array, index_field, coded_attr, original) in [
        (
            "color",
            "color",
            "colorIndex",
            &coded.color,
            attribute(&arrays.colors, &arrays.color_index, arrays.color_per_vertex),
        ),
        (
            "normal",
            "vector",
            "normalIndex",
            &coded.normal,
            attribute(
                &arrays.normals,
                &arrays.normal_index,
                arrays.normal_per_vertex,
            ),
        ),
    ] {
        let (Some(c), Some(o)) = (coded_attr, original) else {
            continue;
        };
        if c.values != o.values {
            let f = property_array(&view, field, array).ok_or_else(|| Refusal::MissingArray {
                field: field.to_string(),
                array: array.to_string(),
            })?;
            edits.push(
                replace_value(&f, vectors_text(&c.values, &inner(&f), eol))
                    .ok_or(Refusal::MissingText("no value"))?,
            );
        }
        if field == "normal" && coded.nrm != 0 {
            let after = view.field("normal").expect("normal field present");
            edits.push(insert_field_after(
                text,
                after.0.end() as usize,
                "nrm",
                &coded.nrm.to_string(),
                eol,
            ));
        }
        if c.per_vertex != o.per_vertex {
            // Values per face in place of an index (codec `values_per_face`).
            let flag = format!("{field}PerVertex");
            let value = if c.per_vertex { "TRUE" } else { "FALSE" };
            match view.field(&flag) {
                Some(f) => edits.push(
                    replace_value(&f, value.to_string())
                        .ok_or(Refusal::MissingText("no flag value"))?,
                ),
                None => {
                    let after = view.field(field).expect("attribute field present");
                    edits.push(insert_field_after(
                        text,
                        after.0.end() as usize,
                        &flag,
                        value,
                        eol,
                    ));
                }
            }
        }
        if c.index != o.index {
            let index: Vec<i64> = c.index.iter().map(|&v| v as i64).collect();
            let list =
                |f: &FieldView<'_>| token_list(&index, CODED_TOKENS_PER_LINE, &inner(f), eol);
            edits.push(
                set_index_list(text, &view, field, index_field, list, eol)
                    .ok_or(Refusal::MissingText("no value"))?,
            );
        }
    }
    Ok(edits)
}

/// `--lossless` (docs/coded-format.md §11.7): every number of an array that coding rewrites
/// must come back as the decimal value written. Decoded values are f32 (§2.2, §6.6), so a
/// number with more digits than an f32 holds cannot; the first such number is the refusal, and
/// the node stays as written. Colors and normals are rewritten only where they are permuted (no
/// index refers into them).
fn digits_held(view: &NodeView<'_>, arrays: &IfsArrays) -> Result<(), Refusal> {
    for (field, array, rewritten) in [
        ("coord", "point", true),
        ("texCoord", "point", true),
        ("color", "color", arrays.color_index.is_empty()),
        ("normal", "vector", arrays.normal_index.is_empty()),
    ] {
        let Some(value) = rewritten
            .then(|| property_array(view, field, array))
            .flatten()
            .and_then(|f| f.value())
        else {
            continue;
        };
        if let Some((_, word, decoded)) = not_held_by_f32(&value).into_iter().next() {
            return Err(Refusal::DigitsBeyondFloat {
                field: format!("{field}.{array}"),
                word,
                decoded,
            });
        }
    }
    Ok(())
}

/// The largest distance between a point as written and as decoded when the coder gives back
/// every point's f32 exactly (an error of 0 against the f32 values): what the f32 itself
/// loses of the written digits, over the points the faces use (docs/coded-format.md §11.7).
fn print_error(view: &NodeView<'_>, arrays: &IfsArrays) -> f64 {
    let Some(value) = property_array(view, "coord", "point").and_then(|f| f.value()) else {
        return 0.0;
    };
    let mut used = vec![false; arrays.points.len()];
    for &i in &arrays.coord_index {
        if let Some(u) = usize::try_from(i).ok().and_then(|i| used.get_mut(i)) {
            *u = true;
        }
    }
    let mut squares = vec![0f64; arrays.points.len()];
    for (i, _, decoded) in not_held_by_f32(&value) {
        let (p, c) = (i / 3, i % 3);
        if let (Some(s), Some(&x), Ok(y)) = (
            squares.get_mut(p),
            arrays.points.get(p).map(|q| &q[c]),
            decoded.parse::<f64>(),
        ) {
            *s += (x - y).powi(2);
        }
    }
    squares
        .iter()
        .zip(&used)
        .filter(|(_, &u)| u)
        .fold(0f64, |m, (s, _)| m.max(*s))
        .sqrt()
}

/// The array field of a property node held (not USE'd) by `field`.
fn property_array<'a>(view: &NodeView<'a>, field: &str, array: &str) -> Option<FieldView<'a>> {
    match view.field(field)?.value()? {
        Value::Node(n) => NodeView(n).field(array),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use crate::decode::decode_tree;
    use crate::edit::apply_edits;
    use crate::encode::{encode_tree, EncodeOptions, MeshFormat};
    use crate::extract::IfsArrays;

    /// The default options, coding every node whether or not that makes it smaller.
    fn every_node() -> EncodeOptions {
        EncodeOptions {
            only_if_smaller: false,
            ..EncodeOptions::default()
        }
    }

    /// The plain text a coded text decodes to.
    fn decoded_text(coded: Vec<u8>) -> String {
        let coded_tree = wrl_syntax::parse(coded);
        String::from_utf8(apply_edits(
            coded_tree.text(),
            &decode_tree(&coded_tree).edits,
        ))
        .unwrap()
    }

    /// A cube whose faces each have one normal, written per corner (as KiCad does), in a
    /// Normal node `normal` (inline, or DEF'd and USE'd by a second shape).
    fn cube_with_normals(shared: bool) -> String {
        let normal = if shared { "DEF N Normal" } else { "Normal" };
        let other = if shared {
            "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } coordIndex [0 1 2 -1] normal USE N normalIndex [0 0 0 -1] } }\n"
        } else {
            ""
        };
        format!(
            "#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{\n  coord Coordinate {{ point [ 0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1 ] }}\n  coordIndex [ 0 1 3 2 -1 4 6 7 5 -1 0 4 5 1 -1 2 3 7 6 -1 0 2 6 4 -1 1 5 7 3 -1 ]\n  normal {normal} {{ vector [ -1 0 0, 1 0 0, 0 -0.999 0.0447, 0 1 0, 0 0 -1, 0 0 1 ] }}\n  normalIndex [ 0 0 0 0 -1 1 1 1 1 -1 2 2 2 2 -1 3 3 3 3 -1 4 4 4 4 -1 5 5 5 5 -1 ]\n}} }}\n{other}"
        )
    }

    fn code(src: &str, opts: &EncodeOptions) -> (String, String) {
        let tree = wrl_syntax::parse(src.as_bytes().to_vec());
        let enc = encode_tree(
            &tree,
            &EncodeOptions {
                only_if_smaller: false,
                ..opts.clone()
            },
        );
        // (The IndexedFaceSet in a declaration's body is refused: its fields are bound with IS.)
        assert!(
            enc.nodes
                .iter()
                .filter(|n| n.type_name == "IndexedFaceSet")
                .any(|n| n.result.is_ok()),
            "{:?}",
            enc.nodes
        );
        let coded = apply_edits(tree.text(), &enc.edits);
        let coded_tree = wrl_syntax::parse(coded.clone());
        assert_eq!(crate::check(&coded_tree), vec![]);
        let back = apply_edits(coded_tree.text(), &decode_tree(&coded_tree).edits);
        (
            String::from_utf8(coded).unwrap(),
            String::from_utf8(back).unwrap(),
        )
    }

    /// A seamed, textured two-quad strip with per-corner texture coordinates.
    const TEXTURED_STRIP: &str = "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {\n  coord Coordinate { point [ 0 0 0, 1 0 0, 2 0 0, 0 3 0, 1 3 0, 2 3 0 ] }\n  coordIndex [ 0 1 4 3 -1 1 2 5 4 -1 ]\n  texCoord TextureCoordinate { point [ 0 0, 1 0, 1 1, 0 1, 2 0, 3 0, 3 1, 2 1 ] }\n  texCoordIndex [ 0 1 2 3 -1 4 5 6 7 -1 ]\n} }\n";

    #[test]
    fn version_3_moves_the_streams_into_data_and_decodes_to_what_version_2_decodes_to() {
        let v2 = EncodeOptions {
            format: MeshFormat::Version2,
            decoders: crate::coded::protos::Decoders::None,
            ..EncodeOptions::default()
        };
        let v3 = EncodeOptions {
            format: MeshFormat::Version3,
            decoders: crate::coded::protos::Decoders::None,
            ..EncodeOptions::default()
        };
        for src in [cube_with_normals(false), TEXTURED_STRIP.to_string()] {
            let (coded2, back2) = code(&src, &v2);
            let (coded3, back3) = code(&src, &v3);
            assert_eq!(back3, back2, "{coded3}");
            assert!(coded3.contains("  version 3\n"), "{coded3}");
            assert!(coded3.contains("  data \""), "{coded3}");
            let node3 = &coded3[coded3.find("Shape").unwrap()..];
            assert!(
                !node3.contains("coordIndex") && !node3.contains("texCoordIndex"),
                "{node3}"
            );
            assert!(
                coded2[coded2.find("Shape").unwrap()..].contains("coordIndex ["),
                "{coded2}"
            );
            assert!(
                !back3.contains("data") && !back3.contains("version"),
                "{back3}"
            );
        }
        // The grid normals are in data: the Normal node keeps no vectors.
        let (coded3, _) = code(&cube_with_normals(false), &v3);
        assert!(coded3.contains("vector []"), "{coded3}");
    }

    #[test]
    fn auto_writes_version_3_where_it_is_smaller_with_or_without_decoders() {
        // The browser decoders read version 3, so each node's choice does not depend on how the
        // decoders travel. The whole file's does: one mesh does not pay for the version 3
        // decoder Script a file with decoders embedded then carries (about 1 KB gzipped).
        let big = format!("#VRML V2.0 utf8\n{}", bumpy_grid(30, 1.0, 0.0));
        let tree = wrl_syntax::parse(big.as_bytes().to_vec());
        let gzip = |e: &crate::encode::Encoded| {
            crate::gzip::gzip_size(&crate::edit::apply_edits(tree.text(), &e.edits), 9)
        };
        for decoders in [
            crate::coded::protos::Decoders::None,
            crate::coded::protos::Decoders::Embed,
            crate::coded::protos::Decoders::Extern("https://example.org/d.wrl".into()),
        ] {
            let options = EncodeOptions {
                decoders: decoders.clone(),
                ..EncodeOptions::default()
            };
            let per_node = crate::encode::encode_selection(
                &tree,
                &options,
                Some((0, tree.text().len() as u32)),
            );
            let per_node = crate::edit::apply_edits(tree.text(), &per_node.edits);
            let per_node = String::from_utf8(per_node).unwrap();
            assert!(
                per_node.contains("{ version 3 ") && per_node.contains(" data \""),
                "{per_node}"
            );
            let whole = encode_tree(&tree, &options);
            let forced = |format| {
                gzip(&encode_tree(
                    &tree,
                    &EncodeOptions {
                        format,
                        ..options.clone()
                    },
                ))
            };
            let (v2, v3) = (forced(MeshFormat::Version2), forced(MeshFormat::Version3));
            assert_eq!(gzip(&whole), v2.min(v3), "{decoders:?}");
            if decoders == crate::coded::protos::Decoders::None {
                assert!(v3 < v2, "no Script to pay for: version 3 wins");
            }
        }
    }

    #[test]
    fn version_2_puts_owned_normals_on_the_grid_one_per_face() {
        // Each face points at a normal of its own through a face-constant index: the normals
        // go on the grid, one per face in decoded face order, without the index (§11.8).
        let (coded, back) = code(&cube_with_normals(false), &EncodeOptions::default());
        assert!(
            coded.contains("IndexedFaceSet {\n  version 2\n  coord"),
            "{coded}"
        );
        assert!(coded.contains("\n  nrm 50\n"), "{coded}");
        assert!(coded.contains("normalPerVertex FALSE"), "{coded}");
        let vectors = |text: &str| {
            let v = &text[text.find("vector [").unwrap() + 8..];
            let mut triples: Vec<String> = v[..v.find(']').unwrap()]
                .split(',')
                .map(|t| t.split_whitespace().collect::<Vec<_>>().join(" "))
                .collect();
            if triples.len() == 1 {
                // The coded grid vectors are written without commas.
                let n: Vec<&str> = v[..v.find(']').unwrap()].split_whitespace().collect();
                triples = n.chunks(3).map(|c| c.join(" ")).collect();
            }
            triples.sort();
            triples
        };
        assert_eq!(
            vectors(&coded),
            ["-50 0 0", "0 -50 2", "0 0 -50", "0 0 50", "0 50 0", "50 0 0"],
            "{coded}"
        );
        // Decoded: unit vectors within 1° of the written ones, one per face, no index.
        assert_eq!(
            vectors(&back),
            [
                "-1 0 0",
                "0 -0.99920094 0.03996804",
                "0 0 -1",
                "0 0 1",
                "0 1 0",
                "1 0 0"
            ],
            "{back}"
        );
        assert!(!back.contains("nrm") && !back.contains("version"));
        assert!(back.contains("normalPerVertex FALSE") && !back.contains("normalIndex [0"));
    }

    #[test]
    fn a_file_declared_before_version_2_gets_version_1_nodes() {
        let declaration = crate::coded::protos::declaration("CodedIndexedFaceSet", "\n", false)
            .unwrap()
            .replace("  field SFInt32  nrm             0\n", "");
        let src = cube_with_normals(false).replacen(
            "#VRML V2.0 utf8\n",
            &format!("#VRML V2.0 utf8\n{declaration}\n"),
            1,
        );
        let (coded, back) = code(&src, &EncodeOptions::default());
        assert!(
            !coded.contains("version 2") && !coded.contains("\n  nrm "),
            "{coded}"
        );
        assert!(coded.contains("vector [ -1 0 0, 1 0 0, 0 -0.999 0.0447, 0 1 0, 0 0 -1, 0 0 1 ]"));
        let index = &back[back.find("normalIndex [").unwrap() + 13..];
        assert_eq!(
            index[..index.find(']').unwrap()].split_whitespace().count(),
            30,
            "{index}"
        );
    }

    #[test]
    fn shared_normals_lossless_and_raw_normals_stay_as_written() {
        for (src, opts) in [
            (cube_with_normals(true), EncodeOptions::default()),
            (
                cube_with_normals(false),
                EncodeOptions {
                    lossless: true,
                    ..EncodeOptions::default()
                },
            ),
            (
                cube_with_normals(false),
                EncodeOptions {
                    raw_normals: true,
                    ..EncodeOptions::default()
                },
            ),
        ] {
            let (coded, back) = code(&src, &opts);
            assert!(
                coded.contains("vector [ -1 0 0, 1 0 0, 0 -0.999 0.0447, 0 1 0, 0 0 -1, 0 0 1 ]")
                    && !coded.contains("\n  nrm "),
                "{coded}"
            );
            // The face-constant index is still stored once per face (lossless), so version 2.
            assert!(coded.contains("version 2"), "{coded}");
            assert!(
                back.contains("vector [ -1 0 0, 1 0 0, 0 -0.999 0.0447, 0 1 0, 0 0 -1, 0 0 1 ]"),
                "{back}"
            );
        }
    }

    /// A 10 × 10 grid of quads with coordinates of 3 decimals over a range of about 10: the
    /// 10^-3 grid is coarser than 12 bits' step (10/4095), so it is chosen without `--lossless`
    /// and the decoded file prints exactly the original numbers.
    #[test]
    fn a_coarse_decimal_grid_is_chosen_automatically_and_decodes_exactly() {
        let mut points = Vec::new();
        for j in 0..11 {
            for i in 0..11 {
                points.push(format!(
                    "{:.3} {:.3} {:.3}",
                    i as f64 * 0.981 + 0.125,
                    j as f64 * 1.007 - 3.5,
                    ((i * 7 + j * 3) % 11) as f64 * 0.011
                ));
            }
        }
        let mut index = Vec::new();
        for j in 0..10 {
            for i in 0..10 {
                let v = j * 11 + i;
                index.push(format!("{} {} {} {} -1", v, v + 1, v + 12, v + 11));
            }
        }
        let src = format!("#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{\n  coord Coordinate {{ point [ {} ] }}\n  coordIndex [ {} ]\n}} }}\n", points.join(", "), index.join(" "));
        for opts in [
            EncodeOptions {
                pos_bits: Some(12),
                ..EncodeOptions::default()
            },
            EncodeOptions::default(),
        ] {
            let tree = wrl_syntax::parse(src.clone().into_bytes());
            let enc = encode_tree(&tree, &opts);
            assert!(
                enc.nodes[0]
                    .result
                    .as_ref()
                    .is_ok_and(|c| c.detail.contains("lossless")),
                "{:?}",
                enc.nodes[0].result
            );
            let coded = apply_edits(tree.text(), &enc.edits);
            assert!(String::from_utf8_lossy(&coded).contains("\n  pos -3\n"));
            let back = decoded_text(coded);
            let decoded = &back[back.find("point [").unwrap() + 7..];
            let mut got: Vec<f32> = decoded[..decoded.find(']').unwrap()]
                .split([' ', ',', '\n'])
                .filter(|t| !t.is_empty())
                .map(|t| t.parse().unwrap())
                .collect();
            let mut want: Vec<f32> = points
                .iter()
                .flat_map(|p| p.split(' ').map(|t| t.parse::<f32>().unwrap()))
                .collect();
            // The decoded array is in the coder's vertex order: compare as sorted multisets.
            got.sort_by(f32::total_cmp);
            want.sort_by(f32::total_cmp);
            assert_eq!(got, want);
        }
    }

    /// A grid of `n`×`n` points over `size` at `at`, the heights a pseudo-random bump field with
    /// six decimals, as triangles.
    fn bumpy_grid(n: usize, size: f64, at: f64) -> String {
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pts = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (
                    at + size * i as f64 / (n - 1) as f64,
                    at + size * j as f64 / (n - 1) as f64,
                );
                pts.push(format!("{x:.6} {y:.6} {:.6}", at + size * 0.2 * next()));
            }
        }
        let mut idx = Vec::new();
        for i in 0..n - 1 {
            for j in 0..n - 1 {
                let v = i * n + j;
                idx.push(format!(
                    "{} {} {} -1 {} {} {} -1",
                    v,
                    v + n,
                    v + 1,
                    v + 1,
                    v + n,
                    v + n + 1
                ));
            }
        }
        format!("Shape {{ geometry IndexedFaceSet {{ creaseAngle 0.5 coord Coordinate {{ point [ {} ] }} coordIndex [ {} ] }} }}\n", pts.join(", "), idx.join(" "))
    }

    /// The rule of docs/coded-format.md §11.11: a small mesh in a large scene is coded within
    /// `OWN_SIZE_TOLERANCE` of its own diagonal (the scene's tolerance alone would give it 2 or 3
    /// bits), and the report says which rule set its bits.
    #[test]
    fn a_small_mesh_in_a_large_scene_keeps_its_own_shape() {
        let src = format!(
            "#VRML V2.0 utf8\n{}{}",
            bumpy_grid(12, 1000.0, 0.0),
            bumpy_grid(12, 0.5, 10.0)
        );
        let tree = wrl_syntax::parse(src.into_bytes());
        let enc = encode_tree(&tree, &every_node());
        let coded: Vec<_> = enc
            .nodes
            .iter()
            .map(|n| n.result.as_ref().expect("coded"))
            .collect();
        assert_eq!(coded.len(), 2);
        // The small mesh's box is 0.5 × 0.5 × at most 0.1.
        let own = (0.5f64.powi(2) * 2.0 + 0.1f64.powi(2)).sqrt() * super::OWN_SIZE_TOLERANCE;
        let small = coded[1];
        assert!(
            small.max_error <= own && small.max_error > own / 10.0,
            "{} > {own}: {}",
            small.max_error,
            small.detail
        );
        assert!(
            small
                .detail
                .contains(" position bits (1/1000 of its own size)"),
            "{}",
            small.detail
        );
        // The large mesh is still coded at the scene's tolerance (1e-4 of the diagonal), or
        // finer for its generated normals.
        let large = coded[0];
        assert!(
            large.max_error > own
                && large.max_error <= 1e-4 * super::super::scene_diagonal(&tree)
                && !large.detail.contains("own size"),
            "{}",
            large.detail
        );
        // A mesh alone in its scene: the scene's tolerance is the finer one, its own size
        // changes nothing.
        let diagonal = IfsArrays {
            points: vec![[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]],
            ..IfsArrays::default()
        };
        assert_eq!(
            super::position_tolerance(0.001, &diagonal, 1.0),
            (0.001, super::Bound::Scene)
        );
        assert_eq!(
            super::position_tolerance(1.0, &diagonal, 1.0),
            (3f64.sqrt() / 1000.0, super::Bound::OwnSize)
        );
    }

    /// A unit square fan whose rim has short edges: with generated normals (no Normal node) the
    /// short edges set the tolerance, within the 12 bits over its extent that bound the rule;
    /// with a Normal node only the bound by its own size holds.
    #[test]
    fn generated_normals_keep_the_short_edges_within_the_angle_tolerance() {
        let n = 64;
        let mut points = vec![[0.0, 0.0, 0.0]];
        let mut coord_index = Vec::new();
        for k in 0..=n {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / n as f64;
            points.push([a.cos(), a.sin(), 0.0]);
            if k > 0 {
                coord_index.extend([0, k, k + 1, -1]);
            }
        }
        let rim = 2.0 * (std::f64::consts::FRAC_PI_4 / n as f64).sin();
        let generated = IfsArrays {
            points,
            coord_index,
            ..IfsArrays::default()
        };
        let own = (2f64.sqrt() / 1000.0, super::Bound::OwnSize);
        let twelve_bits = 1.0 / 4095.0 * 3f64.sqrt() / 2.0;
        let (t, bound) = super::position_tolerance(1.0, &generated, 1.0);
        let expected = rim * 1f64.to_radians().sin();
        assert_eq!(bound, super::Bound::GeneratedNormals);
        assert!(t < own.0 / 3.0 && t > twelve_bits, "{t}");
        assert!((t - expected).abs() < expected * 0.01, "{t} vs {expected}");
        // A coarser angle tolerance: the rule gives way to the mesh's own size.
        assert_eq!(super::position_tolerance(1.0, &generated, 60.0), own);
        // Normals given: the shape of the faces does not shade them.
        let given = IfsArrays {
            normals: Some(vec![[0.0, 0.0, 1.0]]),
            ..generated.clone()
        };
        assert_eq!(super::position_tolerance(1.0, &given, 1.0), own);
        // A tiny angle tolerance: the rule goes no finer than 12 bits over the extent.
        assert_eq!(
            super::position_tolerance(1.0, &generated, 0.001),
            (twelve_bits, super::Bound::GeneratedNormals)
        );
    }

    /// Issue 13: a 2 cm box in a 10 m room got 3 to 5 position bits from the scene's
    /// tolerance. At the defaults every decoded corner of the box is within 1/1000 of the box's
    /// diagonal of where it was written (corners with six decimals, so that the decimal grid is
    /// not chosen instead).
    #[test]
    fn a_2_cm_box_in_a_10_m_room_keeps_its_corners_within_a_thousandth_of_its_size() {
        let mut room = Vec::new();
        for i in 0..=20 {
            for j in 0..=20 {
                room.push(format!("{:.3} {:.3} 0", i as f64 * 0.5, j as f64 * 0.5));
            }
        }
        let mut room_index = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                let v = i * 21 + j;
                room_index.push(format!("{} {} {} {} -1", v, v + 21, v + 22, v + 1));
            }
        }
        let (x, y, z, s) = (3.173591f64, 2.781253f64, 0.75f64, 0.02f64);
        let corners: Vec<[f64; 3]> = (0..8)
            .map(|k| {
                let bit = |b: usize| if k & b != 0 { s } else { 0.0 };
                let c = [x + bit(1), y + bit(2) * 0.9, z + bit(4) * 1.1];
                c.map(|v| (v * 1e6).round() / 1e6)
            })
            .collect();
        let points: Vec<String> = corners
            .iter()
            .map(|c| format!("{:.6} {:.6} {:.6}", c[0], c[1], c[2]))
            .collect();
        let src = format!(
            "#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ {} ] }} coordIndex [ {} ] }} }}\nTransform {{ translation 0 0 3 children Shape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ {} ] }} coordIndex [ 0 2 3 1 -1 4 5 7 6 -1 0 1 5 4 -1 2 6 7 3 -1 0 4 6 2 -1 1 3 7 5 -1 ] }} }} }}\n",
            room.join(", "),
            room_index.join(" "),
            points.join(", ")
        );
        let tree = wrl_syntax::parse(src.into_bytes());
        let enc = encode_tree(&tree, &every_node());
        let box_node = enc.nodes[1].result.as_ref().expect("coded");
        assert!(
            box_node
                .detail
                .contains("position bits (1/1000 of its own size)"),
            "{}",
            box_node.detail
        );
        let coded = apply_edits(tree.text(), &enc.edits);
        let back = decoded_text(coded);
        let last = &back[back.rfind("point [").unwrap() + 7..];
        let decoded: Vec<f64> = last[..last.find(']').unwrap()]
            .split([' ', ',', '\n'])
            .filter(|t| !t.is_empty())
            .map(|t| t.parse().unwrap())
            .collect();
        assert_eq!(decoded.len(), 24);
        let diagonal = s * (1.0f64 + 0.81 + 1.21).sqrt();
        // The decoded points are in the coder's order: each written corner must have a decoded
        // point within the bound.
        let mut worst = 0f64;
        for c in &corners {
            let nearest = decoded
                .chunks_exact(3)
                .map(|d| {
                    ((d[0] - c[0]).powi(2) + (d[1] - c[1]).powi(2) + (d[2] - c[2]).powi(2)).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(nearest);
        }
        assert!(
            worst <= diagonal / 1000.0 && box_node.max_error <= diagonal / 1000.0,
            "{worst} > {}: {}",
            diagonal / 1000.0,
            box_node.detail
        );
    }

    /// Orientation keyframes are coded within a quarter of the angle tolerance
    /// (`ROTATION_CHAIN`): four animated joints in a chain stay within it.
    #[test]
    fn orientation_keyframes_get_a_quarter_of_the_angle_tolerance() {
        let values: Vec<String> = (0..40)
            .map(|i| format!("0.{:03} 0.7 0.3 {:.5}", 100 + 17 * i, 0.0371 * i as f64))
            .collect();
        let keys: Vec<String> = (0..40).map(|i| format!("{:.4}", i as f64 / 39.0)).collect();
        let src = format!("#VRML V2.0 utf8\nDEF T Transform {{}}\nDEF O OrientationInterpolator {{ key [ {} ] keyValue [ {} ] }}\nROUTE O.value_changed TO T.set_rotation\n", keys.join(" "), values.join(", "));
        let tree = wrl_syntax::parse(src.into_bytes());
        let enc = encode_tree(&tree, &every_node());
        let o = enc
            .nodes
            .iter()
            .find(|n| n.type_name == "OrientationInterpolator")
            .and_then(|n| n.result.as_ref().ok())
            .expect("coded");
        assert!(
            o.max_error <= 1.0 / crate::encode::interpolators::ROTATION_CHAIN && o.max_error > 0.0,
            "{}",
            o.detail
        );
    }
}
