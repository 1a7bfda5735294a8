//! Property test: random edits applied the way the server applies them (each version's text
//! written into the buffer of the version before last, patched in place; after a pause, into
//! that buffer brought up to the current text, or into a fresh copy of it) give every version
//! exactly the expected text and the tree a fresh parse of it gives.

use proptest::prelude::*;
use wrl_lsp::lines::{Encoding, LinePos};
use wrl_lsp::{Change, Document};

const SCENE: &str = "#VRML V2.0 utf8\n\
PROTO Box2 [ field SFVec3f size 1 1 1 ] { Box { size IS size } }\n\
DEF T Transform {\n  translation 0 1 2\n  children [\n    Shape {\n      \
appearance Appearance { material Material { diffuseColor 1 0 0 } }\n      \
geometry IndexedFaceSet {\n        coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }\n        \
coordIndex [ 0 1 2 -1 0 2 3 -1 ]\n      }\n    }\n    Box2 { size 2 2 2 }\n  ]\n}\n\
WorldInfo { title \"é, a title\" info [ \"one\" \"two\" ] }\n\
ROUTE T.translation_changed TO T.set_translation\n";

/// What a change inserts: pieces of VRML that open and close brackets and strings, and now and
/// then a long run, so that insertions at the front use up a buffer's headroom.
fn inserted() -> impl Strategy<Value = String> {
    let pieces = prop::sample::select(vec![
        "",
        "1",
        " ",
        "\n",
        "-2.5",
        "{",
        "}",
        "[",
        "]",
        "\"",
        "#",
        "é",
        "Group { }",
        "DEF A ",
        "0 1 2, ",
    ]);
    prop_oneof![
        8 => prop::collection::vec(pieces, 1..4).prop_map(|p| p.concat()),
        1 => (1usize..800).prop_map(|n| "Shape { } ".repeat(n)),
    ]
}

/// Where a change goes: near the start, the middle or the end of the text, or anywhere.
#[derive(Clone, Copy, Debug)]
enum Place {
    Start,
    Middle,
    End,
    Anywhere,
}

#[derive(Clone, Debug)]
struct RandomChange {
    place: Place,
    at: usize,
    removed: usize,
    text: String,
}

fn random_change() -> impl Strategy<Value = RandomChange> {
    let place = prop_oneof![
        Just(Place::Start),
        Just(Place::Middle),
        Just(Place::End),
        Just(Place::Anywhere)
    ];
    let removed = prop_oneof![3 => Just(0usize), 2 => 1usize..4, 1 => 4usize..400];
    (place, any::<usize>(), removed, inserted()).prop_map(|(place, at, removed, text)| {
        RandomChange {
            place,
            at,
            removed,
            text,
        }
    })
}

/// Which spare buffer a version is written into.
#[derive(Clone, Copy, Debug)]
enum SpareKind {
    /// The version before last's, patched with the last two edits (edits coming fast).
    Retired,
    /// The version before last's, brought up to the current text while the edits paused.
    AfterPause,
    /// A fresh copy of the current text (made after the open).
    Copy,
    /// None: a fresh buffer.
    Fresh,
}

/// One version: the changes of one `didChange` (a burst when there are several), the spare
/// buffer it is written into, and now and then the whole text replaced.
#[derive(Clone, Debug)]
struct Step {
    changes: Vec<RandomChange>,
    spare: SpareKind,
    whole: bool,
}

fn step() -> impl Strategy<Value = Step> {
    let spare = prop_oneof![
        14 => Just(SpareKind::Retired),
        3 => Just(SpareKind::AfterPause),
        2 => Just(SpareKind::Copy),
        1 => Just(SpareKind::Fresh),
    ];
    (
        prop::collection::vec(random_change(), 1..5),
        spare,
        prop::bool::weighted(0.03),
    )
        .prop_map(|(changes, spare, whole)| Step {
            changes,
            spare,
            whole,
        })
}

/// The largest char boundary of `text` at or before `at`.
fn boundary(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// The byte range a change replaces in `text`.
fn range_of(text: &str, change: &RandomChange) -> (usize, usize) {
    let len = text.len();
    let near = 40.min(len + 1);
    let start = match change.place {
        Place::Start => change.at % near,
        Place::Middle => (len / 2 + change.at % near).min(len),
        Place::End => len - change.at % near,
        Place::Anywhere => change.at % (len + 1),
    };
    let start = boundary(text, start);
    (start, boundary(text, start + change.removed))
}

/// A byte offset as a line and a UTF-8 column: the text's line ends are all `\n`.
fn line_pos(text: &str, at: usize) -> LinePos {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    LinePos {
        line: text[..at].matches('\n').count() as u32,
        col: (at - line_start) as u32,
    }
}

fn check_versions(steps: &[Step]) -> Result<(), TestCaseError> {
    let mut expected = SCENE.repeat(3);
    let mut doc = Document::new(&expected, 1);
    let mut retired: Option<Document> = None;
    for (i, step) in steps.iter().enumerate() {
        let mut changes = Vec::new();
        if step.whole {
            expected = format!("{expected}\n{SCENE}");
            changes.push(Change {
                range: None,
                text: expected.clone(),
            });
        }
        for change in &step.changes {
            let (start, end) = range_of(&expected, change);
            let range = (line_pos(&expected, start), line_pos(&expected, end));
            expected.replace_range(start..end, &change.text);
            changes.push(Change {
                range: Some(range),
                text: change.text.clone(),
            });
        }
        let previous = retired.take();
        let spare = match step.spare {
            SpareKind::Retired => previous.and_then(Document::into_spare),
            SpareKind::AfterPause => previous.and_then(|r| r.into_spare_for(&doc)),
            SpareKind::Copy => Some(doc.spare_copy()),
            SpareKind::Fresh => None,
        };
        let next = doc.apply_reusing(&changes, i as i32 + 2, Encoding::Utf8, spare);
        prop_assert!(
            next.text() == expected.as_bytes(),
            "version {} has the wrong text after {:?}",
            i + 2,
            step
        );
        prop_assert!(
            next.tree().green() == wrl_syntax::parse(expected.as_bytes().to_vec()).green(),
            "version {} differs from a fresh parse after {:?}",
            i + 2,
            step
        );
        retired = Some(std::mem::replace(&mut doc, next));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn every_version_through_the_spare_buffers_equals_a_fresh_parse(
        steps in prop::collection::vec(step(), 1..16)
    ) {
        check_versions(&steps)?;
    }
}
