//! Hover: what a node type, a field, a DEF/USE name, a PROTO or an IS target is. On the type
//! name of a mesh or interpolator, plain or coded, also what its data is and what coding
//! makes of it ([`crate::node_hover`]).

use std::hash::{Hash, Hasher};

use wrl_scene::encode::EncodeOptions;
use wrl_scene::field_type::Origin;
use wrl_scene::node_summary::{self, Kind};
use wrl_scene::node_table::NodeDef;
use wrl_scene::stats::SceneStats;
use wrl_scene::syntax_view::{text_of, FieldView, NodeView};
use wrl_syntax::{NodeKind, SyntaxNode, SyntaxToken};

use crate::display::summary;
use crate::document::Document;
use crate::document_cache::DocumentCache;
use crate::locate;
use crate::members::{self, MemberInfo};
use crate::node_hover;
use wrl_scene::names::{ProtoEntry, Role, Symbol, TypeRef};

/// A hover: the range of the name it is about and Markdown text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HoverInfo {
    pub range: (u32, u32),
    pub markdown: String,
}

/// What the client can show.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HoverOptions {
    /// The client renders Markdown (hover `contentFormat` has it): meshes get a thumbnail
    /// as a PNG data URI.
    pub images: bool,
}

/// The hover at `offset`, with no images, made afresh.
pub fn hover(doc: &Document, offset: u32) -> Option<HoverInfo> {
    hover_with(
        doc,
        offset,
        HoverOptions::default(),
        &DocumentCache::default(),
    )
}

/// The hover at `offset`; mesh and interpolator hovers are kept in the document's `cache`.
pub fn hover_with(
    doc: &Document,
    offset: u32,
    options: HoverOptions,
    cache: &DocumentCache,
) -> Option<HoverInfo> {
    let root = doc.tree().root();
    let tok = locate::name_at(root, offset)?;
    let range = (tok.start(), tok.end());
    let mut markdown = from_index(doc, &tok).or_else(|| from_tree(doc, root, &tok))?;
    if let Some(node) = root.ancestors_at(tok.start()).last().filter(|n| {
        n.kind() == NodeKind::Node
            && NodeView(**n)
                .type_name()
                .is_some_and(|t| t.start() == tok.start())
    }) {
        if let Some(stats) = stats_markdown(doc, *node, options, cache) {
            markdown.push_str("\n\n---\n\n");
            markdown.push_str(&stats);
        }
    }
    Some(HoverInfo { range, markdown })
}

/// The Table 1/2/3 row of a mesh or interpolator, plain or coded (the row of the node it
/// decodes to), then its sizes, quantization error, and for a coded node a preview of what
/// it decodes to. A coded node is decoded and measured alone, never the whole document.
///
/// A big node takes most of a second to decode or code and gzip, and a client asks again
/// whenever the pointer rests on it: the hover is kept in `cache`, by a hash of what it
/// depends on. Errors (None) are not kept.
fn stats_markdown(
    doc: &Document,
    node: SyntaxNode<'_>,
    options: HoverOptions,
    cache: &DocumentCache,
) -> Option<String> {
    let view = NodeView(node);
    let ty = text_of(&view.type_name()?);
    let (kind, coded) = Kind::of_type(&ty)?;
    if coded {
        return cache.hover(coded_key(doc, &view, options), || {
            coded_stats_markdown(doc, &view, kind, options)
        });
    }
    cache.hover(plain_key(doc, &view, options), || {
        let stats = node_summary::plain_row_stats(
            doc.tree(),
            &view,
            &doc.coding_options(&EncodeOptions::default()),
        );
        let mut s = row_markdown(&stats, kind, None, false)?;
        s.push_str("\n\n");
        s.push_str(&node_hover::plain_markdown(doc, &view, options.images));
        Some(s)
    })
}

