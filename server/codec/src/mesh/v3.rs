//! Format version 3 (docs/coded-format.md §14): the integer streams of a coded mesh (labels,
//! position and texture residuals, texture bits, grid normals) range-coded with adaptive
//! contexts into one base64 text, the node's `data` field. The symbols are those of versions
//! 1 and 2; only their transport changes, so everything after [`unpack`] is the version 2
//! decoder.

use super::error::DecodeError;
use super::labels::{Label, LabelReader};
use super::{CodedMesh, CodedPoints};
use crate::entropy::counts::SectionCounts;
use crate::entropy::integers::UnsignedModel;
use crate::entropy::vectors::VectorModels;
use crate::entropy::{base64, Bit, RangeDecoder, RangeEncoder, StreamError};

/// The integer streams that version 3 moves into `data`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Symbols {
    /// The stored label stream (`coordIndex` of versions 1 and 2).
    pub labels: Vec<i32>,
    /// The position residuals r_0 … r_{P−2} (without the anchor).
    pub positions: Vec<[i32; 3]>,
    /// The texture coordinate residuals.
    pub tex: Vec<[i32; 2]>,
    /// The vertex and corner bits (`texCoordIndex` of versions 1 and 2).
    pub tex_bits: Vec<i32>,
    /// The integer normal vectors of the `nrm` grid.
    pub normals: Vec<[i32; 3]>,
}

/// Residuals are integers within ±2^24 (§2.2).
const MAX_RESIDUAL: u32 = 1 << 24;
/// Grid normals are within ±(2^20 + 1), so their differences within twice that.
const MAX_NORMAL_DELTA: u32 = 1 << 22;

/// Label classes, the order of the binary decisions of §14.4.
const R: usize = 0;
const F: usize = 1;
const L: usize = 2;
const E: usize = 3;
const S: usize = 4;
const H: usize = 5;
const M: usize = 6;
const CLASSES: usize = 7;

fn class(l: Label) -> usize {
    match l {
        Label::R => R,
        Label::F(_) => F,
        Label::L => L,
        Label::E => E,
        Label::S => S,
        Label::H(_) => H,
        Label::M { .. } => M,
    }
}

/// The contexts of the label stream.
struct LabelModels {
    /// [class before the previous][previous class][decision].
    tree: Vec<[Bit; 6]>,
    /// n − 3 of a face, by the size of the previous face (3, 4, more).
    face: [UnsignedModel; 3],
    hole: UnsignedModel,
    /// i, k, l of an M.
    merge: [UnsignedModel; 3],
    before: usize,
    previous: usize,
    previous_face: usize,
}

impl LabelModels {
    fn new() -> Self {
        LabelModels {
            tree: vec![[Bit::default(); 6]; CLASSES * CLASSES],
            face: Default::default(),
            hole: UnsignedModel::default(),
            merge: Default::default(),
            before: E,
            previous: E,
            previous_face: 0,
        }
    }
    fn tree(&mut self) -> &mut [Bit; 6] {
        &mut self.tree[self.before * CLASSES + self.previous]
    }
    fn advance(&mut self, c: usize) {
        self.before = self.previous;
        self.previous = c;
    }

    fn encode(&mut self, e: &mut RangeEncoder, l: Label) {
        let c = class(l);
        let t = self.tree();
        // Decision j: "the class is not the j-th of R F L E S"; the last one: M rather than H.
        for (j, &k) in [R, F, L, E, S].iter().enumerate() {
            e.bit(&mut t[j], c != k);
            if c == k {
                break;
            }
        }
        if c == H || c == M {
            e.bit(&mut t[5], c == M);
        }
        match l {
            Label::F(n) => {
                self.face[self.previous_face].encode(e, n - 3);
                self.previous_face = (n as usize - 3).min(2);
            }
            Label::H(n) => self.hole.encode(e, n - 3),
            Label::M { depth, offset, len } => {
                self.merge[0].encode(e, depth);
                self.merge[1].encode(e, offset);
                self.merge[2].encode(e, len);
            }
            _ => {}
        }
        self.advance(c);
    }

