//! Version 3 interpolators in whole scenes (docs/interpolator-coding.md §10): `--format 3`
//! decodes to exactly what version 1 decodes to, for every corpus interpolator; the worked
//! examples as `wrlc encode` writes them; damaged `data` reported at the character or the
//! field; files declared before version 3 keep version 1; `auto` picks per node.

mod support;

use wrl_scene::coded::protos::Decoders;
use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions, MeshFormat};
use wrl_syntax::parse;

fn options(format: MeshFormat) -> EncodeOptions {
    EncodeOptions {
        meshes: false,
        only_if_smaller: false,
        format,
        decoders: Decoders::None,
        ..EncodeOptions::default()
    }
}

fn encode(text: &[u8], o: &EncodeOptions) -> (String, wrl_scene::encode::Encoded) {
    let (coded, enc) = encode_bytes(text, o);
    (String::from_utf8(coded).unwrap(), enc)
}

fn encode_bytes(text: &[u8], o: &EncodeOptions) -> (Vec<u8>, wrl_scene::encode::Encoded) {
    let tree = parse(text.to_vec());
    let enc = encode_tree(&tree, o);
    (apply_edits(tree.text(), &enc.edits), enc)
}

/// The plain text of a coded scene (any bytes), every coded node of which must decode.
fn decode_bytes(text: &[u8], name: &str) -> Vec<u8> {
    let t = parse(text.to_vec());
    let dec = decode_tree(&t);
    for n in &dec.nodes {
        assert!(n.result.is_ok(), "{name}: {:?}", n.result);
    }
    apply_edits(t.text(), &dec.edits)
}

const EXAMPLES: &str = "#VRML V2.0 utf8
DEF P PositionInterpolator {
  key [ 0 0.2 0.4 0.8 1 ]
  keyValue [ 0 0 0, 1 0 0, 2 1 0, 3 1 0, 3 0 0 ]
}
DEF O OrientationInterpolator {
  key [ 0 0.25 0.5 1 ]
  keyValue [ 1 0 0 0, 1 0 0 0.5, 0.6 0.8 0 1.0, 0 0 -1 1.5 ]
}
";

fn examples_in_version_3() -> String {
    let o = EncodeOptions {
        pos_bits: Some(2),
        // §6(b) is coded at 1° per rotation; the scene divides the tolerance by its chain of 4.
        angle_tolerance: 4.0,
        ..options(MeshFormat::Version3)
    };
    encode(EXAMPLES.as_bytes(), &o).0
}

#[test]
fn the_worked_examples_of_section_10_5() {
    let coded = examples_in_version_3();
    assert!(
        coded.contains("DEF P CodedPositionInterpolator {\n  version 3\n  key [0.0 1.0]\n  ks 5\n  keyValue [0.0 0.0 0.0]\n  pos 1.0\n  data \"wrMbkZbIAAA\"\n}"),
        "{coded}"
    );
    assert!(
        coded.contains("keyValue [1.0 0.0 0.0 0.0]\n  axs 0.014250553\n  ang 0.034906585\n  data \"qQIqOWHU3t8PURPAAA\"\n}"),
        "{coded}"
    );
    let tree = parse(coded.clone().into_bytes());
    assert_eq!(wrl_scene::check(&tree), vec![]);
    let version_1 = encode(
        EXAMPLES.as_bytes(),
        &EncodeOptions {
            pos_bits: Some(2),
            angle_tolerance: 4.0,
            ..options(MeshFormat::Version1)
        },
    )
    .0;
    let node = &version_1[version_1.find("DEF P").unwrap()..];
    assert!(
        !node.contains("data") && !node.contains("version"),
        "{node}"
    );
    let back = support::decode_text(&coded);
    assert_eq!(back, support::decode_text(&version_1));
    assert!(!back.contains("data") && !back.contains("version") && !back.contains("Coded"));
}

#[test]
fn damaged_data_is_reported_where_it_is() {
    let coded = examples_in_version_3();
    let data_at = coded.find("wrMbkZbIAAA").unwrap() as u32;
    let problem = |text: &str| {
        let dec = decode_tree(&parse(text.as_bytes().to_vec()));
        dec.nodes[0].result.clone().unwrap_err()
    };
    // A character that is not base64: at that character.
    let p = problem(&coded.replacen("wrMbk", "wrM*k", 1));
    assert_eq!(
        (p.start, p.end),
        (data_at + 3, data_at + 4),
        "{}",
        p.message
    );
    assert!(p.message.starts_with("data, character 3"), "{}", p.message);
    // A cut stream, bytes left over: at the data field.
    let field_at = data_at - "data \"".len() as u32;
    for damaged in ["wrMbkZbI", "wrMbkZbIAAAAAAA"] {
        let p = problem(&coded.replacen("wrMbkZbIAAA", damaged, 1));
        assert_eq!(p.start, field_at, "{damaged}: {}", p.message);
        assert!(p.message.starts_with("data: "), "{}", p.message);
    }
    // Text fields that disagree with data: at data, saying what is wrong.
    let three_keys = coded.replacen("key [0.0 1.0]\n  ks 5", "key [0.0 0.5 1.0]\n  ks 5", 1);
    let p = problem(&three_keys);
    assert_eq!(p.start, three_keys.find("data \"").unwrap() as u32);
    assert!(p.message.contains("first and last keys"), "{}", p.message);
    // check says the same, as a coded-decode error.
    let diags = wrl_scene::check(&parse(coded.replacen("wrMbk", "wrM*k", 1).into_bytes()));
    assert!(
        diags
            .iter()
            .any(|d| d.code == "coded-decode" && d.start == data_at + 3),
        "{diags:?}"
    );
    // A version 1 node with data, a version 2 node: errors.
    assert!(problem(&coded.replacen("version 3", "version 1", 1))
        .message
        .contains("only a version 3 node has a data field"));
    assert!(problem(&coded.replacen("version 3", "version 2", 1))
        .message
        .contains("version 2 is not known"));
}

