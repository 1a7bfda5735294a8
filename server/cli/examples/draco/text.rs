//! The text form of a Draco-coded mesh in a VRML file (docs/draco-comparison.md): the
//! IndexedFaceSet becomes `DracoMesh { data "BASE64" … }`, keeping its DEF name and the fields
//! Draco does not hold (`ccw`, `convex`, `solid`, `creaseAngle`) as written, and the file gets
//! one PROTO declaration, shaped like the coded nodes' `--decoders none` declarations.

use wrl_scene::edit::TextEdit;
use wrl_scene::syntax_view::NodeView;

/// The IndexedFaceSet fields whose content the Draco buffer carries.
const HELD_BY_DRACO: [&str; 10] = [
    "coord",
    "coordIndex",
    "texCoord",
    "texCoordIndex",
    "normal",
    "normalIndex",
    "normalPerVertex",
    "color",
    "colorIndex",
    "colorPerVertex",
];

pub const DECLARATION: &str = "PROTO DracoMesh [
  field SFString data        \"\"
  field SFBool   ccw         TRUE
  field SFBool   convex      TRUE
  field SFBool   solid       TRUE
  field SFFloat  creaseAngle 0
] { IndexedFaceSet { ccw IS ccw  convex IS convex  solid IS solid  creaseAngle IS creaseAngle } }
";

/// The text before and after the base64 data of the node that replaces `ifs`.
pub fn draco_node_parts(ifs: &NodeView<'_>) -> (String, String) {
    let mut head = String::new();
    if let Some(def) = ifs.def_name() {
        head.push_str("DEF ");
        head.push_str(&String::from_utf8_lossy(def.text()));
        head.push(' ');
    }
    head.push_str("DracoMesh { data \"");
    let mut tail = String::from("\"");
    for field in ifs.fields() {
        let held = field
            .name()
            .is_some_and(|n| HELD_BY_DRACO.iter().any(|h| n.text() == h.as_bytes()));
        if !held {
            tail.push(' ');
            tail.push_str(&String::from_utf8_lossy(field.0.text()));
        }
    }
    tail.push_str(" }");
    (head, tail)
}

/// The edits that put `nodes` (span start, end, replacement text) in place, with the
/// declaration at `declaration_at`; none when there is no node.
pub fn edits(declaration_at: usize, nodes: Vec<(usize, usize, String)>) -> Vec<TextEdit> {
    if nodes.is_empty() {
        return Vec::new();
    }
    let mut edits: Vec<TextEdit> = nodes
        .into_iter()
        .map(|(start, end, text)| TextEdit {
            start,
            end,
            insert: text.into_bytes(),
        })
        .collect();
    edits.push(TextEdit::insert_at(declaration_at, DECLARATION));
    edits
}

/// Standard base64 with padding (RFC 4648 §4): it needs no escaping in an SFString.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |acc, (i, &b)| acc | (u32::from(b) << (16 - 8 * i)));
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}
