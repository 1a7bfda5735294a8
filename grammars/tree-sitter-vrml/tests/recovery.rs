//! Error recovery: a typo inside one statement leaves the other statements of the file as
//! they were. Every token of a small scene is deleted in turn, every token gets a stray `'`
//! after it, and every lowercase word is doubled; each time the statements other than the
//! edited one must still be in the tree, whole and without errors.

use tree_sitter::{Node, Parser};

const SCENE: &str = r#"#VRML V2.0 utf8
# a scene with one of everything
PROTO Lamp [
  field SFColor color 1 1 0
  exposedField SFBool on TRUE
  eventIn SFTime toggle
] {
  Group { children [ PointLight { color IS color on IS on } ] }
}
EXTERNPROTO Far [ field SFFloat size ] [ "far.wrl#Far" "urn:x:far" ]
DEF Top Transform {
  translation 0 1.5 -2
  children [
    Shape {
      appearance Appearance { material DEF Red Material { diffuseColor 1 0 0 } }
      geometry IndexedFaceSet {
        coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] }
        coordIndex [ 0 1 2 -1 ]
      }
    }
    DEF L Lamp { on FALSE }
  ]
}
DEF Clock TimeSensor { cycleInterval 2 loop TRUE }
DEF S Script {
  eventIn SFFloat tick
  eventOut SFColor color_changed
  url "javascript: function tick(f) { color_changed = new SFColor(f, 0, 0); }"
}
ROUTE Clock.fraction_changed TO S.tick
Shape { appearance Appearance { material USE Red } geometry Sphere { radius 0.5 } }
DEF End WorldInfo { title "the end" info [ "one" "two" ] }
"#;

fn parser() -> Parser {
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_vrml::LANGUAGE.into())
        .expect("the VRML grammar loads");
    parser
}

fn leaves<'t>(node: Node<'t>, out: &mut Vec<Node<'t>>) {
    if node.child_count() == 0 {
        out.push(node);
        return;
    }
    let mut cursor = node.walk();
    for child in node.children(&mut cursor) {
        leaves(child, out);
    }
}

/// The top-level statements: kind, start, end and first line (comments and the header left
/// out).
fn statements(text: &str) -> Vec<(String, usize, usize, String)> {
    let tree = parser().parse(text, None).expect("a tree");
    let root = tree.root_node();
    let mut cursor = root.walk();
    root.named_children(&mut cursor)
        .filter(|n| !matches!(n.kind(), "comment" | "header"))
        .map(|n| {
            let first_line = text[n.byte_range()]
                .lines()
                .next()
                .unwrap_or_default()
                .to_string();
            (
                n.kind().to_string(),
                n.start_byte(),
                n.end_byte(),
                first_line,
            )
        })
        .collect()
}

/// Every error-free node of a tree, as (kind, start, end).
fn clean_nodes(node: Node<'_>, out: &mut Vec<(String, usize, usize)>) {
    if !node.has_error() {
        out.push((node.kind().to_string(), node.start_byte(), node.end_byte()));
    }
    let mut cursor = node.walk();
    for child in node.named_children(&mut cursor) {
        clean_nodes(child, out);
    }
}

/// Replaces `at..end` of `SCENE` with `insert` and returns the statements, other than the
/// edited one, that the parse no longer has whole and without errors, anywhere in the tree
/// (a deleted `}` rightly puts the statements after it inside the node it leaves open).
/// `after_may_go(i)` lets the i-th statement after the edited one go.
fn damage(
    at: usize,
    end: usize,
    insert: &str,
    after_may_go: impl Fn(usize) -> bool,
) -> Vec<String> {
    let edited = format!("{}{insert}{}", &SCENE[..at], &SCENE[end..]);
    let shift = insert.len() as isize - (end - at) as isize;
    let tree = parser().parse(&edited, None).expect("a tree");
    let mut clean = Vec::new();
    clean_nodes(tree.root_node(), &mut clean);
    let statements = statements(SCENE);
    let Some(hit) = statements
        .iter()
        .position(|(_, s, e, _)| *s <= end && at <= *e)
    else {
        return Vec::new();
    };
    let moved = |x: usize| {
        if x >= end {
            (x as isize + shift) as usize
        } else {
            x
        }
    };
    let mut lost = Vec::new();
    for (i, (kind, start, stop, line)) in statements.iter().enumerate() {
        if i == hit || (i > hit && after_may_go(i - hit)) {
            continue;
        }
        if !clean
            .iter()
            .any(|(k, s, e)| k == kind && *s == moved(*start) && *e == moved(*stop))
        {
            lost.push(line.clone());
        }
    }
    lost
}

fn tokens() -> Vec<(usize, usize, &'static str)> {
    let tree = parser().parse(SCENE, None).expect("a tree");
    let mut nodes = Vec::new();
    leaves(tree.root_node(), &mut nodes);
    nodes
        .iter()
        .filter(|n| !matches!(n.kind(), "header" | "comment"))
        .map(|n| (n.start_byte(), n.end_byte(), &SCENE[n.byte_range()]))
        .collect()
}

#[test]
fn the_scene_parses_cleanly() {
    let tree = parser().parse(SCENE, None).expect("a tree");
    assert!(
        !tree.root_node().has_error(),
        "{}",
        tree.root_node().to_sexp()
    );
    assert_eq!(statements(SCENE).len(), 8);
}

#[test]
fn a_deleted_token_breaks_only_its_own_statement() {
    let mut bad = Vec::new();
    for (a, b, text) in tokens() {
        // A deleted closing bracket may leave a statement after it inside a body that cannot
        // hold it (a node inside a Script's body): only the statements before are checked.
        let closer = matches!(text, "}" | "]");
        let lost = damage(a, b, "", |_| closer);
        if !lost.is_empty() {
            bad.push(format!("deleting {text:?} at {a}: lost {lost:?}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn a_stray_character_breaks_only_its_own_statement() {
    let mut bad = Vec::new();
    for (_, b, text) in tokens() {
        let lost = damage(b, b, "'", |_| false);
        if !lost.is_empty() {
            bad.push(format!("a ' after {text:?} at {b}: lost {lost:?}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn a_doubled_word_breaks_only_its_own_statement() {
    // (A misspelt name is no syntax error at all: the checker, not the grammar, knows the node
    // and field names. A doubled field name or value word is one.)
    let mut bad = Vec::new();
    for (a, b, text) in tokens() {
        if text.starts_with(|c: char| c.is_ascii_lowercase())
            && text.len() > 2
            && !matches!(text, "field" | "exposedField" | "eventIn" | "eventOut")
        {
            let lost = damage(a, b, &format!("{text} {text}"), |_| false);
            if !lost.is_empty() {
                bad.push(format!("doubling {text:?} at {a}: lost {lost:?}"));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
