//! Reading the fields of coded nodes from the tree (coding-spec §8.3, §8.5): any field order,
//! defaults for missing fields, and an error with a position for anything malformed, before
//! the codec sees the numbers. Every number of a float-typed field (steps, anchors, residuals)
//! is read as the f32 nearest to its text, as a browser holds it; an integer residual is the
//! integer of that f32 (`3.0` is 3), within ±2^24 (docs/coded-format.md).

use crate::syntax_view::{FieldView, NodeView, Value};
use wrl_syntax::{numbers, NodeKind, SyntaxToken, TokenKind};

/// A malformed coded field: where, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReadError {
    pub start: u32,
    pub end: u32,
    pub message: String,
}

fn err(start: u32, end: u32, message: impl Into<String>) -> ReadError {
    ReadError {
        start,
        end,
        message: message.into(),
    }
}

/// Numbers of a coded array: integers, then (when the array is quantized) `anchor_len` raw
/// floats at the end.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct CodedArray {
    pub ints: Vec<i64>,
    pub anchor: Vec<f32>,
    /// Raw values when the step is 0.
    pub raw: Vec<f32>,
}

/// A property node of a coded node (Coordinate, TextureCoordinate, Color, Normal) with its
/// place, so its DEF name and text can be kept.
#[derive(Clone, Copy, Debug)]
pub struct PropertyNode<'a> {
    pub node: NodeView<'a>,
}

impl<'a> PropertyNode<'a> {
    pub fn def_name(&self) -> Option<String> {
        self.node.def_name().map(|t| t.text_lossy().into_owned())
    }
}

/// The fields of a CodedIndexedFaceSet as written.
#[derive(Clone, Debug)]
pub struct CodedIfsFields<'a> {
    pub version: i64,
    pub coord: Option<PropertyNode<'a>>,
    pub points: CodedArray,
    pub coord_index: Vec<i64>,
    pub pos: f32,
    pub pred: i64,
    pub tex_coord: Option<PropertyNode<'a>>,
    pub tex_points: CodedArray,
    pub tex_coord_index: Vec<i64>,
    pub tex: f32,
    pub iso: i64,
    pub dup: Vec<i64>,
    pub color: Option<PropertyNode<'a>>,
    pub color_index: Vec<i64>,
    pub color_per_vertex: bool,
    pub normal: Option<PropertyNode<'a>>,
    pub normal_index: Vec<i64>,
    pub normal_per_vertex: bool,
    /// Normal grid scale (version 2), 0 when the normals are plain.
    pub nrm: i64,
    /// Version 2: the stored vertex order (docs/coded-format.md §7.1), empty for the decoder's.
    pub order: Vec<i64>,
    /// The attribute fields (`texCoord`, `color`, `normal`) that hold plain per-vertex values,
    /// passed through undecoded (§7.2); their nodes are not read.
    pub plain: Vec<String>,
    /// Version 3: the text of the `data` string and the offset of its first character.
    pub data: Option<(String, u32)>,
}

/// The fields of a CodedPositionInterpolator or CodedOrientationInterpolator as written.
#[derive(Clone, Debug, PartialEq)]
pub struct CodedInterpolatorFields {
    pub version: i64,
    /// `key`: raw first and last keys around integer residuals (when `ks` > 0), each as written.
    pub key: Vec<String>,
    pub ks: i64,
    /// `keyValue`: the raw first value, then integers; each number as written.
    pub key_value: Vec<String>,
    /// `pos` (positions) or `axs` and `ang` (orientations); 0 means raw values.
    pub steps: Vec<f32>,
    /// Version 3: the text of the `data` string and the offset of its first character.
    pub data: Option<(String, u32)>,
}

/// The versions of the coded interpolators this reader knows (3: the integers range-coded
/// into the base64 string `data`, docs/interpolator-coding.md §10).
pub const KNOWN_VERSIONS: [i64; 2] = [1, 3];

/// The versions a CodedIndexedFaceSet may have (2: normals on a grid, face-constant indices).
/// 3: the streams range-coded into the base64 string `data`.
pub const KNOWN_MESH_VERSIONS: [i64; 3] = [1, 2, 3];

