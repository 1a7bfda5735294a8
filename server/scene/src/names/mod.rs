//! The scene index: the names of a scene and what refers to them: DEF'd nodes, PROTOs and
//! their interface declarations, with every occurrence (USE, ROUTE ends, instances, IS,
//! instance fields), and the ROUTEs. It is the one place that resolves names: the checker, the
//! encoder (who else sees a node, [`crate::usage`]) and the language server's features ask it.
//!
//! Resolution follows the checker's rules (docs/diagnostics.md): the file is one DEF name
//! space, each PROTO body and each PROTO field's default value another; a USE or ROUTE names
//! the latest DEF before it in its name space, and a node's DEF name is known inside its own
//! body. A PROTO is known after its declaration, in the body it is declared in (or the file).

mod kept;

use std::collections::HashMap;
use std::sync::Arc;

pub use kept::IndexCache;

use crate::builtin;
use crate::field_type::{find_declared, Access, FieldType, NodeClasses};
use crate::header::Dialect;
use crate::node_table::NodeDef;
use crate::syntax_view::{
    is_target, text_of, use_name, DeclView, FieldView, NodeView, ProtoView, RouteView, Value,
};
use wrl_syntax::{NodeKind, SyntaxNode, SyntaxToken, Tree};

pub type Span = (u32, u32);

fn span(t: &SyntaxToken<'_>) -> Span {
    (t.start(), t.end())
}

fn node_span(n: &SyntaxNode<'_>) -> Span {
    (n.start(), n.end())
}

/// What a name stands for.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Symbol {
    /// A DEF'd node, by index into [`Index::defs`].
    Def(usize),
    /// A PROTO or EXTERNPROTO, by index into [`Index::protos`].
    Proto(usize),
    /// An interface declaration: PROTO index and declaration index.
    Decl(usize, usize),
}

/// How a name occurs.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Role {
    /// Where the name is defined (DEF, PROTO, a declaration).
    Definition,
    Use,
    Route,
    /// A node whose type is the PROTO.
    Instance,
    Is,
    /// A field of a PROTO instance, naming one of its declarations.
    InstanceField,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Occurrence {
    pub span: Span,
    pub symbol: Symbol,
    pub role: Role,
}

/// The type of a node, as far as the document says.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum TypeRef {
    Builtin(&'static NodeDef),
    Proto(usize),
    Unknown,
}

#[derive(Clone, Debug)]
pub struct DefEntry {
    /// Shared, as the type name is: every edit copies the entries of the statements it keeps
    /// (an avatar has hundreds), and a String each was a fifth of its time.
    pub name: Arc<str>,
    pub name_span: Span,
    pub node_span: Span,
    pub type_name: Arc<str>,
    pub ty: TypeRef,
    /// Index into [`Index::scopes`].
    pub scope: usize,
    /// The earlier DEF of the same name in the same name space, which this one hides.
    pub hides: Option<usize>,
}

/// A ROUTE whose four parts are all there: each end's DEF (when a DEF before it in its name
/// space has that name) and event name as written.
#[derive(Clone, Debug)]
pub struct RouteEntry {
    pub span: Span,
    pub from: Option<usize>,
    pub from_event: String,
    pub to: Option<usize>,
    pub to_event: String,
}

#[derive(Clone, Debug)]
pub struct DeclEntry {
    pub access: Access,
    pub ty: Option<FieldType>,
    pub type_name: String,
    pub name: String,
    pub name_span: Span,
    pub span: Span,
    /// The default value's span (PROTO fields and exposedFields).
    pub value: Option<Span>,
    /// For node fields: the classes of the inner fields the body binds it to with IS (what an
    /// instance may pass in it); [`NodeClasses::ANY`] when nothing narrows it.
    pub accepts: NodeClasses,
}

#[derive(Clone, Debug)]
pub struct ProtoEntry {
    pub name: String,
    pub name_span: Span,
    pub span: Span,
    pub external: bool,
    pub decls: Vec<DeclEntry>,
    /// The type of the first node of the body: what the PROTO stands for.
    pub first_node: TypeRef,
    /// Where the PROTO is known (after its declaration): the body it is declared in, or the file.
    pub visible_in: Span,
}

/// A DEF name space: the file, a PROTO body or a PROTO field's default value.
#[derive(Clone, Copy, Debug)]
pub struct Scope {
    pub span: Span,
}

