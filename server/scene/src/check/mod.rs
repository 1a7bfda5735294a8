//! Validation: walks the tree once with the node table and the scene index (which resolves every
//! DEF, USE, ROUTE end and PROTO name: [`crate::names`]), and reports what a VRML97 browser would
//! reject or silently get wrong.
//!
//! The header decides the rules ([`crate::builtin`]): a VRML97 file is checked against the
//! VRML97 node table, an X3D classic file against X3D's. In a VRML97 file, what X3D defines is
//! a warning (`x3d-in-vrml97`), and so is a known vendor extension (`vendor-extension`, also in
//! X3D files); `--strict` makes both errors (see [`strict`]).

mod elevation_grid;
mod extrusion;
mod geometry;
mod index_lists;
mod interpolators;
mod kept;
mod members;
mod proto_names;
mod statement_cache;
mod suggest;
mod use_cycle;
mod values;
mod x3d_rules;

use std::collections::HashMap;
use std::rc::Rc;

use crate::diagnostic::{Diagnostic, Severity};
use crate::field_type::{Access, FieldType, NodeClasses, Origin};
use crate::header::{read_header, Dialect};
use crate::names::{Index, TypeRef};
use crate::node_table::{self, NodeDef};
use crate::statement_env::StatementEnv;
use crate::syntax_view::{
    is_target, text_of, use_name, DeclView, FieldView, NodeView, ProtoView, RouteView, Value,
};
use wrl_syntax::{NodeKind, SyntaxNode, SyntaxToken, Tree};

pub use index_lists::CheckCache;
use index_lists::ListSource;
pub use members::{Decl, Member, NodeType, ProtoType};
pub use suggest::{one_edit_apart, suggest};

/// Everything `wrlc check` reports for a parsed file, sorted by position, including a
/// `coded-decode` error for every coded node that `wrlc decode` would refuse.
pub fn check(tree: &Tree) -> Vec<Diagnostic> {
    check_with(tree, &Index::build(tree), ListSource::Fresh, true, None)
}

/// [`check`] for one version of a document that changes: what it learnt about the previous
/// versions' unchanged index lists is reused from `cache`, and kept for the next version.
/// Coded nodes are not decoded here: decoding them on every edit costs too much, so the
/// editor decodes them on save (the language server's `coded-decode` errors).
pub fn check_cached(tree: &Tree, cache: &CheckCache) -> Vec<Diagnostic> {
    check_cached_with_index(tree, &cache.index(tree), cache)
}

/// [`check_cached`] with the document's scene index, when the caller has built it already (the
/// language server keeps one per version for its features).
pub fn check_cached_with_index(tree: &Tree, index: &Index, cache: &CheckCache) -> Vec<Diagnostic> {
    let _alone = cache.checking.lock().unwrap_or_else(|e| e.into_inner());
    cache.begin();
    let mut env = StatementEnv::for_tree(tree);
    let out = check_with(
        tree,
        index,
        ListSource::Cached(cache),
        false,
        Some(&mut env),
    );
    cache.end(env.into_pinned());
    out
}

/// `env`: given with a cached `lists`, plain top-level statements unchanged since the last
/// check are not checked again (`statement_cache`).
fn check_with<'a>(
    tree: &'a Tree,
    index: &'a Index,
    lists: ListSource<'a>,
    decode_coded: bool,
    mut env: Option<&mut StatementEnv>,
) -> Vec<Diagnostic> {
    let (dialect, header) = read_header(tree);
    let mut out: Vec<Diagnostic> = header.into_iter().collect();
    if dialect == Dialect::Unsupported {
        return out; // another language: its syntax errors would be noise
    }
    let mut checker = Checker {
        dialect,
        version: crate::header::version(tree),
        out: Vec::new(),
        index,
        coded: CODED_NODE_TYPES.with(Rc::clone),
        protos: HashMap::new(),
        defs: HashMap::new(),
        proto_stack: Vec::new(),
        lists,
        saw_coded: false,
        vendor_bodies: Vec::new(),
        reads: Default::default(),
        proto_reads: Default::default(),
        tree,
        node_keys: None,
        nested: Vec::new(),
    };
    let root = tree.root();
    let cache = match lists {
        ListSource::Cached(cache) => env.as_mut().map(|env| (cache, env)),
        ListSource::Fresh => None,
    };
    let mut errors = Vec::new();
    match cache {
        Some((cache, env)) => {
            let stmts: Vec<SyntaxNode<'_>> = root.child_nodes().collect();
            let mut next = 0;
            while next < stmts.len() {
                next += checker.statements_kept(&stmts[next..], cache, env, &mut errors);
            }
        }
        None => {
            for stmt in root.child_nodes() {
                checker.statement(stmt, NodeClasses::CHILD, TOP_LEVEL);
            }
            errors = tree.errors();
        }
    }
    for e in errors {
        // The body of a vendor's undeclared node follows that vendor's syntax, which only its
        // browser reads; the others skip the node.
        let vendor = checker
            .vendor_bodies
            .iter()
            .find(|(start, end, _)| *start <= e.start && e.end <= *end);
        out.push(match vendor {
            Some((_, _, what)) => Diagnostic::warning(
                "vendor-extension",
                e.start,
                e.end,
                format!(
                    "{}, inside {what}, whose body only its vendor's browser reads",
                    e.message
                ),
            ),
            None => Diagnostic::error("syntax", e.start, e.end, e.message),
        });
    }
    out.extend(proto_names::duplicates(index, tree.text()));
    // The interfaces above do not say everything `decode` requires (a USE where a coded node
    // must hold its own Color, residuals that overflow, ...): decoding is the check.
    out.extend(checker.out);
    if decode_coded && checker.saw_coded {
        // One error per place: an unknown field, say, is already reported by the walk.
        for p in coded_decode_problems(tree) {
            let known = out
                .iter()
                .any(|d| d.severity == Severity::Error && (d.start, d.end) == (p.start, p.end));
            if !known {
                out.push(p);
            }
        }
    }
    out.sort_by_key(|d| (d.start, d.end, d.severity));
    out
}

