//! The cached check a language server runs on every version of a document reports exactly
//! what a fresh `wrl_scene::check` reports, through chains of random edits aimed at the index
//! lists (where the cache keeps its summaries) and elsewhere.

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use wrl_scene::names::Index;
use wrl_scene::{check, check_cached, CheckCache};
use wrl_syntax::{reparse, Edit};

/// Corpus files with index lists, small enough for many checks in a debug build, and a
/// generated scene whose lists span many of the cache's 32 KB chunks.
fn files_with_index_lists() -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = wrl_corpus::corpus_files()
        .into_iter()
        .filter_map(|(name, content)| content.ok().map(|c| (name, c)))
        .filter(|(_, c)| c.len() < 80_000 && c.windows(5).any(|w| w == b"Index"))
        .collect();
    if !files.is_empty() {
        let big = (
            "generated ifs_scene".to_string(),
            wrl_scenegen::ifs_scene(400_000, 3),
        );
        files.extend(std::iter::repeat_n(big, files.len() / 4 + 1));
    }
    files
}

/// A document's versions through an edit chain, each checked with the kept check and index
/// against fresh ones.
struct EditChain<'n> {
    name: &'n str,
    cache: CheckCache,
    tree: wrl_syntax::Tree,
}

impl<'n> EditChain<'n> {
    /// `small_nodes`: the cache keeps the checks of nodes from 64 bytes long inside
    /// statements, so that small files exercise them (2 KB otherwise).
    fn open(name: &'n str, text: &[u8], small_nodes: bool) -> Result<EditChain<'n>, TestCaseError> {
        let chain = EditChain {
            name,
            cache: if small_nodes {
                CheckCache::keeping(64, 2)
            } else {
                CheckCache::default()
            },
            tree: wrl_syntax::parse(text.to_vec()),
        };
        prop_assert_eq!(
            check_cached(&chain.tree, &chain.cache),
            check(&chain.tree),
            "{} as read",
            name
        );
        Ok(chain)
    }

    /// Replaces `start..end` (clamped to the text) with `piece`, then compares.
    fn edit(&mut self, start: usize, end: usize, piece: &str) -> Result<(), TestCaseError> {
        let t = self.tree.text();
        let end = end.min(t.len());
        let (e, new_text) = Edit::apply(t, start, end, piece.as_bytes());
        let (next, _) = reparse(&self.tree, &e, new_text);
        // As the language server does, whatever the reparse had to redo.
        self.cache.carry_over(&self.tree, &e, &next);
        self.tree = next;
        let (tree, cache, name) = (&self.tree, &self.cache, self.name);
        prop_assert_eq!(
            check_cached(tree, cache),
            check(tree),
            "{} after {:?}",
            name,
            e
        );
        prop_assert_eq!(
            format!("{:?}", cache.index(tree)),
            format!("{:?}", Index::build(tree)),
            "the kept scene index of {} after {:?}",
            name,
            e
        );
        Ok(())
    }
}

/// The offset just after an occurrence of `mark` in `text` picked by `at`, or any offset when
/// `mark` does not occur.
fn after_mark(text: &[u8], mark: &[u8], at: prop::sample::Index) -> usize {
    let starts: Vec<usize> = text
        .windows(mark.len())
        .enumerate()
        .filter(|(_, w)| *w == mark)
        .map(|(i, _)| i + mark.len())
        .collect();
    if starts.is_empty() {
        at.index(text.len() + 1)
    } else {
        starts[at.index(starts.len())]
    }
}

/// Edits that change what the index checks see: new or removed indices, face breaks, huge and
/// negative indices, non-integers, and text outside the lists.
const PIECES: [&str; 12] = [
    "",
    "7",
    " -1 ",
    " 0 0 ",
    "99999 ",
    "-5 ",
    "1.5 ",
    " ",
    "\n",
    "# c\n",
    "]",
    "Coordinate { point [ 0 0 0 ] }",
];

#[test]
fn cached_check_equals_fresh_check_through_edit_chains() {
    let files = files_with_index_lists();
    assert!(
        !files.is_empty() || std::env::var_os("CI").is_none(),
        "no corpus files with index lists"
    );
    if files.is_empty() {
        return;
    }
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 200,
        ..ProptestConfig::default()
    });
    let edit = (
        any::<prop::sample::Index>(),
        any::<bool>(),
        0usize..3,
        0..PIECES.len(),
    );
    let strategy = (
        0..files.len(),
        any::<bool>(),
        prop::collection::vec(edit, 1..6),
    );
    runner
        .run(&strategy, |(file, small_nodes, edits)| {
            let (name, text) = &files[file];
            let mut chain = EditChain::open(name, text, small_nodes)?;
            for (at, near_index, del, piece) in edits {
                let t = chain.tree.text();
                // Half the edits land just after an "Index [", inside a list the cache holds.
                let start = if near_index {
                    after_mark(t, b"Index [", at)
                } else {
                    at.index(t.len() + 1)
                };
                chain.edit(start, start + del, PIECES[piece])?;
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn the_cache_keeps_only_the_lists_of_live_versions() {
    let text = b"#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 -1 ] } }\n".to_vec();
    let cache = CheckCache::default();
    let tree = wrl_syntax::parse(text.clone());
    assert!(check_cached(&tree, &cache).is_empty());
    assert_eq!(format!("{cache:?}"), "CheckCache(1 index lists)");
    // An index out of range is found through the cache too, with its position.
    let at = text.windows(5).position(|w| w == b"0 1 2").unwrap() + 4;
    let (e, new_text) = Edit::apply(&text, at, at + 1, b"3");
    let next = reparse(&tree, &e, new_text).0;
    // While the old version lives, its list may be wanted again (an edit inside it).
    drop(tree);
    let tree = next;
    let d = check_cached(&tree, &cache);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!((d[0].code, d[0].start as usize), ("index-range", at));
    assert_eq!(
        format!("{cache:?}"),
        "CheckCache(1 index lists)",
        "the old version's list went with it"
    );
}

/// Corpus files of many top-level statements with DEFs and USEs (where a kept statement check
/// must notice that a name it reads changed), small enough for a debug build.
fn files_with_names() -> Vec<(String, Vec<u8>)> {
    wrl_corpus::corpus_files()
        .into_iter()
        .filter_map(|(name, content)| content.ok().map(|c| (name, c)))
        .filter(|(_, c)| {
            c.len() < 60_000
                && c.windows(4).any(|w| w == b"DEF ")
                && c.windows(4).any(|w| w == b"USE ")
        })
        .collect()
}

/// Edits that change what names mean: DEFs, USEs, PROTOs and their instances, ROUTEs, node
/// types, and a header that changes the dialect.
const NAME_PIECES: [&str; 17] = [
    "field SFInt32 n 0 ",
    "exposedField SFVec3f translation 0 0 0 ",
    "PROTO Thing [ exposedField SFVec3f translation 0 0 0 ] { Transform { translation IS translation } } Thing { } ",
    "",
    "DEF ",
    "USE ",
    "x",
    " ",
    "DEF A Transform { } ",
    "USE A ",
    "PROTO Shape [ field SFNode x NULL ] { Group { } } ",
    "Shape { } ",
    "ROUTE A.translation TO A.set_translation ",
    "EXTERNPROTO Box [ ] \"b.wrl\" ",
    "{",
    "}",
    "#X3D V3.0 utf8\n",
];

#[test]
fn cached_check_follows_names_through_edit_chains() {
    let files = files_with_names();
    assert!(
        !files.is_empty() || std::env::var_os("CI").is_none(),
        "no corpus files with DEF and USE"
    );
    if files.is_empty() {
        return;
    }
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 300,
        ..ProptestConfig::default()
    });
    // Where: just after a random DEF, USE, line break or PROTO, or a random byte; how much to
    // delete; what to insert.
    let edit = (
        any::<prop::sample::Index>(),
        0usize..4,
        0usize..6,
        0..NAME_PIECES.len(),
    );
    let strategy = (
        0..files.len(),
        any::<bool>(),
        prop::collection::vec(edit, 1..8),
    );
    runner
        .run(&strategy, |(file, small_nodes, edits)| {
            let (name, text) = &files[file];
            let mut chain = EditChain::open(name, text, small_nodes)?;
            for (at, place, del, piece) in edits {
                let t = chain.tree.text();
                // After a DEF, a USE, a line break or a PROTO, or anywhere.
                let marks: &[&[u8]] = &[b"DEF ", b"USE ", b"\n", b"PROTO "];
                let start = match marks.get(place) {
                    Some(mark) => after_mark(t, mark, at),
                    None => at.index(t.len() + 1),
                };
                chain.edit(start, start + del, NAME_PIECES[piece])?;
            }
            Ok(())
        })
        .unwrap();
}

/// `text`, then `text` with `from` replaced by `to`, checked through one cache that keeps the
/// check of every node (so that the node after the edit is replayed if its key allows it),
/// against fresh checks; returns the codes of the second check.
fn edited(text: &str, from: &str, to: &str) -> Vec<&'static str> {
    edited_in_turn(text, &[(from, to)])
}