#[derive(Clone, Debug, Default)]
pub struct Index {
    pub defs: Vec<DefEntry>,
    pub protos: Vec<ProtoEntry>,
    pub scopes: Vec<Scope>,
    /// Every occurrence of a name, sorted by position.
    pub occurrences: Vec<Occurrence>,
    /// Every complete ROUTE, in file order.
    pub routes: Vec<RouteEntry>,
    /// The language the header names, which decides the built-in node types.
    pub dialect: Dialect,
}

impl Index {
    pub fn build(tree: &Tree) -> Index {
        let mut b = Builder::for_tree(tree);
        b.statements(tree.root());
        let mut index = b.index;
        index.occurrences.sort_by_key(|o| o.span);
        index
    }

    /// The occurrence whose name covers `offset` (its end counts too, for a cursor just after
    /// a name).
    pub fn occurrence_at(&self, offset: u32) -> Option<&Occurrence> {
        let i = self.occurrences.partition_point(|o| o.span.1 < offset);
        let mut found = None;
        for o in &self.occurrences[i..] {
            if o.span.0 > offset {
                break;
            }
            // Prefer a name that starts at the offset over one that ends there.
            if found.is_none() || o.span.0 == offset {
                found = Some(o);
            }
        }
        found
    }

    /// The DEF that the name token starting at `start` stands for (a DEF name, a USE or a
    /// ROUTE end).
    pub fn def_at(&self, start: u32) -> Option<usize> {
        match self.occurrence_at(start)? {
            Occurrence {
                span,
                symbol: Symbol::Def(i),
                ..
            } if span.0 == start => Some(*i),
            _ => None,
        }
    }

    /// The PROTO whose declared name token starts at `start`.
    pub fn proto_declared_at(&self, start: u32) -> Option<usize> {
        match self.occurrence_at(start)? {
            Occurrence {
                span,
                symbol: Symbol::Proto(p),
                role: Role::Definition,
            } if span.0 == start => Some(*p),
            _ => None,
        }
    }

    /// Whether a DEF of `name` in a name space around `offset` other than its innermost one
    /// comes before `offset` (a USE that does not see it, since a PROTO body or default value is a
    /// name space of its own).
    pub fn defined_outside(&self, name: &str, offset: u32) -> bool {
        let scope = self.scope_at(offset);
        self.defs.iter().any(|d| {
            let s = self.scopes[d.scope].span;
            d.scope != scope
                && *d.name == *name
                && d.name_span.1 <= offset
                && s.0 <= offset
                && offset <= s.1
        })
    }

    pub fn occurrences_of(&self, symbol: Symbol) -> impl Iterator<Item = &Occurrence> + '_ {
        self.occurrences.iter().filter(move |o| o.symbol == symbol)
    }

    /// The name's span where a symbol is defined.
    pub fn definition_span(&self, symbol: Symbol) -> Span {
        match symbol {
            Symbol::Def(i) => self.defs[i].name_span,
            Symbol::Proto(i) => self.protos[i].name_span,
            Symbol::Decl(p, d) => self.protos[p].decls[d].name_span,
        }
    }

    pub fn name(&self, symbol: Symbol) -> &str {
        match symbol {
            Symbol::Def(i) => &self.defs[i].name,
            Symbol::Proto(i) => &self.protos[i].name,
            Symbol::Decl(p, d) => &self.protos[p].decls[d].name,
        }
    }

    /// The type of the node whose type name is `type_tok`.
    pub fn node_type(&self, type_tok: &SyntaxToken<'_>) -> TypeRef {
        if let Some(o) = self.occurrence_at(type_tok.start()) {
            if let (Symbol::Proto(p), Role::Instance) = (o.symbol, o.role) {
                if o.span == span(type_tok) {
                    return TypeRef::Proto(p);
                }
            }
        }
        match builtin::node(self.dialect, &text_of(type_tok)) {
            Some(d) => TypeRef::Builtin(d),
            None => TypeRef::Unknown,
        }
    }

    /// The classes a node of this type belongs to; empty when unknown.
    pub fn classes(&self, ty: TypeRef) -> NodeClasses {
        let mut ty = ty;
        for _ in 0..16 {
            match ty {
                TypeRef::Builtin(d) => return builtin::classes(d),
                TypeRef::Proto(p) => ty = self.protos[p].first_node,
                TypeRef::Unknown => return NodeClasses::NONE,
            }
        }
        NodeClasses::NONE
    }

    /// The innermost DEF name space around `offset`.
    pub fn scope_at(&self, offset: u32) -> usize {
        let mut best = 0;
        for (i, s) in self.scopes.iter().enumerate() {
            let inside = s.span.0 <= offset && offset <= s.span.1;
            if inside && s.span.1 - s.span.0 <= self.scopes[best].span.1 - self.scopes[best].span.0
            {
                best = i;
            }
        }
        best
    }

    /// The DEF names a USE or ROUTE at `offset` can name: the latest DEF of each name before
    /// it in its name space, sorted by name.
    pub fn visible_defs(&self, offset: u32) -> Vec<usize> {
        let scope = self.scope_at(offset);
        let mut by_name: HashMap<&str, usize> = HashMap::new();
        for (i, d) in self.defs.iter().enumerate() {
            if d.scope == scope && d.name_span.1 <= offset {
                by_name.insert(&d.name, i);
            }
        }
        let mut out: Vec<usize> = by_name.into_values().collect();
        out.sort_by(|a, b| self.defs[*a].name.cmp(&self.defs[*b].name));
        out
    }

    /// The PROTOs a node at `offset` can instantiate, innermost declaration of each name.
    pub fn visible_protos(&self, offset: u32) -> Vec<usize> {
        let mut by_name: HashMap<&str, usize> = HashMap::new();
        for (i, p) in self.protos.iter().enumerate() {
            let scope = p.visible_in;
            if p.span.1 <= offset && scope.0 <= offset && offset <= scope.1 {
                // Later and more deeply nested declarations win.
                by_name.insert(&p.name, i);
            }
        }
        let mut out: Vec<usize> = by_name.into_values().collect();
        out.sort_by(|a, b| self.protos[*a].name.cmp(&self.protos[*b].name));
        out
    }
}