fn words_of<'a>(value: &Value<'a>) -> Option<(u32, &'a [u8])> {
    match value {
        Value::NumArray(t) => Some((t.start(), t.text())),
        Value::Sf(n) | Value::Mf(n) => Some((n.start(), n.text())),
        _ => None,
    }
}

fn field_value<'a>(f: &FieldView<'a>, name: &str) -> Result<Value<'a>, ReadError> {
    let at = f.0;
    f.value()
        .ok_or_else(|| err(at.start(), at.end(), format!("{name} has no value")))
}

fn int_list(f: &FieldView<'_>, name: &str) -> Result<Vec<i64>, ReadError> {
    let value = field_value(f, name)?;
    let (start, text) = words_of(&value).ok_or_else(|| {
        err(
            value.start(),
            value.end(),
            format!("{name} must hold integers"),
        )
    })?;
    numbers::words(text)
        .map(|(at, w)| {
            numbers::parse_int(w).ok_or_else(|| {
                let s = start + at as u32;
                err(
                    s,
                    s + w.len() as u32,
                    format!("{name}: '{}' is not an integer", String::from_utf8_lossy(w)),
                )
            })
        })
        .collect()
}

fn single_word<'a>(
    f: &FieldView<'a>,
    name: &str,
) -> Result<(SyntaxToken<'a>, &'a [u8]), ReadError> {
    let value = field_value(f, name)?;
    let tokens: Vec<_> = match value {
        Value::Sf(n) => n.significant_tokens().collect(),
        _ => Vec::new(),
    };
    match tokens.as_slice() {
        [t] => Ok((*t, t.text())),
        _ => Err(err(
            value.start(),
            value.end(),
            format!("{name} must hold one value"),
        )),
    }
}

/// An SFString's characters (no escapes: the strings read this way never need them) and the
/// offset of the first one.
fn string_field(f: &FieldView<'_>, name: &str) -> Result<(String, u32), ReadError> {
    let (t, w) = single_word(f, name)?;
    match w {
        [b'"', inner @ .., b'"'] => {
            Ok((String::from_utf8_lossy(inner).into_owned(), t.start() + 1))
        }
        _ => Err(err(t.start(), t.end(), format!("{name} must be a string"))),
    }
}

fn int_field(f: &FieldView<'_>, name: &str) -> Result<i64, ReadError> {
    let (t, w) = single_word(f, name)?;
    numbers::parse_int(w).ok_or_else(|| {
        err(
            t.start(),
            t.end(),
            format!("{name} must be an integer, found '{}'", t.text_lossy()),
        )
    })
}

/// A number of a float-typed field: the f32 nearest to its text (directly, not through f64),
/// or `None` if it is not a finite number. Hexadecimal integers, which the syntax accepts
/// as numbers, are read as their value.
pub(crate) fn float_token(w: &[u8]) -> Option<f32> {
    let v = match std::str::from_utf8(w).ok()?.parse::<f32>() {
        Ok(v) => v,
        Err(_) => numbers::parse_float(w)? as f32,
    };
    v.is_finite().then_some(v)
}

/// A step or raw float, read as f32 from its text.
fn f32_field(f: &FieldView<'_>, name: &str) -> Result<f32, ReadError> {
    let (t, w) = single_word(f, name)?;
    let v = float_token(w);
    let v = v.ok_or_else(|| {
        err(
            t.start(),
            t.end(),
            format!("{name} must be a number, found '{}'", t.text_lossy()),
        )
    })?;
    // A negative step -d names the lossless decimal grid 10^-d (docs/coded-format.md).
    if v < 0.0 && !(v.fract() == 0.0 && (-9.0..=-1.0).contains(&v)) {
        return Err(err(
            t.start(),
            t.end(),
            format!(
                "{name} must be a step (> 0), 0 for raw values, or -1 to -9 for a decimal grid"
            ),
        ));
    }
    Ok(v)
}

fn bool_field(f: &FieldView<'_>, name: &str) -> Result<bool, ReadError> {
    let (t, _) = single_word(f, name)?;
    match t.kind() {
        TokenKind::KwTrue => Ok(true),
        TokenKind::KwFalse => Ok(false),
        _ => Err(err(
            t.start(),
            t.end(),
            format!("{name} must be TRUE or FALSE"),
        )),
    }
}

