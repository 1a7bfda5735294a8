//! Whether a coded node is written in format version 3 (docs/coded-format.md §14.8,
//! docs/interpolator-coding.md §10): what `--format` asks, what the file's declaration of the
//! node type knows, and with `auto` the smaller of the node's two forms after gzip. Meshes and
//! interpolators decide alike.

use super::{shrinks, Context, MeshFormat, Prefer};
use crate::edit::TextEdit;
use crate::syntax_view::NodeView;

#[derive(Clone, Copy, PartialEq)]
pub(super) enum Version3 {
    Never,
    Always,
    /// `--format auto`: whichever of the two forms of the node is smaller after gzip.
    IfSmaller,
}

impl Version3 {
    /// The choice for a node type whose declaration in the file knows version 3 (`declared`;
    /// a file without declarations gets today's, which do).
    pub(super) fn for_format(declared: bool, format: MeshFormat) -> Version3 {
        match format {
            _ if !declared => Version3::Never,
            MeshFormat::Version3 => Version3::Always,
            MeshFormat::Auto => Version3::IfSmaller,
            MeshFormat::Version1 | MeshFormat::Version2 => Version3::Never,
        }
    }
}

/// `--format auto`: of a node's `plain` (version 1–2) and `packed` (version 3) edits, the
/// smaller after gzip of the node's own text (or the form `ctx.prefer` names), among those
/// that make the text shorter (the rule `encode_all` applies after): else a node that version 3 alone shrinks would be left as it
/// is, where `--format 3` codes it. True when the packed form wins.
pub(super) fn smaller_form(
    ctx: &Context<'_>,
    view: &NodeView<'_>,
    plain: Vec<TextEdit>,
    packed: Vec<TextEdit>,
) -> (Vec<TextEdit>, bool) {
    let span = (view.0.start() as usize, view.0.end() as usize);
    let text = ctx.tree.text();
    let shrinks = |e: &[TextEdit]| shrinks(ctx, e).is_ok();
    let smaller_gzip =
        || gzip_size(&edited(text, span, &packed)) < gzip_size(&edited(text, span, &plain));
    let use_packed = match ctx.prefer {
        Prefer::Smaller => shrinks(&packed) && (!shrinks(&plain) || smaller_gzip()),
        Prefer::Plain => shrinks(&packed) && !shrinks(&plain),
        Prefer::Packed => shrinks(&packed),
    };
    if use_packed {
        (packed, true)
    } else {
        (plain, false)
    }
}

/// The gzip -9 size of a node's text, by which `--format auto` compares its two forms.
fn gzip_size(text: &[u8]) -> usize {
    crate::gzip::gzip_size(text, 9)
}

/// The text of `span` with `edits` (all inside it) applied.
fn edited(text: &[u8], span: (usize, usize), edits: &[TextEdit]) -> Vec<u8> {
    let shifted: Vec<TextEdit> = edits
        .iter()
        .map(|e| TextEdit {
            start: e.start - span.0,
            end: e.end - span.0,
            insert: e.insert.clone(),
        })
        .collect();
    crate::edit::apply_edits(&text[span.0..span.1], &shifted)
}
