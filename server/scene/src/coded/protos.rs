//! The PROTO declarations of the coded nodes (coding-spec §8.2): written once, after the
//! header, when a file gets its first coded node, and removed when its last one is decoded.

use crate::coded::kind::CodedKind;
use crate::edit::{line_end_of, TextEdit};
use crate::syntax_view::ProtoView;
use wrl_syntax::{NodeKind, Tree};

/// The coded node types.
pub const CODED_TYPES: [&str; 4] = [
    CodedKind::IndexedFaceSet.coded(),
    CodedKind::PositionInterpolator.coded(),
    CodedKind::OrientationInterpolator.coded(),
    CodedKind::PointSet.coded(),
];

/// How the coded PROTOs reach a browser (docs/coded-format.md, "Decoding in a browser").
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Decoders {
    /// Each PROTO's body holds the real node and a Script with its decoder (the default).
    #[default]
    Embed,
    /// EXTERNPROTO declarations naming a decoder file hosted once (`URL#CodedIndexedFaceSet`).
    Extern(String),
    /// The empty-bodied PROTOs of format version 1: readable by wrlc only.
    None,
}

impl Decoders {
    /// Reads `embed`, `extern:URL` or `none`.
    pub fn parse(s: &str) -> Result<Decoders, String> {
        match s {
            "embed" => Ok(Decoders::Embed),
            "none" => Ok(Decoders::None),
            _ => match s.strip_prefix("extern:") {
                Some(url) if !url.is_empty() && !url.contains('"') && !url.contains('\\') => {
                    Ok(Decoders::Extern(url.to_string()))
                }
                Some(_) => Err(format!(
                    "`{s}`: extern: takes a URL without quotes or backslashes"
                )),
                None => Err(format!("`{s}`: expected embed, extern:URL or none")),
            },
        }
    }
}

/// The declarations as the format defines them (interfaces normative), with the minimal
/// bodies of `--decoders none`.
const DECLARATIONS: [&str; 4] = [
    "PROTO CodedIndexedFaceSet [
  field SFInt32  version         1
  field SFNode   coord           NULL
  field MFInt32  coordIndex      []
  field SFFloat  pos             0
  field SFInt32  pred            0
  exposedField SFNode texCoord   NULL
  field MFInt32  texCoordIndex   []
  field SFFloat  tex             0
  field SFInt32  iso             0
  field MFInt32  dup             []
  field MFInt32  order           []
  field MFString plain           []
  exposedField SFNode color      NULL
  field MFInt32  colorIndex      []
  field SFBool   colorPerVertex  TRUE
  exposedField SFNode normal     NULL
  field MFInt32  normalIndex     []
  field SFBool   normalPerVertex TRUE
  field SFInt32  nrm             0
  field SFString data            \"\"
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
  field    SFString   data      \"\"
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
  field    SFString   data      \"\"
  eventOut SFRotation value_changed
] { OrientationInterpolator { set_fraction IS set_fraction  value_changed IS value_changed } }",
    "PROTO CodedPointSet [
  field SFInt32  version 3
  field SFNode   coord   NULL
  field SFFloat  pos     0
  exposedField SFNode color NULL
  field SFString data    \"\"
] { PointSet { color IS color } }",
];

/// Marks the block of declarations this tool writes, so decoding can remove it whole.
const BEGIN: &str = "# wrlc coded nodes (docs/coded-format.md): decode with `wrlc decode`";

/// The marker written before the declarations named a version (files coded until 2026-12).
const OLD_BEGIN: &str = "# wrlc coded nodes (coding-spec version 1): decode with `wrlc decode`";

/// The interface lines of a declaration (between `[` and `]`), in VRML97 words.
fn interface_lines(i: usize) -> impl Iterator<Item = &'static str> {
    DECLARATIONS[i]
        .lines()
        .skip(1)
        .take_while(|l| !l.starts_with(']'))
}

