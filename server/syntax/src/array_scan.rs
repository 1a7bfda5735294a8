//! The fast scan that turns a `[ ... ]` of numbers into one opaque token.
//!
//! It runs once per byte through a class table and counts words; it does not convert numbers.
//! Anything that is not a number character, a separator or a comment ends the scan with "not
//! a number array", and the lexer goes on with ordinary tokens. Words made of number
//! characters that still are not numbers (`1.5f`, `1.2.3`, `--1`) set `has_bad`, so a checker
//! knows to parse the array and point at them.

use crate::token::ArrayInfo;

const SEP: u8 = 0; // space, tab, CR, LF, comma
const DIGIT: u8 = 1;
const SIGN: u8 = 2;
const DOT: u8 = 3;
const EXP: u8 = 4; // e E: an exponent, or a hex digit
const HEX: u8 = 5; // a-d f A-D F: hex digits only
const X: u8 = 6; // x X after a leading 0
const HASH: u8 = 7;
const CLOSE: u8 = 8;
const OTHER: u8 = 9;

static CLASS: [u8; 256] = {
    let mut t = [OTHER; 256];
    t[b' ' as usize] = SEP;
    t[b'\t' as usize] = SEP;
    t[b'\r' as usize] = SEP;
    t[b'\n' as usize] = SEP;
    t[b',' as usize] = SEP;
    let mut c = b'0';
    while c <= b'9' {
        t[c as usize] = DIGIT;
        c += 1;
    }
    t[b'+' as usize] = SIGN;
    t[b'-' as usize] = SIGN;
    t[b'.' as usize] = DOT;
    let mut c = b'a';
    while c <= b'f' {
        t[c as usize] = HEX;
        t[(c - 32) as usize] = HEX;
        c += 1;
    }
    t[b'e' as usize] = EXP;
    t[b'E' as usize] = EXP;
    t[b'x' as usize] = X;
    t[b'X' as usize] = X;
    t[b'#' as usize] = HASH;
    t[b']' as usize] = CLOSE;
    t
};

/// The state of the word being scanned.
#[derive(Default)]
struct Word {
    in_word: bool,
    digits: u32,
    dot: bool,
    exp: bool,
    hex: bool,
    /// The previous byte of the word (to check signs after exponents and `0x`).
    prev: u8,
}

#[derive(Default)]
struct Counts {
    count: u32,
    has_fraction: bool,
    has_bad: bool,
}

impl Counts {
    /// Feeds one byte of class `class`; returns false when the byte cannot be in an array.
    #[inline(always)]
    fn byte(&mut self, w: &mut Word, b: u8, class: u8) -> bool {
        match class {
            DIGIT => {
                if !w.in_word {
                    self.start(w);
                }
                w.digits += 1;
            }
            SEP => self.end(w),
            SIGN => {
                if !w.in_word {
                    self.start(w);
                } else if !(w.exp && matches!(w.prev, b'e' | b'E')) {
                    self.has_bad = true;
                }
            }
            DOT => {
                if !w.in_word {
                    self.start(w);
                }
                if w.dot || w.exp || w.hex {
                    self.has_bad = true;
                }
                w.dot = true;
                self.has_fraction = true;
            }
            EXP => {
                if !w.in_word {
                    return false;
                }
                if !w.hex {
                    if w.exp || w.digits == 0 {
                        self.has_bad = true;
                    }
                    w.exp = true;
                    w.digits = 0;
                    self.has_fraction = true;
                } else {
                    w.digits += 1;
                }
            }
            HEX => {
                if !w.in_word {
                    return false;
                }
                if !w.hex {
                    self.has_bad = true;
                }
                w.digits += 1;
            }
            X => {
                if !w.in_word {
                    return false;
                }
                if w.prev != b'0' || w.digits != 1 || w.dot || w.hex {
                    self.has_bad = true;
                }
                w.hex = true;
                w.digits = 0;
            }
            _ => return false,
        }
        w.prev = b;
        true
    }

    #[inline(always)]
    fn start(&mut self, w: &mut Word) {
        *w = Word { in_word: true, ..Word::default() };
        self.count += 1;
    }

    #[inline(always)]
    fn end(&mut self, w: &mut Word) {
        if w.in_word && w.digits == 0 {
            self.has_bad = true; // "-", ".", "1e", "0x"
        }
        w.in_word = false;
    }
}

/// Scans `bytes`, which start with `[`. Returns the token length (through the closing `]`) and
/// what was found, or `None` when the brackets do not hold only numbers.
pub fn scan_number_array(bytes: &[u8]) -> Option<(usize, ArrayInfo)> {
    debug_assert_eq!(bytes.first(), Some(&b'['));
    let mut counts = Counts::default();
    let mut word = Word::default();
    let mut has_comment = false;
    let mut i = 1;
    let n = bytes.len();
    while i < n {
        let b = bytes[i];
        let class = CLASS[b as usize];
        match class {
            HASH => {
                counts.end(&mut word);
                has_comment = true;
                while i < n && bytes[i] != b'\n' && bytes[i] != b'\r' {
                    i += 1;
                }
                continue;
            }
            CLOSE => {
                counts.end(&mut word);
                let info = ArrayInfo {
                    count: counts.count,
                    has_fraction: counts.has_fraction,
                    has_comment,
                    has_bad: counts.has_bad,
                };
                return Some((i + 1, info));
            }
            _ => {
                if !counts.byte(&mut word, b, class) {
                    return None;
                }
            }
        }
        i += 1;
    }
    None
}

/// Counts the numbers in a piece of array content that holds no comment and no bracket.
/// Returns `None` when the piece holds anything but number characters and separators.
/// The result is (count, has_fraction, has_bad).
pub fn scan_words(bytes: &[u8]) -> Option<(u32, bool, bool)> {
    let mut counts = Counts::default();
    let mut word = Word::default();
    for &b in bytes {
        if !counts.byte(&mut word, b, CLASS[b as usize]) {
            return None;
        }
    }
    counts.end(&mut word);
    Some((counts.count, counts.has_fraction, counts.has_bad))
}

/// Whether `b` can be part of a number word in an array.
pub fn is_number_byte(b: u8) -> bool {
    !matches!(CLASS[b as usize], SEP | HASH | CLOSE | OTHER)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(s: &str) -> Option<(usize, u32, bool, bool)> {
        scan_number_array(s.as_bytes()).map(|(len, info)| (len, info.count, info.has_fraction, info.has_bad))
    }

    #[test]
    fn counts_numbers_with_commas_and_comments() {
        assert_eq!(scan("[1 2, 3,4 # five\n 6] x"), Some((20, 5, false, false)));
        assert_eq!(scan("[]"), Some((2, 0, false, false)));
        assert_eq!(scan("[ 0.5 -1e3 .5 ]"), Some((15, 3, true, false)));
        assert_eq!(scan("[0xFF 0x1e -0x10]"), Some((17, 3, false, false)));
        assert_eq!(scan("[ 1e-3 1E+4 2. ]"), Some((16, 3, true, false)));
    }

    #[test]
    fn flags_words_that_are_not_numbers() {
        for bad in ["[ -1.5f ]", "[ 1.2.3 ]", "[ --1 ]", "[ 1e ]", "[ - ]", "[ 0x ]", "[ 1-2 ]", "[ 12x3 ]"] {
            assert_eq!(scan(bad).map(|s| s.3), Some(true), "{bad}");
        }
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