fn coded_stats_markdown(
    doc: &Document,
    view: &NodeView<'_>,
    kind: Kind,
    options: HoverOptions,
) -> Option<String> {
    // A big node takes a few hundred milliseconds: the decoded values and the decoded text are
    // made side by side, and then the Table row beside the sizes and the thumbnail.
    let (values, text) = std::thread::scope(|scope| {
        let text = scope.spawn(|| node_summary::decoded_text(doc.tree(), view));
        let values = node_summary::decode_node(view);
        (values, text.join().expect("decoding in memory"))
    });
    let (values, text) = match values.and_then(|v| text.map(|t| (v, t))) {
        Ok(d) => d,
        Err(p) => return Some(format!("Does not decode: {}", p.message)),
    };
    let (stats, rest) = std::thread::scope(|scope| {
        let stats = scope.spawn(|| node_summary::coded_row_stats(&text, &values));
        let rest = node_hover::coded_markdown(view, &values, &text, options.images);
        (stats.join().expect("statistics in memory"), rest)
    });
    let mut s = row_markdown(&stats, kind, None, true)?;
    s.push_str("\n\n");
    s.push_str(&rest);
    Some(s)
}

/// A coded node's hover depends on its text, its line's indentation and the file's line end
/// (the decoded text follows both), and whether images are shown: another copy of the node,
/// or the same node after edits elsewhere, hits too.
fn coded_key(doc: &Document, view: &NodeView<'_>, options: HoverOptions) -> u64 {
    let text = doc.text();
    let mut h = std::hash::DefaultHasher::new();
    b"coded".hash(&mut h);
    view.0.text().hash(&mut h);
    wrl_scene::coded::write::indent_at(text, view.0.start() as usize).hash(&mut h);
    wrl_scene::edit::line_end_of(text).hash(&mut h);
    options.images.hash(&mut h);
    h.finish()
}

/// A plain node's hover also depends on the rest of the document (whether its Coordinate is
/// shared, the scene's diagonal): it is kept for this version only (the cache is this
/// document's own, so its version names its text), for the node's span and text.
fn plain_key(doc: &Document, view: &NodeView<'_>, options: HoverOptions) -> u64 {
    let mut h = std::hash::DefaultHasher::new();
    b"plain".hash(&mut h);
    (doc.text().len(), doc.version()).hash(&mut h);
    (view.0.start(), view.0.end()).hash(&mut h);
    view.0.text().hash(&mut h);
    options.images.hash(&mut h);
    h.finish()
}

/// The row of the node at `line_offset` (or the first of its kind) as a Markdown table.
fn row_markdown(
    stats: &SceneStats,
    kind: Kind,
    line_offset: Option<u32>,
    coded: bool,
) -> Option<String> {
    let at = |o: u32| line_offset.is_none_or(|l| l == o);
    let opt = |v: Option<u32>| v.map_or("–".to_string(), |v| v.to_string());
    let num = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.4}"));
    match kind {
        Kind::Mesh => {
            let r = stats.meshes.iter().find(|r| at(r.line_offset))?;
            let mut s = format!(
                "**Table 1** (IndexedFaceSet)\n\n| positions | pos. indices | tex coords | tex indices | polygons | holes | components | pos. bits | tex bits | code words |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.positions,
                r.position_indices,
                r.tex_coords,
                r.tex_indices,
                r.polygons,
                opt(r.holes),
                opt(r.components),
                opt(r.position_bits),
                opt(r.tex_bits),
                r.code_words.map_or("–".to_string(), |w| w.to_string()),
            );
            if coded {
                s.push_str(&format!(
                    "\n\nDecodes to {} points, {} faces.",
                    r.positions, r.polygons
                ));
            }
            Some(s)
        }
        Kind::Position => {
            let r = stats.positions.iter().find(|r| at(r.line_offset))?;
            let mut s = format!(
                "**Table 2** (PositionInterpolator)\n\n| keys | min. increment | max. increment | x range | y range | z range |\n|---:|---:|---:|---:|---:|---:|\n| {} | {} | {} | {:.4} | {:.4} | {:.4} |",
                r.keys,
                num(r.min_increment),
                num(r.max_increment),
                r.ranges[0],
                r.ranges[1],
                r.ranges[2]
            );
            if coded {
                s.push_str(&format!("\n\nDecodes to {} keys.", r.keys));
            }
            Some(s)
        }
        Kind::Orientation => {
            let r = stats.orientations.iter().find(|r| at(r.line_offset))?;
            let angles = r
                .angle_range
                .map_or("–".to_string(), |(lo, hi)| format!("{lo:.4} … {hi:.4}"));
            let mut s = format!(
                "**Table 3** (OrientationInterpolator)\n\n| keys | min. increment | max. increment | x axes | y axes | z axes | angles |\n|---:|---:|---:|---:|---:|---:|---:|\n| {} | {} | {} | {} | {} | {} | {} |",
                r.keys,
                num(r.min_increment),
                num(r.max_increment),
                r.projections[0],
                r.projections[1],
                r.projections[2],
                angles
            );
            if coded {
                s.push_str(&format!("\n\nDecodes to {} keys.", r.keys));
            }
            Some(s)
        }
        Kind::Points => {
            let r = stats.point_sets.iter().find(|r| at(r.line_offset))?;
            let mut s = format!(
                "**PointSet**\n\n| points | x range | y range | z range |\n|---:|---:|---:|---:|\n| {} | {:.4} | {:.4} | {:.4} |",
                r.points, r.ranges[0], r.ranges[1], r.ranges[2]
            );
            if coded {
                s.push_str(&format!("\n\nDecodes to {} points.", r.points));
            }
            Some(s)
        }
    }
}

