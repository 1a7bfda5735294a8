//! Hovers, folds and inlay hints on coded nodes, over the protocol: the numbers they show are
//! checked against the scene coded and decoded whole, as `wrlc encode` / `wrlc decode` do.

mod support;

use std::io::Write;

use base64::Engine;
use serde_json::{json, Value};
use support::{pos_at, TestClient};
use wrl_scene::coded::write::plain_f32;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions, Encoded};
use wrl_scene::extract::{find_nodes, floats_of, ints_of};
use wrl_syntax::Tree;

const URI: &str = "file:///coded.wrl";

fn sample() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../samples/sample.wrl"
    ))
    .unwrap()
}

fn encode(text: &str) -> (String, Encoded) {
    let tree = wrl_syntax::parse(text.as_bytes().to_vec());
    let enc = encode_tree(&tree, &EncodeOptions::default());
    (
        String::from_utf8(apply_edits(text.as_bytes(), &enc.edits)).unwrap(),
        enc,
    )
}

fn decode(text: &str) -> String {
    let tree = wrl_syntax::parse(text.as_bytes().to_vec());
    String::from_utf8(apply_edits(
        text.as_bytes(),
        &wrl_scene::decode::decode_tree(&tree).edits,
    ))
    .unwrap()
}

fn gz(bytes: &[u8]) -> usize {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    e.write_all(bytes).unwrap();
    e.finish().unwrap().len()
}

fn thousands(n: usize) -> String {
    let d = n.to_string();
    d.chars()
        .enumerate()
        .flat_map(|(i, c)| {
            (i > 0 && (d.len() - i).is_multiple_of(3))
                .then_some(',')
                .into_iter()
                .chain([c])
        })
        .collect()
}

/// Spans of the nodes of a type outside PROTO bodies, in text order.
fn spans(tree: &Tree, ty: &str) -> Vec<(usize, usize)> {
    find_nodes(tree, ty)
        .iter()
        .filter(|f| !f.in_proto)
        .map(|f| (f.node.0.start() as usize, f.node.0.end() as usize))
        .collect()
}

/// The end of the type name of the node spanning `span`.
fn type_end(text: &str, span: (usize, usize), ty: &str) -> usize {
    span.0 + text[span.0..].find(ty).unwrap() + ty.len()
}

async fn hover(c: &mut TestClient, text: &str, at: usize) -> String {
    let r = c
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": URI}, "position": pos_at(text, at)}),
        )
        .await;
    r["result"]["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string()
}

/// The first decoded points and faces of a plain mesh as the preview writes them.
fn mesh_preview_lines(
    node: &wrl_scene::syntax_view::NodeView<'_>,
) -> (Vec<String>, Vec<String>, usize, usize) {
    let Some(wrl_scene::syntax_view::Value::Node(coord)) =
        node.field("coord").and_then(|f| f.value())
    else {
        panic!("a Coordinate")
    };
    let point = floats_of(
        &wrl_scene::syntax_view::NodeView(coord)
            .field("point")
            .unwrap()
            .value()
            .unwrap(),
    )
    .unwrap()
    .values;
    let index = ints_of(&node.field("coordIndex").unwrap().value().unwrap()).unwrap();
    let faces: Vec<&[i32]> = index
        .split(|&i| i == -1)
        .filter(|f| !f.is_empty())
        .collect();
    let points: Vec<String> = point
        .chunks(3)
        .take(8)
        .map(|p| {
            format!(
                "  {},",
                p.iter()
                    .map(|&x| plain_f32(x as f32))
                    .collect::<Vec<_>>()
                    .join(" ")
            )
        })
        .collect();
    let face_lines = faces
        .iter()
        .take(8)
        .map(|f| {
            format!(
                "  {} -1,",
                f.iter()
                    .map(|i| i.to_string())
                    .collect::<Vec<_>>()
                    .join(" ")
            )
        })
        .collect();
    (points, face_lines, point.len() / 3, faces.len())
}

