//! docs/coded-format.md §11.8: a mesh whose faces each point at a colour (or normal) of their
//! own through an index is coded with the values in face order and no index. The coded node
//! says so with `colorPerVertex FALSE` (or `normalPerVertex FALSE`), checks clean, and decodes
//! to faces that show the colours and normals they had.

mod support;

use wrl_scene::coded::protos::Decoders;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::extract::find_nodes;
use wrl_syntax::{parse, Tree};

/// A 3 × 3 grid of quads; face k has colour k + 1 of ten (colour 0 unused, as
/// meshes/MCM-4350FISH.wrl numbers them) and, through a per-corner index constant on each
/// face, a normal of its own.
fn scene() -> String {
    let points: Vec<String> = (0..16)
        .map(|i| format!("{} {} {}", i % 4, i / 4, (i * 7 % 5) as f32 / 8.0))
        .collect();
    let mut coord_index = Vec::new();
    let mut normal_index = Vec::new();
    for k in 0..9 {
        let (x, y) = (k % 3, k / 3);
        let v = y * 4 + x;
        coord_index.push(format!("{} {} {} {} -1", v, v + 1, v + 5, v + 4));
        normal_index.push(format!("{k} {k} {k} {k} -1"));
    }
    let colors: Vec<String> = (0..10)
        .map(|i| format!("{} {} 0.5", i as f32 / 10.0, 1.0 - i as f32 / 10.0))
        .collect();
    let normals: Vec<String> = (0..9).map(|i| format!("0 {} 1", i as f32 / 9.0)).collect();
    let color_index: Vec<String> = (1..10).map(|i| i.to_string()).collect();
    format!(
        "#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{\n coord Coordinate {{ point [ {} ] }}\n coordIndex [ {} ]\n color Color {{ color [ {} ] }}\n colorIndex [ {} ]\n colorPerVertex FALSE\n normal Normal {{ vector [ {} ] }}\n normalIndex [ {} ]\n}} }}\n",
        points.join(", "),
        coord_index.join(" "),
        colors.join(", "),
        color_index.join(" "),
        normals.join(", "),
        normal_index.join(" ")
    )
}

/// A face as drawn: its corners' positions (sorted), its colour and its normal, in thousandths.
type DrawnFace = (Vec<[i64; 3]>, [i64; 3], [i64; 3]);

/// Every face as drawn, sorted; normals as (0, 0, 0) unless `normals`.
fn faces(tree: &Tree, normals_too: bool) -> Vec<DrawnFace> {
    let ifs = &find_nodes(tree, "IndexedFaceSet")[0].node;
    let numbers = |field: &str, inner: Option<&str>| -> Vec<f64> {
        let f = ifs.field(field);
        let text = match (f, inner) {
            (Some(f), Some(inner)) => {
                let t = String::from_utf8_lossy(f.0.text()).into_owned();
                t[t.find(inner).map_or(t.len(), |i| i + inner.len())..].to_string()
            }
            (Some(f), None) => String::from_utf8_lossy(f.0.text()).into_owned(),
            (None, _) => String::new(),
        };
        text.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
            .filter_map(|w| w.parse().ok())
            .collect()
    };
    let flag = |name: &str| {
        ifs.field(name)
            .is_none_or(|f| !String::from_utf8_lossy(f.0.text()).contains("FALSE"))
    };
    let triple = |v: &[f64], i: usize| -> [i64; 3] {
        [0, 1, 2].map(|k| (v[3 * i + k] * 1000.0).round() as i64)
    };
    let points = numbers("coord", Some("point"));
    let colors = numbers("color", Some("color"));
    let normals = numbers("normal", Some("vector"));
    let coord_index = numbers("coordIndex", None);
    let color_index = numbers("colorIndex", None);
    let normal_index = numbers("normalIndex", None);
    let (color_per_vertex, normal_per_vertex) = (flag("colorPerVertex"), flag("normalPerVertex"));
    assert!(!color_per_vertex, "the scene colours faces");
    let mut out = Vec::new();
    let mut corner = 0;
    for (j, face) in coord_index
        .split(|&i| i < 0.0)
        .filter(|f| !f.is_empty())
        .enumerate()
    {
        let mut corners: Vec<[i64; 3]> =
            face.iter().map(|&v| triple(&points, v as usize)).collect();
        corners.sort();
        let color = triple(
            &colors,
            if color_index.is_empty() {
                j
            } else {
                color_index[j] as usize
            },
        );
        // Per corner (one normal per face here: its first corner's) or per face.
        let normal = match (normal_per_vertex, normal_index.is_empty()) {
            (true, false) => normal_index[corner + j] as usize,
            (false, true) => j,
            (false, false) => normal_index[j] as usize,
            (true, true) => face[0] as usize,
        };
        let normal = if normals_too {
            triple(&normals, normal)
        } else {
            [0; 3]
        };
        out.push((corners, color, normal));
        corner += face.len();
    }
    out.sort();
    out
}

/// Codes the scene; returns the coded text and the decoded tree.
fn code(options: &EncodeOptions) -> (String, Tree) {
    let tree = parse(scene().into_bytes());
    assert!(wrl_scene::check(&tree).is_empty());
    let enc = encode_tree(&tree, options);
    assert!(
        enc.nodes.iter().all(|n| n.result.is_ok()),
        "{:?}",
        enc.nodes.iter().map(|n| &n.result).collect::<Vec<_>>()
    );
    let coded_text = String::from_utf8(apply_edits(tree.text(), &enc.edits)).unwrap();
    let coded = parse(coded_text.clone().into_bytes());
    assert!(
        wrl_scene::check(&coded).is_empty(),
        "{:?}",
        wrl_scene::check(&coded)
    );
    let back = parse(support::decode_text(&coded_text).into_bytes());
    (coded_text, back)
}

/// The index field's numbers in the coded node.
fn index_words(coded_text: &str, index: &str) -> usize {
    let coded = parse(coded_text.as_bytes().to_vec());
    let ifs = &find_nodes(&coded, "CodedIndexedFaceSet")[0].node;
    ifs.field(index).map_or(0, |f| {
        String::from_utf8_lossy(f.0.text())
            .split(|c: char| !c.is_ascii_digit())
            .filter(|w| !w.is_empty())
            .count()
    })
}

#[test]
fn faces_keep_their_colours_and_normals_without_the_index() {
    let original = faces(&parse(scene().into_bytes()), true);
    // Normals as written (--raw-normals keeps them and their index): colours per face.
    let (coded, back) = code(&EncodeOptions {
        decoders: Decoders::None,
        pos_bits: Some(16),
        raw_normals: true,
        ..EncodeOptions::default()
    });
    assert!(
        coded.contains("colorPerVertex FALSE") && !coded.contains("normalPerVertex FALSE"),
        "{coded}"
    );
    assert_eq!(index_words(&coded, "colorIndex"), 0, "{coded}");
    assert_eq!(faces(&back, true), original, "{coded}");
    // The default: normals on the grid, per face too (they turn within the angle tolerance,
    // so only their count is compared here; mesh_round_trip.rs checks their angles).
    let (coded, back) = code(&EncodeOptions {
        decoders: Decoders::None,
        pos_bits: Some(16),
        ..EncodeOptions::default()
    });
    assert!(
        coded.contains("colorPerVertex FALSE") && coded.contains("normalPerVertex FALSE"),
        "{coded}"
    );
    assert_eq!(
        index_words(&coded, "colorIndex") + index_words(&coded, "normalIndex"),
        0
    );
    assert_eq!(
        faces(&back, false),
        faces(&parse(scene().into_bytes()), false),
        "{coded}"
    );
}