/// DEF/USE/ROUTE names, PROTO names and instances, declarations and IS targets.
fn from_index(doc: &Document, tok: &SyntaxToken<'_>) -> Option<String> {
    let index = doc.index();
    let o = index
        .occurrence_at(tok.start())
        .filter(|o| o.span == (tok.start(), tok.end()))?;
    match o.symbol {
        Symbol::Def(i) => {
            let d = &index.defs[i];
            let what = match o.role {
                Role::Definition => "DEF",
                Role::Route => "ROUTE end",
                _ => "USE",
            };
            let mut s = format!(
                "{what} **{}**: `{}` node, defined at line {}",
                d.name,
                d.type_name,
                doc.line_number(d.name_span.0)
            );
            if let TypeRef::Builtin(def) = d.ty {
                s.push_str(&format!("\n\n{}", def.doc));
            }
            Some(s)
        }
        Symbol::Proto(p) => {
            // On an instance the type name reads like a node type; either way show the interface.
            Some(proto_markdown(doc, &index.protos[p]))
        }
        Symbol::Decl(p, d) => {
            let proto = &index.protos[p];
            let decl = &proto.decls[d];
            let default = decl.value.map(|(a, b)| {
                String::from_utf8_lossy(&doc.text()[a as usize..b as usize]).into_owned()
            });
            let m = MemberInfo {
                name: decl.name.clone(),
                ty: decl.ty,
                type_name: decl.type_name.clone(),
                access: decl.access,
                default: summary(&default.unwrap_or_default(), 60),
                doc: None,
                accepts: wrl_scene::field_type::NodeClasses::NONE,
                declared_at: Some(decl.name_span),
            };
            Some(member_markdown(doc, &m, &format!("PROTO {}", proto.name)))
        }
    }
}

/// Node type names and field names, read from the tree and the node table.
fn from_tree(doc: &Document, root: SyntaxNode<'_>, tok: &SyntaxToken<'_>) -> Option<String> {
    let path = root.ancestors_at(tok.start());
    let parent = *path.last()?;
    match parent.kind() {
        NodeKind::Node
            if NodeView(parent)
                .type_name()
                .is_some_and(|t| t.start() == tok.start()) =>
        {
            match members::type_of(doc, parent) {
                TypeRef::Builtin(def) => Some(builtin_markdown(def)),
                TypeRef::Proto(p) => Some(proto_markdown(doc, &doc.index().protos[p])),
                TypeRef::Unknown => None,
            }
        }
        NodeKind::Field
            if FieldView(parent)
                .name()
                .is_some_and(|t| t.start() == tok.start()) =>
        {
            let body = path.len().checked_sub(2)?;
            let node = locate::owner_of_body(&path, body)?;
            let m = members::member(doc, node, &text_of(tok))?;
            Some(member_markdown(doc, &m, &members::type_of_name(doc, node)))
        }
        NodeKind::InterfaceDecl => {
            let d = wrl_scene::syntax_view::DeclView(parent);
            if d.name().is_some_and(|t| t.start() == tok.start()) {
                let m = members::decl_member(doc, d)?;
                return Some(member_markdown(doc, &m, "this node's interface"));
            }
            None
        }
        NodeKind::Route => {
            // An event name: the member of the DEF'd node before the dot.
            let node_tok = locate::prev_significant(parent, tok.start())
                .and_then(|dot| locate::prev_significant(parent, dot.start()))?;
            let o = doc.index().occurrence_at(node_tok.start())?;
            let Symbol::Def(i) = o.symbol else {
                return None;
            };
            let def = &doc.index().defs[i];
            let node = doc
                .tree()
                .root()
                .ancestors_at(def.node_span.0)
                .into_iter()
                .rev()
                .find(|n| n.kind() == NodeKind::Node && n.start() == def.node_span.0)?;
            let m = members::member(doc, node, &text_of(tok))?;
            Some(member_markdown(doc, &m, &def.type_name))
        }
        _ => None,
    }
}