fn node_field<'a>(
    f: &FieldView<'a>,
    name: &str,
    type_name: &str,
) -> Result<Option<PropertyNode<'a>>, ReadError> {
    match field_value(f, name)? {
        Value::Node(n) => {
            let view = NodeView(n);
            if view
                .type_name()
                .is_some_and(|t| t.text() == type_name.as_bytes())
            {
                Ok(Some(PropertyNode { node: view }))
            } else {
                Err(err(
                    n.start(),
                    n.end(),
                    format!("{name} must hold a {type_name} node"),
                ))
            }
        }
        Value::Sf(n)
            if n.significant_tokens()
                .any(|t| t.kind() == TokenKind::KwNull) =>
        {
            Ok(None)
        }
        other => Err(err(
            other.start(),
            other.end(),
            format!("{name} must hold a {type_name} node (USE is not allowed in a coded node)"),
        )),
    }
}

/// The numbers of `array` of a property node: integers then `anchor` raw floats when `step`
/// is not 0, else raw floats. The array is float-typed (MFVec3f, MFVec2f): a residual is
/// any number whose f32 is an integer (`3`, `3.0`, `3e0`), and must be within ±2^24.
fn coded_array(
    prop: &PropertyNode<'_>,
    holder: &str,
    array: &str,
    step: f32,
    anchor: usize,
) -> Result<CodedArray, ReadError> {
    let Some(f) = prop.node.field(array) else {
        return Ok(CodedArray::default());
    };
    let value = field_value(&f, array)?;
    let (start, text) = words_of(&value).ok_or_else(|| {
        err(
            value.start(),
            value.end(),
            format!("{array} must hold numbers"),
        )
    })?;
    let words: Vec<(usize, &[u8])> = numbers::words(text).collect();
    let bad = |at: usize, w: &[u8], what: &str| {
        let s = start + at as u32;
        err(
            s,
            s + w.len() as u32,
            format!("{array}: '{}' is not {what}", String::from_utf8_lossy(w)),
        )
    };
    let parse_f32 = |at: usize, w: &[u8]| float_token(w).ok_or_else(|| bad(at, w, "a number"));
    let residual = |i: usize, at: usize, w: &[u8]| -> Result<i64, ReadError> {
        let v = float_token(w).ok_or_else(|| bad(at, w, "an integer residual"))?;
        wrl_codec::f32_to_exact_int(v).map_err(|e| match e {
            wrl_codec::FloatIntError::NotInteger => bad(at, w, "an integer residual"),
            wrl_codec::FloatIntError::NotExact => {
                let s = start + at as u32;
                err(
                    s,
                    s + w.len() as u32,
                    format!(
                        "{holder}.{array}, number {i}: '{}' is {}",
                        String::from_utf8_lossy(w),
                        e.reason()
                    ),
                )
            }
        })
    };
    if step == 0.0 {
        let raw = words
            .iter()
            .map(|&(at, w)| parse_f32(at, w))
            .collect::<Result<_, _>>()?;
        return Ok(CodedArray {
            raw,
            ..CodedArray::default()
        });
    }
    if words.len() < anchor {
        return Err(err(
            value.start(),
            value.end(),
            format!("{array} must end with a raw anchor of {anchor} numbers"),
        ));
    }
    let (residuals, tail) = words.split_at(words.len() - anchor);
    let ints = residuals
        .iter()
        .enumerate()
        .map(|(i, &(at, w))| residual(i, at, w))
        .collect::<Result<_, _>>()?;
    let anchor = tail
        .iter()
        .map(|&(at, w)| parse_f32(at, w))
        .collect::<Result<_, _>>()?;
    Ok(CodedArray {
        ints,
        anchor,
        raw: Vec::new(),
    })
}

fn check_version(f: &FieldView<'_>, known: &[i64]) -> Result<i64, ReadError> {
    let v = int_field(f, "version")?;
    if !known.contains(&v) {
        let t = f.0;
        let names: Vec<String> = known.iter().map(|k| k.to_string()).collect();
        let reads = match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
            _ => names.concat(),
        };
        return Err(err(t.start(), t.end(), format!("coded format version {v} is not known to this decoder (it reads version {reads} of this node)")));
    }
    Ok(v)
}

