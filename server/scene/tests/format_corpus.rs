//! Formatting every corpus file without syntax errors changes whitespace only: the formatted
//! file has the same tokens (strings byte for byte, number lists number for number), checks
//! the same, and formatting it again changes nothing. With re-wrapping too.

use wrl_scene::edit::apply_edits;
use wrl_scene::format::{format_edits, FormatOptions};
use wrl_syntax::{SyntaxElement, SyntaxNode, TokenKind};

/// The significant tokens of a text as strings; a number list is its numbers.
fn tokens(text: &[u8]) -> Vec<String> {
    fn walk(n: SyntaxNode<'_>, out: &mut Vec<String>) {
        for c in n.children() {
            match c {
                SyntaxElement::Node(n) => walk(n, out),
                SyntaxElement::Token(t) if t.kind() == TokenKind::NumArray => out.extend(
                    wrl_syntax::numbers::words(t.text())
                        .map(|(_, w)| String::from_utf8_lossy(w).into_owned()),
                ),
                SyntaxElement::Token(t)
                    if !t.kind().is_trivia()
                        && !matches!(t.kind(), TokenKind::LBracket | TokenKind::RBracket) =>
                {
                    out.push(String::from_utf8_lossy(t.text()).into_owned())
                }
                _ => {}
            }
        }
    }
    let tree = wrl_syntax::parse(text);
    let mut out = Vec::new();
    walk(tree.root(), &mut out);
    out
}

#[test]
fn formatting_the_corpus_changes_whitespace_only() {
    let files = wrl_corpus::corpus_files();
    assert!(
        !files.is_empty() || std::env::var_os("CI").is_none(),
        "no corpus"
    );
    let mut formatted = 0;
    for (name, content) in files {
        let Ok(text) = content else { continue };
        let tree = wrl_syntax::parse(text.clone());
        if !tree.errors().is_empty() {
            assert!(
                format_edits(&tree, None, &FormatOptions::default()).is_err(),
                "{name}: formatted despite syntax errors"
            );
            continue;
        }
        for options in [
            FormatOptions::default(),
            FormatOptions {
                indent: "\t".into(),
                wrap_arrays: true,
                width: 80,
            },
        ] {
            let once = apply_edits(&text, &format_edits(&tree, None, &options).unwrap());
            assert_eq!(
                tokens(&once),
                tokens(&text),
                "{name}: tokens changed ({options:?})"
            );
            let again = wrl_syntax::parse(once.clone());
            assert!(
                again.errors().is_empty(),
                "{name}: formatting made a syntax error"
            );
            let codes = |t: &wrl_syntax::Tree| {
                wrl_scene::check(t)
                    .into_iter()
                    .map(|d| d.code)
                    .collect::<Vec<_>>()
            };
            assert_eq!(
                codes(&again),
                codes(&tree),
                "{name}: the check differs after formatting"
            );
            let twice = apply_edits(&once, &format_edits(&again, None, &options).unwrap());
            if twice != once {
                let at = once
                    .iter()
                    .zip(&twice)
                    .position(|(a, b)| a != b)
                    .unwrap_or(once.len().min(twice.len()));
                let show = |t: &[u8]| {
                    String::from_utf8_lossy(&t[at.saturating_sub(200)..(at + 200).min(t.len())])
                        .into_owned()
                };
                panic!("{name}: formatting twice differs from once ({options:?}) at byte {at}:\n--- once\n{}\n--- twice\n{}", show(&once), show(&twice));
            }
        }
        formatted += 1;
    }
    println!("{formatted} corpus files formatted");
}
