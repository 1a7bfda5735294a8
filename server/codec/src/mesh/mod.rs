//! Mesh coding (coding-spec §2–§6, §8; project rules in docs/coded-format.md): input
//! preparation, Face Fixer connectivity, texture mapping, quantization, prediction and
//! attribute permutation, on plain arrays.
//!
//! Entry points: [`encode_mesh`] and [`decode_mesh`]. A [`CodedMesh`] holds exactly the values
//! of the fields of a `CodedIndexedFaceSet` (§8.2); the caller turns them into text. Floats
//! that the format stores raw (anchors, steps) are kept as f32, which is what a reader gets
//! back from their shortest round-trip decimal text.

// The algorithms stay inside the crate: callers see the entry points and types re-exported
// below, and `normals` for the angle of a normal grid.
mod attributes;
pub mod degree_duality;
mod edges;
mod error;
mod facefixer_decode;
mod facefixer_encode;
mod labels;
pub mod normals;
mod numbering;
#[cfg(test)]
mod perf_tests;
mod predict;
mod prepare;
mod quantize;
mod rings;
mod texmap;
pub mod v3;
mod vertex_order;

pub use attributes::Attribute;
pub use error::{DecodeError, Refusal, RefusalKind};
pub use facefixer_decode::{decode_connectivity, Connectivity};
pub use labels::Label;
pub use prepare::PrepareStats;
pub use quantize::Grid;

use crate::interpolators::format_f32;
use predict::{Delta, Parallelogram, Predictor};
use prepare::face_runs;

/// Turns grid coordinates into `(pred, residuals)`; `None` if no predictor's residuals fit.
type Choose<'a, const D: usize> = &'a dyn Fn(&[[i32; D]]) -> Option<(i32, Vec<[i32; D]>)>;

/// The data of one IndexedFaceSet, as plain arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshInput {
    /// `coord.point`.
    pub points: Vec<[f32; 3]>,
    /// `coordIndex`, with `-1` after each face (a missing final `-1` is allowed).
    pub coord_index: Vec<i32>,
    /// `texCoord.point`, if the IFS has a TextureCoordinate node.
    pub tex_coords: Option<Vec<[f32; 2]>>,
    /// `texCoordIndex`; empty means texture coordinates are per vertex.
    pub tex_coord_index: Vec<i32>,
    pub color: Option<Attribute>,
    pub normal: Option<Attribute>,
}

/// How to code an array of positions or texture coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GeometryCoding {
    /// Raw floats in the new order (`pos 0` / `tex 0`).
    Raw,
    /// Uniform quantization with this many bits (clamped to 1..=24).
    Bits(u32),
    /// The fewest bits (1..=24) whose largest Euclidean error is at most `tolerance`
    /// (an absolute distance; 24 bits if none is good enough).
    AutoBits { tolerance: f64 },
    /// The caller guarantees that every value has at most `decimals` digits after the point
    /// (0..=9): code on the 10^-d grid so that each value decodes to exactly the same f32.
    /// Falls back to raw floats if that fails for any value.
    Lossless { decimals: u32 },
    /// Lossless on the 10^-d grid when its residuals are estimated to cost at most
    /// `1 + max_growth` times those of `Bits(bits)`; otherwise `Bits(bits)`.
    PreferLossless {
        decimals: u32,
        bits: u32,
        max_growth: f64,
    },
    /// The same choice against `AutoBits { tolerance }` as the lossy alternative.
    PreferLosslessWithin {
        decimals: u32,
        tolerance: f64,
        max_growth: f64,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PredictorChoice {
    /// `pred 0`.
    Delta,
    /// `pred 1`.
    Parallelogram,
    /// Whichever gives the smaller residual entropy estimate (delta on a tie).
    Auto,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOptions {
    pub positions: GeometryCoding,
    pub tex_coords: GeometryCoding,
    pub predictor: PredictorChoice,
    /// Keep unreferenced points (field `iso`) instead of dropping them.
    pub keep_isolated: bool,
    /// Merge texture coordinates with bit-identical (u, v) before finding seams.
    pub merge_equal_uv: bool,
    /// Format version 2: store normals on the integer grid of this scale (`nrm`,
    /// [`normals::scale_for_angle`]); 0 passes them through. Only for a Normal node that
    /// nothing else uses.
    pub normal_scale: i32,
    /// Format version 2: a per-corner colorIndex / normalIndex that is constant on every face
    /// is stored once per face.
    pub face_constant_indices: bool,
    /// Format version 2: decode to the vertex order of the input (field `order`), for a mesh
    /// whose vertex numbers something else relies on. Implies `keep_isolated`.
    pub keep_vertex_order: bool,
    /// Format version 2: the Coordinate is another node's (`coord USE C`, `plain ["coord"]`,
    /// docs/coded-format.md §7.3). No positions are coded; `order` maps the decoded vertices
    /// to their indices in `points`, and isolated points are left out (they are not this
    /// mesh's).
    pub shared_coord: bool,
    /// Colors, normals: a per-face index (or a per-corner one constant on each face, with
    /// `face_constant_indices`) may be replaced by the values it points at, one per face in
    /// decoded face order, where each value is used about once (docs/coded-format.md §11.8).
    /// Only for a Color / Normal node that nothing else uses.
    pub values_per_face: [bool; 2],
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            positions: GeometryCoding::Bits(12),
            tex_coords: GeometryCoding::Bits(10),
            predictor: PredictorChoice::Auto,
            keep_isolated: false,
            merge_equal_uv: false,
            normal_scale: 0,
            face_constant_indices: false,
            keep_vertex_order: false,
            shared_coord: false,
            values_per_face: [false; 2],
        }
    }
}

/// The `point` array of a coded Coordinate / TextureCoordinate with its step field.
#[derive(Clone, Debug, PartialEq)]
pub enum CodedPoints<const D: usize> {
    /// Step field 0: raw values in the new order.
    Raw(Vec<[f32; D]>),
    /// `point [r_0 … r_{N−2} anchor]`; the step field holds `grid.field_value()`.
    Grid {
        grid: Grid,
        residuals: Vec<[i32; D]>,
        anchor: [f32; D],
    },
}