/// An error (`coded-decode`) for every coded node that `wrlc decode` would refuse.
fn coded_decode_problems(tree: &Tree) -> Vec<Diagnostic> {
    crate::decode::decode_tree(tree)
        .nodes
        .into_iter()
        .filter_map(|n| n.result.err())
        .map(|p| Diagnostic::error("coded-decode", p.start, p.end, p.message))
        .collect()
}

thread_local! {
    /// [`coded_node_types`], made once per thread: reading the declarations again for every
    /// check cost more than checking a small scene.
    static CODED_NODE_TYPES: Rc<HashMap<String, Rc<ProtoType>>> = Rc::new(coded_node_types());
}

/// The coded node types with their normative interfaces: known in every file, so coded nodes
/// check cleanly whether or not their PROTO declarations are present (coding-spec §8.5). A
/// file's own declarations of them take precedence.
fn coded_node_types() -> HashMap<String, Rc<ProtoType>> {
    let prelude = wrl_syntax::parse(crate::coded::protos::all_declarations().into_bytes());
    let prelude_index = Index::build(&prelude);
    let mut checker = Checker {
        dialect: Dialect::Vrml97,
        version: (2, 0),
        out: Vec::new(),
        index: &prelude_index,
        coded: Rc::default(),
        protos: HashMap::new(),
        defs: HashMap::new(),
        proto_stack: Vec::new(),
        lists: ListSource::Fresh,
        saw_coded: false,
        vendor_bodies: Vec::new(),
        reads: Default::default(),
        proto_reads: Default::default(),
        tree: &prelude,
        node_keys: None,
        nested: Vec::new(),
    };
    for stmt in prelude.root().child_nodes() {
        checker.statement(stmt, NodeClasses::CHILD, "the coded node declarations");
    }
    debug_assert!(
        checker.out.is_empty(),
        "the declarations check cleanly: {:?}",
        checker.out
    );
    let Checker { index, protos, .. } = checker;
    protos
        .into_iter()
        .map(|(p, ty)| (index.protos[p].name.clone(), ty))
        .collect()
}

/// The warning codes `--strict` makes errors: what X3D defines in a VRML97 file, vendor
/// extensions, and a Script's restated built-in events (for users who target a strict VRML97
/// browser).
pub const STRICT_CODES: [&str; 3] = ["x3d-in-vrml97", "vendor-extension", "script-builtin-event"];

/// Makes the warnings of [`STRICT_CODES`] errors.
pub fn strict(diags: &mut [Diagnostic]) {
    for d in diags.iter_mut().filter(|d| STRICT_CODES.contains(&d.code)) {
        d.severity = Severity::Error;
    }
}

/// Whether any diagnostic is an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(|d| d.severity == Severity::Error)
}

#[derive(Clone)]
struct Def<'a> {
    /// `None` for a DEF of a kept check that was replayed: found from the index's span when a
    /// USE needs it (finding every replayed DEF's node was most of a replay: 15% of an edit
    /// on an avatar of 554 DEFs).
    node: Option<SyntaxNode<'a>>,
    ty: NodeType,
}

struct Checker<'a> {
    dialect: Dialect,
    /// The version the header names, (2, 0) for VRML97: which older field names are valid.
    version: (u8, u8),
    out: Vec<Diagnostic>,
    /// Which DEF each name stands for, and which PROTO each type name.
    index: &'a Index,
    /// The coded node types, known in every file unless it declares them itself.
    coded: Rc<HashMap<String, Rc<ProtoType>>>,
    /// The checked PROTO declarations, by index into [`Index::protos`].
    protos: HashMap<usize, Rc<ProtoType>>,
    /// The DEF'd nodes met so far with their types, by index into [`Index::defs`].
    defs: HashMap<usize, Def<'a>>,
    /// PROTOs whose body is being walked, innermost last.
    proto_stack: Vec<Rc<ProtoType>>,
    lists: ListSource<'a>,
    /// A node of a coded type was met (so the scene is decoded as part of the check).
    saw_coded: bool,
    /// The spans of undeclared vendor nodes ("the CosmoWorlds node CoKeyframeAnimation").
    vendor_bodies: Vec<(u32, u32, String)>,
    /// The DEFs whose nodes a USE made the check read (a kept statement check holds only
    /// while they are unchanged).
    reads: std::cell::RefCell<Vec<usize>>,
    /// The PROTOs whose instances the check met (the same, for their declarations).
    proto_reads: std::cell::RefCell<Vec<usize>>,
    tree: &'a Tree,
    /// Inside a plain statement checked anew: what keys the kept checks of its big nodes.
    node_keys: Option<kept::NodeKeys>,
    /// The kept node checks used or made, in order (address and key): what a kept check
    /// around them carries into the next version.
    nested: Vec<(usize, u64)>,
}

