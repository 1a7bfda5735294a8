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

/// The value of each byte as a base64 character; `INVALID` for the bytes that are none.
const INVALID: u8 = 0xFF;
const VALUES: [u8; 256] = {
    let mut t = [INVALID; 256];
    let mut i = 0;
    while i < 64 {
        t[ALPHABET[i] as usize] = i as u8;
        i += 1;
    }
    t
};

fn value_of(c: u8) -> Option<u32> {
    match VALUES[c as usize] {
        INVALID => None,
        v => Some(v as u32),
    }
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
    let whole = t.len() / 4 * 4;
    // Whole groups first, one table look-up per character (an invalid one has the high bit);
    // the first group with a bad character stops the fast loop and is reported below.
    let mut g = 0;
    while g < whole {
        let v = [t[g], t[g + 1], t[g + 2], t[g + 3]].map(|c| VALUES[c as usize]);
        if (v[0] | v[1] | v[2] | v[3]) & 0x80 != 0 {
            break;
        }
        let n = (v[0] as u32) << 18 | (v[1] as u32) << 12 | (v[2] as u32) << 6 | v[3] as u32;
        out.extend_from_slice(&[(n >> 16) as u8, (n >> 8) as u8, n as u8]);
        g += 4;
    }
    for (k, group) in t[g..].chunks(4).enumerate() {
        let start = g + 4 * k;
        let mut n = 0u32;
        for (i, &c) in group.iter().enumerate() {
            let v = value_of(c).ok_or(Base64Error {
                at: start + i,
                message: "not a base64 character (A-Z a-z 0-9 + /)",
            })?;
            n |= v << (18 - 6 * i);
        }
        let bytes = group.len() - 1;
        // The bits after the last whole byte must be zero: one text per byte string.
        if n & ((1 << (8 * (3 - bytes))) - 1) != 0 {
            return Err(Base64Error {
                at: start + group.len() - 1,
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

        /// A character outside the alphabet anywhere (the fast whole-group loop or the last
        /// group) is reported at its own index, the first one when there are several.
        #[test]
        fn the_first_bad_character_is_the_one_reported(
            bytes in prop::collection::vec(any::<u8>(), 1..120),
            bad in prop::collection::vec((any::<usize>(), prop::sample::select(vec![b'=', b' ', b'"', b'-', b'.'])), 1..3),
        ) {
            let mut t = encode(&bytes).into_bytes();
            if t.len() % 4 == 1 {
                t.pop();
            }
            let n = t.len();
            let mut first = n;
            for (at, c) in bad {
                let at = at % n;
                t[at] = c;
                first = first.min(at);
            }
            let text = String::from_utf8(t).unwrap();
            prop_assert_eq!(decode(&text).unwrap_err().at, first);
        }
    }
}
