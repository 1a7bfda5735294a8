//! Completion: node types that fit the field being filled (PROTOs in scope included), the
//! fields of the current node not yet set, DEF names after USE and in ROUTEs, and the events
//! of a ROUTE's node after the dot.

use std::collections::HashSet;

use wrl_scene::field_type::{Access, FieldType, NodeClasses, Origin};
use wrl_scene::syntax_view::{text_of, FieldView, NodeView, Value};
use wrl_syntax::{NodeKind, SyntaxNode, SyntaxToken, TokenKind};

use crate::document::Document;
use crate::locate;
use crate::members::{self, MemberInfo};
use wrl_scene::names::TypeRef;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum CompletionKind {
    NodeType,
    Proto,
    Field,
    Event,
    DefName,
    Keyword,
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub struct CompletionEntry {
    pub label: String,
    pub kind: CompletionKind,
    pub detail: Option<String>,
    pub doc: Option<String>,
    /// What a client that takes snippets inserts instead of the label (LSP snippet syntax).
    pub snippet: Option<String>,
}

/// The completions at `offset` and the range of the partial name they replace.
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct Completions {
    pub replace: (u32, u32),
    pub entries: Vec<CompletionEntry>,
}

/// Where the cursor is, as far as completion cares.
#[derive(Clone, Copy, Debug)]
enum Place<'a> {
    /// A statement of the file or of a PROTO body: nodes of these classes.
    Statement(NodeClasses),
    /// The value of field `field` of node `node`.
    Value {
        node: SyntaxNode<'a>,
        field: &'a [u8],
    },
    /// A body item of `node`: its fields.
    Fields(SyntaxNode<'a>),
    UseName,
    RouteNode,
    /// After `Node.` in a ROUTE: its eventOuts (before TO) or eventIns (after).
    RouteEvent {
        node: SyntaxToken<'a>,
        sending: bool,
    },
}

pub fn completions(doc: &Document, offset: u32) -> Completions {
    let text = doc.text();
    let offset = offset.min(text.len() as u32);
    let mut start = offset as usize;
    while start > 0 && wrl_syntax::is_ident_rest(text[start - 1]) {
        start -= 1;
    }
    let word_start = start as u32;
    let prefix = &text[start..offset as usize];
    let mut out = Completions {
        replace: (word_start, offset),
        entries: Vec::new(),
    };
    let Some((place, after_def)) = place(doc, word_start) else {
        return out;
    };
    match place {
        Place::Statement(classes) => {
            node_types(doc, word_start, classes, &mut out.entries);
            if !after_def {
                out.entries
                    .extend(["DEF", "PROTO", "EXTERNPROTO", "ROUTE"].map(keyword));
            }
        }
        Place::Value { node, field } => {
            let Some(m) = members::member(doc, node, &String::from_utf8_lossy(field)) else {
                return out;
            };
            match m.ty {
                Some(t) if t.is_node() => {
                    node_types(doc, word_start, m.accepts, &mut out.entries);
                    if !after_def {
                        out.entries.extend(["DEF", "USE", "NULL"].map(keyword));
                    }
                }
                Some(FieldType::SFBool) => out.entries.extend(["TRUE", "FALSE"].map(keyword)),
                _ => {}
            }
        }
        Place::Fields(node) => fields(doc, node, word_start, &mut out.entries),
        Place::UseName | Place::RouteNode => {
            let index = doc.index();
            for i in index.visible_defs(word_start) {
                let d = &index.defs[i];
                out.entries.push(CompletionEntry {
                    label: d.name.to_string(),
                    kind: CompletionKind::DefName,
                    detail: Some(d.type_name.to_string()),
                    doc: Some(format!("DEF at line {}", doc.line_number(d.name_span.0))),
                    snippet: None,
                });
            }
        }
        Place::RouteEvent { node, sending } => events(doc, node, sending, &mut out.entries),
    }
    out.entries
        .retain(|e| e.label.as_bytes().starts_with(prefix));
    out
}

fn keyword(kw: &str) -> CompletionEntry {
    CompletionEntry {
        label: kw.to_string(),
        kind: CompletionKind::Keyword,
        detail: None,
        doc: None,
        snippet: None,
    }
}

/// The place, and whether a `DEF name` stands right before it.
fn place(doc: &Document, at: u32) -> Option<(Place<'_>, bool)> {
    let mut after_def = false;
    let place = place_inner(doc, at, &mut after_def)?;
    Some((place, after_def))
}

fn place_inner<'a>(doc: &'a Document, at: u32, after_def: &mut bool) -> Option<Place<'a>> {
    let root = doc.tree().root();
    let mut prev = locate::prev_significant(root, at);
    // `DEF name |`: a node type goes here, as if the DEF were not there.
    if let Some(p) = prev {
        if p.kind() == TokenKind::KwDef {
            return None; // a new name
        }
        let before = locate::prev_significant(root, p.start());
        if p.kind() == TokenKind::Ident && before.is_some_and(|b| b.kind() == TokenKind::KwDef) {
            prev = before.and_then(|b| locate::prev_significant(root, b.start()));
            *after_def = true;
        }
    }
    match prev.map(|p| p.kind()) {
        Some(TokenKind::KwUse) => return Some(Place::UseName),
        Some(TokenKind::KwRoute | TokenKind::KwTo) => return Some(Place::RouteNode),
        Some(TokenKind::Dot) => {
            let dot = prev?;
            let node = locate::prev_significant(root, dot.start())
                .filter(|t| t.kind() == TokenKind::Ident)?;
            let path = root.ancestors_at(dot.start());
            let route = path.iter().rev().find(|n| n.kind() == NodeKind::Route)?;
            let sending = !route
                .significant_tokens()
                .any(|t| t.kind() == TokenKind::KwTo && t.start() < dot.start());
            return Some(Place::RouteEvent { node, sending });
        }
        _ => {}
    }
    let path = root.ancestors_at(at);
    // Climb out of what the partial word itself made: a field name, a node type, an error.
    let mut i = path.len() - 1;
    loop {
        let n = path[i];
        let own = match n.kind() {
            NodeKind::Error => true,
            NodeKind::Field => FieldView(n).name().is_some_and(|t| t.start() == at),
            NodeKind::Node => {
                NodeView(n).type_name().is_some_and(|t| t.start() == at)
                    || NodeView(n).def_name().is_some_and(|t| t.start() >= at)
            }
            NodeKind::Route | NodeKind::Use => return None,
            _ => false,
        };
        if !own || i == 0 {
            break;
        }
        i -= 1;
    }
    let n = path[i];
    match n.kind() {
        NodeKind::Root => Some(Place::Statement(NodeClasses::CHILD)),
        NodeKind::ProtoBody => Some(Place::Statement(NodeClasses::ANY)),
        NodeKind::Body => {
            let node = locate::owner_of_body(&path, i)?;
            // `field |` with the value still missing.
            if let Some(p) = prev {
                let field = n.child_nodes().find(|f| {
                    f.kind() == NodeKind::Field
                        && FieldView(*f).name().is_some_and(|t| t.start() == p.start())
                });
                if let Some(f) = field {
                    let missing = match FieldView(f).value() {
                        None => true,
                        // `field DEF name |`: the node has no type yet.
                        Some(Value::Node(v)) => {
                            NodeView(v).type_name().is_none_or(|t| t.start() >= at)
                        }
                        Some(_) => false,
                    };
                    if missing {
                        return Some(Place::Value {
                            node,
                            field: p.text(),
                        });
                    }
                }
            }
            Some(Place::Fields(node))
        }
        NodeKind::Field => {
            let node = locate::owner_of_body(&path, i.checked_sub(1)?)?;
            Some(Place::Value {
                node,
                field: FieldView(n).name()?.text(),
            })
        }
        NodeKind::MfValue => {
            let field = path
                .get(i.checked_sub(1)?)
                .filter(|f| f.kind() == NodeKind::Field)?;
            let node = locate::owner_of_body(&path, i.checked_sub(2)?)?;
            Some(Place::Value {
                node,
                field: FieldView(*field).name()?.text(),
            })
        }
        _ => None,
    }
}

