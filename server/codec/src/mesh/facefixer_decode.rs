//! Reverse Face Fixer decoder (spec §3.5, validation §3.7). Reads the stored stream front to
//! back and rebuilds faces, holes and vertex ids. It uses only doubly-linked slot lists, no
//! half-edges or hash maps; every allocation is bounded by the stream length.

use super::error::DecodeError;
use super::labels::{Label, LabelReader};

const FIELD: &str = "coordIndex";

/// Decoded connectivity: faces and holes as flat vertex lists with start offsets.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Connectivity {
    pub vertex_count: u32,
    /// `face_start.len() == faces + 1`; face j is `face_verts[face_start[j]..face_start[j+1]]`.
    pub face_start: Vec<u32>,
    pub face_verts: Vec<u32>,
    pub hole_start: Vec<u32>,
    pub hole_verts: Vec<u32>,
    pub components: u32,
}

impl Connectivity {
    pub fn num_faces(&self) -> usize {
        self.face_start.len() - 1
    }
    pub fn face(&self, j: usize) -> &[u32] {
        &self.face_verts[self.face_start[j] as usize..self.face_start[j + 1] as usize]
    }
    pub fn num_holes(&self) -> usize {
        self.hole_start.len() - 1
    }
    pub fn hole(&self, j: usize) -> &[u32] {
        &self.hole_verts[self.hole_start[j] as usize..self.hole_start[j + 1] as usize]
    }
    /// The faces as lists.
    pub fn faces(&self) -> Vec<Vec<u32>> {
        (0..self.num_faces()).map(|j| self.face(j).to_vec()).collect()
    }
}

#[derive(Clone, Copy)]
struct Lp {
    gate: u32,
    len: u32,
}

struct Slots {
    vert: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
}

impl Slots {
    fn add(&mut self, v: u32) -> u32 {
        self.vert.push(v);
        self.next.push(u32::MAX);
        self.prev.push(u32::MAX);
        (self.vert.len() - 1) as u32
    }
    #[inline]
    fn link(&mut self, a: u32, b: u32) {
        self.next[a as usize] = b;
        self.prev[b as usize] = a;
    }
    /// Inserts two new slots (w: vertex `nv`, then a copy of s's vertex) right after `s`.
    /// Returns the w slot.
    fn insert_pair(&mut self, s: u32, nv: u32) -> u32 {
        let u = self.vert[s as usize];
        let after = self.next[s as usize];
        let w = self.add(nv);
        let u2 = self.add(u);
        self.link(s, w);
        self.link(w, u2);
        self.link(u2, after);
        w
    }
}

