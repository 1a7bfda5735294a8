//! One version of an open document: its lines, its syntax tree, and what is computed from
//! them on demand (the name index, the diagnostics), each at most once per version.
//!
//! A `Document` never changes; [`Document::apply`] makes the next version, re-parsing only
//! the region an edit touched (`wrl_syntax::reparse`).

use std::ops::Range;
use std::sync::{Arc, OnceLock};

use wrl_scene::decode::Decoded;
use wrl_scene::encode::{EncodeOptions, Encoded};
use wrl_scene::stats::SceneStats;
use wrl_scene::Diagnostic;
use wrl_syntax::{Edit, ReparseOutcome, TextBuffer, Tree};

use crate::lines::{Encoding, LineMap, LinePos};
use wrl_scene::names::Index;

/// A change as the client sends it: a range in the current text (none: the whole text) and
/// what replaces it.
#[derive(Clone, Debug)]
pub struct Change {
    pub range: Option<(LinePos, LinePos)>,
    pub text: String,
}

#[derive(Debug)]
pub struct Document {
    version: i32,
    lines: LineMap,
    tree: Tree,
    /// What the last reparse had to redo (none for a document parsed whole).
    outcome: Option<ReparseOutcome>,
    index: OnceLock<Index>,
    diagnostics: OnceLock<Arc<[Diagnostic]>>,
    stats: OnceLock<Arc<SceneStats>>,
    decoded: OnceLock<Arc<Decoded>>,
    diagonal: OnceLock<f64>,
    /// The whole document coded, with the options it was coded with: code actions offer
    /// "Encode all" on every request, which must not code a big file again each time.
    encoded_all: std::sync::Mutex<Option<(EncodeOptions, Arc<Encoded>)>>,
    /// Shared by all versions of the document: what the checks learnt about unchanged lists,
    /// and what measuring the scene's extent did.
    kept: KeptAcrossVersions,
    /// This version's identity, and the version it was made from with the byte edit that
    /// made it: the previous version's text buffer then becomes this one's next by patching
    /// the two edits in place, instead of copying the whole text.
    id: u64,
    made_from: Option<(u64, Edit)>,
}

/// What every version of a document shares: each version's work, kept for the next.
#[derive(Clone, Debug, Default)]
struct KeptAcrossVersions {
    check: Arc<wrl_scene::CheckCache>,
    extents: Arc<wrl_scene::encode::ExtentCache>,
}

/// Identities of document versions, unique within the process.
static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

impl Document {
    pub fn new(text: &str, version: i32) -> Document {
        Document::from_string(text.to_string(), version)
    }

    /// A document made from the client's text. The text is copied once into a buffer with
    /// headroom, so that when this version's buffer becomes a spare (the second edit after
    /// the open patches it), an edit near the front has room to move into.
    pub fn from_string(text: String, version: i32) -> Document {
        let lines = LineMap::new(&text);
        let tree = wrl_syntax::parse_buffer(buffer_holding(text.as_bytes(), Vec::new()));
        Document::from_parts(version, lines, tree, None, KeptAcrossVersions::default())
    }

    /// A fresh copy of this version's text, as a spare for the next version: made where no
    /// edit waits on it (after the open), so that the first keystroke patches it instead of
    /// writing a whole new buffer.
    pub fn spare_copy(&self) -> Spare {
        Spare {
            text: buffer_holding(self.tree.text(), Vec::new()),
            holds: self.id,
        }
    }

    /// This version's text buffer turned into a spare holding `next`'s text, when `next` was
    /// made from this version and no other version shares the buffer: one patch, made while
    /// the edits pause, keeps a spare at rest, so that the first keystroke after the pause
    /// finds one (a fresh 50 MB buffer costs about 45 ms in page faults).
    pub fn into_spare_for(self, next: &Document) -> Option<Spare> {
        let (from, edit) = next.made_from?;
        if from != self.id {
            return None;
        }
        let mut text = self.tree.into_text_buffer()?;
        let to = text.replace(edit.start, edit.old_end, edit.new_end - edit.start);
        to.copy_from_slice(&next.tree.text()[edit.start..edit.new_end]);
        Some(Spare {
            text,
            holds: next.id,
        })
    }

