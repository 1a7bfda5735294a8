//! The checker's side of kept checks (`statement_cache`): a plain top-level statement, and a
//! big node inside a statement that is checked again, whose check is the one of the last
//! version is replayed instead of walked.
//!
//! A node's check reads, besides its own text, what its statement's key folds (the header and
//! the statements before it) and the DEFs before it inside the statement, with the types the
//! check gave them; and its context (the node classes its place accepts, and the place's
//! name). The node's key folds those. What it read through a USE of a DEF'd node around or
//! before it, or of a PROTO declaration, it holds only while those are the same green nodes.

use std::hash::Hasher;
use std::rc::Rc;
use std::sync::Arc;

use wrl_syntax::SyntaxNode;

use super::statement_cache::{add_errors, DefType, Effects, KeptDecl, NodeCheck, StatementCheck};
use super::{declared, Checker, Def, ListSource, NodeClasses, NodeType, TOP_LEVEL};
use crate::statement_env::{address, is_plain, key_hasher, shown_digest, KeyHasher, StatementEnv};
use crate::CheckCache;

/// While a plain statement is checked anew: what the keys of the nodes in it fold.
pub(super) struct NodeKeys {
    /// The statement's own start: the statement is kept as a statement, not as a node.
    statement_start: u32,
    /// The statement's key, then each DEF before the place reached.
    hasher: KeyHasher,
    /// The next DEF of the index to fold in.
    next_def: usize,
}

/// Where the checker's outputs stood when a kept check began recording.
struct Mark {
    out: usize,
    vendor_bodies: usize,
    protos: usize,
    reads: usize,
    proto_reads: usize,
    nested: usize,
    saw_coded: bool,
}

