//! Bytes as base64 text (docs/coded-format.md §14.1): the standard alphabet `A–Z a–z 0–9 + /`,
//! no padding and no line breaks, so the text is one VRML string with nothing to escape (no
//! `"` or `\`). Why base64: gzip's Huffman stage codes its 64 equally likely characters in
//! 6 bits each, so the text costs almost nothing more than the bytes after gzip; an alphabet of
//! 85 or 94 characters saves characters before gzip but not after it.

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

pub fn encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..=chunk.len() {
            out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
        }
    }
    out
}

fn value_of(c: u8) -> Option<u32> {
    Some(match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => return None,
    } as u32)
}

/// Why a text is not base64 as §14.1 writes it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Base64Error {
    /// Character index of the problem.
    pub at: usize,
    pub message: &'static str,
}

pub fn decode(text: &str) -> Result<Vec<u8>, Base64Error> {
    let t = text.as_bytes();
    if t.len() % 4 == 1 {
        return Err(Base64Error {
            at: t.len() - 1,
            message: "a base64 text cannot end with a single character of a group",
        });
    }
    let mut out = Vec::with_capacity(t.len() / 4 * 3 + 2);
    for (g, group) in t.chunks(4).enumerate() {
        let mut n = 0u32;
        for (i, &c) in group.iter().enumerate() {
            let v = value_of(c).ok_or(Base64Error {
                at: g * 4 + i,
                message: "not a base64 character (A-Z a-z 0-9 + /)",
            })?;
            n |= v << (18 - 6 * i);
        }
        let bytes = group.len() - 1;
        // The bits after the last whole byte must be zero: one text per byte string.
        if n & ((1 << (8 * (3 - bytes))) - 1) != 0 {
            return Err(Base64Error {
                at: g * 4 + group.len() - 1,
                message: "the last base64 character has bits beyond the last byte",
            });
        }
        out.extend_from_slice(&[(n >> 16) as u8, (n >> 8) as u8, n as u8][..bytes]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_rfc_4648_vectors_without_padding() {
        for (bytes, text) in [
            ("", ""),
            ("f", "Zg"),
            ("fo", "Zm8"),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg"),
            ("fooba", "Zm9vYmE"),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(encode(bytes.as_bytes()), text);
            assert_eq!(decode(text).unwrap(), bytes.as_bytes());
        }
        assert_eq!(encode(&[0xFB, 0xFF]), "+/8");
    }

    #[test]
    fn bad_texts_are_errors_with_their_place() {
        assert_eq!(decode("Zm9v\"").unwrap_err().at, 4);
        assert_eq!(decode("Zm=v").unwrap_err().at, 2);
        assert_eq!(decode("Zh").unwrap_err().at, 1);
        assert!(decode("Zm9vY").is_err());
    }

    proptest! {
        #[test]
        fn bytes_round_trip_and_the_text_needs_no_escape(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
            let t = encode(&bytes);
            prop_assert!(!t.contains('"') && !t.contains('\\') && !t.contains(char::is_whitespace));
            prop_assert_eq!(decode(&t).unwrap(), bytes);
        }
    }
}