    /// This version's text buffer, when no other version shares it (see
    /// [`Tree::into_text_buffer`]); [`Document::into_spare`] is the form
    /// [`Document::apply_reusing`] takes.
    pub fn into_text_buffer(self) -> Option<TextBuffer> {
        self.tree.into_text_buffer()
    }

    /// This version's text buffer as a spare for the version after the next one (see
    /// [`Document::apply_reusing`]), when no other version shares it.
    pub fn into_spare(self) -> Option<Spare> {
        let id = self.id;
        self.tree
            .into_text_buffer()
            .map(|text| Spare { text, holds: id })
    }

    fn from_parts(
        version: i32,
        lines: LineMap,
        tree: Tree,
        outcome: Option<ReparseOutcome>,
        kept: KeptAcrossVersions,
    ) -> Document {
        Document {
            version,
            lines,
            tree,
            outcome,
            index: OnceLock::new(),
            diagnostics: OnceLock::new(),
            stats: OnceLock::new(),
            decoded: OnceLock::new(),
            diagonal: OnceLock::new(),
            encoded_all: std::sync::Mutex::new(None),
            kept,
            id: NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            made_from: None,
        }
    }

    pub fn version(&self) -> i32 {
        self.version
    }

    pub fn text(&self) -> &[u8] {
        self.tree.text()
    }

    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    pub fn lines(&self) -> &LineMap {
        &self.lines
    }

    pub fn last_outcome(&self) -> Option<ReparseOutcome> {
        self.outcome
    }

    /// DEF, PROTO and declaration names and every reference to them.
    pub fn index(&self) -> &Index {
        self.index.get_or_init(|| self.kept.check.index(&self.tree))
    }

    /// What `wrlc check` reports for this text: the same checks (`wrl_scene::check_cached`,
    /// which reuses what earlier versions learnt about unchanged index lists), over this
    /// version's scene index, which the features share.
    pub fn diagnostics(&self) -> Arc<[Diagnostic]> {
        self.diagnostics
            .get_or_init(|| {
                wrl_scene::check::check_cached_with_index(
                    &self.tree,
                    self.index(),
                    &self.kept.check,
                )
                .into()
            })
            .clone()
    }

    /// The paper's Tables 1-3 for this text (`wrl_scene::stats::scene_stats` with the CLI's
    /// default options), as `wrlc stats` shows them.
    pub fn stats(&self) -> Arc<SceneStats> {
        self.stats
            .get_or_init(|| {
                wrl_scene::stats::scene_stats(
                    &self.tree,
                    &self.coding_options(&EncodeOptions::default()),
                )
                .into()
            })
            .clone()
    }

    /// Every coded node decoded (`wrl_scene::decode::decode_tree`; not applied).
    /// [`Document::decoded`] has been made for this version (asking for it again is free).
    pub fn decoded_ready(&self) -> bool {
        self.decoded.get().is_some()
    }

    /// [`Document::encoded_all`] has been made for this version with `options`.
    pub fn encoded_all_ready(&self, options: &EncodeOptions) -> bool {
        self.encoded_all
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .as_ref()
            .is_some_and(|(o, _)| o == options)
    }

    pub fn decoded(&self) -> Arc<Decoded> {
        self.decoded
            .get_or_init(|| wrl_scene::decode::decode_tree(&self.tree).into())
            .clone()
    }

    /// `options` with this version's scene diagonal, measured once: coding one node, or
    /// showing what coding it would give, then costs that node, not the whole file.
    pub fn coding_options(&self, options: &EncodeOptions) -> EncodeOptions {
        let diagonal = *self
            .diagonal
            .get_or_init(|| wrl_scene::encode::scene_diagonal_kept(&self.tree, &self.kept.extents));
        EncodeOptions {
            scene_diagonal: Some(diagonal),
            ..options.clone()
        }
    }