const TOP_LEVEL: &str = "the top level of the scene";

/// What a top-level statement that is not plain shows later statements, when that can be
/// said without its identity (see `statement_env::Shown`).
fn declared(index: &Index, stmt: &SyntaxNode<'_>) -> Option<Vec<String>> {
    let inside = |span: (u32, u32)| stmt.start() <= span.0 && span.1 <= stmt.end();
    let defs = || {
        let from = index.defs.partition_point(|d| d.node_span.0 < stmt.start());
        index.defs[from..]
            .iter()
            .take_while(|d| d.node_span.0 < stmt.end())
            .count()
    };
    let protos = || {
        index
            .protos
            .iter()
            .filter(|p| inside(p.span))
            .map(|p| (p.name.as_str(), p.external))
            .collect::<Vec<_>>()
    };
    let scopes = || index.scopes.iter().filter(|s| inside(s.span)).count();
    crate::statement_env::shown(stmt, protos, defs, scopes)
}

fn span(t: &SyntaxToken<'_>) -> (u32, u32) {
    (t.start(), t.end())
}

impl<'a> Checker<'a> {
    fn vrml97(&self) -> bool {
        self.dialect != Dialect::X3d
    }

    /// Warns about a built-in name the file's own language does not define: an X3D name in a
    /// VRML97 file (`what` is "Viewpoint.centerOfRotation", "node MetadataSet"), or a vendor's
    /// extension anywhere.
    fn origin_warning(&mut self, origin: Option<Origin>, what: &str, at: (u32, u32)) {
        let d = match origin {
            Some(Origin::X3d) if self.vrml97() => Diagnostic::warning(
                "x3d-in-vrml97",
                at.0,
                at.1,
                format!("{what} is X3D; strict VRML97 browsers do not know it"),
            ),
            Some(Origin::Vendor(v)) => Diagnostic::warning(
                "vendor-extension",
                at.0,
                at.1,
                format!("{what} is an extension of {v}; other browsers do not know it"),
            ),
            Some(Origin::OldName { now, until }) if self.version > until => {
                let (major, minor) = self.version;
                Diagnostic::error(
                    "unknown-field",
                    at.0,
                    at.1,
                    format!(
                        "{what} is the name of {now} in files up to version {}.{}; \
                         a version {major}.{minor} file writes '{now}'",
                        until.0, until.1
                    ),
                )
                .with_suggestion(Some(now.to_string()))
            }
            _ => return,
        };
        self.out.push(d);
    }

    fn error(&mut self, code: &'static str, at: (u32, u32), message: String) {
        self.out.push(Diagnostic::error(code, at.0, at.1, message));
    }

    fn statement(&mut self, stmt: SyntaxNode<'a>, accepts: NodeClasses, place: &str) {
        match stmt.kind() {
            NodeKind::Node => {
                self.node(stmt, accepts, place);
            }
            NodeKind::Use => self.use_node(stmt, accepts, place),
            NodeKind::Proto => self.proto(stmt),
            NodeKind::ExternProto => self.extern_proto(stmt),
            NodeKind::Route => self.route(stmt),
            NodeKind::X3dStatement => self.x3d_statement(stmt),
            _ => {}
        }
    }

    /// PROFILE, COMPONENT, UNIT, META, IMPORT and EXPORT. In a VRML97 file the first four are
    /// X3D's (a warning: X3D browsers read them, VRML97 browsers do not); IMPORT and EXPORT wire
    /// nodes across files, which a VRML97 scene cannot do (an error). In an X3D file the names
    /// they give are checked.
    fn x3d_statement(&mut self, stmt: SyntaxNode<'a>) {
        let toks: Vec<SyntaxToken<'a>> = stmt.significant_tokens().collect();
        let Some(word_tok) = toks.first() else { return };
        let word = text_of(word_tok);
        let at = (stmt.start(), stmt.end());
        if self.vrml97() {
            if matches!(word.as_str(), "IMPORT" | "EXPORT") {
                self.error(
                    "x3d-statement",
                    at,
                    format!("{word} is an X3D statement; it is not allowed in a VRML97 file"),
                );
            } else {
                self.out.push(Diagnostic::warning(
                    "x3d-in-vrml97",
                    at.0,
                    at.1,
                    format!("{word} is an X3D statement; strict VRML97 browsers do not read it"),
                ));
            }
            return;
        }
        let Some(arg) = toks
            .get(1)
            .filter(|t| t.kind() == wrl_syntax::TokenKind::Ident)
        else {
            return;
        };
        let name = text_of(arg);
        let problem = match word.as_str() {
            "PROFILE" if !x3d_rules::PROFILES.contains(&name.as_str()) => Some(format!(
                "unknown profile '{name}'; X3D's are {}",
                x3d_rules::PROFILES.join(", ")
            )),
            "COMPONENT" => x3d_rules::component_problem(&name),
            "UNIT" if !x3d_rules::UNIT_CATEGORIES.contains(&name.as_str()) => Some(format!(
                "unknown unit category '{name}'; X3D's are {}",
                x3d_rules::UNIT_CATEGORIES.join(", ")
            )),
            _ => None,
        };
        if let Some(message) = problem {
            self.error("x3d-statement", span(arg), message);
        }
    }

