//! Wrong answers of the coder on real files (issue 13 §2), each on the corpus file that showed
//! it: interpolator keys moved by a scale that was not exact (animated/bicman.wrl), and meshes
//! whose property node is a USE (animated/dilbert_005.wrl, the corpus's only file with one).

use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::extract::{extract_interpolator, find_nodes, PrintedKey};
use wrl_scene::usage::Usage;
use wrl_syntax::{parse, Tree};

fn corpus_file(name: &str) -> Option<Vec<u8>> {
    let dir = wrl_corpus::corpus_for_test()?;
    Some(wrl_corpus::read_maybe_gzip(&dir.join(name)).expect("the corpus file reads"))
}

/// The keys of every Position- and OrientationInterpolator, with its DEF name.
fn interpolator_keys(tree: &Tree) -> Vec<(String, Vec<PrintedKey>)> {
    let usage = Usage::of_tree(tree);
    let mut out = Vec::new();
    for (ty, per) in [("PositionInterpolator", 3), ("OrientationInterpolator", 4)] {
        for f in find_nodes(tree, ty) {
            let name = f
                .node
                .def_name()
                .map(|t| t.text_lossy().into_owned())
                .unwrap_or_default();
            if let Ok(a) = extract_interpolator(&f, &usage, per) {
                out.push((name, a.keys));
            }
        }
    }
    out
}

/// Encodes with `opts`, checks that `check` finds nothing that decoding refuses and that
/// decoding refuses nothing, and returns the decoded tree.
fn encode_check_decode(name: &str, tree: &Tree, opts: &EncodeOptions) -> Tree {
    let enc = encode_tree(tree, opts);
    let coded = parse(apply_edits(tree.text(), &enc.edits));
    let decode_errors: Vec<_> = wrl_scene::check(&coded)
        .into_iter()
        .filter(|d| d.code == "coded-decode")
        .collect();
    assert!(decode_errors.is_empty(), "{name}: {decode_errors:?}");
    let dec = decode_tree(&coded);
    for n in &dec.nodes {
        assert!(n.result.is_ok(), "{name}: {:?}", n.result);
    }
    parse(apply_edits(coded.text(), &dec.edits))
}

#[test]
fn bicman_keys_come_back_as_written() {
    let Some(bytes) = corpus_file("animated/bicman.wrl") else {
        return;
    };
    let tree = parse(bytes);
    let enc = encode_tree(&tree, &EncodeOptions::default());
    assert!(
        enc.nodes.iter().any(|n| {
            n.def_name.as_deref() == Some("icon-infoTranslationInterp") && n.result.is_ok()
        }),
        "the interpolator that showed the bug is coded"
    );
    let decoded = encode_check_decode("bicman", &tree, &EncodeOptions::default());
    let before = interpolator_keys(&tree);
    let after = interpolator_keys(&decoded);
    assert_eq!(before.len(), after.len());
    let f32s = |keys: &[PrintedKey]| keys.iter().map(|k| k.value as f32).collect::<Vec<_>>();
    let mut exact = 0;
    for ((name, b), (_, a)) in before.iter().zip(&after) {
        let decimals = b
            .iter()
            .map(|k| k.text.split_once('.').map_or(0, |(_, f)| f.len()))
            .max()
            .unwrap_or(0);
        if decimals <= 5 {
            // These keys have an exact scale within the search (at most 10^5), so they come
            // back as written: icon-infoTranslationInterp's `0 0.03 0.1 0.13 0.5 0.7 1` came
            // back as `0 0.0333 0.1 0.1333 …` at the scale 30, where 100 is exact.
            assert_eq!(f32s(a), f32s(b), "{name}");
            exact += 1;
        }
        // No key moves by more than the key tolerance, 1e-4 of the key span.
        let lo = b.iter().map(|k| k.value).fold(f64::INFINITY, f64::min);
        let hi = b.iter().map(|k| k.value).fold(f64::NEG_INFINITY, f64::max);
        for (kb, ka) in b.iter().zip(a) {
            let moved = (kb.value as f32 - ka.value as f32).abs() as f64;
            assert!(
                moved <= 1e-4 * (hi - lo) + 1e-7 * kb.value.abs(),
                "{name}: key {} came back as {}",
                kb.text,
                ka.text
            );
        }
    }
    let info = after
        .iter()
        .find(|(n, _)| n == "icon-infoTranslationInterp")
        .expect("icon-infoTranslationInterp");
    assert_eq!(f32s(&info.1), [0.0, 0.03, 0.1, 0.13, 0.5, 0.7, 1.0]);
    assert!(exact >= 6, "{exact} interpolators with short keys");
}

#[test]
fn dilbert_shared_normals_are_left_uncoded_and_the_rest_decodes() {
    let Some(bytes) = corpus_file("animated/dilbert_005.wrl") else {
        return;
    };
    let tree = parse(bytes);
    // Code every node that can be coded, not only where the file shrinks.
    let opts = EncodeOptions {
        only_if_smaller: false,
        ..EncodeOptions::default()
    };
    let enc = encode_tree(&tree, &opts);
    let text = tree.text();
    let mut shared = 0;
    for n in enc.nodes.iter().filter(|n| n.type_name == "IndexedFaceSet") {
        let node = String::from_utf8_lossy(&text[n.start as usize..n.end as usize]);
        let uses = ["coord", "normal", "color", "texCoord"].iter().any(|f| {
            node.split_whitespace()
                .collect::<Vec<_>>()
                .windows(2)
                .any(|w| w == [*f, "USE"])
        });
        if uses {
            let reason = n
                .result
                .as_ref()
                .expect_err("a mesh with a USE is left alone");
            assert_eq!(reason.code(), "shared", "{reason}");
            shared += 1;
        }
    }
    assert!(shared >= 10, "{shared} meshes with a USE'd property node");
    assert!(
        enc.nodes.iter().any(|n| n.result.is_ok()),
        "something is coded"
    );
    encode_check_decode("dilbert_005", &tree, &opts);
}