impl<'a> Checker<'a> {
    /// The top-level statement `stmts[0]`, its check kept from the last version when it and
    /// the statements before it that declare something are unchanged (`statement_cache`), and
    /// with it the statements after it that were kept in one run with it; how many statements
    /// it took. Adds their syntax errors to `errors`.
    pub(super) fn statements_kept(
        &mut self,
        stmts: &[SyntaxNode<'a>],
        cache: &CheckCache,
        env: &mut StatementEnv,
        errors: &mut Vec<wrl_syntax::SyntaxError>,
    ) -> usize {
        let stmt = stmts[0];
        let green = stmt.green();
        if !is_plain(&stmt) {
            cache.statements().checks.interrupt();
            self.statement(stmt, NodeClasses::CHILD, TOP_LEVEL);
            match declared(self.index, &stmt) {
                Some(exports) => env.exports(exports.into_iter()),
                None => env.declares(green),
            }
            add_errors(errors, &cache.statements().errors(&stmt), stmt.start());
            return 1;
        }
        let key = env.key();
        let mut statements = cache.statements();
        let holds = |k: &StatementCheck| self.reads_unchanged(&k.done);
        let run = statements.checks.whole(stmts, key, holds);
        let kept = match run {
            Some(_) => None,
            None => statements.checks.statement(stmts, key, holds),
        };
        drop(statements);
        if let Some(run) = run {
            let kept = run.joined();
            self.replay(&stmts[..run.len()], &kept.done, cache);
            env.exports_digests(kept.exports.iter().copied());
            add_errors(errors, &kept.errors, stmt.start());
            return run.len();
        }
        if let Some(kept) = kept {
            self.replay(&stmts[..1], &kept.done, cache);
            env.exports_digests(kept.exports.iter().copied());
            // Borrowed, not cloned: most statements have none, and a clone per statement is
            // an atomic on a cache line of its own (measurable on files of thousands).
            add_errors(errors, &kept.errors, stmt.start());
            return 1;
        }
        self.reads.borrow_mut().clear();
        self.proto_reads.borrow_mut().clear();
        self.nested.clear();
        // A PROTO declared inside a statement (a syntax error, but read on) changes what the
        // type names after it name, which the nodes' keys do not fold: none is kept then.
        let (start, end) = (stmt.start(), stmt.end());
        let declares = self
            .index
            .protos
            .iter()
            .any(|p| start <= p.span.0 && p.span.1 <= end);
        self.node_keys = (!declares).then(|| {
            let mut keys = key_hasher();
            keys.write_u64(key);
            NodeKeys {
                statement_start: start,
                hasher: keys,
                next_def: self.index.defs.partition_point(|d| d.node_span.0 < start),
            }
        });
        let mark = self.mark();
        self.statement(stmt, NodeClasses::CHILD, TOP_LEVEL);
        self.node_keys = None;
        let keep = self.effects_since(stmt, mark).map(|done| StatementCheck {
            exports: vec![self.exported(&stmt, &done.defs)],
            errors: StatementCheck::errors_of(&stmt),
            done,
        });
        match keep {
            Some(check) => {
                env.exports_digests(check.exports.iter().copied());
                add_errors(errors, &check.errors, stmt.start());
                cache.statements().checks.keep(&stmt, key, Arc::new(check));
            }
            None => {
                let mut statements = cache.statements();
                statements.checks.interrupt();
                env.declares(green);
                add_errors(errors, &statements.errors(&stmt), stmt.start());
            }
        }
        1
    }

    /// `Checker::node_checked`, kept when `n` is big and inside a statement being checked
    /// anew (`NodeCheck`).
    pub(super) fn node(
        &mut self,
        n: SyntaxNode<'a>,
        accepts: NodeClasses,
        place: &str,
    ) -> NodeType {
        let cache = match self.lists {
            ListSource::Cached(cache) => cache,
            ListSource::Fresh => return self.node_checked(n, accepts, place),
        };
        let Some(key) = self.node_key(n, accepts, place, cache) else {
            return self.node_checked(n, accepts, place);
        };
        let green = n.green();
        let kept = cache
            .statements()
            .nodes
            .get_if(green, key, |k| self.reads_unchanged(&k.done));
        if let Some(kept) = kept {
            self.replay(std::slice::from_ref(&n), &kept.done, cache);
            self.nested.push((address(green), key));
            return self.live_type(&kept.ty, n.start());
        }
        let mark = self.mark();
        let ty = self.node_checked(n, accepts, place);
        let done = self.effects_since(n, mark);
        if let (Some(done), Some(kept_ty)) = (done, self.kept_type(&ty, n.start())) {
            let check = NodeCheck { ty: kept_ty, done };
            cache.statements().nodes.keep(green, key, Arc::new(check));
            self.nested.push((address(green), key));
        }
        ty
    }

    /// The key of `n`'s kept check, when it has one: it is big, inside a plain statement
    /// being checked anew, and not in a PROTO body.
    fn node_key(
        &mut self,
        n: SyntaxNode<'a>,
        accepts: NodeClasses,
        place: &str,
        cache: &CheckCache,
    ) -> Option<u64> {
        let keys = self.node_keys.as_mut()?;
        if n.start() == keys.statement_start
            || !self.proto_stack.is_empty()
            || (n.end() - n.start()) < cache.statements().node_min as u32
        {
            return None;
        }
        // The DEFs before `n`: by then the check has given each its type (a node registers
        // its DEF before its body), and none of them changes after.
        let defs = &self.index.defs;
        let until =
            keys.next_def + defs[keys.next_def..].partition_point(|d| d.node_span.0 < n.start());
        for (i, d) in defs.iter().enumerate().take(until).skip(keys.next_def) {
            keys.hasher.write(d.name.as_bytes());
            keys.hasher.write_u8(0xff);
            keys.hasher.write(d.type_name.as_bytes());
            keys.hasher.write_u8(0xff);
            match self.defs.get(&i).map(|def| &def.ty) {
                None => keys.hasher.write_u8(0),
                Some(NodeType::Builtin(b)) => {
                    keys.hasher.write_u8(1);
                    keys.hasher.write(b.name.as_bytes());
                }
                Some(NodeType::Proto(p)) => {
                    keys.hasher.write_u8(2);
                    keys.hasher.write(p.name.as_bytes());
                }
                Some(NodeType::Script(decls)) => {
                    keys.hasher.write_u8(3);
                    for decl in decls.iter() {
                        let shown = format!(
                            "{:?} {:?} {} {}",
                            decl.access,
                            decl.ty,
                            decl.name,
                            decl.accepts().0
                        );
                        keys.hasher.write(shown.as_bytes());
                    }
                }
                Some(NodeType::Unknown) => keys.hasher.write_u8(4),
            }
        }
        keys.next_def = until;
        let mut key = keys.hasher.clone();
        key.write_u128(accepts.0);
        key.write(place.as_bytes());
        Some(key.finish())
    }

    fn mark(&mut self) -> Mark {
        Mark {
            out: self.out.len(),
            vendor_bodies: self.vendor_bodies.len(),
            protos: self.protos.len(),
            reads: self.reads.borrow().len(),
            proto_reads: self.proto_reads.borrow().len(),
            nested: self.nested.len(),
            saw_coded: std::mem::replace(&mut self.saw_coded, false),
        }
    }

    /// What checking `n` (a statement or a node) did since `mark`, relative to its start;
    /// `None` when it cannot be kept (a diagnostic outside it, a PROTO it declared, a DEF
    /// whose type cannot be kept).
    fn effects_since(&mut self, n: SyntaxNode<'a>, mark: Mark) -> Option<Effects> {
        let saw_coded = self.saw_coded;
        self.saw_coded |= mark.saw_coded;
        if self.protos.len() != mark.protos {
            return None;
        }
        let defs = self.defs_of(n)?;
        let (out, vendor_bodies) = StatementCheck::relative(
            &n,
            &self.out[mark.out..],
            &self.vendor_bodies[mark.vendor_bodies..],
        )?;
        let mut read: Vec<usize> = self.reads.borrow()[mark.reads..].to_vec();
        read.sort_unstable();
        read.dedup();
        // (A read whose node is not found cannot be verified later: nothing is kept then.)
        let reads = read
            .into_iter()
            .map(|i| Some((i, self.def_node(i)?.green().clone())))
            .collect::<Option<Vec<_>>>()?;
        let proto_reads = crate::statement_env::declarations_read(
            &self.tree.root(),
            &self.index.protos,
            &self.proto_reads.borrow()[mark.proto_reads..],
        );
        Some(Effects {
            out,
            vendor_bodies,
            saw_coded,
            defs,
            reads,
            proto_reads,
            nested: self.nested[mark.nested..].to_vec(),
        })
    }

    /// Whether the DEF'd nodes and PROTO declarations a kept check read are the same nodes now.
    fn reads_unchanged(&self, kept: &Effects) -> bool {
        // The same green node still spans the place (whatever else spans it too).
        let same = |span: (u32, u32), green: &Arc<wrl_syntax::GreenNode>| {
            self.tree
                .root()
                .ancestors_at(span.0)
                .into_iter()
                .any(|n| (n.start(), n.end()) == span && Arc::ptr_eq(n.green(), green))
        };
        kept.reads.iter().all(|(i, green)| {
            self.index
                .defs
                .get(*i)
                .is_some_and(|d| same(d.node_span, green))
        }) && crate::statement_env::declarations_unchanged(
            &self.tree.root(),
            &self.index.protos,
            &kept.proto_reads,
        )
    }

    /// What later statements see of a statement's DEFs: every DEF the index has in it (its
    /// name, and so the indices of the DEFs after it), and the type the check gave each it
    /// registered.
    fn exported(&self, stmt: &SyntaxNode<'_>, defs: &[(usize, DefType)]) -> u64 {
        let from = self
            .index
            .defs
            .partition_point(|d| d.node_span.0 < stmt.start());
        let end = stmt.end();
        shown_digest(|w| {
            for d in self.index.defs[from..]
                .iter()
                .take_while(|d| d.node_span.0 < end)
            {
                w.item(format_args!("DEF {} {}", d.name, d.type_name));
            }
            for (i, ty) in defs {
                match ty {
                    DefType::Builtin(d) => w.item(format_args!("{i} {}", d.name)),
                    DefType::Proto(p) => w.item(format_args!("{i} proto {p}")),
                    DefType::Coded(c) => w.item(format_args!("{i} coded {c}")),
                    DefType::Script(decls) => {
                        w.part(format_args!("{i} Script"));
                        for d in decls {
                            w.part(format_args!(" {:?} {:?} {}", d.access, d.ty, d.name));
                        }
                        w.end_item();
                    }
                    DefType::Unknown => w.item(format_args!("{i} unknown")),
                }
            }
        })
    }

    /// What a kept check did, done again for the statements (or the node) `ns`, relative to
    /// the first's start; the kept checks inside them are carried along.
    fn replay(&mut self, ns: &[SyntaxNode<'a>], kept: &Effects, cache: &CheckCache) {
        let at = ns[0].start();
        self.out.extend(kept.diagnostics_at(at));
        self.vendor_bodies.extend(kept.vendor_bodies_at(at));
        self.saw_coded |= kept.saw_coded;
        for (i, ty) in &kept.defs {
            let ty = self.live_type(ty, at);
            // The node is found when a USE needs it (`Checker::def_node`).
            self.defs.insert(*i, Def { node: None, ty });
        }
        // Whatever holds this check holds only while what it read is unchanged.
        self.reads
            .borrow_mut()
            .extend(kept.reads.iter().map(|(i, _)| *i));
        self.proto_reads
            .borrow_mut()
            .extend(kept.proto_reads.iter().map(|(p, _)| *p));
        let mut nodes = cache.statements();
        for &(address, key) in &kept.nested {
            if nodes.nodes.carry(address, key) {
                self.nested.push((address, key));
            }
        }
    }

    /// A kept type as this check's type, for the statement or node starting at `at`.
    fn live_type(&self, ty: &DefType, at: u32) -> NodeType {
        match ty {
            DefType::Builtin(d) => NodeType::Builtin(d),
            DefType::Proto(p) => self
                .protos
                .get(p)
                .map_or(NodeType::Unknown, |p| NodeType::Proto(p.clone())),
            DefType::Coded(name) => self
                .coded
                .get(name)
                .map_or(NodeType::Unknown, |p| NodeType::Proto(p.clone())),
            DefType::Script(decls) => {
                NodeType::Script(Rc::new(decls.iter().map(|d| d.decl(at as i64)).collect()))
            }
            DefType::Unknown => NodeType::Unknown,
        }
    }

    /// This check's type in a form a kept check holds (Script declarations relative to
    /// `at`); `None` for a PROTO type that is neither the file's nor a coded one.
    fn kept_type(&self, ty: &NodeType, at: u32) -> Option<DefType> {
        Some(match ty {
            NodeType::Builtin(b) => DefType::Builtin(b),
            NodeType::Unknown => DefType::Unknown,
            NodeType::Script(decls) => DefType::Script(
                decls
                    .iter()
                    .map(|d| KeptDecl::kept(d, -(at as i64)))
                    .collect(),
            ),
            NodeType::Proto(p) => {
                if let Some((&at, _)) = self.protos.iter().find(|(_, q)| Rc::ptr_eq(p, q)) {
                    DefType::Proto(at)
                } else if self.coded.get(&p.name).is_some_and(|q| Rc::ptr_eq(p, q)) {
                    DefType::Coded(p.name.clone())
                } else {
                    return None;
                }
            }
        })
    }

    /// The DEFs inside `n` that the check registered, with their types; `None` when one has
    /// a type that cannot be kept.
    fn defs_of(&self, n: SyntaxNode<'a>) -> Option<Vec<(usize, DefType)>> {
        let defs = &self.index.defs;
        let from = defs.partition_point(|d| d.node_span.0 < n.start());
        let mut out = Vec::new();
        for (i, d) in defs.iter().enumerate().skip(from) {
            if d.node_span.0 >= n.end() {
                break;
            }
            let Some(def) = self.defs.get(&i) else {
                continue;
            };
            out.push((i, self.kept_type(&def.ty, n.start())?));
        }
        Some(out)
    }
}
