//! The scene index built again for the next version of a document from what the last one
//! found: a plain top-level statement whose green node and `StatementEnv` key are unchanged
//! adds the same DEFs, occurrences and ROUTEs, with its positions shifted (the reasoning is in
//! `statement_env`). Only the statements an edit touched, and those that see a changed
//! declaration, are walked.
//!
//! Inside a statement that is walked, a big node is kept the same way: its key folds the
//! statement's key, the identity of the file's PROTO declarations, and the DEFs before it in
//! the statement (their names and types give the indices and what they hide). An avatar or
//! a world written as one top-level node is then walked one branch at a time.

use std::hash::Hasher;
use std::sync::{Arc, Mutex};

use wrl_syntax::{GreenNode, NodeKind, SyntaxNode, Tree};

use super::{Builder, DefEntry, Index, Occurrence, RouteEntry, TypeRef};
use crate::statement_env::{
    address, declarations_read, declarations_unchanged, is_plain, key_hasher, moved, shown_digest,
    Kept, KeyHasher, StatementEnv,
};
use crate::statement_runs::{Joinable, Runs};

/// What one plain statement, or one big node in a statement, added to the index, with spans
/// relative to its start.
struct Fragment {
    defs: Vec<DefEntry>,
    occurrences: Vec<Occurrence>,
    routes: Vec<RouteEntry>,
    /// The PROTO declarations its node types named, with their green nodes: it holds only
    /// while they are unchanged (an instance's fields are looked up in them). A node's key
    /// folds the addresses of every declaration instead, which it holds here to pin them.
    proto_reads: Vec<(usize, Arc<GreenNode>)>,
    /// The PROTOs its node types named (indices into `Index::protos`): what the statement
    /// around a replayed node depends on too.
    protos_named: Vec<usize>,
    /// A node's type.
    ty: TypeRef,
    /// The kept fragments of the nodes inside it (address and key): carried into the next
    /// build with it.
    nested: Vec<(usize, u64)>,
    /// What later statements see of a statement's DEFs (`Fragment::exported`), made once; a
    /// run's, those of its statements in turn.
    exports: Vec<u64>,
}

/// The fragments of the last build, kept for the next one.
pub struct IndexCache {
    /// Held for a whole build: two builds at once would each drop what the other keeps.
    fragments: Mutex<Runs<Fragment>>,
    /// The big nodes' fragments.
    nodes: Mutex<Kept<Fragment>>,
    /// The smallest node kept in `nodes` ([`NODE_MIN`] but in tests).
    node_min: u32,
}

impl Default for IndexCache {
    fn default() -> IndexCache {
        IndexCache::keeping(NODE_MIN, crate::statement_runs::TARGET)
    }
}

impl IndexCache {
    /// A cache that keeps the fragments of nodes from `bytes` long inside statements, and of
    /// runs of about `statements` statements.
    pub fn keeping(bytes: u32, statements: usize) -> IndexCache {
        IndexCache {
            fragments: Mutex::new(Runs::with_target(statements)),
            nodes: Mutex::default(),
            node_min: bytes,
        }
    }
}

/// The smallest node, in bytes, whose fragment is kept on its own inside a statement.
const NODE_MIN: u32 = 2048;

/// The big nodes' fragments, while a kept index is built.
pub(super) struct NodeFragments {
    store: Kept<Fragment>,
    /// The identity of the file's PROTO declarations (what their instances' fields are looked
    /// up in), folded into every node's key; and the declarations, pinned while keys made from
    /// them are kept.
    protos: (u64, Vec<Arc<GreenNode>>),
    /// Inside a plain statement walked anew: its start, the fold so far (its key, then each
    /// DEF before the place reached), and the next DEF to fold. `None` elsewhere, and after a
    /// PROTO declared inside the statement.
    open: Option<(u32, KeyHasher, usize)>,
    /// The fragments used or made, in order.
    used: Vec<(usize, u64)>,
    /// The smallest node kept.
    min: u32,
}