impl<const D: usize> CodedPoints<D> {
    /// The number of points N.
    pub fn len(&self) -> usize {
        match self {
            CodedPoints::Raw(v) => v.len(),
            CodedPoints::Grid { residuals, .. } => residuals.len() + 1,
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The value of the `pos` / `tex` field.
    pub fn step_field(&self) -> f32 {
        match self {
            CodedPoints::Raw(_) => 0.0,
            CodedPoints::Grid { grid, .. } => grid.field_value(),
        }
    }
    /// The numbers of the `point` field as text, in order: the integer residuals then the
    /// anchor, or the raw values (floats in their shortest round-trip form).
    pub fn point_tokens(&self) -> Vec<String> {
        match self {
            CodedPoints::Raw(raw) => raw.iter().flatten().map(|&x| format_f32(x)).collect(),
            CodedPoints::Grid {
                residuals, anchor, ..
            } => residuals
                .iter()
                .flatten()
                .map(|r| r.to_string())
                .chain(anchor.iter().map(|&x| format_f32(x)))
                .collect(),
        }
    }
    /// Builds the value from the field contents: the step field and the point array split into
    /// its integer residual part and its raw floats. With step 0, `raw` holds every point and
    /// `residuals` must be empty; otherwise `raw` holds exactly the anchor.
    pub fn from_fields(
        step: f32,
        residuals: Vec<[i32; D]>,
        raw: Vec<[f32; D]>,
        field: &'static str,
    ) -> Result<Self, DecodeError> {
        match Grid::from_field(step).map_err(|m| DecodeError::whole(field, m))? {
            None => {
                if !residuals.is_empty() {
                    return Err(DecodeError::whole(
                        field,
                        "integer residuals given with a step of 0 (raw values)",
                    ));
                }
                Ok(CodedPoints::Raw(raw))
            }
            Some(grid) => {
                if raw.len() != 1 {
                    return Err(DecodeError::whole(
                        field,
                        format!("expected exactly one raw anchor point, found {}", raw.len()),
                    ));
                }
                Ok(CodedPoints::Grid {
                    grid,
                    residuals,
                    anchor: raw[0],
                })
            }
        }
    }
}

/// The fields of a `CodedIndexedFaceSet` (spec §8.2, §8.3). Pass-through fields (`ccw`,
/// `convex`, `solid`, `creaseAngle`, `…PerVertex`) are the caller's business, except that the
/// per-vertex flags are repeated in the attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct CodedMesh {
    pub version: i32,
    /// The reversed label stream (§4).
    pub coord_index: Vec<i32>,
    /// `coord.point` and `pos`.
    pub coord: CodedPoints<3>,
    /// 0 delta, 1 multi-parallelogram.
    pub pred: i32,
    /// `texCoord.point` and `tex`.
    pub tex_coord: Option<CodedPoints<2>>,
    /// Vertex and corner bits (§5.2); empty for per-vertex texture coordinates.
    pub tex_coord_index: Vec<i32>,
    pub iso: i32,
    /// `copy original` pairs of vertex ids.
    pub dup: Vec<i32>,
    pub color: Option<Attribute>,
    /// With `nrm` > 0 its values are the integer vectors of the grid (exact in f32).
    pub normal: Option<Attribute>,
    /// Normal grid scale (version 2); 0: the normals are as in the plain node.
    pub nrm: i32,
    /// Version 2: the output position of each decoded vertex as stored gaps (§7.1); empty
    /// keeps the decoder's order.
    pub order: Vec<i32>,
    /// `plain ["coord"]` (§7.3): the Coordinate is passed through and `coord` holds no coded
    /// points; `order` maps the decoded vertices to distinct indices below this count (the
    /// Coordinate's points as decoded; `usize::MAX` where the caller cannot know it).
    pub shared_coord: Option<usize>,
}

/// A plain IndexedFaceSet.
#[derive(Clone, Debug, PartialEq)]
pub struct DecodedMesh {
    pub points: Vec<[f32; 3]>,
    /// `-1` after every face.
    pub coord_index: Vec<i32>,
    pub tex_coords: Option<Vec<[f32; 2]>>,
    /// Per corner with `-1` after every face, or empty (per-vertex texture coordinates).
    pub tex_coord_index: Vec<i32>,
    pub color: Option<Attribute>,
    pub normal: Option<Attribute>,
}

impl DecodedMesh {
    pub fn faces(&self) -> Vec<Vec<u32>> {
        self.coord_index
            .split(|&v| v == -1)
            .filter(|f| !f.is_empty())
            .map(|f| f.iter().map(|&v| v as u32).collect())
            .collect()
    }
}

/// What the encoder did, for reports and for callers that permute data of their own.
#[derive(Clone, Debug, PartialEq)]
pub struct EncodeReport {
    /// New vertex id → input vertex (before `dup` is applied; copies repeat their original).
    pub vertex_source: Vec<u32>,
    /// Decoded face → input face (counting the non-empty runs of `coordIndex`).
    pub face_source: Vec<u32>,
    /// Decoded corner (in decoded face order) → its position in the input `coordIndex`.
    pub corner_source: Vec<u32>,
    pub connected_vertices: u32,
    pub components: u32,
    /// Number of labels of each kind.
    pub labels: LabelCounts,
    pub stats: PrepareStats,
    /// Bits used for positions / texture coordinates (`None`: raw or decimal grid).
    pub position_bits: Option<u32>,
    pub tex_bits: Option<u32>,
    /// Largest Euclidean error of a decoded position / texture coordinate.
    pub position_error: f64,
    pub tex_error: f64,
    /// A lossless request that had to fall back to raw floats.
    pub position_lossless_fallback: bool,
    pub tex_lossless_fallback: bool,
    /// Largest angle, in degrees, between an input normal and its decoded direction.
    pub normal_error: f64,
}

/// How many labels of each kind a stream has (F and H count faces and holes of any size).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LabelCounts {
    pub f: u32,
    pub h: u32,
    pub r: u32,
    pub l: u32,
    pub s: u32,
    pub e: u32,
    pub m: u32,
}

impl LabelCounts {
    pub fn of(labels: &[labels::Label]) -> Self {
        use labels::Label::*;
        let mut c = LabelCounts::default();
        for l in labels {
            match l {
                F(_) => c.f += 1,
                H(_) => c.h += 1,
                R => c.r += 1,
                L => c.l += 1,
                S => c.s += 1,
                E => c.e += 1,
                M { .. } => c.m += 1,
            }
        }
        c
    }
    /// The counts of a stored stream (which must be valid).
    pub fn of_stream(stream: &[i32]) -> Self {
        Self::of(&labels::read_forward(stream))
    }
    pub fn total(&self) -> u32 {
        self.f + self.h + self.r + self.l + self.s + self.e + self.m
    }
}

pub fn encode_mesh(input: &MeshInput, options: &MeshOptions) -> Result<CodedMesh, Refusal> {
    encode_with(input, options, false).map(|(c, _)| c)
}

/// Connectivity only: prepares the faces, runs Face Fixer and returns the stored label stream
/// with the correspondences.
pub fn encode_connectivity(
    num_points: usize,
    coord_index: &[i32],
    keep_isolated: bool,
) -> Result<ConnectivityCode, Refusal> {
    encode_connectivity_with(num_points, coord_index, keep_isolated, true)
}