    /// The type of node `n`, whose type name is `tok`.
    fn resolve_type(&mut self, n: SyntaxNode<'a>, tok: &SyntaxToken<'a>) -> NodeType {
        let name = text_of(tok);
        self.saw_coded |= crate::coded::protos::CODED_TYPES.contains(&name.as_str());
        let indexed = self.index.node_type(tok);
        if let TypeRef::Proto(p) = indexed {
            self.proto_reads.borrow_mut().push(p);
            if let Some(proto) = self.protos.get(&p) {
                return NodeType::Proto(proto.clone());
            }
        }
        if let Some(proto) = self.coded.get(&name) {
            return NodeType::Proto(proto.clone());
        }
        if self.proto_stack.iter().any(|p| p.name == name) {
            self.error(
                "proto-recursive",
                span(tok),
                format!("PROTO {name} instantiates itself in its own body"),
            );
            return NodeType::Unknown;
        }
        if let TypeRef::Builtin(def) = indexed {
            self.origin_warning(Some(def.origin), &format!("node {name}"), span(tok));
            return NodeType::Builtin(def);
        }
        if let Some(vendor) = crate::vendor::node(&name) {
            self.origin_warning(
                Some(Origin::Vendor(vendor)),
                &format!("node {name}"),
                span(tok),
            );
            let what = format!("the {vendor} node {name}");
            self.vendor_bodies.push((n.start(), n.end(), what));
            return NodeType::Unknown;
        }
        let mut coded: Vec<&String> = self.coded.keys().collect();
        coded.sort();
        let protos: Vec<String> = self
            .index
            .visible_protos(tok.start())
            .into_iter()
            .map(|p| self.index.protos[p].name.clone())
            .chain(coded.into_iter().cloned())
            .collect();
        let mut candidates = crate::builtin::node_names(self.dialect);
        candidates.extend(protos.iter().map(String::as_str));
        let hint = suggest(&name, candidates).map(str::to_string);
        let mut message = format!("unknown node type '{name}'");
        if let Some(h) = &hint {
            message.push_str(&format!("; did you mean '{h}'?"));
        } else {
            message.push_str(if self.vrml97() {
                " (not a VRML97 or X3D node, and no PROTO or EXTERNPROTO declares it)"
            } else {
                " (not an X3D node, and no PROTO or EXTERNPROTO declares it)"
            });
        }
        self.out.push(
            Diagnostic::error("unknown-node", tok.start(), tok.end(), message)
                .with_suggestion(hint),
        );
        NodeType::Unknown
    }

    fn check_context(&mut self, ty: &NodeType, at: (u32, u32), accepts: NodeClasses, place: &str) {
        let classes = ty.classes();
        if !classes.is_empty() && !classes.intersects(accepts) {
            self.error(
                "node-context",
                at,
                format!(
                    "{} node cannot stand in {place}, which holds {}",
                    ty.name(),
                    accepts.describe()
                ),
            );
        }
    }

    /// Checks a node and everything in it; returns its type.
    fn node_checked(&mut self, n: SyntaxNode<'a>, accepts: NodeClasses, place: &str) -> NodeType {
        let view = NodeView(n);
        let Some(type_tok) = view.type_name() else {
            return NodeType::Unknown;
        };
        let mut ty = self.resolve_type(n, &type_tok);
        self.check_context(&ty, span(&type_tok), accepts, place);
        // Registered before the body, so a node's own fields and ROUTEs can refer to it.
        let def_key = view.def_name().and_then(|name| {
            let i = self.index.def_at(name.start())?;
            if self.index.defs[i].hides.is_some() {
                self.out.push(Diagnostic::warning(
                    "def-duplicate",
                    name.start(),
                    name.end(),
                    format!(
                        "'{}' is defined again; later USEs refer to this node",
                        text_of(&name)
                    ),
                ));
            }
            self.defs.insert(
                i,
                Def {
                    node: Some(n),
                    ty: ty.clone(),
                },
            );
            Some(i)
        });
        if let NodeType::Builtin(def) = ty {
            if def.name == "Script" {
                let decls = self.script_decls(&view);
                ty = NodeType::Script(Rc::new(decls));
                if let Some(i) = def_key {
                    self.defs.insert(
                        i,
                        Def {
                            node: Some(n),
                            ty: ty.clone(),
                        },
                    );
                }
            }
        }
        for item in view.items() {
            match item.kind() {
                NodeKind::Field => self.field(FieldView(item), &ty),
                NodeKind::InterfaceDecl
                    if !matches!(ty, NodeType::Script(_) | NodeType::Unknown) =>
                {
                    self.error(
                        "unknown-field",
                        (item.start(), item.end()),
                        format!(
                            "only Script nodes and PROTOs declare fields; {} does not",
                            ty.name()
                        ),
                    );
                }
                NodeKind::Route => self.route(item),
                NodeKind::Proto => self.proto(item),
                NodeKind::ExternProto => self.extern_proto(item),
                _ => {}
            }
        }
        if let NodeType::Builtin(def) = ty {
            let resolve = |v: &Value<'a>| self.resolve_node(v);
            let mut found = Vec::new();
            geometry::check(def, &view, &resolve, self.lists, &mut found);
            if let Some(counts) = interpolators::check(def, &view, &mut found) {
                if let Some(proto) = self.proto_stack.last() {
                    proto.key_counts.borrow_mut().push(counts);
                }
            }
            self.out.extend(found);
        }
        if let NodeType::Proto(proto) = &ty {
            self.instance_key_counts(proto, &view, span(&type_tok));
        }
        ty
    }