/// The real node each decoder Script fills, and the Script's own fields (before the IS'd
/// interface fields).
const DECODED_BODIES: [(&str, &[(&str, &str)]); 4] = [
    (
        "DEF F IndexedFaceSet { ccw IS ccw  convex IS convex  solid IS solid  creaseAngle IS creaseAngle\n    colorPerVertex IS colorPerVertex  normalPerVertex IS normalPerVertex\n    texCoord IS texCoord  color IS color  normal IS normal }",
        &[("ifs", "USE F")],
    ),
    ("DEF I PositionInterpolator { set_fraction IS set_fraction  value_changed IS value_changed }", &[("interp", "USE I")]),
    ("DEF I OrientationInterpolator { set_fraction IS set_fraction  value_changed IS value_changed }", &[("interp", "USE I")]),
    ("DEF P PointSet { color IS color }", &[("ps", "USE P")]),
];

/// The minified decoders (decoders/dist, built by decoders/build.mjs from decoders/src): the
/// CodedIndexedFaceSet one reads versions 1 and 2, the interpolator ones version 1 (within the
/// size budget, decoders/README.md). A CodedPointSet has version 3 only: its one Script is
/// in both lists.
const DECODER_SCRIPTS: [&str; 4] = [
    include_str!("../../../../decoders/dist/CodedIndexedFaceSet.js"),
    include_str!("../../../../decoders/dist/CodedPositionInterpolator.js"),
    include_str!("../../../../decoders/dist/CodedOrientationInterpolator.js"),
    include_str!("../../../../decoders/dist/CodedPointSet.js"),
];

/// The decoders that read version 3 too (the range decoder and the unpacking of `data`): a
/// type's is embedded only in files with a version 3 node of that type, and in the decoder file
/// of `extern:URL`.
const SCRIPTS_WITH_VERSION_3: [&str; 4] = [
    include_str!("../../../../decoders/dist/CodedIndexedFaceSet-v3.js"),
    include_str!("../../../../decoders/dist/CodedPositionInterpolator-v3.js"),
    include_str!("../../../../decoders/dist/CodedOrientationInterpolator-v3.js"),
    include_str!("../../../../decoders/dist/CodedPointSet.js"),
];

/// The decoder of a coded type as a VRML string's contents (`javascript:…`, with `\` and `"`
/// escaped); the one that reads version 3 too with `version_3`.
fn script_url(i: usize, version_3: bool) -> String {
    let script = if version_3 {
        SCRIPTS_WITH_VERSION_3[i]
    } else {
        DECODER_SCRIPTS[i]
    };
    let mut s = String::from("javascript:");
    for c in script.trim_end().chars() {
        if c == '"' || c == '\\' {
            s.push('\\');
        }
        s.push(c);
    }
    s
}

/// An interface line with the X3D access words, for X3D files.
fn x3d_line(l: &str) -> String {
    for (vrml, x3d_word) in [
        ("  exposedField ", "  inputOutput "),
        ("  field    ", "  initializeOnly "),
        ("  field ", "  initializeOnly "),
        ("  eventIn  ", "  inputOnly "),
        ("  eventOut ", "  outputOnly "),
    ] {
        if let Some(rest) = l.strip_prefix(vrml) {
            return format!("{x3d_word}{rest}");
        }
    }
    l.to_string()
}

/// The interface, with defaults (PROTO) or without (EXTERNPROTO, whose fields have none).
fn interface(i: usize, x3d: bool, defaults: bool) -> String {
    let mut out = String::new();
    for l in interface_lines(i) {
        let l = if defaults
            || !["field", "exposedField"]
                .iter()
                .any(|a| l.trim_start().starts_with(&format!("{a} ")))
        {
            l.trim_end()
        } else {
            l.trim_end()
                .rsplit_once(' ')
                .map_or(l, |(head, _)| head)
                .trim_end()
        };
        out.push_str(&if x3d { x3d_line(l) } else { l.to_string() });
        out.push('\n');
    }
    out
}

