//! Test vectors for the JavaScript decoders (decoders/): coded nodes as a browser sees them
//! ("in": the fields' values, float fields as the f32 nearest to their text) and what the Rust
//! decoder makes of them ("out": the arrays `wrlc decode` writes into the plain node, floats as
//! their f32 bit patterns; or "error": its message). One JSON object a line, in the format of
//! decoders/test/vectors.js.
//!
//! Three sources: every coded node of the corpus under each option set of `wrlc encode`; the
//! worked examples of the format documents; and hand-made edge cases (half-way roundings,
//! negative keys, the largest residuals, unusual field order, absent fields, version 2,
//! raw arrays, corrupt nodes, small coded nodes with residuals changed at random, and version 3
//! nodes with their `data` cut short or changed).
//!
//! Shared by tests/js_decoders.rs and examples/js_vectors.rs (`#[path]`), so not every item is
//! used by both.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value as Json};
use wrl_scene::decode::decode_tree;
use wrl_scene::decoded_arrays::{decoded_arrays, DecodedArrays};
use wrl_scene::edit::{apply_edits, TextEdit};
use wrl_scene::encode::{encode_tree, EncodeOptions, MeshFormat, Predictor};
use wrl_scene::extract::find_nodes;
use wrl_scene::syntax_view::{FieldView, NodeView, Value};
use wrl_syntax::{numbers, LineIndex, TokenKind, Tree};

/// The coded node types and, for each, its fields with their VRML types.
const CODED_TYPES: [&str; 4] = [
    "CodedIndexedFaceSet",
    "CodedPositionInterpolator",
    "CodedOrientationInterpolator",
    "CodedPointSet",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FieldType {
    SfInt32,
    SfFloat,
    SfBool,
    /// A string, passed as its characters between the quotes (as the Rust reader takes them).
    SfString,
    /// Strings, each passed as its characters between the quotes.
    MfString,
    MfInt32,
    MfFloat,
    /// An SFNode holding `node_type` whose `array` (float numbers) is passed flat.
    Node {
        node_type: &'static str,
        array: &'static str,
    },
}

fn field_type(node_type: &str, field: &str) -> Option<FieldType> {
    use FieldType::*;
    Some(match (node_type, field) {
        (_, "version") => SfInt32,
        ("CodedIndexedFaceSet", f) => match f {
            "coord" => Node {
                node_type: "Coordinate",
                array: "point",
            },
            "texCoord" => Node {
                node_type: "TextureCoordinate",
                array: "point",
            },
            "color" => Node {
                node_type: "Color",
                array: "color",
            },
            "normal" => Node {
                node_type: "Normal",
                array: "vector",
            },
            "coordIndex" | "texCoordIndex" | "dup" | "order" | "colorIndex" | "normalIndex" => {
                MfInt32
            }
            "plain" => MfString,
            "pos" | "tex" => SfFloat,
            "pred" | "iso" | "nrm" => SfInt32,
            "colorPerVertex" | "normalPerVertex" => SfBool,
            "data" => SfString,
            _ => return None,
        },
        (_, "key") | (_, "keyValue") => MfFloat,
        (_, "ks") => SfInt32,
        (_, "data") => SfString,
        ("CodedPositionInterpolator", "pos") => SfFloat,
        ("CodedOrientationInterpolator", "axs" | "ang") => SfFloat,
        ("CodedPointSet", "coord") => Node {
            node_type: "Coordinate",
            array: "point",
        },
        ("CodedPointSet", "pos") => SfFloat,
        _ => return None,
    })
}

/// The words of a number value (bracketed or not).
fn words_of<'a>(v: &Value<'a>) -> Option<Vec<&'a [u8]>> {
    let text = match v {
        Value::NumArray(t) => t.text(),
        Value::Sf(n) | Value::Mf(n) => n.text(),
        _ => return None,
    };
    Some(numbers::words(text).map(|(_, w)| w).collect())
}

