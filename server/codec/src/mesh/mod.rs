//! Mesh coding (coding-spec §2–§6, §8; project rules in docs/coded-format.md): input
//! preparation, Face Fixer connectivity, texture mapping, quantization, prediction and
//! attribute permutation, on plain arrays.
//!
//! Entry points: [`encode_mesh`] and [`decode_mesh`]. A [`CodedMesh`] holds exactly the values
//! of the fields of a `CodedIndexedFaceSet` (§8.2); the caller turns them into text. Floats
//! that the format stores raw (anchors, steps) are kept as f32, which is what a reader gets
//! back from their shortest round-trip decimal text.

pub mod attributes;
pub mod edges;
pub mod error;
pub mod facefixer_decode;
pub mod facefixer_encode;
pub mod labels;
pub mod normals;
pub mod numbering;
pub mod predict;
pub mod prepare;
pub mod quantize;
pub mod rings;
pub mod texmap;

pub use attributes::Attribute;
pub use error::{DecodeError, Refusal, RefusalKind};
pub use facefixer_decode::{decode_connectivity, Connectivity};
pub use prepare::PrepareStats;
pub use quantize::Grid;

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

impl ConnectivityCode {
    /// The forward labels (the stream reversed).
    pub fn labels(&self) -> Vec<labels::Label> {
        labels::read_forward(&self.stream)
    }
}

/// Everything the connectivity stage produces.
pub struct ConnectivityCode {
    /// The stored stream (field `coordIndex` of the coded node).
    pub stream: Vec<i32>,
    pub prepared: prepare::Prepared,
    /// (Its `stream` is moved to the field above.)
    pub ff: facefixer_encode::FfEncoded,
    /// The decoded connectivity (what the decoder will see).
    pub conn: Connectivity,
    pub numbering: numbering::Numbering,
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
    let has_tex = input.tex_coords.is_some();
    if !has_tex && !input.tex_coord_index.is_empty() {
        return Err(Refusal::new(
            RefusalKind::IndexStructure,
            "texCoordIndex is given without a texCoord node",
        ));
    }
    let corners = want_report
        || !input.tex_coord_index.is_empty()
        || input.color.is_some()
        || input.normal.is_some();
    let cc = encode_connectivity_with(
        input.points.len(),
        &input.coord_index,
        options.keep_isolated,
        corners,
    )?;
    let (p, num, conn) = (&cc.prepared, &cc.numbering, &cc.conn);
    let n = num.source_of_new.len();
    let positions: Vec<[f32; 3]> = num
        .source_of_new
        .iter()
        .map(|&v| input.points[v as usize])
        .collect();
    let needs_runs = !input.tex_coord_index.is_empty()
        || [&input.color, &input.normal].iter().any(|a| {
            a.as_ref()
                .is_some_and(|a| a.per_vertex && !a.index.is_empty())
        });
    let coord_runs = if needs_runs {
        face_runs(&input.coord_index)
    } else {
        Vec::new()
    };

    let tex_bits = has_tex && !input.tex_coord_index.is_empty();
    let adj = if tex_bits {
        Some(rings::Adjacency::build(conn, true).map_err(internal)?)
    } else {
        None
    };
    let edges = (options.predictor != PredictorChoice::Delta).then(|| edges::OutEdges::build(conn));

    // Texture coordinates (§5).
    let mut tex_values: Option<Vec<[f32; 2]>> = None;
    let mut tex_bits_stream = Vec::new();
    if let Some(tc) = &input.tex_coords {
        if input.tex_coord_index.is_empty() {
            let need = num
                .source_of_new
                .iter()
                .map(|&v| v as usize + 1)
                .max()
                .unwrap_or(0);
            if tc.len() < need {
                return Err(Refusal::new(
                    RefusalKind::TooFewValues,
                    format!("the TextureCoordinate node has {} points but per-vertex texture coordinates need {need}", tc.len()),
                ));
            }
            tex_values = Some(num.source_of_new.iter().map(|&v| tc[v as usize]).collect());
        } else {
            let aligned = attributes::align_to_coord_index(
                &coord_runs,
                input.coord_index.len(),
                &input.tex_coord_index,
                "texCoordIndex",
            )?;
            // Optional merge of identical (u, v).
            let mut canon: Vec<u32> = (0..tc.len() as u32).collect();
            if options.merge_equal_uv {
                let mut first = std::collections::HashMap::new();
                for (i, uv) in tc.iter().enumerate() {
                    let key = (uv[0].to_bits(), uv[1].to_bits());
                    canon[i] = *first.entry(key).or_insert(i as u32);
                }
            }
            let mut corner_tex = Vec::with_capacity(conn.face_verts.len());
            for &h in &num.corner_he {
                let pos = p.corner_source[h as usize] as usize;
                let t = aligned[pos];
                if t < 0 || t as usize >= tc.len() {
                    return Err(Refusal::new(
                        RefusalKind::BadIndex,
                        format!("texCoordIndex entry {t} for coordIndex[{pos}] is not an index into the {} texture coordinates", tc.len()),
                    ));
                }
                corner_tex.push(canon[t as usize]);
            }
            let adj = adj.as_ref().expect("adjacency built for texture bits");
            let twins = adj.twins();
            let rg = rings::rings(adj, &twins).map_err(internal)?;
            let (bits, order) = texmap::encode_bits(&rg, &corner_tex);
            tex_bits_stream = bits;
            tex_values = Some(order.iter().map(|&t| tc[t as usize]).collect());
        }
    }

