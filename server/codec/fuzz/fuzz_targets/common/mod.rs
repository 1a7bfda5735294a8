//! Shared by the fuzz targets: a byte reader that never fails (it reads zeros past the end)
//! and a small random polygon mesh built from bytes. The face oracles are the tests' own
//! (tests/support/mod.rs).
#![allow(dead_code)]

use wrl_codec::mesh::{Attribute, CodedPoints, DecodedMesh, GeometryCoding, Grid, MeshInput, MeshOptions, PredictorChoice};

/// Largest array length the coded-node builders make.
pub const MAX: usize = 4096;

/// Reads values from the fuzz input; past the end every read gives 0.
pub struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data, at: 0 }
    }
    pub fn is_empty(&self) -> bool {
        self.at >= self.data.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// A length below `max`, from one byte (most often) or two.
    pub fn len(&mut self, max: usize) -> usize {
        let b = self.u8();
        let n = if b < 0xF0 { b as usize } else { self.u16() as usize };
        n % max
    }
    /// Mostly small integers (-7..=7, the alphabet of label streams), sometimes 16-bit or any
    /// i32.
    pub fn small_i32(&mut self) -> i32 {
        let b = self.u8();
        match b {
            0..=0xEF => (b % 15) as i32 - 7,
            0xF0..=0xF7 => self.u16() as i16 as i32,
            _ => self.u32() as i32,
        }
    }
    /// Mostly a small float on a 1/16 grid, sometimes any f32 bit pattern (NaN, infinities,
    /// subnormals, huge values).
    pub fn f32(&mut self) -> f32 {
        let b = self.u8();
        if b < 0xF0 {
            b as f32 / 16.0 - 7.5
        } else {
            f32::from_bits(self.u32())
        }
    }
}

/// A small polygon soup over few points: faces of 0..=6 corners (so repeated corners,
/// degenerate faces, non-manifold edges and vertices, duplicate faces all occur), points on a
/// coarse grid (so equal positions occur) and sometimes arbitrary floats, an index out of
/// range now and then, a missing final `-1` or an empty run.
pub fn small_mesh(r: &mut Bytes<'_>) -> MeshInput {
    let n = 1 + r.u8() as usize % 48;
    let mut points = Vec::with_capacity(n);
    for _ in 0..n {
        let mut p = [0f32; 3];
        for x in &mut p {
            let b = r.u8();
            *x = if b < 0xFC { (b % 32) as f32 * 0.25 - 4.0 } else { f32::from_bits(r.u32()) };
        }
        points.push(p);
    }
    let faces = r.u8() as usize % 96;
    let mut coord_index = Vec::new();
    for _ in 0..faces {
        let deg = r.u8() % 7;
        for _ in 0..deg {
            let b = r.u8();
            coord_index.push(if b == 0xFF { n as i32 } else { (b as usize % n) as i32 });
        }
        coord_index.push(-1);
        if r.u8() == 0xFF {
            coord_index.push(-1);
        }
    }
    if r.bool() {
        coord_index.pop();
    }
    MeshInput { points, coord_index, ..Default::default() }
}

/// Coding options for [`small_mesh`]: every position coding (the grid values are exact with
/// 2 decimals), every predictor, with and without isolated points.
pub fn small_options(r: &mut Bytes<'_>) -> MeshOptions {
    let b = r.u8();
    let bits = 1 + (b >> 3) as u32 % 24;
    let positions = match b % 6 {
        0 | 1 => GeometryCoding::Bits(bits),
        2 => GeometryCoding::Raw,
        3 => GeometryCoding::Lossless { decimals: 2 },
        4 => GeometryCoding::AutoBits { tolerance: 0.01 },
        _ => GeometryCoding::PreferLossless { decimals: 2, bits, max_growth: 0.2 },
    };
    let predictor = match r.u8() % 3 {
        0 => PredictorChoice::Delta,
        1 => PredictorChoice::Parallelogram,
        _ => PredictorChoice::Auto,
    };
    MeshOptions { positions, predictor, keep_isolated: r.bool(), ..MeshOptions::default() }
}

/// A grid step or decimal grid, sometimes an arbitrary f32 step.
pub fn grid(r: &mut Bytes<'_>) -> Grid {
    let b = r.u8();
    match b % 4 {
        0 | 1 => Grid::Step((b as f32 + 1.0) / 256.0),
        2 => Grid::Decimal(r.u8() as u32 % 12),
        _ => Grid::Step(f32::from_bits(r.u32())),
    }
}

/// Raw points or points on a grid (residuals from the bytes, one fewer than `n`).
pub fn points<const D: usize>(r: &mut Bytes<'_>, n: usize) -> CodedPoints<D> {
    if r.bool() {
        CodedPoints::Raw((0..n).map(|_| std::array::from_fn(|_| r.f32())).collect())
    } else {
        let g = grid(r);
        let residuals = (0..n.saturating_sub(1)).map(|_| std::array::from_fn(|_| r.small_i32())).collect();
        CodedPoints::Grid { grid: g, residuals, anchor: std::array::from_fn(|_| r.f32()) }
    }
}

/// A colour or normal attribute (or none): values, index and per-vertex flag from the bytes.
pub fn attribute(r: &mut Bytes<'_>, n: usize) -> Option<Attribute> {
    if !r.bool() {
        return None;
    }
    let per_vertex = r.bool();
    let nv = if r.bool() { n } else { r.len(MAX) };
    let values = (0..nv).map(|_| [r.f32(), r.f32(), r.f32()]).collect();
    let ni = r.len(MAX);
    let index = (0..ni).map(|_| r.small_i32()).collect();
    Some(Attribute { values, index, per_vertex })
}

/// A decoded mesh is a well-formed IndexedFaceSet: every index in range, every face closed.
pub fn assert_well_formed(d: &DecodedMesh) {
    let n = d.points.len() as i32;
    assert!(d.coord_index.iter().all(|&v| v == -1 || (0..n).contains(&v)), "decoded index out of range");
    assert!(d.coord_index.is_empty() || d.coord_index.last() == Some(&-1));
    if let Some(t) = &d.tex_coords {
        let nt = t.len() as i32;
        assert!(d.tex_coord_index.iter().all(|&v| v == -1 || (0..nt).contains(&v)), "decoded texCoordIndex out of range");
    }
}