/// A float as a browser holds it: the f32 nearest to the text (hexadecimal integers too).
fn browser_f32(w: &[u8]) -> Result<f32, String> {
    numbers::parse_float(w)
        .ok_or_else(|| format!("'{}' is not a number", String::from_utf8_lossy(w)))?;
    let s = std::str::from_utf8(w).map_err(|e| e.to_string())?;
    let v = if s.starts_with("0x")
        || s.starts_with("0X")
        || s.starts_with("-0x")
        || s.starts_with("-0X")
    {
        numbers::parse_float(w).unwrap() as f32
    } else {
        s.parse::<f32>().map_err(|e| e.to_string())?
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{s}' is not finite as an f32"))
    }
}

fn browser_i32(w: &[u8]) -> Result<i32, String> {
    numbers::parse_int(w)
        .and_then(|v| i32::try_from(v).ok())
        .ok_or_else(|| format!("'{}' is not an SFInt32", String::from_utf8_lossy(w)))
}

fn float_json(v: f32) -> Json {
    Json::from(v as f64)
}

/// The fields of a coded node as a browser passes them to the decoder's Script; `Err` when the
/// node cannot be given that way (IS, USE, a value that is not of its field's type). The
/// attributes that `plain` names are left out whatever they hold (an IS binding included): the
/// decoder does not read them.
fn node_input(view: &NodeView<'_>, node_type: &str) -> Result<Map<String, Json>, String> {
    let mut out = Map::new();
    let plain: Vec<String> = match view.field("plain") {
        Some(f) => match field_input(&f, "plain", FieldType::MfString)? {
            Json::Array(names) => names
                .iter()
                .filter_map(|n| n.as_str().map(str::to_string))
                .collect(),
            _ => Vec::new(),
        },
        None => Vec::new(),
    };
    for f in view.fields() {
        let Some(name) = f.name() else { continue };
        let name = name.text_lossy().into_owned();
        // Passed through as written, by the decoder as by the PointSet it fills.
        if plain.contains(&name) || (node_type == "CodedPointSet" && name == "color") {
            continue;
        }
        let Some(ty) = field_type(node_type, &name) else {
            if matches!(
                name.as_str(),
                "ccw" | "convex" | "solid" | "creaseAngle" | "set_fraction" | "value_changed"
            ) {
                continue;
            }
            return Err(format!("{node_type} has no field {name}"));
        };
        out.insert(name.clone(), field_input(&f, &name, ty)?);
    }
    Ok(out)
}

/// A browser's Script reads `coord` even where `plain` names it (§7.3): for `coord USE C` it
/// sees C's points, here as decoded (C's holder comes first in the file, and its Script runs
/// first).
fn with_shared_points(
    mut input: Map<String, Json>,
    view: &NodeView<'_>,
    decoded: &Tree,
) -> Map<String, Json> {
    let Some(f) = view.field("coord") else {
        return input;
    };
    if input.contains_key("coord") {
        return input;
    }
    let points = match f.value() {
        Some(Value::Node(n)) => NodeView(n).field("point"),
        Some(Value::Use(u)) => {
            let name = wrl_scene::syntax_view::use_name(u).map(|t| t.text().to_vec());
            find_nodes(decoded, "Coordinate")
                .into_iter()
                .rev()
                .find(|c| c.node.def_name().map(|t| t.text().to_vec()) == name)
                .and_then(|c| c.node.field("point"))
        }
        _ => None,
    };
    let numbers: Vec<Json> = points
        .and_then(|p| p.value())
        .and_then(|v| words_of(&v))
        .unwrap_or_default()
        .iter()
        .filter_map(|w| browser_f32(w).ok().map(float_json))
        .collect();
    input.insert("coord".into(), Json::Array(numbers));
    input
}