/// `corners`: whether the per-corner correspondences (`prepared.corner_source`,
/// `numbering.corner_he`, `numbering.face_internal`) are needed.
fn encode_connectivity_with(
    num_points: usize,
    coord_index: &[i32],
    keep_isolated: bool,
    corners: bool,
) -> Result<ConnectivityCode, Refusal> {
    let prepared = prepare::prepare_with(num_points, coord_index, keep_isolated, corners)?;
    let mut ff = facefixer_encode::encode(&prepared)?;
    let stream = std::mem::take(&mut ff.stream);
    let (numbering, conn) = numbering::number(&prepared, &ff, corners)?;
    // The full self-check (doc §5): the normative decoder on the encoder's own stream must give
    // exactly the derived connectivity. It costs as much as decoding, so release builds skip it;
    // tests and fuzzing run it.
    if cfg!(debug_assertions) {
        let decoded = facefixer_decode::decode_connectivity(&stream).map_err(|e| {
            Refusal::new(
                RefusalKind::Internal,
                format!("the encoder's own stream does not decode: {e}"),
            )
        })?;
        if decoded != conn {
            return Err(Refusal::new(
                RefusalKind::Internal,
                "encoder/decoder mismatch: the decoded connectivity differs",
            ));
        }
    }
    Ok(ConnectivityCode {
        stream,
        prepared,
        ff,
        conn,
        numbering,
    })
}

/// Everything the connectivity stage produces.
pub struct ConnectivityCode {
    /// The stored stream (field `coordIndex` of the coded node).
    pub stream: Vec<i32>,
    pub(crate) prepared: prepare::Prepared,
    /// (Its `stream` is moved to the field above.)
    pub(crate) ff: facefixer_encode::FfEncoded,
    /// The decoded connectivity (what the decoder will see).
    pub conn: Connectivity,
    pub(crate) numbering: numbering::Numbering,
}

impl ConnectivityCode {
    /// The forward labels (the stream reversed).
    pub fn labels(&self) -> Vec<Label> {
        labels::read_forward(&self.stream)
    }
    /// New vertex id → input vertex (copies repeat their original's input vertex).
    pub fn vertex_source(&self) -> &[u32] {
        &self.numbering.source_of_new
    }
    /// The number of vertices on faces (new ids below it); isolated ones follow.
    pub fn connected_vertices(&self) -> u32 {
        self.numbering.connected
    }
    /// `(copy, original)` pairs of new vertex ids, sorted by copy.
    pub fn dup_pairs(&self) -> &[(u32, u32)] {
        &self.numbering.dup
    }
    /// Decoded corner (in decoded face order) → its position in the input `coordIndex`.
    pub fn corner_source(&self) -> Vec<u32> {
        self.numbering
            .corner_he
            .iter()
            .map(|&h| self.prepared.corner_source[h as usize])
            .collect()
    }
    /// Decoded face → input face (counting the non-empty runs of `coordIndex`).
    fn face_source(&self) -> Vec<u32> {
        self.numbering
            .face_internal
            .iter()
            .map(|&f| self.prepared.face_source[f as usize])
            .collect()
    }
    /// What preparing the faces repaired and added.
    pub fn stats(&self) -> &PrepareStats {
        &self.prepared.stats
    }
    /// The number of connected components.
    pub fn components(&self) -> u32 {
        self.ff.components
    }
}

struct PointsOut<const D: usize> {
    coded: CodedPoints<D>,
    pred: i32,
    bits: Option<u32>,
    error: f64,
    fallback: bool,
}

fn internal(e: DecodeError) -> Refusal {
    Refusal::new(
        RefusalKind::Internal,
        format!("the decoded mesh is inconsistent: {e}"),
    )
}

/// Estimated gzip bits of a residual array's text, to compare two grids (`PreferLossless…`):
/// the order-0 entropy of the values (by which `pred` is chosen) plus the digits of each
/// distinct value once, at `DIGIT_BITS` a character. The entropy alone cannot tell a grid's
/// `4095` from another's `78740`, and in a small node, where every value occurs once, it is the
/// same for both grids.
fn grid_cost<const D: usize>(r: &[[i32; D]]) -> f64 {
    const DIGIT_BITS: f64 = 4.0;
    let mut distinct: Vec<i32> = r.iter().flatten().copied().collect();
    distinct.sort_unstable();
    distinct.dedup();
    let chars: usize = distinct
        .iter()
        .map(|v| {
            v.unsigned_abs()
                .checked_ilog10()
                .map_or(1, |l| l as usize + 1)
                + usize::from(*v < 0)
                + 1
        })
        .sum();
    predict::cost(r) + chars as f64 * DIGIT_BITS
}