impl NodeFragments {
    /// A PROTO is declared here: no node after it in its statement is kept.
    pub(super) fn declared(&mut self) {
        self.open = None;
    }
}

impl std::fmt::Debug for IndexCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("IndexCache")
    }
}

impl Fragment {
    /// What `b` added since the marks, made relative to `start`.
    fn since(
        b: &Builder,
        marks: (usize, usize, usize, usize),
        start: u32,
        proto_reads: Vec<(usize, Arc<GreenNode>)>,
        ty: TypeRef,
        nested: Vec<(usize, u64)>,
    ) -> Fragment {
        let by = -(start as i64);
        let mut protos_named = b.proto_reads[marks.3..].to_vec();
        protos_named.sort_unstable();
        protos_named.dedup();
        Fragment {
            proto_reads,
            protos_named,
            ty,
            nested,
            exports: Fragment::exported(&b.index.defs[marks.0..]),
            defs: b.index.defs[marks.0..]
                .iter()
                .map(|d| def_moved(d, by))
                .collect(),
            occurrences: b.index.occurrences[marks.1..]
                .iter()
                .map(|o| occurrence_moved(o, by))
                .collect(),
            routes: b.index.routes[marks.2..]
                .iter()
                .map(|r| route_moved(r, by))
                .collect(),
        }
    }

    /// What later statements see of its DEFs: their names (and so their indices and what they
    /// hide) and types.
    fn exported(defs: &[DefEntry]) -> Vec<u64> {
        vec![shown_digest(|w| {
            for d in defs {
                match d.ty {
                    TypeRef::Builtin(def) => w.item(format_args!("{} {}", d.name, def.name)),
                    TypeRef::Proto(p) => w.item(format_args!("{} proto {p}", d.name)),
                    TypeRef::Unknown => w.item(format_args!("{} unknown {}", d.name, d.type_name)),
                }
            }
        })]
    }

    /// Adds it to `b` for the statement or node now at `start`, as walking it would; the
    /// fragments inside it are carried along.
    fn replay(&self, b: &mut Builder, start: u32) {
        if let Some(nodes) = b.nodes.as_mut() {
            for &(address, key) in &self.nested {
                if nodes.store.carry(address, key) {
                    nodes.used.push((address, key));
                }
            }
        }
        b.proto_reads.extend_from_slice(&self.protos_named);
        let by = start as i64;
        for d in &self.defs {
            let i = b.index.defs.len();
            b.defs
                .last_mut()
                .expect("a DEF scope")
                .1
                .insert(d.name.clone(), i);
            b.index.defs.push(def_moved(d, by));
        }
        b.index
            .occurrences
            .extend(self.occurrences.iter().map(|o| occurrence_moved(o, by)));
        b.index
            .routes
            .extend(self.routes.iter().map(|r| route_moved(r, by)));
    }
}

/// `d` with its spans moved `by` bytes (a fragment's spans are relative to its start).
fn def_moved(d: &DefEntry, by: i64) -> DefEntry {
    DefEntry {
        name_span: moved(d.name_span, by),
        node_span: moved(d.node_span, by),
        ..d.clone()
    }
}

fn occurrence_moved(o: &Occurrence, by: i64) -> Occurrence {
    Occurrence {
        span: moved(o.span, by),
        ..*o
    }
}

fn route_moved(r: &RouteEntry, by: i64) -> RouteEntry {
    RouteEntry {
        span: moved(r.span, by),
        ..r.clone()
    }
}