/// The body with the real node and its decoder Script.
fn decoded_body(i: usize, x3d: bool, version_3: bool) -> String {
    let (node, own) = DECODED_BODIES[i];
    let field = if x3d { "initializeOnly" } else { "field" };
    let mut s = format!("{{\n  {node}\n  Script {{\n    directOutput TRUE\n");
    for (name, value) in own {
        s.push_str(&format!("    {field} SFNode {name} {value}\n"));
    }
    for l in interface_lines(i) {
        // The rendering flags go to the node itself; the decoder reads everything else.
        if let ["field", ty, name, ..] = l.split_whitespace().collect::<Vec<_>>()[..] {
            if crate::coded::read::PASSED_FLAGS.contains(&name) {
                continue;
            }
            s.push_str(&format!("    {field} {ty} {name} IS {name}\n"));
        }
    }
    s.push_str(&format!(
        "    url \"{}\"\n  }}\n}}",
        script_url(i, version_3)
    ));
    s
}

/// The declaration of one coded type as `decoders` asks, with the file's line ends; with the
/// X3D access words (`initializeOnly`, `inputOnly`, `outputOnly`) for X3D files. An embedded
/// CodedIndexedFaceSet decoder reads versions 1 and 2 ([`declaration_for_version_3`] for one
/// that reads version 3 too).
pub fn declaration_with(
    type_name: &str,
    line_end: &str,
    x3d: bool,
    decoders: &Decoders,
) -> Option<String> {
    declaration_for(type_name, line_end, x3d, decoders, false)
}

/// As [`declaration_with`], with an embedded CodedIndexedFaceSet decoder that reads version 3.
pub fn declaration_for_version_3(
    type_name: &str,
    line_end: &str,
    x3d: bool,
    decoders: &Decoders,
) -> Option<String> {
    declaration_for(type_name, line_end, x3d, decoders, true)
}

fn declaration_for(
    type_name: &str,
    line_end: &str,
    x3d: bool,
    decoders: &Decoders,
    version_3: bool,
) -> Option<String> {
    let i = CODED_TYPES.iter().position(|t| *t == type_name)?;
    let text = match decoders {
        Decoders::Embed => format!(
            "PROTO {type_name} [\n{}] {}",
            interface(i, x3d, true),
            decoded_body(i, x3d, version_3)
        ),
        Decoders::None => {
            let body = DECLARATIONS[i].lines().last().expect("a body line");
            format!("PROTO {type_name} [\n{}{body}", interface(i, x3d, true))
        }
        Decoders::Extern(url) => format!(
            "EXTERNPROTO {type_name} [\n{}] [ \"{url}#{type_name}\" ]",
            interface(i, x3d, false)
        ),
    };
    Some(text.replace('\n', line_end))
}

/// The declaration of one coded type with empty bodies (the readers' view: wrlc itself decodes).
pub fn declaration(type_name: &str, line_end: &str, x3d: bool) -> Option<String> {
    declaration_with(type_name, line_end, x3d, &Decoders::None)
}