struct Builder {
    index: Index,
    /// DEF name spaces, innermost last: scope index and names.
    defs: Vec<(usize, HashMap<Arc<str>, usize>)>,
    /// PROTO scopes, innermost last: where they are and their names.
    protos: Vec<(Span, HashMap<String, usize>)>,
    /// PROTOs whose body is being walked, innermost last.
    proto_stack: Vec<usize>,
    /// The PROTOs that node types named, in order (what a kept statement depends on).
    proto_reads: Vec<usize>,
    /// While a kept index is built: the kept fragments of big nodes (`kept`).
    nodes: Option<Box<kept::NodeFragments>>,
}

impl Builder {
    fn for_tree(tree: &Tree) -> Builder {
        let root = tree.root();
        Builder {
            index: Index {
                scopes: vec![Scope {
                    span: node_span(&root),
                }],
                dialect: crate::header::read_header(tree).0,
                ..Index::default()
            },
            defs: vec![(0, HashMap::new())],
            protos: vec![(node_span(&root), HashMap::new())],
            proto_stack: Vec::new(),
            proto_reads: Vec::new(),
            nodes: None,
        }
    }

    fn occur(&mut self, span: Span, symbol: Symbol, role: Role) {
        self.index
            .occurrences
            .push(Occurrence { span, symbol, role });
    }

    fn push_scope(&mut self, span: Span) {
        self.index.scopes.push(Scope { span });
        self.defs
            .push((self.index.scopes.len() - 1, HashMap::new()));
    }

    fn lookup_def(&self, name: &str) -> Option<usize> {
        self.defs.last().and_then(|(_, m)| m.get(name).copied())
    }

    fn lookup_proto(&self, name: &str) -> Option<usize> {
        self.protos
            .iter()
            .rev()
            .find_map(|(_, m)| m.get(name).copied())
    }

    fn statements(&mut self, parent: SyntaxNode<'_>) {
        for stmt in parent.child_nodes() {
            self.statement(stmt);
        }
    }

    fn statement(&mut self, stmt: SyntaxNode<'_>) {
        match stmt.kind() {
            NodeKind::Node => {
                self.node(stmt);
            }
            NodeKind::Use => self.use_node(stmt),
            NodeKind::Proto => self.proto(stmt, false),
            NodeKind::ExternProto => self.proto(stmt, true),
            NodeKind::Route => self.route(stmt),
            _ => {}
        }
    }

