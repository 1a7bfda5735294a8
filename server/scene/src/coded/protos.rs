//! The PROTO declarations of the coded nodes (coding-spec §8.2): written once, after the
//! header, when a file gets its first coded node, and removed when its last one is decoded.

use crate::edit::{line_end_of, TextEdit};
use crate::syntax_view::ProtoView;
use wrl_syntax::{NodeKind, Tree};

/// The coded node types.
pub const CODED_TYPES: [&str; 3] = ["CodedIndexedFaceSet", "CodedPositionInterpolator", "CodedOrientationInterpolator"];

/// The declarations as the format defines them (interfaces normative, minimal bodies).
const DECLARATIONS: [&str; 3] = [
    "PROTO CodedIndexedFaceSet [
  field SFInt32  version         1
  field SFNode   coord           NULL
  field MFInt32  coordIndex      []
  field SFFloat  pos             0
  field SFInt32  pred            0
  field SFNode   texCoord        NULL
  field MFInt32  texCoordIndex   []
  field SFFloat  tex             0
  field SFInt32  iso             0
  field MFInt32  dup             []
  field SFNode   color           NULL
  field MFInt32  colorIndex      []
  field SFBool   colorPerVertex  TRUE
  field SFNode   normal          NULL
  field MFInt32  normalIndex     []
  field SFBool   normalPerVertex TRUE
  field SFInt32  nrm             0
  field SFBool   ccw             TRUE
  field SFBool   convex          TRUE
  field SFBool   solid           TRUE
  field SFFloat  creaseAngle     0
] { IndexedFaceSet { ccw IS ccw  convex IS convex  solid IS solid  creaseAngle IS creaseAngle } }",
    "PROTO CodedPositionInterpolator [
  eventIn  SFFloat    set_fraction
  field    SFInt32    version   1
  field    MFFloat    key       []
  field    SFInt32    ks        0
  field    MFVec3f    keyValue  []
  field    SFFloat    pos       0
  eventOut SFVec3f    value_changed
] { PositionInterpolator { set_fraction IS set_fraction  value_changed IS value_changed } }",
    "PROTO CodedOrientationInterpolator [
  eventIn  SFFloat    set_fraction
  field    SFInt32    version   1
  field    MFFloat    key       []
  field    SFInt32    ks        0
  field    MFRotation keyValue  []
  field    SFFloat    axs       0
  field    SFFloat    ang       0
  eventOut SFRotation value_changed
] { OrientationInterpolator { set_fraction IS set_fraction  value_changed IS value_changed } }",
];

/// Marks the block of declarations this tool writes, so decoding can remove it whole.
const BEGIN: &str = "# wrlc coded nodes (coding-spec version 1): decode with `wrlc decode`";

/// The declaration of one coded type, with the file's line ends; with the X3D access words
/// (`initializeOnly`, `inputOnly`, `outputOnly`) for X3D files.
pub fn declaration(type_name: &str, line_end: &str, x3d: bool) -> Option<String> {
    let i = CODED_TYPES.iter().position(|t| *t == type_name)?;
    let text = if x3d {
        DECLARATIONS[i]
            .lines()
            .map(|l| {
                for (vrml, x3d_word) in [("  field    ", "  initializeOnly "), ("  field ", "  initializeOnly "), ("  eventIn  ", "  inputOnly "), ("  eventOut ", "  outputOnly ")] {
                    if let Some(rest) = l.strip_prefix(vrml) {
                        return format!("{x3d_word}{rest}");
                    }
                }
                l.to_string()
            })
            .collect::<Vec<_>>()
            .join("\n")
    } else {
        DECLARATIONS[i].to_string()
    };
    Some(text.replace('\n', line_end))
}

/// All three declarations as one VRML text (for readers that meet coded nodes without them).
pub fn all_declarations() -> String {
    DECLARATIONS.join("\n")
}