    /// An instance gives the key or keyValue of an interpolator in the PROTO body (bound with
    /// IS): their counts must fit, as in a plain interpolator. The error points at the
    /// instance's value of the field that decides (keyValue first), or at its type name.
    fn instance_key_counts(&mut self, proto: &ProtoType, view: &NodeView<'a>, at: (u32, u32)) {
        use interpolators::CountSource;
        for rule in proto.key_counts.borrow().iter() {
            let mut nested = false;
            let mut place = None;
            let mut count = |source: &CountSource| match source {
                CountSource::Written(n) => *n,
                CountSource::Bound(name) => match view.field(name).and_then(|f| f.value()) {
                    // An instance inside another PROTO's body passes its own interface on.
                    Some(Value::Is(_)) => {
                        nested = true;
                        0
                    }
                    Some(v) => {
                        place.get_or_insert((v.start(), v.end()));
                        geometry::count_numbers(&v)
                    }
                    None => proto.default_counts.get(name).copied().unwrap_or(0),
                },
            };
            let numbers = count(&rule.key_value);
            let keys = count(&rule.key);
            if nested {
                continue;
            }
            if let Some(problem) = interpolators::count_problem(rule.type_name, keys, numbers) {
                let message = format!("{problem} (from this instance of {})", proto.name);
                self.error("key-count", place.unwrap_or(at), message);
            }
        }
    }