fn node_types(doc: &Document, at: u32, accepts: NodeClasses, out: &mut Vec<CompletionEntry>) {
    let accepts = if accepts.is_empty() {
        NodeClasses::ANY
    } else {
        accepts
    };
    let dialect = doc.index().dialect;
    for def in wrl_scene::builtin::nodes(dialect) {
        if wrl_scene::builtin::classes(def).intersects(accepts) {
            let detail = match def.origin {
                Origin::Vrml97 => "VRML97 node".to_string(),
                Origin::X3d => "X3D node".to_string(),
                Origin::Vendor(v) => format!("{v} extension node"),
                Origin::OldName { .. } => String::new(),
            };
            out.push(CompletionEntry {
                label: def.name.to_string(),
                kind: CompletionKind::NodeType,
                detail: Some(detail),
                doc: Some(def.doc.to_string()),
                snippet: Some(node_snippet(def.name)),
            });
        }
    }
    let index = doc.index();
    for p in index.visible_protos(at) {
        let classes = index.classes(TypeRef::Proto(p));
        if classes.is_empty() || classes.intersects(accepts) {
            let proto = &index.protos[p];
            out.push(CompletionEntry {
                label: proto.name.clone(),
                kind: CompletionKind::Proto,
                detail: Some(
                    if proto.external {
                        "EXTERNPROTO"
                    } else {
                        "PROTO"
                    }
                    .to_string(),
                ),
                doc: Some(format!(
                    "declared at line {}",
                    doc.line_number(proto.name_span.0)
                )),
                snippet: Some(format!("{} {{ $0 }}", proto.name)),
            });
        }
    }
}