/// Names of the coded types that a top-level PROTO or EXTERNPROTO of the file declares.
pub fn declared(tree: &Tree) -> Vec<String> {
    tree.root()
        .child_nodes()
        .filter(|n| matches!(n.kind(), NodeKind::Proto | NodeKind::ExternProto))
        .filter_map(|n| ProtoView(n).name())
        .map(|t| t.text_lossy().into_owned())
        .filter(|name| CODED_TYPES.contains(&name.as_str()))
        .collect()
}

/// Whether coded meshes of this file may use format version 2 (normals on a grid, `nrm`, and
/// face-constant indices): the file declares no CodedIndexedFaceSet yet (the declaration
/// written will have `nrm`), or its declaration has `nrm`. A declaration written before
/// version 2 lacks it; the file's own declaration is what a VRML browser checks the node's
/// fields against, and an EXTERNPROTO of that age may name a decoder that reads version 1
/// only.
pub fn allows_version_2(tree: &Tree) -> bool {
    tree.root()
        .child_nodes()
        .filter(|n| matches!(n.kind(), NodeKind::Proto | NodeKind::ExternProto))
        .map(ProtoView)
        .filter(|p| p.name().is_some_and(|t| t.text() == b"CodedIndexedFaceSet"))
        .all(|p| p.decls().any(|d| d.name().is_some_and(|t| t.text() == b"nrm")))
}

/// The edit that declares the `needed` coded types the file does not declare yet: one block
/// right after the header line (or at the start when there is none).
pub fn insert_missing(tree: &Tree, needed: &[&str]) -> Option<TextEdit> {
    let have = declared(tree);
    let missing: Vec<&str> = CODED_TYPES.iter().copied().filter(|t| needed.contains(t) && !have.iter().any(|h| h == t)).collect();
    if missing.is_empty() {
        return None;
    }
    let text = tree.text();
    let eol = line_end_of(text);
    let x3d = crate::header::read_header(tree).0 == crate::header::Dialect::X3d;
    // After the header and any X3D header statements (PROFILE, COMPONENT, META, UNIT), which
    // must come before everything else.
    let root = tree.root();
    let last_head = root
        .child_nodes()
        .take_while(|n| matches!(n.kind(), NodeKind::Header | NodeKind::X3dStatement))
        .filter(|n| n.kind() == NodeKind::Header || n.significant_tokens().next().is_some_and(|t| matches!(t.text(), b"PROFILE" | b"COMPONENT" | b"META" | b"UNIT")))
        .last();
    let at = match last_head {
        Some(h) => {
            let end = h.end() as usize;
            end + text[end..].iter().take(2).take_while(|&&b| b == b'\r' || b == b'\n').count().min(eol.len())
        }
        None => 0,
    };
    let mut block = String::new();
    if at == text.len() && !text.is_empty() && !text.ends_with(b"\n") && !text.ends_with(b"\r") {
        block.push_str(eol);
    }
    block.push_str(BEGIN);
    block.push_str(eol);
    for t in missing {
        block.push_str(&declaration(t, eol, x3d).expect("a coded type"));
        block.push_str(eol);
    }
    block.push_str(eol);
    Some(TextEdit::insert_at(at, block))
}

