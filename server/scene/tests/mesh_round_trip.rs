//! Coded meshes in whole scenes: the spec's cube codes to its exact streams, encoding changes
//! only the nodes it codes, the coded file checks cleanly, and every IndexedFaceSet of the
//! corpus decodes to the same polygons (same cyclic corner order) within the tolerance, or is
//! refused for a reason.

mod support;

use std::collections::HashMap;

use wrl_corpus::geometry::{faces, same_polygons};
use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, scene_diagonal, EncodeOptions, Predictor};
use wrl_scene::extract::{extract_ifs, find_nodes, IfsArrays};
use wrl_scene::usage::Usage;
use wrl_syntax::{parse, Tree};

const CUBE: &str = "#VRML V2.0 utf8
Shape {
  geometry DEF Box-FACES IndexedFaceSet {
    coord DEF Box-COORD Coordinate {
      point [ 0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1 ]
    }
    coordIndex [ 0 1 3 2 -1 4 6 7 5 -1 0 4 5 1 -1 2 3 7 6 -1 0 2 6 4 -1 1 5 7 3 -1 ]
    solid FALSE # kept
  }
}
";

#[test]
fn the_cube_of_the_spec_codes_to_its_streams_and_back() {
    let tree = parse(CUBE.as_bytes().to_vec());
    let opts = EncodeOptions {
        pos_bits: Some(1),
        predictor: Some(Predictor::Delta),
        only_if_smaller: false,
        ..EncodeOptions::default()
    };
    let enc = encode_tree(&tree, &opts);
    assert!(enc.nodes[0].result.is_ok(), "{:?}", enc.nodes[0].result);
    let coded = String::from_utf8(apply_edits(tree.text(), &enc.edits)).unwrap();
    let node = &coded[coded.find("DEF Box-FACES").unwrap()..];
    assert_eq!(
        node,
        "DEF Box-FACES CodedIndexedFaceSet {
    coord DEF Box-COORD Coordinate {
      point [0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0]
    }
    coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4]
    pos 1.0
    solid FALSE # kept
  }
}
"
    );
    assert!(coded.contains("PROTO CodedIndexedFaceSet ["));
    let coded_tree = parse(coded.into_bytes());
    assert_eq!(wrl_scene::check(&coded_tree), vec![]);
    let dec = decode_tree(&coded_tree);
    assert!(
        dec.nodes.iter().all(|n| n.result.is_ok()),
        "{:?}",
        dec.nodes
    );
    let back = String::from_utf8(apply_edits(coded_tree.text(), &dec.edits)).unwrap();
    assert!(
        !back.contains("PROTO"),
        "the declarations go with the last coded node"
    );
    // The spec's decoded form (§8.7).
    assert!(
        back.contains("point [0 1 0, 0 0 0, 1 0 0, 1 1 0, 1 1 1, 0 1 1,\n        0 0 1, 1 0 1]"),
        "{back}"
    );
    assert!(
        back.contains(
            "coordIndex [0 3 2 1 -1 0 5 4 3 -1 1 6 5 0 -1 2 7 6 1 -1 4 7 2 3\n      -1 6 7 4 5 -1]"
        ),
        "{back}"
    );
}

fn meshes(tree: &Tree) -> Vec<Option<IfsArrays>> {
    let usage = Usage::of_tree(tree);
    find_nodes(tree, "IndexedFaceSet")
        .iter()
        // (A mesh without points, filled at run time, has nothing to compare.)
        .map(|f| extract_ifs(f, &usage).ok().filter(|a| !a.points.is_empty()))
        .collect()
}

