//! Splits bytes into tokens. Every byte belongs to exactly one token.
//!
//! The lexer works on bytes, not `str`: real files carry Latin-1 in comments and strings, and
//! the tree must print them back unchanged. Lexing is context-free, which is what lets the
//! incremental reparser re-lex a region on its own.

use crate::array_scan::scan_number_array;
use crate::token::{ArrayInfo, TokenKind};

/// One token: 8 bytes, since a file of small nodes has a token every few bytes. Tokens are
/// contiguous, so offsets are running sums; number-array facts live in [`Lexed::arrays`].
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct LexToken {
    pub kind: TokenKind,
    pub len: u32,
}

/// The tokens of a text, and the scan results of its number arrays in token order.
#[derive(Clone, Debug, Default)]
pub struct Lexed {
    pub tokens: Vec<LexToken>,
    pub arrays: Vec<ArrayInfo>,
}

impl Lexed {
    /// Appends a token, and its scan result when it is a number array.
    pub(crate) fn push(&mut self, kind: TokenKind, len: usize, info: ArrayInfo) {
        self.tokens.push(LexToken {
            kind,
            len: len as u32,
        });
        if kind == TokenKind::NumArray {
            self.arrays.push(info);
        }
    }
}

/// Bytes that may not appear in an identifier at all (VRML97 Annex A, IdRestChars).
pub fn is_ident_rest(b: u8) -> bool {
    !matches!(
        b,
        0x00..=0x20 | b'"' | b'#' | b'\'' | b',' | b'.' | b'[' | b'\\' | b']' | b'{' | b'}' | 0x7f
    )
}

/// Bytes that may start an identifier (IdFirstChar: IdRestChars less digits, `+` and `-`).
pub fn is_ident_first(b: u8) -> bool {
    is_ident_rest(b) && !matches!(b, b'0'..=b'9' | b'+' | b'-')
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b',')
}

/// Lexes `text` from its start. `text` is a whole file or a region of one beginning at a
/// token boundary; offsets are relative to `text`.
pub fn lex(text: &[u8]) -> Lexed {
    // Number arrays are one token each, so bytes per token vary from 1 to millions: start small.
    let mut out = Lexed {
        tokens: Vec::with_capacity(text.len() / 64 + 16),
        arrays: Vec::new(),
    };
    let mut i = 0usize;
    if text.starts_with(b"\xEF\xBB\xBF") {
        out.tokens.push(LexToken {
            kind: TokenKind::Bom,
            len: 3,
        });
        i = 3;
    }
    while i < text.len() {
        let (kind, len, info) = lex_one(text, i);
        out.push(kind, len, info);
        i += len;
    }
    out
}

pub(crate) fn lex_one(text: &[u8], i: usize) -> (TokenKind, usize, ArrayInfo) {
    let none = ArrayInfo::default();
    let b = text[i];
    let rest = &text[i..];
    match b {
        b' ' | b'\t' | b'\r' | b'\n' | b',' => {
            let n = rest
                .iter()
                .position(|&c| !is_space(c))
                .unwrap_or(rest.len());
            (TokenKind::Whitespace, n, none)
        }
        b'#' => {
            let n = rest
                .iter()
                .position(|&c| c == b'\n' || c == b'\r')
                .unwrap_or(rest.len());
            (TokenKind::Comment, n, none)
        }
        b'"' => {
            let (kind, n) = lex_string(rest);
            (kind, n, none)
        }
        b'{' => (TokenKind::LBrace, 1, none),
        b'}' => (TokenKind::RBrace, 1, none),
        b']' => (TokenKind::RBracket, 1, none),
        b'[' => match scan_number_array(rest) {
            Some((n, info)) => (TokenKind::NumArray, n, info),
            None => (TokenKind::LBracket, 1, none),
        },
        b'0'..=b'9' | b'+' | b'-' | b'.' => match number_len(rest) {
            Some(n) => {
                // A number glued to letters is one bad token, reported once.
                let tail = rest[n..]
                    .iter()
                    .position(|&c| !is_ident_rest(c) || c == b'+' || c == b'-');
                let extra = tail.unwrap_or(rest.len() - n);
                if extra > 0 {
                    (TokenKind::BadNumber, n + extra, none)
                } else {
                    (TokenKind::Number, n, none)
                }
            }
            None if b == b'.' => (TokenKind::Dot, 1, none),
            None => (TokenKind::Unknown, 1, none),
        },
        _ if is_ident_first(b) => {
            let n = rest
                .iter()
                .position(|&c| !is_ident_rest(c))
                .unwrap_or(rest.len());
            let kind = TokenKind::keyword(&rest[..n]).unwrap_or(TokenKind::Ident);
            (kind, n, none)
        }
        _ => (TokenKind::Unknown, 1, none),
    }
}