    /// Every codable node of this version coded with `options` (computed once per options).
    pub fn encoded_all(&self, options: &EncodeOptions) -> Arc<Encoded> {
        let mut cached = self.encoded_all.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, e)) = cached.as_ref().filter(|(o, _)| o == options) {
            return e.clone();
        }
        let encoded = Arc::new(wrl_scene::encode::encode_selection(
            &self.tree,
            &self.coding_options(options),
            None,
        ));
        *cached = Some((options.clone(), encoded.clone()));
        encoded
    }

    /// The 1-based line of a byte offset, for messages meant for people.
    pub fn line_number(&self, offset: u32) -> usize {
        self.lines.line_of(offset as usize) + 1
    }

    /// The next version: `changes` applied one after the other, and re-parsed once.
    pub fn apply(&self, changes: &[Change], version: i32, enc: Encoding) -> Document {
        self.apply_reusing(changes, version, enc, None)
    }

    /// [`Document::apply`], writing the new text into `spare` when given (see
    /// [`Document::into_spare`]); a fresh allocation costs a big file more in page faults than
    /// copying its text. When `spare` holds the version this one was made from, only the bytes
    /// that the two edits changed are written, and for each edit whichever side of it is
    /// shorter moved when the length changed (`TextBuffer::replace`): typing near either end
    /// of a big file moves next to nothing, in its middle half the text.
    ///
    /// However many changes come (a burst of keystrokes the client sent before the server
    /// caught up), the text is built once and the tree re-parsed once, over the one byte range
    /// that holds them all: changes one after the other would each copy the whole text.
    pub fn apply_reusing(
        &self,
        changes: &[Change],
        version: i32,
        enc: Encoding,
        spare: Option<Spare>,
    ) -> Document {
        let mut lines = self.lines.clone();
        let mut edit: Option<Edit> = None;
        let mut whole = false;
        for change in changes {
            let Some((from, to)) = change.range else {
                lines = LineMap::new(&change.text);
                whole = true;
                continue;
            };
            let start = lines.offset(from, enc);
            let end = lines.offset(to, enc).max(start);
            lines.replace(start, end, &change.text);
            edit = Some(compose(edit, start, end, change.text.len()));
        }
        if whole {
            let tree = wrl_syntax::parse(lines.bytes());
            let outcome = Some(ReparseOutcome::Full);
            return Document::from_parts(version, lines, tree, outcome, self.kept.clone());
        }
        let Some(edit) = edit else {
            return Document::from_parts(
                version,
                lines,
                self.tree.clone(),
                self.outcome,
                self.kept.clone(),
            );
        };
        let text = match (spare, self.made_from) {
            (Some(mut spare), _) if spare.holds == self.id => {
                let to = spare
                    .text
                    .replace(edit.start, edit.old_end, edit.new_end - edit.start);
                copy_from_rope(&lines, edit.start..edit.new_end, to);
                spare.text
            }
            (Some(spare), Some((from, last))) if spare.holds == from => {
                patched_text(spare.text, last, edit, &lines)
            }
            (spare, _) => spliced_text(
                self.tree.text(),
                &edit,
                &lines,
                spare.map(|s| s.text.into_memory()).unwrap_or_default(),
            ),
        };
        let (tree, how) = wrl_syntax::reparse_buffer(&self.tree, &edit, text);
        if matches!(how, ReparseOutcome::ArrayWords | ReparseOutcome::Array) {
            // An edit inside one list: its summary is patched instead of read again.
            self.kept.check.carry_over(&self.tree, &edit, &tree);
        }
        let mut next = Document::from_parts(version, lines, tree, Some(how), self.kept.clone());
        next.made_from = Some((self.id, edit));
        next
    }
}

/// A retired version's text buffer, and which version's text it holds.
#[derive(Debug)]
pub struct Spare {
    text: TextBuffer,
    holds: u64,
}

impl Spare {
    /// Whether this spare holds `doc`'s text.
    pub fn holds(&self, doc: &Document) -> bool {
        self.holds == doc.id
    }
}

/// `edit` (from the old text to the current one) followed by replacing `start..end` of the
/// current text with `inserted` bytes: one edit from the old text to the new one.
fn compose(edit: Option<Edit>, start: usize, end: usize, inserted: usize) -> Edit {
    let Some(e) = edit else {
        return Edit {
            start,
            old_end: end,
            new_end: start + inserted,
        };
    };
    // Past the edited range, the current text is the old one shifted.
    let old_end = e.old_end + end.saturating_sub(e.new_end);
    let new_end = e.new_end.max(end) + inserted - (end - start);
    Edit {
        start: e.start.min(start),
        old_end,
        new_end,
    }
}