impl Joinable for Fragment {
    /// Consecutive statements' fragments as one (a statement's `ty` is not used).
    fn joined(parts: &[(u32, &Fragment)]) -> Fragment {
        let mut joined = Fragment {
            defs: Vec::new(),
            occurrences: Vec::new(),
            routes: Vec::new(),
            proto_reads: Vec::new(),
            protos_named: Vec::new(),
            ty: TypeRef::Unknown,
            nested: Vec::new(),
            exports: Vec::new(),
        };
        for &(at, part) in parts {
            let by = at as i64;
            joined
                .defs
                .extend(part.defs.iter().map(|d| def_moved(d, by)));
            joined
                .occurrences
                .extend(part.occurrences.iter().map(|o| occurrence_moved(o, by)));
            joined
                .routes
                .extend(part.routes.iter().map(|r| route_moved(r, by)));
            joined.proto_reads.extend(part.proto_reads.iter().cloned());
            joined.protos_named.extend_from_slice(&part.protos_named);
            joined.nested.extend_from_slice(&part.nested);
            joined.exports.extend_from_slice(&part.exports);
        }
        joined.proto_reads.sort_by_key(|(p, _)| *p);
        joined.proto_reads.dedup_by_key(|(p, _)| *p);
        joined.protos_named.sort_unstable();
        joined.protos_named.dedup();
        joined
    }
}

impl Builder {
    /// `Builder::node_walked`, kept when `n` is big and inside a statement walked anew.
    pub(super) fn node(&mut self, n: SyntaxNode<'_>) -> TypeRef {
        let Some(key) = self.node_key(&n) else {
            return self.node_walked(n);
        };
        let green = n.green();
        let nodes = self
            .nodes
            .as_mut()
            .expect("a key is made only while nodes are kept");
        if let Some(fragment) = nodes.store.get(green, key) {
            nodes.used.push((address(green), key));
            fragment.replay(self, n.start());
            return fragment.ty;
        }
        let marks = (
            self.index.defs.len(),
            self.index.occurrences.len(),
            self.index.routes.len(),
            self.proto_reads.len(),
        );
        let (protos, scopes) = (self.index.protos.len(), self.index.scopes.len());
        let used = nodes.used.len();
        let ty = self.node_walked(n);
        let declares_nothing =
            self.index.protos.len() == protos && self.index.scopes.len() == scopes;
        let nodes = self.nodes.as_mut().expect("kept nodes");
        if declares_nothing && nodes.open.is_some() {
            let nested = nodes.used[used..].to_vec();
            // The declarations its key folds the addresses of, pinned with it.
            let pins = nodes.protos.1.iter().cloned().enumerate().collect();
            let fragment = Fragment::since(self, marks, n.start(), pins, ty, nested);
            let nodes = self.nodes.as_mut().expect("kept nodes");
            nodes.store.keep(green, key, Arc::new(fragment));
            nodes.used.push((address(green), key));
        }
        ty
    }

    /// The key of `n`'s fragment, when it has one: it is big, inside a plain statement walked
    /// anew, after no PROTO declared in that statement.
    fn node_key(&mut self, n: &SyntaxNode<'_>) -> Option<u64> {
        let nodes = self.nodes.as_mut()?;
        let (statement_start, hasher, next_def) = nodes.open.as_mut()?;
        if n.start() == *statement_start || n.end() - n.start() < nodes.min {
            return None;
        }
        for d in &self.index.defs[*next_def..] {
            hasher.write(d.name.as_bytes());
            hasher.write_u8(0xff);
            hasher.write(d.type_name.as_bytes());
            hasher.write_u8(0xff);
            match d.ty {
                TypeRef::Builtin(def) => hasher.write(def.name.as_bytes()),
                TypeRef::Proto(p) => hasher.write_usize(p),
                TypeRef::Unknown => hasher.write_u8(0),
            }
        }
        *next_def = self.index.defs.len();
        Some(hasher.finish())
    }
}

/// The identity of `tree`'s top-level PROTO declarations (nested ones are part of theirs),
/// and the declarations.
fn declarations(tree: &Tree) -> (u64, Vec<Arc<GreenNode>>) {
    let mut hasher = key_hasher();
    let mut greens = Vec::new();
    for stmt in tree.root().child_nodes() {
        if matches!(stmt.kind(), NodeKind::Proto | NodeKind::ExternProto) {
            hasher.write_usize(address(stmt.green()));
            greens.push(stmt.green().clone());
        }
    }
    (hasher.finish(), greens)
}