fn field_input(f: &FieldView<'_>, name: &str, ty: FieldType) -> Result<Json, String> {
    let value = f.value().ok_or_else(|| format!("{name} has no value"))?;
    if matches!(value, Value::Is(_) | Value::Use(_)) {
        return Err(format!("{name} is given by IS or USE"));
    }
    fn single<'a>(words: Vec<&'a [u8]>, name: &str) -> Result<&'a [u8], String> {
        match words.as_slice() {
            [w] => Ok(*w),
            _ => Err(format!("{name} must hold one value")),
        }
    }
    Ok(match ty {
        FieldType::SfInt32 => Json::from(browser_i32(single(
            words_of(&value).ok_or("not a number")?,
            name,
        )?)?),
        FieldType::SfFloat => float_json(browser_f32(single(
            words_of(&value).ok_or("not a number")?,
            name,
        )?)?),
        FieldType::MfInt32 => {
            let words = words_of(&value).ok_or_else(|| format!("{name} must hold numbers"))?;
            Json::Array(
                words
                    .iter()
                    .map(|w| browser_i32(w).map(Json::from))
                    .collect::<Result<_, _>>()?,
            )
        }
        FieldType::MfFloat => {
            let words = words_of(&value).ok_or_else(|| format!("{name} must hold numbers"))?;
            Json::Array(
                words
                    .iter()
                    .map(|w| browser_f32(w).map(float_json))
                    .collect::<Result<_, _>>()?,
            )
        }
        FieldType::SfString => {
            let Value::Sf(n) = value else {
                return Err(format!("{name} must be a string"));
            };
            let tokens: Vec<_> = n.significant_tokens().collect();
            match tokens.as_slice() {
                [t] if t.text().len() >= 2
                    && t.text().starts_with(b"\"")
                    && t.text().ends_with(b"\"") =>
                {
                    let inner = &t.text()[1..t.text().len() - 1];
                    Json::String(String::from_utf8_lossy(inner).into_owned())
                }
                _ => return Err(format!("{name} must be a string")),
            }
        }
        FieldType::MfString => {
            let (Value::Sf(n) | Value::Mf(n)) = value else {
                return Err(format!("{name} must hold strings"));
            };
            let mut names = Vec::new();
            for t in n.significant_tokens() {
                match t.kind() {
                    TokenKind::LBracket | TokenKind::RBracket => {}
                    TokenKind::String => {
                        let w = t.text();
                        names.push(Json::String(
                            String::from_utf8_lossy(&w[1..w.len() - 1]).into_owned(),
                        ));
                    }
                    _ => return Err(format!("{name} must hold strings")),
                }
            }
            Json::Array(names)
        }
        FieldType::SfBool => {
            let Value::Sf(n) = value else {
                return Err(format!("{name} must be TRUE or FALSE"));
            };
            let tokens: Vec<_> = n.significant_tokens().collect();
            match tokens.as_slice() {
                [t] if t.kind() == TokenKind::KwTrue => Json::Bool(true),
                [t] if t.kind() == TokenKind::KwFalse => Json::Bool(false),
                _ => return Err(format!("{name} must be TRUE or FALSE")),
            }
        }
        FieldType::Node { node_type, array } => match value {
            Value::Node(n) => {
                let node = NodeView(n);
                if node
                    .type_name()
                    .is_none_or(|t| t.text() != node_type.as_bytes())
                {
                    return Err(format!("{name} must hold a {node_type}"));
                }
                let mut numbers = Vec::new();
                for g in node.fields() {
                    let Some(gname) = g.name() else { continue };
                    if gname.text() != array.as_bytes() {
                        return Err(format!(
                            "{node_type} field {} is not passed",
                            gname.text_lossy()
                        ));
                    }
                    let v = g
                        .value()
                        .ok_or_else(|| format!("{name}.{array} has no value"))?;
                    let words =
                        words_of(&v).ok_or_else(|| format!("{name}.{array} must hold numbers"))?;
                    numbers = words
                        .iter()
                        .map(|w| browser_f32(w).map(float_json))
                        .collect::<Result<_, _>>()?;
                }
                Json::Array(numbers)
            }
            Value::Sf(n)
                if n.significant_tokens()
                    .any(|t| t.kind() == TokenKind::KwNull) =>
            {
                Json::Null
            }
            _ => return Err(format!("{name} must hold a {node_type} or NULL")),
        },
    })
}

fn bits(v: &[f32]) -> Json {
    Json::Array(v.iter().map(|x| Json::from(x.to_bits())).collect())
}

fn bits_or_null(v: &Option<Vec<f32>>) -> Json {
    v.as_ref().map_or(Json::Null, |v| bits(v))
}

fn ints(v: &[i32]) -> Json {
    Json::Array(v.iter().map(|&x| Json::from(x)).collect())
}