    fn node_walked(&mut self, n: SyntaxNode<'_>) -> TypeRef {
        let view = NodeView(n);
        let Some(type_tok) = view.type_name() else {
            return TypeRef::Unknown;
        };
        // Borrowed: a file has a type name per node, and most nodes have no DEF.
        let type_name = type_tok.text_lossy();
        let ty = match self.lookup_proto(&type_name) {
            Some(p) => {
                self.proto_reads.push(p);
                self.occur(span(&type_tok), Symbol::Proto(p), Role::Instance);
                TypeRef::Proto(p)
            }
            None => builtin::node(self.index.dialect, &type_name)
                .map_or(TypeRef::Unknown, TypeRef::Builtin),
        };
        if let Some(name_tok) = view.def_name() {
            let name: Arc<str> = text_of(&name_tok).into();
            let (scope, names) = self.defs.last().expect("a DEF scope");
            let (scope, hides) = (*scope, names.get(&name).copied());
            let i = self.index.defs.len();
            self.index.defs.push(DefEntry {
                name: name.clone(),
                name_span: span(&name_tok),
                node_span: node_span(&n),
                type_name: type_name.into(),
                ty,
                scope,
                hides,
            });
            self.defs.last_mut().expect("a DEF scope").1.insert(name, i);
            self.occur(span(&name_tok), Symbol::Def(i), Role::Definition);
        }
        for item in view.items() {
            match item.kind() {
                NodeKind::Field => {
                    let f = FieldView(item);
                    let mut inner = None;
                    if let Some(name) = f.name() {
                        let field = text_of(&name);
                        inner = self.inner_field(ty, &field);
                        if let TypeRef::Proto(p) = ty {
                            if let Some(d) = self.index.protos[p]
                                .decls
                                .iter()
                                .position(|d| d.name == field)
                            {
                                self.occur(span(&name), Symbol::Decl(p, d), Role::InstanceField);
                            }
                        }
                    }
                    self.value(f.value(), inner);
                }
                NodeKind::InterfaceDecl => self.value(DeclView(item).value(), None),
                NodeKind::Route => self.route(item),
                NodeKind::Proto => self.proto(item, false),
                NodeKind::ExternProto => self.proto(item, true),
                _ => {}
            }
        }
        ty
    }

    /// The type and accepted classes of field `name` of a node of type `ty`, where a value bound
    /// to it with IS would end up.
    fn inner_field(&self, ty: TypeRef, name: &str) -> Option<(Option<FieldType>, NodeClasses)> {
        match ty {
            TypeRef::Builtin(def) => builtin::field(def, name).map(|f| (Some(f.ty), f.accepts)),
            TypeRef::Proto(p) => {
                let decls = &self.index.protos[p].decls;
                find_declared(decls, name, |d| &d.name, |d| d.access).map(|d| {
                    (
                        d.ty,
                        if d.ty.is_some_and(FieldType::is_node) {
                            d.accepts
                        } else {
                            NodeClasses::NONE
                        },
                    )
                })
            }
            TypeRef::Unknown => None,
        }
    }

    /// `inner`: the type and classes of the field the value stands in (for IS: a node given to
    /// the PROTO ends up there, so the declaration accepts no more than it).
    fn value(&mut self, v: Option<Value<'_>>, inner: Option<(Option<FieldType>, NodeClasses)>) {
        match v {
            Some(Value::Node(n)) => {
                self.node(n);
            }
            Some(Value::Use(u)) => self.use_node(u),
            Some(Value::Is(is)) => {
                let (Some(target), Some(&p)) = (is_target(is), self.proto_stack.last()) else {
                    return;
                };
                let name = text_of(&target);
                if let Some(d) = self.index.protos[p]
                    .decls
                    .iter()
                    .position(|d| d.name == name)
                {
                    self.occur(span(&target), Symbol::Decl(p, d), Role::Is);
                    let decl = &mut self.index.protos[p].decls[d];
                    if let Some((Some(inner_ty), accepts)) = inner {
                        let same_type = decl.ty.is_none_or(|t| t == inner_ty);
                        if same_type && inner_ty.is_node() && !accepts.is_empty() {
                            let narrowed = NodeClasses(decl.accepts.0 & accepts.0);
                            if !narrowed.is_empty() {
                                decl.accepts = narrowed;
                            }
                        }
                    }
                }
            }
            Some(Value::Mf(list)) => {
                for child in list.child_nodes() {
                    match child.kind() {
                        NodeKind::Node => {
                            self.node(child);
                        }
                        NodeKind::Use => self.use_node(child),
                        _ => {}
                    }
                }
            }
            _ => {}
        }
    }

