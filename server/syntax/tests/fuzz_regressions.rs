//! Regression tests for the fuzz targets in `server/syntax/fuzz` (see docs/fuzzing.md): the
//! minimised inputs the fuzzers found, inline, plus a deterministic sweep of one-character
//! edits that checks the same properties as the `reparse` target.

use wrl_syntax::{parse, reparse, Edit};

/// What the `parse` fuzz target checks.
fn check_parse(input: &[u8]) {
    let tree = parse(input.to_vec());
    assert!(
        tree.print() == input,
        "printed tree differs from the input {:?}",
        String::from_utf8_lossy(input)
    );
    for e in tree.errors() {
        assert!(
            e.start <= e.end && e.end as usize <= input.len(),
            "error {e:?} outside the text"
        );
    }
}

/// What the `reparse` fuzz target checks: replacing `text[start..end]` with `insert`.
fn check_reparse(text: &[u8], start: usize, end: usize, insert: &[u8]) {
    let old = parse(text.to_vec());
    let (edit, new_text) = Edit::apply(text, start, end, insert);
    let (tree, outcome) = reparse(&old, &edit, new_text.clone());
    let full = parse(new_text.clone());
    let show = || {
        format!(
            "text {:?}, replace {start}..{end} with {:?} ({outcome:?})",
            String::from_utf8_lossy(text),
            String::from_utf8_lossy(insert)
        )
    };
    assert!(
        tree.print() == new_text,
        "reparse does not print the new text: {}",
        show()
    );
    assert!(
        tree.green() == full.green(),
        "reparse differs from a full parse: {}",
        show()
    );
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

const INSERTS: [&[u8]; 14] = [
    b"", b"1", b"-", b".", b"e", b"x", b" ", b"\n", b"#", b"\"", b"{", b"}", b"[", b"]",
];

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

// ---- Minimised reparse bugs found by the edit sweep below (first version of reparse.rs,
// commit 0f4141b; fixed in b84277f "require the re-parsed group to open and close with its
// own brackets"). Each is `old text`, `start..end` replaced by `insert`. The re-parsed
// region no longer ended with its own closing bracket, but was accepted anyway.

#[test]
fn regression_body_gains_an_opening_brace() {
    // `P{}W` -> `P{{}W`: the Body `{}` re-parsed as `{{}` (Region(Body)).
    check_reparse(b"P{}W", 2, 2, b"{");
    check_reparse(b"a{}E", 2, 2, b"{");
}

#[test]
fn regression_proto_body_gains_an_opening_brace() {
    // `PROTO[]{}E` -> `PROTO[]{{}E` (Region(ProtoBody)).
    check_reparse(b"PROTO[]{}E", 8, 8, b"{");
}

#[test]
fn regression_interface_gains_a_closing_bracket() {
    // `PROTO[f]` -> `PROTO[]]` and `PROTO[}]` -> `PROTO[]}]` (Region(Interface)).
    check_reparse(b"PROTO[f]", 6, 7, b"]");
    check_reparse(b"PROTO[}]", 6, 6, b"]");
    check_reparse(b"EXTERNPROTO[n][", 12, 12, b"[");
}

#[test]
fn regression_mf_value_gains_a_closing_bracket() {
    // `m{n[S]` -> `m{n[]]` (Region(MfValue)).
    check_reparse(b"m{n[S]", 4, 5, b"]");
    check_reparse(b"m{n[{]", 4, 4, b"]");
    check_reparse(b"EXTERNPROTO[][}]", 14, 14, b"]");
}

// ---- Fixed bug (found by the edit sweep over the corpus, against commit 0cb8638): an edit
// inside an empty `[ ]` PROTO/EXTERNPROTO interface takes the number-array fast path
// (ArrayWords) and splices a non-empty NumArray token where the full parse wraps it in an
// Error node ("expected interface declarations, found numbers"); the reverse edit leaves
// the empty array inside the old Error node. Fixed in 8a331ae: reparse.rs takes the
// number-array fast path only for a field's value.

#[test]
fn regression_number_typed_into_an_empty_proto_interface() {
    // `PROTO[]` -> `PROTO[1]` reparses as ArrayWords, a full parse has an Error node.
    check_reparse(b"PROTO[]", 6, 6, b"1");
    check_reparse(b"PROTO P [ ] { Group { } }\n", 9, 9, b"1");
    check_reparse(b"EXTERNPROTO E [ ] \"e.wrl\"\n", 15, 15, b"-");
}

#[test]
fn regression_number_deleted_from_a_proto_interface() {
    // `PROTO[1]` -> `PROTO[]`: the empty array stays inside the old Error node.
    check_reparse(b"PROTO[1]", 6, 7, b"");
    check_reparse(b"EXTERNPROTO E [ 1 ] \"e.wrl\"\n", 16, 17, b"");
}

// ---- Open bug found by the `reparse` fuzz target (10 min run against commit 0cb8638,
// artifact crash-03eb9c18..., minimised by hand): lexing is not local. A string with no
// closing quote anywhere after it is an UnterminatedString that stops at its line end; a `"`
// typed later in the file, even inside a comment, terminates it instead, so the tokens
// before the re-parsed region change. Reparse re-lexes only the region (where the new `"`
// is comment text) and keeps the old UnterminatedString. Ignored until reparse.rs falls back
// when an edit inserts a `"` after an UnterminatedString token.

#[test]
fn regression_quote_typed_after_an_unterminated_string() {
    // `"\na{#\n}` -> `"\na{#"\n}`: Region(Body); a full parse lexes `"\na{#"` as one string.
    check_reparse(b"\"\na{#\n}", 5, 5, b"\"");
    // The same in a file shape: an unterminated title, a quote typed into a later comment.
    check_reparse(
        b"#VRML V2.0 utf8\nWorldInfo { title \"oops\n}\nGroup { # note\n}\n",
        52,
        52,
        b"\"",
    );
    // Second fuzz find (crash-719f82c9...): nine quotes, then `""` typed into a body.
    check_reparse(b"\"\"\"\"\"\"\"\"\"\na{}", 12, 12, b"\"\"");
}

#[test]
fn small_scene_round_trips() {
    check_parse(SCENE);
    check_parse(b"");
    check_parse(b"\xEF\xBB\xBF");
    check_parse(b"[");
    check_parse(b"\"");
}
