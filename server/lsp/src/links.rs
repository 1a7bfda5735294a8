//! Document links: the `url` fields of the nodes that load something (Inline, Anchor,
//! ImageTexture, AudioClip, MovieTexture, Script) and EXTERNPROTO URL lists, each string a
//! link. A relative URL is resolved against the document's own URI when that is a `file:`
//! URI; a `#fragment` is kept (`"lib.wrl#Lamp"` names a PROTO in lib.wrl, and an Anchor's
//! `"#Viewpoint"` a viewpoint). What is not a place to open is skipped: `urn:` names,
//! `data:` URLs and a Script's inline `javascript:`/`ecmascript:`/`vrmlscript:` code.

use wrl_scene::syntax_view::{NodeView, Value};
use wrl_syntax::{NodeKind, SyntaxNode, TokenKind};

use crate::document::Document;

/// The node types whose `url` field is a list of links.
pub const LINKED_TYPES: [&str; 6] = [
    "Inline",
    "Anchor",
    "ImageTexture",
    "AudioClip",
    "MovieTexture",
    "Script",
];

/// URL schemes that are not something to open.
const SKIPPED_SCHEMES: [&str; 5] = ["urn", "javascript", "ecmascript", "vrmlscript", "data"];

/// One link: the string's content (without its quotes) and the URI it opens.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Link {
    pub start: u32,
    pub end: u32,
    pub target: String,
}

/// The links of a document whose URI is `base`.
pub fn links(doc: &Document, base: &str) -> Vec<Link> {
    let mut out = Vec::new();
    walk(doc.tree().root(), base, &mut out);
    out
}

fn walk(n: SyntaxNode<'_>, base: &str, out: &mut Vec<Link>) {
    match n.kind() {
        NodeKind::Node => {
            let view = NodeView(n);
            let linked = view
                .type_name()
                .is_some_and(|t| LINKED_TYPES.iter().any(|l| t.text() == l.as_bytes()));
            if linked {
                if let Some(value) = view.field("url").and_then(|f| f.value()) {
                    strings(value, base, out);
                }
            }
        }
        NodeKind::ExternProto => {
            if let Some(value) = Value::of(n) {
                strings(value, base, out);
            }
        }
        // Values hold no links of their own (nodes in them are walked below).
        NodeKind::SfValue => return,
        _ => {}
    }
    for c in n.child_nodes() {
        walk(c, base, out);
    }
}

/// A link per string of a `url` value.
fn strings(value: Value<'_>, base: &str, out: &mut Vec<Link>) {
    let holder = match value {
        Value::Sf(n) | Value::Mf(n) => n,
        _ => return,
    };
    for t in holder.significant_tokens() {
        if t.kind() != TokenKind::String || t.text().len() < 2 {
            continue;
        }
        let url = String::from_utf8_lossy(&wrl_syntax::strings::unescape(t.text())).into_owned();
        if let Some(target) = resolve(base, url.trim()) {
            out.push(Link {
                start: t.start() + 1,
                end: t.end() - 1,
                target,
            });
        }
    }
}

/// The scheme of a URL (`http` of `http://...`), if it has one.
fn scheme(url: &str) -> Option<&str> {
    let (scheme, _) = url.split_once(':')?;
    let mut chars = scheme.chars();
    let first = chars.next()?;
    (first.is_ascii_alphabetic()
        && chars.all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
        // A Windows drive letter (C:\...) is a path, not a scheme.
        && scheme.len() > 1)
        .then_some(scheme)
}

/// The URI a `url` string opens from a document at `base`; `None` for what is not a place to
/// open, and for a relative URL when `base` is not a `file:` URI.
pub fn resolve(base: &str, url: &str) -> Option<String> {
    if url.is_empty() {
        return None;
    }
    if let Some(s) = scheme(url) {
        if SKIPPED_SCHEMES.iter().any(|k| s.eq_ignore_ascii_case(k)) {
            return None;
        }
        return Some(escape(url));
    }
    let rest = base.strip_prefix("file://")?;
    // file:///a/b.wrl, or file://host/a/b.wrl: the path starts at the first slash after it.
    let path_at = rest.find('/')?;
    let (authority, base_path) = rest.split_at(path_at);
    let base_path = base_path.split(['#', '?']).next().unwrap_or(base_path);
    let (url_path, fragment) = match url.split_once('#') {
        Some((p, f)) => (p, Some(f)),
        None => (url, None),
    };
    let url_path = url_path.replace('\\', "/");
    let joined = if url_path.is_empty() {
        // "#Viewpoint": a place in this document.
        base_path.to_string()
    } else if url_path.starts_with('/') {
        url_path
    } else {
        let dir = &base_path[..base_path.rfind('/').map_or(0, |i| i + 1)];
        format!("{dir}{}", escape(&url_path))
    };
    let mut target = format!("file://{authority}{}", normalize(&joined));
    if let Some(f) = fragment {
        target.push('#');
        target.push_str(&escape(f));
    }
    Some(target)
}