/// Quantizes and predicts one point array; `choose` picks the predictor and computes the
/// residuals.
fn encode_points<const D: usize>(
    values: &[[f32; D]],
    coding: GeometryCoding,
    choose: Choose<'_, D>,
    what: &str,
) -> Result<PointsOut<D>, Refusal> {
    let raw = |fallback| PointsOut {
        coded: CodedPoints::Raw(values.to_vec()),
        pred: 0,
        bits: None,
        error: 0.0,
        fallback,
    };
    let prefer = match coding {
        GeometryCoding::PreferLossless {
            decimals,
            bits,
            max_growth,
        } => Some((decimals, GeometryCoding::Bits(bits), max_growth)),
        GeometryCoding::PreferLosslessWithin {
            decimals,
            tolerance,
            max_growth,
        } => Some((decimals, GeometryCoding::AutoBits { tolerance }, max_growth)),
        _ => None,
    };
    if let Some((decimals, lossy, max_growth)) = prefer {
        let lossless = encode_points(values, GeometryCoding::Lossless { decimals }, choose, what)?;
        let lossy = encode_points(values, lossy, choose, what)?;
        let cost = |p: &PointsOut<D>| match &p.coded {
            CodedPoints::Grid { residuals, .. } => grid_cost(residuals),
            CodedPoints::Raw(_) => f64::INFINITY,
        };
        return Ok(
            if !lossless.fallback && cost(&lossless) <= cost(&lossy) * (1.0 + max_growth) {
                lossless
            } else {
                lossy
            },
        );
    }
    if coding == GeometryCoding::Raw || values.is_empty() {
        return Ok(raw(false));
    }
    if values.iter().flatten().any(|x| !x.is_finite()) {
        return Err(Refusal::new(
            RefusalKind::NonFinite,
            format!("a {what} value is not finite"),
        ));
    }
    let anchor = values[values.len() - 1];
    let (grid, q, bits) = match coding {
        GeometryCoding::Raw
        | GeometryCoding::PreferLossless { .. }
        | GeometryCoding::PreferLosslessWithin { .. } => return Ok(raw(false)),
        GeometryCoding::Bits(k) => {
            let k = k.clamp(1, 24);
            let grid = Grid::Step(quantize::step_for_bits(values, k));
            match quantize::to_grid(values, anchor, grid) {
                Some(q) => (grid, q, Some(k)),
                None => return Ok(raw(false)),
            }
        }
        GeometryCoding::AutoBits { tolerance } => {
            let mut best = None;
            for k in 1..=24 {
                let grid = Grid::Step(quantize::step_for_bits(values, k));
                if let Some(q) = quantize::to_grid(values, anchor, grid) {
                    let ok = quantize::max_error(values, &q, anchor, grid) <= tolerance;
                    if ok || k == 24 {
                        best = Some((grid, q, Some(k)));
                        break;
                    }
                }
            }
            match best {
                Some(b) => b,
                None => return Ok(raw(false)),
            }
        }
        GeometryCoding::Lossless { decimals } => {
            let grid = match decimals {
                0 => Grid::Step(1.0),
                1..=9 => Grid::Decimal(decimals),
                _ => return Ok(raw(true)),
            };
            match quantize::to_grid(values, anchor, grid) {
                Some(q) if quantize::exact(values, &q, anchor, grid) => (grid, q, None),
                _ => return Ok(raw(true)),
            }
        }
    };
    // No predictor keeps every residual within ±2^24 (exact in the f32 of the point field):
    // raw values, which for a lossless request is a fallback.
    let Some((pred, residuals)) = choose(&q) else {
        return Ok(raw(matches!(coding, GeometryCoding::Lossless { .. })));
    };
    let error = quantize::max_error(values, &q, anchor, grid);
    Ok(PointsOut {
        coded: CodedPoints::Grid {
            grid,
            residuals,
            anchor,
        },
        pred,
        bits,
        error,
        fallback: false,
    })
}

pub fn encode_mesh_report(
    input: &MeshInput,
    options: &MeshOptions,
) -> Result<(CodedMesh, EncodeReport), Refusal> {
    encode_with(input, options, true).map(|(c, r)| (c, r.expect("report requested")))
}

/// The encoder; the report (a few arrays per corner) only when asked for.
fn encode_with(
    input: &MeshInput,
    options: &MeshOptions,
    want_report: bool,
) -> Result<(CodedMesh, Option<EncodeReport>), Refusal> {
    if input.tex_coords.is_none() && !input.tex_coord_index.is_empty() {
        return Err(Refusal::new(
            RefusalKind::IndexStructure,
            "texCoordIndex is given without a texCoord node",
        ));
    }
    let per_vertex = |a: &Option<Attribute>| {
        a.as_ref()
            .is_some_and(|a| a.per_vertex && a.index.is_empty())
    };
    if options.shared_coord
        && ((input.tex_coords.is_some() && input.tex_coord_index.is_empty())
            || per_vertex(&input.color)
            || per_vertex(&input.normal))
    {
        return Err(Refusal::new(
            RefusalKind::IndexStructure,
            "per-vertex values without an index are in the shared Coordinate's index space",
        ));
    }
    let cc = encode_connectivity_with(
        input.points.len(),
        &input.coord_index,
        !options.shared_coord && (options.keep_isolated || options.keep_vertex_order),
        needs_corner_correspondences(input, want_report),
    )?;
    let num = &cc.numbering;
    let order = if options.shared_coord {
        vertex_order::gaps(&input_vertices(num))
    } else if options.keep_vertex_order {
        vertex_order::gaps(&input_order(num, input.points.len())?)
    } else {
        Vec::new()
    };
    let positions: Vec<[f32; 3]> = num
        .source_of_new
        .iter()
        .map(|&v| input.points[v as usize])
        .collect();
    let coord_runs = input_face_runs_if_needed(input);

    let (tex_values, tex_bits_stream) = match &input.tex_coords {
        None => (None, Vec::new()),
        Some(tc) if input.tex_coord_index.is_empty() => {
            (Some(per_vertex_tex_coords(tc, num)?), Vec::new())
        }
        Some(tc) => {
            let (bits, values) = tex_coords_with_seams(tc, input, options, &coord_runs, &cc)?;
            (Some(values), bits)
        }
    };

    let pos = if options.shared_coord {
        // The points stay in the other node's Coordinate.
        PointsOut {
            coded: CodedPoints::Raw(Vec::new()),
            pred: 0,
            bits: None,
            error: 0.0,
            fallback: false,
        }
    } else {
        encode_positions(&positions, options, &cc)?
    };
    let choose_delta2 = |q: &[[i32; 2]]| predict::residuals(q, &Delta).map(|r| (0, r));
    let tex = match &tex_values {
        Some(t) => Some(encode_points(
            t,
            options.tex_coords,
            &choose_delta2,
            "texture coordinate",
        )?),
        None => None,
    };

    let mut color = encode_attribute(&input.color, "color", input, &coord_runs, &cc)?;
    let mut normal = encode_attribute(&input.normal, "normal", input, &coord_runs, &cc)?;
    let mut version = 1;
    if options.face_constant_indices && collapse_face_constant_indices([&mut color, &mut normal]) {
        version = 2;
    }
    let faces = cc.conn.num_faces();
    for (a, allowed) in [&mut color, &mut normal]
        .into_iter()
        .zip(options.values_per_face)
    {
        if let Some(a) = a.as_mut().filter(|_| allowed) {
            values_per_face(a, faces);
        }
    }
    let mut normal_error = 0.0;
    let mut nrm = 0;
    if let Some(a) = normal
        .as_mut()
        .filter(|a| options.normal_scale > 0 && !a.values.is_empty())
    {
        normal_error = put_normals_on_grid(a, options.normal_scale);
        nrm = options.normal_scale;
        version = 2;
    }

    if !order.is_empty() {
        version = version.max(2);
    }
    let report = want_report.then(|| encode_report(&cc, &pos, tex.as_ref(), normal_error));
    let coded = CodedMesh {
        version,
        iso: (num.source_of_new.len() - num.connected as usize) as i32,
        dup: num
            .dup
            .iter()
            .flat_map(|&(c, o)| [c as i32, o as i32])
            .collect(),
        coord_index: cc.stream,
        coord: pos.coded,
        pred: pos.pred,
        tex_coord: tex.map(|t| t.coded),
        tex_coord_index: tex_bits_stream,
        color,
        normal,
        nrm,
        order,
        shared_coord: options.shared_coord.then_some(input.points.len()),
    };
    Ok((coded, report))
}

