//! Parses arbitrary bytes: the tree must print back to exactly the input, its tokens must
//! tile the input, and every error range must lie inside the text.
#![no_main]

use libfuzzer_sys::fuzz_target;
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

fuzz_target!(|data: &[u8]| {
    let tree = parse(data.to_vec());
    assert!(tree.print() == data, "printed tree differs from the input");
    let mut at = 0;
    check_tiling(tree.root(), &mut at);
    assert_eq!(at as usize, data.len(), "tokens do not cover the input");
    let mut last_start = 0;
    for e in tree.errors() {
        assert!(e.start <= e.end && e.end as usize <= data.len(), "error range {}..{} outside 0..{}", e.start, e.end, data.len());
        assert!(e.start >= last_start, "errors out of text order");
        last_start = e.start;
        assert!(!e.message.is_empty());
    }
});
