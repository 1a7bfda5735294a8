//! Inputs shared by the parse benchmarks and the peak-memory example: the generated 50 MB
//! IndexedFaceSet scene, the largest corpus files, and the one-character edits.
#![allow(dead_code)]

/// Size of the generated benchmark scene.
pub const IFS_BYTES: usize = 50_000_000;
/// Seed of the generated benchmark scene.
pub const IFS_SEED: u64 = 1;

/// The generated ~50 MB scene of big IndexedFaceSets.
pub fn ifs_scene() -> Vec<u8> {
    wrl_scenegen::ifs_scene(IFS_BYTES, IFS_SEED)
}

pub use wrl_corpus::largest_corpus_files;

fn find(hay: &[u8], needle: &[u8], from: usize) -> Option<usize> {
    hay[from..]
        .windows(needle.len())
        .position(|w| w == needle)
        .map(|i| i + from)
}

/// A one-character edit: replace `text[at]` with `with` (or delete it when `with` is empty).
#[derive(Clone, Copy, Debug)]
pub struct OneChar {
    pub at: usize,
    pub with: &'static [u8],
}

/// A digit in the middle of the sphere's `coordIndex` array (a ~2 MB number-array token).
pub fn digit_in_big_array(text: &[u8]) -> OneChar {
    let ball = find(text, b"DEF Ball", 0).expect("the Ball shape");
    let open = find(text, b"coordIndex [", ball).expect("its coordIndex") + b"coordIndex ".len();
    let close = find(text, b"]", open).expect("the end of the array");
    let mut at = open + (close - open) / 2;
    while !(b'1'..=b'8').contains(&text[at]) {
        at += 1;
    }
    const NEXT: [&[u8]; 10] = [b"1", b"2", b"3", b"4", b"5", b"6", b"7", b"8", b"9", b"0"];
    OneChar {
        at,
        with: NEXT[(text[at] - b'0') as usize],
    }
}

/// The first digit of the sphere Material's `diffuseColor` (a small node body).
pub fn digit_in_material(text: &[u8]) -> OneChar {
    let ball = find(text, b"DEF Ball", 0).expect("the Ball shape");
    let at = find(text, b"diffuseColor 0.3", ball).expect("the Ball material")
        + b"diffuseColor 0.".len();
    OneChar { at, with: b"4" }
}

/// Deletes the `{` of the sphere's `Material {`: the structure changes, every enclosing
/// region stops balancing, and reparse falls back to a full parse.
pub fn brace_of_material(text: &[u8]) -> OneChar {
    let ball = find(text, b"DEF Ball", 0).expect("the Ball shape");
    let at = find(text, b"material Material {", ball).expect("the Ball material")
        + b"material Material ".len();
    assert_eq!(text[at], b'{');
    OneChar { at, with: b"" }
}