/// Decodes a label stream (field `coordIndex`). Vertices, slots and faces are bounded by the
/// stream length, so no input can cause a large allocation.
pub fn decode_connectivity(stream: &[i32]) -> Result<Connectivity, DecodeError> {
    if stream.is_empty() {
        return Err(DecodeError::whole(FIELD, "the label stream is empty"));
    }
    let cap = stream.len().min(1 << 24);
    let mut s = Slots { vert: Vec::with_capacity(cap * 2), next: Vec::with_capacity(cap * 2), prev: Vec::with_capacity(cap * 2) };
    let mut out = Connectivity { face_start: vec![0], hole_start: vec![0], ..Default::default() };
    let mut active: Option<Lp> = None;
    let mut stack: Vec<Lp> = Vec::new();
    let mut nv: u32 = 0;
    let mut chain: Vec<u32> = Vec::new();

    for (count, item) in LabelReader::new(stream).enumerate() {
        let (at, label) = item?;
        if count == 0 && label != Label::E {
            return Err(DecodeError::at(FIELD, at, format!("the stream must start with E (2), found {}", stream[at])));
        }
        match label {
            Label::E => {
                if let Some(a) = active.take() {
                    stack.push(a);
                }
                let a = s.add(nv);
                let b = s.add(nv + 1);
                s.link(a, b);
                s.link(b, a);
                nv = nv.checked_add(2).ok_or_else(|| DecodeError::at(FIELD, at, "too many vertices"))?;
                active = Some(Lp { gate: a, len: 2 });
            }
            Label::R | Label::L => {
                let a = active.as_mut().ok_or_else(|| {
                    DecodeError::at(FIELD, at, "R or L label with no active loop")
                })?;
                let sl = s.next[a.gate as usize];
                let w = s.insert_pair(sl, nv);
                nv = nv.checked_add(1).ok_or_else(|| DecodeError::at(FIELD, at, "too many vertices"))?;
                a.len += 2;
                a.gate = if label == Label::R { sl } else { w };
            }
            Label::F(n) | Label::H(n) => {
                let a = active.as_mut().ok_or_else(|| {
                    DecodeError::at(FIELD, at, "face label with no active loop")
                })?;
                if a.len < n {
                    return Err(DecodeError::at(
                        FIELD,
                        at,
                        format!("face of size {n} but the active loop has only {} slots", a.len),
                    ));
                }
                // p0 = gate, p1 = pred(gate), ..., p(n-2); q = succ(gate).
                chain.clear();
                let mut x = a.gate;
                for _ in 0..n - 1 {
                    chain.push(x);
                    x = s.prev[x as usize];
                }
                let top = chain[(n - 2) as usize];
                let q = s.next[a.gate as usize];
                let (starts, verts) = if matches!(label, Label::F(_)) {
                    (&mut out.face_start, &mut out.face_verts)
                } else {
                    (&mut out.hole_start, &mut out.hole_verts)
                };
                verts.push(s.vert[top as usize]);
                verts.push(s.vert[q as usize]);
                for &c in &chain[..(n - 2) as usize] {
                    verts.push(s.vert[c as usize]);
                }
                starts.push(verts.len() as u32);
                s.link(top, q);
                a.len -= n - 2;
                a.gate = top;
            }
            Label::S => {
                let x = active.ok_or_else(|| DecodeError::at(FIELD, at, "S label with no active loop"))?;
                let y = stack.pop().ok_or_else(|| DecodeError::at(FIELD, at, "S label with an empty stack"))?;
                let xs = s.next[x.gate as usize];
                let ys = s.next[y.gate as usize];
                let u = s.add(s.vert[ys as usize]);
                let w = s.add(s.vert[xs as usize]);
                s.link(u, xs);
                s.link(x.gate, w);
                s.link(w, ys);
                s.link(y.gate, u);
                active = Some(Lp { gate: u, len: x.len + y.len + 2 });
            }
            Label::M { depth, offset, len } => {
                let a = active.ok_or_else(|| DecodeError::at(FIELD, at, "M label with no active loop"))?;
                if depth as usize > stack.len() {
                    return Err(DecodeError::at(FIELD, at + 1, format!("M depth {depth} exceeds the stack size {}", stack.len())));
                }
                if len < 2 || len > a.len {
                    return Err(DecodeError::at(FIELD, at + 3, format!("M length {len} is not in [2, {}] (the active loop's length)", a.len)));
                }
                if offset >= len {
                    return Err(DecodeError::at(FIELD, at + 2, format!("M offset {offset} is not below its length {len}")));
                }
                let m = a.len;
                let c0 = a.gate;
                let c1 = s.next[c0 as usize];
                let mut cl = c0;
                for _ in 0..len {
                    cl = s.next[cl as usize];
                }
                // cl = c_l (c_0 when l = m); c_{l-1} = prev(cl).
                let cl_minus = s.prev[cl as usize];
                let c1p = s.add(s.vert[c1 as usize]);
                let clp = s.add(s.vert[cl as usize]);
                // A = c_l .. c_{m-1}, c0, c1'
                s.link(c0, c1p);
                s.link(c1p, cl);
                // B = c_l', c1 .. c_{l-1}
                s.link(clp, c1);
                s.link(cl_minus, clp);
                // B's gate: index (-k mod l) in B, i.e. k slots before c_l'.
                let mut bg = clp;
                for _ in 0..offset {
                    bg = s.prev[bg as usize];
                }
                let b = Lp { gate: bg, len };
                let pos = stack.len() - depth as usize;
                stack.insert(pos, b);
                active = Some(Lp { gate: c1p, len: m - len + 2 });
            }
        }
    }
    if let Some(a) = active {
        stack.push(a);
    }
    for (i, l) in stack.iter().enumerate() {
        if l.len != 2 {
            return Err(DecodeError::whole(
                FIELD,
                format!("the stream ends with a loop of {} slots (loop {i}); every loop must end with 2", l.len),
            ));
        }
    }
    out.components = stack.len() as u32;
    out.vertex_count = nv;
    check_faces(&out)?;
    Ok(out)
}

/// Every vertex must be used by a real face, and no face may use a vertex twice.
fn check_faces(c: &Connectivity) -> Result<(), DecodeError> {
    let mut mark = vec![u32::MAX; c.vertex_count as usize];
    for j in 0..c.num_faces() {
        for &v in c.face(j) {
            if mark[v as usize] == j as u32 {
                return Err(DecodeError::whole(FIELD, format!("decoded face {j} uses vertex {v} twice")));
            }
            mark[v as usize] = j as u32;
        }
    }
    if let Some(v) = mark.iter().position(|&m| m == u32::MAX) {
        return Err(DecodeError::whole(FIELD, format!("decoded vertex {v} is used by no face")));
    }
    Ok(())
}