/// The angle between two vectors in degrees; 0 when either is zero (the grid keeps zero).
fn angle_degrees(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (la, lb) = (
        (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt(),
        (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt(),
    );
    if la == 0.0 || lb == 0.0 {
        return if la == lb { 0.0 } else { 180.0 };
    }
    let cos = (dot / (la * lb)).clamp(-1.0, 1.0);
    // Equal vectors can give a cosine a rounding error below 1.
    if cos >= 1.0 - 1e-12 {
        0.0
    } else {
        cos.acos().to_degrees()
    }
}

fn round_trip_corpus(opts: &EncodeOptions) -> (usize, Vec<String>) {
    let mut normals_checked = 0;
    let mut coded = 0;
    let mut refused = Vec::new();
    for (name, bytes) in support::coded_category_files() {
        let tree = parse(bytes);
        let before_diags = wrl_scene::check(&tree);
        if before_diags.iter().any(|d| d.code == "syntax") {
            continue;
        }
        let enc = encode_tree(
            &tree,
            &EncodeOptions {
                interpolators: false,
                ..opts.clone()
            },
        );
        support::tally(&enc, &name, &mut coded, &mut refused);
        if enc.edits.is_empty() {
            continue;
        }
        let coded_tree = parse(apply_edits(tree.text(), &enc.edits));
        let added: Vec<_> = wrl_scene::check(&coded_tree)
            .into_iter()
            .filter(|d| {
                d.severity == wrl_scene::Severity::Error
                    && !before_diags
                        .iter()
                        .any(|o| o.code == d.code && o.message == d.message)
            })
            .collect();
        assert!(added.is_empty(), "{name}: coding added errors: {added:?}");
        let dec = decode_tree(&coded_tree);
        for n in &dec.nodes {
            assert!(n.result.is_ok(), "{name}: {:?}", n.result);
        }
        let decoded = parse(apply_edits(coded_tree.text(), &dec.edits));
        let tol = if opts.lossless {
            0.0
        } else {
            opts.tolerance * scene_diagonal(&tree) * 1.0001 + 1e-6
        };
        let (before, after) = (meshes(&tree), meshes(&decoded));
        assert_eq!(before.len(), after.len(), "{name}: IndexedFaceSet count");
        for (i, (b, a)) in before.iter().zip(&after).enumerate() {
            let (Some(b), Some(a)) = (b, a) else { continue };
            if let Err(e) = same_polygons(
                &faces(&b.points, &b.coord_index),
                &faces(&a.points, &a.coord_index),
                tol,
            ) {
                panic!("{name}: IndexedFaceSet {i}: {e}");
            }
            let limit = if opts.lossless || opts.raw_normals {
                0.0
            } else {
                opts.angle_tolerance + 1e-3
            };
            // An index that gave each face its own normal may come back as normals per face
            // (docs/coded-format.md §11.8): one per face, each within the angle tolerance of
            // one of the written normals.
            if let (false, true, Some(bn), Some(an)) = (
                b.normal_index.is_empty(),
                a.normal_index.is_empty() && !a.normal_per_vertex,
                &b.normals,
                &a.normals,
            ) {
                assert_eq!(
                    an.len(),
                    faces(&a.points, &a.coord_index).len(),
                    "{name}: IndexedFaceSet {i}: normals per face"
                );
                for y in an {
                    let nearest = bn
                        .iter()
                        .map(|x| angle_degrees(x, y))
                        .fold(f64::MAX, f64::min);
                    assert!(nearest <= limit, "{name}: IndexedFaceSet {i}: normal {y:?} is {nearest}° from every written one");
                }
                normals_checked += an.len();
                continue;
            }
            // Otherwise an indexed Normal node keeps its order; its vectors turn by at most the
            // angle tolerance (format version 2), or not at all.
            if let (false, Some(bn), Some(an)) = (b.normal_index.is_empty(), &b.normals, &a.normals)
            {
                assert_eq!(
                    bn.len(),
                    an.len(),
                    "{name}: IndexedFaceSet {i}: normal count"
                );
                for (k, (x, y)) in bn.iter().zip(an).enumerate() {
                    let angle = angle_degrees(x, y);
                    assert!(angle <= limit, "{name}: IndexedFaceSet {i}: normal {k} {x:?} decodes to {y:?}, {angle}° off");
                }
                normals_checked += bn.len();
            }
        }
    }
    eprintln!("indexed normals compared: {normals_checked}");
    assert!(
        normals_checked > 10_000,
        "the corpus has indexed normals to compare"
    );
    (coded, refused)
}

#[test]
fn every_corpus_mesh_round_trips_within_the_tolerance() {
    let (coded, refused) = round_trip_corpus(&EncodeOptions {
        only_if_smaller: false,
        ..EncodeOptions::default()
    });
    let mut reasons: HashMap<String, usize> = HashMap::new();
    for r in &refused {
        let reason = r.split_once(": ").map_or(r.as_str(), |x| x.1);
        let kind = reason.split(" '").next().unwrap_or(reason).to_string();
        *reasons.entry(kind).or_default() += 1;
    }
    eprintln!(
        "coded {coded} IndexedFaceSets, refused {}: {reasons:#?}",
        refused.len()
    );
    assert!(
        coded * 100 >= (coded + refused.len()) * 97,
        "at least 97% are coded"
    );
}

/// The same with every mesh in format version 3 (docs/coded-format.md §14): the streams go
/// through the range coder and base64 and must decode to the same values.
#[test]
fn every_corpus_mesh_round_trips_in_version_3() {
    let (coded, refused) = round_trip_corpus(&EncodeOptions {
        only_if_smaller: false,
        format: wrl_scene::encode::MeshFormat::Version3,
        decoders: wrl_scene::coded::protos::Decoders::None,
        ..EncodeOptions::default()
    });
    assert!(
        coded * 100 >= (coded + refused.len()) * 97,
        "at least 97% are coded: {coded}, refused {}",
        refused.len()
    );
}

#[test]
fn a_selection_codes_only_the_nodes_it_touches() {
    let two = format!(
        "{CUBE}{}",
        CUBE.trim_start_matches("#VRML V2.0 utf8\n")
            .replace("Box-", "Other-")
    );
    let tree = parse(two.clone().into_bytes());
    let at = two.find("Other-FACES").unwrap() as u32;
    let opts = EncodeOptions {
        only_if_smaller: false,
        ..EncodeOptions::default()
    };
    let enc = wrl_scene::encode::encode_selection(&tree, &opts, Some((at, at)));
    assert_eq!(enc.nodes.len(), 1);
    assert_eq!(enc.nodes[0].def_name.as_deref(), Some("Other-FACES"));
    assert!(enc.nodes[0].result.is_ok(), "{:?}", enc.nodes[0].result);
    let coded = parse(apply_edits(tree.text(), &enc.edits));
    assert_eq!(
        find_nodes(&coded, "IndexedFaceSet")
            .iter()
            .filter(|f| !f.in_proto)
            .count(),
        1,
        "the other cube stays plain"
    );
    // Decoding it again removes the declarations, since no coded node is left.
    let at = String::from_utf8_lossy(coded.text())
        .find("Other-FACES")
        .unwrap() as u32;
    let dec = wrl_scene::decode::decode_selection(&coded, Some((at, at)));
    let back = String::from_utf8(apply_edits(coded.text(), &dec.edits)).unwrap();
    assert!(!back.contains("PROTO") && !back.contains("Coded"));
}

/// Every integer token of the bracketed list that starts at `from`, rewritten as a float the
/// way tools that re-save a scene print MFVec3f values (`3.0`, and some as `3e0`).
fn integers_as_floats(text: &str, from: usize) -> String {
    let open = from + text[from..].find('[').unwrap();
    let close = open + text[open..].find(']').unwrap();
    let list: Vec<String> = text[open + 1..close]
        .split_whitespace()
        .enumerate()
        .map(|(i, t)| match t.parse::<i64>() {
            Ok(n) if i % 3 == 2 => format!("{n}e0"),
            Ok(n) => format!("{n}.0"),
            Err(_) => t.to_string(),
        })
        .collect();
    format!(
        "{}[{}]{}",
        &text[..open],
        list.join(" "),
        &text[close + 1..]
    )
}

/// Integral floats are accepted wherever the format expects an integer inside a float-typed
/// field: coord.point and texCoord.point residuals written `3.0` decode as `3` does.
#[test]
fn residuals_written_as_floats_decode_as_integers() {
    let src = "#VRML V2.0 utf8
Shape { geometry IndexedFaceSet {
  coord Coordinate { point [ 0 0 0, 1 0 0.5, 2 0.25 0, 0 1 0, 1 1.5 0, 2 1 0.75 ] }
  coordIndex [ 0 1 4 3 -1 1 2 5 4 -1 ]
  texCoord TextureCoordinate { point [ 0 0, 0.5 0, 1 0, 0 1, 0.5 1, 1 1, 0.3 0.3 ] }
  texCoordIndex [ 0 1 4 3 -1 1 2 5 6 -1 ]
} }
";
    let tree = parse(src.as_bytes().to_vec());
    for opts in [
        EncodeOptions::default(),
        EncodeOptions {
            lossless: true,
            ..EncodeOptions::default()
        },
    ] {
        let enc = encode_tree(
            &tree,
            &EncodeOptions {
                only_if_smaller: false,
                ..opts
            },
        );
        assert!(enc.nodes[0].result.is_ok(), "{:?}", enc.nodes[0].result);
        let coded = String::from_utf8(apply_edits(tree.text(), &enc.edits)).unwrap();
        let node = coded.find("CodedIndexedFaceSet {\n").unwrap();
        let coord = node + coded[node..].find("coord Coordinate").unwrap();
        let tex = node + coded[node..].find("texCoord TextureCoordinate").unwrap();
        let as_floats = integers_as_floats(&integers_as_floats(&coded, tex), coord);
        assert_ne!(as_floats, coded);
        assert!(
            as_floats.contains(".0 ") && as_floats.contains("e0 "),
            "{as_floats}"
        );
        let decode = support::decode_text;
        assert_eq!(decode(&as_floats), decode(&coded));
    }
}
