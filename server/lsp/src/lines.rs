//! Lines and columns of a document's text, and the conversion between them and the byte
//! offsets the syntax tree uses; free of protocol types, so every module can use it.
//!
//! A [`LineMap`] is the document's rope: ropey, built with `cr_lines` and without
//! `unicode_lines`, ends lines at LF, CRLF and a lone CR, exactly as `wrl_syntax::LineIndex`
//! does, and never at U+2028 or NEL (which LSP does not count as line ends). Columns count
//! UTF-8 bytes or UTF-16 code units, whichever the client and server agreed on.

use ropey::Rope;

/// How the client counts columns.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub enum Encoding {
    Utf8,
    #[default]
    Utf16,
}

/// A zero-based line and a column in the negotiated encoding, free of protocol types.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct LinePos {
    pub line: u32,
    pub col: u32,
}

/// Lines of a document and their columns; cheap to clone (the rope shares its nodes).
#[derive(Clone, Debug, Default)]
pub struct LineMap {
    rope: Rope,
}

impl LineMap {
    pub fn new(text: &str) -> LineMap {
        LineMap {
            rope: Rope::from_str(text),
        }
    }

    pub fn rope(&self) -> &Rope {
        &self.rope
    }

    pub fn len_bytes(&self) -> usize {
        self.rope.len_bytes()
    }

    pub fn line_count(&self) -> usize {
        self.rope.len_lines()
    }

    /// The whole text, as the parser takes it.
    pub fn bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.rope.len_bytes());
        for chunk in self.rope.chunks() {
            out.extend_from_slice(chunk.as_bytes());
        }
        out
    }

    /// Zero-based line of a byte offset (clamped to the text).
    pub fn line_of(&self, offset: usize) -> usize {
        self.rope.byte_to_line(offset.min(self.rope.len_bytes()))
    }

    /// Byte offset where `line` starts; the text's end for lines past the last.
    pub fn line_start(&self, line: usize) -> usize {
        if line >= self.rope.len_lines() {
            return self.rope.len_bytes();
        }
        self.rope.line_to_byte(line)
    }

    /// Byte offset where the content of `line` ends (before its line end).
    fn line_content_end(&self, line: usize) -> usize {
        if line + 1 >= self.rope.len_lines() {
            return self.rope.len_bytes();
        }
        let next = self.rope.line_to_byte(line + 1);
        let before = |i: usize| self.rope.byte(i);
        if next >= 2 && before(next - 2) == b'\r' && before(next - 1) == b'\n' {
            next - 2
        } else {
            next - 1
        }
    }

    /// The position of a byte offset (clamped to the text; an offset inside a character
    /// counts as that character's start).
    pub fn position(&self, offset: usize, enc: Encoding) -> LinePos {
        let offset = offset.min(self.rope.len_bytes());
        let line = self.rope.byte_to_line(offset);
        let start = self.rope.line_to_byte(line);
        let col = match enc {
            Encoding::Utf8 => offset - start,
            Encoding::Utf16 => {
                let (a, b) = (
                    self.rope.byte_to_char(start),
                    self.rope.byte_to_char(offset),
                );
                self.rope.char_to_utf16_cu(b) - self.rope.char_to_utf16_cu(a)
            }
        };
        LinePos {
            line: line as u32,
            col: col as u32,
        }
    }

    /// The byte offset of a position. A line past the end gives the text's end; a column past
    /// the line's content gives its end (as LSP says); a column inside a character gives that
    /// character's start.
    pub fn offset(&self, pos: LinePos, enc: Encoding) -> usize {
        let line = pos.line as usize;
        if line >= self.rope.len_lines() {
            return self.rope.len_bytes();
        }
        let start = self.rope.line_to_byte(line);
        let end = self.line_content_end(line);
        match enc {
            Encoding::Utf8 => {
                let at = (start + pos.col as usize).min(end);
                // Snap to a character boundary.
                self.rope.char_to_byte(self.rope.byte_to_char(at))
            }
            Encoding::Utf16 => {
                let first = self.rope.char_to_utf16_cu(self.rope.byte_to_char(start));
                let last = self.rope.char_to_utf16_cu(self.rope.byte_to_char(end));
                let cu = (first + pos.col as usize).min(last);
                self.rope.char_to_byte(self.rope.utf16_cu_to_char(cu))
            }
        }
    }

    /// Replaces the bytes `start..end` with `insert`. Offsets must be character boundaries
    /// (those [`LineMap::offset`] returns are).
    pub fn replace(&mut self, start: usize, end: usize, insert: &str) {
        let (a, b) = (self.rope.byte_to_char(start), self.rope.byte_to_char(end));
        self.rope.remove(a..b);
        self.rope.insert(a, insert);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lf_crlf_and_lone_cr_end_lines_and_nothing_else_does() {
        let text = "a\nb\r\nc\rd\u{2028}e\u{85}f";
        let m = LineMap::new(text);
        assert_eq!(m.line_count(), 4);
        let idx = wrl_syntax::LineIndex::new(text.as_bytes());
        for offset in 0..=text.len() {
            if text.is_char_boundary(offset) {
                assert_eq!(
                    m.line_of(offset),
                    idx.line_of(offset as u32),
                    "offset {offset}"
                );
            }
        }
        assert_eq!(m.position(5, Encoding::Utf8), LinePos { line: 2, col: 0 });
        assert_eq!(m.offset(LinePos { line: 3, col: 1 }, Encoding::Utf8), 8);
    }

    #[test]
    fn utf16_and_utf8_columns() {
        // 'é' is 2 bytes / 1 code unit, '𝄞' 4 bytes / 2 code units.
        let text = "x é𝄞 y\nz";
        let m = LineMap::new(text);
        let y = text.find('y').unwrap();
        assert_eq!(
            m.position(y, Encoding::Utf8),
            LinePos {
                line: 0,
                col: y as u32
            }
        );
        assert_eq!(m.position(y, Encoding::Utf16), LinePos { line: 0, col: 6 });
        assert_eq!(m.offset(LinePos { line: 0, col: 6 }, Encoding::Utf16), y);
        // Inside the surrogate pair or inside a UTF-8 sequence: the character's start.
        let clef = text.find('𝄞').unwrap();
        assert_eq!(m.offset(LinePos { line: 0, col: 4 }, Encoding::Utf16), clef);
        assert_eq!(
            m.offset(
                LinePos {
                    line: 0,
                    col: clef as u32 + 1
                },
                Encoding::Utf8
            ),
            clef
        );
        // Past the line's end: the end of its content, not the next line.
        assert_eq!(
            m.offset(LinePos { line: 0, col: 99 }, Encoding::Utf16),
            text.find('\n').unwrap()
        );
        assert_eq!(
            m.offset(LinePos { line: 7, col: 0 }, Encoding::Utf16),
            text.len()
        );
    }

    #[test]
    fn past_end_of_crlf_line_stops_before_the_cr() {
        let m = LineMap::new("ab\r\ncd");
        assert_eq!(m.offset(LinePos { line: 0, col: 10 }, Encoding::Utf8), 2);
        assert_eq!(m.offset(LinePos { line: 1, col: 10 }, Encoding::Utf8), 6);
    }

    #[test]
    fn replace_keeps_lines_right() {
        let mut m = LineMap::new("a\r\nb");
        m.replace(1, 2, ""); // split the CRLF: the lone LF still ends the line
        assert_eq!(m.bytes(), b"a\nb");
        assert_eq!(m.line_count(), 2);
        m.replace(1, 1, "\r");
        assert_eq!(m.line_count(), 2, "CR + LF join again");
    }
}
