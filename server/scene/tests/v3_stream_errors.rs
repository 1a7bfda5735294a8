//! A version 3 node whose `data` unpacks but holds streams that do not decode (a label stream
//! that is no mesh, too few residuals): the error points at the node's `data` field, where
//! those values are, and says which stream is wrong; `check` reports the same.

use wrl_codec::mesh::v3::{pack, unpack, Symbols};
use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions, MeshFormat};
use wrl_syntax::parse;

const SQUARE: &str = "#VRML V2.0 utf8
Shape {
  geometry IndexedFaceSet {
    coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0, 2 0 0, 2 1 0 ] }
    coordIndex [ 0 1 2 3 -1 1 4 5 2 -1 ]
  }
}
";

/// The square pair coded in version 3, and the byte range of its `data` text.
fn coded() -> (String, (usize, usize)) {
    let tree = parse(SQUARE.as_bytes().to_vec());
    let opts = EncodeOptions {
        only_if_smaller: false,
        format: MeshFormat::Version3,
        decoders: wrl_scene::coded::protos::Decoders::None,
        ..EncodeOptions::default()
    };
    let enc = encode_tree(&tree, &opts);
    assert!(enc.nodes[0].result.is_ok(), "{:?}", enc.nodes[0].result);
    let text = String::from_utf8(apply_edits(tree.text(), &enc.edits)).unwrap();
    let key = " data \"";
    let start = text.rfind(key).unwrap() + key.len();
    let end = start + text[start..].find('"').unwrap();
    (text, (start, end))
}

/// Where the `data` field starts, the decode problem (start, message) of the scene with its
/// streams changed by `change`, and check's `coded-decode` errors for it.
fn errors_with(change: impl FnOnce(&mut Symbols)) -> (u32, (u32, String), Vec<(u32, String)>) {
    let (text, (start, end)) = coded();
    let mut s = unpack(&text[start..end]).unwrap();
    change(&mut s);
    let damaged = format!("{}{}{}", &text[..start], pack(&s), &text[end..]);
    let tree = parse(damaged.into_bytes());
    let dec = decode_tree(&tree);
    let problem = dec.nodes[0].result.clone().unwrap_err();
    let checked = wrl_scene::check(&tree)
        .into_iter()
        .filter(|d| d.code == "coded-decode")
        .map(|d| (d.start, d.message))
        .collect();
    let field = (start - " data \"".len() + 1) as u32;
    (field, (problem.start, problem.message), checked)
}

#[test]
fn a_label_stream_that_is_no_mesh_is_an_error_at_data() {
    let (field, (at, message), checked) = errors_with(|s| s.labels = vec![1, 1, 1]);
    assert_eq!(at, field, "{message}");
    assert!(
        message.contains("data") && message.contains("coordIndex"),
        "{message}"
    );
    assert_eq!(checked, vec![(field, message)]);
}

#[test]
fn too_few_residuals_are_an_error_at_data() {
    let (field, (at, message), checked) = errors_with(|s| {
        s.positions.pop();
    });
    assert_eq!(at, field, "{message}");
    assert!(
        message.contains("data") && message.contains("coord.point"),
        "{message}"
    );
    assert_eq!(checked, vec![(field, message)]);
}
