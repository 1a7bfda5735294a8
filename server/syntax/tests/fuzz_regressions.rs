//! Regression tests for the fuzz targets in `server/syntax/fuzz` (see docs/fuzzing.md): the
//! minimised inputs the fuzzers found, inline, plus a deterministic sweep of one-character
//! edits that checks the same properties as the `reparse` target.

use wrl_syntax::{parse, reparse, Edit};

/// What the `parse` fuzz target checks.
fn check_parse(input: &[u8]) {
    let tree = parse(input.to_vec());
    assert!(tree.print() == input, "printed tree differs from the input {:?}", String::from_utf8_lossy(input));
    for e in tree.errors() {
        assert!(e.start <= e.end && e.end as usize <= input.len(), "error {e:?} outside the text");
    }
}

/// What the `reparse` fuzz target checks: replacing `text[start..end]` with `insert`.
fn check_reparse(text: &[u8], start: usize, end: usize, insert: &[u8]) {
    let old = parse(text.to_vec());
    let (edit, new_text) = Edit::apply(text, start, end, insert);
    let (tree, outcome) = reparse(&old, &edit, new_text.clone().into());
    let full = parse(new_text.clone());
    let show = || {
        format!(
            "text {:?}, replace {start}..{end} with {:?} ({outcome:?})",
            String::from_utf8_lossy(text),
            String::from_utf8_lossy(insert)
        )
    };
    assert!(tree.print() == new_text, "reparse does not print the new text: {}", show());
    assert!(tree.green() == full.green(), "reparse differs from a full parse: {}", show());
}

/// A small scene with every construct the incremental reparser treats specially: number
/// arrays (with and without comments and fractions), node and string lists, PROTO interface
/// and body, EXTERNPROTO, ROUTE, IS, USE.
const SCENE: &[u8] = br#"#VRML V2.0 utf8
PROTO P [ field SFColor c 1 0 0 exposedField MFVec3f pts [ 0 0 0, 1 1 1 ] ] {
  Shape { appearance Appearance { material Material { diffuseColor IS c } } }
}
EXTERNPROTO E [ field SFInt32 n ] [ "e.wrl#E" "urn:x" ]
DEF T Transform {
  translation 1 2.5 -3
  children [
    Shape {
      geometry IndexedFaceSet {
        coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0 # a comment
          0 1 0 ] }
        coordIndex [ 0 1 2 -1 0 2 3 -1 ]
      }
    }
    USE X
    P { c 0 1 0 }
  ]
}
WorldInfo { info [ "a" "b\"c" ] title "t" }
ROUTE T.translation_changed TO T.set_translation
"#;

const INSERTS: [&[u8]; 14] =
    [b"", b"1", b"-", b".", b"e", b"x", b" ", b"\n", b"#", b"\"", b"{", b"}", b"[", b"]"];

#[test]
fn every_one_character_edit_of_a_small_scene_reparses_like_a_full_parse() {
    for at in 0..=SCENE.len() {
        for insert in INSERTS {
            // Insert before `at`, and replace the byte at `at`.
            check_reparse(SCENE, at, at, insert);
            if at < SCENE.len() {
                check_reparse(SCENE, at, at + 1, insert);
            }
        }
    }
}

#[test]
fn two_character_deletions_of_a_small_scene_reparse_like_a_full_parse() {
    for at in 0..SCENE.len().saturating_sub(1) {
        check_reparse(SCENE, at, at + 2, b"");
    }
}

#[test]
fn the_generated_sample_scene_survives_edits_around_its_brackets() {
    let text = wrl_scenegen::sample_scene();
    let mut checked = 0;
    for at in 0..text.len() {
        if matches!(text[at], b'[' | b']' | b'{' | b'}' | b'"' | b'#') {
            for insert in [&b""[..], b"x", b"]", b"}"] {
                check_reparse(&text, at, at + 1, insert);
                checked += 1;
            }
        }
    }
    assert!(checked > 100);
}

#[test]
fn small_scene_round_trips() {
    check_parse(SCENE);
    check_parse(b"");
    check_parse(b"\xEF\xBB\xBF");
    check_parse(b"[");
    check_parse(b"\"");
}
