//! Error recovery: one mistake gives one error at the right place, and the rest of the file
//! still parses.

use wrl_syntax::{parse, LineIndex, NodeKind};

fn errors(src: &str) -> Vec<(u32, u32, String)> {
    let tree = parse(src.as_bytes().to_vec());
    let index = LineIndex::new(tree.text());
    tree.errors()
        .into_iter()
        .map(|e| {
            let (line, col) = index.line_col(tree.text(), e.start);
            (line, col, e.message)
        })
        .collect()
}

fn top_level_nodes(src: &str) -> usize {
    let tree = parse(src.as_bytes().to_vec());
    let n = tree
        .root()
        .child_nodes()
        .filter(|n| n.kind() == NodeKind::Node)
        .count();
    n
}

#[test]
fn a_missing_bracket_is_one_error_and_later_nodes_survive() {
    let src = "#VRML V2.0 utf8\nTransform { children [ Shape { geometry Box { } }\n}\nShape { }\nGroup { }\n";
    assert_eq!(
        errors(src),
        vec![(
            2,
            50,
            "expected ']' to close the value list before '}'".to_string()
        )]
    );
    assert_eq!(top_level_nodes(src), 3);
}

#[test]
fn a_missing_brace_inside_a_list_does_not_cascade() {
    let src =
        "#VRML V2.0 utf8\nGroup { children [ Shape { geometry Box { size 1 1 1 } ] }\nShape {}\n";
    let errs = errors(src);
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert_eq!(
        (errs[0].0, errs[0].1),
        (2, 55),
        "right after the Shape's last token"
    );
    assert_eq!(top_level_nodes(src), 2);
}

#[test]
fn garbage_in_a_body_is_skipped_to_the_next_field() {
    let src = "#VRML V2.0 utf8\nTransform { translation 1 2 3 \"oops\" 4 5 rotation 0 1 0 1 }\n";
    let errs = errors(src);
    assert_eq!(
        errs,
        vec![(2, 31, "expected a field name, found a string".to_string())]
    );
}

#[test]
fn every_value_form_parses_cleanly() {
    let src = r#"#VRML V2.0 utf8
PROTO P [ field SFInt32 n 0x1F field MFString s [ "a" "b\"c" ] eventIn SFTime t exposedField SFNode k NULL ] {
  Group { children IS k }
}
EXTERNPROTO E [ field SFBool b eventOut SFTime o ] [ "e.wrl#E", "urn:e" ]
DEF S Script { field SFFloat f -1.5e-3 eventIn SFBool go url "javascript: function go(v) { }" directOutput TRUE }
Transform { translation 1, 2, 3 children [ USE S P { n 3 s "one" } E { b FALSE } ] }
ROUTE S.f TO S.go
PixelTexture { image 2 1 3 0xFF0000 0x00FF00 }
"#;
    assert_eq!(errors(src), vec![]);
}

#[test]
fn x3d_statements_parse() {
    let src = "#X3D V3.2 utf8\nPROFILE Immersive\nCOMPONENT HAnim:1\nMETA \"author\" \"me\"\nUNIT length km 1000\nIMPORT I.e AS f\nEXPORT T AS u\nDEF T Transform { inputOutput SFVec3f v 1 2 3 }\n";
    assert_eq!(errors(src), vec![]);
}

#[test]
fn unterminated_string_stops_at_its_line() {
    let src = "#VRML V2.0 utf8\nWorldInfo { title \"abc\n}\nShape { }\n";
    let errs = errors(src);
    assert_eq!(errs[0], (2, 19, "string has no closing '\"'".to_string()));
    assert_eq!(top_level_nodes(src), 2);
}

#[test]
fn absurd_nesting_is_one_error_not_a_stack_overflow() {
    let depth = 100_000;
    let mut src = String::from("#VRML V2.0 utf8\n");
    for _ in 0..depth {
        src.push_str("Group { children [ ");
    }
    for _ in 0..depth {
        src.push_str("] } ");
    }
    let tree = parse(src.clone().into_bytes());
    assert!(tree.print() == src.as_bytes());
    let errs = tree.errors();
    assert_eq!(errs.len(), 1, "{:?}", &errs[..errs.len().min(3)]);
    assert!(errs[0].message.contains("deeper than"));
    let (edit, new) = wrl_syntax::Edit::apply(src.as_bytes(), 20, 20, b" ");
    let (re, _) = wrl_syntax::reparse(&tree, &edit, new.clone());
    assert!(re.green() == parse(new).green());
}
