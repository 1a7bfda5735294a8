//! Vertex numbering and correspondences (spec §3.6). The new vertex order is the decoder's
//! creation order: the encoder's closing records read backwards. Decoded face j is the
//! (#F−1−j)-th F label; its corner 0 sits at the origin of that label's gate. This module
//! derives the decoded connectivity from those records.

use super::error::{Refusal, RefusalKind};
use super::facefixer_decode::Connectivity;
use super::facefixer_encode::FfEncoded;
use super::prepare::{Prepared, NONE};

pub struct Numbering {
    /// New id → input vertex.
    pub source_of_new: Vec<u32>,
    /// Number of connected vertices V_c.
    pub connected: u32,
    /// For each decoded corner (flat, in decoded face order): the prepared half-edge (empty
    /// when not asked for).
    pub corner_he: Vec<u32>,
    /// For each decoded face: the prepared real face (empty when `corner_he` is).
    pub face_internal: Vec<u32>,
    /// `copy original` pairs of new ids, sorted by copy.
    pub dup: Vec<(u32, u32)>,
}

impl Numbering {
    /// How many input values a per-vertex array must have: one past the largest input vertex
    /// that is coded.
    pub fn source_points_needed(&self) -> usize {
        self.source_of_new
            .iter()
            .map(|&v| v as usize + 1)
            .max()
            .unwrap_or(0)
    }
}

/// Numbers the vertices and derives the decoded connectivity from the encoder's records: the
/// decoder's face j is the prepared face of the (#F−1−j)-th F label read from its gate, and
/// likewise for holes and H labels. (The caller checks this against the real decoder in debug
/// builds; a release build trusts it, which saves a full decode.)
/// `corners`: whether to list `corner_he` and `face_internal` (texture coordinates, attributes
/// and reports need them; otherwise they stay empty).
pub fn number(
    p: &Prepared,
    ff: &FfEncoded,
    corners: bool,
) -> Result<(Numbering, Connectivity), Refusal> {
    let internal = |m: &str| {
        Refusal::new(
            RefusalKind::Internal,
            format!("encoder/decoder mismatch: {m}"),
        )
    };
    let nvi = p.vertex_source.len();
    let mut new_of_internal = vec![NONE; nvi];
    let mut internal_of_new = Vec::with_capacity(ff.closed.len() + p.isolated.len());
    for &v in ff.closed.iter().rev() {
        if new_of_internal[v as usize] != NONE {
            return Err(internal("a vertex was closed twice"));
        }
        new_of_internal[v as usize] = internal_of_new.len() as u32;
        internal_of_new.push(v);
    }
    let connected = internal_of_new.len() as u32;
    for &v in &p.isolated {
        new_of_internal[v as usize] = internal_of_new.len() as u32;
        internal_of_new.push(v);
    }
    let real_corners = p.face_start[p.num_real as usize] as usize;
    let mut corner_he = Vec::with_capacity(if corners { real_corners } else { 0 });
    let mut face_internal = Vec::with_capacity(if corners { ff.f_gates.len() } else { 0 });
    let mut conn = Connectivity {
        vertex_count: connected,
        face_start: Vec::with_capacity(ff.f_gates.len() + 1),
        face_verts: Vec::with_capacity(real_corners),
        hole_start: Vec::with_capacity(ff.h_gates.len() + 1),
        hole_verts: Vec::new(),
        components: ff.components,
    };
    conn.face_start.push(0);
    conn.hole_start.push(0);
    // A face read from its gate g: g .. end of the face's range, then its start .. g.
    let emit = |g: u32,
                starts: &mut Vec<u32>,
                verts: &mut Vec<u32>,
                corners: Option<&mut Vec<u32>>|
     -> Result<u32, Refusal> {
        let f = p.face_of[g as usize];
        let (fs, fe) = (
            p.face_start[f as usize] as usize,
            p.face_start[f as usize + 1] as usize,
        );
        let g = g as usize;
        let mut closed = true;
        for part in [&p.origin[g..fe], &p.origin[fs..g]] {
            for &o in part {
                let v = new_of_internal[o as usize];
                closed &= v < connected;
                verts.push(v);
            }
        }
        if !closed {
            return Err(internal("a face corner at a vertex that was never closed"));
        }
        if let Some(c) = corners {
            c.extend(g as u32..fe as u32);
            c.extend(fs as u32..g as u32);
        }
        starts.push(verts.len() as u32);
        Ok(f)
    };
    for &g in ff.f_gates.iter().rev() {
        let f = emit(
            g,
            &mut conn.face_start,
            &mut conn.face_verts,
            corners.then_some(&mut corner_he),
        )?;
        if corners {
            face_internal.push(f);
        }
    }
    for &g in ff.h_gates.iter().rev() {
        emit(g, &mut conn.hole_start, &mut conn.hole_verts, None)?;
    }
    let source_of_new: Vec<u32> = internal_of_new
        .iter()
        .map(|&v| p.vertex_source[v as usize])
        .collect();
    let mut dup = Vec::new();
    for (n, &v) in internal_of_new.iter().enumerate() {
        if v >= p.num_input_points {
            let orig = new_of_internal[p.vertex_source[v as usize] as usize];
            if orig == NONE {
                return Err(internal("a copy vertex whose original is not coded"));
            }
            dup.push((n as u32, orig));
        }
    }
    let num = Numbering {
        source_of_new,
        connected,
        corner_he,
        face_internal,
        dup,
    };
    Ok((num, conn))
}