    fn decode(&mut self, d: &mut RangeDecoder<'_>, out: &mut Vec<i32>) -> Result<(), StreamError> {
        let t = self.tree();
        let mut c = H;
        for (j, &k) in [R, F, L, E, S].iter().enumerate() {
            if !d.bit(&mut t[j]) {
                c = k;
                break;
            }
        }
        if c == H && d.bit(&mut t[5]) {
            c = M;
        }
        // Face and hole sizes are int32 tokens (§4.1).
        let max_size = i32::MAX as u32 - 3;
        match c {
            R => out.push(1),
            L => out.push(-1),
            E => out.push(2),
            S => out.push(0),
            F => {
                let n = self.face[self.previous_face].decode(d, max_size)?;
                self.previous_face = (n as usize).min(2);
                out.push(n as i32 + 3);
            }
            H => out.push(-(self.hole.decode(d, max_size)? as i32 + 3)),
            _ => {
                out.push(-2);
                for m in &mut self.merge {
                    out.push(m.decode(d, i32::MAX as u32)? as i32);
                }
            }
        }
        self.advance(c);
        Ok(())
    }
}

/// The text of `data` for these streams.
pub fn pack(s: &Symbols) -> String {
    let mut e = RangeEncoder::new();
    let mut counts: [UnsignedModel; 5] = Default::default();
    encode_labels(&mut e, &mut counts[0], &s.labels);
    counts[1].encode(&mut e, s.positions.len() as u32);
    let mut pm = VectorModels::<3>::new();
    for &r in &s.positions {
        pm.encode(&mut e, r);
    }
    counts[2].encode(&mut e, s.tex.len() as u32);
    let mut tm = VectorModels::<2>::new();
    for &r in &s.tex {
        tm.encode(&mut e, r);
    }
    counts[3].encode(&mut e, s.tex_bits.len() as u32);
    let mut bits = [Bit::default(); 4];
    let mut last = 0usize;
    for &b in &s.tex_bits {
        let b = b != 0;
        e.bit(&mut bits[last], b);
        last = (last << 1 | b as usize) & 3;
    }
    counts[4].encode(&mut e, s.normals.len() as u32);
    let mut nm = VectorModels::<3>::new();
    let mut before = [0i32; 3];
    for &n in &s.normals {
        nm.encode(&mut e, std::array::from_fn(|c| n[c] - before[c]));
        before = n;
    }
    base64::encode(&e.finish())
}

/// The label section alone (its count and the labels), range coded as [`pack`] codes it, as
/// a stream of its own: what Face Fixer's connectivity costs in version 3 before base64.
pub fn label_section(labels: &[i32]) -> Vec<u8> {
    let mut e = RangeEncoder::new();
    encode_labels(&mut e, &mut UnsignedModel::default(), labels);
    e.finish()
}

/// The label section (§14.4, section 1): the number of labels, then the labels.
fn encode_labels(e: &mut RangeEncoder, count: &mut UnsignedModel, stream: &[i32]) {
    let labels: Vec<Label> = LabelReader::new(stream)
        .map(|r| r.expect("the encoder writes valid label streams").1)
        .collect();
    count.encode(e, labels.len() as u32);
    let mut lm = LabelModels::new();
    for &l in &labels {
        lm.encode(e, l);
    }
}

fn stream_error(e: StreamError) -> DecodeError {
    DecodeError::whole("data", e.to_string())
}

/// The streams of a `data` text. Every error names the field `data`; a base64 error also the
/// character.
/// The `n` residual points of a section (§14.4, sections 2 and 3), each model fresh.
fn residual_section<const D: usize>(
    d: &mut RangeDecoder<'_>,
    n: usize,
) -> Result<Vec<[i32; D]>, DecodeError> {
    let mut models = VectorModels::<D>::new();
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(models.decode(d, MAX_RESIDUAL).map_err(stream_error)?);
    }
    Ok(out)
}