/// For each decoded vertex (copies left out), the input vertex it stands for: distinct, since
/// only copies repeat an input vertex.
fn input_vertices(num: &numbering::Numbering) -> Vec<u32> {
    let mut is_copy = vec![false; num.source_of_new.len()];
    for &(copy, _) in &num.dup {
        is_copy[copy as usize] = true;
    }
    num.source_of_new
        .iter()
        .zip(&is_copy)
        .filter(|(_, &c)| !c)
        .map(|(&v, _)| v)
        .collect()
}

/// [`input_vertices`], checked to hold every input vertex exactly once (isolated ones kept).
fn input_order(num: &numbering::Numbering, points: usize) -> Result<Vec<u32>, Refusal> {
    let position = input_vertices(num);
    let mut seen = vec![false; points];
    let bijective = position.len() == points
        && position
            .iter()
            .all(|&v| !std::mem::replace(&mut seen[v as usize], true));
    if !bijective {
        return Err(Refusal::new(
            RefusalKind::Internal,
            "the decoded vertices do not stand for the input vertices one to one",
        ));
    }
    Ok(position)
}

/// Whether the connectivity stage must list per-corner correspondences: the report and every
/// per-corner array (texCoordIndex, colors, normals) need them.
fn needs_corner_correspondences(input: &MeshInput, want_report: bool) -> bool {
    want_report
        || !input.tex_coord_index.is_empty()
        || input.color.is_some()
        || input.normal.is_some()
}

/// The input faces of `coordIndex`, when a per-corner index array must be laid over them;
/// otherwise empty.
fn input_face_runs_if_needed(input: &MeshInput) -> Vec<prepare::Run> {
    let needs_runs = !input.tex_coord_index.is_empty()
        || [&input.color, &input.normal].iter().any(|a| {
            a.as_ref()
                .is_some_and(|a| a.per_vertex && !a.index.is_empty())
        });
    if needs_runs {
        face_runs(&input.coord_index)
    } else {
        Vec::new()
    }
}

/// Per-vertex texture coordinates (§5 without texCoordIndex), in the new vertex order.
fn per_vertex_tex_coords(
    tc: &[[f32; 2]],
    num: &numbering::Numbering,
) -> Result<Vec<[f32; 2]>, Refusal> {
    let need = num.source_points_needed();
    if tc.len() < need {
        return Err(Refusal::new(
            RefusalKind::TooFewValues,
            format!("the TextureCoordinate node has {} points but per-vertex texture coordinates need {need}", tc.len()),
        ));
    }
    Ok(num.source_of_new.iter().map(|&v| tc[v as usize]).collect())
}

/// Texture coordinates with a texCoordIndex (§5): the vertex and corner bits of the seams and
/// the texture coordinates in the order the bits hand them out.
fn tex_coords_with_seams(
    tc: &[[f32; 2]],
    input: &MeshInput,
    options: &MeshOptions,
    coord_runs: &[prepare::Run],
    cc: &ConnectivityCode,
) -> Result<(Vec<i32>, Vec<[f32; 2]>), Refusal> {
    let adj = rings::Adjacency::build(&cc.conn, true).map_err(internal)?;
    let aligned = attributes::align_to_coord_index(
        coord_runs,
        input.coord_index.len(),
        &input.tex_coord_index,
        "texCoordIndex",
    )?;
    let canon = canonical_tex_coords(tc, options.merge_equal_uv);
    let mut corner_tex = Vec::with_capacity(cc.conn.face_verts.len());
    for &h in &cc.numbering.corner_he {
        let pos = cc.prepared.corner_source[h as usize] as usize;
        let t = aligned[pos];
        if t < 0 || t as usize >= tc.len() {
            return Err(Refusal::new(
                RefusalKind::BadIndex,
                format!("texCoordIndex entry {t} for coordIndex[{pos}] is not an index into the {} texture coordinates", tc.len()),
            ));
        }
        corner_tex.push(canon[t as usize]);
    }
    let twins = adj.twins();
    let rg = rings::rings(&adj, &twins).map_err(internal)?;
    let (bits, order) = texmap::encode_bits(&rg, &corner_tex);
    Ok((bits, order.iter().map(|&t| tc[t as usize]).collect()))
}

/// For each texture coordinate, the one that stands for it: itself, or with `merge_equal_uv`
/// the first with bit-identical (u, v).
fn canonical_tex_coords(tc: &[[f32; 2]], merge_equal_uv: bool) -> Vec<u32> {
    let mut canon: Vec<u32> = (0..tc.len() as u32).collect();
    if merge_equal_uv {
        let mut first = std::collections::HashMap::new();
        for (i, uv) in tc.iter().enumerate() {
            let key = (uv[0].to_bits(), uv[1].to_bits());
            canon[i] = *first.entry(key).or_insert(i as u32);
        }
    }
    canon
}

/// Positions (§6), in the new vertex order, with the predictor `options` ask for.
fn encode_positions(
    positions: &[[f32; 3]],
    options: &MeshOptions,
    cc: &ConnectivityCode,
) -> Result<PointsOut<3>, Refusal> {
    let edges =
        (options.predictor != PredictorChoice::Delta).then(|| edges::OutEdges::build(&cc.conn));
    let par = edges.as_ref().map(|e| Parallelogram {
        edges: e,
        connected: cc.numbering.connected,
    });
    let choose = |q: &[[i32; 3]]| choose_position_predictor(q, options.predictor, par.as_ref());
    encode_points(positions, options.positions, &choose, "position")
}

/// `(pred, residuals)` of the grid coordinates `q` for `choice`; `par` is given unless the
/// choice is delta.
fn choose_position_predictor(
    q: &[[i32; 3]],
    choice: PredictorChoice,
    par: Option<&Parallelogram>,
) -> Option<(i32, Vec<[i32; 3]>)> {
    let par = || par.expect("edge table built for parallelogram");
    match choice {
        PredictorChoice::Delta => predict::residuals(q, &Delta).map(|r| (0, r)),
        PredictorChoice::Parallelogram => predict::residuals(q, par()).map(|r| (1, r)),
        // The lower residual entropy wins, delta on a tie.
        PredictorChoice::Auto => match predict::delta_and_parallelogram(q, par()) {
            predict::BothCosts {
                delta: Some(dc),
                parallelogram: Some((pc, r)),
            } if pc < dc => Some((1, r)),
            predict::BothCosts { delta: Some(_), .. } => {
                predict::residuals(q, &Delta).map(|r| (0, r))
            }
            predict::BothCosts {
                delta: None,
                parallelogram,
            } => parallelogram.map(|(_, r)| (1, r)),
        },
    }
}

