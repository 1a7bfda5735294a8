//! The check of plain top-level statements, kept from one version of a document to the next.
//!
//! A plain statement (`statement_env::is_plain`) whose green node and [`StatementEnv`] key are
//! the ones of a statement checked in the last version gives the same diagnostics, shifted to
//! where it now starts; what it did to the checker's state (the DEFs it registered, the
//! vendor bodies it met) is replayed instead of checked again. Typing in one statement of a
//! file of thousands then checks that statement, and the others only when it declares
//! something they can see.
//!
//! [`StatementEnv`]: crate::statement_env::StatementEnv

use std::sync::Arc;

use wrl_syntax::{GreenNode, SyntaxError, SyntaxNode};

use super::members::Decl;
use crate::diagnostic::Diagnostic;
use crate::field_type::{Access, FieldType, NodeClasses};
use crate::node_table::NodeDef;
use crate::statement_env::{moved, Kept};
use crate::statement_runs::{Joinable, Runs};

/// What a DEF's node type was, in a form that outlives the check that found it (the checker's
/// own types are reference counted within one check).
#[derive(Clone, Debug)]
pub(super) enum DefType {
    Builtin(&'static NodeDef),
    /// A PROTO of the file, by index into `Index::protos` (the same in every version with the
    /// same key: the statements that declare PROTOs are part of it).
    Proto(usize),
    /// One of the coded node types known in every file.
    Coded(String),
    /// A Script, with its declarations (spans relative to the statement's start).
    Script(Vec<KeptDecl>),
    Unknown,
}

/// An undeclared vendor node's span and what it is (`Checker::vendor_bodies`).
type VendorBody = (u32, u32, String);

/// A Script declaration as a kept check holds it (`Decl` is for one check, on one thread).
#[derive(Clone, Debug)]
pub(super) struct KeptDecl {
    pub name: String,
    pub ty: Option<FieldType>,
    pub access: Access,
    pub span: (u32, u32),
    pub accepts: NodeClasses,
}

impl KeptDecl {
    /// `d`, its span moved `by` bytes.
    pub fn kept(d: &Decl, by: i64) -> KeptDecl {
        KeptDecl {
            name: d.name.clone(),
            ty: d.ty,
            access: d.access,
            span: moved(d.span, by),
            accepts: d.accepts(),
        }
    }

    /// The declaration again, its span moved `by` bytes.
    pub fn decl(&self, by: i64) -> Decl {
        let d = Decl::new(
            self.name.clone(),
            self.ty,
            self.access,
            moved(self.span, by),
        );
        d.narrow_accepts(self.accepts);
        d
    }
}

/// What checking a statement or a node did, with positions relative to its start: what a
/// kept check replays.
#[derive(Debug)]
pub(super) struct Effects {
    pub out: Vec<Diagnostic>,
    pub vendor_bodies: Vec<VendorBody>,
    pub saw_coded: bool,
    /// The DEFs it registered: index into `Index::defs` and type.
    pub defs: Vec<(usize, DefType)>,
    /// The DEF'd nodes outside it that its USEs made it read (index into `Index::defs` and the
    /// node's green node, which must be the same for the check to hold).
    pub reads: Vec<(usize, Arc<GreenNode>)>,
    /// The PROTO declarations whose instances it met (index into `Index::protos` and the
    /// declaration's green node).
    pub proto_reads: Vec<(usize, Arc<GreenNode>)>,
    /// The kept checks of nodes inside it (address and key in [`Statements::nodes`]): carried
    /// into the next version with it, though not looked up while it is kept.
    pub nested: Vec<(usize, u64)>,
}

/// One plain statement's check, with positions relative to its start.
#[derive(Debug)]
pub(super) struct StatementCheck {
    /// Its syntax errors.
    pub errors: Arc<[SyntaxError]>,
    /// What later statements see of it (`StatementEnv::exports`): the same whenever it is
    /// kept, since its DEFs' names come from its text and their indices from its key
    /// (`statement_env::shown_digest`; a run's, those of its statements in turn).
    pub exports: Vec<u64>,
    pub done: Effects,
}

/// The check of a big node inside a statement that is checked again (an edit elsewhere in the
/// statement): an avatar or a world written as one top-level Transform is then checked one
/// branch at a time, not whole at every keystroke.
#[derive(Debug)]
pub(super) struct NodeCheck {
    /// The type `Checker::node` gives it.
    pub ty: DefType,
    pub done: Effects,
}

/// The smallest node, in bytes, whose check is kept on its own inside a statement: below it,
/// checking again costs less than the key.
const NODE_MIN: usize = 2048;

/// Kept checks and syntax errors of statements.
pub(super) struct Statements {
    pub checks: Runs<StatementCheck>,
    /// Kept checks of big nodes inside statements, under keys that fold the statement's key
    /// and the DEFs before the node (`Checker::node_key`).
    pub nodes: Kept<NodeCheck>,
    /// The smallest node kept in `nodes` ([`NODE_MIN`] but in tests).
    pub node_min: usize,
    /// Relative to each statement's start; a pure function of the statement's text, so kept
    /// under the key 0 whatever comes before it.
    errors: Kept<[SyntaxError]>,
}

impl Default for Statements {
    fn default() -> Statements {
        Statements {
            checks: Runs::default(),
            nodes: Kept::default(),
            node_min: NODE_MIN,
            errors: Kept::default(),
        }
    }
}

fn shift(d: &Diagnostic, by: i64) -> Diagnostic {
    let mut d = d.clone();
    (d.start, d.end) = moved((d.start, d.end), by);
    d
}

impl Effects {
    /// Its diagnostics for the statement or node starting at `start`.
    pub fn diagnostics_at(&self, start: u32) -> impl Iterator<Item = Diagnostic> + '_ {
        self.out.iter().map(move |d| shift(d, start as i64))
    }

