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

/// Scans one word that starts at `i` with a digit, sign or dot: an optional sign, then a hex
/// integer or a decimal with optional fraction and exponent. Number bytes glued after it make
/// it bad. Returns (end, bad, has_fraction). Digit runs are the hot path.
#[inline(always)]
fn scan_word(b: &[u8], mut i: usize) -> (usize, bool, bool) {
    let n = b.len();
    let mut bad = false;
    let mut fraction = false;
    if b[i] == b'+' || b[i] == b'-' {
        i += 1;
    }
    if i + 1 < n && b[i] == b'0' && (b[i + 1] == b'x' || b[i + 1] == b'X') {
        i += 2;
        let digits = i;
        while i < n && b[i].is_ascii_hexdigit() {
            i += 1;
        }
        bad |= i == digits;
    } else {
        let int = i;
        while i < n && b[i].is_ascii_digit() {
            i += 1;
        }
        let mut digits = i - int;
        if i < n && b[i] == b'.' {
            fraction = true;
            i += 1;
            let frac = i;
            while i < n && b[i].is_ascii_digit() {
                i += 1;
            }
            digits += i - frac;
        }
        bad |= digits == 0;
        if i < n && (b[i] == b'e' || b[i] == b'E') {
            fraction = true;
            i += 1;
            if i < n && (b[i] == b'+' || b[i] == b'-') {
                i += 1;
            }
            let exp = i;
            while i < n && b[i].is_ascii_digit() {
                i += 1;
            }
            bad |= i == exp;
        }
    }
    if i < n && is_number_byte(b[i]) {
        bad = true;
        while i < n && is_number_byte(b[i]) {
            i += 1;
        }
    }
    (i, bad, fraction)
}

/// What a pass over array content found.
#[derive(Default)]
struct Counts {
    count: u32,
    has_fraction: bool,
    has_bad: bool,
    has_comment: bool,
}

/// Scans array content from `i` up to a `]` (returns its index) or, when `to_end`, to the end
/// of `b`. `None` when the content is not numbers only (or, with `to_end`, holds a comment or
/// bracket).
#[inline(always)]
fn scan_content(b: &[u8], mut i: usize, to_end: bool, c: &mut Counts) -> Option<usize> {
    let n = b.len();
    loop {
        while i < n && CLASS[b[i] as usize] == SEP {
            i += 1;
        }
        if i >= n {
            return if to_end { Some(n) } else { None };
        }
        match CLASS[b[i] as usize] {
            DIGIT | SIGN | DOT => {
                let (end, bad, fraction) = scan_word(b, i);
                c.count += 1;
                c.has_bad |= bad;
                c.has_fraction |= fraction;
                i = end;
            }
            HASH if !to_end => {
                c.has_comment = true;
                while i < n && b[i] != b'\n' && b[i] != b'\r' {
                    i += 1;
                }
            }
            CLOSE if !to_end => return Some(i),
            _ => return None,
        }
    }
}

/// Scans `bytes`, which start with `[`. Returns the token length (through the closing `]`) and
/// what was found, or `None` when the brackets do not hold only numbers.
pub fn scan_number_array(bytes: &[u8]) -> Option<(usize, ArrayInfo)> {
    debug_assert_eq!(bytes.first(), Some(&b'['));
    let mut c = Counts::default();
    let close = scan_content(bytes, 1, false, &mut c)?;
    let info = ArrayInfo {
        count: c.count,
        has_fraction: c.has_fraction,
        has_comment: c.has_comment,
        has_bad: c.has_bad,
    };
    Some((close + 1, info))
}

/// Counts the numbers in a piece of array content that holds no comment and no bracket.
/// Returns `None` when the piece holds anything but number characters and separators.
/// The result is (count, has_fraction, has_bad).
pub fn scan_words(bytes: &[u8]) -> Option<(u32, bool, bool)> {
    let mut c = Counts::default();
    scan_content(bytes, 0, true, &mut c)?;
    Some((c.count, c.has_fraction, c.has_bad))
}

/// Whether `b` can be part of a number word in an array.
pub fn is_number_byte(b: u8) -> bool {
    !matches!(CLASS[b as usize], SEP | HASH | CLOSE | OTHER)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(s: &str) -> Option<(usize, u32, bool, bool)> {
        scan_number_array(s.as_bytes())
            .map(|(len, info)| (len, info.count, info.has_fraction, info.has_bad))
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
        for bad in [
            "[ -1.5f ]",
            "[ 1.2.3 ]",
            "[ --1 ]",
            "[ 1e ]",
            "[ - ]",
            "[ 0x ]",
            "[ 1-2 ]",
            "[ 12x3 ]",
        ] {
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
