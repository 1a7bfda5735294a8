//! Go to definition, find references, document highlight and rename, for DEF names, PROTO
//! names and PROTO interface declarations (with their USEs, ROUTE ends, instances, IS targets
//! and instance fields).

use crate::document::Document;
use wrl_scene::names::{Role, Span, Symbol};

/// One occurrence of a name, and whether it is where the name is defined.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Reference {
    pub span: Span,
    pub is_definition: bool,
}

/// What the name at `offset` stands for.
pub fn symbol_at(doc: &Document, offset: u32) -> Option<Symbol> {
    doc.index().occurrence_at(offset).map(|o| o.symbol)
}

/// Where the name at `offset` is defined: the name in its DEF, PROTO or declaration.
pub fn definition(doc: &Document, offset: u32) -> Option<Span> {
    symbol_at(doc, offset).map(|s| doc.index().definition_span(s))
}

/// Every occurrence of the name at `offset` in text order, the definition included when asked.
pub fn references(doc: &Document, offset: u32, include_definition: bool) -> Vec<Reference> {
    let Some(symbol) = symbol_at(doc, offset) else {
        return Vec::new();
    };
    doc.index()
        .occurrences_of(symbol)
        .map(|o| Reference {
            span: o.span,
            is_definition: o.role == Role::Definition,
        })
        .filter(|r| include_definition || !r.is_definition)
        .collect()
}

/// The same as the references, definition included: the editor marks them all.
pub fn highlights(doc: &Document, offset: u32) -> Vec<Reference> {
    references(doc, offset, true)
}

/// The name that a rename at `offset` would change.
pub fn prepare_rename(doc: &Document, offset: u32) -> Option<Span> {
    doc.index().occurrence_at(offset).map(|o| o.span)
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub enum RenameError {
    NoName,
    /// The new name is not a VRML identifier, or is a keyword.
    BadName(String),
}

impl std::fmt::Display for RenameError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenameError::NoName => f.write_str("there is no DEF, PROTO or interface name here"),
            RenameError::BadName(n) => write!(f, "'{n}' is not a valid VRML name"),
        }
    }
}

/// Whether `name` can be a DEF, PROTO or field name.
pub fn is_valid_name(name: &str) -> bool {
    let b = name.as_bytes();
    !b.is_empty()
        && wrl_syntax::is_ident_first(b[0])
        && b[1..].iter().all(|&c| wrl_syntax::is_ident_rest(c))
        && wrl_syntax::TokenKind::keyword(b).is_none()
}

/// The edits that rename the name at `offset` everywhere it refers to the same thing.
pub fn rename(
    doc: &Document,
    offset: u32,
    new_name: &str,
) -> Result<Vec<(Span, String)>, RenameError> {
    if !is_valid_name(new_name) {
        return Err(RenameError::BadName(new_name.to_string()));
    }
    let refs = references(doc, offset, true);
    if refs.is_empty() {
        return Err(RenameError::NoName);
    }
    Ok(refs
        .into_iter()
        .map(|r| (r.span, new_name.to_string()))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "#VRML V2.0 utf8
PROTO Blink [ exposedField SFBool on TRUE ] { DEF S Switch { whichChoice 0 } }
DEF S Transform { children [ DEF B Blink { on FALSE } USE B ] }
DEF T TimeSensor { }
ROUTE T.isActive TO B.on
Group { children USE S }
";

    fn at(needle: &str, nth: usize) -> u32 {
        SRC.match_indices(needle).nth(nth).unwrap().0 as u32
    }

    fn texts(spans: impl IntoIterator<Item = Span>) -> Vec<(usize, String)> {
        spans
            .into_iter()
            .map(|(a, b)| (a as usize, SRC[a as usize..b as usize].to_string()))
            .collect()
    }

    #[test]
    fn definition_from_use_route_and_instance() {
        let doc = Document::new(SRC, 1);
        assert_eq!(
            definition(&doc, at("USE B", 0) + 4),
            Some((at("B Blink", 0), at("B Blink", 0) + 1))
        );
        assert_eq!(
            definition(&doc, at("B.on", 0)),
            Some((at("B Blink", 0), at("B Blink", 0) + 1))
        );
        let blink = at("Blink [", 0);
        assert_eq!(definition(&doc, at("Blink {", 0)), Some((blink, blink + 5)));
        // The instance field and the ROUTE event name the declaration.
        let on = at("on TRUE", 0);
        assert_eq!(definition(&doc, at("on FALSE", 0)), Some((on, on + 2)));
        assert_eq!(definition(&doc, at("on\n", 0)), Some((on, on + 2)));
        // USE S names the file's S, not the PROTO body's.
        assert_eq!(
            definition(&doc, at("USE S", 0) + 4),
            Some((at("S Transform", 0), at("S Transform", 0) + 1))
        );
    }

    #[test]
    fn references_and_highlights() {
        let doc = Document::new(SRC, 1);
        let refs = references(&doc, at("B Blink", 0), false);
        assert_eq!(texts(refs.iter().map(|r| r.span)).len(), 2);
        let all = highlights(&doc, at("B Blink", 0));
        assert_eq!(all.iter().filter(|r| r.is_definition).count(), 1);
        assert_eq!(all.len(), 3);
        assert!(references(&doc, at("whichChoice", 0), true).is_empty());
    }

    #[test]
    fn rename_def_and_proto() {
        let doc = Document::new(SRC, 1);
        let edits = rename(&doc, at("B.on", 0), "Bl").unwrap();
        let starts: Vec<u32> = edits.iter().map(|(s, _)| s.0).collect();
        assert_eq!(starts, [at("B Blink", 0), at("B ]", 0), at("B.on", 0)]);
        let edits = rename(&doc, at("Blink {", 0), "Flash").unwrap();
        assert_eq!(edits.len(), 2);
        let mut text = SRC.as_bytes().to_vec();
        for ((a, b), new) in edits.iter().rev() {
            text.splice(*a as usize..*b as usize, new.bytes());
        }
        let renamed = Document::new(std::str::from_utf8(&text).unwrap(), 2);
        assert!(
            renamed.diagnostics().is_empty(),
            "{:?}",
            renamed.diagnostics()
        );
        assert_eq!(
            rename(&doc, at("B Blink", 0), "2x"),
            Err(RenameError::BadName("2x".into()))
        );
        assert_eq!(
            rename(&doc, at("B Blink", 0), "USE"),
            Err(RenameError::BadName("USE".into()))
        );
        assert_eq!(
            rename(&doc, at("whichChoice", 0), "x"),
            Err(RenameError::NoName)
        );
    }
}
