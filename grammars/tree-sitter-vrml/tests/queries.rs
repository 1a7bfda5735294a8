//! The query files compile against the language, and capture on a small scene what an editor
//! user would look at: the header, keywords, the DEF name, node and field types, field names,
//! numbers, strings, booleans, comments; folds; DEF/USE as definitions and references.

use std::collections::BTreeSet;

use tree_sitter::{Language, Parser, Query, QueryCursor, StreamingIterator, Tree};

const SCENE: &str = r#"#VRML V2.0 utf8
# a note
PROTO Lamp [ field SFFloat size 1 eventIn SFBool on ] {
  Group { children [ PointLight { on IS on } ] }
}
DEF Top Transform {
  translation 0 1.5 -2
  children [
    Shape { geometry Box { size 1 2 3 } }
    Anchor { url [ "a.wrl" "b.wrl" ] }
  ]
}
DEF Clock TimeSensor { loop TRUE }
Transform { children USE Top }
ROUTE Clock.isActive TO Top.set_visible
"#;

fn language() -> Language {
    tree_sitter_vrml::LANGUAGE.into()
}

fn parse(text: &str) -> Tree {
    let mut parser = Parser::new();
    parser
        .set_language(&language())
        .expect("the VRML grammar loads");
    parser
        .parse(text, None)
        .expect("no timeout or cancellation is set")
}

fn query(source: &str) -> Query {
    Query::new(&language(), source).unwrap_or_else(|e| panic!("query does not compile: {e}"))
}

/// Every capture of `source` on `text`, as (capture name, captured text, pattern index,
/// start byte).
fn captures(source: &str, text: &str) -> Vec<(String, String, usize, usize)> {
    let query = query(source);
    let tree = parse(text);
    assert!(
        !tree.root_node().has_error(),
        "{}",
        tree.root_node().to_sexp()
    );
    let mut cursor = QueryCursor::new();
    let mut matches = cursor.matches(&query, tree.root_node(), text.as_bytes());
    let mut out = Vec::new();
    while let Some(m) = matches.next() {
        for c in m.captures() {
            let name = query.capture_names()[c.index as usize].to_string();
            out.push((
                name,
                text[c.node.byte_range()].to_string(),
                m.pattern_index,
                c.node.start_byte(),
            ));
        }
    }
    out
}

fn has(caps: &[(String, String, usize, usize)], name: &str, text: &str) -> bool {
    caps.iter().any(|(n, t, _, _)| n == name && t == text)
}

#[test]
fn the_query_files_compile() {
    for (file, source) in [
        ("highlights.scm", tree_sitter_vrml::HIGHLIGHTS_QUERY),
        (
            "helix/highlights.scm",
            tree_sitter_vrml::HELIX_HIGHLIGHTS_QUERY,
        ),
        ("folds.scm", tree_sitter_vrml::FOLDS_QUERY),
        ("locals.scm", tree_sitter_vrml::LOCALS_QUERY),
    ] {
        let q = Query::new(&language(), source).unwrap_or_else(|e| panic!("queries/{file}: {e}"));
        assert!(q.pattern_count() > 0, "queries/{file} has no pattern");
    }
}

#[test]
fn highlights_capture_what_a_user_looks_at() {
    let caps = captures(tree_sitter_vrml::HIGHLIGHTS_QUERY, SCENE);
    for (name, text) in [
        ("keyword.directive", "#VRML V2.0 utf8"),
        ("comment", "# a note"),
        ("keyword", "PROTO"),
        ("type.definition", "Lamp"),
        ("keyword.modifier", "field"),
        ("keyword.modifier", "eventIn"),
        ("type.builtin", "SFFloat"),
        ("property", "size"),
        ("keyword", "IS"),
        ("keyword", "DEF"),
        ("variable", "Top"),
        ("type", "Transform"),
        ("property", "translation"),
        ("number", "1.5"),
        ("number", "-2"),
        ("string", "\"a.wrl\""),
        ("boolean", "TRUE"),
        ("keyword", "USE"),
        ("keyword", "ROUTE"),
        ("variable", "Clock"),
        ("property", "isActive"),
        ("keyword", "TO"),
        ("punctuation.bracket", "{"),
        ("punctuation.delimiter", "."),
    ] {
        assert!(has(&caps, name, text), "no @{name} on `{text}`");
    }
    // The DEF name is a name, not a type, and the node type is not a property.
    assert!(!has(&caps, "type", "Top") && !has(&caps, "property", "Transform"));
}