/// A node with its braces, and for the nodes scenes are mostly made of, the fields one
/// nearly always writes, as tab stops.
fn node_snippet(name: &str) -> String {
    let body = match name {
        "Shape" => "appearance Appearance {\n\tmaterial Material { diffuseColor ${1:0.8 0.8 0.8} }\n}\ngeometry ${2:Box} { $0 }",
        "Transform" => "translation ${1:0 0 0}\nchildren [\n\t$0\n]",
        "Group" => "children [\n\t$0\n]",
        "IndexedFaceSet" => "coord Coordinate { point [ $1 ] }\ncoordIndex [ $0 ]",
        "IndexedLineSet" => "coord Coordinate { point [ $1 ] }\ncoordIndex [ $0 ]",
        "Material" => "diffuseColor ${1:0.8 0.8 0.8}$0",
        "Viewpoint" => "position ${1:0 0 10}\ndescription \"${2:view}\"$0",
        "PositionInterpolator" | "OrientationInterpolator" | "ColorInterpolator" | "ScalarInterpolator" => "key [ $1 ]\nkeyValue [ $0 ]",
        "TimeSensor" => "cycleInterval ${1:1}\nloop ${2:TRUE}$0",
        _ => "$0",
    };
    let indented = body.replace('\n', "\n\t");
    format!("{name} {{\n\t{indented}\n}}")
}

fn member_entry(m: &MemberInfo, kind: CompletionKind) -> CompletionEntry {
    let mut detail = format!("{} {}", m.access.keyword(), m.type_name);
    if !m.default.is_empty() {
        detail.push_str(&format!(" = {}", m.default));
    }
    CompletionEntry {
        label: m.name.clone(),
        kind,
        detail: Some(detail),
        doc: m.doc.map(str::to_string),
        snippet: None,
    }
}

/// The fields of `node` that can be given a value here and are not set yet (in a PROTO body,
/// events too: they can be bound with IS).
fn fields(doc: &Document, node: SyntaxNode<'_>, at: u32, out: &mut Vec<CompletionEntry>) {
    let set: HashSet<Vec<u8>> = NodeView(node)
        .fields()
        .filter_map(|f| f.name())
        .filter(|t| t.start() != at)
        .map(|t| t.text().to_vec())
        .collect();
    let in_proto = doc
        .tree()
        .root()
        .ancestors_at(at)
        .iter()
        .any(|n| n.kind() == NodeKind::ProtoBody);
    let names: Vec<String> = match members::type_of(doc, node) {
        TypeRef::Builtin(def) => def.fields.iter().map(|f| f.name.to_string()).collect(),
        TypeRef::Proto(p) => doc.index().protos[p]
            .decls
            .iter()
            .map(|d| d.name.clone())
            .collect(),
        TypeRef::Unknown => Vec::new(),
    };
    let mut seen = HashSet::new();
    for name in names {
        if set.contains(name.as_bytes()) || !seen.insert(name.clone()) {
            continue;
        }
        let Some(m) = members::member(doc, node, &name) else {
            continue;
        };
        if m.access.has_value() || in_proto {
            let kind = if m.access.has_value() {
                CompletionKind::Field
            } else {
                CompletionKind::Event
            };
            out.push(member_entry(&m, kind));
        }
    }
    if matches!(members::type_of(doc, node), TypeRef::Builtin(d) if d.name == "Script") {
        for kw in ["field", "eventIn", "eventOut"] {
            out.push(keyword(kw));
        }
    }
    out.push(keyword("ROUTE"));
}

