//! Folding ranges: nodes, PROTO interfaces and bodies, value lists and number arrays. A number
//! array folds to a summary such as `⟨2,048 points⟩`, counted from the array token's scan
//! (its numbers are never read) and the field's numbers per value. A coded node, and its
//! arrays, fold to the node's summary instead, such as `⟨26 polygons · 17 points · 6 bits⟩`:
//! what it decodes to, from the node alone.

use std::hash::{Hash, Hasher};

use wrl_scene::field_type::FieldType;
use wrl_scene::node_summary::{self, Grid, Kind};
use wrl_scene::syntax_view::{text_of, DeclView, FieldView, NodeView};
use wrl_syntax::{NodeKind, SyntaxElement, SyntaxNode, SyntaxToken, TokenKind};

use crate::display::thousands;
use crate::document::Document;
use crate::document_cache::DocumentCache;
use crate::members;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum FoldKind {
    /// A node body, a PROTO body or interface, a list of values.
    Region,
    /// A number array.
    Array,
    Comment,
}

/// A foldable byte range; `collapsed_text` is what to show in its place, when it says more
/// than the brackets.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Fold {
    pub start: u32,
    pub end: u32,
    pub kind: FoldKind,
    pub collapsed_text: Option<String>,
}

/// The folds of a document, every coded node summarized afresh.
pub fn folding_ranges(doc: &Document) -> Vec<Fold> {
    folding_ranges_with(doc, &DocumentCache::default())
}

/// The folds of a document, with the coded-node summaries kept in the document's `cache`.
pub fn folding_ranges_with(doc: &Document, cache: &DocumentCache) -> Vec<Fold> {
    let mut out = Vec::new();
    walk(doc, cache, doc.tree().root(), None, None, &mut out);
    out
}

/// `owner` is the node whose body `n` is in, when `n` is a body item; `coded` the summary of
/// the coded node `n` is inside, if any.
fn walk(
    doc: &Document,
    cache: &DocumentCache,
    n: SyntaxNode<'_>,
    owner: Option<SyntaxNode<'_>>,
    coded: Option<&str>,
    out: &mut Vec<Fold>,
) {
    let own_summary = (n.kind() == NodeKind::Node && coded.is_none())
        .then(|| coded_summary(NodeView(n), cache))
        .flatten();
    let coded = own_summary.as_deref().or(coded);
    match n.kind() {
        NodeKind::Node | NodeKind::Proto | NodeKind::ExternProto => {
            // A coded node folds to its summary too: its arrays are written on few long lines,
            // so the node is often the only fold it has.
            out.push(Fold {
                start: n.start(),
                end: n.end(),
                kind: FoldKind::Region,
                collapsed_text: own_summary.clone(),
            });
        }
        NodeKind::MfValue | NodeKind::Interface => {
            out.push(Fold {
                start: n.start(),
                end: n.end(),
                kind: FoldKind::Region,
                collapsed_text: None,
            });
        }
        NodeKind::ProtoBody => {
            out.push(Fold {
                start: n.start(),
                end: n.end(),
                kind: FoldKind::Region,
                collapsed_text: None,
            });
        }
        NodeKind::Field | NodeKind::InterfaceDecl => {
            for c in n.children() {
                if let SyntaxElement::Token(t) = c {
                    if t.kind() == TokenKind::NumArray {
                        let ty = if n.kind() == NodeKind::Field {
                            let name = FieldView(n).name().map(|t| text_of(&t));
                            owner
                                .zip(name)
                                .and_then(|(o, name)| members::member(doc, o, &name))
                                .and_then(|m| m.ty)
                        } else {
                            DeclView(n)
                                .type_token()
                                .and_then(|t| FieldType::from_name(&text_of(&t)))
                        };
                        let field = if n.kind() == NodeKind::Field {
                            FieldView(n).name()
                        } else {
                            DeclView(n).name()
                        };
                        let field = field.map(|t| text_of(&t));
                        let mut fold = array_fold(&t, ty, field.as_deref().unwrap_or(""));
                        if let Some(c) =
                            coded.filter(|_| CODED_ARRAYS.contains(&field.as_deref().unwrap_or("")))
                        {
                            fold.collapsed_text = Some(c.to_string());
                        }
                        out.push(fold);
                    }
                }
            }
        }
        _ => {}
    }
    let child_owner = match n.kind() {
        NodeKind::Node => Some(n),
        NodeKind::Body => owner,
        _ => None,
    };
    for c in n.child_nodes() {
        walk(doc, cache, c, child_owner, coded, out);
    }
}

/// The arrays that hold a coded node's coded data (its colors and normals are plain).
const CODED_ARRAYS: [&str; 6] = [
    "point",
    "coordIndex",
    "texCoordIndex",
    "dup",
    "key",
    "keyValue",
];

