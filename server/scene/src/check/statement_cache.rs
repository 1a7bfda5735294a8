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

/// One plain statement's check, with positions relative to its start.
#[derive(Debug)]
pub(super) struct StatementCheck {
    /// Its syntax errors.
    pub errors: Arc<[SyntaxError]>,
    pub out: Vec<Diagnostic>,
    pub vendor_bodies: Vec<VendorBody>,
    pub saw_coded: bool,
    /// The DEFs it registered: index into `Index::defs` and type.
    pub defs: Vec<(usize, DefType)>,
    /// What later statements see of it (`StatementEnv::exports`): the same whenever it is
    /// kept, since its DEFs' names come from its text and their indices from its key.
    pub exports: Vec<String>,
    /// The DEF'd nodes of other statements its USEs made it read (index into `Index::defs`
    /// and the node's green node, which must be the same for the check to hold).
    pub reads: Vec<(usize, Arc<GreenNode>)>,
    /// The PROTO declarations whose instances it met (index into `Index::protos` and the
    /// declaration's green node).
    pub proto_reads: Vec<(usize, Arc<GreenNode>)>,
}

/// Kept checks and syntax errors of statements.
#[derive(Default)]
pub(super) struct Statements {
    pub checks: Kept<StatementCheck>,
    /// Relative to each statement's start; a pure function of the statement's text, so kept
    /// under the key 0 whatever comes before it.
    errors: Kept<[SyntaxError]>,
}

fn shift(d: &Diagnostic, by: i64) -> Diagnostic {
    let mut d = d.clone();
    (d.start, d.end) = moved((d.start, d.end), by);
    d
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

    /// Its diagnostics for the statement starting at `start`.
    pub fn diagnostics_at(&self, start: u32) -> impl Iterator<Item = Diagnostic> + '_ {
        self.out.iter().map(move |d| shift(d, start as i64))
    }

    pub fn vendor_bodies_at(&self, start: u32) -> impl Iterator<Item = VendorBody> + '_ {
        self.vendor_bodies
            .iter()
            .map(move |(s, e, what)| (s + start, e + start, what.clone()))
    }

    /// `out` and `vendor_bodies` as the check of `stmt` wrote them, kept relative to its
    /// start; `None` when one lies outside the statement (it could not be shifted with it).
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
        self.errors.begin();
    }

    pub fn end(&mut self, pinned: Vec<Arc<GreenNode>>) {
        self.checks.end(pinned);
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