    // Positions (§6).
    let par = edges.as_ref().map(|e| Parallelogram {
        edges: e,
        connected: num.connected,
    });
    let choose_pos = |q: &[[i32; 3]]| -> Option<(i32, Vec<[i32; 3]>)> {
        let par = || par.as_ref().expect("edge table built for parallelogram");
        match options.predictor {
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
    };
    let choose_delta2 = |q: &[[i32; 2]]| predict::residuals(q, &Delta).map(|r| (0, r));
    let pos = encode_points(&positions, options.positions, &choose_pos, "position")?;
    let tex = match &tex_values {
        Some(t) => Some(encode_points(
            t,
            options.tex_coords,
            &choose_delta2,
            "texture coordinate",
        )?),
        None => None,
    };

    let mut color = match &input.color {
        Some(a) => Some(attributes::encode(
            a,
            "color",
            &input.coord_index,
            &coord_runs,
            p,
            num,
            conn,
        )?),
        None => None,
    };
    let mut normal = match &input.normal {
        Some(a) => Some(attributes::encode(
            a,
            "normal",
            &input.coord_index,
            &coord_runs,
            p,
            num,
            conn,
        )?),
        None => None,
    };
    let mut version = 1;
    if options.face_constant_indices {
        for a in [&mut color, &mut normal]
            .into_iter()
            .flatten()
            .filter(|a| a.per_vertex && !a.index.is_empty())
        {
            if let Some(per_face) = normals::collapse_constant_faces(&a.index) {
                a.index = per_face;
                version = 2;
            }
        }
    }
    let mut normal_error = 0.0;
    let mut nrm = 0;
    if let Some(a) = normal
        .as_mut()
        .filter(|a| options.normal_scale > 0 && !a.values.is_empty())
    {
        let grid = normals::quantize(&a.values, options.normal_scale);
        normal_error = normals::max_angle_degrees(&a.values, &normals::dequantize(&grid));
        a.values = grid.iter().map(|q| q.map(|x| x as f32)).collect();
        nrm = options.normal_scale;
        version = 2;
    }

    let mut dup = Vec::with_capacity(num.dup.len() * 2);
    for &(c, o) in &num.dup {
        dup.push(c as i32);
        dup.push(o as i32);
    }
    let report = want_report.then(|| EncodeReport {
        vertex_source: num.source_of_new.clone(),
        face_source: num
            .face_internal
            .iter()
            .map(|&f| p.face_source[f as usize])
            .collect(),
        corner_source: num
            .corner_he
            .iter()
            .map(|&h| p.corner_source[h as usize])
            .collect(),
        connected_vertices: num.connected,
        components: cc.ff.components,
        labels: LabelCounts::of_stream(&cc.stream),
        stats: p.stats.clone(),
        position_bits: pos.bits,
        tex_bits: tex.as_ref().and_then(|t| t.bits),
        position_error: pos.error,
        tex_error: tex.as_ref().map_or(0.0, |t| t.error),
        position_lossless_fallback: pos.fallback,
        tex_lossless_fallback: tex.as_ref().is_some_and(|t| t.fallback),
        normal_error,
    });
    let coded = CodedMesh {
        version,
        coord_index: cc.stream,
        coord: pos.coded,
        pred: pos.pred,
        tex_coord: tex.map(|t| t.coded),
        tex_coord_index: tex_bits_stream,
        iso: (n - num.connected as usize) as i32,
        dup,
        color,
        normal,
        nrm,
    };
    Ok((coded, report))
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
    if !(c.version == 1 || c.version == 2) {
        return Err(DecodeError::whole(
            "version",
            format!("version {} is not supported (only 1 and 2)", c.version),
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
    let conn = decode_connectivity(&c.coord_index)?;
    if c.iso < 0 {
        return Err(DecodeError::whole("iso", format!("{} is negative", c.iso)));
    }
    let vc = conn.vertex_count as usize;
    let n = vc + c.iso as usize;
    if c.coord.len() != n {
        return Err(DecodeError::whole(
            "coord.point",
            format!(
                "holds {} points, but the connectivity has {vc} vertices and iso is {}",
                c.coord.len(),
                c.iso
            ),
        ));
    }
    let has_bits = !c.tex_coord_index.is_empty();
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
    let adj = if has_bits {
        Some(rings::Adjacency::build(&conn, true)?)
    } else {
        None
    };

    let points = if c.pred == 1 && matches!(c.coord, CodedPoints::Grid { .. }) {
        let edges = edges::OutEdges::build(&conn);
        let par = Parallelogram {
            edges: &edges,
            connected: conn.vertex_count,
        };
        decode_points(&c.coord, n, &par, "coord.point")?
    } else {
        decode_points(&c.coord, n, &Delta, "coord.point")?
    };

    let mut tex_coords = None;
    let mut corner_t: Vec<u32> = Vec::new();
    if let Some(tc) = &c.tex_coord {
        if has_bits {
            let adj = adj.as_ref().unwrap();
            let twins = adj.twins();
            let rg = rings::rings(adj, &twins)?;
            let (ct, t) = texmap::decode_bits(&rg, &c.tex_coord_index, conn.face_verts.len())?;
            corner_t = ct;
            tex_coords = Some(decode_points(tc, t as usize, &Delta, "texCoord.point")?);
        } else {
            tex_coords = Some(decode_points(tc, n, &Delta, "texCoord.point")?);
        }
    }
    let color = c
        .color
        .as_ref()
        .map(|a| attributes::expand_face_constant(a, c.version, &conn));
    let mut normal = c
        .normal
        .as_ref()
        .map(|a| attributes::expand_face_constant(a, c.version, &conn));
    if let Some(a) = &color {
        attributes::check(a, "color", n, &conn, c.version)?;
    }
    if let Some(a) = &mut normal {
        attributes::check(a, "normal", n, &conn, c.version)?;
        if c.nrm > 0 {
            a.values = attributes::normals_off_grid(&a.values, c.nrm)?;
        }
    }

    // dup (§8.3): validate, then map copies to their originals.
    if !c.dup.len().is_multiple_of(2) {
        return Err(DecodeError::whole("dup", "has an odd number of entries"));
    }
    // (Without dup pairs nothing is a copy; the flags are not needed.)
    let mut is_copy = if c.dup.is_empty() {
        Vec::new()
    } else {
        vec![false; n]
    };
    for (k, pair) in c.dup.chunks(2).enumerate() {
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
    for (k, pair) in c.dup.chunks(2).enumerate() {
        if is_copy[pair[1] as usize] {
            return Err(DecodeError::at(
                "dup",
                2 * k + 1,
                format!("the original {} is itself a copy", pair[1]),
            ));
        }
    }
    let apply = apply_dup && !c.dup.is_empty();
    // Without copies to drop, vertex ids and per-vertex arrays stay as they are.
    let mut remap: Vec<u32> = Vec::new();
    if apply {
        remap = (0..n as u32).collect();
        let mut next = 0u32;
        for v in 0..n {
            if !is_copy[v] {
                remap[v] = next;
                next += 1;
            }
        }
        for pair in c.dup.chunks(2) {
            remap[pair[0] as usize] = remap[pair[1] as usize];
        }
    }
    let keep = |v: usize| !apply || !is_copy[v];
    let filter3 = |vals: &[[f32; 3]]| -> Vec<[f32; 3]> {
        vals.iter()
            .enumerate()
            .filter(|(i, _)| keep(*i))
            .map(|(_, x)| *x)
            .collect()
    };

    let mut coord_index = Vec::with_capacity(conn.face_verts.len() + conn.num_faces());
    let mut tex_coord_index = Vec::new();
    for w in conn.face_start.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        let face = &conn.face_verts[s..e];
        if apply {
            coord_index.extend(face.iter().map(|&v| remap[v as usize] as i32));
        } else {
            coord_index.extend(face.iter().map(|&v| v as i32));
        }
        coord_index.push(-1);
        if has_bits {
            tex_coord_index.extend(corner_t[s..e].iter().map(|&t| t as i32));
            tex_coord_index.push(-1);
        }
    }
    let tex_coords = match tex_coords {
        Some(t) if !has_bits && apply => Some(
            t.iter()
                .enumerate()
                .filter(|(i, _)| keep(*i))
                .map(|(_, x)| *x)
                .collect(),
        ),
        other => other,
    };
    let points = if apply { filter3(&points) } else { points };
    let fix_attr = |a: &Option<Attribute>| {
        a.as_ref().map(|a| {
            if a.per_vertex && a.index.is_empty() {
                Attribute {
                    values: filter3(&a.values),
                    index: Vec::new(),
                    per_vertex: true,
                }
            } else {
                a.clone()
            }
        })
    };
    Ok(DecodedMesh {
        points,
        coord_index,
        tex_coords,
        tex_coord_index,
        color: fix_attr(&color),
        normal: fix_attr(&normal),
    })
}
