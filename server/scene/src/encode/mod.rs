//! Encoding a whole scene: every node that can be coded safely becomes a coded node through
//! edits confined to its own text, the coded-node PROTO declarations are added once, and every
//! node left as it is comes back with the reason.

mod extent;
mod interpolators;
pub(crate) mod meshes;
mod point_sets;
mod version_3;

pub use extent::{scene_diagonal, scene_diagonal_kept, ExtentCache};
pub use meshes::Predictor;

use crate::coded::kind::CodedKind;
use crate::coded::protos;
use crate::edit::TextEdit;
pub use crate::extract::Refusal;
use crate::usage::Usage;
use crate::watch::{Steps, Stopped, Watch};
use wrl_syntax::Tree;

/// How to code. The CLI's and the language server's defaults are the same ([`Default`]).
#[derive(Clone, Debug, PartialEq)]
pub struct EncodeOptions {
    /// IndexedFaceSets and PointSets.
    pub meshes: bool,
    pub interpolators: bool,
    /// Bits for positions (mesh coordinates and PositionInterpolator values); `None`: chosen
    /// by `tolerance`.
    pub pos_bits: Option<u32>,
    /// Largest position error as a fraction of the scene's bounding-box diagonal.
    pub tolerance: f64,
    /// Bits for texture coordinates (default 10).
    pub tex_bits: Option<u32>,
    /// The mesh predictor; `None` picks per node the one whose residuals cost less.
    pub predictor: Option<Predictor>,
    /// Largest rotation error of OrientationInterpolator values, and largest turn of a mesh
    /// normal (format version 2, `nrm`), in degrees.
    pub angle_tolerance: f64,
    /// Leave mesh normals exactly as written (no `nrm` grid).
    pub raw_normals: bool,
    /// Decode to exactly the numbers written (where the printed decimals allow it).
    pub lossless: bool,
    /// Keep a node's coding only when it makes the node's text shorter.
    pub only_if_smaller: bool,
    /// The scene's bounding-box diagonal when the caller knows it already ([`scene_diagonal`]
    /// of the same tree): a language server coding one node at a time in a big file measures
    /// the scene once per version instead of on every request.
    pub scene_diagonal: Option<f64>,
    /// How the PROTO declarations written for the coded nodes reach a browser.
    pub decoders: protos::Decoders,
    /// Which format versions meshes may be written in (`--format`).
    pub format: MeshFormat,
}

/// The format versions a coded mesh may be written in (`wrlc encode --format`,
/// docs/coded-format.md §14.8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Version 1 only (no normal grid, no face-constant indices).
    Version1,
    /// Version 2 where a node uses its additions, else version 1.
    Version2,
    /// Version 3 for every coded mesh.
    Version3,
    /// Per node, the smaller after gzip of its version 2 and version 3 forms; for a whole file,
    /// all nodes in one of them instead when that file is smaller still.
    Auto,
}

impl std::str::FromStr for MeshFormat {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "1" => Ok(MeshFormat::Version1),
            "2" => Ok(MeshFormat::Version2),
            "3" => Ok(MeshFormat::Version3),
            "auto" => Ok(MeshFormat::Auto),
            _ => Err(format!("`{s}`: expected 1, 2, 3 or auto")),
        }
    }
}

impl Default for EncodeOptions {
    fn default() -> Self {
        EncodeOptions {
            meshes: true,
            interpolators: true,
            pos_bits: None,
            tex_bits: None,
            predictor: None,
            tolerance: DEFAULT_TOLERANCE,
            angle_tolerance: 1.0,
            raw_normals: false,
            lossless: false,
            only_if_smaller: true,
            scene_diagonal: None,
            decoders: protos::Decoders::Embed,
            format: MeshFormat::Auto,
        }
    }
}

/// Default position tolerance: 1/10,000 of the scene's bounding-box diagonal (about what 12
/// bits over the largest range give).
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

/// What happened to one codable node.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeOutcome {
    /// The node's span in the input.
    pub start: u32,
    pub end: u32,
    pub type_name: &'static str,
    pub def_name: Option<String>,
    /// What coding did, or why the node was left as it is.
    pub result: Result<Coded, Refusal>,
}