fn access_word(a: wrl_scene::field_type::Access) -> &'static str {
    a.keyword()
}

fn member_markdown(doc: &Document, m: &MemberInfo, owner: &str) -> String {
    let mut s = format!(
        "**{}** `{}` · {}",
        m.name,
        m.type_name,
        access_word(m.access)
    );
    if !m.default.is_empty() {
        s.push_str(&format!(" · default `{}`", m.default));
    }
    s.push_str(&format!("\n\nof {owner}"));
    if let Some(at) = m.declared_at {
        s.push_str(&format!(", declared at line {}", doc.line_number(at.0)));
    }
    if let Some(d) = m.doc {
        s.push_str(&format!("\n\n{d}"));
    }
    s
}

fn builtin_markdown(def: &NodeDef) -> String {
    let standing = match def.origin {
        Origin::Vrml97 => "VRML97 node".to_string(),
        Origin::X3d => "X3D node".to_string(),
        Origin::Vendor(v) => format!("{v} extension node"),
        Origin::OldName { .. } => "node".to_string(),
    };
    let mut s = format!(
        "**{}** ({standing})\n\n{}\n\n```vrml\n{} {{\n",
        def.name, def.doc, def.name
    );
    let width_ty = def
        .fields
        .iter()
        .map(|f| f.ty.name().len())
        .max()
        .unwrap_or(0);
    let width_name = def.fields.iter().map(|f| f.name.len()).max().unwrap_or(0);
    for f in def.fields {
        let line = format!(
            "  {:<12} {:<width_ty$} {:<width_name$} {}",
            if def.origin == Origin::Vrml97 {
                f.access.keyword()
            } else {
                f.access.x3d_keyword()
            },
            f.ty.name(),
            f.name,
            f.default
        );
        s.push_str(line.trim_end());
        s.push('\n');
    }
    s.push_str("}\n```");
    s
}

