//! Vertex numbering and correspondences (spec §3.6). The new vertex order is the decoder's
//! creation order: the encoder's closing records read backwards. Decoded face j is the
//! (#F−1−j)-th F label; its corner 0 sits at the origin of that label's gate. This module runs
//! the normative decoder on the encoder's own stream and checks that both agree.

use super::error::{Refusal, RefusalKind};
use super::facefixer_decode::Connectivity;
use super::facefixer_encode::FfEncoded;
use super::prepare::{Prepared, NONE};

pub struct Numbering {
    /// Internal (prepared) vertex → new id; NONE for vertices that are not coded.
    pub new_of_internal: Vec<u32>,
    /// New id → internal vertex, connected vertices then isolated ones.
    pub internal_of_new: Vec<u32>,
    /// New id → input vertex.
    pub source_of_new: Vec<u32>,
    /// Number of connected vertices V_c.
    pub connected: u32,
    /// For each decoded corner (flat, in decoded face order): the prepared half-edge.
    pub corner_he: Vec<u32>,
    /// For each decoded face: the prepared real face.
    pub face_internal: Vec<u32>,
    /// `copy original` pairs of new ids, sorted by copy.
    pub dup: Vec<(u32, u32)>,
}

pub fn number(p: &Prepared, ff: &FfEncoded, conn: &Connectivity) -> Result<Numbering, Refusal> {
    let internal = |m: &str| Refusal::new(RefusalKind::Internal, format!("encoder/decoder mismatch: {m}"));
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
    if conn.vertex_count != connected || conn.num_faces() != ff.f_gates.len() {
        return Err(internal("vertex or face count"));
    }
    let nf = ff.f_gates.len();
    let mut corner_he = Vec::with_capacity(conn.face_verts.len());
    let mut face_internal = Vec::with_capacity(nf);
    for j in 0..nf {
        let g = ff.f_gates[nf - 1 - j];
        face_internal.push(p.face_of[g as usize]);
        let mut h = g;
        for &v in conn.face(j) {
            if new_of_internal[p.origin[h as usize] as usize] != v {
                return Err(internal("decoded face corners"));
            }
            corner_he.push(h);
            h = p.next(h);
        }
        if h != g {
            return Err(internal("decoded face degree"));
        }
    }
    let source_of_new: Vec<u32> = internal_of_new.iter().map(|&v| p.vertex_source[v as usize]).collect();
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
    Ok(Numbering { new_of_internal, internal_of_new, source_of_new, connected, corner_he, face_internal, dup })
}