    fn use_node(&mut self, u: SyntaxNode<'_>) {
        let Some(name) = use_name(u) else { return };
        if let Some(i) = self.lookup_def(&text_of(&name)) {
            self.occur(span(&name), Symbol::Def(i), Role::Use);
        }
    }

    fn route(&mut self, r: SyntaxNode<'_>) {
        let Some([from, from_event, to, to_event]) = RouteView(r).parts() else {
            // An unfinished ROUTE still names its nodes.
            for t in r
                .significant_tokens()
                .filter(|t| t.kind() == wrl_syntax::TokenKind::Ident)
            {
                if let Some(i) = self.lookup_def(&text_of(&t)) {
                    self.occur(span(&t), Symbol::Def(i), Role::Route);
                }
            }
            return;
        };
        self.index.routes.push(RouteEntry {
            span: node_span(&r),
            from: self.lookup_def(&text_of(&from)),
            from_event: text_of(&from_event),
            to: self.lookup_def(&text_of(&to)),
            to_event: text_of(&to_event),
        });
        for (node, event) in [(from, from_event), (to, to_event)] {
            let Some(i) = self.lookup_def(&text_of(&node)) else {
                continue;
            };
            self.occur(span(&node), Symbol::Def(i), Role::Route);
            if let TypeRef::Proto(p) = self.index.defs[i].ty {
                let name = text_of(&event);
                if let Some(d) = self.index.protos[p]
                    .decls
                    .iter()
                    .position(|d| d.name == name)
                {
                    self.occur(span(&event), Symbol::Decl(p, d), Role::Route);
                }
            }
        }
    }

