//! Selection ranges (expand and shrink selection): from what is under the cursor outwards. In a
//! number array, the number under the cursor, then the array; else the token; then each
//! construct around it as the tree has them: the field's value, the field (its name and value),
//! the node's body, the node (with its DEF), the field that holds the node, ... the whole file.

use wrl_syntax::{NodeKind, TokenKind};

use crate::document::Document;

/// The ranges around `offset`, innermost first, each strictly inside the next.
pub fn selection_ranges(doc: &Document, offset: u32) -> Vec<(u32, u32)> {
    let root = doc.tree().root();
    let mut out: Vec<(u32, u32)> = Vec::new();
    let mut push = |r: (u32, u32)| {
        let inside_last = out
            .last()
            .is_none_or(|l| r.0 <= l.0 && l.1 <= r.1 && r != *l);
        if inside_last {
            out.push(r);
        }
    };
    let token = root.token_at(offset).or_else(|| {
        // At the end of a name (the cursor just after it): that name.
        offset.checked_sub(1).and_then(|o| root.token_at(o))
    });
    if let Some(t) = token.filter(|t| !t.kind().is_trivia()) {
        if matches!(t.kind(), TokenKind::NumArray | TokenKind::Number) {
            if let Some(word) = word_at(doc.text(), t.start(), t.end(), offset) {
                push(word);
            }
        }
        if t.kind() == TokenKind::String && t.end() - t.start() >= 2 {
            push((t.start() + 1, t.end() - 1));
        }
        push((t.start(), t.end()));
    }
    for n in root.ancestors_at(offset).iter().rev() {
        // The Body holds the braces; inside them comes first.
        if matches!(
            n.kind(),
            NodeKind::Body | NodeKind::ProtoBody | NodeKind::Interface
        ) || n.kind() == NodeKind::MfValue
        {
            if let Some(inner) = inside_brackets(doc.text(), n.start(), n.end()) {
                push(inner);
            }
        }
        if n.kind() == NodeKind::Root {
            push((0, doc.text().len() as u32));
        } else {
            push((n.start(), n.end()));
        }
    }
    out
}

/// The number word of an array (or a run of numbers) that holds `offset`, without the commas
/// and brackets around it.
fn word_at(text: &[u8], start: u32, end: u32, offset: u32) -> Option<(u32, u32)> {
    let is_part = |b: u8| b.is_ascii_alphanumeric() || b"+-.".contains(&b);
    let (start, end, offset) = (start as usize, end as usize, offset as usize);
    let mut a = offset.min(end);
    if a == end || !is_part(text[a]) {
        a = a
            .checked_sub(1)
            .filter(|&p| p >= start && is_part(text[p]))?;
    }
    let mut b = a;
    while a > start && is_part(text[a - 1]) {
        a -= 1;
    }
    while b < end && is_part(text[b]) {
        b += 1;
    }
    Some((a as u32, b as u32))
}

/// What is between a construct's opening and closing bracket or brace, whitespace trimmed.
fn inside_brackets(text: &[u8], start: u32, end: u32) -> Option<(u32, u32)> {
    let s = &text[start as usize..end as usize];
    let open = s.iter().position(|b| matches!(b, b'{' | b'['))?;
    let close = s.iter().rposition(|b| matches!(b, b'}' | b']'))?;
    if close <= open + 1 {
        return None;
    }
    let inner = &s[open + 1..close];
    let lead = inner.iter().take_while(|b| b.is_ascii_whitespace()).count();
    let trail = inner
        .iter()
        .rev()
        .take_while(|b| b.is_ascii_whitespace())
        .count();
    if lead + trail >= inner.len() {
        return None;
    }
    let a = start + (open + 1 + lead) as u32;
    let b = start + (close - trail) as u32;
    Some((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_a_number_out_to_the_file() {
        let text = "#VRML V2.0 utf8\nDEF Ball Transform {\n  children [\n    Shape { geometry Sphere { radius 2.5 } }\n  ]\n}\n";
        let doc = Document::new(text, 1);
        let at = text.find("2.5").unwrap() as u32 + 1;
        let shown: Vec<&str> = selection_ranges(&doc, at)
            .iter()
            .map(|&(a, b)| &text[a as usize..b as usize])
            .collect();
        assert_eq!(
            shown,
            [
                "2.5",
                "radius 2.5",
                "{ radius 2.5 }",
                "Sphere { radius 2.5 }",
                "geometry Sphere { radius 2.5 }",
                "{ geometry Sphere { radius 2.5 } }",
                "Shape { geometry Sphere { radius 2.5 } }",
                "[\n    Shape { geometry Sphere { radius 2.5 } }\n  ]",
                "children [\n    Shape { geometry Sphere { radius 2.5 } }\n  ]",
                "{\n  children [\n    Shape { geometry Sphere { radius 2.5 } }\n  ]\n}",
                "DEF Ball Transform {\n  children [\n    Shape { geometry Sphere { radius 2.5 } }\n  ]\n}",
                text,
            ][..]
        );
    }
}