/// A coded node's summary for reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Coded {
    /// The coded node type written.
    pub coded_type: &'static str,
    /// Whether the node was written in format version 3 (the file then carries the decoder
    /// Script of its type that reads it).
    pub version_3: bool,
    /// One line on the choices made (steps, scale, largest errors).
    pub detail: String,
    /// Largest error of the decoded values (scene units, or degrees for rotations).
    pub max_error: f64,
}

/// The edits that code a scene, and the outcome of every candidate node.
#[derive(Clone, Debug, Default)]
pub struct Encoded {
    pub edits: Vec<TextEdit>,
    pub nodes: Vec<NodeOutcome>,
}

/// Everything the per-type encoders share.
pub(crate) struct Context<'a> {
    pub tree: &'a Tree,
    pub usage: Usage,
    /// The scene's names, for resolving `coord USE C` (docs/coded-format.md §7.3).
    pub names: std::borrow::Cow<'a, crate::names::Index>,
    pub options: &'a EncodeOptions,
    /// Diagonal of the bounding box of every coordinate and position value in the file.
    pub diagonal: f64,
    pub line_end: &'static str,
    /// Only nodes whose span overlaps this byte range are coded (all when `None`).
    pub selection: Option<(u32, u32)>,
    /// Format version 2 may be written: the file's CodedIndexedFaceSet declaration, if it has
    /// one, has the `nrm` field.
    pub version_2_declared: bool,
    /// Counted before each node, for whoever watches the work.
    pub steps: Steps<'a>,
    /// Format version 3 may be written: the file's declaration, if any, has `data`.
    pub version_3_declared: bool,
    /// The file's CodedPointSet declaration, if any, has `data` (a PROTO of that name from
    /// elsewhere may not).
    pub point_sets_declared: bool,
    /// Version 3 may be written for CodedPositionInterpolator and CodedOrientationInterpolator
    /// (in this order): the file's declaration of the type, if any, has `data`.
    pub interpolators_version_3_declared: [bool; 2],
    /// A mesh may keep its vertex order (field `order`): version 2 may be written and the file's
    /// declaration, if any, has `order`.
    pub order_allowed: bool,
    /// A mesh may keep attribute nodes bound with IS as written (field `plain`): as
    /// `order_allowed`, with a declaration, if any, that has `plain`.
    pub plain_allowed: bool,
    /// With `--format auto`, which of a node's two forms to write.
    pub prefer: Prefer,
}

/// A node's edits are kept only when they make its text shorter (coding-spec §8.6: a tiny
/// node can grow, since its coded form has more fields).
pub(crate) fn shrinks(ctx: &Context<'_>, edits: &[TextEdit]) -> Result<(), Refusal> {
    if !ctx.options.only_if_smaller {
        return Ok(());
    }
    let removed: usize = edits.iter().map(|e| e.end - e.start).sum();
    let added: usize = edits.iter().map(|e| e.insert.len()).sum();
    if added < removed {
        Ok(())
    } else {
        Err(Refusal::NotSmaller {
            before: removed,
            after: added,
        })
    }
}

impl<'a> Context<'a> {
    pub(crate) fn new(tree: &'a Tree, options: &'a EncodeOptions) -> Context<'a> {
        let names = crate::names::Index::build(tree);
        Context::with_names(tree, std::borrow::Cow::Owned(names), options)
    }

    /// [`Context::new`] with the scene's names built already.
    fn with_names(
        tree: &'a Tree,
        names: std::borrow::Cow<'a, crate::names::Index>,
        options: &'a EncodeOptions,
    ) -> Context<'a> {
        let diagonal = options
            .scene_diagonal
            .unwrap_or_else(|| scene_diagonal(tree));
        let order_allowed =
            options.format != MeshFormat::Version1 && crate::coded::protos::allows_order(tree);
        Context {
            tree,
            usage: Usage::of_index(&names),
            names,
            options,
            diagonal,
            line_end: crate::edit::line_end_of(tree.text()),
            selection: None,
            version_2_declared: options.format != MeshFormat::Version1
                && crate::coded::protos::allows_version_2(tree),
            version_3_declared: crate::coded::protos::allows_version_3(tree),
            point_sets_declared: crate::coded::protos::allows_version_3_of(
                tree,
                CodedKind::PointSet.coded(),
            ),
            interpolators_version_3_declared: CodedKind::INTERPOLATORS
                .map(|k| crate::coded::protos::allows_version_3_of(tree, k.coded())),
            order_allowed,
            plain_allowed: order_allowed && crate::coded::protos::allows_plain(tree),
            steps: Steps::unwatched(),
            prefer: Prefer::Smaller,
        }
    }

    /// Whether the node at `start..end` is among those to code.
    pub(crate) fn selected(&self, start: u32, end: u32) -> bool {
        self.selection.is_none_or(|(a, b)| start <= b && a <= end)
    }
}