pub fn unpack(text: &str) -> Result<Symbols, DecodeError> {
    let bytes =
        base64::decode(text).map_err(|e| DecodeError::at("data", e.at, e.message.to_string()))?;
    let mut d = RangeDecoder::new(&bytes);
    let mut counts = SectionCounts::<5>::new(bytes.len());
    let mut count = |d: &mut RangeDecoder<'_>, i: usize, per: usize| {
        counts.next(d, i, per).map_err(stream_error)
    };
    let mut s = Symbols::default();
    let n = count(&mut d, 0, 1)?;
    let mut lm = LabelModels::new();
    s.labels.reserve(n);
    for _ in 0..n {
        lm.decode(&mut d, &mut s.labels).map_err(stream_error)?;
    }
    let n = count(&mut d, 1, 3)?;
    s.positions = residual_section(&mut d, n)?;
    let n = count(&mut d, 2, 2)?;
    s.tex = residual_section(&mut d, n)?;
    let n = count(&mut d, 3, 1)?;
    let mut bits = [Bit::default(); 4];
    let mut last = 0usize;
    s.tex_bits.reserve(n);
    for _ in 0..n {
        let b = d.bit(&mut bits[last]);
        last = (last << 1 | b as usize) & 3;
        s.tex_bits.push(b as i32);
    }
    let n = count(&mut d, 4, 3)?;
    let mut nm = VectorModels::<3>::new();
    let mut before = [0i64; 3];
    s.normals.reserve(n);
    for _ in 0..n {
        let delta = nm.decode(&mut d, MAX_NORMAL_DELTA).map_err(stream_error)?;
        let v: [i64; 3] = std::array::from_fn(|c| before[c] + delta[c] as i64);
        if v.iter().any(|x| x.unsigned_abs() > MAX_NORMAL_DELTA as u64) {
            return Err(DecodeError::whole(
                "data",
                "a normal grid value is out of range",
            ));
        }
        before = v;
        s.normals.push(v.map(|x| x as i32));
    }
    d.finish().map_err(stream_error)?;
    Ok(s)
}

/// The version 3 form of a coded mesh of version 1 or 2: the same node with its streams moved
/// into the returned `data` text, which the node's other fields no longer hold.
pub fn to_version_3(c: &CodedMesh) -> (CodedMesh, String) {
    let mut out = c.clone();
    out.version = 3;
    let mut s = Symbols {
        labels: std::mem::take(&mut out.coord_index),
        tex_bits: std::mem::take(&mut out.tex_coord_index),
        ..Symbols::default()
    };
    if let CodedPoints::Grid { residuals, .. } = &mut out.coord {
        s.positions = std::mem::take(residuals);
    }
    if let Some(CodedPoints::Grid { residuals, .. }) = &mut out.tex_coord {
        s.tex = std::mem::take(residuals);
    }
    if out.nrm != 0 {
        if let Some(n) = &mut out.normal {
            s.normals = std::mem::take(&mut n.values)
                .iter()
                .map(|v| v.map(|x| x as i32))
                .collect();
        }
    }
    (out, pack(&s))
}

/// Fills a version 3 mesh, read without its streams, from its `data` text (§14.6). Normals
/// are taken from the stream only with `normals` (a summary may skip the attributes).
pub fn from_version_3(c: &mut CodedMesh, data: &str, normals: bool) -> Result<(), DecodeError> {
    if c.version != 3 {
        return Err(DecodeError::whole(
            "data",
            "only a version 3 node has a data field",
        ));
    }
    for (field, empty) in [
        ("coordIndex", c.coord_index.is_empty()),
        ("texCoordIndex", c.tex_coord_index.is_empty()),
    ] {
        if !empty {
            return Err(DecodeError::whole(
                field,
                "must be empty in version 3 (its values are in data)",
            ));
        }
    }
    let s = unpack(data)?;
    c.coord_index = s.labels;
    fill("coord.point", &mut Some(&mut c.coord), s.positions)?;
    fill("texCoord.point", &mut c.tex_coord.as_mut(), s.tex)?;
    c.tex_coord_index = s.tex_bits;
    match (&mut c.normal, c.nrm != 0) {
        (Some(n), true) if normals => {
            if !n.values.is_empty() {
                return Err(DecodeError::whole(
                    "normal.vector",
                    "must be empty in version 3 with nrm (the grid vectors are in data)",
                ));
            }
            n.values = s.normals.iter().map(|v| v.map(|x| x as f32)).collect();
        }
        _ if !s.normals.is_empty() && normals => {
            return Err(DecodeError::whole(
                "data",
                "holds grid normals, but the node has no Normal node with nrm",
            ));
        }
        _ => {}
    }
    Ok(())
}

fn fill<const D: usize>(
    field: &'static str,
    points: &mut Option<&mut CodedPoints<D>>,
    residuals: Vec<[i32; D]>,
) -> Result<(), DecodeError> {
    match points {
        Some(CodedPoints::Grid { residuals: r, .. }) => {
            if !r.is_empty() {
                return Err(DecodeError::whole(
                    field,
                    "holds residuals in version 3 (they are in data; the array holds the anchor)",
                ));
            }
            *r = residuals;
        }
        _ if !residuals.is_empty() => {
            return Err(DecodeError::whole(
                field,
                "data holds residuals for an array that is not on a grid",
            ))
        }
        _ => {}
    }
    Ok(())
}