    /// The node of the DEF `i` (an index into `Index::defs`) the check has registered.
    fn def_node(&self, i: usize) -> Option<SyntaxNode<'a>> {
        let def = self.defs.get(&i)?;
        def.node.or_else(|| {
            let span = self.index.defs.get(i)?.node_span;
            self.tree
                .root()
                .ancestors_at(span.0)
                .into_iter()
                .find(|n| n.kind() == NodeKind::Node && (n.start(), n.end()) == span)
        })
    }

    /// The node a value stands for: the node itself, or the node its USE names.
    fn resolve_node(&self, v: &Value<'a>) -> Option<NodeView<'a>> {
        match v {
            Value::Node(n) => Some(NodeView(*n)),
            Value::Use(u) => {
                let i = self.index.def_at(use_name(*u)?.start())?;
                let node = self.def_node(i)?;
                self.reads.borrow_mut().push(i);
                Some(NodeView(node))
            }
            _ => None,
        }
    }

    fn script_decls(&mut self, view: &NodeView<'a>) -> Vec<Decl> {
        let mut decls = Vec::new();
        for item in view.items().filter(|i| i.kind() == NodeKind::InterfaceDecl) {
            if let Some(decl) = self.decl(DeclView(item), true) {
                if decl.access == Access::ExposedField && self.vrml97() {
                    self.error("exposedfield-in-script", (item.start(), item.end()), format!("a Script cannot declare an exposedField ('{}'); use a field with an eventIn and eventOut", decl.name));
                }
                if let Some(builtin) =
                    crate::builtin::node(self.dialect, "Script").and_then(|d| d.field(&decl.name))
                {
                    self.script_builtin_clash(&decl, builtin);
                }
                decls.push(decl);
            }
        }
        self.check_conflicts(&decls);
        decls
    }

    /// A Script declaration whose name Script already has. Restating an implied event of one
    /// of Script's own exposedFields (`eventOut MFString url_changed`,
    /// animated/ICTS_index__2.wrl) with its type and direction names that very event, and
    /// browsers (X_ITE, for one) play such files: a warning. Anything else clashes.
    fn script_builtin_clash(&mut self, decl: &Decl, builtin: &node_table::FieldDef) {
        let direction = if decl.name.starts_with("set_") {
            Access::EventIn
        } else {
            Access::EventOut
        };
        if decl.name == builtin.name {
            let message = format!("'{}' is already a field of Script", decl.name);
            self.error("interface-conflict", decl.span, message);
        } else if decl.access == direction && decl.ty == Some(builtin.ty) {
            self.out.push(Diagnostic::warning(
                "script-builtin-event",
                decl.span.0,
                decl.span.1,
                format!(
                    "'{}' repeats the event of Script's exposedField {}; browsers take it as \
                     that event, strict VRML97 readers as a clash",
                    decl.name, builtin.name
                ),
            ));
        } else {
            let message = format!(
                "'{}' clashes with the events of Script's exposedField {}",
                decl.name, builtin.name
            );
            self.error("interface-conflict", decl.span, message);
        }
    }

    /// Reads one interface declaration; checks its type name and its value.
    fn decl(&mut self, d: DeclView<'a>, values: bool) -> Option<Decl> {
        let access_tok = d.access_token()?;
        let access = Access::from_keyword(&text_of(&access_tok))?;
        if self.vrml97() && access_tok.kind() == wrl_syntax::TokenKind::Ident {
            self.out.push(Diagnostic::warning(
                "x3d-in-vrml97",
                access_tok.start(),
                access_tok.end(),
                format!(
                    "'{}' is X3D; VRML97 says {} (strict VRML97 browsers do not read it)",
                    text_of(&access_tok),
                    access.keyword()
                ),
            ));
        }
        let type_tok = d.type_token()?;
        let name_tok = d.name()?;
        let ty = FieldType::from_name(&text_of(&type_tok));
        if let Some(t) = ty.filter(|t| t.is_x3d_only() && self.vrml97()) {
            self.out.push(Diagnostic::warning(
                "x3d-in-vrml97",
                type_tok.start(),
                type_tok.end(),
                format!("{t} is an X3D field type; strict VRML97 browsers do not know it"),
            ));
        }
        if ty.is_none() {
            let names = FieldType::ALL.map(|t| t.name());
            let hint = suggest(&text_of(&type_tok), names).map(str::to_string);
            let msg = format!(
                "unknown field type '{}'{}",
                text_of(&type_tok),
                hint.as_ref()
                    .map(|h| format!("; did you mean '{h}'?"))
                    .unwrap_or_default()
            );
            self.out.push(
                Diagnostic::error("field-type", type_tok.start(), type_tok.end(), msg)
                    .with_suggestion(hint),
            );
        }
        self.bad_numbers(&d.value());
        if let (Some(ty), Some(value), true) = (ty, d.value(), values) {
            match value {
                Value::Is(is) => self.is_ref(is, ty, access, &name_tok),
                _ => {
                    // (Each PROTO default value is a DEF name space of its own, a Script's field
                    // values belong to the scene around the Script: the index knows.)
                    self.value(
                        &value,
                        ty,
                        NodeClasses::ANY,
                        &format!("field {}", text_of(&name_tok)),
                    );
                }
            }
        }
        Some(Decl::new(text_of(&name_tok), ty, access, span(&name_tok)))
    }

    fn check_conflicts(&mut self, decls: &[Decl]) {
        let mut seen: HashMap<&str, &Decl> = HashMap::new();
        for d in decls {
            if seen.insert(&d.name, d).is_some() {
                self.error(
                    "interface-conflict",
                    d.span,
                    format!("'{}' is declared twice", d.name),
                );
            }
        }
        for d in decls {
            let implied = d
                .name
                .strip_prefix("set_")
                .filter(|_| d.access == Access::EventIn)
                .or_else(|| {
                    d.name
                        .strip_suffix("_changed")
                        .filter(|_| d.access == Access::EventOut)
                });
            if let Some(base) = implied {
                if seen
                    .get(base)
                    .is_some_and(|b| b.access == Access::ExposedField)
                {
                    self.error(
                        "interface-conflict",
                        d.span,
                        format!(
                            "'{}' clashes with the implicit event of exposedField '{base}'",
                            d.name
                        ),
                    );
                }
            }
        }
    }

    /// Words inside a number array that are not numbers: a lexical error, whatever the field.
    fn bad_numbers(&mut self, value: &Option<Value<'a>>) {
        let Some(Value::NumArray(t)) = value else {
            return;
        };
        if !t.array_info().has_bad {
            return;
        }
        if let Some((at, word)) = wrl_syntax::numbers::words(t.text())
            .find(|(_, w)| wrl_syntax::numbers::parse_float(w).is_none())
        {
            let at = t.start() + at as u32;
            self.error(
                "syntax",
                (at, at + word.len() as u32),
                format!("'{}' is not a number", String::from_utf8_lossy(word)),
            );
        }
    }

    fn field(&mut self, f: FieldView<'a>, ty: &NodeType) {
        let Some(name_tok) = f.name() else { return };
        let name = text_of(&name_tok);
        let value = f.value();
        self.bad_numbers(&value);
        let member = ty.member(&name);
        let Some(member) = member else {
            if !ty.is_unknown() {
                let names = ty.member_names();
                let hint = suggest(&name, names.iter().map(String::as_str)).map(str::to_string);
                let mut message = format!("{} has no field '{name}'", ty.name());
                if let Some(h) = &hint {
                    message.push_str(&format!("; did you mean '{h}'?"));
                }
                self.out.push(
                    Diagnostic::error("unknown-field", name_tok.start(), name_tok.end(), message)
                        .with_suggestion(hint),
                );
            }
            if let Some(v) = value {
                self.walk_nodes(&v, NodeClasses::ANY, &name);
            }
            return;
        };
        // A field of an X3D node in a VRML97 file is X3D too: the node's warning says it.
        if member.origin != ty.origin() {
            self.origin_warning(
                member.origin,
                &format!("{}.{name}", ty.name()),
                span(&name_tok),
            );
        }
        let Some(value) = value else { return };
        if let Value::Is(is) = value {
            if let Some(ty) = member.ty {
                self.is_ref(is, ty, member.role, &name_tok);
            }
            return;
        }
        if !member.role.has_value() {
            let role = if member.role == Access::EventIn {
                "an eventIn"
            } else {
                "an eventOut"
            };
            self.error("event-value", span(&name_tok), format!("'{name}' is {role} of {}; it cannot be given a value (only IS, inside a PROTO)", ty.name()));
            self.walk_nodes(&value, NodeClasses::ANY, &name);
            return;
        }
        match member.ty {
            Some(fty) => self.value(
                &value,
                fty,
                member.accepts,
                &format!("{}.{name}", ty.name()),
            ),
            None => self.walk_nodes(&value, NodeClasses::ANY, &name),
        }
    }

    /// Checks a value against its type and walks the nodes inside it.
    fn value(&mut self, value: &Value<'a>, ty: FieldType, accepts: NodeClasses, place: &str) {
        if let Some(d) = values::check_value(value, ty, b"") {
            self.out.push(d);
        }
        if ty.is_node() {
            self.walk_nodes(value, accepts, place);
        }
    }

    fn walk_nodes(&mut self, value: &Value<'a>, accepts: NodeClasses, place: &str) {
        match *value {
            Value::Node(n) => {
                self.node(n, accepts, place);
            }
            Value::Use(u) => self.use_node(u, accepts, place),
            Value::Mf(list) => {
                for child in list.child_nodes() {
                    match child.kind() {
                        NodeKind::Node => {
                            self.node(child, accepts, place);
                        }
                        NodeKind::Use => self.use_node(child, accepts, place),
                        _ => {}
                    }
                }
            }
            _ => {}
        }
    }

    fn use_node(&mut self, u: SyntaxNode<'a>, accepts: NodeClasses, place: &str) {
        let Some(name_tok) = use_name(u) else { return };
        let name = text_of(&name_tok);
        let found = self
            .index
            .def_at(name_tok.start())
            .map(|i| (i, self.defs.get(&i).map(|d| d.ty.clone())));
        match found {
            Some((i, Some(ty))) => {
                let (start, end) = self.index.defs[i].node_span;
                let inside = start <= u.start() && u.end() <= end;
                if inside {
                    // A USE inside the node it names: whether that is a cycle depends on
                    // the nodes between the two, which a kept check inside holds only while
                    // they are unchanged.
                    self.reads.borrow_mut().push(i);
                }
                self.check_context(&ty, span(&name_tok), accepts, place);
                // (Only then is the node needed: a replayed DEF's is found from the root.)
                if let Some(node) = inside.then(|| self.def_node(i)).flatten() {
                    self.out.extend(use_cycle::self_use(node, u, self.index));
                }
            }
            Some((_, None)) => {}
            None => {
                let elsewhere = self.index.defined_outside(&name, name_tok.start());
                let why = if elsewhere {
                    "; it is defined outside, but a PROTO body or default value is a name space of its own"
                } else {
                    ""
                };
                self.error(
                    "use-undefined",
                    span(&name_tok),
                    format!("USE of '{name}', which no DEF before it defines{why}"),
                );
            }
        }
    }

    fn is_ref(
        &mut self,
        is: SyntaxNode<'a>,
        inner_ty: FieldType,
        inner_access: Access,
        inner_name: &SyntaxToken<'a>,
    ) {
        let Some(target) = is_target(is) else { return };
        let Some(proto) = self.proto_stack.last().cloned() else {
            self.error(
                "is-outside-proto",
                (is.start(), is.end()),
                "IS can only be used inside a PROTO body".to_string(),
            );
            return;
        };
        let tname = text_of(&target);
        let Some(decl) = proto.decls.iter().find(|d| d.name == tname) else {
            let hint =
                suggest(&tname, proto.decls.iter().map(|d| d.name.as_str())).map(str::to_string);
            self.out.push(
                Diagnostic::error(
                    "is-mismatch",
                    target.start(),
                    target.end(),
                    format!("PROTO {} declares no '{tname}'", proto.name),
                )
                .with_suggestion(hint),
            );
            return;
        };
        if let Some(dty) = decl.ty {
            if dty != inner_ty {
                self.error(
                    "is-mismatch",
                    span(&target),
                    format!(
                        "'{}' is {} but '{tname}' of PROTO {} is {}",
                        text_of(inner_name),
                        inner_ty.name(),
                        proto.name,
                        dty.name()
                    ),
                );
                return;
            }
        }
        let compatible = match decl.access {
            Access::Field => matches!(inner_access, Access::Field | Access::ExposedField),
            Access::EventIn => matches!(inner_access, Access::EventIn | Access::ExposedField),
            Access::EventOut => matches!(inner_access, Access::EventOut | Access::ExposedField),
            Access::ExposedField => inner_access == Access::ExposedField,
        };
        if !compatible {
            self.error(
                "is-mismatch",
                span(&target),
                format!(
                    "{} '{tname}' cannot be bound to {} '{}'",
                    decl.access.keyword(),
                    inner_access.keyword(),
                    text_of(inner_name)
                ),
            );
        }
    }

    fn proto(&mut self, p: SyntaxNode<'a>) {
        let view = ProtoView(p);
        let Some(name_tok) = view.name() else { return };
        let decls: Vec<Decl> = view.decls().filter_map(|d| self.decl(d, true)).collect();
        self.check_conflicts(&decls);
        // A node given to the PROTO ends up in the fields its node fields are bound to with IS:
        // what those accept, the index has worked out.
        let index_entry = self.index.proto_declared_at(name_tok.start());
        if let Some(entry) = index_entry.map(|p| &self.index.protos[p]) {
            for d in &decls {
                if let Some(e) = entry.decls.iter().find(|e| e.name == d.name) {
                    d.narrow_accepts(e.accepts);
                }
            }
        }
        let mut proto = ProtoType::new(text_of(&name_tok), decls, false);
        proto.default_counts = view
            .decls()
            .filter_map(|d| Some((text_of(&d.name()?), geometry::count_numbers(&d.value()?))))
            .collect();
        let proto = Rc::new(proto);
        if let Some(body) = view.body() {
            self.proto_stack.push(proto.clone());
            let mut first = true;
            for stmt in body.child_nodes() {
                if stmt.kind() == NodeKind::Node && first {
                    first = false;
                    let ty = self.node(stmt, NodeClasses::ANY, "a PROTO body");
                    proto.set_classes(ty.classes());
                } else {
                    self.statement(stmt, NodeClasses::ANY, "a PROTO body");
                }
            }
            self.proto_stack.pop();
        }
        if let Some(p) = index_entry {
            self.protos.insert(p, proto);
        }
    }

    fn extern_proto(&mut self, p: SyntaxNode<'a>) {
        let view = ProtoView(p);
        let Some(name_tok) = view.name() else { return };
        let decls: Vec<Decl> = view.decls().filter_map(|d| self.decl(d, false)).collect();
        self.check_conflicts(&decls);
        let proto = Rc::new(ProtoType::new(text_of(&name_tok), decls, true));
        if let Some(p) = self.index.proto_declared_at(name_tok.start()) {
            self.protos.insert(p, proto);
        }
    }

    fn route(&mut self, r: SyntaxNode<'a>) {
        let Some([from_node, from_event, to_node, to_event]) = RouteView(r).parts() else {
            return;
        };
        let from = self.route_end(&from_node, &from_event, true);
        let to = self.route_end(&to_node, &to_event, false);
        if let (Some(a), Some(b)) = (from, to) {
            if a != b {
                self.error(
                    "route-type",
                    (r.start(), r.end()),
                    format!(
                        "ROUTE from {} ({}) to {} ({}): the types differ",
                        text_of(&from_event),
                        a.name(),
                        text_of(&to_event),
                        b.name()
                    ),
                );
            }
        }
    }

    /// Resolves one end of a ROUTE; returns its type when known.
    fn route_end(
        &mut self,
        node_tok: &SyntaxToken<'a>,
        event_tok: &SyntaxToken<'a>,
        sending: bool,
    ) -> Option<FieldType> {
        let node_name = text_of(node_tok);
        let def = self
            .index
            .def_at(node_tok.start())
            .and_then(|i| self.defs.get(&i))
            .cloned();
        let Some(def) = def else {
            self.error(
                "route-unknown-node",
                span(node_tok),
                format!("ROUTE names '{node_name}', which no DEF before it defines"),
            );
            return None;
        };
        if def.ty.is_unknown() {
            return None;
        }
        let event = text_of(event_tok);
        let found = if sending {
            def.ty.event_out(&event)
        } else {
            def.ty.event_in(&event)
        };
        if let Some(m) = found {
            if m.origin != def.ty.origin() {
                let what = format!("{}.{event}", def.ty.name());
                self.origin_warning(m.origin, &what, span(event_tok));
            }
            return m.ty;
        }
        let (dir, want) = if sending {
            ("from", "an eventOut or exposedField")
        } else {
            ("to", "an eventIn or exposedField")
        };
        if let Some(m) = def.ty.member(&event) {
            self.error(
                "route-direction",
                span(event_tok),
                format!(
                    "ROUTE {dir} '{event}' of {} ({}), but a ROUTE {dir} needs {want}",
                    def.ty.name(),
                    m.role.keyword()
                ),
            );
            return None;
        }
        let names = def.ty.member_names();
        let hint = suggest(&event, names.iter().map(String::as_str)).map(str::to_string);
        let mut message = format!("{} '{node_name}' has no event '{event}'", def.ty.name());
        if let Some(h) = &hint {
            message.push_str(&format!("; did you mean '{h}'?"));
        }
        self.out.push(
            Diagnostic::error(
                "route-unknown-event",
                event_tok.start(),
                event_tok.end(),
                message,
            )
            .with_suggestion(hint),
        );
        None
    }
}

