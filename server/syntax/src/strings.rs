//! SFString values: the text between the quotes, with `\"` and `\\` unescaped.

/// The content of a string token (with its quotes), unescaped. A backslash escapes any
/// following byte, as the standard allows for `"` and `\`.
pub fn unescape(token: &[u8]) -> Vec<u8> {
    let inner = token.strip_prefix(b"\"").unwrap_or(token);
    let inner = inner.strip_suffix(b"\"").unwrap_or(inner);
    let mut out = Vec::with_capacity(inner.len());
    let mut i = 0;
    while i < inner.len() {
        if inner[i] == b'\\' && i + 1 < inner.len() {
            i += 1;
        }
        out.push(inner[i]);
        i += 1;
    }
    out
}

/// Quotes `text` as a VRML string, escaping `"` and `\`.
pub fn quote(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_round_trip() {
        assert_eq!(unescape(br#""a\"b\\c""#), br#"a"b\c"#);
        assert_eq!(quote(r#"a"b\c"#), r#""a\"b\\c""#);
    }
}