/// Codes every codable node of `tree`.
pub fn encode_tree(tree: &Tree, options: &EncodeOptions) -> Encoded {
    encode_selection(tree, options, None)
}

/// Codes the codable nodes whose span overlaps `selection` (a byte range; an empty range at
/// an offset selects the nodes around it), or all with `None`. The PROTO declarations are
/// added when a coded type is used and not declared yet.
pub fn encode_selection(
    tree: &Tree,
    options: &EncodeOptions,
    selection: Option<(u32, u32)>,
) -> Encoded {
    match encode_selection_watched(tree, options, selection, None) {
        Ok(encoded) => encoded,
        Err(Stopped) => unreachable!("nobody watches, so nobody stops it"),
    }
}

/// [`encode_selection`], with `watch` told before each candidate node how many are done and
/// asked whether to go on; stopped, nothing is returned.
///
/// With `--format auto` on a whole file, the per-node choice is then checked against the whole
/// file with every node in version 2 and with every node in version 3, each where that form
/// makes the node shorter (docs/coded-format.md §14.8): a node judged on its own text
/// cannot see that gzip codes a small mesh's version 2 text as matches against its neighbours',
/// so files of many small meshes (CAD exports) come out smaller in version 2 throughout, and
/// files of a few large ones in version 3. The smallest of the three after gzip is kept; ties
/// keep the per-node choice. The two extra passes are not watched (the watch has counted the
/// nodes once) and are skipped above [`WHOLE_FILE_GZIP9_LIMIT`], where three passes and their
/// gzips would triple a long wait.
pub fn encode_selection_watched(
    tree: &Tree,
    options: &EncodeOptions,
    selection: Option<(u32, u32)>,
    watch: Option<&dyn Watch>,
) -> Result<Encoded, Stopped> {
    let per_node = encode_pass(tree, None, options, selection, watch, Prefer::Smaller)?;
    let len = tree.text().len();
    if options.format != MeshFormat::Auto
        || selection.is_some()
        || per_node.edits.is_empty()
        || len > WHOLE_FILE_GZIP9_LIMIT
    {
        return Ok(per_node);
    }
    let level = whole_file_gzip_level(len);
    let size = |e: &Encoded| {
        crate::gzip::gzip_size(&crate::edit::apply_edits(tree.text(), &e.edits), level)
    };
    let mut best = (size(&per_node), per_node);
    for prefer in [Prefer::Plain, Prefer::Packed] {
        let other = encode_pass(tree, None, options, None, None, prefer)?;
        let other_size = size(&other);
        if other_size < best.0 {
            best = (other_size, other);
        }
    }
    Ok(best.1)
}

/// How `--format auto` picks between a node's version 1–2 and version 3 forms
/// (version_3::smaller_form). In every case a form that does not make the node's text shorter
/// is taken only when the other does not either, so all three code the same nodes.
#[derive(Clone, Copy, PartialEq, Debug)]
pub(crate) enum Prefer {
    /// The smaller after gzip of the node's own text.
    Smaller,
    /// Version 1–2 (the whole file as `--format 2` codes it, and what only version 3 shortens
    /// in version 3).
    Plain,
    /// Version 3 (the whole file as `--format 3` codes it).
    Packed,
}

/// Codes the codable nodes overlapping `selection`, as [`encode_selection`] does, with the
/// scene's names `index` made already (a language server keeps one per version): building
/// them again costs more than coding the node under a cursor.
pub fn encode_selection_indexed(
    tree: &Tree,
    index: &crate::names::Index,
    options: &EncodeOptions,
    selection: (u32, u32),
) -> Encoded {
    match encode_pass(
        tree,
        Some(index),
        options,
        Some(selection),
        None,
        Prefer::Smaller,
    ) {
        Ok(encoded) => encoded,
        Err(Stopped) => unreachable!("nobody watches, so nobody stops it"),
    }
}