/// Length of the number at the start of `s`, if one starts there: an optional sign, then a
/// hexadecimal integer `0x..` or a decimal with optional fraction and exponent.
pub fn number_len(s: &[u8]) -> Option<usize> {
    let mut i = 0;
    if matches!(s.first(), Some(b'+' | b'-')) {
        i = 1;
    }
    if s.get(i) == Some(&b'0') && matches!(s.get(i + 1), Some(b'x' | b'X')) {
        let digits = s[i + 2..]
            .iter()
            .take_while(|c| c.is_ascii_hexdigit())
            .count();
        return if digits > 0 {
            Some(i + 2 + digits)
        } else {
            None
        };
    }
    let int_digits = s[i..].iter().take_while(|c| c.is_ascii_digit()).count();
    i += int_digits;
    let mut frac_digits = 0;
    if s.get(i) == Some(&b'.') {
        frac_digits = s[i + 1..].iter().take_while(|c| c.is_ascii_digit()).count();
        if int_digits == 0 && frac_digits == 0 {
            return None;
        }
        i += 1 + frac_digits;
    }
    if int_digits == 0 && frac_digits == 0 {
        return None;
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        if matches!(s.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        let exp_digits = s[j..].iter().take_while(|c| c.is_ascii_digit()).count();
        if exp_digits > 0 {
            i = j + exp_digits;
        }
    }
    Some(i)
}

/// A string runs to its closing quote and may span lines. When there is none, the token stops
/// at the end of its first line, so the rest of the file still lexes.
fn lex_string(s: &[u8]) -> (TokenKind, usize) {
    let mut i = 1;
    while i < s.len() {
        match s[i] {
            b'"' => return (TokenKind::String, i + 1),
            b'\\' => i += 2,
            _ => i += 1,
        }
    }
    let line = s
        .iter()
        .position(|&c| c == b'\n' || c == b'\r')
        .unwrap_or(s.len());
    (TokenKind::UnterminatedString, line)
}

#[cfg(test)]
mod tests {
    use super::*;
    use TokenKind::*;

    fn kinds(s: &str) -> Vec<(TokenKind, &str)> {
        let mut at = 0usize;
        let mut out = Vec::new();
        for t in lex(s.as_bytes()).tokens {
            let text = &s[at..at + t.len as usize];
            at += t.len as usize;
            if t.kind != Whitespace {
                out.push((t.kind, text));
            }
        }
        out
    }

    #[test]
    fn lexes_every_value_form() {
        assert_eq!(
            kinds(r#"DEF A-1 Transform { translation -1.5e+2 .5 0x1F url "a\"b" solid FALSE }"#),
            vec![
                (KwDef, "DEF"),
                (Ident, "A-1"),
                (Ident, "Transform"),
                (LBrace, "{"),
                (Ident, "translation"),
                (Number, "-1.5e+2"),
                (Number, ".5"),
                (Number, "0x1F"),
                (Ident, "url"),
                (String, r#""a\"b""#),
                (Ident, "solid"),
                (KwFalse, "FALSE"),
                (RBrace, "}"),
            ]
        );
        assert_eq!(
            kinds("ROUTE a.b TO c.d"),
            vec![
                (KwRoute, "ROUTE"),
                (Ident, "a"),
                (Dot, "."),
                (Ident, "b"),
                (KwTo, "TO"),
                (Ident, "c"),
                (Dot, "."),
                (Ident, "d"),
            ]
        );
        assert_eq!(
            kinds("point [1 2 3, 4 5 6]"),
            vec![(Ident, "point"), (NumArray, "[1 2 3, 4 5 6]")]
        );
        assert_eq!(
            kinds("[ \"a\" ]"),
            vec![(LBracket, "["), (String, "\"a\""), (RBracket, "]")]
        );
    }

    #[test]
    fn bad_input_becomes_tokens_not_failures() {
        assert_eq!(
            kinds("1.0f 'x"),
            vec![(BadNumber, "1.0f"), (Unknown, "'"), (Ident, "x")]
        );
        assert_eq!(
            kinds("\"abc\ndef"),
            vec![(UnterminatedString, "\"abc"), (Ident, "def")]
        );
        assert_eq!(kinds("- x"), vec![(Unknown, "-"), (Ident, "x")]);
    }

    #[test]
    fn tokens_tile_the_input() {
        let s = "\u{feff}#VRML V2.0 utf8\r\nShape{}\r# c\n";
        let toks = lex(s.as_bytes()).tokens;
        let total: u32 = toks.iter().map(|t| t.len).sum();
        assert_eq!(total as usize, s.len());
        assert_eq!(toks[0].kind, Bom);
    }
}
