//! What is at an offset of the syntax tree: the name under the cursor, the tokens before it,
//! the node that owns a body.

use wrl_syntax::{NodeKind, SyntaxElement, SyntaxNode, SyntaxToken, TokenKind};

/// The name token at `offset`, or the one just before it (a cursor right after a name).
pub fn name_at<'a>(root: SyntaxNode<'a>, offset: u32) -> Option<SyntaxToken<'a>> {
    let is_name = |t: &SyntaxToken<'_>| t.kind() == TokenKind::Ident;
    if let Some(t) = root.token_at(offset).filter(is_name) {
        return Some(t);
    }
    offset
        .checked_sub(1)
        .and_then(|o| root.token_at(o))
        .filter(is_name)
}

/// The last token that is not whitespace or a comment and ends at or before `offset`.
pub fn prev_significant<'a>(node: SyntaxNode<'a>, offset: u32) -> Option<SyntaxToken<'a>> {
    let mut best: Option<SyntaxElement<'a>> = None;
    for child in node.children() {
        if child.start() >= offset {
            break;
        }
        if child.end() > offset {
            // The child straddles the offset: look inside it first.
            if let Some(n) = child.as_node() {
                if let Some(t) = prev_significant(n, offset) {
                    return Some(t);
                }
            }
            break;
        }
        match child {
            SyntaxElement::Token(t) if t.kind().is_trivia() => {}
            SyntaxElement::Node(n) if last_significant(n).is_none() => {}
            c => best = Some(c),
        }
    }
    match best? {
        SyntaxElement::Token(t) => Some(t),
        SyntaxElement::Node(n) => last_significant(n),
    }
}

fn last_significant<'a>(node: SyntaxNode<'a>) -> Option<SyntaxToken<'a>> {
    let children: Vec<SyntaxElement<'a>> = node.children().collect();
    for child in children.into_iter().rev() {
        match child {
            SyntaxElement::Token(t) if !t.kind().is_trivia() => return Some(t),
            SyntaxElement::Node(n) => {
                if let Some(t) = last_significant(n) {
                    return Some(t);
                }
            }
            _ => {}
        }
    }
    None
}

/// The `Node` that owns a `Body`, found on an ancestor path (`path[i]` is the body).
pub fn owner_of_body<'a>(path: &[SyntaxNode<'a>], i: usize) -> Option<SyntaxNode<'a>> {
    (i > 0 && path[i - 1].kind() == NodeKind::Node).then(|| path[i - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn previous_token_skips_trivia_and_empty_errors() {
        let src = "Shape { geometry # note\n Bo }";
        let tree = wrl_syntax::parse(src.as_bytes().to_vec());
        let at = src.find("Bo").unwrap() as u32;
        let prev = prev_significant(tree.root(), at).unwrap();
        assert_eq!(prev.text(), b"geometry");
        assert_eq!(prev_significant(tree.root(), 0).map(|t| t.start()), None);
        assert_eq!(name_at(tree.root(), at + 2).unwrap().text(), b"Bo");
    }
}