/// Edits that remove the coded-type declarations (and this tool's marker comment with the
/// line ends after each), for when no coded node is left.
pub fn remove_all(tree: &Tree) -> Vec<TextEdit> {
    let text = tree.text();
    let mut edits = Vec::new();
    let line_after = |end: usize| end + text[end..].iter().take(2).take_while(|&&b| b == b'\r' || b == b'\n').count().min(line_end_of(text).len());
    for n in tree.root().children() {
        let remove = match n {
            wrl_syntax::SyntaxElement::Node(node) if matches!(node.kind(), NodeKind::Proto | NodeKind::ExternProto) => {
                ProtoView(node).name().is_some_and(|t| CODED_TYPES.iter().any(|c| c.as_bytes() == t.text()))
            }
            // The marker comment; at the very start of a file without header it reads as one.
            wrl_syntax::SyntaxElement::Token(t) if t.kind() == wrl_syntax::TokenKind::Comment => t.text() == BEGIN.as_bytes(),
            wrl_syntax::SyntaxElement::Node(node) if node.kind() == NodeKind::Header => node.text() == BEGIN.as_bytes(),
            _ => false,
        };
        if remove {
            edits.push(TextEdit { start: n.start() as usize, end: line_after(n.end() as usize), insert: Vec::new() });
        }
    }
    // The blank line the writer put after the block.
    if let Some(last) = edits.last_mut() {
        last.end = line_after(last.end);
        if last.end > text.len() {
            last.end = text.len();
        }
    }
    edits
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::edit::apply_edits;

    #[test]
    fn a_declaration_from_before_version_2_keeps_the_nodes_at_version_1() {
        let old = DECLARATIONS[0].replace("  field SFInt32  nrm             0\n", "");
        let tree = wrl_syntax::parse(format!("#VRML V2.0 utf8\n{old}\nShape {{ }}\n").into_bytes());
        assert!(!allows_version_2(&tree));
    }

    #[test]
    fn declarations_are_valid_vrml97() {
        let eol = "\n";
        let mut text = String::from("#VRML V2.0 utf8\n");
        for t in CODED_TYPES {
            text.push_str(&declaration(t, eol, false).unwrap());
            text.push('\n');
        }
        text.push_str("Shape { geometry CodedIndexedFaceSet { coordIndex [ 3 1 ] pos 0.5 } }\nDEF P CodedPositionInterpolator { }\nDEF T TimeSensor { }\nROUTE T.fraction_changed TO P.set_fraction\n");
        let tree = wrl_syntax::parse(text.into_bytes());
        assert_eq!(crate::check(&tree), vec![]);
    }

    #[test]
    fn x3d_files_get_x3d_declarations_after_their_header_statements() {
        let src = "#X3D V3.2 utf8\nPROFILE Immersive\nMETA \"a\" \"b\"\nShape { }\n";
        let tree = wrl_syntax::parse(src.as_bytes().to_vec());
        let edit = insert_missing(&tree, &["CodedPositionInterpolator"]).unwrap();
        assert_eq!(edit.start, src.find("Shape").unwrap());
        let block = String::from_utf8(edit.insert.clone()).unwrap();
        assert!(block.contains("  inputOnly SFFloat    set_fraction") && block.contains("  initializeOnly SFInt32    version   1") && !block.contains("field"), "{block}");
        let coded = apply_edits(tree.text(), &[edit]);
        assert_eq!(crate::check(&wrl_syntax::parse(coded)), vec![]);
    }

    #[test]
    fn inserting_then_removing_restores_the_file() {
        // (A header with no line end after it holds no node, so nothing is ever coded there.)
        for original in ["#VRML V2.0 utf8\nMETA \"k\" \"v\"\nShape { }\n", "#VRML V2.0 utf8\nShape { }\n", "#VRML V2.0 utf8\r\n\r\nShape { }\r\n", "#VRML V2.0 utf8\rShape { }", "Shape { }\n"] {
            let tree = wrl_syntax::parse(original.as_bytes().to_vec());
            let edit = insert_missing(&tree, &["CodedIndexedFaceSet", "CodedOrientationInterpolator"]).unwrap();
            let coded = apply_edits(tree.text(), &[edit]);
            let coded_tree = wrl_syntax::parse(coded.clone());
            assert_eq!(declared(&coded_tree), vec!["CodedIndexedFaceSet", "CodedOrientationInterpolator"]);
            assert!(insert_missing(&coded_tree, &["CodedIndexedFaceSet"]).is_none(), "declared once");
            assert!(allows_version_2(&coded_tree) && allows_version_2(&tree));
            let back = apply_edits(&coded, &remove_all(&coded_tree));
            assert_eq!(String::from_utf8(back).unwrap(), original, "from {:?}", String::from_utf8_lossy(&coded));
        }
    }
}
