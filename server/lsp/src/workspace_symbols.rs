//! Workspace symbols: the DEF and PROTO names of every open document that match a query. A
//! name matches when it holds the query (ignoring case), or else holds its letters in order
//! (`tfm` finds `TransformMain`); holding it ranks before holding its letters, and a name
//! that starts with it before one that holds it later.

use wrl_scene::names::Index;

use crate::document::Document;

/// At most this many symbols are answered: a query of one letter in a big scene would
/// otherwise send every DEF name.
pub const LIMIT: usize = 1000;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum SymbolKind {
    Node,
    Proto,
    ExternProto,
}

/// One match, in the document it was found in (by its position in the documents given).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Found {
    pub document: usize,
    pub name: String,
    pub kind: SymbolKind,
    /// The node type (DEF), or nothing.
    pub detail: Option<String>,
    /// The PROTO whose body holds it, if any.
    pub container: Option<String>,
    pub span: (u32, u32),
    rank: (u8, usize),
}

/// The DEF and PROTO names of `docs` that match `query`, best first (all names for an empty
/// query), at most [`LIMIT`].
pub fn workspace_symbols(docs: &[&Document], query: &str) -> Vec<Found> {
    let query: Vec<char> = query.trim().to_lowercase().chars().collect();
    let mut out = Vec::new();
    for (i, doc) in docs.iter().enumerate() {
        collect(i, doc.index(), &query, &mut out);
    }
    out.sort_by(|a, b| {
        a.rank
            .cmp(&b.rank)
            .then_with(|| a.name.cmp(&b.name))
            .then_with(|| (a.document, a.span).cmp(&(b.document, b.span)))
    });
    out.truncate(LIMIT);
    out
}

fn collect(document: usize, index: &Index, query: &[char], out: &mut Vec<Found>) {
    let container = |at: u32| {
        index
            .protos
            .iter()
            .filter(|p| !p.external && p.span.0 < at && at < p.span.1 && p.name_span.1 <= at)
            .min_by_key(|p| p.span.1 - p.span.0)
            .map(|p| p.name.clone())
    };
    for d in &index.defs {
        if let Some(rank) = rank(&d.name, query) {
            out.push(Found {
                document,
                name: d.name.to_string(),
                kind: SymbolKind::Node,
                detail: Some(d.type_name.to_string()),
                container: container(d.name_span.0),
                span: d.name_span,
                rank,
            });
        }
    }
    for p in &index.protos {
        if let Some(rank) = rank(&p.name, query) {
            out.push(Found {
                document,
                name: p.name.clone(),
                kind: if p.external {
                    SymbolKind::ExternProto
                } else {
                    SymbolKind::Proto
                },
                detail: None,
                container: container(p.name_span.0),
                span: p.name_span,
                rank,
            });
        }
    }
}

/// How well `name` matches: (0, at) when it holds the query at `at`, (1, spread) when it holds
/// the query's letters in order over `spread` characters; `None` when it does not match.
fn rank(name: &str, query: &[char]) -> Option<(u8, usize)> {
    if query.is_empty() {
        return Some((0, 0));
    }
    let lower: Vec<char> = name.to_lowercase().chars().collect();
    if let Some(at) = lower.windows(query.len()).position(|w| w == query) {
        return Some((0, at));
    }
    let mut want = query.iter();
    let mut next = want.next();
    let mut first = None;
    for (i, c) in lower.iter().enumerate() {
        if Some(c) == next {
            let from = *first.get_or_insert(i);
            next = want.next();
            if next.is_none() {
                return Some((1, i - from));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substring_matches_rank_before_scattered_letters() {
        let a = Document::new(
            "#VRML V2.0 utf8\nPROTO Wheel [ ] { DEF Hub Transform { } }\nDEF FrontWheel Transform { }\nDEF WideHall Group { }\n",
            1,
        );
        let b = Document::new("#VRML V2.0 utf8\nDEF wheel_rear Shape { }\n", 1);
        let found = workspace_symbols(&[&a, &b], "WHEEL");
        let names: Vec<(&str, usize)> = found
            .iter()
            .map(|f| (f.name.as_str(), f.document))
            .collect();
        assert_eq!(names, [("Wheel", 0), ("wheel_rear", 1), ("FrontWheel", 0)]);
        assert_eq!(found[0].kind, SymbolKind::Proto);
        assert_eq!(found[2].detail.as_deref(), Some("Transform"));
        let fuzzy = workspace_symbols(&[&a, &b], "whl");
        let names: Vec<&str> = fuzzy.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["FrontWheel", "Wheel", "wheel_rear", "WideHall"]);
        let hub = workspace_symbols(&[&a], "hub");
        assert_eq!(hub[0].container.as_deref(), Some("Wheel"));
        assert!(workspace_symbols(&[&a, &b], "zebra").is_empty());
        assert_eq!(workspace_symbols(&[&a, &b], "").len(), 5);
    }
}