/// The built-in node definition for a type name (re-exported for the features that hover).
pub fn builtin(name: &str) -> Option<&'static NodeDef> {
    node_table::node_def(name)
}

#[cfg(test)]
mod tests {
    use super::check;

    fn coded_decode_errors(src: &str) -> Vec<String> {
        let tree = wrl_syntax::parse(src.as_bytes().to_vec());
        check(&tree)
            .into_iter()
            .filter(|d| d.code == "coded-decode")
            .map(|d| d.message)
            .collect()
    }

    /// What `decode` refuses, `check` reports: a USE where a coded node must hold its node.
    #[test]
    fn a_coded_node_that_does_not_decode_is_an_error() {
        let mesh = |fields: &str| {
            format!("#VRML V2.0 utf8\nDEF K Color {{ color [ 1 0 0 ] }}\nDEF N Normal {{ vector [ 0 0 1 ] }}\nDEF T TextureCoordinate {{ point [ 0 0 ] }}\nShape {{ geometry CodedIndexedFaceSet {{ coord Coordinate {{ point [ 0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0 ] }} coordIndex [ 2 1 1 4 1 1 4 1 4 1 4 4 4 ] pos 1.0 {fields} }} }}\n")
        };
        assert_eq!(coded_decode_errors(&mesh("")), Vec::<String>::new());
        for (fields, field) in [
            ("color USE K colorIndex [ 0 0 0 ]", "color"),
            ("normal USE N normalIndex [ 0 0 0 ]", "normal"),
            ("texCoord USE T texCoordIndex [ 0 0 0 ]", "texCoord"),
        ] {
            let errors = coded_decode_errors(&mesh(fields));
            assert_eq!(errors.len(), 1, "{fields}: {errors:?}");
            assert!(
                errors[0].starts_with(&format!("{field} must hold a")),
                "{errors:?}"
            );
        }
        // The same holds for the interpolators.
        let bad = "#VRML V2.0 utf8\nCodedPositionInterpolator { key [ 0.0 1.0 ] ks 1 keyValue [ 0 0 0 1 ] pos 0.1 }\n";
        assert_eq!(coded_decode_errors(bad).len(), 1);
    }
}
