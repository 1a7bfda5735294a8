//! One version of an open document: its lines, its syntax tree, and what is computed from
//! them on demand (the name index, the diagnostics), each at most once per version.
//!
//! A `Document` never changes; [`Document::apply`] makes the next version, re-parsing only
//! the region an edit touched (`wrl_syntax::reparse`).

use std::sync::{Arc, OnceLock};

use wrl_scene::decode::Decoded;
use wrl_scene::encode::{EncodeOptions, Encoded};
use wrl_scene::stats::SceneStats;
use wrl_scene::Diagnostic;
use wrl_syntax::{Edit, ReparseOutcome, Tree};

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
    /// Shared by all versions of the document: what the checks learnt about unchanged lists.
    check_cache: Arc<wrl_scene::CheckCache>,
}

impl Document {
    pub fn new(text: &str, version: i32) -> Document {
        Document::from_string(text.to_string(), version)
    }

    /// A document that takes over the client's text without copying it.
    pub fn from_string(text: String, version: i32) -> Document {
        let lines = LineMap::new(&text);
        let tree = wrl_syntax::parse(text.into_bytes());
        Document::from_parts(version, lines, tree, None, Arc::default())
    }

    /// This version's text allocation, when no other version shares it: given to
    /// [`Document::apply_reusing`], it saves the next version a fresh allocation (for a big
    /// file, the page faults of a fresh allocation cost more than copying the text).
    pub fn into_text_buffer(self) -> Option<Vec<u8>> {
        self.tree.into_text_buffer()
    }

    fn from_parts(
        version: i32,
        lines: LineMap,
        tree: Tree,
        outcome: Option<ReparseOutcome>,
        check_cache: Arc<wrl_scene::CheckCache>,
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
            check_cache,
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
        self.index.get_or_init(|| Index::build(&self.tree))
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
                    &self.check_cache,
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
            .get_or_init(|| wrl_scene::encode::scene_diagonal(&self.tree));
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

    /// The next version: `changes` applied one after the other, each re-parsed incrementally.
    pub fn apply(&self, changes: &[Change], version: i32, enc: Encoding) -> Document {
        self.apply_reusing(changes, version, enc, None)
    }

    /// [`Document::apply`], writing the new text into `spare` when given (see
    /// [`Document::into_text_buffer`]).
    pub fn apply_reusing(
        &self,
        changes: &[Change],
        version: i32,
        enc: Encoding,
        mut spare: Option<Vec<u8>>,
    ) -> Document {
        let mut lines = self.lines.clone();
        let mut tree = self.tree.clone();
        let mut outcome = None;
        for change in changes {
            let Some((from, to)) = change.range else {
                lines = LineMap::new(&change.text);
                tree = wrl_syntax::parse(change.text.as_bytes());
                outcome = Some(ReparseOutcome::Full);
                continue;
            };
            let start = lines.offset(from, enc);
            let end = lines.offset(to, enc).max(start);
            lines.replace(start, end, &change.text);
            // From the contiguous old text (faster than gathering the rope's chunks).
            let (edit, text) = Edit::apply_into(
                tree.text(),
                start,
                end,
                change.text.as_bytes(),
                spare.take().unwrap_or_default(),
            );
            let (next, how) = wrl_syntax::reparse(&tree, &edit, text);
            if matches!(how, ReparseOutcome::ArrayWords | ReparseOutcome::Array) {
                // An edit inside one list: its summary is patched instead of read again.
                self.check_cache.carry_over(&tree, &edit, &next);
            }
            // An intermediate version of this batch is used by no one: its buffer is spare.
            spare = std::mem::replace(&mut tree, next).into_text_buffer();
            outcome = Some(how);
        }
        Document::from_parts(version, lines, tree, outcome, self.check_cache.clone())
    }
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
        assert!(matches!(
            next.last_outcome(),
            Some(ReparseOutcome::ArrayWords | ReparseOutcome::Array)
        ));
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
