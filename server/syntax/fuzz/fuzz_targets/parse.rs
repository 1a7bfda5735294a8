//! Parses arbitrary bytes: the tree must print back to exactly the input, its tokens must
//! tile the input, and every error range must lie inside the text.
#![no_main]

use libfuzzer_sys::fuzz_target;
use wrl_syntax::parse;

fuzz_target!(|data: &[u8]| {
    let tree = parse(data.to_vec());
    assert!(tree.print() == data, "printed tree differs from the input");
    if let Err(e) = tree.check_tiling() {
        panic!("{e}");
    }
    let mut last_start = 0;
    for e in tree.errors() {
        assert!(e.start <= e.end && e.end as usize <= data.len(), "error range {}..{} outside 0..{}", e.start, e.end, data.len());
        assert!(e.start >= last_start, "errors out of text order");
        last_start = e.start;
        assert!(!e.message.is_empty());
    }
});