/// A Color or Normal node as the coded node stores it (§8.3).
fn encode_attribute(
    a: &Option<Attribute>,
    name: &str,
    input: &MeshInput,
    coord_runs: &[prepare::Run],
    cc: &ConnectivityCode,
) -> Result<Option<Attribute>, Refusal> {
    a.as_ref()
        .map(|a| {
            attributes::encode(
                a,
                name,
                &input.coord_index,
                coord_runs,
                &cc.prepared,
                &cc.numbering,
                &cc.conn,
            )
        })
        .transpose()
}

/// An index with one entry per face (per face, or per corner and constant on each face after
/// [`collapse_face_constant_indices`]) whose entries are nearly all different (as many
/// distinct values as 4/5 of the faces, so each is used about once): the values it points at,
/// one per face in decoded face order, and no index. The faces look the same;
/// the index, which the new face order scrambles, is gone, and neighbouring faces' values sit
/// side by side (docs/coded-format.md §11.8). A palette that many faces share keeps its index.
fn values_per_face(a: &mut Attribute, faces: usize) {
    if faces == 0 || a.index.len() != faces {
        return;
    }
    let mut used = vec![false; a.values.len()];
    for &i in &a.index {
        if let Some(u) = usize::try_from(i).ok().and_then(|i| used.get_mut(i)) {
            *u = true;
        }
    }
    if 5 * used.iter().filter(|&&u| u).count() < 4 * faces {
        return;
    }
    let Some(values) = a
        .index
        .iter()
        .map(|&i| {
            usize::try_from(i)
                .ok()
                .and_then(|i| a.values.get(i).copied())
        })
        .collect::<Option<Vec<_>>>()
    else {
        return;
    };
    a.values = values;
    a.index.clear();
    a.per_vertex = false;
}

/// Format version 2: stores each per-corner index that is constant on every face once per
/// face; whether any was.
fn collapse_face_constant_indices(attributes: [&mut Option<Attribute>; 2]) -> bool {
    let mut collapsed = false;
    for a in attributes
        .into_iter()
        .flatten()
        .filter(|a| a.per_vertex && !a.index.is_empty())
    {
        if let Some(per_face) = normals::collapse_constant_faces(&a.index) {
            a.index = per_face;
            collapsed = true;
        }
    }
    collapsed
}

/// Format version 2: replaces the normals by their integer vectors on the grid of `scale`;
/// the largest angle, in degrees, by which that turns one.
fn put_normals_on_grid(a: &mut Attribute, scale: i32) -> f64 {
    let grid = normals::quantize(&a.values, scale);
    let error = normals::max_angle_degrees(&a.values, &normals::dequantize(&grid));
    a.values = grid.iter().map(|q| q.map(|x| x as f32)).collect();
    error
}

fn encode_report(
    cc: &ConnectivityCode,
    pos: &PointsOut<3>,
    tex: Option<&PointsOut<2>>,
    normal_error: f64,
) -> EncodeReport {
    EncodeReport {
        vertex_source: cc.numbering.source_of_new.clone(),
        face_source: cc.face_source(),
        corner_source: cc.corner_source(),
        connected_vertices: cc.numbering.connected,
        components: cc.ff.components,
        labels: LabelCounts::of_stream(&cc.stream),
        stats: cc.prepared.stats.clone(),
        position_bits: pos.bits,
        tex_bits: tex.and_then(|t| t.bits),
        position_error: pos.error,
        tex_error: tex.map_or(0.0, |t| t.error),
        position_lossless_fallback: pos.fallback,
        tex_lossless_fallback: tex.is_some_and(|t| t.fallback),
        normal_error,
    }
}

fn decode_points<const D: usize, P: Predictor<D>>(
    c: &CodedPoints<D>,
    n: usize,
    pred: &P,
    field: &'static str,
) -> Result<Vec<[f32; D]>, DecodeError> {
    if c.len() != n {
        return Err(DecodeError::whole(
            field,
            format!("holds {} points, expected {n}", c.len()),
        ));
    }
    match c {
        CodedPoints::Raw(v) => Ok(v.clone()),
        CodedPoints::Grid {
            grid,
            residuals,
            anchor,
        } => {
            if let Grid::Step(s) = grid {
                if !(s.is_finite() && *s > 0.0) {
                    return Err(DecodeError::whole(
                        field,
                        format!("the step {s} is not a positive number"),
                    ));
                }
            }
            if let Grid::Decimal(d) = grid {
                if !(1..=9).contains(d) {
                    return Err(DecodeError::whole(
                        field,
                        format!("decimal grid 10^-{d} is not supported"),
                    ));
                }
            }
            if anchor.iter().any(|x| !x.is_finite()) {
                return Err(DecodeError::at(field, n - 1, "the anchor is not finite"));
            }
            let q = predict::reconstruct(residuals, pred, field)?;
            let mut out = Vec::with_capacity(q.len());
            for (i, qq) in q.into_iter().enumerate() {
                let x = quantize::from_grid(qq, *anchor, *grid);
                if x.iter().any(|v| !v.is_finite()) {
                    return Err(DecodeError::at(field, i, "the decoded value overflows f32"));
                }
                out.push(x);
            }
            Ok(out)
        }
    }
}

/// Decodes a coded mesh and applies `dup`.
pub fn decode_mesh(c: &CodedMesh) -> Result<DecodedMesh, DecodeError> {
    decode_mesh_with(c, true)
}