/// `.` and `..` segments taken out of an absolute path.
fn normalize(path: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    let segments: Vec<&str> = path.split('/').collect();
    let last = segments.len().saturating_sub(1);
    for (i, seg) in segments.iter().enumerate() {
        match *seg {
            "." => {}
            ".." => {
                if parts.len() > 1 {
                    parts.pop();
                }
            }
            _ => parts.push(seg),
        }
        // A path that ends in `.` or `..` names a directory.
        if i == last && (*seg == "." || *seg == "..") {
            parts.push("");
        }
    }
    parts.join("/")
}

/// Percent-escapes what a URI may not hold as written (spaces, quotes, non-ASCII); what is
/// escaped already stays as it is.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for b in s.bytes() {
        let keep = b.is_ascii_alphanumeric() || b"-._~:/?#[]@!$&'()*+,;=%".contains(&b);
        if keep {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "file:///home/me/scenes/city.wrl";

    #[test]
    fn relative_urls_resolve_against_the_document() {
        assert_eq!(
            resolve(BASE, "house.wrl").as_deref(),
            Some("file:///home/me/scenes/house.wrl")
        );
        assert_eq!(
            resolve(BASE, "../lib/protos.wrl#Lamp").as_deref(),
            Some("file:///home/me/lib/protos.wrl#Lamp")
        );
        assert_eq!(
            resolve(BASE, "./tex/brick wall.png").as_deref(),
            Some("file:///home/me/scenes/tex/brick%20wall.png")
        );
        assert_eq!(
            resolve(BASE, "#Entrance").as_deref(),
            Some("file:///home/me/scenes/city.wrl#Entrance")
        );
        assert_eq!(
            resolve(BASE, "/srv/a.wrl").as_deref(),
            Some("file:///srv/a.wrl")
        );
        assert_eq!(
            resolve(BASE, "http://example.org/a.wrl").as_deref(),
            Some("http://example.org/a.wrl")
        );
        // Not a file document: a relative URL has nothing to resolve against.
        assert_eq!(resolve("untitled:Untitled-1", "house.wrl"), None);
        for skipped in [
            "urn:web3d:media:textures/x.png",
            "javascript: function f() {}",
            "ECMAScript:function g() {}",
            "data:image/png;base64,AAAA",
            "",
        ] {
            assert_eq!(resolve(BASE, skipped), None, "{skipped}");
        }
    }

    #[test]
    fn url_fields_and_externproto_lists_are_links() {
        let text = r##"#VRML V2.0 utf8
EXTERNPROTO Lamp [ field SFColor c ] [ "lib.wrl#Lamp", "urn:x:lamp" ]
Inline { url "house.wrl" }
Anchor { url [ "#Door" "other.wrl" ] children Shape { appearance Appearance { texture ImageTexture { url "brick.png" } } } }
Script { url "javascript: function f() {}" }
Text { string "not.a.link" }
"##;
        let doc = Document::new(text, 1);
        let found = links(&doc, BASE);
        let shown: Vec<(&str, &str)> = found
            .iter()
            .map(|l| (&text[l.start as usize..l.end as usize], l.target.as_str()))
            .collect();
        assert_eq!(
            shown,
            [
                ("lib.wrl#Lamp", "file:///home/me/scenes/lib.wrl#Lamp"),
                ("house.wrl", "file:///home/me/scenes/house.wrl"),
                ("#Door", "file:///home/me/scenes/city.wrl#Door"),
                ("other.wrl", "file:///home/me/scenes/other.wrl"),
                ("brick.png", "file:///home/me/scenes/brick.png"),
            ]
        );
    }
}