/// Coded data bound with IS cannot be decoded (only events may be bound: they are routed, not
/// coded); nor can fields named in `passed` (the rendering flags and plain attributes, which
/// the decoder passes through as written).
fn reject_is(view: &NodeView<'_>, passed: &[&[u8]]) -> Result<(), ReadError> {
    for f in view.fields() {
        if is_bound_event(&f) || f.name().is_some_and(|n| passed.contains(&n.text())) {
            continue;
        }
        if let Some(Value::Is(is)) = f.value() {
            return Err(err(
                is.start(),
                is.end(),
                "a coded field bound with IS cannot be decoded here",
            ));
        }
    }
    if let Some(e) = view.body().and_then(|b| first_error(b)) {
        return Err(err(e.0, e.1, "the coded node has a syntax error"));
    }
    Ok(())
}

fn is_bound_event(f: &FieldView<'_>) -> bool {
    matches!(
        f.name().map(|n| n.text()),
        Some(b"set_fraction" | b"value_changed")
    ) && matches!(f.value(), Some(Value::Is(_)))
}

fn first_error(n: wrl_syntax::SyntaxNode<'_>) -> Option<(u32, u32)> {
    if n.kind() == NodeKind::Error {
        return Some((n.start(), n.end()));
    }
    n.child_nodes().find_map(first_error)
}

/// Reads a CodedIndexedFaceSet.
pub fn read_coded_ifs<'a>(view: &NodeView<'a>) -> Result<CodedIfsFields<'a>, ReadError> {
    let plain = plain_names(view)?;
    let passed: Vec<&[u8]> = PASSED_FLAGS
        .iter()
        .map(|f| f.as_bytes())
        .chain(plain.iter().map(|p| p.as_bytes()))
        .collect();
    reject_is(view, &passed)?;
    let mut out = CodedIfsFields {
        version: 1,
        coord: None,
        points: CodedArray::default(),
        coord_index: Vec::new(),
        pos: 0.0,
        pred: 0,
        tex_coord: None,
        tex_points: CodedArray::default(),
        tex_coord_index: Vec::new(),
        tex: 0.0,
        iso: 0,
        dup: Vec::new(),
        color: None,
        color_index: Vec::new(),
        color_per_vertex: true,
        normal: None,
        normal_index: Vec::new(),
        normal_per_vertex: true,
        nrm: 0,
        order: Vec::new(),
        plain,
        data: None,
    };
    for f in view.fields() {
        let Some(name) = f.name() else { continue };
        if out.plain.iter().any(|p| p.as_bytes() == name.text()) {
            // Passed through: not read, whatever it holds.
            continue;
        }
        match name.text() {
            b"version" => out.version = check_version(&f, &KNOWN_MESH_VERSIONS)?,
            b"coord" => out.coord = node_field(&f, "coord", "Coordinate")?,
            b"coordIndex" => out.coord_index = int_list(&f, "coordIndex")?,
            b"pos" => out.pos = f32_field(&f, "pos")?,
            b"pred" => out.pred = int_field(&f, "pred")?,
            b"texCoord" => out.tex_coord = node_field(&f, "texCoord", "TextureCoordinate")?,
            b"texCoordIndex" => out.tex_coord_index = int_list(&f, "texCoordIndex")?,
            b"tex" => out.tex = f32_field(&f, "tex")?,
            b"iso" => out.iso = int_field(&f, "iso")?,
            b"dup" => out.dup = int_list(&f, "dup")?,
            b"color" => out.color = node_field(&f, "color", "Color")?,
            b"colorIndex" => out.color_index = int_list(&f, "colorIndex")?,
            b"colorPerVertex" => out.color_per_vertex = bool_field(&f, "colorPerVertex")?,
            b"normal" => out.normal = node_field(&f, "normal", "Normal")?,
            b"normalIndex" => out.normal_index = int_list(&f, "normalIndex")?,
            b"normalPerVertex" => out.normal_per_vertex = bool_field(&f, "normalPerVertex")?,
            b"nrm" => out.nrm = int_field(&f, "nrm")?,
            b"order" => out.order = int_list(&f, "order")?,
            b"plain" => {}
            b"data" => out.data = Some(string_field(&f, "data")?),
            // Passed through unchanged by the decoder.
            flag if PASSED_FLAGS.iter().any(|p| p.as_bytes() == flag) => {}
            other => {
                return Err(err(
                    name.start(),
                    name.end(),
                    format!(
                        "CodedIndexedFaceSet has no field '{}'",
                        String::from_utf8_lossy(other)
                    ),
                ));
            }
        }
    }
    if let Some(c) = &out.coord {
        out.points = coded_array(c, "coord", "point", out.pos, 3)?;
    }
    if let Some(t) = &out.tex_coord {
        out.tex_points = coded_array(t, "texCoord", "point", out.tex, 2)?;
    }
    check_plain(view, &out)?;
    Ok(out)
}