/// [`edited`] with several edits, one version each, the kept check and index of each version
/// compared with fresh ones.
fn edited_in_turn(text: &str, edits: &[(&str, &str)]) -> Vec<&'static str> {
    let mut chain = EditChain {
        name: "inline scene",
        cache: CheckCache::keeping(1, 2),
        tree: wrl_syntax::parse(text.as_bytes().to_vec()),
    };
    assert_eq!(check_cached(&chain.tree, &chain.cache), check(&chain.tree));
    for (from, to) in edits {
        let now = std::str::from_utf8(chain.tree.text()).unwrap();
        let at = now.find(from).expect("the text to replace");
        chain.edit(at, at + from.len(), to).unwrap();
    }
    check(&chain.tree).into_iter().map(|d| d.code).collect()
}

#[test]
fn a_statement_walked_with_kept_nodes_still_sees_the_protos_they_name() {
    // The first edit walks the Group again with its first branch replayed; the second
    // changes the interface that branch's instance names fields of.
    let text = "#VRML V2.0 utf8\nEXTERNPROTO P [ exposedField SFFloat a exposedField SFFloat b ] \"p.wrl\"\nGroup { children [\n  Transform { children P { b 1 } }\n  Transform { translation 0 0 0 }\n] }\n";
    edited_in_turn(
        text,
        &[
            ("translation 0 0 0", "translation 0 1 0"),
            (
                "exposedField SFFloat a",
                "exposedField SFFloat c exposedField SFFloat a",
            ),
        ],
    );
}

