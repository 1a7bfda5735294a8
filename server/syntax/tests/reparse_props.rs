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

const PIECES: [&str; 21] = [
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
    "DEF A ",
    "USE",
    "ROUTE a.b TO c.d\n",
    "PROTO P [ field SFInt32 x 1 ] { Group { } }",
    "EXPORT",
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
    let (tree, outcome) = reparse(&old, &edit, new.clone());
    assert_eq!(
        outcome,
        ReparseOutcome::Statements,
        "an edit at the top level re-parses the statements around it"
    );
    assert!(tree.green() == parse(new).green());
}

#[test]
fn a_space_before_a_fraction_recounts_words_and_removing_the_only_fraction_rescans() {
    let text = b"#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { color Color { color [ 0.5 1 0\n0 0.25 1 ] } } }\n".to_vec();
    let old = parse(text.clone());
    // A space typed before the fraction on the second line: the word it touches still has one.
    let at = text.windows(7).position(|w| w == b"\n0 0.25").unwrap() + 1;
    let (edit, new) = Edit::apply(&text, at + 2, at + 2, b" ");
    let (tree, outcome) = reparse(&old, &edit, new.clone());
    assert_eq!(outcome, ReparseOutcome::ArrayWords);
    assert!(tree.green() == parse(new).green());

    // A fraction made whole, then the other: the flag clears only with the last, and only a
    // rescan of the whole array can tell which one that is.
    let once = text.windows(4).position(|w| w == b"0.25").unwrap();
    let (edit, new) = Edit::apply(&text, once, once + 4, b"2");
    let (tree, outcome) = reparse(&old, &edit, new.clone());
    assert!(tree.green() == parse(new.clone()).green());
    let old = tree;
    let once = new.windows(3).position(|w| w == b"0.5").unwrap();
    let (edit, new) = Edit::apply(&new, once, once + 3, b"5");
    let (tree, outcome2) = reparse(&old, &edit, new.clone());
    assert_eq!(
        (outcome, outcome2),
        (ReparseOutcome::Array, ReparseOutcome::Array)
    );
    assert!(tree.green() == parse(new).green());
}

/// A scene whose last statement before the edits is big, as a 50 MB export is.
fn big_scene() -> Vec<u8> {
    let mut text = b"#VRML V2.0 utf8\nPROTO P [ field SFFloat size 1 ] { Group {} }\nDEF T Transform { children [ Shape { geometry IndexedFaceSet { coord Coordinate { point [".to_vec();
    for i in 0..20_000 {
        text.extend_from_slice(format!(" {i} {i}.5 1,").as_bytes());
    }
    text.extend_from_slice(
        b" ] } } } ] }\nROUTE T.translation_changed TO T.set_translation\n# end of scene\n",
    );
    text
}

fn reparse_at(text: &[u8], start: usize, end: usize, insert: &str) -> (ReparseOutcome, bool) {
    let old = parse(text.to_vec());
    let (edit, new) = Edit::apply(text, start, end, insert.as_bytes());
    let (tree, outcome) = reparse(&old, &edit, new.clone());
    (outcome, tree.green() == parse(new).green())
}

#[test]
fn edits_between_top_level_statements_reparse_only_the_statements_around_them() {
    let text = big_scene();
    let find = |s: &str| {
        text.windows(s.len())
            .position(|w| w == s.as_bytes())
            .unwrap()
    };
    let end = text.len();
    let last_line = find("# end of scene");
    let route = find("ROUTE");
    let cases: Vec<(&str, usize, usize, &str)> = vec![
        ("typing on the last line", end - 1, end - 1, "x"),
        (
            "a space at column 0 of the last line",
            last_line,
            last_line,
            " ",
        ),
        ("a new statement at the end", end, end, "ROUTE T.a TO T.b\n"),
        ("half a ROUTE at the end", end, end, "ROUTE T."),
        ("a character into the ROUTE", route + 6, route + 6, "x"),
        ("the ROUTE deleted", route, last_line, ""),
        ("the header line", 10, 10, "x"),
        (
            "a node before the big one",
            find("DEF T"),
            find("DEF T"),
            "Group { }\n",
        ),
        (
            "DEF before the big one",
            find("DEF T"),
            find("DEF T"),
            "DEF A ",
        ),
        (
            "inside the PROTO interface",
            find("size"),
            find("size"),
            "x",
        ),
        ("a brace after the big node", last_line, last_line, "}"),
        (
            "a comment start at column 0 of the ROUTE",
            route,
            route,
            "#",
        ),
    ];
    for (what, start, stop, insert) in cases {
        let (outcome, same) = reparse_at(&text, start, stop, insert);
        assert!(same, "{what}: differs from a full parse ({outcome:?})");
        assert_ne!(
            outcome,
            ReparseOutcome::Full,
            "{what}: parsed the whole file again"
        );
    }
}

#[test]
fn an_edit_that_changes_the_rest_of_the_file_still_equals_a_full_parse() {
    let text = big_scene();
    let at = text.windows(5).position(|w| w == b"DEF T").unwrap();
    // An open brace before the big node swallows everything after it.
    for insert in ["Group {", "\"", "[", "DEF", "USE", "ROUTE A.b TO"] {
        let (outcome, same) = reparse_at(&text, at, at, insert);
        assert!(same, "{insert:?}: differs from a full parse ({outcome:?})");
    }
}

/// A `[` decides its token by what follows it (a list of numbers only is one token), so an
/// edit after it that adds or removes the one word that is not a number changes the `[`.
#[test]
fn an_edit_that_turns_a_bracket_into_a_number_list_or_back_equals_a_full_parse() {
    let text = b"#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coordIndex [ 0 1 2 foo 3 # c\n 4 ] solid FALSE } }\n".to_vec();
    let find = |s: &str| {
        text.windows(s.len())
            .position(|w| w == s.as_bytes())
            .unwrap()
    };
    let foo = find("foo");
    let cases: Vec<(usize, usize, &str)> = vec![
        (foo, foo + 4, ""),
        (foo, foo + 3, "7"),
        (find("0 1"), find("0 1"), "x "),
        (find("solid"), find("solid"), "[ 1 2 "),
        (find("# c"), find("# c") + 1, ""),
        (find("4 ]"), find("4 ]") + 1, "e"),
    ];
    for (start, end, insert) in cases {
        let old = parse(text.clone());
        let (edit, new) = Edit::apply(&text, start, end, insert.as_bytes());
        let (tree, outcome) = reparse(&old, &edit, new.clone());
        assert!(
            tree.green() == parse(new).green(),
            "replacing {start}..{end} by {insert:?} ({outcome:?}) differs from a full parse"
        );
    }
}