/// Reads a CodedPositionInterpolator (`steps` = [pos]) or CodedOrientationInterpolator
/// (`steps` = [axs, ang]).
/// The fields that a mesh decoder passes through as written, whatever they hold (an IS
/// binding included): the rendering flags.
pub(crate) const PASSED_FLAGS: [&str; 4] = ["ccw", "convex", "solid", "creaseAngle"];

/// The attribute fields that `plain` may name, with the index and per-vertex flag that must
/// leave them per vertex (§7.2).
pub(crate) const PLAIN_ATTRIBUTES: [(&str, &str, Option<&str>); 3] = [
    ("texCoord", "texCoordIndex", None),
    ("color", "colorIndex", Some("colorPerVertex")),
    ("normal", "normalIndex", Some("normalPerVertex")),
];

/// `plain` may also name `coord`: a Coordinate that another node holds (`coord USE C`), whose
/// points the coded node does not code (§7.3).
pub(crate) const PLAIN_COORD: &str = "coord";

/// The names of `plain`, checked: attribute fields, each once (§7.2).
fn plain_names(view: &NodeView<'_>) -> Result<Vec<String>, ReadError> {
    let Some(f) = view
        .fields()
        .find(|f| f.name().is_some_and(|n| n.text() == b"plain"))
    else {
        return Ok(Vec::new());
    };
    let value = field_value(&f, "plain")?;
    let node = match value {
        Value::Sf(n) | Value::Mf(n) => n,
        other => return Err(err(other.start(), other.end(), "plain must hold strings")),
    };
    let mut names: Vec<String> = Vec::new();
    for t in node.significant_tokens() {
        match t.kind() {
            TokenKind::LBracket | TokenKind::RBracket => {}
            TokenKind::String => {
                let w = t.text();
                let name = String::from_utf8_lossy(&w[1..w.len() - 1]).into_owned();
                if name != PLAIN_COORD && !PLAIN_ATTRIBUTES.iter().any(|(a, _, _)| *a == name) {
                    return Err(err(
                        t.start(),
                        t.end(),
                        format!("plain: '{name}' is not coord, texCoord, color or normal"),
                    ));
                }
                if names.contains(&name) {
                    return Err(err(
                        t.start(),
                        t.end(),
                        format!("plain: '{name}' is named twice"),
                    ));
                }
                names.push(name);
            }
            _ => return Err(err(t.start(), t.end(), "plain must hold strings")),
        }
    }
    Ok(names)
}

/// A plain attribute is per vertex, in the order `order` keeps (§7.2).
fn check_plain(view: &NodeView<'_>, out: &CodedIfsFields<'_>) -> Result<(), ReadError> {
    let Some(f) = view
        .fields()
        .find(|f| f.name().is_some_and(|n| n.text() == b"plain"))
    else {
        return Ok(());
    };
    let at = |m: String| err(f.0.start(), f.0.end(), m);
    if !out.plain.is_empty() && out.order.is_empty() {
        return Err(at("plain attributes need a vertex order (order)".into()));
    }
    for (name, index, flag) in PLAIN_ATTRIBUTES {
        if !out.plain.iter().any(|p| p == name) {
            continue;
        }
        let (index_values, per_vertex) = match name {
            "texCoord" => (&out.tex_coord_index, true),
            "color" => (&out.color_index, out.color_per_vertex),
            _ => (&out.normal_index, out.normal_per_vertex),
        };
        if !index_values.is_empty() {
            return Err(at(format!("a plain {name} needs an empty {index}")));
        }
        if let (Some(flag), false) = (flag, per_vertex) {
            return Err(at(format!("a plain {name} needs {flag} TRUE")));
        }
    }
    Ok(())
}