/// The events of the DEF'd node `node_tok` names that a ROUTE can send from (or to).
fn events(
    doc: &Document,
    node_tok: SyntaxToken<'_>,
    sending: bool,
    out: &mut Vec<CompletionEntry>,
) {
    let index = doc.index();
    let Some(i) = index
        .visible_defs(node_tok.start() + 1)
        .into_iter()
        .find(|&i| *index.defs[i].name == *text_of(&node_tok))
    else {
        return;
    };
    let def = &index.defs[i];
    let root = doc.tree().root();
    let Some(node) = root
        .ancestors_at(def.node_span.0)
        .into_iter()
        .find(|n| n.kind() == NodeKind::Node && n.start() == def.node_span.0)
    else {
        return;
    };
    let mut push = |m: MemberInfo, name: String| {
        let ok = if sending {
            m.access.can_send()
        } else {
            m.access.can_receive()
        };
        if ok {
            let mut e = member_entry(&m, CompletionKind::Event);
            e.label = name;
            out.push(e);
        }
    };
    match def.ty {
        TypeRef::Builtin(d) => {
            for f in d.fields {
                let Some(m) = members::member(doc, node, f.name) else {
                    continue;
                };
                // An exposedField is written in its event form: `x_changed` or `set_x`.
                let name = match (f.access, sending) {
                    (Access::ExposedField, true) => format!("{}_changed", f.name),
                    (Access::ExposedField, false) => format!("set_{}", f.name),
                    _ => f.name.to_string(),
                };
                push(m, name);
            }
            if d.name == "Script" {
                for item in NodeView(node)
                    .items()
                    .filter(|n| n.kind() == NodeKind::InterfaceDecl)
                {
                    if let Some(m) =
                        members::decl_member(doc, wrl_scene::syntax_view::DeclView(item))
                    {
                        let name = m.name.clone();
                        push(m, name);
                    }
                }
            }
        }
        TypeRef::Proto(p) => {
            for d in &index.protos[p].decls {
                if let Some(m) = members::member(doc, node, &d.name) {
                    push(m, d.name.clone());
                }
            }
        }
        TypeRef::Unknown => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Completes at the `|` in `src` (which is removed).
    fn complete(src: &str) -> Vec<String> {
        let at = src.find('|').unwrap();
        let text = src.replacen('|', "", 1);
        let doc = Document::new(&text, 1);
        completions(&doc, at as u32)
            .entries
            .into_iter()
            .map(|e| e.label)
            .collect()
    }

    #[test]
    fn node_types_fit_the_field() {
        let got = complete("#VRML V2.0 utf8\nShape { geometry | }\n");
        assert!(
            got.contains(&"Box".to_string()) && got.contains(&"IndexedFaceSet".to_string()),
            "{got:?}"
        );
        assert!(
            !got.contains(&"Material".to_string()) && !got.contains(&"Transform".to_string()),
            "{got:?}"
        );
        let got = complete("#VRML V2.0 utf8\nShape { geometry Ind| }\n");
        assert_eq!(got, ["IndexedFaceSet", "IndexedLineSet"]);
        let got =
            complete("#VRML V2.0 utf8\nShape { appearance Appearance { material DEF M | } }\n");
        assert_eq!(got, ["Material"]);
        let got = complete("#VRML V2.0 utf8\nGroup { children [ Sh| ] }\n");
        assert_eq!(got, ["Shape"]);
    }

    /// An X3D file is offered X3D's node types; a VRML97 file VRML97's.
    #[test]
    fn the_header_decides_which_node_types_are_offered() {
        let x3d = complete("#X3D V4.0 utf8\nPROFILE Full\nShape { geometry Circ| }\n");
        assert_eq!(x3d, ["Circle2D"]);
        let vrml = complete("#VRML V2.0 utf8\nShape { geometry Circ| }\n");
        assert!(vrml.is_empty(), "{vrml:?}");
        let x3d = complete(
            "#X3D V4.0 utf8\nPROFILE Full\nShape { appearance Appearance { material | } }\n",
        );
        assert!(
            x3d.contains(&"PhysicalMaterial".to_string()) && x3d.contains(&"Material".to_string()),
            "{x3d:?}"
        );
    }

    /// A PROTO's node field takes what the field it is bound to with IS takes (the scene
    /// index's answer, which the checker uses too): before, any node type was offered.
    #[test]
    fn a_proto_node_field_offers_what_its_is_binding_takes() {
        let src = "#VRML V2.0 utf8\nPROTO Box2 [ field SFNode app NULL ] { Shape { appearance IS app geometry Box { } } }\nBox2 { app | }\n";
        let got = complete(src);
        assert!(got.contains(&"Appearance".to_string()), "{got:?}");
        assert!(
            !got.contains(&"Transform".to_string()) && !got.contains(&"Box".to_string()),
            "{got:?}"
        );
        // The checker agrees: an instance given a Transform there is an error.
        let bad = src.replace('|', "Transform { }");
        let tree = wrl_syntax::parse(bad.into_bytes());
        assert!(
            wrl_scene::check(&tree)
                .iter()
                .any(|d| d.code == "node-context"),
            "the checker flags the same node"
        );
    }

    #[test]
    fn protos_in_scope_by_their_class() {
        let src = "#VRML V2.0 utf8\nPROTO Ball [ ] { Sphere { } }\nPROTO Lamp [ ] { PointLight { } }\nShape { geometry | }\nGroup { children [ | ] }\n";
        let geometry = complete(src);
        assert!(
            geometry.contains(&"Ball".to_string()) && !geometry.contains(&"Lamp".to_string()),
            "{geometry:?}"
        );
        let second = src.replacen('|', "", 1);
        let children = complete(&second);
        assert!(
            children.contains(&"Lamp".to_string()) && !children.contains(&"Ball".to_string()),
            "{children:?}"
        );
        // Not before its declaration.
        let before = complete(
            "#VRML V2.0 utf8\nGroup { children [ | ] }\nPROTO Lamp [ ] { PointLight { } }\n",
        );
        assert!(!before.contains(&"Lamp".to_string()));
    }

    #[test]
    fn fields_not_yet_set() {
        let got = complete("#VRML V2.0 utf8\nTransform { translation 1 2 3 tr| }\n");
        assert!(got.is_empty(), "translation is set already: {got:?}");
        let got = complete("#VRML V2.0 utf8\nTransform { | }\n");
        assert!(
            got.contains(&"children".to_string()) && got.contains(&"scale".to_string()),
            "{got:?}"
        );
        assert!(
            !got.contains(&"addChildren".to_string()),
            "eventIns take no value outside a PROTO"
        );
        let got = complete("#VRML V2.0 utf8\nMaterial { diffuseColor 1 0 0 | }\n");
        assert!(
            got.contains(&"shininess".to_string()) && !got.contains(&"diffuseColor".to_string()),
            "{got:?}"
        );
        let got =
            complete("#VRML V2.0 utf8\nPROTO P [ field SFFloat size 1 ] { Box { } }\nP { s| }\n");
        assert_eq!(got, ["size"]);
    }

    #[test]
    fn def_names_after_use_and_in_routes() {
        let src = "#VRML V2.0 utf8\nDEF Clock TimeSensor { }\nDEF Mover PositionInterpolator { }\nDEF Later Group { }\n";
        let got = complete(&format!("{src}Shape {{ geometry USE | }}\n"));
        assert_eq!(got, ["Clock", "Later", "Mover"]);
        let got = complete(&format!("{src}ROUTE C|\n"));
        assert_eq!(got, ["Clock"]);
        let got = complete(&format!("{src}ROUTE Clock.fraction_changed TO |\n"));
        assert_eq!(got, ["Clock", "Later", "Mover"]);
        let got = complete(&format!("{src}ROUTE Clock.|\n"));
        assert!(
            got.contains(&"fraction_changed".to_string()) && got.contains(&"isActive".to_string()),
            "{got:?}"
        );
        assert!(!got.contains(&"set_startTime".to_string()), "{got:?}");
        let got = complete(&format!("{src}ROUTE Clock.fraction_changed TO Mover.|\n"));
        assert!(
            got.contains(&"set_fraction".to_string()) && got.contains(&"set_key".to_string()),
            "{got:?}"
        );
        assert!(!got.contains(&"value_changed".to_string()), "{got:?}");
        // A DEF after the cursor is not offered.
        let got = complete("#VRML V2.0 utf8\nShape { geometry USE | }\nDEF B Box { }\n");
        assert!(got.is_empty(), "{got:?}");
    }

    #[test]
    fn statements_and_booleans() {
        let got = complete("#VRML V2.0 utf8\nTr|");
        assert_eq!(got, ["Transform"]);
        let got = complete("#VRML V2.0 utf8\n|");
        assert!(
            got.contains(&"PROTO".to_string())
                && got.contains(&"Group".to_string())
                && !got.contains(&"Box".to_string()),
            "{got:?}"
        );
        let got = complete("#VRML V2.0 utf8\nIndexedFaceSet { ccw | }\n");
        assert_eq!(got, ["TRUE", "FALSE"]);
    }
}