/// One statement whose second branch USEs what its first DEFs: the branch is unchanged by
/// an edit in the first, but what its USE names is not.
const ONE_STATEMENT: &str = "#VRML V2.0 utf8\nGroup { children [\n  DEF A Transform { children Shape { geometry Box { } } }\n  Transform { children [ Shape { geometry Sphere { } } USE A ] }\n] }\n";

#[test]
fn a_kept_node_sees_a_def_before_it_in_its_statement_renamed() {
    assert_eq!(
        edited(ONE_STATEMENT, "DEF A", "DEF B"),
        vec!["use-undefined"]
    );
}

#[test]
fn a_kept_node_sees_a_def_before_it_in_its_statement_change_type() {
    let codes = edited(
        ONE_STATEMENT,
        "DEF A Transform { children Shape { geometry Box { } } }",
        "DEF A Material { }",
    );
    // The Material itself cannot stand in children either; the USE of it in the second
    // branch is the one a kept check of that branch would miss.
    assert_eq!(codes, vec!["node-context", "node-context"]);
}

#[test]
fn a_kept_node_sees_the_nodes_between_a_use_and_the_def_around_it() {
    // USE A inside A is a cycle through built-in nodes, and none through a PROTO instance,
    // which may do anything with the nodes given to it.
    let text = "#VRML V2.0 utf8\nPROTO P [ field MFNode children [ ] ] { Group { children IS children } }\nGroup { children [\n  DEF A Transform { children [\n    Shape { }\n    Group { children [ Transform { children [ USE A ] } ] }\n  ] }\n] }\n";
    let codes: Vec<_> = check(&wrl_syntax::parse(text.as_bytes().to_vec()))
        .into_iter()
        .map(|d| d.code)
        .collect();
    assert_eq!(codes, vec!["use-cycle"]);
    assert_eq!(edited(text, "    Group", "    P"), Vec::<&str>::new());
}
