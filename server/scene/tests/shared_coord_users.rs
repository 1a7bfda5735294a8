//! Issue 15 §1: an IndexedFaceSet whose `coord` is `USE C` codes its faces on C's points
//! (docs/coded-format.md §7.3), whether C's holder is coded or not; decoding gives back the
//! same `coordIndex`, and a damaged vertex map is an error at the entry.

mod support;

use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::extract::find_nodes;
use wrl_syntax::{parse, Tree};

const CUBE_POINTS: &str =
    "0 0 0, 0 0 1.5, 0 1.25 0, 0 1.25 1.5, 2 0 0, 2 0 1.5, 2 1.25 0, 2 1.25 1.5, 9 9 9";
const CUBE_INDEX: &str = "0 1 3 2 -1 4 6 7 5 -1 0 4 5 1 -1 2 3 7 6 -1 0 2 6 4 -1 1 5 7 3 -1";
const USER_INDEX: &str = "7 3 1 5 -1 6 2 3 7 -1 0 2 6 4 -1";

/// The `coordIndex` of every IndexedFaceSet on a shared Coordinate (its `coord` is a USE, or
/// a DEF that the file USEs), each face rotated to start at its smallest index and the faces
/// sorted: what a renderer draws from the shared points. (Other meshes are renumbered with
/// their points when coded.)
fn index_polygons(tree: &Tree) -> Vec<Vec<Vec<i64>>> {
    let text = String::from_utf8_lossy(tree.text()).into_owned();
    let shared = |coord: &str| {
        let words: Vec<&str> = coord.split_whitespace().collect();
        match words.as_slice() {
            [_, "USE", _, ..] => true,
            [_, "DEF", name, ..] => text.contains(&format!("USE {name}")),
            _ => false,
        }
    };
    find_nodes(tree, "IndexedFaceSet")
        .iter()
        .filter(|f| {
            f.node
                .field("coord")
                .is_some_and(|c| shared(&String::from_utf8_lossy(c.0.text())))
        })
        .map(|f| {
            let text = f
                .node
                .field("coordIndex")
                .map(|c| String::from_utf8_lossy(c.0.text()).into_owned())
                .unwrap_or_default();
            let numbers: Vec<i64> = text
                .split(|c: char| !(c.is_ascii_digit() || c == '-'))
                .filter_map(|w| w.parse().ok())
                .collect();
            let mut faces: Vec<Vec<i64>> = numbers
                .split(|&i| i < 0)
                .filter(|face| !face.is_empty())
                .map(|face| {
                    let at = (0..face.len()).min_by_key(|&k| face[k]).unwrap();
                    face[at..].iter().chain(&face[..at]).copied().collect()
                })
                .collect();
            faces.sort();
            faces
        })
        .collect()
}

fn options() -> EncodeOptions {
    EncodeOptions {
        decoders: wrl_scene::coded::protos::Decoders::None,
        ..support::lossless_everything()
    }
}