/// The PNG of the hover's data URI: its size and how many pixels are drawn.
fn thumbnail(markdown: &str) -> Option<((u32, u32), usize)> {
    let start = markdown.find("![thumbnail](data:image/png;base64,")?
        + "![thumbnail](data:image/png;base64,".len();
    let end = start + markdown[start..].find(')').unwrap();
    let png = base64::engine::general_purpose::STANDARD
        .decode(&markdown[start..end])
        .expect("base64");
    let mut reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    let drawn = buf[..info.buffer_size()]
        .chunks_exact(4)
        .filter(|p| p[3] == 255)
        .count();
    Some(((info.width, info.height), drawn))
}

/// The number after `prefix` in `s`.
fn number_after(s: &str, prefix: &str) -> f64 {
    let at = s.find(prefix).unwrap_or_else(|| panic!("{prefix} in {s}")) + prefix.len();
    s[at..]
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// The bits the encoder reports in a node's detail line (`13 position bits`, `(12 bits)`).
/// The bits a grid array of a coded node stands for (`pos` with the Coordinate's points in 3
/// dimensions, `tex` with the TextureCoordinate's in 2): the steps its decoded values span, for
/// an array coded without a bit count (lossless on the integer or decimal grid).
fn grid_bits(
    ctree: &Tree,
    coded: &str,
    span: (usize, usize),
    dtree: &Tree,
    k: usize,
    (step_field, node_field, dims): (&str, &str, usize),
) -> u32 {
    grid_of(ctree, coded, span, dtree, k, (step_field, node_field, dims)).0
}

/// [`grid_bits`], and whether the grid is the lossless decimal one (a negative step field).
fn grid_of(
    ctree: &Tree,
    coded: &str,
    span: (usize, usize),
    dtree: &Tree,
    k: usize,
    (step_field, node_field, dims): (&str, &str, usize),
) -> (u32, bool) {
    let cnode = find_nodes(ctree, "CodedIndexedFaceSet")
        .into_iter()
        .find(|f| f.node.0.start() as usize == span.0)
        .unwrap()
        .node;
    let pos = cnode.field(step_field).unwrap().value().unwrap();
    let field: f64 = coded[pos.start() as usize..pos.end() as usize]
        .trim()
        .parse()
        .unwrap();
    let step = if field < 0.0 {
        10f64.powi(field as i32)
    } else {
        field
    };
    let plain = find_nodes(dtree, "IndexedFaceSet")
        .into_iter()
        .filter(|f| !f.in_proto)
        .nth(k)
        .unwrap()
        .node;
    let Some(wrl_scene::syntax_view::Value::Node(n)) = plain.field(node_field).unwrap().value()
    else {
        panic!("a {node_field} node")
    };
    let points = floats_of(
        &wrl_scene::syntax_view::NodeView(n)
            .field("point")
            .unwrap()
            .value()
            .unwrap(),
    )
    .unwrap()
    .values;
    let range = (0..dims)
        .map(|a| {
            let v = points.iter().skip(a).step_by(dims);
            v.clone().fold(f64::MIN, |m, &x| m.max(x)) - v.fold(f64::MAX, |m, &x| m.min(x))
        })
        .fold(0.0, f64::max);
    (
        ((range / step).round().log2().ceil() as u32).max(1),
        field < 0.0,
    )
}

const POS: (&str, &str, usize) = ("pos", "coord", 3);
const TEX: (&str, &str, usize) = ("tex", "texCoord", 2);

fn detail_bits(detail: &str) -> u32 {
    let words: Vec<&str> = detail
        .split([' ', '(', ')', ','])
        .filter(|w| !w.is_empty())
        .collect();
    let i = words
        .iter()
        .position(|w| w.starts_with("bits"))
        .unwrap_or_else(|| panic!("bits in {detail}"));
    let n = if words[i - 1] == "position" {
        words[i - 2]
    } else {
        words[i - 1]
    };
    n.parse().unwrap()
}

#[tokio::test]
async fn coded_mesh_hover_shows_sizes_error_preview_and_thumbnail() {
    let plain = sample();
    let (coded, enc) = encode(&plain);
    let decoded = decode(&coded);
    let (ctree, dtree) = (
        wrl_syntax::parse(coded.as_bytes().to_vec()),
        wrl_syntax::parse(decoded.as_bytes().to_vec()),
    );
    let coded_meshes = spans(&ctree, "CodedIndexedFaceSet");
    let decoded_meshes = find_nodes(&dtree, "IndexedFaceSet")
        .into_iter()
        .filter(|f| !f.in_proto)
        .collect::<Vec<_>>();
    assert_eq!(coded_meshes.len(), 3, "the sample's three meshes are coded");
    assert_eq!(decoded_meshes.len(), 3);

    let mut c = TestClient::start();
    let init = c
        .initialize(
            json!({"textDocument": {"hover": {"contentFormat": ["markdown", "plaintext"]}}}),
        )
        .await;
    assert_eq!(init["capabilities"]["inlayHintProvider"], true);
    c.open(URI, &coded).await;

    for (k, (&span, d)) in coded_meshes.iter().zip(&decoded_meshes).enumerate() {
        let at = type_end(&coded, span, "CodedIndexedFaceSet") - 3;
        let h = hover(&mut c, &coded, at).await;
        let node_text = &coded.as_bytes()[span.0..span.1];
        let decoded_text = d.node.0.text();
        // Bytes and gzip -9 bytes, coded as written and decoded as `wrlc decode` writes it.
        let coded_row = format!(
            "| coded (as written) | {} | {} |",
            thousands(node_text.len()),
            thousands(gz(node_text))
        );
        let decoded_row = format!(
            "| decoded | {} | {} |",
            thousands(decoded_text.len()),
            thousands(gz(decoded_text))
        );
        assert!(
            h.contains(&coded_row) && h.contains(&decoded_row),
            "mesh {k}: {coded_row} / {decoded_row} in\n{h}"
        );
        // The preview: the decoded file's first points and faces.
        let (points, faces, n_points, n_faces) = mesh_preview_lines(&d.node);
        let head = format!(
            "**Decoded preview** (first {} of {} points, first {} of {} faces)",
            n_points.min(8),
            thousands(n_points),
            n_faces.min(8),
            thousands(n_faces)
        );
        assert!(h.contains(&head), "mesh {k}: {head} in\n{h}");
        let block = &h[h
            .find("```vrml\ncoord Coordinate { point [\n")
            .unwrap_or_else(|| panic!("{h}"))..];
        let lines: Vec<&str> = block.lines().collect();
        assert_eq!(lines[2..2 + points.len()], points[..], "mesh {k}");
        let ci = lines.iter().position(|l| *l == "coordIndex [").unwrap();
        assert_eq!(lines[ci + 1..ci + 1 + faces.len()], faces[..], "mesh {k}");
        // The error bound: half the `pos` step per axis, and half-step·√3.
        let cnode = find_nodes(&ctree, "CodedIndexedFaceSet")
            .into_iter()
            .find(|f| f.node.0.start() as usize == span.0)
            .unwrap()
            .node;
        let pos = cnode.field("pos").unwrap().value().unwrap();
        let step: f64 = coded[pos.start() as usize..pos.end() as usize]
            .trim()
            .parse()
            .unwrap();
        let half = number_after(&h, "each coordinate within ±");
        // Four significant digits.
        assert!(
            (half - step / 2.0).abs() <= 1e-3 * step,
            "mesh {k}: ±{half} for step {step}"
        );
        assert!(
            h.contains("(half the step, per axis)") && h.contains("(half-step·√3)"),
            "{h}"
        );
        // The Table 1 row and the bits the encoder chose for the plain mesh.
        let detail = &enc
            .nodes
            .iter()
            .filter(|n| n.type_name == "IndexedFaceSet")
            .nth(k)
            .unwrap()
            .result
            .as_ref()
            .unwrap()
            .detail;
        // A node the encoder coded lossless (the sample's integer cube) has no bit count of
        // its own: the hover gives the bits its grid spans.
        let bits = if detail.contains("lossless") {
            grid_bits(&ctree, &coded, span, &dtree, k, POS)
        } else {
            detail_bits(detail)
        };
        assert!(
            h.contains(&format!(
                "`pos {}`",
                &h[h.find("`pos ").unwrap() + 5..].split('`').next().unwrap()
            )) && h.contains(&format!(", {bits} bits:")),
            "mesh {k}: {bits} bits in\n{h}"
        );
        // The thumbnail: a 128 × 128 PNG with something drawn.
        let ((w, hgt), drawn) =
            thumbnail(&h).unwrap_or_else(|| panic!("mesh {k}: no thumbnail in\n{h}"));
        assert_eq!((w, hgt), (128, 128));
        assert!(drawn > 500, "mesh {k}: only {drawn} pixels drawn");
    }

    // Interpolators: the preview shows the decoded keys and values.
    let pi = spans(&ctree, "CodedPositionInterpolator")[0];
    let h = hover(
        &mut c,
        &coded,
        type_end(&coded, pi, "CodedPositionInterpolator") - 3,
    )
    .await;
    let dp = &find_nodes(&dtree, "PositionInterpolator")[0].node;
    let keys = floats_of(&dp.field("key").unwrap().value().unwrap())
        .unwrap()
        .values;
    let values = floats_of(&dp.field("keyValue").unwrap().value().unwrap())
        .unwrap()
        .values;
    let key_line = format!(
        "key [ {}{} ]",
        keys.iter()
            .take(8)
            .map(|&k| plain_f32(k as f32))
            .collect::<Vec<_>>()
            .join(", "),
        if keys.len() > 8 { ", …" } else { "" }
    );
    assert!(
        h.contains(&format!(
            "**Decoded preview** (first 8 of {} keys and values)",
            keys.len()
        )),
        "{h}"
    );
    assert!(h.contains(&key_line), "{key_line} in\n{h}");
    let first_value = format!(
        "keyValue [\n  {},\n",
        values[..3]
            .iter()
            .map(|&x| plain_f32(x as f32))
            .collect::<Vec<_>>()
            .join(" ")
    );
    assert!(h.contains(&first_value), "{first_value} in\n{h}");
    let text = &coded.as_bytes()[pi.0..pi.1];
    assert!(
        h.contains(&format!(
            "| coded (as written) | {} | {} |",
            thousands(text.len()),
            thousands(gz(text))
        )),
        "{h}"
    );
    assert!(
        h.contains(&format!(
            "| decoded | {} | {} |",
            thousands(dp.0.text().len()),
            thousands(gz(dp.0.text()))
        )),
        "{h}"
    );
    assert!(
        !h.contains("data:image/png"),
        "no thumbnail for an interpolator"
    );
}

#[tokio::test]
async fn no_thumbnail_for_a_client_without_markdown_hovers() {
    let (coded, _) = encode(&sample());
    let span = spans(
        &wrl_syntax::parse(coded.as_bytes().to_vec()),
        "CodedIndexedFaceSet",
    )[0];
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    c.open(URI, &coded).await;
    let h = hover(
        &mut c,
        &coded,
        span.0 + coded[span.0..].find("CodedIndexedFaceSet").unwrap() + 1,
    )
    .await;
    assert!(
        h.contains("| decoded |") && h.contains("**Decoded preview**"),
        "{h}"
    );
    assert!(!h.contains("data:image"), "{h}");
}

#[tokio::test]
async fn plain_node_hover_shows_what_coding_would_save() {
    let plain = sample();
    let (coded, _) = encode(&plain);
    let (ptree, ctree) = (
        wrl_syntax::parse(plain.as_bytes().to_vec()),
        wrl_syntax::parse(coded.as_bytes().to_vec()),
    );
    let mut c = TestClient::start();
    c.initialize(json!({"textDocument": {"hover": {"contentFormat": ["markdown"]}}}))
        .await;
    c.open(URI, &plain).await;
    for (ty, coded_ty) in [
        ("IndexedFaceSet", "CodedIndexedFaceSet"),
        ("PositionInterpolator", "CodedPositionInterpolator"),
    ] {
        let span = spans(&ptree, ty)[0];
        let cspan = spans(&ctree, coded_ty)[0];
        let h = hover(&mut c, &plain, type_end(&plain, span, ty) - 2).await;
        let (now, then) = (
            &plain.as_bytes()[span.0..span.1],
            &coded.as_bytes()[cspan.0..cspan.1],
        );
        assert!(
            h.contains(&format!(
                "| now | {} | {} |",
                thousands(now.len()),
                thousands(gz(now))
            )),
            "{ty}: {h}"
        );
        assert!(
            h.contains(&format!(
                "| coded (default options) | {} | {} |",
                thousands(then.len()),
                thousands(gz(then))
            )),
            "{ty}: {h}"
        );
        let saved = format!(
            "Coding would save {:.0}% of the bytes",
            100.0 * (now.len() - then.len()) as f64 / now.len() as f64
        );
        assert!(h.contains(&saved), "{saved} in {h}");
        assert!(
            h.contains("(the actual largest error of the decoded values)"),
            "{h}"
        );
    }
    // The plain terrain mesh gets a thumbnail too.
    let span = spans(&ptree, "IndexedFaceSet")[0];
    let h = hover(&mut c, &plain, type_end(&plain, span, "IndexedFaceSet") - 2).await;
    assert_eq!(thumbnail(&h).map(|t| t.0), Some((128, 128)));
    // An interpolator too small to gain says why.
    let span = spans(&ptree, "OrientationInterpolator")[0];
    let h = hover(
        &mut c,
        &plain,
        type_end(&plain, span, "OrientationInterpolator") - 2,
    )
    .await;
    assert!(
        h.contains("Not coded with the default options: coding would not make it smaller"),
        "{h}"
    );
}

/// The summaries the coded sample's nodes should have, from the encoder's report of the
/// plain nodes, and where their type names end.
fn expected_summaries(plain: &str, coded: &str, enc: &Encoded) -> Vec<(usize, String)> {
    let stats = wrl_scene::stats::scene_stats(
        &wrl_syntax::parse(plain.as_bytes().to_vec()),
        &EncodeOptions::default(),
    );
    let ctree = wrl_syntax::parse(coded.as_bytes().to_vec());
    let mut out = Vec::new();
    let dtree = wrl_syntax::parse(decode(coded).into_bytes());
    for (k, (span, row)) in spans(&ctree, "CodedIndexedFaceSet")
        .into_iter()
        .zip(&stats.meshes)
        .enumerate()
    {
        let bits = |b: u32| {
            if b == 1 {
                "1 bit".to_string()
            } else {
                format!("{b} bits")
            }
        };
        // Lossless texture coordinates have no bit count from the encoder: the summary gives
        // the bits their decimal grid spans, and says lossless.
        let tex = match (row.tex_bits, row.tex_coords > 0) {
            (Some(b), _) => format!(" · tex {}", bits(b)),
            (None, true) => {
                let (b, decimal) = grid_of(&ctree, coded, span, &dtree, k, TEX);
                format!(
                    " · tex {}{}",
                    bits(b),
                    if decimal { " lossless" } else { "" }
                )
            }
            (None, false) => String::new(),
        };
        let position_bits = row
            .position_bits
            .unwrap_or_else(|| grid_bits(&ctree, coded, span, &dtree, k, POS));
        let label = format!(
            "⟨{} polygons · {} points · {}{tex}⟩",
            thousands(row.polygons),
            thousands(row.positions),
            bits(position_bits)
        );
        out.push((type_end(coded, span, "CodedIndexedFaceSet"), label));
    }
    let p = enc
        .nodes
        .iter()
        .find(|n| n.type_name == "PositionInterpolator")
        .unwrap()
        .result
        .as_ref()
        .unwrap();
    let span = spans(&ctree, "CodedPositionInterpolator")[0];
    out.push((
        type_end(coded, span, "CodedPositionInterpolator"),
        format!(
            "⟨{} keys · {} bits⟩",
            stats.positions[0].keys,
            detail_bits(&p.detail)
        ),
    ));
    out.sort();
    out
}

#[tokio::test]
async fn coded_arrays_fold_and_hint_with_their_summary() {
    let plain = sample();
    let (coded, enc) = encode(&plain);
    let expected = expected_summaries(&plain, &coded, &enc);
    // The terrain's texture coordinates have 4 decimals: coded on the lossless 10^-4 grid
    // (`tex -4`), which spans 10,000 steps over [0, 1], 14 bits.
    assert_eq!(
        expected[0].1, "⟨323 polygons · 289 points · 13 bits · tex 14 bits lossless⟩",
        "the sample's terrain"
    );
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    c.open(URI, &coded).await;

    // Folding: every coded array inside a coded node shows the node's summary.
    let folds = c
        .request(
            "textDocument/foldingRange",
            json!({"textDocument": {"uri": URI}}),
        )
        .await["result"]
        .as_array()
        .unwrap()
        .clone();
    let ctree = wrl_syntax::parse(coded.as_bytes().to_vec());
    let mut nodes: Vec<(usize, usize)> = ["CodedIndexedFaceSet", "CodedPositionInterpolator"]
        .iter()
        .flat_map(|t| spans(&ctree, t))
        .collect();
    nodes.sort();
    for (i, (&(start, end), (_, label))) in nodes.iter().zip(&expected).enumerate() {
        let (l0, l1) = (
            coded[..start].matches('\n').count() as u64,
            coded[..end].matches('\n').count() as u64,
        );
        let inside: Vec<&str> = folds
            .iter()
            .filter(|f| {
                f["startLine"].as_u64().unwrap() >= l0 && f["endLine"].as_u64().unwrap() <= l1
            })
            .filter_map(|f| f["collapsedText"].as_str())
            .collect();
        // The node itself folds to its summary (its arrays may be on one line each, which do
        // not fold); every array of it that does fold shows the same.
        let own = folds.iter().find(|f| {
            f["startLine"].as_u64() == Some(l0)
                && f["endLine"].as_u64() == Some(l1)
                && f["collapsedText"].is_string()
        });
        assert_eq!(
            own.and_then(|f| f["collapsedText"].as_str()),
            Some(label.as_str()),
            "node {i}: {folds:?}"
        );
        assert!(inside.iter().all(|t| t == label), "{label}: {inside:?}");
    }
    // Plain arrays keep their counts: the sample's orientation interpolator is too small to code.
    assert!(
        folds
            .iter()
            .filter_map(|f| f["collapsedText"].as_str())
            .any(|t| t == "⟨5 rotations⟩"),
        "{folds:?}"
    );

    // Inlay hints: the same summaries, right after each type name.
    let whole = json!({"start": {"line": 0, "character": 0}, "end": pos_at(&coded, coded.len())});
    let hints = c
        .request(
            "textDocument/inlayHint",
            json!({"textDocument": {"uri": URI}, "range": whole}),
        )
        .await["result"]
        .as_array()
        .unwrap()
        .clone();
    let got: Vec<(Value, String)> = hints
        .iter()
        .map(|h| {
            (
                h["position"].clone(),
                h["label"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let want: Vec<(Value, String)> = expected
        .iter()
        .map(|(at, l)| (pos_at(&coded, *at), l.clone()))
        .collect();
    assert_eq!(got, want);
    // Only the range asked for: the lines of the second mesh.
    let (s, e) = nodes[1];
    let range = json!({"start": pos_at(&coded, s), "end": pos_at(&coded, e)});
    let hints = c
        .request(
            "textDocument/inlayHint",
            json!({"textDocument": {"uri": URI}, "range": range}),
        )
        .await["result"]
        .as_array()
        .unwrap()
        .clone();
    assert_eq!(hints.len(), 1, "{hints:?}");
    assert_eq!(hints[0]["label"], expected[1].1.as_str());
    assert_eq!(hints[0]["position"], pos_at(&coded, expected[1].0));
}

/// A corpus mesh coded whole: the hover on its first coded node measures what decoding the
/// whole file writes for it, and draws it.
#[tokio::test]
async fn corpus_mesh_hover_matches_the_whole_file_decode() {
    let Some(dir) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let path = dir.join("meshes/bunny.wrl");
    let bytes =
        wrl_corpus::read_maybe_gzip(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let plain = String::from_utf8_lossy(&bytes).into_owned();
    let (coded, _) = encode(&plain);
    let decoded = decode(&coded);
    let ctree = wrl_syntax::parse(coded.as_bytes().to_vec());
    let dtree = wrl_syntax::parse(decoded.as_bytes().to_vec());
    let span = *spans(&ctree, "CodedIndexedFaceSet")
        .first()
        .expect("the bunny is coded");
    let d = find_nodes(&dtree, "IndexedFaceSet")
        .into_iter()
        .find(|f| !f.in_proto)
        .unwrap();

    let mut c = TestClient::start();
    c.initialize(json!({"textDocument": {"hover": {"contentFormat": ["markdown"]}}}))
        .await;
    c.open(URI, &coded).await;
    let h = hover(
        &mut c,
        &coded,
        type_end(&coded, span, "CodedIndexedFaceSet") - 1,
    )
    .await;
    let dt = d.node.0.text();
    assert!(
        h.contains(&format!(
            "| decoded | {} | {} |",
            thousands(dt.len()),
            thousands(gz(dt))
        )),
        "{h}"
    );
    let (points, faces, n_points, _) = mesh_preview_lines(&d.node);
    assert!(n_points > 1000, "a real mesh: {n_points} points");
    assert!(
        h.contains(&format!("{}\n", points.join("\n"))) && h.contains(&faces.join("\n")),
        "{h}"
    );
    let (size, drawn) = thumbnail(&h).expect("a thumbnail");
    assert_eq!(size, (128, 128));
    assert!(drawn > 1000, "{drawn} pixels drawn");
}

#[tokio::test]
async fn coded_orientation_interpolator_hover_fold_and_hint() {
    let keys: Vec<String> = (0..60).map(|i| plain_f32(i as f32 / 59.0)).collect();
    let values: Vec<String> = (0..60)
        .map(|i| format!("0 1 0 {}", plain_f32(i as f32 * 0.1)))
        .collect();
    let plain = format!("#VRML V2.0 utf8\nDEF Turn OrientationInterpolator {{\n  key [ {} ]\n  keyValue [ {} ]\n}}\n", keys.join(" "), values.join(", "));
    let (coded, _) = encode(&plain);
    let span = *spans(
        &wrl_syntax::parse(coded.as_bytes().to_vec()),
        "CodedOrientationInterpolator",
    )
    .first()
    .expect("coded");
    let decoded = decode(&coded);
    let dtree = wrl_syntax::parse(decoded.as_bytes().to_vec());
    let d = &find_nodes(&dtree, "OrientationInterpolator")[0].node;
    let dv = floats_of(&d.field("keyValue").unwrap().value().unwrap())
        .unwrap()
        .values;

    let mut c = TestClient::start();
    c.initialize(json!({"textDocument": {"hover": {"contentFormat": ["markdown"]}}}))
        .await;
    c.open(URI, &coded).await;
    let end = type_end(&coded, span, "CodedOrientationInterpolator");
    let h = hover(&mut c, &coded, end - 1).await;
    assert!(
        h.contains("**Table 3**") && h.contains("Decodes to 60 keys."),
        "{h}"
    );
    assert!(
        h.contains(&format!(
            "| decoded | {} | {} |",
            thousands(d.0.text().len()),
            thousands(gz(d.0.text()))
        )),
        "{h}"
    );
    assert!(
        h.contains("**Decoded preview** (first 8 of 60 keys and values)"),
        "{h}"
    );
    let first = format!(
        "keyValue [\n  {},\n",
        dv[..4]
            .iter()
            .map(|&x| plain_f32(x as f32))
            .collect::<Vec<_>>()
            .join(" ")
    );
    assert!(h.contains(&first), "{first} in {h}");
    assert!(
        h.contains("each angle within ±") && h.contains("each coded axis component within ±"),
        "{h}"
    );
    assert!(!h.contains("data:image"), "{h}");

    let whole = json!({"start": {"line": 0, "character": 0}, "end": pos_at(&coded, coded.len())});
    let hints = c
        .request(
            "textDocument/inlayHint",
            json!({"textDocument": {"uri": URI}, "range": whole}),
        )
        .await["result"]
        .as_array()
        .unwrap()
        .clone();
    assert_eq!(hints.len(), 1, "{hints:?}");
    assert_eq!(hints[0]["position"], pos_at(&coded, end));
    let label = hints[0]["label"].as_str().unwrap();
    assert!(
        label.starts_with("⟨60 keys · axes ")
            && label.contains(" bits · angles ")
            && label.ends_with(" bits⟩"),
        "{label}"
    );
}

/// A plain node's hover is kept while the document stays as it is, and made again after an
/// edit elsewhere that changes whether the node can be coded.
#[tokio::test]
async fn a_plain_hover_follows_edits_elsewhere() {
    let mesh = sample().replacen("IndexedFaceSet {", "DEF M IndexedFaceSet {", 1);
    let at_mesh = mesh.find("IndexedFaceSet {").unwrap();
    let mut c = TestClient::start();
    c.initialize(json!({"textDocument": {"hover": {"contentFormat": ["markdown"]}}}))
        .await;
    c.open(URI, &mesh).await;
    let first = hover(&mut c, &mesh, at_mesh + 2).await;
    assert!(first.contains("Coding would save"), "{first}");
    assert_eq!(
        hover(&mut c, &mesh, at_mesh + 2).await,
        first,
        "asked again, the same hover"
    );
    // A ROUTE into the mesh's coordIndex, added at the end.
    let edited = format!("{mesh}DEF S Script {{ eventOut MFInt32 ci url \"javascript:function initialize() {{}}\" }}\nROUTE S.ci TO M.set_coordIndex\n");
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [{"text": edited}]}),
    )
    .await;
    let after = hover(&mut c, &edited, at_mesh + 2).await;
    assert!(
        after.contains("Not coded with the default options: a ROUTE sends to its"),
        "{after}"
    );
}

/// A version 3 interpolator (its integers in `data`) hovers and folds as its version 1 form
/// does: the same decoded keys, sizes of the decoded node and summary.
#[tokio::test]
async fn a_version_3_interpolator_hovers_and_hints_as_version_1() {
    let keys: Vec<String> = (0..40).map(|i| plain_f32(i as f32 / 39.0)).collect();
    let values: Vec<String> = (0..40)
        .map(|i| {
            format!(
                "{} {} 0",
                plain_f32(i as f32 * 0.3),
                plain_f32((i * i) as f32 * 0.01)
            )
        })
        .collect();
    let plain = format!(
        "#VRML V2.0 utf8\nDEF Move PositionInterpolator {{\n  key [ {} ]\n  keyValue [ {} ]\n}}\n",
        keys.join(" "),
        values.join(", ")
    );
    let coded_with = |format| {
        let tree = wrl_syntax::parse(plain.as_bytes().to_vec());
        let options = EncodeOptions {
            format,
            ..EncodeOptions::default()
        };
        let enc = encode_tree(&tree, &options);
        String::from_utf8(apply_edits(plain.as_bytes(), &enc.edits)).unwrap()
    };
    let one = coded_with(wrl_scene::encode::MeshFormat::Version1);
    let three = coded_with(wrl_scene::encode::MeshFormat::Version3);
    assert!(
        three.contains("version 3") && three.contains(" data \""),
        "{three}"
    );
    assert_eq!(decode(&one), decode(&three));
    let mut seen = Vec::new();
    for coded in [&one, &three] {
        let span = spans(
            &wrl_syntax::parse(coded.as_bytes().to_vec()),
            "CodedPositionInterpolator",
        )[0];
        let end = type_end(coded, span, "CodedPositionInterpolator");
        let mut c = TestClient::start();
        c.initialize(json!({"textDocument": {"hover": {"contentFormat": ["markdown"]}}}))
            .await;
        c.open(URI, coded).await;
        let h = hover(&mut c, coded, end - 1).await;
        assert!(h.contains("Decodes to 40 keys."), "{h}");
        let decoded_row = h
            .lines()
            .find(|l| l.starts_with("| decoded |"))
            .unwrap_or_else(|| panic!("{h}"))
            .to_string();
        let whole =
            json!({"start": {"line": 0, "character": 0}, "end": pos_at(coded, coded.len())});
        let hints = c
            .request(
                "textDocument/inlayHint",
                json!({"textDocument": {"uri": URI}, "range": whole}),
            )
            .await["result"]
            .as_array()
            .unwrap()
            .clone();
        assert_eq!(hints.len(), 1, "{hints:?}");
        seen.push((decoded_row, hints[0]["label"].clone()));
    }
    assert_eq!(seen[0], seen[1]);
}