fn output(a: &DecodedArrays) -> Json {
    match a {
        DecodedArrays::Mesh(m) => json!({
            "coordIndex": ints(&m.coord_index),
            "coord": bits(&m.coord),
            "texCoord": bits_or_null(&m.tex_coord),
            "texCoordIndex": ints(&m.tex_coord_index),
            "color": bits_or_null(&m.color),
            "colorIndex": ints(&m.color_index),
            "normal": bits_or_null(&m.normal),
            "normalIndex": ints(&m.normal_index),
        }),
        DecodedArrays::Interpolator { key, key_value } => {
            json!({"key": bits(key), "keyValue": bits(key_value)})
        }
        DecodedArrays::Points(p) => json!({"coord": bits(p)}),
    }
}

/// Vectors written for one source, by node type and outcome.
#[derive(Clone, Debug, Default)]
pub struct Counts {
    /// (type, "ok" | "error") → count.
    pub by_type: BTreeMap<(String, &'static str), usize>,
    /// Coded nodes that cannot be given to a browser's decoder as fields (IS, USE, ...).
    pub skipped: usize,
    /// Vectors left out as repeats of earlier ones.
    pub repeats: usize,
}

impl Counts {
    pub fn total(&self) -> usize {
        self.by_type.values().sum()
    }
    pub fn summary(&self) -> String {
        let mut parts: Vec<String> = self
            .by_type
            .iter()
            .map(|((t, o), n)| format!("{t} {o} {n}"))
            .collect();
        if self.skipped > 0 {
            parts.push(format!("skipped {}", self.skipped));
        }
        if self.repeats > 0 {
            parts.push(format!("repeats left out {}", self.repeats));
        }
        parts.join(", ")
    }
}

/// One vector: its line, and a hash of its type and input (to leave out repeats).
struct Entry {
    input_hash: u128,
    node_type: &'static str,
    outcome: &'static str,
    line: String,
}

/// 128 bits of SipHash of `parts` (two differently seeded 64-bit hashes): repeats are left out
/// by this key, so a collision would drop a vector; at 10^5 vectors its odds are about 10^-29.
fn hash128(parts: &[&str]) -> u128 {
    use std::hash::{Hash, Hasher};
    let half = |seed: u8| {
        let mut h = std::hash::DefaultHasher::new();
        seed.hash(&mut h);
        parts.hash(&mut h);
        h.finish() as u128
    };
    (half(1) << 64) | half(2)
}

/// One JSONL file being written.
#[derive(Default)]
pub struct VectorFile {
    entries: Vec<Entry>,
    pub skipped: usize,
    /// Vectors left out because an earlier one had the same type and input.
    pub repeats: usize,
}

impl VectorFile {
    fn push(
        &mut self,
        id: String,
        node_type: &'static str,
        input: Map<String, Json>,
        result: Result<Json, String>,
    ) {
        let input = Json::Object(input);
        let input_hash = hash128(&[node_type, &input.to_string()]);
        let mut line = Map::new();
        line.insert("id".into(), Json::String(id));
        line.insert("type".into(), Json::String(node_type.into()));
        line.insert("in".into(), input);
        let outcome = match result {
            Ok(out) => {
                line.insert("out".into(), out);
                "ok"
            }
            Err(e) => {
                line.insert("error".into(), Json::String(e));
                "error"
            }
        };
        self.entries.push(Entry {
            input_hash,
            node_type,
            outcome,
            line: Json::Object(line).to_string(),
        });
    }

    /// The vectors by type and outcome.
    pub fn counts(&self) -> Counts {
        let mut c = Counts {
            skipped: self.skipped,
            repeats: self.repeats,
            ..Counts::default()
        };
        for e in &self.entries {
            *c.by_type
                .entry((e.node_type.to_string(), e.outcome))
                .or_default() += 1;
        }
        c
    }

    fn append(&mut self, other: VectorFile) {
        self.entries.extend(other.entries);
        self.skipped += other.skipped;
        self.repeats += other.repeats;
    }

    /// Leaves out the vectors whose type and input are in `seen` or repeat an earlier one here
    /// (the same input decodes the same way), and adds the rest to `seen`.
    fn without_repeats(&mut self, seen: &mut std::collections::HashSet<u128>) {
        let before = self.entries.len();
        self.entries.retain(|e| seen.insert(e.input_hash));
        self.repeats += before - self.entries.len();
    }