/// Codes `src`, checks that every IndexedFaceSet was coded, that the coded file is clean and
/// that decoding gives back the same `coordIndex` for every mesh and C's points as written;
/// returns the coded text.
fn codes_and_decodes(src: &str) -> String {
    let tree = parse(src.as_bytes().to_vec());
    assert!(wrl_scene::check(&tree).is_empty(), "{src}");
    let enc = encode_tree(&tree, &options());
    for n in enc.nodes.iter().filter(|n| n.type_name == "IndexedFaceSet") {
        assert!(n.result.is_ok(), "{src}: {:?}", n.result);
    }
    let coded = parse(apply_edits(tree.text(), &enc.edits));
    let text = String::from_utf8_lossy(coded.text()).into_owned();
    assert!(
        text.contains("coord USE C") && text.contains("plain [\"coord\""),
        "{text}"
    );
    assert!(
        wrl_scene::check(&coded).is_empty(),
        "{text}\n{:?}",
        wrl_scene::check(&coded)
    );
    let back = parse(support::decode_text(&text).into_bytes());
    assert_eq!(index_polygons(&back), index_polygons(&tree), "{text}");
    let points = |t: &Tree| {
        let c = &find_nodes(t, "Coordinate")[0];
        String::from_utf8_lossy(c.node.field("point").unwrap().0.text())
            .split(|ch: char| !(ch.is_ascii_digit() || ch == '.' || ch == '-'))
            .filter(|w| !w.is_empty())
            .map(|w| w.parse::<f64>().unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(points(&back), points(&tree), "{text}");
    text
}

#[test]
fn a_user_mesh_is_coded_on_the_points_of_a_coded_owner() {
    let text = codes_and_decodes(&format!(
        "#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{ coord DEF C Coordinate {{ point [ {CUBE_POINTS} ] }} coordIndex [ {CUBE_INDEX} ] }} }}\nShape {{ geometry IndexedFaceSet {{ coord USE C coordIndex [ {USER_INDEX} ] }} }}\n"
    ));
    assert_eq!(text.matches("CodedIndexedFaceSet {").count(), 2, "{text}");
}

#[test]
fn a_user_mesh_is_coded_on_the_points_of_a_plain_owner() {
    // A PointSet holds C; the user mesh has a texture index (coded) and per-vertex colours
    // without an index, which are in C's index space and pass through as written.
    let text = codes_and_decodes(&format!(
        "#VRML V2.0 utf8\nShape {{ geometry PointSet {{ coord DEF C Coordinate {{ point [ {CUBE_POINTS} ] }} }} }}\nShape {{ geometry IndexedFaceSet {{ coord USE C coordIndex [ {USER_INDEX} ] texCoord TextureCoordinate {{ point [ 0 0, 1 0, 1 1, 0 1 ] }} texCoordIndex [ 0 1 2 3 -1 0 1 2 3 -1 0 1 2 3 -1 ] color Color {{ color [ 1 0 0, 0 1 0, 0 0 1, 1 1 0, 1 0 1, 0 1 1, 1 1 1, 0 0 0, 0.5 0.5 0.5 ] }} }} }}\n"
    ));
    assert!(text.contains("plain [\"coord\" \"color\"]"), "{text}");
    assert!(
        text.contains("color Color { color [ 1 0 0, 0 1 0"),
        "{text}"
    );
}

#[test]
fn a_vertex_map_outside_the_shared_points_is_an_error_at_its_entry() {
    let text = codes_and_decodes(&format!(
        "#VRML V2.0 utf8\nShape {{ geometry PointSet {{ coord DEF C Coordinate {{ point [ {CUBE_POINTS} ] }} }} }}\nShape {{ geometry IndexedFaceSet {{ coord USE C coordIndex [ {USER_INDEX} ] }} }}\n"
    ));
    let tree = parse(text.clone().into_bytes());
    let user = &find_nodes(&tree, "CodedIndexedFaceSet")[0];
    let order = user.node.field("order").unwrap();
    // The first entry is the first vertex's index: 9 is one past C's last point.
    let value = order.value().unwrap();
    let (start, end) = (value.start() as usize, value.end() as usize);
    let entries: Vec<&str> = text[start..end]
        .trim_matches(|c| c == '[' || c == ']')
        .split_whitespace()
        .collect();
    let mut damaged_entries = entries.clone();
    damaged_entries[0] = "9";
    let damaged = format!(
        "{}[{}]{}",
        &text[..start],
        damaged_entries.join(" "),
        &text[end..]
    );
    let tree = parse(damaged.clone().into_bytes());
    let dec = decode_tree(&tree);
    let problem = dec.nodes[0].result.as_ref().unwrap_err();
    assert!(
        problem
            .message
            .contains("gives point 9, outside the shared Coordinate's 0 … 8"),
        "{}",
        problem.message
    );
    assert_eq!(&damaged[problem.start as usize..problem.end as usize], "9");
    let diagnostics = wrl_scene::check(&tree);
    assert!(
        diagnostics
            .iter()
            .any(|d| d.code == "coded-decode" && d.start == problem.start),
        "{diagnostics:?}"
    );
    // Twice the same point: the second entry maps to the first one's index.
    let mut twice = entries.clone();
    twice[1] = "-1";
    let damaged = format!("{}[{}]{}", &text[..start], twice.join(" "), &text[end..]);
    let dec = decode_tree(&parse(damaged.into_bytes()));
    let problem = dec.nodes[0].result.as_ref().unwrap_err();
    assert!(
        problem.message.contains("a second time"),
        "{}",
        problem.message
    );
}

/// The castle of the corpus: seven meshes USE a Coordinate that one of five other meshes holds (coded with
/// `order`, or not codable: faces of fewer than 3 distinct corners). All of them with faces are
/// coded, and decoding gives back every mesh's coordIndex.
#[test]
fn castle_with_trees_codes_the_meshes_on_shared_coordinates() {
    let Some(dir) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let bytes = wrl_corpus::read_maybe_gzip(&dir.join("meshes/castle_with_trees.wrl"))
        .expect("the corpus file reads");
    let tree = parse(bytes);
    let options = EncodeOptions {
        pos_bits: Some(12),
        tex_bits: Some(10),
        decoders: wrl_scene::coded::protos::Decoders::None,
        ..EncodeOptions::default()
    };
    let enc = encode_tree(&tree, &options);
    let coded = parse(apply_edits(tree.text(), &enc.edits));
    let text = String::from_utf8_lossy(coded.text()).into_owned();
    assert!(
        text.matches("plain [\"coord\"").count() >= 5,
        "the users with faces are coded: {:?}",
        enc.nodes
    );
    assert!(wrl_scene::check(&coded).is_empty());
    let back = parse(support::decode_text(&text).into_bytes());
    let (before, after) = (index_polygons(&tree), index_polygons(&back));
    assert_eq!(before.len(), 12, "five owners and seven users");
    assert_eq!(after, before);
}