/// Decodes a coded mesh; with `apply_dup` false the copy vertices stay in the output.
pub fn decode_mesh_with(c: &CodedMesh, apply_dup: bool) -> Result<DecodedMesh, DecodeError> {
    check_version_and_normal_grid(c)?;
    let conn = decode_connectivity(&c.coord_index)?;
    let n = point_count(c, &conn)?;
    if c.shared_coord.is_some() {
        check_shared_coord(c)?;
    }
    let has_bits = !c.tex_coord_index.is_empty();
    check_tex_bits_and_predictor(c, has_bits)?;
    let adj = if has_bits {
        Some(rings::Adjacency::build(&conn, true)?)
    } else {
        None
    };
    let points = match c.shared_coord {
        Some(_) => Vec::new(),
        None => decode_positions(c, n, &conn)?,
    };
    let TexCoords {
        values: tex_coords,
        corner_tex,
    } = decode_tex_coords(c, n, &conn, adj.as_ref())?;
    let (color, normal) = decode_attributes(c, n, &conn)?;
    let is_copy = copy_flags(&c.dup, n)?;

    // dup (§8.3) maps copies to their originals; without copies to drop, vertex ids and
    // per-vertex arrays stay as they are.
    let apply = apply_dup && !c.dup.is_empty();
    let remap = if apply {
        vertex_ids_without_copies(&c.dup, &is_copy)
    } else {
        Vec::new()
    };
    let (coord_index, tex_coord_index) =
        face_indices(&conn, &remap, has_bits.then_some(&corner_tex[..]));
    let drop_copies = |vals: &[[f32; 3]]| without_copies(vals, &is_copy);
    let tex_coords = match tex_coords {
        Some(t) if !has_bits && apply => Some(without_copies(&t, &is_copy)),
        other => other,
    };
    let points = if apply { drop_copies(&points) } else { points };
    let per_vertex_without_copies = |a: Option<Attribute>| {
        a.map(|a| {
            if apply && a.per_vertex && a.index.is_empty() {
                Attribute {
                    values: drop_copies(&a.values),
                    index: Vec::new(),
                    per_vertex: true,
                }
            } else {
                a
            }
        })
    };
    let decoded = DecodedMesh {
        points,
        coord_index,
        tex_coords,
        tex_coord_index,
        color: per_vertex_without_copies(color),
        normal: per_vertex_without_copies(normal),
    };
    // `order` numbers the vertices that remain once the copies are gone.
    if apply_dup && !c.order.is_empty() {
        let position = match c.shared_coord {
            Some(bound) => vertex_order::indices(&c.order, m_after_dup(n, &c.dup), bound)?,
            None => vertex_order::positions(&c.order, decoded.points.len())?,
        };
        Ok(in_input_order(decoded, &position))
    } else {
        Ok(decoded)
    }
}

/// Moves every vertex, and every per-vertex array without an index, to the position `order`
/// gives it (§7.1).
fn in_input_order(d: DecodedMesh, position: &[u32]) -> DecodedMesh {
    let per_vertex = |a: Option<Attribute>| {
        a.map(|a| {
            if a.per_vertex && a.index.is_empty() {
                Attribute {
                    values: vertex_order::permuted(&a.values, position),
                    ..a
                }
            } else {
                a
            }
        })
    };
    DecodedMesh {
        points: vertex_order::permuted(&d.points, position),
        coord_index: d
            .coord_index
            .iter()
            .map(|&v| {
                if v < 0 {
                    v
                } else {
                    position[v as usize] as i32
                }
            })
            .collect(),
        tex_coords: match d.tex_coords {
            Some(t) if d.tex_coord_index.is_empty() => Some(vertex_order::permuted(&t, position)),
            other => other,
        },
        tex_coord_index: d.tex_coord_index,
        color: per_vertex(d.color),
        normal: per_vertex(d.normal),
    }
}

/// The number of vertices left once the copies of `dup` (already checked) are gone.
fn m_after_dup(n: usize, dup: &[i32]) -> usize {
    n - dup.len() / 2
}

/// A node whose Coordinate is passed through (§7.3) codes no points, maps its vertices with
/// `order`, and has no per-vertex values without an index: they would be in the other
/// node's index space, where the coded node has no values for the indices it does not use.
fn check_shared_coord(c: &CodedMesh) -> Result<(), DecodeError> {
    if !c.coord.is_empty() {
        return Err(DecodeError::whole(
            "coord.point",
            "a plain coord holds no coded points",
        ));
    }
    if c.order.is_empty() {
        return Err(DecodeError::whole(
            "order",
            "a plain coord needs the vertex map (order)",
        ));
    }
    let per_vertex = |a: &Option<Attribute>| {
        a.as_ref()
            .is_some_and(|a| a.per_vertex && a.index.is_empty())
    };
    for (field, unindexed) in [
        (
            "texCoord",
            c.tex_coord.is_some() && c.tex_coord_index.is_empty(),
        ),
        ("color", per_vertex(&c.color)),
        ("normal", per_vertex(&c.normal)),
    ] {
        if unindexed {
            return Err(DecodeError::whole(
                field,
                "per-vertex values without an index must be plain with a plain coord",
            ));
        }
    }
    Ok(())
}

fn check_version_and_normal_grid(c: &CodedMesh) -> Result<(), DecodeError> {
    // Version 3 has the symbols of version 2 (its streams are unpacked by `v3::from_version_3`).
    if !(1..=3).contains(&c.version) {
        return Err(DecodeError::whole(
            "version",
            format!("version {} is not supported (only 1, 2 and 3)", c.version),
        ));
    }
    if !c.order.is_empty() && c.version < 2 {
        return Err(DecodeError::whole(
            "order",
            "a vertex order needs version 2",
        ));
    }
    if c.nrm != 0 && c.version < 2 {
        return Err(DecodeError::whole(
            "nrm",
            "normals on a grid need version 2",
        ));
    }
    if c.nrm < 0 || c.nrm > normals::MAX_SCALE {
        return Err(DecodeError::whole(
            "nrm",
            format!(
                "{} is not a grid scale (1 to {})",
                c.nrm,
                normals::MAX_SCALE
            ),
        ));
    }
    Ok(())
}

/// The number of points N: the connectivity's vertices and `iso` isolated ones, which
/// `coord.point` must hold.
fn point_count(c: &CodedMesh, conn: &Connectivity) -> Result<usize, DecodeError> {
    if c.iso < 0 {
        return Err(DecodeError::whole("iso", format!("{} is negative", c.iso)));
    }
    let vc = conn.vertex_count as usize;
    let n = vc + c.iso as usize;
    if c.coord.len() != n && c.shared_coord.is_none() {
        return Err(DecodeError::whole(
            "coord.point",
            format!(
                "holds {} points, but the connectivity has {vc} vertices and iso is {}",
                c.coord.len(),
                c.iso
            ),
        ));
    }
    Ok(n)
}

fn check_tex_bits_and_predictor(c: &CodedMesh, has_bits: bool) -> Result<(), DecodeError> {
    if has_bits && c.tex_coord.is_none() {
        return Err(DecodeError::whole(
            "texCoordIndex",
            "bits are given but there is no texCoord",
        ));
    }
    if !(c.pred == 0 || c.pred == 1) {
        return Err(DecodeError::whole(
            "pred",
            format!("{} is not a known predictor (0 or 1)", c.pred),
        ));
    }
    Ok(())
}

fn decode_positions(
    c: &CodedMesh,
    n: usize,
    conn: &Connectivity,
) -> Result<Vec<[f32; 3]>, DecodeError> {
    if c.pred == 1 && matches!(c.coord, CodedPoints::Grid { .. }) {
        let edges = edges::OutEdges::build(conn);
        let par = Parallelogram {
            edges: &edges,
            connected: conn.vertex_count,
        };
        decode_points(&c.coord, n, &par, "coord.point")
    } else {
        decode_points(&c.coord, n, &Delta, "coord.point")
    }
}

