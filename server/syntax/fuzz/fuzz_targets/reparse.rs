//! Splits the input into a text and an edit, reparses incrementally and compares with a full
//! parse of the new text: the green trees must be equal and the new tree must print the new
//! text.
//!
//! Layout: `text ++ insert ++ [start_lo, start_hi, removed, insert_len]`. The edit replaces
//! `text[start..start + removed]` (clamped) with `insert`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use wrl_syntax::{parse, reparse, Edit};

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let (body, ctl) = data.split_at(data.len() - 4);
    let insert_len = (ctl[3] as usize).min(body.len());
    let (text, insert) = body.split_at(body.len() - insert_len);
    let start = u16::from_le_bytes([ctl[0], ctl[1]]) as usize % (text.len() + 1);
    let end = (start + ctl[2] as usize).min(text.len());

    let old = parse(text.to_vec());
    let (edit, new_text) = Edit::apply(text, start, end, insert);
    let (tree, outcome) = reparse(&old, &edit, new_text.clone().into());
    let full = parse(new_text.clone());
    assert!(tree.print() == new_text, "reparse ({outcome:?}) does not print the new text");
    assert!(tree.green() == full.green(), "reparse ({outcome:?}) differs from a full parse");
});