/// What a coded node decodes to, in one line: `⟨26 polygons · 17 points · 6 bits⟩`,
/// `⟨120 keys · 12 bits⟩`, `⟨120 keys · axes 9 bits · angles 7 bits⟩`; `None` for other
/// nodes and for a coded node that does not decode.
///
/// Folds are asked for after every edit, and the summary decodes the node: for a big coded
/// file that is most of a second, while hashing the text again costs a few milliseconds. So
/// summaries are kept in `cache` by the node's text, on which alone they depend.
pub fn coded_summary(view: NodeView<'_>, cache: &DocumentCache) -> Option<String> {
    let ty = text_of(&view.type_name()?);
    if !matches!(Kind::of_type(&ty), Some((_, true))) {
        return None;
    }
    let text = view.0.text();
    let key = {
        let mut h = std::hash::DefaultHasher::new();
        text.hash(&mut h);
        (h.finish(), text.len())
    };
    cache.summary(key, || summarize(&view))
}

fn summarize(view: &NodeView<'_>) -> Option<String> {
    let h = node_summary::header(view)?;
    let count = |n: usize, unit: &str| {
        format!(
            "{} {}",
            thousands(n as u64),
            if n == 1 {
                singular(unit)
            } else {
                unit.to_string()
            }
        )
    };
    let mut parts = match h.kind {
        Kind::Mesh => vec![count(h.items, "polygons"), count(h.points, "points")],
        Kind::Position | Kind::Orientation => vec![count(h.items, "keys")],
        Kind::Points => vec![count(h.points, "points")],
    };
    for q in &h.quantized {
        let what = match q.field {
            "tex" => "tex ",
            "axs" => "axes ",
            "ang" => "angles ",
            _ => "",
        };
        parts.push(match (q.grid, q.bits) {
            (Grid::Raw, _) | (_, None) => format!("{what}raw"),
            (Grid::Decimal(_), Some(b)) => format!("{what}{} lossless", count(b as usize, "bits")),
            (Grid::Step(_), Some(b)) => format!("{what}{}", count(b as usize, "bits")),
        });
    }
    if h.normal_grid > 0 {
        parts.push(format!(
            "normals {:.1}°",
            wrl_scene::node_summary::normal_grid_turn_degrees(h.normal_grid)
        ));
    }
    Some(format!("⟨{}⟩", parts.join(" · ")))
}

fn array_fold(t: &SyntaxToken<'_>, ty: Option<FieldType>, field: &str) -> Fold {
    let count = t.array_info().count as u64;
    Fold {
        start: t.start(),
        end: t.end(),
        kind: FoldKind::Array,
        collapsed_text: Some(summary(count, ty, field)),
    }
}

/// `⟨2,048 points⟩`: values of the field's type, or plain numbers when the count does not
/// divide (or the type is not known).
pub fn summary(count: u64, ty: Option<FieldType>, field: &str) -> String {
    let per = ty.map_or(0, |t| t.numbers_per_value() as u64);
    let (n, unit) = match ty {
        Some(t) if per > 0 && count.is_multiple_of(per) => (count / per, unit_name(t, field)),
        _ => (count, "numbers"),
    };
    let unit = if n == 1 {
        singular(unit)
    } else {
        unit.to_string()
    };
    format!("⟨{} {unit}⟩", thousands(n))
}

fn unit_name(ty: FieldType, field: &str) -> &'static str {
    match (field, ty.single()) {
        ("key", _) => "keys",
        (f, _) if f.ends_with("Index") => "indices",
        ("vector", _) => "normals",
        ("color", _) | (_, FieldType::SFColor) => "colors",
        ("height", _) => "heights",
        (_, FieldType::SFVec3f) | (_, FieldType::SFVec2f) => "points",
        (_, FieldType::SFRotation) => "rotations",
        (_, FieldType::SFInt32) => "integers",
        (_, FieldType::SFTime) => "times",
        _ => "values",
    }
}