/// Decoded texture coordinates.
struct TexCoords {
    values: Option<Vec<[f32; 2]>>,
    /// With texture bits: each decoded corner's texture coordinate (otherwise empty).
    corner_tex: Vec<u32>,
}

/// The texture coordinates, through the texture bits when `adj` is given.
fn decode_tex_coords(
    c: &CodedMesh,
    n: usize,
    conn: &Connectivity,
    adj: Option<&rings::Adjacency>,
) -> Result<TexCoords, DecodeError> {
    let Some(tc) = &c.tex_coord else {
        return Ok(TexCoords {
            values: None,
            corner_tex: Vec::new(),
        });
    };
    match adj {
        Some(adj) => {
            let twins = adj.twins();
            let rg = rings::rings(adj, &twins)?;
            let (corner_tex, t) =
                texmap::decode_bits(&rg, &c.tex_coord_index, conn.face_verts.len())?;
            let values = decode_points(tc, t as usize, &Delta, "texCoord.point")?;
            Ok(TexCoords {
                values: Some(values),
                corner_tex,
            })
        }
        None => Ok(TexCoords {
            values: Some(decode_points(tc, n, &Delta, "texCoord.point")?),
            corner_tex: Vec::new(),
        }),
    }
}

/// Colors and normals, checked, with version 2's per-face indices given back per corner and
/// grid normals made unit length.
fn decode_attributes(
    c: &CodedMesh,
    n: usize,
    conn: &Connectivity,
) -> Result<(Option<Attribute>, Option<Attribute>), DecodeError> {
    let color = c
        .color
        .as_ref()
        .map(|a| attributes::expand_face_constant(a, c.version, conn));
    let mut normal = c
        .normal
        .as_ref()
        .map(|a| attributes::expand_face_constant(a, c.version, conn));
    if let Some(a) = &color {
        attributes::check(a, "color", n, conn, c.version)?;
    }
    if let Some(a) = &mut normal {
        attributes::check(a, "normal", n, conn, c.version)?;
        if c.nrm > 0 {
            a.values = attributes::normals_off_grid(&a.values, c.nrm)?;
        }
    }
    Ok((color, normal))
}

/// Validates the `copy original` pairs of `dup` (§8.3) and flags the copies (all `false`, or
/// empty without pairs, where nothing is a copy).
fn copy_flags(dup: &[i32], n: usize) -> Result<Vec<bool>, DecodeError> {
    if !dup.len().is_multiple_of(2) {
        return Err(DecodeError::whole("dup", "has an odd number of entries"));
    }
    let mut is_copy = if dup.is_empty() {
        Vec::new()
    } else {
        vec![false; n]
    };
    for (k, pair) in dup.chunks(2).enumerate() {
        for (j, &v) in pair.iter().enumerate() {
            if v < 0 || v as usize >= n {
                return Err(DecodeError::at(
                    "dup",
                    2 * k + j,
                    format!("{v} is not a vertex id (there are {n})"),
                ));
            }
        }
        if pair[0] == pair[1] {
            return Err(DecodeError::at(
                "dup",
                2 * k,
                "a vertex is listed as its own copy",
            ));
        }
        if is_copy[pair[0] as usize] {
            return Err(DecodeError::at(
                "dup",
                2 * k,
                format!("vertex {} is listed as a copy twice", pair[0]),
            ));
        }
        is_copy[pair[0] as usize] = true;
    }
    for (k, pair) in dup.chunks(2).enumerate() {
        if is_copy[pair[1] as usize] {
            return Err(DecodeError::at(
                "dup",
                2 * k + 1,
                format!("the original {} is itself a copy", pair[1]),
            ));
        }
    }
    Ok(is_copy)
}

/// Vertex id → its id once the copies are dropped (a copy gets its original's).
fn vertex_ids_without_copies(dup: &[i32], is_copy: &[bool]) -> Vec<u32> {
    let mut remap: Vec<u32> = (0..is_copy.len() as u32).collect();
    let mut next = 0u32;
    for (v, &copy) in is_copy.iter().enumerate() {
        if !copy {
            remap[v] = next;
            next += 1;
        }
    }
    for pair in dup.chunks(2) {
        remap[pair[0] as usize] = remap[pair[1] as usize];
    }
    remap
}

/// `coordIndex` with `-1` after every face, its vertex ids through `remap` unless that is
/// empty; and `texCoordIndex` likewise from the corners' texture coordinates, if given.
fn face_indices(
    conn: &Connectivity,
    remap: &[u32],
    corner_tex: Option<&[u32]>,
) -> (Vec<i32>, Vec<i32>) {
    let mut coord_index = Vec::with_capacity(conn.face_verts.len() + conn.num_faces());
    let mut tex_coord_index = Vec::new();
    for w in conn.face_start.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        let face = &conn.face_verts[s..e];
        if remap.is_empty() {
            coord_index.extend(face.iter().map(|&v| v as i32));
        } else {
            coord_index.extend(face.iter().map(|&v| remap[v as usize] as i32));
        }
        coord_index.push(-1);
        if let Some(corner_tex) = corner_tex {
            tex_coord_index.extend(corner_tex[s..e].iter().map(|&t| t as i32));
            tex_coord_index.push(-1);
        }
    }
    (coord_index, tex_coord_index)
}

/// The values of the vertices that are not copies.
fn without_copies<T: Copy>(values: &[T], is_copy: &[bool]) -> Vec<T> {
    values
        .iter()
        .zip(is_copy)
        .filter(|(_, &copy)| !copy)
        .map(|(x, _)| *x)
        .collect()
}

/// For experiments (the degree-duality measurement, `connectivity_compare`): the bytes of the
/// version 3 position section (residuals range coded as `v3::pack` codes them, as a stream of
/// its own, without count and anchor) of grid points `q` in the numbering of `conn`, decoded
/// from the last vertex down to 0, with delta and with multi-parallelogram prediction.
#[doc(hidden)]
pub fn experimental_position_bytes(conn: &Connectivity, q: &[[i32; 3]]) -> [usize; 2] {
    let code = |r: Option<Vec<[i32; 3]>>| {
        let mut e = crate::entropy::RangeEncoder::new();
        let mut m = crate::entropy::vectors::VectorModels::<3>::new();
        for v in r.unwrap_or_default() {
            m.encode(&mut e, v);
        }
        e.finish().len()
    };
    let edges = edges::OutEdges::build(conn);
    let par = Parallelogram {
        edges: &edges,
        connected: conn.vertex_count,
    };
    [
        code(predict::residuals(q, &Delta)),
        code(predict::residuals(q, &par)),
    ]
}