/// What the VS Code grammar's test checks of ROUTE and the X3D statements, under these queries:
/// a ROUTE split over lines with a comment inside, PROFILE, COMPONENT, IMPORT, EXPORT and AS,
/// and an X3D 4 header.
#[test]
fn highlights_follow_a_split_route_and_the_x3d_statements() {
    let text = "#X3D V4.0 utf8
PROFILE Immersive
COMPONENT H-Anim:1
DEF Inl Inline { url \"other.x3dv\" }
IMPORT Inl.Light AS OtherLight
DEF Local Transform {}
EXPORT Local AS Shared
ROUTE Local.translation_changed # c
  TO OtherLight.set_location
";
    let caps = captures(tree_sitter_vrml::HIGHLIGHTS_QUERY, text);
    for (name, text) in [
        ("keyword.directive", "#X3D V4.0 utf8"),
        ("keyword", "PROFILE"),
        ("module", "Immersive"),
        ("keyword", "COMPONENT"),
        // The level is part of the component's word, as the project's parser reads it.
        ("module", "H-Anim:1"),
        ("keyword", "IMPORT"),
        ("variable", "Inl"),
        ("variable", "Light"),
        ("keyword", "AS"),
        ("variable", "OtherLight"),
        ("keyword", "EXPORT"),
        ("variable", "Local"),
        ("variable", "Shared"),
        ("keyword", "ROUTE"),
        ("property", "translation_changed"),
        ("comment", "# c"),
        ("keyword", "TO"),
        ("property", "set_location"),
    ] {
        assert!(has(&caps, name, text), "no @{name} on `{text}`");
    }
    let bare = captures(tree_sitter_vrml::HIGHLIGHTS_QUERY, "#VRML V2.0\nShape {}\n");
    assert!(has(&bare, "keyword.directive", "#VRML V2.0"));
}

/// Neovim lets the last matching pattern win and tree-sitter-highlight and Helix the first, so
/// the files promise that no two patterns capture one node.
#[test]
fn no_two_highlight_patterns_capture_the_same_node() {
    for source in [
        tree_sitter_vrml::HIGHLIGHTS_QUERY,
        tree_sitter_vrml::HELIX_HIGHLIGHTS_QUERY,
    ] {
        let caps = captures(source, SCENE);
        let mut seen = std::collections::BTreeMap::new();
        for (name, text, pattern, start) in &caps {
            let first = seen
                .entry((*start, text.clone()))
                .or_insert((*pattern, name.clone()));
            assert_eq!(
                first.0, *pattern,
                "`{text}` at {start} is captured by @{} and @{name}",
                first.1
            );
        }
    }
}

#[test]
fn helix_highlights_use_helix_scopes() {
    let caps = captures(tree_sitter_vrml::HELIX_HIGHLIGHTS_QUERY, SCENE);
    for (name, text) in [
        ("keyword.directive", "#VRML V2.0 utf8"),
        ("comment", "# a note"),
        ("variable", "Top"),
        ("variable.other.member", "translation"),
        ("constant.numeric", "1.5"),
        ("constant.builtin.boolean", "TRUE"),
        ("keyword.storage.modifier", "field"),
        ("type", "Transform"),
    ] {
        assert!(has(&caps, name, text), "no @{name} on `{text}`");
    }
}

#[test]
fn folds_cover_bodies_lists_and_proto_interfaces() {
    let caps = captures(tree_sitter_vrml::FOLDS_QUERY, SCENE);
    let folded: BTreeSet<String> = caps
        .iter()
        .map(|(_, t, _, _)| t.lines().next().unwrap_or_default().trim().to_string())
        .collect();
    for first_line in [
        "[ field SFFloat size 1 eventIn SFBool on ]", // PROTO interface
        "{",                                          // PROTO body and Transform body
        "[",                                          // children list
        "{ children [ PointLight { on IS on } ] }",   // node body on one line
        "[ \"a.wrl\" \"b.wrl\" ]",                    // string list
    ] {
        assert!(
            folded.contains(first_line),
            "no fold starting `{first_line}` in {folded:?}"
        );
    }
    assert!(caps.iter().all(|(name, _, _, _)| name == "fold"));
}

#[test]
fn locals_make_def_a_definition_and_use_and_route_references() {
    let caps = captures(tree_sitter_vrml::LOCALS_QUERY, SCENE);
    assert!(has(&caps, "local.definition", "Top") && has(&caps, "local.definition", "Clock"));
    let top_refs = caps
        .iter()
        .filter(|(n, t, _, _)| n == "local.reference" && t == "Top")
        .count();
    assert_eq!(top_refs, 2, "USE Top and the ROUTE's Top");
    assert!(has(&caps, "local.reference", "Clock"));
    // The PROTO's interface declares `on`, which IS refers to in its body; each PROTO is a scope.
    assert!(has(&caps, "local.definition", "on") && has(&caps, "local.reference", "on"));
    assert!(caps
        .iter()
        .any(|(n, t, _, _)| n == "local.scope" && t.starts_with("PROTO Lamp")));
}

#[test]
fn names_keep_vrml97_identifier_characters() {
    // IdRestChars take `-`, `+`, `:` and more; a digit or sign cannot start a name.
    let text = "DEF a-b+c:1 Group {}\nUSE a-b+c:1\nROUTE x-1.y+2 TO z|3.w~4\n";
    let caps = captures(tree_sitter_vrml::LOCALS_QUERY, text);
    assert!(has(&caps, "local.definition", "a-b+c:1") && has(&caps, "local.reference", "a-b+c:1"));
    assert!(has(&caps, "local.reference", "x-1") && has(&caps, "local.reference", "z|3"));
    assert!(parse("DEF 1a Group {}\n").root_node().has_error());
    assert!(parse("DEF -a Group {}\n").root_node().has_error());
}
