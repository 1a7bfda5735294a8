//! Reverse Face Fixer decoder (spec §3.5, validation §3.7). Reads the stored stream front to
//! back and rebuilds faces, holes and vertex ids. It uses only doubly-linked slot lists, no
//! half-edges or hash maps; every allocation is bounded by the stream length.

use super::error::DecodeError;
use super::labels::{self, Label};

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
    pub fn hole(&self, j: usize) -> &[u32] {
        &self.hole_verts[self.hole_start[j] as usize..self.hole_start[j + 1] as usize]
    }
    /// The faces as lists.
    pub fn faces(&self) -> Vec<Vec<u32>> {
        (0..self.num_faces())
            .map(|j| self.face(j).to_vec())
            .collect()
    }
}

#[derive(Clone, Copy)]
struct Lp {
    gate: u32,
    len: u32,
}

/// A slot of a loop: its vertex and its neighbours (one record, so that a step touches one
/// cache line).
#[derive(Clone, Copy)]
struct Slot {
    vert: u32,
    next: u32,
    prev: u32,
}

struct Slots {
    s: Vec<Slot>,
}

impl Slots {
    #[inline]
    fn add(&mut self, v: u32) -> u32 {
        self.s.push(Slot {
            vert: v,
            next: u32::MAX,
            prev: u32::MAX,
        });
        (self.s.len() - 1) as u32
    }
    #[inline]
    fn vert(&self, a: u32) -> u32 {
        self.s[a as usize].vert
    }
    #[inline]
    fn next(&self, a: u32) -> u32 {
        self.s[a as usize].next
    }
    #[inline]
    fn prev(&self, a: u32) -> u32 {
        self.s[a as usize].prev
    }
    #[inline]
    fn link(&mut self, a: u32, b: u32) {
        self.s[a as usize].next = b;
        self.s[b as usize].prev = a;
    }
    /// Inserts two new slots (w: vertex `nv`, then a copy of s's vertex) right after `s`.
    /// Returns the w slot.
    fn insert_pair(&mut self, s: u32, nv: u32) -> u32 {
        let u = self.vert(s);
        let after = self.next(s);
        let w = self.s.len() as u32;
        let u2 = w + 1;
        self.s.push(Slot {
            vert: nv,
            next: u2,
            prev: s,
        });
        self.s.push(Slot {
            vert: u,
            next: after,
            prev: w,
        });
        self.s[s as usize].next = w;
        self.s[after as usize].prev = u2;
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
    // At most two slots per token; the reservation stays below 100 MB whatever the stream.
    let mut s = Slots {
        s: Vec::with_capacity(2 * stream.len().min(1 << 22)),
    };
    let mut out = Connectivity {
        face_start: vec![0],
        hole_start: vec![0],
        face_verts: Vec::with_capacity(cap * 2),
        ..Default::default()
    };
    let mut active: Option<Lp> = None;
    let mut stack: Vec<Lp> = Vec::new();
    let mut nv: u32 = 0;
    let mut chain: Vec<u32> = Vec::new();

    // The tokens are read directly rather than through `LabelReader` (same labels and errors),
    // which keeps the loop free of the iterator's Result values.
    let mut next_at = 0usize;
    while next_at < stream.len() {
        let at = next_at;
        let v = stream[at];
        let label = if v == -2 {
            labels::read_m(stream, at)?
        } else {
            labels::simple(v)
        };
        next_at = if v == -2 { at + 4 } else { at + 1 };
        if at == 0 && label != Label::E {
            return Err(DecodeError::at(
                FIELD,
                at,
                format!("the stream must start with E (2), found {}", stream[at]),
            ));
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
                nv = nv
                    .checked_add(2)
                    .ok_or_else(|| DecodeError::at(FIELD, at, "too many vertices"))?;
                active = Some(Lp { gate: a, len: 2 });
            }
            Label::R | Label::L => {
                let a = active.as_mut().ok_or_else(|| {
                    DecodeError::at(FIELD, at, "R or L label with no active loop")
                })?;
                let sl = s.next(a.gate);
                let w = s.insert_pair(sl, nv);
                nv = nv
                    .checked_add(1)
                    .ok_or_else(|| DecodeError::at(FIELD, at, "too many vertices"))?;
                a.len += 2;
                a.gate = if label == Label::R { sl } else { w };
            }
            Label::F(n) | Label::H(n) => {
                let a = active
                    .as_mut()
                    .ok_or_else(|| DecodeError::at(FIELD, at, "face label with no active loop"))?;
                if a.len < n {
                    return Err(DecodeError::at(
                        FIELD,
                        at,
                        format!(
                            "face of size {n} but the active loop has only {} slots",
                            a.len
                        ),
                    ));
                }
                // p0 = gate, p1 = pred(gate), ..., p(n-2); q = succ(gate).
                let (starts, verts) = if matches!(label, Label::F(_)) {
                    (&mut out.face_start, &mut out.face_verts)
                } else {
                    (&mut out.hole_start, &mut out.hole_verts)
                };
                let q = s.next(a.gate);
                let top = if n == 3 {
                    // The common case without the chain.
                    let top = s.prev(a.gate);
                    verts.extend_from_slice(&[s.vert(top), s.vert(q), s.vert(a.gate)]);
                    top
                } else {
                    chain.clear();
                    let mut x = a.gate;
                    for _ in 0..n - 2 {
                        chain.push(x);
                        x = s.prev(x);
                    }
                    let top = x;
                    verts.push(s.vert(top));
                    verts.push(s.vert(q));
                    for &c in &chain {
                        verts.push(s.vert(c));
                    }
                    top
                };
                starts.push(verts.len() as u32);
                s.link(top, q);
                a.len -= n - 2;
                a.gate = top;
            }
            Label::S => {
                let x = active
                    .ok_or_else(|| DecodeError::at(FIELD, at, "S label with no active loop"))?;
                let y = stack
                    .pop()
                    .ok_or_else(|| DecodeError::at(FIELD, at, "S label with an empty stack"))?;
                let xs = s.next(x.gate);
                let ys = s.next(y.gate);
                let u = s.add(s.vert(ys));
                let w = s.add(s.vert(xs));
                s.link(u, xs);
                s.link(x.gate, w);
                s.link(w, ys);
                s.link(y.gate, u);
                active = Some(Lp {
                    gate: u,
                    len: x.len + y.len + 2,
                });
            }
            Label::M { depth, offset, len } => {
                let a = active
                    .ok_or_else(|| DecodeError::at(FIELD, at, "M label with no active loop"))?;
                if depth as usize > stack.len() {
                    return Err(DecodeError::at(
                        FIELD,
                        at + 1,
                        format!("M depth {depth} exceeds the stack size {}", stack.len()),
                    ));
                }
                if len < 2 || len > a.len {
                    return Err(DecodeError::at(
                        FIELD,
                        at + 3,
                        format!(
                            "M length {len} is not in [2, {}] (the active loop's length)",
                            a.len
                        ),
                    ));
                }
                if offset >= len {
                    return Err(DecodeError::at(
                        FIELD,
                        at + 2,
                        format!("M offset {offset} is not below its length {len}"),
                    ));
                }
                let m = a.len;
                let c0 = a.gate;
                let c1 = s.next(c0);
                let mut cl = c0;
                for _ in 0..len {
                    cl = s.next(cl);
                }
                // cl = c_l (c_0 when l = m); c_{l-1} = prev(cl).
                let cl_minus = s.prev(cl);
                let c1p = s.add(s.vert(c1));
                let clp = s.add(s.vert(cl));
                // A = c_l .. c_{m-1}, c0, c1'
                s.link(c0, c1p);
                s.link(c1p, cl);
                // B = c_l', c1 .. c_{l-1}
                s.link(clp, c1);
                s.link(cl_minus, clp);
                // B's gate: index (-k mod l) in B, i.e. k slots before c_l'.
                let mut bg = clp;
                for _ in 0..offset {
                    bg = s.prev(bg);
                }
                let b = Lp { gate: bg, len };
                let pos = stack.len() - depth as usize;
                stack.insert(pos, b);
                active = Some(Lp {
                    gate: c1p,
                    len: m - len + 2,
                });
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
    const SMALL: usize = 8;
    let twice = |j: usize, v: u32| {
        Err(DecodeError::whole(
            FIELD,
            format!("decoded face {j} uses vertex {v} twice"),
        ))
    };
    let mut used = vec![false; c.vertex_count as usize];
    // For faces of more than SMALL corners: mark[v] = the last face that used v.
    let mut mark: Vec<u32> = Vec::new();
    for j in 0..c.num_faces() {
        let f = c.face(j);
        if f.len() <= SMALL {
            // Pairwise; reports the first corner whose vertex came earlier, like the marks.
            for b in 1..f.len() {
                if f[..b].contains(&f[b]) {
                    return twice(j, f[b]);
                }
            }
        } else {
            if mark.is_empty() {
                mark = vec![u32::MAX; c.vertex_count as usize];
            }
            for &v in f {
                if mark[v as usize] == j as u32 {
                    return twice(j, v);
                }
                mark[v as usize] = j as u32;
            }
        }
        for &v in f {
            used[v as usize] = true;
        }
    }
    if let Some(v) = used.iter().position(|&u| !u) {
        return Err(DecodeError::whole(
            FIELD,
            format!("decoded vertex {v} is used by no face"),
        ));
    }
    Ok(())
}