fn proto_markdown(doc: &Document, p: &ProtoEntry) -> String {
    let word = if p.external { "EXTERNPROTO" } else { "PROTO" };
    let mut s = format!(
        "**{}** ({word}, declared at line {})\n\n```vrml\n{word} {} [\n",
        p.name,
        doc.line_number(p.name_span.0),
        p.name
    );
    let width_ty = p.decls.iter().map(|d| d.type_name.len()).max().unwrap_or(0);
    let width_name = p.decls.iter().map(|d| d.name.len()).max().unwrap_or(0);
    for d in &p.decls {
        let default = d
            .value
            .map(|(a, b)| {
                summary(
                    &String::from_utf8_lossy(&doc.text()[a as usize..b as usize]),
                    40,
                )
            })
            .unwrap_or_default();
        let line = format!(
            "  {:<12} {:<width_ty$} {:<width_name$} {}",
            d.access.keyword(),
            d.type_name,
            d.name,
            default
        );
        s.push_str(line.trim_end());
        s.push('\n');
    }
    s.push_str("]\n```");
    if let TypeRef::Builtin(def) = p.first_node {
        s.push_str(&format!("\n\nStands for a {} node.", def.name));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "#VRML V2.0 utf8
PROTO Wheel [ field SFFloat radius 0.5  exposedField SFColor tint 1 0 0 ] {
  Shape { geometry Cylinder { radius IS radius } }
}
DEF Car Transform {
  translation 1 2 3
  children [ Wheel { radius 2 } ]
}
Group { children USE Car }
ROUTE Car.translation_changed TO Car.set_scale
";

    fn hover_at(needle: &str, nth: usize) -> String {
        let doc = Document::new(SRC, 1);
        let at = SRC.match_indices(needle).nth(nth).unwrap().0 as u32;
        hover(&doc, at + 1).map(|h| h.markdown).unwrap_or_default()
    }

    #[test]
    fn node_type_shows_doc_and_interface() {
        let h = hover_at("Transform", 0);
        assert!(h.starts_with("**Transform** (VRML97 node)"), "{h}");
        assert!(h.contains("exposedField SFVec3f"), "{h}");
        assert!(h.contains("translation") && h.contains("0 0 0"), "{h}");
    }

    #[test]
    fn field_shows_type_access_default_and_doc() {
        let h = hover_at("translation", 0);
        let def = wrl_scene::node_table::node_def("Transform")
            .unwrap()
            .field("translation")
            .unwrap();
        assert!(
            h.starts_with("**translation** `SFVec3f` · exposedField · default `0 0 0`"),
            "{h}"
        );
        assert!(h.contains(def.doc), "{h}");
    }

    #[test]
    fn proto_instance_and_its_fields() {
        let h = hover_at("Wheel {", 0);
        assert!(
            h.starts_with("**Wheel** (PROTO, declared at line 2)"),
            "{h}"
        );
        assert!(h.contains("field        SFFloat radius 0.5"), "{h}");
        assert!(h.contains("exposedField SFColor tint   1 0 0"), "{h}");
        let f = hover_at("radius 2", 0);
        assert!(
            f.starts_with("**radius** `SFFloat` · field · default `0.5`"),
            "{f}"
        );
        assert!(f.contains("PROTO Wheel, declared at line 2"), "{f}");
        let is = hover_at("radius }", 0);
        assert!(is.starts_with("**radius** `SFFloat`"), "{is}");
    }

    #[test]
    fn def_and_use_names() {
        let h = hover_at("Car", 1);
        assert!(
            h.starts_with("USE **Car**: `Transform` node, defined at line 5"),
            "{h}"
        );
        let d = hover_at("Car", 0);
        assert!(d.starts_with("DEF **Car**"), "{d}");
    }

    #[test]
    fn route_event_names() {
        let h = hover_at("translation_changed", 0);
        assert!(
            h.starts_with("**translation** `SFVec3f` · exposedField"),
            "{h}"
        );
        assert!(h.contains("of Transform"), "{h}");
        let node = hover_at("Car.set", 0);
        assert!(
            node.starts_with("ROUTE end **Car**: `Transform` node, defined at line 5"),
            "{node}"
        );
    }

    #[test]
    fn nothing_on_numbers_or_whitespace() {
        let doc = Document::new(SRC, 1);
        let at = SRC.find("1 2 3").unwrap() as u32;
        assert_eq!(hover(&doc, at), None);
    }

    /// X3D node types hover with X3D's interface (and its access words).
    #[test]
    fn x3d_nodes_hover_as_x3d() {
        let text = "#X3D V4.0 utf8\nPROFILE Full\nShape { geometry Circle2D { radius 2 } }\n";
        let doc = Document::new(text, 1);
        let h = hover(&doc, text.find("Circle2D").unwrap() as u32 + 1)
            .unwrap()
            .markdown;
        assert!(h.starts_with("**Circle2D** (X3D node)"), "{h}");
        assert!(h.contains("initializeOnly") && h.contains("radius"), "{h}");
        let vrml = "#VRML V2.0 utf8\nShape { appearance Appearance { blendMode BlendMode { } } }\n";
        let doc = Document::new(vrml, 1);
        let h = hover(&doc, vrml.rfind("BlendMode").unwrap() as u32 + 1)
            .unwrap()
            .markdown;
        assert!(h.starts_with("**BlendMode** (X_ITE extension node)"), "{h}");
    }

    #[test]
    fn point_sets_show_their_row_plain_and_coded() {
        let plain = "#VRML V2.0 utf8\nShape { geometry PointSet { coord Coordinate { point [ 0 0 0, 1 0 0, 2 1 0, 3 1 0.5 ] } } }\n";
        let doc = Document::new(plain, 1);
        let h = hover(&doc, plain.find("PointSet").unwrap() as u32 + 1)
            .unwrap()
            .markdown;
        assert!(
            h.contains("**PointSet**") && h.contains("| 4 | 3.0000 | 1.0000 | 0.5000 |"),
            "{h}"
        );
        // docs/coded-format.md §15.4.
        let coded = format!(
            "#VRML V2.0 utf8\n{}\nShape {{ geometry CodedPointSet {{ coord Coordinate {{ point [0.0 0.0 0.0] }} version 3 pos 1.0 data \"YhMFEAAAAA\" }} }}\n",
            wrl_scene::coded::protos::declaration("CodedPointSet", "\n", false).unwrap()
        );
        let doc = Document::new(&coded, 1);
        let c = hover(&doc, coded.find("CodedPointSet {").unwrap() as u32 + 1)
            .unwrap()
            .markdown;
        assert!(
            c.contains("| 4 | 3.0000 | 1.0000 | 1.0000 |")
                && c.contains("Decodes to 4 points.")
                && c.contains("3 1 1"),
            "{c}"
        );
    }

    #[test]
    fn meshes_and_interpolators_show_their_table_row() {
        let text = format!(
            "#VRML V2.0 utf8\n{}DEF P PositionInterpolator {{ key [ 0 0.5 1 ] keyValue [ 0 0 0, 1 2 3, 2 4 0 ] }}\nDEF O OrientationInterpolator {{ key [ 0 1 ] keyValue [ 0 1 0 0, 1 0 0 1.5 ] }}\n",
            crate::code_actions::tests::grid("A")
        );
        let doc = Document::new(&text, 1);
        let on = |doc: &Document, text: &str, needle: &str| {
            hover(doc, text.find(needle).unwrap() as u32 + 1)
                .unwrap()
                .markdown
        };
        let h = on(&doc, &text, "IndexedFaceSet");
        assert!(h.starts_with("**IndexedFaceSet** (VRML97 node)"), "{h}");
        assert!(
            h.contains("**Table 1** (IndexedFaceSet)")
                && h.contains("\n| 49 | 144 | 0 | 0 | 36 | "),
            "{h}"
        );
        let p = on(&doc, &text, "PositionInterpolator");
        assert!(
            p.contains("**Table 2**")
                && p.contains("| 3 | 0.5000 | 0.5000 | 2.0000 | 4.0000 | 3.0000 |"),
            "{p}"
        );
        let o = on(&doc, &text, "OrientationInterpolator");
        assert!(
            o.contains("**Table 3**")
                && o.contains("| 2 | 1.0000 | 1.0000 | 1 | 1 | 0 | 0.0000 … 1.5000 |"),
            "{o}"
        );
        // Coded: the row of the node it decodes to, and what that is.
        let all =
            crate::code_actions::encode_all(&doc, &wrl_scene::encode::EncodeOptions::default())
                .unwrap();
        let coded =
            String::from_utf8(wrl_scene::edit::apply_edits(text.as_bytes(), &all.edits)).unwrap();
        let cdoc = Document::new(&coded, 2);
        let c = on(&cdoc, &coded, "CodedIndexedFaceSet {");
        assert!(
            c.contains("**Table 1**") && c.contains("Decodes to 49 points, 36 faces."),
            "{c}"
        );
        // With images, a thumbnail; the cached hover of the same node without images has none.
        let at = coded.find("CodedIndexedFaceSet {").unwrap() as u32 + 1;
        let cache = DocumentCache::default();
        let with = hover_with(&cdoc, at, HoverOptions { images: true }, &cache)
            .unwrap()
            .markdown;
        assert!(
            with.contains("![thumbnail](data:image/png;base64,"),
            "{with}"
        );
        assert_eq!(
            hover_with(&cdoc, at, HoverOptions { images: true }, &cache)
                .unwrap()
                .markdown,
            with,
            "the same again, from the cache"
        );
        assert_eq!(hover(&cdoc, at).unwrap().markdown, c);
        if coded.contains("CodedPositionInterpolator {") {
            let c = on(&cdoc, &coded, "CodedPositionInterpolator {");
            assert!(
                c.contains("**Table 2**") && c.contains("Decodes to 3 keys."),
                "{c}"
            );
        }
    }
}