/// The spare buffer, which holds the version before last, turned into the new text in place:
/// `last` made the previous version from it, `edit` the new one from that, and `lines` holds
/// the new text.
fn patched_text(mut text: TextBuffer, last: Edit, edit: Edit, lines: &LineMap) -> TextBuffer {
    for patch in patches(last, edit).into_iter().flatten() {
        let to = text.replace(patch.old.start, patch.old.end, patch.new.len());
        copy_from_rope(lines, patch.new, to);
    }
    text
}

/// A range of the spare's text and the range of the new text that replaces it.
struct Patch {
    old: Range<usize>,
    new: Range<usize>,
}

/// `last` then `edit` as patches of the spare's text, the later place first (so the earlier
/// one's range in the spare's text still holds when it comes). Two edits apart are two
/// patches, each writing its own bytes only; edits that overlap or touch are composed into one.
fn patches(last: Edit, edit: Edit) -> [Option<Patch>; 2] {
    // Both edits meet in the previous version's text: `last` wrote its
    // `last.start..last.new_end`, `edit` replaced its `edit.start..edit.old_end`.
    // `moved(at, from, to)`: a place past an edit whose end the edit moved from `from` to `to`.
    let moved = |at: usize, from: usize, to: usize| at + to - from;
    if last.new_end < edit.start {
        // `last` comes first: in the spare's text, `edit`'s range is where it was before
        // `last` changed the length.
        return [
            Some(Patch {
                old: moved(edit.start, last.new_end, last.old_end)
                    ..moved(edit.old_end, last.new_end, last.old_end),
                new: edit.start..edit.new_end,
            }),
            Some(Patch {
                old: last.start..last.old_end,
                new: last.start..last.new_end,
            }),
        ];
    }
    if edit.old_end < last.start {
        // `edit` comes first: in the new text, `last`'s bytes are where `edit` moved them.
        return [
            Some(Patch {
                old: last.start..last.old_end,
                new: moved(last.start, edit.old_end, edit.new_end)
                    ..moved(last.new_end, edit.old_end, edit.new_end),
            }),
            Some(Patch {
                old: edit.start..edit.old_end,
                new: edit.start..edit.new_end,
            }),
        ];
    }
    let both = compose(
        Some(last),
        edit.start,
        edit.old_end,
        edit.new_end - edit.start,
    );
    [
        Some(Patch {
            old: both.start..both.old_end,
            new: both.start..both.new_end,
        }),
        None,
    ]
}

/// Copies `range` of the new text, which `lines` holds, into `to` (as long as the range).
fn copy_from_rope(lines: &LineMap, range: Range<usize>, to: &mut [u8]) {
    let mut at = 0;
    for chunk in lines.rope().byte_slice(range).chunks() {
        to[at..at + chunk.len()].copy_from_slice(chunk.as_bytes());
        at += chunk.len();
    }
}

/// A buffer of its own (made in `memory`'s allocation), with fresh headroom, holding `text`.
fn buffer_holding(text: &[u8], memory: Vec<u8>) -> TextBuffer {
    let mut buffer = TextBuffer::empty_in(memory, TextBuffer::headroom_for(text.len()), text.len());
    buffer.extend_from_slice(text);
    buffer
}