impl Index {
    /// [`Index::build`], reusing what `cache` kept of the last version's statements.
    pub fn build_kept(tree: &Tree, cache: &IndexCache) -> Index {
        let mut kept = cache.fragments.lock().unwrap_or_else(|e| e.into_inner());
        let mut kept_nodes = cache.nodes.lock().unwrap_or_else(|e| e.into_inner());
        kept.begin();
        kept_nodes.begin();
        let mut env = StatementEnv::for_tree(tree);
        let mut b = Builder::for_tree(tree);
        b.nodes = Some(Box::new(NodeFragments {
            store: std::mem::take(&mut *kept_nodes),
            protos: declarations(tree),
            open: None,
            used: Vec::new(),
            min: cache.node_min,
        }));
        let root = tree.root();
        let stmts: Vec<SyntaxNode<'_>> = root.child_nodes().collect();
        let mut next = 0;
        while next < stmts.len() {
            let (stmt, from) = (stmts[next], &stmts[next..]);
            next += 1;
            let green = stmt.green();
            let key = env.key();
            let plain = is_plain(&stmt);
            if plain {
                let protos = &b.index.protos;
                let holds = |f: &Fragment| declarations_unchanged(&root, protos, &f.proto_reads);
                if let Some(run) = kept.whole(from, key, holds) {
                    run.joined().replay(&mut b, stmt.start());
                    env.exports_digests(run.joined().exports.iter().copied());
                    next += run.len() - 1;
                    continue;
                }
                if let Some(fragment) = kept.statement(from, key, holds) {
                    fragment.replay(&mut b, stmt.start());
                    env.exports_digests(fragment.exports.iter().copied());
                    continue;
                }
            }
            b.proto_reads.clear();
            let marks = (
                b.index.defs.len(),
                b.index.occurrences.len(),
                b.index.routes.len(),
                0,
            );
            let (protos, scopes) = (b.index.protos.len(), b.index.scopes.len());
            let nodes = b.nodes.as_mut().expect("kept nodes");
            let used = nodes.used.len();
            if plain {
                let mut hasher = key_hasher();
                hasher.write_u64(key);
                hasher.write_u64(nodes.protos.0);
                nodes.open = Some((stmt.start(), hasher, marks.0));
            }
            b.statement(stmt);
            let nodes = b.nodes.as_mut().expect("kept nodes");
            nodes.open = None;
            let nested = nodes.used[used..].to_vec();
            // Statements come in text order, so sorting each one's occurrences sorts them all.
            b.index.occurrences[marks.1..].sort_by_key(|o| o.span);
            let declares_nothing_else =
                b.index.protos.len() == protos && b.index.scopes.len() == scopes;
            if plain && declares_nothing_else {
                let reads = declarations_read(&root, &b.index.protos, &b.proto_reads);
                let fragment =
                    Fragment::since(&b, marks, stmt.start(), reads, TypeRef::Unknown, nested);
                env.exports_digests(fragment.exports.iter().copied());
                kept.keep(&stmt, key, Arc::new(fragment));
                continue;
            }
            kept.interrupt();
            if plain {
                env.declares(green);
            } else {
                let shown = crate::statement_env::shown(
                    &stmt,
                    || {
                        b.index.protos[protos..]
                            .iter()
                            .map(|p| (p.name.as_str(), p.external))
                            .collect()
                    },
                    || b.index.defs.len() - marks.0,
                    || b.index.scopes.len() - scopes,
                );
                match shown {
                    Some(shown) => env.exports(shown.into_iter()),
                    None => env.declares(green),
                }
            }
        }
        kept.end(env.into_pinned());
        let nodes = b.nodes.take().expect("kept nodes");
        *kept_nodes = nodes.store;
        kept_nodes.end(nodes.protos.1);
        b.index
    }
}