pub fn read_coded_interpolator(
    view: &NodeView<'_>,
    orientation: bool,
) -> Result<CodedInterpolatorFields, ReadError> {
    reject_is(view, &[])?;
    let step_names: &[&str] = if orientation {
        &["axs", "ang"]
    } else {
        &["pos"]
    };
    let mut out = CodedInterpolatorFields {
        version: 1,
        key: Vec::new(),
        ks: 0,
        key_value: Vec::new(),
        steps: vec![0.0; step_names.len()],
        data: None,
    };
    let texts = |f: &FieldView<'_>, name: &str| -> Result<Vec<String>, ReadError> {
        let value = field_value(f, name)?;
        let (_, text) = words_of(&value).ok_or_else(|| {
            err(
                value.start(),
                value.end(),
                format!("{name} must hold numbers"),
            )
        })?;
        Ok(numbers::words(text)
            .map(|(_, w)| String::from_utf8_lossy(w).into_owned())
            .collect())
    };
    for f in view.fields().filter(|f| !is_bound_event(f)) {
        let Some(name) = f.name() else { continue };
        let n = name.text_lossy();
        match n.as_ref() {
            "version" => out.version = check_version(&f, &KNOWN_VERSIONS)?,
            "key" => out.key = texts(&f, "key")?,
            "ks" => out.ks = int_field(&f, "ks")?,
            "keyValue" => out.key_value = texts(&f, "keyValue")?,
            "data" => out.data = Some(string_field(&f, "data")?),
            other if step_names.contains(&other) => {
                let i = step_names
                    .iter()
                    .position(|s| *s == other)
                    .expect("a step name");
                out.steps[i] = f32_field(&f, other)?;
            }
            // Events are routed, not given values; nothing else belongs here.
            other => {
                return Err(err(
                    name.start(),
                    name.end(),
                    format!("this coded interpolator has no field '{other}'"),
                ))
            }
        }
    }
    if out.ks < 0 {
        return Err(err(view.0.start(), view.0.end(), "ks cannot be negative"));
    }
    Ok(out)
}

/// The fields of a CodedPointSet as written (docs/coded-format.md §15).
#[derive(Clone, Debug)]
pub struct CodedPointSetFields<'a> {
    pub version: i64,
    pub coord: Option<PropertyNode<'a>>,
    /// The numbers of `coord.point`: the anchor (the first point), raw.
    pub anchor: Vec<f32>,
    pub pos: f32,
    /// `data`'s characters and the offset of the first.
    pub data: Option<(String, u32)>,
}

