//! The fast scan that turns a `[ ... ]` of numbers into one opaque token.
//!
//! It runs once per byte through a class table and counts words; it does not parse numbers.
//! Anything that is not a number character, a separator or a comment ends the scan with "not
//! a number array", and the lexer goes on with ordinary tokens.

use crate::token::ArrayInfo;

const SEP: u8 = 0; // space, tab, CR, LF, comma
const START: u8 = 1; // can start a number: 0-9 + - .
const REST: u8 = 2; // may appear inside a number only: e E x X a-f A-F
const HASH: u8 = 3;
const CLOSE: u8 = 4;
const OTHER: u8 = 5;

static CLASS: [u8; 256] = {
    let mut t = [OTHER; 256];
    t[b' ' as usize] = SEP;
    t[b'\t' as usize] = SEP;
    t[b'\r' as usize] = SEP;
    t[b'\n' as usize] = SEP;
    t[b',' as usize] = SEP;
    let mut c = b'0';
    while c <= b'9' {
        t[c as usize] = START;
        c += 1;
    }
    t[b'+' as usize] = START;
    t[b'-' as usize] = START;
    t[b'.' as usize] = START;
    let mut c = b'a';
    while c <= b'f' {
        t[c as usize] = REST;
        t[(c - 32) as usize] = REST;
        c += 1;
    }
    t[b'x' as usize] = REST;
    t[b'X' as usize] = REST;
    t[b'#' as usize] = HASH;
    t[b']' as usize] = CLOSE;
    t
};

/// Scans `bytes`, which start with `[`. Returns the token length (through the closing `]`) and
/// what was found, or `None` when the brackets do not hold only numbers.
pub fn scan_number_array(bytes: &[u8]) -> Option<(usize, ArrayInfo)> {
    debug_assert_eq!(bytes.first(), Some(&b'['));
    let mut count: u32 = 0;
    let mut has_fraction = false;
    let mut has_comment = false;
    let mut in_word = false;
    let mut word_is_hex = false;
    let mut i = 1;
    let n = bytes.len();
    while i < n {
        let b = bytes[i];
        match CLASS[b as usize] {
            SEP => in_word = false,
            START => {
                if !in_word {
                    in_word = true;
                    count += 1;
                    word_is_hex = false;
                    if b == b'.' {
                        has_fraction = true;
                    }
                } else if b == b'.' {
                    has_fraction = true;
                }
            }
            REST => {
                if !in_word {
                    return None;
                }
                if b == b'x' || b == b'X' {
                    word_is_hex = true;
                } else if !word_is_hex && (b == b'e' || b == b'E') {
                    has_fraction = true;
                }
            }
            HASH => {
                in_word = false;
                has_comment = true;
                while i < n && bytes[i] != b'\n' && bytes[i] != b'\r' {
                    i += 1;
                }
                continue;
            }
            CLOSE => return Some((i + 1, ArrayInfo { count, has_fraction, has_comment })),
            _ => return None,
        }
        i += 1;
    }
    None
}

/// Counts the numbers in a piece of array content that holds no comment and no bracket.
/// Returns `None` when the piece holds anything but number characters and separators.
pub fn scan_words(bytes: &[u8]) -> Option<(u32, bool)> {
    let mut count = 0;
    let mut has_fraction = false;
    let mut in_word = false;
    let mut word_is_hex = false;
    for &b in bytes {
        match CLASS[b as usize] {
            SEP => in_word = false,
            START => {
                if !in_word {
                    in_word = true;
                    count += 1;
                    word_is_hex = false;
                }
                has_fraction |= b == b'.';
            }
            REST if in_word => {
                if b == b'x' || b == b'X' {
                    word_is_hex = true;
                } else {
                    has_fraction |= !word_is_hex && (b == b'e' || b == b'E');
                }
            }
            _ => return None,
        }
    }
    Some((count, has_fraction))
}

/// Whether `b` can be part of a number word in an array.
pub fn is_number_byte(b: u8) -> bool {
    matches!(CLASS[b as usize], START | REST)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(s: &str) -> Option<(usize, u32, bool)> {
        scan_number_array(s.as_bytes()).map(|(len, info)| (len, info.count, info.has_fraction))
    }

    #[test]
    fn counts_numbers_with_commas_and_comments() {
        assert_eq!(scan("[1 2, 3,4 # five\n 6] x"), Some((20, 5, false)));
        assert_eq!(scan("[]"), Some((2, 0, false)));
        assert_eq!(scan("[ 0.5 -1e3 .5 ]"), Some((15, 3, true)));
        assert_eq!(scan("[0xFF 0x10]"), Some((11, 2, false)));
        assert_eq!(scan("[ 1e-3 ]"), Some((8, 1, true)));
    }

    #[test]
    fn rejects_non_numeric_content() {
        assert_eq!(scan("[ \"a\" ]"), None);
        assert_eq!(scan("[ Shape {} ]"), None);
        assert_eq!(scan("[ DEF A B {} ]"), None);
        assert_eq!(scan("[ 1 2"), None);
        assert_eq!(scan("[ 1 # ]"), None, "a ] inside a comment does not close");
        assert_eq!(scan("[ abc ]"), None, "hex letters cannot start a number");
    }
}