    /// Adds every coded node of a coded scene, each named `{name} #{n} line {L} ({tag})`.
    /// `want_errors`: whether a node the Rust decoder rejects is expected (hand-made cases);
    /// otherwise a rejected node is a failure of the encoder and panics.
    pub fn add_scene(&mut self, name: &str, tag: &str, coded: &[u8], want_errors: bool) -> usize {
        let tree = wrl_syntax::parse(coded.to_vec());
        self.add_tree(
            &|n, line| format!("{name} #{n} line {line} ({tag})"),
            &tree,
            want_errors,
        )
    }

    /// Adds a hand-made case: a scene with one coded node, named `name`.
    pub fn add_case(&mut self, name: &str, text: &[u8], want_errors: bool) {
        let tree = wrl_syntax::parse(text.to_vec());
        let added = self.add_tree(&|_, _| name.to_string(), &tree, want_errors);
        assert_eq!(added, 1, "{name}: one coded node expected");
    }

    /// [`VectorFile::add_case`] for a scene with `count` coded nodes (a mesh on another coded
    /// mesh's Coordinate, docs/coded-format.md §7.3).
    pub fn add_case_of(&mut self, name: &str, text: &[u8], want_errors: bool, count: usize) {
        let tree = wrl_syntax::parse(text.to_vec());
        let added = self.add_tree(&|_, _| name.to_string(), &tree, want_errors);
        assert_eq!(added, count, "{name}: {count} coded nodes expected");
    }

    fn add_tree(
        &mut self,
        id: &dyn Fn(usize, u32) -> String,
        tree: &Tree,
        want_errors: bool,
    ) -> usize {
        let decoded = decode_tree(tree);
        let back = wrl_syntax::parse(apply_edits(tree.text(), &decoded.edits));
        let results: BTreeMap<u32, Result<(), String>> = decoded
            .nodes
            .iter()
            .map(|n| (n.start, n.result.clone().map_err(|p| p.message)))
            .collect();
        let index = LineIndex::new(tree.text());
        let mut nodes: Vec<(&'static str, NodeView<'_>)> = CODED_TYPES
            .iter()
            .flat_map(|t| find_nodes(tree, t).into_iter().map(move |f| (*t, f.node)))
            .collect();
        nodes.sort_by_key(|(_, v)| v.0.start());
        let mut added = 0;
        for (n, (ty, view)) in nodes.into_iter().enumerate() {
            let (line, _) = index.line_col(tree.text(), view.0.start());
            let node_id = id(n, line);
            let input = match node_input(&view, ty).map(|i| with_shared_points(i, &view, &back)) {
                Ok(i) => i,
                Err(_) => {
                    self.skipped += 1;
                    continue;
                }
            };
            let whole = results
                .get(&view.0.start())
                .cloned()
                .unwrap_or_else(|| Err("not decoded".into()));
            let result = match whole {
                Err(e) => {
                    assert!(
                        want_errors,
                        "{node_id}: a coded node that the Rust decoder rejects: {e}"
                    );
                    Err(e)
                }
                Ok(()) => {
                    let mut out = output(&decoded_arrays(&view).unwrap_or_else(|e| {
                        panic!(
                            "{node_id}: decodes in the scene but not alone: {}",
                            e.message
                        )
                    }));
                    // A plain coord is passed through, as a plain attribute is (§7.3).
                    if input
                        .get("plain")
                        .and_then(|p| p.as_array())
                        .is_some_and(|p| p.iter().any(|n| n == "coord"))
                    {
                        out["coord"] = Json::Null;
                    }
                    Ok(out)
                }
            };
            self.push(node_id, ty, input, result);
            added += 1;
        }
        added
    }