#[test]
fn a_file_declared_before_version_3_keeps_version_1_interpolators() {
    // An interpolator declaration without data (as wrlc wrote them before version 3).
    let old = "#VRML V2.0 utf8
PROTO CodedPositionInterpolator [
  eventIn  SFFloat    set_fraction
  field    SFInt32    version   1
  field    MFFloat    key       []
  field    SFInt32    ks        0
  field    MFVec3f    keyValue  []
  field    SFFloat    pos       0
  eventOut SFVec3f    value_changed
] { PositionInterpolator { set_fraction IS set_fraction  value_changed IS value_changed } }
";
    let text = format!("{old}{}", &EXAMPLES["#VRML V2.0 utf8\n".len()..]);
    let (coded, _) = encode(text.as_bytes(), &options(MeshFormat::Version3));
    let position = &coded[coded.find("DEF P").unwrap()..coded.find("DEF O").unwrap()];
    assert!(
        !position.contains("data") && !position.contains("version"),
        "{position}"
    );
    // The orientation type is not declared yet: it gets the new declaration, and version 3.
    let orientation = &coded[coded.find("DEF O").unwrap()..];
    assert!(orientation.contains("version 3"), "{orientation}");
    assert_eq!(
        wrl_scene::check(&parse(coded.into_bytes()))
            .into_iter()
            .filter(|d| d.severity == wrl_scene::Severity::Error)
            .count(),
        0
    );
}

#[test]
fn embedded_decoders_read_what_the_file_holds() {
    let o = |format| EncodeOptions {
        decoders: Decoders::Embed,
        ..options(format)
    };
    // A message only the unpacking of data (interp-data.js) has.
    let reads_version_3 = |t: &str| t.contains("a projection code of ");
    let (three, _) = encode(EXAMPLES.as_bytes(), &o(MeshFormat::Version3));
    let (one, _) = encode(EXAMPLES.as_bytes(), &o(MeshFormat::Version1));
    assert!(three.contains("javascript:") && reads_version_3(&three));
    assert!(one.contains("javascript:") && !reads_version_3(&one));
}

/// Every corpus interpolator in version 3 decodes to exactly the text its version 1 form
/// decodes to; `auto` writes version 3 only where the node's gzip size is smaller.
#[test]
fn every_corpus_interpolator_decodes_in_version_3_as_in_version_1() {
    let mut version_3 = 0;
    let mut auto_3 = 0;
    for (name, bytes) in support::coded_category_files() {
        if !(name.starts_with("animated/") || name.starts_with("features/")) {
            continue;
        }
        let tree = parse(bytes.clone());
        if wrl_scene::check(&tree).iter().any(|d| d.code == "syntax") {
            continue;
        }
        let (one, _) = encode_bytes(&bytes, &options(MeshFormat::Version1));
        let (three, enc3) = encode_bytes(&bytes, &options(MeshFormat::Version3));
        version_3 += enc3
            .nodes
            .iter()
            .filter(|n| n.result.as_ref().is_ok_and(|c| c.version_3))
            .count();
        let plain = decode_bytes(&one, &name);
        assert!(
            decode_bytes(&three, &name) == plain,
            "{name}: version 3 decodes otherwise"
        );
        let (auto, enc) = encode_bytes(&bytes, &options(MeshFormat::Auto));
        auto_3 += enc
            .nodes
            .iter()
            .filter(|n| n.result.as_ref().is_ok_and(|c| c.version_3))
            .count();
        assert!(
            decode_bytes(&auto, &name) == plain,
            "{name}: auto decodes otherwise"
        );
    }
    eprintln!("{version_3} interpolators in version 3 with --format 3, {auto_3} with auto");
    assert!(version_3 >= 500, "{version_3}");
    assert!(auto_3 > 0 && auto_3 <= version_3, "{auto_3}");
}

/// With the size rule on (as `wrlc encode` runs), `--format 3` and `auto` code the same
/// interpolators, and every one that `--format 1` codes: a node that only its version 1 form
/// makes shorter is coded in version 1, so `--format 3` leaves nothing plain that `auto` codes.
#[test]
fn every_format_codes_the_same_interpolators() {
    let coded_spans = |bytes: &[u8], format| {
        let o = EncodeOptions {
            only_if_smaller: true,
            ..options(format)
        };
        let (_, enc) = encode_bytes(bytes, &o);
        enc.nodes
            .iter()
            .filter(|n| n.result.is_ok())
            .map(|n| n.start)
            .collect::<Vec<_>>()
    };
    let mut coded = 0;
    for (name, bytes) in support::coded_category_files() {
        if !name.starts_with("animated/") {
            continue;
        }
        let one = coded_spans(&bytes, MeshFormat::Version1);
        let auto = coded_spans(&bytes, MeshFormat::Auto);
        assert_eq!(coded_spans(&bytes, MeshFormat::Version3), auto, "{name}");
        assert!(one.iter().all(|s| auto.contains(s)), "{name}");
        coded += auto.len();
    }
    assert!(coded >= 400, "{coded}");
}
