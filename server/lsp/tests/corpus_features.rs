//! Every feature on every corpus file: nothing panics, folds and symbols lie inside the text,
//! every number-array fold has a summary counted from its token, and an edit applied through
//! the document store gives the same tree as parsing the edited text whole.

use wrl_lsp::lines::{Encoding, LinePos};
use wrl_lsp::{
    completion, folding, hover, links, navigation, selection, semantic_tokens, symbols, Change,
    Document,
};

fn check_symbols(syms: &[symbols::Symbol], len: u32) {
    for s in syms {
        assert!(!s.name.is_empty());
        assert!(
            s.range.0 <= s.selection.0 && s.selection.1 <= s.range.1 && s.range.1 <= len,
            "{s:?}"
        );
        check_symbols(&s.children, len);
    }
}

/// Semantic tokens are names and keywords, in order, and a range gives the full result's
/// tokens inside it; links are inside their strings with targets that parse as URIs;
/// selection ranges nest.
fn check_tokens_links_and_selections(name: &str, doc: &Document, text: &str) {
    let len = text.len() as u32;
    let toks = semantic_tokens::tokens(doc, None);
    for w in toks.windows(2) {
        assert!(w[0].end <= w[1].start, "{name}: {w:?}");
    }
    for t in &toks {
        let word = &text.as_bytes()[t.start as usize..t.end as usize];
        assert!(
            !word.is_empty() && wrl_syntax::is_ident_first(word[0]),
            "{name}: {:?} at {}",
            String::from_utf8_lossy(word),
            t.start
        );
    }
    let third = (len / 3, 2 * len / 3);
    let ranged = semantic_tokens::tokens(doc, Some(third));
    let inside: Vec<_> = toks
        .iter()
        .filter(|t| t.start < third.1 && third.0 < t.end)
        .copied()
        .collect();
    assert_eq!(ranged, inside, "{name}");
    for l in links::links(doc, "file:///corpus/scenes/a.wrl") {
        assert!(l.start <= l.end && l.end < len, "{name}: {l:?}");
        assert_eq!(text.as_bytes()[l.start as usize - 1], b'"', "{name}: {l:?}");
        assert!(
            l.target.parse::<tower_lsp_server::ls_types::Uri>().is_ok(),
            "{name}: {l:?}"
        );
    }
    let step = (text.len() / 20).max(1);
    for at in (0..text.len()).step_by(step) {
        let ranges = selection::selection_ranges(doc, at as u32);
        assert_eq!(ranges.last(), Some(&(0, len)), "{name} at {at}");
        for w in ranges.windows(2) {
            assert!(
                w[1].0 <= w[0].0 && w[0].1 <= w[1].1 && w[0] != w[1],
                "{name} at {at}: {ranges:?}"
            );
        }
    }
}

#[test]
fn features_on_every_corpus_file() {
    let files = wrl_corpus::corpus_files();
    let mut summaries = 0usize;
    for (name, bytes) in files {
        let Ok(bytes) = bytes else { continue };
        // The client sends UTF-8: files in other encodings arrive converted.
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let doc = Document::new(&text, 1);
        let len = text.len() as u32;
        for f in folding::folding_ranges(&doc) {
            assert!(f.start <= f.end && f.end <= len, "{name}: {f:?}");
            if f.kind == folding::FoldKind::Array {
                let t = f.collapsed_text.as_deref().unwrap_or_default();
                assert!(t.starts_with('⟨') && t.ends_with('⟩'), "{name}: {t}");
                assert_eq!(text.as_bytes()[f.start as usize], b'[', "{name}");
                summaries += 1;
            }
        }
        check_symbols(&symbols::document_symbols(&doc), len);
        check_tokens_links_and_selections(&name, &doc, &text);
        // Features at up to 300 places spread over the file.
        let step = (text.len() / 300).max(1);
        for at in (0..text.len()).step_by(step) {
            let at = at as u32;
            if let Some(h) = hover::hover(&doc, at) {
                assert!(
                    h.range.0 <= at + 1 && at <= h.range.1 + 1 && !h.markdown.is_empty(),
                    "{name} at {at}: {h:?}"
                );
            }
            let c = completion::completions(&doc, at);
            assert!(
                c.replace.0 <= c.replace.1 && c.replace.1 <= len,
                "{name} at {at}"
            );
            if let Some(def) = navigation::definition(&doc, at) {
                assert!(def.1 <= len);
                assert!(!navigation::references(&doc, at, true).is_empty());
            }
        }
        // One edit in the middle of the file, through the store, equals a fresh parse.
        let mid = doc.lines().line_count() as u32 / 2;
        let change = Change {
            range: Some((LinePos { line: mid, col: 0 }, LinePos { line: mid, col: 0 })),
            text: "x ".into(),
        };
        let next = doc.apply(&[change], 2, Encoding::Utf16);
        let fresh = wrl_syntax::parse(next.text().to_vec());
        assert_eq!(
            next.tree().green(),
            fresh.green(),
            "{name}: incremental and full parse differ"
        );
        assert_eq!(
            &*next.diagnostics(),
            &wrl_scene::check(&fresh)[..],
            "{name}"
        );
    }
    if wrl_corpus::corpus_dir().is_some() {
        assert!(
            summaries > 1000,
            "the corpus has thousands of number arrays, found {summaries}"
        );
    }
}