fn singular(unit: &str) -> String {
    match unit {
        "indices" => "index".to_string(),
        u => u.strip_suffix('s').unwrap_or(u).to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_nodes_lists_and_arrays_with_summaries() {
        let mut src = String::from("#VRML V2.0 utf8\nPROTO P [\n  field MFVec2f pts [ 0 0\n 1 1 ]\n] {\n  Group { }\n}\nShape {\n  geometry IndexedFaceSet {\n    coord Coordinate { point [\n");
        for i in 0..2048 {
            src.push_str(&format!("      {i} 0 1,\n"));
        }
        src.push_str("    ] }\n    coordIndex [ 0 1 2 -1\n 2 3 4 -1 ]\n  }\n}\nGroup { children [\n Shape { } ] }\n");
        let doc = Document::new(&src, 1);
        let folds = folding_ranges(&doc);
        let texts: Vec<&str> = folds
            .iter()
            .filter_map(|f| f.collapsed_text.as_deref())
            .collect();
        assert_eq!(texts, ["⟨2 points⟩", "⟨2,048 points⟩", "⟨8 indices⟩"]);
        let regions = folds.iter().filter(|f| f.kind == FoldKind::Region).count();
        // PROTO, its interface, its body, Group, Shape, IFS, Coordinate, Group, MF list, Shape.
        assert_eq!(regions, 10, "{folds:#?}");
        let point = folds
            .iter()
            .find(|f| f.collapsed_text.as_deref() == Some("⟨2,048 points⟩"))
            .unwrap();
        assert!(
            src[point.start as usize..point.end as usize].starts_with('[')
                && src[..point.end as usize].ends_with(']')
        );
    }

    #[test]
    fn coded_arrays_fold_to_the_node_summary() {
        let cube = |pos: &str| {
            format!(
                "#VRML V2.0 utf8\nShape {{ geometry CodedIndexedFaceSet {{\n  coord Coordinate {{ point [0 1 0 -1 0 0 0 -1 0 0 0 -1\n 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0] }}\n  coordIndex [2 1 1 4 1 1 4\n 1 4 1 4 4 4]\n  color Color {{ color [ 1 0 0,\n 0 1 0 ] }}\n  pos {pos}\n}} }}\n"
            )
        };
        let texts = |src: String| -> Vec<String> {
            folding_ranges(&Document::new(&src, 1))
                .into_iter()
                .filter_map(|f| f.collapsed_text)
                .collect()
        };
        let s = "⟨6 polygons · 8 points · 1 bit⟩";
        // The node, then its point and coordIndex arrays; the colors are plain: they keep
        // their own count.
        assert_eq!(texts(cube("1.0")), [s, s, s, "⟨2 colors⟩"]);
        assert_eq!(
            texts(cube("1.0")),
            [s, s, s, "⟨2 colors⟩"],
            "the same from the cache"
        );
        let raw = "⟨6 polygons · 8 points · raw⟩";
        assert_eq!(texts(cube("0")), [raw, raw, raw, "⟨2 colors⟩"]);
        // A coded node that does not decode: plain counts.
        // (No PROTO declares the coded type here, so coordIndex has no known type.)
        assert_eq!(
            texts(cube("-12")),
            ["⟨8 points⟩", "⟨13 numbers⟩", "⟨2 colors⟩"]
        );
    }

    #[test]
    fn a_coded_point_set_folds_to_its_count_and_bits() {
        // docs/coded-format.md §15.4.
        let src = "#VRML V2.0 utf8\nShape {\n  geometry DEF Stars CodedPointSet {\n    color Color { color [ 1 0 0, 0 1 0, 0 0 1, 1 1 1 ] }\n    coord Coordinate { point [0.0 0.0 0.0] }\n    version 3\n    pos 1.0\n    data \"YhMFEAAAAA\"\n  }\n}\n";
        let texts: Vec<String> = folding_ranges(&Document::new(src, 1))
            .into_iter()
            .filter_map(|f| f.collapsed_text)
            .collect();
        assert!(
            texts.contains(&"⟨4 points · 2 bits⟩".to_string()),
            "{texts:?}"
        );
        assert!(texts.contains(&"⟨4 colors⟩".to_string()), "{texts:?}");
    }

    #[test]
    fn a_version_2_mesh_says_how_far_its_normals_may_turn() {
        let src = "#VRML V2.0 utf8\nShape { geometry CodedIndexedFaceSet {\n  version 2\n  coord Coordinate { point [0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0] }\n  coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4]\n  pos 1.0\n  normal Normal { vector [50 0 0 0 50 0] }\n  nrm 50\n  normalIndex [0 1 0 1 0 1]\n} }\n";
        let texts: Vec<String> = folding_ranges(&Document::new(src, 1))
            .into_iter()
            .filter_map(|f| f.collapsed_text)
            .collect();
        assert_eq!(
            texts[0], "⟨6 polygons · 8 points · 1 bit · normals 1.0°⟩",
            "{texts:?}"
        );
    }

    #[test]
    fn summaries() {
        assert_eq!(summary(7, Some(FieldType::MFVec3f), "point"), "⟨7 numbers⟩");
        assert_eq!(
            summary(8, Some(FieldType::MFRotation), "keyValue"),
            "⟨2 rotations⟩"
        );
        assert_eq!(summary(3, Some(FieldType::MFFloat), "key"), "⟨3 keys⟩");
        assert_eq!(
            summary(1, Some(FieldType::MFInt32), "coordIndex"),
            "⟨1 index⟩"
        );
        assert_eq!(summary(3, Some(FieldType::MFColor), "color"), "⟨1 color⟩");
        assert_eq!(summary(5, None, "x"), "⟨5 numbers⟩");
    }
}
