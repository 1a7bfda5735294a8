//! Decoding a whole scene: every coded node becomes the plain node it stands for, through
//! edits confined to its own text; the coded-node PROTO declarations are removed when no
//! coded node is left. A coded node that does not decode stays as it is, with an error that
//! says what is wrong and where.

mod interpolators;
mod meshes;
mod point_sets;

pub(crate) use interpolators::decoded_values;
pub(crate) use meshes::coded_mesh;
pub(crate) use point_sets::decoded_points;

use crate::coded::protos::{self, CODED_TYPES};
use crate::edit::TextEdit;
use crate::extract::{find_nodes_in, Found};
use crate::watch::{Steps, Stopped, Watch};
use wrl_syntax::Tree;

/// What happened to one coded node.
#[derive(Clone, Debug, PartialEq)]
pub struct DecodeOutcome {
    pub start: u32,
    pub end: u32,
    pub type_name: &'static str,
    pub def_name: Option<String>,
    /// Ok, or the problem and the byte range it is at.
    pub result: Result<(), DecodeProblem>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DecodeProblem {
    pub start: u32,
    pub end: u32,
    pub message: String,
}

#[derive(Clone, Debug, Default)]
pub struct Decoded {
    pub edits: Vec<TextEdit>,
    pub nodes: Vec<DecodeOutcome>,
}

pub(crate) struct Context<'a> {
    pub tree: &'a Tree,
    pub line_end: &'static str,
    /// Only coded nodes whose span overlaps this byte range are decoded (all when `None`).
    pub selection: Option<(u32, u32)>,
    /// Counted before each node, for whoever watches the work.
    pub steps: Steps<'a>,
    /// The scene's names, built when a mesh with a plain coord needs them (§7.3).
    pub names: std::cell::OnceCell<crate::names::Index>,
}

impl Context<'_> {
    pub(crate) fn selected(&self, start: u32, end: u32) -> bool {
        self.selection.is_none_or(|(a, b)| start <= b && a <= end)
    }

    /// Decodes each selected node of type `coded` with `decode_one`, keeping its edits and its
    /// outcome; stops when the watcher says so.
    fn decode_each(
        &self,
        coded: &'static str,
        out: &mut Decoded,
        mut decode_one: impl FnMut(&Found<'_>) -> Result<Vec<TextEdit>, DecodeProblem>,
    ) {
        for found in find_nodes_in(self.tree, coded, self.selection) {
            if !self.steps.next() {
                return;
            }
            let node = found.node.0;
            let result = decode_one(&found).map(|edits| out.edits.extend(edits));
            out.nodes.push(DecodeOutcome {
                start: node.start(),
                end: node.end(),
                type_name: coded,
                def_name: found.node.def_name().map(|t| t.text_lossy().into_owned()),
                result,
            });
        }
    }
}

/// A problem at the byte range `at`.
fn problem(at: (u32, u32), message: impl Into<String>) -> DecodeProblem {
    DecodeProblem {
        start: at.0,
        end: at.1,
        message: message.into(),
    }
}

/// Decodes every coded node of `tree`.
pub fn decode_tree(tree: &Tree) -> Decoded {
    decode_selection(tree, None)
}

/// Decodes the coded nodes whose span overlaps `selection`, or all with `None`; the PROTO
/// declarations go when no coded node is left.
pub fn decode_selection(tree: &Tree, selection: Option<(u32, u32)>) -> Decoded {
    match decode_selection_watched(tree, selection, None) {
        Ok(decoded) => decoded,
        Err(Stopped) => unreachable!("nobody watches, so nobody stops it"),
    }
}

/// [`decode_selection`], with `watch` told before each coded node how many are done and asked
/// whether to go on; stopped, nothing is returned.
pub fn decode_selection_watched(
    tree: &Tree,
    selection: Option<(u32, u32)>,
    watch: Option<&dyn Watch>,
) -> Result<Decoded, Stopped> {
    let mut ctx = Context {
        tree,
        line_end: crate::edit::line_end_of(tree.text()),
        selection,
        steps: Steps::unwatched(),
        names: std::cell::OnceCell::new(),
    };
    ctx.steps = Steps::over_nodes(watch, tree, &CODED_TYPES, |s, e| ctx.selected(s, e));
    let ctx = ctx;
    let mut out = Decoded::default();
    meshes::decode_all(&ctx, &mut out);
    if !ctx.steps.stopped() {
        interpolators::decode_all(&ctx, &mut out);
    }
    if !ctx.steps.stopped() {
        point_sets::decode_all(&ctx, &mut out);
    }
    ctx.steps.finish()?;
    out.nodes.sort_by_key(|n| n.start);
    // Every coded node overlapping the selection was tried; one outside it, or one that
    // failed, keeps the declarations (and a selection with none decodes nothing).
    let remaining = out.nodes.iter().any(|n| n.result.is_err())
        || (selection.is_some()
            && (out.nodes.is_empty()
                || crate::extract::has_node_of(tree, &CODED_TYPES, selection)));
    if !remaining {
        out.edits.extend(protos::remove_all(tree));
    }
    Ok(out)
}