/// One pass of [`encode_selection_watched`] (with the scene's names `index` when they are made
/// already).
fn encode_pass(
    tree: &Tree,
    index: Option<&crate::names::Index>,
    options: &EncodeOptions,
    selection: Option<(u32, u32)>,
    watch: Option<&dyn Watch>,
    prefer: Prefer,
) -> Result<Encoded, Stopped> {
    let mut ctx = match index {
        Some(index) => Context::with_names(tree, std::borrow::Cow::Borrowed(index), options),
        None => Context::new(tree, options),
    };
    ctx.selection = selection;
    ctx.prefer = prefer;
    if watch.is_some() {
        let mut types = Vec::new();
        if options.meshes {
            types.push(CodedKind::IndexedFaceSet.plain());
            types.push(CodedKind::PointSet.plain());
        }
        if options.interpolators {
            types.extend(CodedKind::INTERPOLATORS.map(|k| k.plain()));
        }
        ctx.steps = Steps::over_nodes(watch, tree, &types, |s, e| ctx.selected(s, e));
    }
    let ctx = ctx;
    let mut out = Encoded::default();
    if options.meshes {
        meshes::encode_all(&ctx, &mut out);
    }
    // Point sets are geometry: `--only meshes` codes them too.
    if options.meshes && !ctx.steps.stopped() {
        point_sets::encode_all(&ctx, &mut out);
    }
    if options.interpolators && !ctx.steps.stopped() {
        interpolators::encode_all(&ctx, &mut out);
    }
    ctx.steps.finish()?;
    let coded: Vec<&Coded> = out
        .nodes
        .iter()
        .filter_map(|n| n.result.as_ref().ok())
        .collect();
    let coded_types: Vec<&str> = coded.iter().map(|c| c.coded_type).collect();
    let version_3: Vec<&str> = coded
        .iter()
        .filter(|c| c.version_3)
        .map(|c| c.coded_type)
        .collect();
    if let Some(decls) = protos::insert_missing(tree, &coded_types, &version_3, &options.decoders) {
        out.edits.push(decls);
    }
    out.nodes.sort_by_key(|n| n.start);
    Ok(out)
}

/// Files up to this size are compared with gzip -9 (the paper's measure) when deciding whether
/// coding a whole file pays ([`keep_if_smaller_after_gzip`]); larger ones with level 6: level
/// 9's long match chains make deflating a big file of numbers several times slower than coding
/// it (50 MB: 7.5 s at level 9, 1.2 s at level 6, 1.3 s to code).
pub const WHOLE_FILE_GZIP9_LIMIT: usize = 16 << 20;

/// The deflate level at which a file of `len` bytes and its coded form are compared.
pub fn whole_file_gzip_level(len: usize) -> u32 {
    if len <= WHOLE_FILE_GZIP9_LIMIT {
        9
    } else {
        6
    }
}

/// The whole-file rule of `wrlc encode` (docs/coded-format.md §11.11): the coding of a file is kept
/// only when its gzip size (at [`whole_file_gzip_level`] of the original's length) is smaller
/// than the original's. Small files can grow, since the PROTO declarations cost a few hundred
/// bytes. When it does not pay, the edits are dropped, every coded node reports why, and this
/// returns `false` (also when nothing was coded).
pub fn keep_if_smaller_after_gzip(
    encoded: &mut Encoded,
    gzip_before: usize,
    gzip_after: usize,
) -> bool {
    if !encoded.edits.is_empty() && gzip_after < gzip_before {
        return true;
    }
    if !encoded.edits.is_empty() {
        for n in encoded.nodes.iter_mut().filter(|n| n.result.is_ok()) {
            n.result = Err(Refusal::FileLarger);
        }
        encoded.edits.clear();
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_coded_mesh_does_not_count_towards_the_scene_size() {
        // Found on animated/indio_wurf.wrl coded with `--only meshes`, then `--only
        // interpolators`: the residuals made the scene 500 times larger and the keyframes'
        // step 5 instead of 0.01.
        let plain = "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 2 -1 ] } }\n";
        let coded = format!("{plain}Shape {{ geometry CodedIndexedFaceSet {{ coord DEF K Coordinate {{ point [ 4000 -4000 4000, 0 0 0 ] }} coordIndex [ 2 1 3 ] pos 0.001 }} }}\n");
        let d = |t: &str| scene_diagonal(&wrl_syntax::parse(t.as_bytes().to_vec()));
        assert_eq!(d(&coded), d(plain));
        assert!((d(plain) - 2f64.sqrt()).abs() < 1e-12);
    }
}
