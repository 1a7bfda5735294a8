//! Property test: random edits on corpus files reparse to exactly the tree a full parse of
//! the new text gives.

use proptest::prelude::*;
use wrl_syntax::{parse, reparse, Edit, ReparseOutcome};

/// Corpus files small enough to parse thousands of times in a debug build.
fn sample_files() -> Vec<(String, Vec<u8>)> {
    wrl_corpus::corpus_files()
        .into_iter()
        .filter_map(|(name, content)| content.ok().map(|c| (name, c)))
        .filter(|(_, c)| !c.is_empty() && c.len() < 60_000)
        .collect()
}

const PIECES: [&str; 16] = [
    "",
    "1",
    "-",
    ".",
    "e",
    "0x",
    " ",
    "\n",
    "#",
    "\"",
    "{",
    "}",
    "[",
    "]",
    "a",
    "Shape { }",
];

#[test]
fn random_edits_on_corpus_files_equal_a_full_parse() {
    let files = sample_files();
    if files.is_empty() {
        return;
    }
    let outcomes = std::cell::RefCell::new(std::collections::BTreeMap::new());
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 1500,
        ..ProptestConfig::default()
    });
    let strategy = (
        0..files.len(),
        any::<prop::sample::Index>(),
        0usize..4,
        0..PIECES.len(),
    );
    runner
        .run(&strategy, |(file, at, del, piece)| {
            let (name, text) = &files[file];
            let start = at.index(text.len());
            let end = (start + del).min(text.len());
            let old = parse(text.clone());
            let (edit, new_text) = Edit::apply(text, start, end, PIECES[piece].as_bytes());
            let (tree, outcome) = reparse(&old, &edit, new_text.clone());
            *outcomes
                .borrow_mut()
                .entry(format!("{outcome:?}"))
                .or_insert(0) += 1;
            let full = parse(new_text.clone());
            prop_assert!(
                tree.print() == new_text,
                "{name}: replacing {start}..{end} by {:?} prints wrong",
                PIECES[piece]
            );
            prop_assert!(
                tree.green() == full.green(),
                "{name}: replacing {start}..{end} by {:?} ({outcome:?}) differs from a full parse",
                PIECES[piece]
            );
            Ok(())
        })
        .unwrap();
    let outcomes = outcomes.into_inner();
    eprintln!("reparse outcomes: {outcomes:?}");
    assert!(
        outcomes.keys().any(|k| k.starts_with("Region")),
        "some edits reparse a region"
    );
}

#[test]
fn edits_inside_arrays_and_small_nodes_stay_local() {
    let text = b"#VRML V2.0 utf8\nShape { appearance Appearance { material Material { diffuseColor 1 0 0 } }\n geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 ] } coordIndex [ 0 1 2 -1 ] } }\n".to_vec();
    let old = parse(text.clone());
    let at = text.windows(5).position(|w| w == b"1 1 0").unwrap();
    let (edit, new) = Edit::apply(&text, at, at + 1, b"7");
    let (tree, outcome) = reparse(&old, &edit, new.clone());
    assert_eq!(outcome, ReparseOutcome::ArrayWords);
    assert!(tree.green() == parse(new).green());

    let at = text.windows(5).position(|w| w == b"1 0 0").unwrap();
    let (edit, new) = Edit::apply(&text, at, at + 1, b"0.5");
    let (tree, outcome) = reparse(&old, &edit, new.clone());
    assert_eq!(outcome, ReparseOutcome::Region(wrl_syntax::NodeKind::Body));
    assert!(tree.green() == parse(new).green());

    let (edit, new) = Edit::apply(&text, 16, 16, b"}");
    let (_, outcome) = reparse(&old, &edit, new);
    assert_eq!(
        outcome,
        ReparseOutcome::Full,
        "an edit at the top level changes structure"
    );
}
