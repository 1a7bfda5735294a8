//! Text edits: byte ranges of the original text and what replaces them. Encoding and decoding
//! produce edits confined to the nodes they change, so the rest of a file stays as it was and
//! an editor's undo restores it exactly.

/// Replace `text[start..end]` with `insert`.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct TextEdit {
    pub start: usize,
    pub end: usize,
    pub insert: Vec<u8>,
}

impl TextEdit {
    pub fn insert_at(at: usize, insert: impl Into<Vec<u8>>) -> TextEdit {
        TextEdit {
            start: at,
            end: at,
            insert: insert.into(),
        }
    }
}

/// Applies edits that do not overlap (in any order) to `text`.
///
/// # Panics
/// When two edits overlap: callers build edits from disjoint node spans.
pub fn apply_edits(text: &[u8], edits: &[TextEdit]) -> Vec<u8> {
    let mut sorted: Vec<&TextEdit> = edits.iter().collect();
    sorted.sort_by_key(|e| (e.start, e.end));
    let mut out = Vec::with_capacity(text.len());
    let mut at = 0;
    for e in sorted {
        assert!(
            e.start >= at && e.end >= e.start && e.end <= text.len(),
            "edits overlap or leave the text"
        );
        out.extend_from_slice(&text[at..e.start]);
        out.extend_from_slice(&e.insert);
        at = e.end;
    }
    out.extend_from_slice(&text[at..]);
    out
}

/// The line end a file uses (that of its first line), for text the writer adds.
pub fn line_end_of(text: &[u8]) -> &'static str {
    match text.iter().position(|&b| b == b'\n' || b == b'\r') {
        Some(i) if text[i] == b'\r' && text.get(i + 1) == Some(&b'\n') => "\r\n",
        Some(i) if text[i] == b'\r' => "\r",
        _ => "\n",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn applies_disjoint_edits_in_any_order() {
        let text = b"abcdef";
        let edits = [
            TextEdit {
                start: 4,
                end: 5,
                insert: b"E".to_vec(),
            },
            TextEdit::insert_at(0, "<"),
            TextEdit {
                start: 1,
                end: 3,
                insert: Vec::new(),
            },
        ];
        assert_eq!(apply_edits(text, &edits), b"<adEf");
        assert_eq!(line_end_of(b"#VRML V2.0 utf8\r\nx"), "\r\n");
        assert_eq!(line_end_of(b"#VRML V2.0 utf8\rx"), "\r");
        assert_eq!(line_end_of(b"#VRML V2.0 utf8"), "\n");
    }
}