    pub fn write(&self, path: &Path) {
        let mut text = String::with_capacity(self.entries.iter().map(|e| e.line.len() + 1).sum());
        for e in &self.entries {
            text.push_str(&e.line);
            text.push('\n');
        }
        std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

/// The option sets of the comparison, as `wrlc encode` builds them from its arguments.
pub fn option_sets() -> Vec<(&'static str, EncodeOptions)> {
    // `wrlc encode` always passes --tex-bits (default 10).
    let base = EncodeOptions {
        tex_bits: Some(10),
        ..EncodeOptions::default()
    };
    vec![
        ("default", base.clone()),
        (
            "pos-bits-12",
            EncodeOptions {
                pos_bits: Some(12),
                angle_tolerance: 1.0,
                ..base.clone()
            },
        ),
        (
            "lossless",
            EncodeOptions {
                lossless: true,
                ..base.clone()
            },
        ),
        (
            "raw-normals",
            EncodeOptions {
                raw_normals: true,
                ..base.clone()
            },
        ),
        (
            "delta",
            EncodeOptions {
                predictor: Some(Predictor::Delta),
                ..base.clone()
            },
        ),
        (
            "parallelogram",
            EncodeOptions {
                predictor: Some(Predictor::Parallelogram),
                ..base.clone()
            },
        ),
        (
            "format-3",
            EncodeOptions {
                format: MeshFormat::Version3,
                ..base
            },
        ),
    ]
}

/// The coded text of a scene, as `wrlc encode --force` codes it, without the whole-file rule
/// (a small file that coding would make larger after gzip keeps its coded nodes here: more
/// vectors).
pub fn encode(text: &[u8], options: &EncodeOptions) -> Vec<u8> {
    let tree = wrl_syntax::parse(text.to_vec());
    let encoded = encode_tree(&tree, options);
    apply_edits(tree.text(), &encoded.edits)
}

/// The corpus directories the comparison covers.
pub const CORPUS_DIRS: [&str; 4] = ["animated", "meshes", "cad", "features"];

/// The corpus files of [`CORPUS_DIRS`], decompressed: empty when the corpus is missing outside
/// CI (wrl_corpus panics under CI).
pub fn corpus() -> Vec<(String, Vec<u8>)> {
    let Some(dir) = wrl_corpus::corpus_for_test() else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for sub in CORPUS_DIRS {
        for (rel, path) in wrl_corpus::scene_paths(&dir.join(sub)) {
            let bytes =
                wrl_corpus::read_maybe_gzip(&path).unwrap_or_else(|e| panic!("{sub}/{rel}: {e}"));
            out.push((format!("{sub}/{rel}"), bytes));
        }
    }
    assert!(
        out.len() > 100,
        "expected the corpus's {CORPUS_DIRS:?}, found {} files",
        out.len()
    );
    out
}

/// The vectors of every coded node of `files` coded with `options`, files coded on `threads`
/// threads (the output does not depend on it).
pub fn corpus_vectors(
    files: &[(String, Vec<u8>)],
    set: &str,
    options: &EncodeOptions,
    threads: usize,
) -> VectorFile {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let chunks: Vec<VectorFile> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads.max(1))
            .map(|_| {
                let next = &next;
                s.spawn(move || {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some((rel, bytes)) = files.get(i) else {
                            break;
                        };
                        let mut v = VectorFile::default();
                        v.add_scene(rel, set, &encode(bytes, options), false);
                        done.push((i, v));
                    }
                    done
                })
            })
            .collect();
        let mut all: Vec<(usize, VectorFile)> = workers
            .into_iter()
            .flat_map(|w| w.join().expect("a vector worker"))
            .collect();
        all.sort_by_key(|(i, _)| *i);
        all.into_iter().map(|(_, v)| v).collect()
    });
    let mut out = VectorFile::default();
    for c in chunks {
        out.append(c);
    }
    out
}

/// Writes every vector file into `dir`: one per option set of the corpus (when `files` is not
/// empty), the worked examples and the edge cases. Returns the files with their counts.
pub fn write_all(
    dir: &Path,
    files: &[(String, Vec<u8>)],
    threads: usize,
) -> Vec<(PathBuf, Counts)> {
    std::fs::create_dir_all(dir).unwrap();
    let mut written = Vec::new();
    let mut save = |name: &str, v: VectorFile| {
        let path = dir.join(name);
        v.write(&path);
        written.push((path, v.counts()));
    };
    save("spec.jsonl", cases::spec_vectors());
    save("edge.jsonl", cases::edge_vectors());
    // A node that codes the same under several option sets (most nodes have no normals, and
    // the automatic predictor picks one of the two forced ones) is checked once.
    let mut seen = std::collections::HashSet::new();
    if !files.is_empty() {
        for (set, options) in option_sets() {
            let mut v = corpus_vectors(files, set, &options, threads);
            v.without_repeats(&mut seen);
            save(&format!("corpus-{set}.jsonl"), v);
        }
    }
    written
}