/// Reads a CodedPointSet. `color` passes through as written (a node, a USE, NULL, or IS), as
/// it does in the PointSet the node decodes to.
pub fn read_coded_point_set<'a>(view: &NodeView<'a>) -> Result<CodedPointSetFields<'a>, ReadError> {
    reject_is(view, &[b"color"])?;
    let mut out = CodedPointSetFields {
        version: wrl_codec::points::VERSION as i64,
        coord: None,
        anchor: Vec::new(),
        pos: 0.0,
        data: None,
    };
    for f in view.fields() {
        let Some(name) = f.name() else { continue };
        match name.text() {
            b"version" => out.version = check_version(&f, &[wrl_codec::points::VERSION as i64])?,
            b"coord" => out.coord = node_field(&f, "coord", "Coordinate")?,
            b"pos" => out.pos = f32_field(&f, "pos")?,
            b"data" => out.data = Some(string_field(&f, "data")?),
            b"color" => {}
            _ => {
                return Err(err(
                    name.start(),
                    name.end(),
                    format!("a CodedPointSet has no field '{}'", name.text_lossy()),
                ))
            }
        }
    }
    if let Some(c) = &out.coord {
        out.anchor = coded_array(c, "coord", "point", 0.0, 0)?.raw;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::extract::find_nodes;

    fn with_ifs<R>(body: &str, f: impl FnOnce(Result<CodedIfsFields<'_>, ReadError>) -> R) -> R {
        let tree = wrl_syntax::parse(
            format!("#VRML V2.0 utf8\nShape {{ geometry {body} }}\n").into_bytes(),
        );
        let found = find_nodes(&tree, "CodedIndexedFaceSet");
        f(read_coded_ifs(&found[0].node))
    }

    #[test]
    fn reads_the_cube_of_the_spec() {
        // coding-spec §8.7
        let cube = "DEF Box-FACES CodedIndexedFaceSet {
  coord DEF Box-COORD Coordinate {
    point [0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0]
  }
  coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4]
  pos 1.0
}";
        with_ifs(cube, |r| {
            let f = r.unwrap();
            assert_eq!(f.version, 1);
            assert_eq!(f.coord_index, vec![2, 1, 1, 4, 1, 1, 4, 1, 4, 1, 4, 4, 4]);
            assert_eq!(f.pos, 1.0);
            assert_eq!(f.points.ints.len(), 21);
            assert_eq!(f.points.anchor, vec![1.0, 0.0, 1.0]);
            assert_eq!(f.coord.unwrap().def_name().as_deref(), Some("Box-COORD"));
            assert!(f.color_per_vertex && f.tex_coord.is_none());
        });
    }

    #[test]
    fn plain_attributes_are_per_vertex_in_the_kept_order() {
        let node = |fields: &str| {
            format!("CodedIndexedFaceSet {{ version 2 coord Coordinate {{ point [ 1 2 3 ] }} coordIndex [ 3 ] {fields} }}")
        };
        let message = |fields: &str| with_ifs(&node(fields), |r| r.unwrap_err().message);
        with_ifs(
            &node(
                "order [ 0 ] plain [ \"texCoord\" ] texCoord TextureCoordinate { point [ 9 9 ] }",
            ),
            |r| {
                let f = r.unwrap();
                assert_eq!(f.plain, ["texCoord"]);
                assert!(f.tex_coord.is_none(), "a plain node is not read");
            },
        );
        assert_eq!(
            message("plain [ \"texCoord\" ]"),
            "plain attributes need a vertex order (order)"
        );
        assert_eq!(
            message("order [ 0 ] plain [ \"ccw\" ]"),
            "plain: 'ccw' is not coord, texCoord, color or normal"
        );
        assert_eq!(
            message("order [ 0 ] plain [ \"color\" \"color\" ]"),
            "plain: 'color' is named twice"
        );
        assert_eq!(
            message("order [ 0 ] plain [ \"texCoord\" ] texCoordIndex [ 0 ]"),
            "a plain texCoord needs an empty texCoordIndex"
        );
        assert_eq!(
            message("order [ 0 ] plain [ \"normal\" ] normalPerVertex FALSE"),
            "a plain normal needs normalPerVertex TRUE"
        );
    }

    #[test]
    fn malformed_fields_say_what_and_where() {
        let message = |body: &str| with_ifs(body, |r| r.unwrap_err().message);
        assert_eq!(message("CodedIndexedFaceSet { version 4 }"), "coded format version 4 is not known to this decoder (it reads version 1, 2 and 3 of this node)");
        assert_eq!(
            message("CodedIndexedFaceSet { coordIndex [ 3 1.5 ] }"),
            "coordIndex: '1.5' is not an integer"
        );
        assert_eq!(
            message("CodedIndexedFaceSet { pos -0.5 }"),
            "pos must be a step (> 0), 0 for raw values, or -1 to -9 for a decimal grid"
        );
        assert_eq!(
            message("CodedIndexedFaceSet { coord Coordinate { point [ 0 0.5 0 1 2 3 ] } pos 0.1 }"),
            "point: '0.5' is not an integer residual"
        );
        assert_eq!(
            message("CodedIndexedFaceSet { coord Coordinate { point [ 1 2 ] } pos 0.1 }"),
            "point must end with a raw anchor of 3 numbers"
        );
        assert_eq!(
            message("CodedIndexedFaceSet { coord USE C }"),
            "coord must hold a Coordinate node (USE is not allowed in a coded node)"
        );
        assert_eq!(
            message("CodedIndexedFaceSet { points [ 1 ] }"),
            "CodedIndexedFaceSet has no field 'points'"
        );
    }

    #[test]
    fn residuals_are_the_integers_of_their_f32_values_within_2_pow_24() {
        // Tools that re-save a scene print MFVec3f values as floats: `3.0`, `1e2`, `-0.0`.
        let ints = "CodedIndexedFaceSet { coord Coordinate { point [ 3 -100 0 16777216 0 0 1.5 0 0 ] } pos 0.1 }";
        let floats = "CodedIndexedFaceSet { coord Coordinate { point [ 3.0 -1e2 -0.0 16777217 0 0 1.5 0 0 ] } pos 0.1 }";
        let a = with_ifs(ints, |r| r.unwrap().points);
        assert_eq!(a.ints, vec![3, -100, 0, 16_777_216, 0, 0]);
        assert_eq!(
            with_ifs(floats, |r| r.unwrap().points),
            a,
            "16777217 reads as the f32 2^24"
        );
        let src = "CodedIndexedFaceSet { coord Coordinate { point [ 3 0 0 0 16777218 0 1.5 0 0 ] } pos 0.1 }";
        let e = with_ifs(src, |r| r.unwrap_err());
        assert_eq!(e.message, "coord.point, number 4: '16777218' is not exactly representable as f32 (an integer in a float field must be within ±2^24)");
        let at = format!("#VRML V2.0 utf8\nShape {{ geometry {src} }}\n")
            .find("16777218")
            .unwrap() as u32;
        assert_eq!((e.start, e.end), (at, at + 8));
        let e = with_ifs("CodedIndexedFaceSet { texCoord TextureCoordinate { point [ -3e9 0 0.5 0.5 ] } tex -4 }", |r| r.unwrap_err());
        assert!(
            e.message.starts_with(
                "texCoord.point, number 0: '-3e9' is not exactly representable as f32"
            ),
            "{}",
            e.message
        );
        // A lossless step written `-6.0` (before the step became the integer `-6`) still reads.
        assert_eq!(
            with_ifs("CodedIndexedFaceSet { pos -6.0 tex -6 }", |r| {
                let f = r.unwrap();
                (f.pos, f.tex)
            }),
            (-6.0, -6.0)
        );
    }

    #[test]
    fn float_tokens_are_the_nearest_f32_of_their_text() {
        // Just above the midpoint 1 + 2^-24 between two f32: through f64 it would land on the
        // midpoint and round to even (1.0).
        let w = b"1.00000005960464477539062500001";
        assert_eq!(float_token(w), Some(1.000_000_1));
        assert_eq!(numbers::parse_float(w).map(|v| v as f32), Some(1.0));
        assert_eq!(float_token(b"0x10"), Some(16.0));
        assert_eq!(
            float_token(b"-0").map(f32::to_bits),
            Some((-0.0f32).to_bits())
        );
        for bad in [&b"1e39"[..], b"inf", b"nan", b"1.2.3", b""] {
            assert_eq!(float_token(bad), None, "{}", String::from_utf8_lossy(bad));
        }
    }

    #[test]
    fn reads_interpolators_with_texts_as_written() {
        let tree = wrl_syntax::parse(b"#VRML V2.0 utf8\nCodedOrientationInterpolator { ks 4 key [0.0 0 0 1.0] axs 0.014250553 ang 0.034906585 keyValue [1.0 0.0 0.0 0.0 0 0 0 14] }\n".to_vec());
        let found = find_nodes(&tree, "CodedOrientationInterpolator");
        let f = read_coded_interpolator(&found[0].node, true).unwrap();
        assert_eq!(f.ks, 4);
        assert_eq!(f.key, ["0.0", "0", "0", "1.0"]);
        assert_eq!(f.steps, vec![0.014250553f32, 0.034906585f32]);
        assert_eq!(f.key_value.len(), 8);
    }
}