/// All the declarations as one VRML text (for readers that meet coded nodes without them).
pub fn all_declarations() -> String {
    CODED_TYPES
        .iter()
        .map(|t| declaration(t, "\n", false).expect("a coded type"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The decoder file that `extern:URL` names: a VRML97 scene that declares the coded
/// PROTOs with their decoders (`wrlc decoders`).
pub fn decoder_file() -> String {
    let mut s = String::from("#VRML V2.0 utf8\n# The decoders of wrlc's coded nodes (docs/coded-format.md). Name them in a coded file with\n# EXTERNPROTO ... [ \"<this file's URL>#CodedIndexedFaceSet\" ] (wrlc encode --decoders extern:URL).\n\n");
    for t in CODED_TYPES {
        s.push_str(
            &declaration_for_version_3(t, "\n", false, &Decoders::Embed).expect("a coded type"),
        );
        s.push_str("\n\n");
    }
    s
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
    declarations_have(tree, b"nrm")
}

/// Whether coded meshes of this file may use format version 3 (the streams in `data`): as
/// [`allows_version_2`], with a declaration that has `data` and does not embed the decoder
/// that reads versions 1 and 2 only.
pub fn allows_version_3(tree: &Tree) -> bool {
    allows_version_3_of(tree, CodedKind::IndexedFaceSet.coded())
}

/// Whether coded nodes of `type_name` in this file may be written in version 3 (the integers
/// in `data`): every declaration of the type, if any, has `data`, and none embeds the decoder
/// that does not read version 3.
pub fn allows_version_3_of(tree: &Tree, type_name: &str) -> bool {
    let Some(i) = CODED_TYPES.iter().position(|t| *t == type_name) else {
        return false;
    };
    if !declarations_of_have(tree, type_name, b"data") {
        return false;
    }
    // A type whose one Script reads version 3 (CodedPointSet) has no older one to find.
    if DECODER_SCRIPTS[i] == SCRIPTS_WITH_VERSION_3[i] {
        return true;
    }
    let without_version_3 = script_url(i, false);
    !tree
        .root()
        .child_nodes()
        .filter(|n| n.kind() == NodeKind::Proto)
        .filter(|n| {
            ProtoView(*n)
                .name()
                .is_some_and(|t| t.text() == type_name.as_bytes())
        })
        .any(|n| {
            n.text()
                .windows(without_version_3.len())
                .any(|w| w == without_version_3.as_bytes())
        })
}

/// The coded types of which this file has a node in version 3 (a `version 3` field).
pub fn version_3_types(tree: &Tree) -> Vec<&'static str> {
    CODED_TYPES
        .into_iter()
        .filter(|t| {
            crate::extract::find_nodes(tree, t).iter().any(|f| {
                f.node.field("version").is_some_and(|v| {
                    v.0.text()
                        .split(|b| b.is_ascii_whitespace())
                        .rfind(|w| !w.is_empty())
                        == Some(b"3")
                })
            })
        })
        .collect()
}

/// Whether coded meshes of this file may keep their vertex order (field `order`): as
/// [`allows_version_2`], with a declaration that has `order`.
pub fn allows_order(tree: &Tree) -> bool {
    declarations_have(tree, b"order")
}

/// Whether coded meshes of this file may pass attribute nodes bound with IS through (field
/// `plain`, with `texCoord`, `color` and `normal` exposedFields): as [`allows_version_2`], with
/// a declaration that has `plain`.
pub fn allows_plain(tree: &Tree) -> bool {
    declarations_have(tree, b"plain")
}

/// Whether every CodedIndexedFaceSet declaration of the file (none counts) has this field.
fn declarations_have(tree: &Tree, field: &[u8]) -> bool {
    declarations_of_have(tree, CodedKind::IndexedFaceSet.coded(), field)
}

/// Whether every declaration of `type_name` in the file (none counts) has this field.
fn declarations_of_have(tree: &Tree, type_name: &str, field: &[u8]) -> bool {
    tree.root()
        .child_nodes()
        .filter(|n| matches!(n.kind(), NodeKind::Proto | NodeKind::ExternProto))
        .map(ProtoView)
        .filter(|p| p.name().is_some_and(|t| t.text() == type_name.as_bytes()))
        .all(|p| {
            p.decls()
                .any(|d| d.name().is_some_and(|t| t.text() == field))
        })
}

/// The edit that declares the `needed` coded types the file does not declare yet, as
/// `decoders` asks: one block right after the header line (or at the start when there is none).
/// `version_3`: the types of which the file has a version 3 node, whose embedded decoders must
/// read it.
pub fn insert_missing(
    tree: &Tree,
    needed: &[&str],
    version_3: &[&str],
    decoders: &Decoders,
) -> Option<TextEdit> {
    let have = declared(tree);
    let missing: Vec<&str> = CODED_TYPES
        .iter()
        .copied()
        .filter(|t| needed.contains(t) && !have.iter().any(|h| h == t))
        .collect();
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
        .filter(|n| {
            n.kind() == NodeKind::Header
                || n.significant_tokens().next().is_some_and(|t| {
                    matches!(t.text(), b"PROFILE" | b"COMPONENT" | b"META" | b"UNIT")
                })
        })
        .last();
    let at = match last_head {
        Some(h) => {
            let end = h.end() as usize;
            end + text[end..]
                .iter()
                .take(2)
                .take_while(|&&b| b == b'\r' || b == b'\n')
                .count()
                .min(eol.len())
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
        block.push_str(
            &declaration_for(t, eol, x3d, decoders, version_3.contains(&t)).expect("a coded type"),
        );
        block.push_str(eol);
    }
    block.push_str(eol);
    Some(TextEdit::insert_at(at, block))
}

fn is_marker(text: &[u8]) -> bool {
    text == BEGIN.as_bytes() || text == OLD_BEGIN.as_bytes()
}

/// Edits that remove the coded-type declarations (and this tool's marker comment with the
/// line ends after each), for when no coded node is left.
pub fn remove_all(tree: &Tree) -> Vec<TextEdit> {
    let text = tree.text();
    let mut edits = Vec::new();
    let line_after = |end: usize| {
        end + text[end..]
            .iter()
            .take(2)
            .take_while(|&&b| b == b'\r' || b == b'\n')
            .count()
            .min(line_end_of(text).len())
    };
    for n in tree.root().children() {
        let remove = match n {
            wrl_syntax::SyntaxElement::Node(node)
                if matches!(node.kind(), NodeKind::Proto | NodeKind::ExternProto) =>
            {
                ProtoView(node)
                    .name()
                    .is_some_and(|t| CODED_TYPES.iter().any(|c| c.as_bytes() == t.text()))
            }
            // The marker comment; at the very start of a file without header it reads as one.
            wrl_syntax::SyntaxElement::Token(t) if t.kind() == wrl_syntax::TokenKind::Comment => {
                is_marker(t.text())
            }
            wrl_syntax::SyntaxElement::Node(node) if node.kind() == NodeKind::Header => {
                is_marker(node.text())
            }
            _ => false,
        };
        if remove {
            edits.push(TextEdit {
                start: n.start() as usize,
                end: line_after(n.end() as usize),
                insert: Vec::new(),
            });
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
    fn declarations_are_valid_vrml97_and_x3d() {
        for decoders in [
            Decoders::Embed,
            Decoders::None,
            Decoders::Extern("https://example.org/wrlc-decoders.wrl".into()),
        ] {
            for x3d in [false, true] {
                let mut text = String::from(if x3d {
                    "#X3D V3.3 utf8\nPROFILE Immersive\n"
                } else {
                    "#VRML V2.0 utf8\n"
                });
                for t in CODED_TYPES {
                    text.push_str(&declaration_with(t, "\n", x3d, &decoders).unwrap());
                    text.push('\n');
                }
                // A mesh that decodes: `check` reports what `decode` refuses.
                text.push_str("Shape { geometry CodedIndexedFaceSet { coord Coordinate { point [ 0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0 ] } coordIndex [ 2 1 1 4 1 1 4 1 4 1 4 4 4 ] pos 1.0 } }\nDEF P CodedPositionInterpolator { }\nDEF T TimeSensor { }\nROUTE T.fraction_changed TO P.set_fraction\n");
                let tree = wrl_syntax::parse(text.clone().into_bytes());
                assert_eq!(
                    crate::check(&tree),
                    vec![],
                    "{decoders:?} x3d {x3d}:\n{text}"
                );
                assert_eq!(declared(&tree), CODED_TYPES, "{decoders:?}");
                assert!(allows_version_2(&tree));
            }
        }
    }

    #[test]
    fn embedded_declarations_carry_their_decoder_scripts() {
        let d = declaration_with("CodedIndexedFaceSet", "\n", false, &Decoders::Embed).unwrap();
        assert!(
            d.contains("DEF F IndexedFaceSet")
                && d.contains("field SFNode ifs USE F")
                && d.contains("field MFInt32 coordIndex IS coordIndex")
                && d.contains("url \"javascript:"),
            "{d}"
        );
        // The decoder text is in the string with its quotes and backslashes escaped.
        let url = d
            .split_once("url \"")
            .unwrap()
            .1
            .rsplit_once("\"\n")
            .unwrap()
            .0;
        let mut unescaped = String::new();
        let mut chars = url.chars();
        while let Some(c) = chars.next() {
            if c == '"' {
                panic!("an unescaped quote in the url string");
            }
            unescaped.push(if c == '\\' { chars.next().unwrap() } else { c });
        }
        assert_eq!(
            unescaped,
            format!("javascript:{}", DECODER_SCRIPTS[0].trim_end())
        );
        let e = declaration_with(
            "CodedOrientationInterpolator",
            "\n",
            true,
            &Decoders::Extern("d.wrl".into()),
        )
        .unwrap();
        assert!(e.starts_with("EXTERNPROTO CodedOrientationInterpolator [\n  inputOnly SFFloat    set_fraction\n  initializeOnly SFInt32    version\n") && e.ends_with("] [ \"d.wrl#CodedOrientationInterpolator\" ]"), "{e}");
    }

    #[test]
    fn the_decoder_file_declares_them_all() {
        let tree = wrl_syntax::parse(decoder_file().into_bytes());
        assert_eq!(crate::check(&tree), vec![]);
        assert_eq!(declared(&tree), CODED_TYPES);
    }

    #[test]
    fn x3d_files_get_x3d_declarations_after_their_header_statements() {
        let src = "#X3D V3.2 utf8\nPROFILE Immersive\nMETA \"a\" \"b\"\nShape { }\n";
        let tree = wrl_syntax::parse(src.as_bytes().to_vec());
        let edit =
            insert_missing(&tree, &["CodedPositionInterpolator"], &[], &Decoders::None).unwrap();
        assert_eq!(edit.start, src.find("Shape").unwrap());
        let block = String::from_utf8(edit.insert.clone()).unwrap();
        assert!(
            block.contains("  inputOnly SFFloat    set_fraction")
                && block.contains("  initializeOnly SFInt32    version   1")
                && !block.contains("field"),
            "{block}"
        );
        let coded = apply_edits(tree.text(), &[edit]);
        assert_eq!(crate::check(&wrl_syntax::parse(coded)), vec![]);
    }

    #[test]
    fn inserting_then_removing_restores_the_file() {
        // (A header with no line end after it holds no node, so nothing is ever coded there.)
        for (original, decoders) in [
            "#VRML V2.0 utf8\nMETA \"k\" \"v\"\nShape { }\n",
            "#VRML V2.0 utf8\nShape { }\n",
            "#VRML V2.0 utf8\r\n\r\nShape { }\r\n",
            "#VRML V2.0 utf8\rShape { }",
            "Shape { }\n",
        ]
        .into_iter()
        .flat_map(|o| {
            [
                Decoders::Embed,
                Decoders::None,
                Decoders::Extern("d.wrl".into()),
            ]
            .map(|d| (o, d))
        }) {
            let tree = wrl_syntax::parse(original.as_bytes().to_vec());
            let edit = insert_missing(
                &tree,
                &["CodedIndexedFaceSet", "CodedOrientationInterpolator"],
                &[],
                &decoders,
            )
            .unwrap();
            let coded = apply_edits(tree.text(), &[edit]);
            let coded_tree = wrl_syntax::parse(coded.clone());
            assert_eq!(
                declared(&coded_tree),
                vec!["CodedIndexedFaceSet", "CodedOrientationInterpolator"]
            );
            assert!(
                insert_missing(&coded_tree, &["CodedIndexedFaceSet"], &[], &decoders).is_none(),
                "declared once"
            );
            assert!(allows_version_2(&coded_tree) && allows_version_2(&tree));
            let back = apply_edits(&coded, &remove_all(&coded_tree));
            assert_eq!(
                String::from_utf8(back).unwrap(),
                original,
                "from {:?}",
                String::from_utf8_lossy(&coded)
            );
        }
    }
}