/// The new text in a buffer of its own (made in `memory`'s allocation), with fresh headroom:
/// `old` outside `edit`, the changed range taken from `lines` (which holds the new text).
fn spliced_text(old: &[u8], edit: &Edit, lines: &LineMap, memory: Vec<u8>) -> TextBuffer {
    let len = old.len() - (edit.old_end - edit.start) + (edit.new_end - edit.start);
    let mut text = TextBuffer::empty_in(memory, TextBuffer::headroom_for(len), len);
    text.extend_from_slice(&old[..edit.start]);
    for chunk in lines.rope().byte_slice(edit.start..edit.new_end).chunks() {
        text.extend_from_slice(chunk.as_bytes());
    }
    text.extend_from_slice(&old[edit.old_end..]);
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pos(line: u32, col: u32) -> LinePos {
        LinePos { line, col }
    }

    #[test]
    fn incremental_changes_equal_a_fresh_parse() {
        let text = "#VRML V2.0 utf8\r\nShape { geometry Box { size 1 2 3 } }\rDEF C Coordinate { point [ 0 0 0, 1 1 1 ] }\n";
        let doc = Document::new(text, 1);
        let changes = [
            Change {
                range: Some((pos(1, 30), pos(1, 31))),
                text: "5".into(),
            },
            Change {
                range: Some((pos(2, 39), pos(2, 39))),
                text: " 2 2 2".into(),
            },
        ];
        let next = doc.apply(&changes, 2, Encoding::Utf16);
        let expected = "#VRML V2.0 utf8\r\nShape { geometry Box { size 1 5 3 } }\rDEF C Coordinate { point [ 0 0 0, 1 1 1 2 2 2 ] }\n";
        assert_eq!(std::str::from_utf8(next.text()).unwrap(), expected);
        assert_eq!(
            next.tree().green(),
            wrl_syntax::parse(expected.as_bytes().to_vec()).green()
        );
        assert_eq!(next.version(), 2);
        assert_eq!(
            next.last_outcome(),
            Some(ReparseOutcome::Statements),
            "two changes in two statements re-parse those two"
        );
        let codes: Vec<&str> = next.diagnostics().iter().map(|d| d.code).collect();
        assert_eq!(codes, ["node-context"], "a Coordinate at the top level");
        let full = next.apply(
            &[Change {
                range: None,
                text: "#VRML V2.0 utf8\nShape { geometry Box { size 1 } }\n".into(),
            }],
            3,
            Encoding::Utf8,
        );
        assert_eq!(
            full.diagnostics()
                .iter()
                .map(|d| d.code)
                .collect::<Vec<_>>(),
            ["value-count"]
        );
    }

    /// A burst as a client sends it while the server is busy: keystrokes typing a ROUTE at the
    /// end, backspaces, and edits elsewhere, all applied at once.
    #[test]
    fn a_burst_of_changes_applied_at_once_equals_a_fresh_parse() {
        let text = "#VRML V2.0 utf8\nDEF T Transform { children [ Shape { geometry Box { size 1 2 3 } } ] }\nDEF C Coordinate { point [ 0 0 0, 1 1 1 ] }\n";
        let doc = Document::new(text, 1);
        let mut expected = text.to_string();
        let mut changes = Vec::new();
        let mut line = 3;
        let mut col = 0;
        for ch in "ROUTE T.translation_changed TO T.set_translation\n".chars() {
            changes.push(Change {
                range: Some((pos(line, col), pos(line, col))),
                text: ch.to_string(),
            });
            expected.push(ch);
            if ch == '\n' {
                (line, col) = (line + 1, 0);
            } else {
                col += 1;
            }
        }
        // Three backspaces on the last line, then a change on the first statement's line.
        changes.push(Change {
            range: Some((pos(3, 45), pos(3, 48))),
            text: String::new(),
        });
        expected.replace_range(expected.len() - 4..expected.len() - 1, "");
        changes.push(Change {
            range: Some((pos(1, 59), pos(1, 60))),
            text: "9".into(),
        });
        expected.replace_range(16 + 59..16 + 60, "9");
        let next = doc.apply(&changes, 2, Encoding::Utf16);
        assert_eq!(std::str::from_utf8(next.text()).unwrap(), expected);
        assert_eq!(
            next.tree().green(),
            wrl_syntax::parse(expected.as_bytes().to_vec()).green()
        );
        assert_ne!(next.last_outcome(), Some(ReparseOutcome::Full));
    }

    /// The version before last's buffer is patched into the next text; any other buffer is
    /// only reused as memory.
    #[test]
    fn a_spare_buffer_is_patched_only_when_it_holds_the_previous_version() {
        let text = "#VRML V2.0 utf8\nShape { geometry Box { size 1 2 3 } }\n# end\n";
        let type_at = |doc: &Document, line, col, s: &str, version, spare| {
            doc.apply_reusing(
                &[Change {
                    range: Some((pos(line, col), pos(line, col))),
                    text: s.into(),
                }],
                version,
                Encoding::Utf8,
                spare,
            )
        };
        let first = Document::new(text, 1);
        let second = type_at(&first, 2, 5, "x", 2, None);
        let unrelated = Document::new("#VRML V2.0 utf8\nGroup { }\n", 1).into_spare();
        let third = type_at(&second, 0, 5, "y", 3, first.into_spare());
        let fourth = type_at(&third, 1, 0, " ", 4, unrelated);
        let expected = "#VRMLy V2.0 utf8\n Shape { geometry Box { size 1 2 3 } }\n# endx\n";
        assert_eq!(std::str::from_utf8(fourth.text()).unwrap(), expected);
        assert_eq!(
            std::str::from_utf8(third.text()).unwrap(),
            expected.replacen(" Shape", "Shape", 1)
        );
        assert_eq!(
            fourth.tree().green(),
            wrl_syntax::parse(expected.as_bytes().to_vec()).green()
        );
    }

    /// Versions made the way the server makes them: the version before last's buffer is the
    /// spare of the next. Each change is `(line, col, end line, end col, text)`, UTF-8
    /// columns; every version's text is checked against `expected` and a fresh parse.
    fn through_spares(text: &str, edits: &[(u32, u32, u32, u32, &str)], expected: &[&str]) {
        let mut doc = Document::new(text, 1);
        let mut retired: Option<Document> = None;
        for (i, &(l0, c0, l1, c1, s)) in edits.iter().enumerate() {
            let spare = retired.take().and_then(Document::into_spare);
            let next = doc.apply_reusing(
                &[Change {
                    range: Some((pos(l0, c0), pos(l1, c1))),
                    text: s.into(),
                }],
                i as i32 + 2,
                Encoding::Utf8,
                spare,
            );
            assert_eq!(std::str::from_utf8(next.text()).unwrap(), expected[i]);
            assert_eq!(
                next.tree().green(),
                wrl_syntax::parse(expected[i].as_bytes().to_vec()).green()
            );
            retired = Some(std::mem::replace(&mut doc, next));
        }
    }

    #[test]
    fn deletions_at_the_start_through_the_spare_buffers() {
        let text = "#VRML V2.0 utf8\nGroup { }\nShape { }\n";
        through_spares(
            text,
            &[
                (0, 0, 1, 0, ""),
                (0, 0, 0, 2, ""),
                (0, 0, 0, 1, ""),
                (0, 0, 0, 0, "Gr"),
                (0, 0, 0, 4, "DEF G Group"),
            ],
            &[
                "Group { }\nShape { }\n",
                "oup { }\nShape { }\n",
                "up { }\nShape { }\n",
                "Grup { }\nShape { }\n",
                "DEF G Group { }\nShape { }\n",
            ],
        );
    }

    /// Insertions at the start bigger than any headroom: the spare buffers make new room, and
    /// an edit at the end between them is applied apart from the ones at the start.
    #[test]
    fn insertions_at_the_start_beyond_the_headroom() {
        let big = format!("Group {{ children [ {} ] }}\n", "Shape { } ".repeat(1000));
        let mut text = String::from("Shape { }\n");
        let mut edits = Vec::new();
        let mut expected = Vec::new();
        for round in 0..4 {
            text.insert_str(0, &big);
            edits.push((0, 0, 0, 0, big.as_str()));
            expected.push(text.clone());
            let last = text.lines().count() as u32;
            let line = if round % 2 == 0 { "# end\n" } else { "" };
            edits.push((last, 0, last, 0, line));
            text.push_str(line);
            expected.push(text.clone());
        }
        let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
        through_spares("Shape { }\n", &edits, &expected);
    }

    #[test]
    fn utf16_ranges_after_non_ascii_text() {
        let doc = Document::new("#VRML V2.0 utf8\nWorldInfo { title \"é𝄞\" info [ ] }\n", 1);
        // After `"é𝄞"` (UTF-16 columns: é = 1, 𝄞 = 2): replace `info` with `xnfo`.
        let col = "WorldInfo { title \"é𝄞\" ".encode_utf16().count() as u32;
        let next = doc.apply(
            &[Change {
                range: Some((pos(1, col), pos(1, col + 1))),
                text: "x".into(),
            }],
            2,
            Encoding::Utf16,
        );
        assert!(std::str::from_utf8(next.text())
            .unwrap()
            .contains("\" xnfo ["));
        assert_eq!(
            next.diagnostics()
                .iter()
                .map(|d| d.code)
                .collect::<Vec<_>>(),
            ["unknown-field"]
        );
    }
}