    pub fn vendor_bodies_at(&self, start: u32) -> impl Iterator<Item = VendorBody> + '_ {
        self.vendor_bodies
            .iter()
            .map(move |(s, e, what)| (s + start, e + start, what.clone()))
    }
}

impl DefType {
    /// The type again, a Script's declarations moved `by` bytes.
    fn moved(&self, by: i64) -> DefType {
        match self {
            DefType::Script(decls) => DefType::Script(
                decls
                    .iter()
                    .map(|d| KeptDecl {
                        span: moved(d.span, by),
                        ..d.clone()
                    })
                    .collect(),
            ),
            other => other.clone(),
        }
    }
}

impl Joinable for StatementCheck {
    fn joined(parts: &[(u32, &StatementCheck)]) -> StatementCheck {
        let mut errors = Vec::new();
        let mut exports = Vec::new();
        let mut done = Effects {
            out: Vec::new(),
            vendor_bodies: Vec::new(),
            saw_coded: false,
            defs: Vec::new(),
            reads: Vec::new(),
            proto_reads: Vec::new(),
            nested: Vec::new(),
        };
        for &(at, part) in parts {
            let by = at as i64;
            add_errors(&mut errors, &part.errors, at);
            exports.extend_from_slice(&part.exports);
            let kept = &part.done;
            done.out.extend(kept.diagnostics_at(at));
            done.vendor_bodies.extend(kept.vendor_bodies_at(at));
            done.saw_coded |= kept.saw_coded;
            done.defs
                .extend(kept.defs.iter().map(|(i, ty)| (*i, ty.moved(by))));
            done.reads.extend(kept.reads.iter().cloned());
            done.proto_reads.extend(kept.proto_reads.iter().cloned());
            done.nested.extend_from_slice(&kept.nested);
        }
        // Read by many members (every Shape of a KiCad model USEs one of a few Materials).
        for reads in [&mut done.reads, &mut done.proto_reads] {
            reads.sort_by_key(|(i, _)| *i);
            reads.dedup_by_key(|(i, _)| *i);
        }
        StatementCheck {
            errors: errors.into(),
            exports,
            done,
        }
    }
}

impl StatementCheck {
    /// The syntax errors of `stmt`, relative to its start.
    pub fn errors_of(stmt: &SyntaxNode<'_>) -> Arc<[SyntaxError]> {
        let start = stmt.start();
        stmt.errors()
            .into_iter()
            .map(|e| SyntaxError {
                start: e.start - start,
                end: e.end - start,
                message: e.message,
            })
            .collect()
    }

    /// `out` and `vendor_bodies` as the check of `stmt` (a statement or a node) wrote them,
    /// kept relative to its start; `None` when one lies outside it (it could not be shifted
    /// with it).
    pub fn relative(
        stmt: &SyntaxNode<'_>,
        out: &[Diagnostic],
        vendor_bodies: &[VendorBody],
    ) -> Option<(Vec<Diagnostic>, Vec<VendorBody>)> {
        let (start, end) = (stmt.start(), stmt.end());
        let inside = |s: u32, e: u32| start <= s && e <= end;
        if !out.iter().all(|d| inside(d.start, d.end))
            || !vendor_bodies.iter().all(|(s, e, _)| inside(*s, *e))
        {
            return None;
        }
        let out = out.iter().map(|d| shift(d, -(start as i64))).collect();
        let vendor = vendor_bodies
            .iter()
            .map(|(s, e, what)| (s - start, e - start, what.clone()))
            .collect();
        Some((out, vendor))
    }
}

impl Statements {
    pub fn begin(&mut self) {
        self.checks.begin();
        self.nodes.begin();
        self.errors.begin();
    }

    pub fn end(&mut self, pinned: Vec<Arc<GreenNode>>) {
        self.checks.end(pinned);
        // The nodes' keys fold their statements' keys, whose statements `checks` pins.
        self.nodes.end(Vec::new());
        self.errors.end(Vec::new());
    }

    /// The syntax errors of `stmt`, relative to its start: found once per statement (for the
    /// statements whose checks are not kept; a kept check holds its own).
    pub fn errors(&mut self, stmt: &SyntaxNode<'_>) -> Arc<[SyntaxError]> {
        if let Some(kept) = self.errors.get(stmt.green(), 0) {
            return kept;
        }
        let errors = StatementCheck::errors_of(stmt);
        self.errors.keep(stmt.green(), 0, errors.clone());
        errors
    }
}

/// Syntax errors kept relative to `at`, added to `errors` where they are.
pub(super) fn add_errors(errors: &mut Vec<SyntaxError>, kept: &[SyntaxError], at: u32) {
    errors.extend(kept.iter().map(|e| SyntaxError {
        start: e.start + at,
        end: e.end + at,
        message: e.message.clone(),
    }));
}
