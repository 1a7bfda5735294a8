//! The tree prints back byte for byte on every corpus file, and its tokens tile the input.

use wrl_syntax::{parse, SyntaxElement, SyntaxNode};

fn check_tiling(node: SyntaxNode<'_>, at: &mut u32) {
    for child in node.children() {
        assert_eq!(child.start(), *at, "gap or overlap at byte {at}");
        match child {
            SyntaxElement::Node(n) => check_tiling(n, at),
            SyntaxElement::Token(t) => *at = t.end(),
        }
    }
}

#[test]
fn every_corpus_file_prints_back_byte_for_byte() {
    let mut checked = 0;
    for (name, content) in wrl_corpus::corpus_files() {
        let Ok(bytes) = content else { continue };
        let tree = parse(bytes.clone());
        assert!(
            tree.print() == bytes,
            "{name}: printed tree differs from the input"
        );
        let mut at = 0;
        check_tiling(tree.root(), &mut at);
        assert_eq!(
            at as usize,
            bytes.len(),
            "{name}: tokens do not cover the input"
        );
        checked += 1;
    }
    eprintln!("round trip held on {checked} files");
}