pub mod cases;
pub mod version3;

/// The node that holds `field` (as in [`set_field`]) of the first node of `node_type`, and the
/// field's name there; `None` when `field` is `prop.array` and `prop` holds no node.
fn field_holder<'a, 'f>(
    tree: &'a wrl_syntax::Tree,
    text: &str,
    node_type: &str,
    field: &'f str,
) -> Option<(NodeView<'a>, &'f str)> {
    let node = find_nodes(tree, node_type)
        .first()
        .unwrap_or_else(|| panic!("no {node_type} in {text}"))
        .node;
    match field.split_once('.') {
        Some((prop, array)) => match node.field(prop).and_then(|f| f.value()) {
            Some(Value::Node(n)) => Some((NodeView(n), array)),
            _ => None,
        },
        None => Some((node, field)),
    }
}

/// Edits of a scene text: replaces the value of `field` (a field of the first node of
/// `node_type`, or of its property node when `field` is `prop.array`) with `value`, or adds
/// the field at the start of the node when it is not there.
pub fn set_field(text: &str, node_type: &str, field: &str, value: &str) -> String {
    let tree = wrl_syntax::parse(text.as_bytes().to_vec());
    let (holder, name) =
        field_holder(&tree, text, node_type, field).unwrap_or_else(|| panic!("no node in {field}"));
    let edit = match holder.field(name) {
        Some(f) => {
            let v = f.value().expect("a value");
            TextEdit {
                start: v.start() as usize,
                end: v.end() as usize,
                insert: value.as_bytes().to_vec(),
            }
        }
        None => {
            let open = holder
                .body()
                .and_then(|b| b.first_token_of(TokenKind::LBrace))
                .or_else(|| holder.0.first_token_of(TokenKind::LBrace))
                .expect("a body")
                .end() as usize;
            TextEdit::insert_at(open, format!(" {name} {value}"))
        }
    };
    String::from_utf8(apply_edits(text.as_bytes(), &[edit])).unwrap()
}

/// Removes `field` from the first node of `node_type`.
pub fn remove_field(text: &str, node_type: &str, field: &str) -> String {
    let tree = wrl_syntax::parse(text.as_bytes().to_vec());
    let node = find_nodes(&tree, node_type)[0].node;
    let f = node
        .field(field)
        .unwrap_or_else(|| panic!("no {field} in {text}"));
    let edit = TextEdit {
        start: f.0.start() as usize,
        end: f.0.end() as usize,
        insert: Vec::new(),
    };
    String::from_utf8(apply_edits(text.as_bytes(), &[edit])).unwrap()
}

/// The number words of `field` (as in [`set_field`]) of the first node of `node_type`.
pub fn field_words(text: &str, node_type: &str, field: &str) -> Vec<String> {
    let tree = wrl_syntax::parse(text.as_bytes().to_vec());
    let Some((holder, name)) = field_holder(&tree, text, node_type, field) else {
        return Vec::new();
    };
    holder
        .field(name)
        .and_then(|f| f.value())
        .and_then(|v| words_of(&v))
        .unwrap_or_default()
        .iter()
        .map(|w| String::from_utf8_lossy(w).into_owned())
        .collect()
}

/// The text of the first node of `node_type` in a scene.
pub fn node_text(text: &str, node_type: &str) -> String {
    let tree = wrl_syntax::parse(text.as_bytes().to_vec());
    let found = find_nodes(&tree, node_type);
    let n = found
        .first()
        .unwrap_or_else(|| panic!("no {node_type} in {text}"))
        .node
        .0;
    String::from_utf8_lossy(&text.as_bytes()[n.start() as usize..n.end() as usize]).into_owned()
}