    fn proto(&mut self, p: SyntaxNode<'_>, external: bool) {
        if let Some(nodes) = self.nodes.as_mut() {
            // A PROTO inside a statement changes what type names after it name.
            nodes.declared();
        }
        let view = ProtoView(p);
        let Some(name_tok) = view.name() else { return };
        let i = self.index.protos.len();
        let visible_in = self.protos.last().expect("a PROTO scope").0;
        let mut decls = Vec::new();
        let mut values = Vec::new();
        for d in view.decls() {
            let (Some(access_tok), Some(type_tok), Some(decl_name)) =
                (d.access_token(), d.type_token(), d.name())
            else {
                continue;
            };
            let Some(access) = Access::from_keyword(&text_of(&access_tok)) else {
                continue;
            };
            let type_name = text_of(&type_tok);
            let value = d.value();
            decls.push(DeclEntry {
                access,
                ty: FieldType::from_name(&type_name),
                type_name,
                name: text_of(&decl_name),
                name_span: span(&decl_name),
                span: node_span(&d.0),
                value: value.map(|v| (v.start(), v.end())),
                accepts: NodeClasses::ANY,
            });
            values.push(value);
        }
        let name_spans: Vec<Span> = decls.iter().map(|d| d.name_span).collect();
        self.index.protos.push(ProtoEntry {
            name: text_of(&name_tok),
            name_span: span(&name_tok),
            span: node_span(&p),
            external,
            decls,
            first_node: TypeRef::Unknown,
            visible_in,
        });
        self.occur(span(&name_tok), Symbol::Proto(i), Role::Definition);
        for (d, (name_span, value)) in name_spans.into_iter().zip(values).enumerate() {
            self.occur(name_span, Symbol::Decl(i, d), Role::Definition);
            // Each default value is a DEF name space of its own.
            if let Some(v) = value {
                self.push_scope((v.start(), v.end()));
                self.value(Some(v), None);
                self.defs.pop();
            }
        }
        if let Some(body) = view.body() {
            self.push_scope(node_span(&body));
            self.protos.push((node_span(&body), HashMap::new()));
            self.proto_stack.push(i);
            let mut first = true;
            for stmt in body.child_nodes() {
                if stmt.kind() == NodeKind::Node && first {
                    first = false;
                    let ty = self.node(stmt);
                    self.index.protos[i].first_node = ty;
                } else {
                    self.statement(stmt);
                }
            }
            self.proto_stack.pop();
            self.protos.pop();
            self.defs.pop();
        }
        let name = self.index.protos[i].name.clone();
        self.protos
            .last_mut()
            .expect("a PROTO scope")
            .1
            .insert(name, i);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "#VRML V2.0 utf8
PROTO Box2 [ field SFVec3f size 1 1 1  field SFNode app NULL ] {
  DEF Inner Shape { geometry Box { size IS size } appearance IS app }
}
DEF T Transform { children [ DEF B Box2 { size 2 2 2 } USE B ] }
DEF Inner Group { }
ROUTE T.translation_changed TO T.set_translation
";

    fn at(needle: &str, nth: usize) -> u32 {
        SRC.match_indices(needle).nth(nth).unwrap().0 as u32
    }

    #[test]
    fn resolves_defs_protos_and_decls_by_scope() {
        let tree = wrl_syntax::parse(SRC.as_bytes().to_vec());
        let idx = Index::build(&tree);
        assert_eq!(idx.protos.len(), 1);
        assert_eq!(idx.protos[0].decls.len(), 2);
        assert!(matches!(idx.protos[0].first_node, TypeRef::Builtin(d) if d.name == "Shape"));
        // USE B names the Box2 instance.
        let b = idx.occurrence_at(at("B ]", 0)).unwrap();
        assert_eq!((b.role, idx.name(b.symbol)), (Role::Use, "B"));
        // `size IS size`: the IS target is the declaration.
        let is = idx.occurrence_at(at("size }", 0)).unwrap();
        assert_eq!((is.role, is.symbol), (Role::Is, Symbol::Decl(0, 0)));
        // The instance's field `size` is the declaration too.
        let f = idx.occurrence_at(at("size 2", 0)).unwrap();
        assert_eq!(
            (f.role, f.symbol),
            (Role::InstanceField, Symbol::Decl(0, 0))
        );
        // The two DEF Inner are different nodes in different name spaces.
        let inner: Vec<_> = idx
            .defs
            .iter()
            .filter(|d| &*d.name == "Inner")
            .map(|d| d.scope)
            .collect();
        assert_eq!(inner.len(), 2);
        assert_ne!(inner[0], inner[1]);
        // ROUTE ends name T.
        let t = idx
            .occurrences_of(idx.occurrence_at(at("T Transform", 0) + 1).unwrap().symbol)
            .count();
        assert_eq!(t, 3);
    }

    #[test]
    fn routes_hidden_defs_and_what_a_proto_node_field_accepts() {
        let tree = wrl_syntax::parse(SRC.as_bytes().to_vec());
        let idx = Index::build(&tree);
        // `appearance IS app`: an instance may pass only what Shape.appearance takes.
        let app = &idx.protos[0].decls[1];
        assert_eq!(app.name, "app");
        assert_eq!(
            app.accepts,
            crate::node_table::node_def("Shape")
                .and_then(|d| d.field("appearance"))
                .unwrap()
                .accepts
        );
        assert_eq!(idx.protos[0].decls[0].accepts, NodeClasses::ANY);
        let r = &idx.routes[0];
        let t = idx.defs.iter().position(|d| &*d.name == "T");
        assert_eq!((r.from, r.to), (t, t));
        assert_eq!(
            (r.from_event.as_str(), r.to_event.as_str()),
            ("translation_changed", "set_translation")
        );
        let again = "#VRML V2.0 utf8\nDEF A Group { }\nDEF A Group { }\nUSE A\n";
        let idx = Index::build(&wrl_syntax::parse(again.as_bytes().to_vec()));
        assert_eq!(idx.defs[1].hides, Some(0));
        assert_eq!(idx.defs[0].hides, None);
        assert_eq!(idx.def_at(again.rfind('A').unwrap() as u32), Some(1));
    }

    #[test]
    fn visibility_follows_position_and_scope() {
        let tree = wrl_syntax::parse(SRC.as_bytes().to_vec());
        let idx = Index::build(&tree);
        let names = |offset: u32| {
            idx.visible_defs(offset)
                .into_iter()
                .map(|i| idx.defs[i].name.to_string())
                .collect::<Vec<_>>()
        };
        assert_eq!(names(at("ROUTE", 0)), ["B", "Inner", "T"]);
        assert_eq!(
            names(at("geometry", 0)),
            ["Inner"],
            "inside the PROTO body only its own DEFs"
        );
        assert_eq!(idx.visible_protos(at("DEF T", 0)), [0]);
        assert!(
            idx.visible_protos(at("Box2", 0)).is_empty(),
            "not before its declaration"
        );
    }
}
