//! An experimental degree-duality coder of polygon mesh connectivity (Isenburg, "Compressing
//! polygon mesh connectivity with degree duality prediction", Graphics Interface 2002; the
//! valence-driven conquest of Touma–Gotsman and Alliez–Desbrun generalised to polygons). It is
//! not part of the coded format: `examples/connectivity_compare.rs` of the CLI measures it
//! against Face Fixer (docs/codec-benchmarks.md).
//!
//! The conquest. Holes are first closed with one *hole face* each, so the mesh is a closed
//! 2-manifold. The conquered region grows one face at a time. Its boundary is a set of cyclic
//! lists of *slots* (a slot is one corner of the unconquered region: a vertex and the `r` faces
//! of one gap around it that are not conquered yet; a vertex may have several slots). The
//! current list is worked on; the others wait on a stack. Each step takes the focus, the slot of
//! the current list with the fewest faces left (`r`), and adds the face across the boundary
//! edge from the focus to its successor. That face's degree is coded; which of its vertices
//! are already on the boundary follows from the `r` of the slots (a slot with `r == 1` closes:
//! the face also takes the next boundary edge), and every other vertex is coded as new (with its
//! degree) or, rarely, as a slot already on a list: on the current one (a *split*, its offset
//! along the list and the face's position in the slot's gap) or on a stacked one (a *merge*,
//! the stack index, the offset and the position). Components follow one another, each started
//! by a face whose degree and vertex degrees are coded.
//!
//! Encoder and decoder run the same conquest ([`Conquest`]); the encoder answers its questions
//! from the mesh and codes the answers, the decoder reads them.
//!
//! The stream holds no counts: after each component a flag says whether another follows.
//!
//! Contexts (the degree duality; measured on the corpus, docs/codec-benchmarks.md): a face
//! degree is coded in the context of the focus vertex's degree (3, 4, 5, 6, 7+) and its
//! remaining faces `r` (1, 2, 3, 4+), a vertex degree in the context of the degree of the face
//! that brings it (3, 4, 5, 6+) and of the degree of the vertex before it in that face (2 … 8+).
//! High-degree vertices sit among triangles and degree-4 vertices among quads, so each predicts
//! the other. A fine context codes only once it has seen 16 symbols; until then a coarse one
//! codes (for face degrees one model, for vertex degrees the face degree alone) and both learn:
//! the corpus is mostly triangles in small meshes, where cold fine contexts cost more than they
//! predict. Tried and dropped: the focus degree as the vertex-degree context (up to 1% larger),
//! the previous face degree for face degrees, contexts for the hole flag (no gain).

use std::collections::HashMap;

use crate::entropy::integers::UnsignedModel;
use crate::entropy::{Bit, RangeDecoder, RangeEncoder, StreamError};

/// Why a mesh cannot be coded or a stream cannot be decoded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DdError(pub String);

impl std::fmt::Display for DdError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DdError {}

impl From<StreamError> for DdError {
    fn from(e: StreamError) -> Self {
        DdError(e.to_string())
    }
}

fn err<T>(m: impl Into<String>) -> Result<T, DdError> {
    Err(DdError(m.into()))
}

/// The coded stream and the correspondence of its vertex numbering.
#[derive(Clone, Debug)]
pub struct Encoded {
    pub bytes: Vec<u8>,
    /// New vertex id (the decoder's numbering) → vertex of the input.
    pub new_to_old: Vec<u32>,
    /// Faces that referred to a slot of the current list (splits) or of a stacked one (merges).
    pub splits: u32,
    pub merges: u32,
}

/// Parsed input: faces and hole faces, with half-edges.
struct Mesh {
    /// Face j is `verts[start[j]..start[j + 1]]`; faces `real..` are hole faces.
    start: Vec<u32>,
    verts: Vec<u32>,
    real: usize,
    /// Half-edge (corner) h goes from `verts[h]` to `verts[next(h)]`; its opposite.
    opposite: Vec<u32>,
    face_of: Vec<u32>,
    degree: Vec<u32>,
}

impl Mesh {
    fn next(&self, h: u32) -> u32 {
        let f = self.face_of[h as usize] as usize;
        if h + 1 == self.start[f + 1] {
            self.start[f]
        } else {
            h + 1
        }
    }
    fn face(&self, f: usize) -> &[u32] {
        &self.verts[self.start[f] as usize..self.start[f + 1] as usize]
    }

    fn parse(coord_index: &[i32]) -> Result<Mesh, DdError> {
        let mut start = vec![0u32];
        let mut verts: Vec<u32> = Vec::new();
        let mut cur: Vec<u32> = Vec::new();
        let mut max = 0u32;
        let flush = |cur: &mut Vec<u32>, verts: &mut Vec<u32>, start: &mut Vec<u32>| {
            if cur.is_empty() {
                return Ok(());
            }
            if cur.len() < 3 {
                return err("a face with fewer than 3 vertices");
            }
            let mut s = cur.clone();
            s.sort_unstable();
            if s.windows(2).any(|w| w[0] == w[1]) {
                return err("a face with a repeated vertex");
            }
            verts.append(cur);
            start.push(verts.len() as u32);
            Ok(())
        };
        for &i in coord_index {
            if i == -1 {
                flush(&mut cur, &mut verts, &mut start)?;
            } else if i < 0 {
                return err("a negative index other than -1");
            } else {
                max = max.max(i as u32);
                cur.push(i as u32);
            }
        }
        flush(&mut cur, &mut verts, &mut start)?;
        if verts.is_empty() {
            return err("no faces");
        }
        let nv = max as usize + 1;
        let real = start.len() - 1;
        let mut face_of = Vec::with_capacity(verts.len());
        for f in 0..real {
            for _ in start[f]..start[f + 1] {
                face_of.push(f as u32);
            }
        }
        let mut tmp = Mesh {
            start,
            verts,
            real,
            opposite: Vec::new(),
            face_of,
            degree: Vec::new(),
        };
        let mut map: HashMap<(u32, u32), u32> = HashMap::with_capacity(tmp.verts.len());
        for h in 0..tmp.verts.len() as u32 {
            let e = (tmp.verts[h as usize], tmp.verts[tmp.next(h) as usize]);
            if map.insert(e, h).is_some() {
                return err("a non-manifold edge (an edge used twice in the same direction)");
            }
        }
        // Boundary: the missing opposites, one per start vertex, traced into hole faces.
        let mut missing: HashMap<u32, u32> = HashMap::new();
        for (&(a, b), _) in map.iter() {
            if !map.contains_key(&(b, a)) && missing.insert(b, a).is_some() {
                return err("a vertex on two boundary fans (non-manifold vertex)");
            }
        }
        let mut starts: Vec<u32> = missing.keys().copied().collect();
        starts.sort_unstable();
        let mut done = vec![false; nv];
        for s in starts {
            if done[s as usize] {
                continue;
            }
            let f = tmp.start.len() as u32 - 1;
            let mut x = s;
            loop {
                done[x as usize] = true;
                tmp.verts.push(x);
                tmp.face_of.push(f);
                x = missing[&x];
                if x == s {
                    break;
                }
                if done[x as usize] {
                    return err("a boundary that visits a vertex twice");
                }
            }
            tmp.start.push(tmp.verts.len() as u32);
        }
        for h in tmp.start[real]..tmp.verts.len() as u32 {
            let e = (tmp.verts[h as usize], tmp.verts[tmp.next(h) as usize]);
            map.insert(e, h);
        }
        let mut opposite = vec![0u32; tmp.verts.len()];
        let mut degree = vec![0u32; nv];
        for h in 0..tmp.verts.len() as u32 {
            let (a, b) = (tmp.verts[h as usize], tmp.verts[tmp.next(h) as usize]);
            opposite[h as usize] = map[&(b, a)];
            degree[a as usize] += 1;
        }
        if degree.contains(&0) {
            return err("an isolated vertex (an index below the largest that no face uses)");
        }
        tmp.opposite = opposite;
        tmp.degree = degree;
        // One fan per vertex: the rotation around a vertex must meet all its half-edges.
        let mut seen = vec![false; nv];
        for h in 0..tmp.verts.len() as u32 {
            let a = tmp.verts[h as usize];
            if seen[a as usize] {
                continue;
            }
            seen[a as usize] = true;
            let mut g = h;
            let mut n = 0;
            loop {
                // The half-edge into a in g's face is prev(g); its opposite leaves a.
                let p = tmp.prev(g);
                g = tmp.opposite[p as usize];
                n += 1;
                if g == h || n > tmp.degree[a as usize] {
                    break;
                }
            }
            if n != tmp.degree[a as usize] {
                return err("a non-manifold vertex (several fans of faces)");
            }
        }
        Ok(tmp)
    }

    fn prev(&self, h: u32) -> u32 {
        let f = self.face_of[h as usize] as usize;
        if h == self.start[f] {
            self.start[f + 1] - 1
        } else {
            h - 1
        }
    }
}

/// After this many symbols a fine context codes its own symbols; before, they are coded in
/// the coarse context (both learn from every symbol). Small meshes (CAD files hold thousands of
/// a few dozen vertices) would pay too much for cold fine contexts.
const FINE_AFTER: u32 = 16;

/// The adaptive models.
struct Models {
    /// Face degree − 3, fine: [focus degree class × r class] ([`face_ctx`]); coarse: one.
    face: Vec<UnsignedModel>,
    face_seen: Vec<u32>,
    face_coarse: UnsignedModel,
    hole: Bit,
    hole_degree: UnsignedModel,
    /// Whether a free face vertex is on a list already (split or merge).
    existing: Bit,
    merge: Bit,
    /// Vertex degree − 2, fine: [face degree class × degree class of the face's vertex before
    /// it] ([`vertex_ctx`]); coarse: [face degree class].
    vertex: Vec<UnsignedModel>,
    vertex_seen: Vec<u32>,
    vertex_coarse: Vec<UnsignedModel>,
    offset: UnsignedModel,
    stack: UnsignedModel,
    gap: UnsignedModel,
    more: Bit,
}

impl Models {
    fn new() -> Self {
        Models {
            face: vec![UnsignedModel::default(); 20],
            face_seen: vec![0; 20],
            face_coarse: UnsignedModel::default(),
            hole: Bit::default(),
            hole_degree: UnsignedModel::default(),
            existing: Bit::default(),
            merge: Bit::default(),
            vertex: vec![UnsignedModel::default(); 28],
            vertex_seen: vec![0; 28],
            vertex_coarse: vec![UnsignedModel::default(); 4],
            offset: UnsignedModel::default(),
            stack: UnsignedModel::default(),
            gap: UnsignedModel::default(),
            more: Bit::default(),
        }
    }
}

/// The fine context of a face degree: the focus vertex's degree (3, 4, 5, 6, 7+) and its
/// remaining faces `r` (1, 2, 3, 4+).
fn face_ctx(focus_degree: u32, r: u32) -> usize {
    (focus_degree.clamp(3, 7) - 3) as usize * 4 + (r.clamp(1, 4) - 1) as usize
}

fn face_class(face_degree: u32) -> usize {
    (face_degree.clamp(3, 6) - 3) as usize
}

/// The fine context of a vertex degree: the degree of the face that brings the vertex (3, 4,
/// 5, 6+) and the degree of the vertex before it in that face (2 … 8+).
fn vertex_ctx(face_degree: u32, prev_vertex_degree: u32) -> usize {
    face_class(face_degree) * 7 + (prev_vertex_degree.clamp(2, 8) - 2) as usize
}

/// Codes `value` with the fine model once it has seen [`FINE_AFTER`] symbols, else with the
/// coarse one; the other learns the value too.
fn two_level(
    coder: &mut Coder<'_>,
    fine: &mut UnsignedModel,
    seen: &mut u32,
    coarse: &mut UnsignedModel,
    value: u32,
    max: u32,
) -> Result<u32, DdError> {
    let (a, b) = if *seen >= FINE_AFTER {
        (fine, coarse)
    } else {
        *seen += 1;
        (coarse, fine)
    };
    let v = coder.uint(a, value, max)?;
    b.encode(&mut RangeEncoder::new(), v);
    Ok(v)
}

enum Io<'a> {
    Enc(RangeEncoder),
    Dec(RangeDecoder<'a>),
}

/// Symbol classes of [`encode_profiled`].
pub const CLASSES: [&str; 7] = [
    "first faces",
    "hole flags",
    "face degrees",
    "new/existing flags",
    "vertex degrees",
    "splits and merges",
    "component flags",
];

struct Coder<'a> {
    io: Io<'a>,
    class: usize,
    /// Per class, the same symbols with copies of the same contexts: their cost alone.
    profile: Option<Vec<RangeEncoder>>,
}

impl Coder<'_> {
    fn uint(&mut self, m: &mut UnsignedModel, value: u32, max: u32) -> Result<u32, DdError> {
        match &mut self.io {
            Io::Enc(e) => {
                if let Some(p) = &mut self.profile {
                    m.clone().encode(&mut p[self.class], value);
                }
                m.encode(e, value);
                Ok(value)
            }
            Io::Dec(d) => {
                let v = m.decode(d, max)?;
                if d.truncated() {
                    return Err(StreamError::Truncated.into());
                }
                Ok(v)
            }
        }
    }
    fn bit(&mut self, c: &mut Bit, value: bool) -> Result<bool, DdError> {
        match &mut self.io {
            Io::Enc(e) => {
                if let Some(p) = &mut self.profile {
                    p[self.class].bit(&mut c.clone(), value);
                }
                e.bit(c, value);
                Ok(value)
            }
            Io::Dec(d) => {
                let b = d.bit(c);
                if d.truncated() {
                    return Err(StreamError::Truncated.into());
                }
                Ok(b)
            }
        }
    }
}

/// The encoder's knowledge of the mesh.
struct Oracle {
    mesh: Mesh,
    conquered: Vec<bool>,
    next_face: usize,
    /// Engine vertex → mesh vertex, and back (`u32::MAX`: not yet reached).
    to_mesh: Vec<u32>,
    to_engine: Vec<u32>,
    /// The face being added, rotated to start at the focus; its mesh id.
    cur: Vec<u32>,
    cur_face: u32,
    half_edge: HashMap<(u32, u32), u32>,
}

impl Oracle {
    fn take_face(&mut self, f: u32, first: u32) -> Result<(), DdError> {
        if self.conquered[f as usize] {
            return err("internal: a face conquered twice");
        }
        self.conquered[f as usize] = true;
        let vs = self.mesh.face(f as usize);
        let k = vs.iter().position(|&x| x == first).unwrap_or(0);
        self.cur = (0..vs.len()).map(|j| vs[(k + j) % vs.len()]).collect();
        self.cur_face = f;
        Ok(())
    }
}

/// What a free position of a face holds.
enum Free {
    New(u32),
    Existing { slot: u32, gap_pos: u32 },
}

const NONE: u32 = u32::MAX;

/// The list steps allowed: this many, and [`WALK_PER_SLOT`] more for every slot made. The
/// encoder runs the same walks, so a mesh beyond it is refused (the corpus test requires that
/// none of the corpus is).
const WALK_BASE: u64 = 1 << 20;
const WALK_PER_SLOT: u64 = 64;

/// The most vertices a face may bring that are not on the lists yet (a mesh with a larger one
/// is refused): it bounds what a corrupt face degree makes the decoder allocate.
const MAX_NEW_PER_FACE: u64 = 1 << 16;

/// Focus buckets by remaining faces.
const BUCKETS: usize = 32;

/// Per-face scratch arrays, kept between faces.
#[derive(Default)]
struct Bufs {
    slot: Vec<u32>,
    vert: Vec<u32>,
    gpos: Vec<u32>,
    before: Vec<u32>,
    after: Vec<u32>,
    old_prev: Vec<u32>,
    touched: Vec<u32>,
}

struct Conquest<'a> {
    coder: Coder<'a>,
    models: Models,
    oracle: Option<Oracle>,
    // Slots.
    next: Vec<u32>,
    prev: Vec<u32>,
    r: Vec<u32>,
    vertex: Vec<u32>,
    loop_id: Vec<u32>,
    gen: Vec<u32>,
    alive: Vec<bool>,
    stamp: Vec<u32>,
    live: u32,
    // Vertices.
    degree: Vec<u32>,
    vslots: Vec<Vec<u32>>,
    // Lists.
    current: u32,
    loops: u32,
    stack: Vec<(u32, u32)>,
    /// Focus candidates `(slot, gen)` by `r` (the last bucket: `r` ≥ [`BUCKETS`] − 1), last
    /// in first out; stale entries are skipped when they come up.
    buckets: Vec<std::collections::VecDeque<(u32, u32)>>,
    lowest: usize,
    /// Per vertex, the last face that holds it.
    vstamp: Vec<u32>,
    bufs: Bufs,
    face_no: u32,
    // Output.
    faces: Vec<i32>,
    splits: u32,
    merges: u32,
    max_vertices: u32,
    max_faces: u32,
    walk_budget: u64,
}

impl<'a> Conquest<'a> {
    fn new(coder: Coder<'a>, oracle: Option<Oracle>) -> Self {
        Conquest {
            coder,
            models: Models::new(),
            oracle,
            next: Vec::new(),
            prev: Vec::new(),
            r: Vec::new(),
            vertex: Vec::new(),
            loop_id: Vec::new(),
            gen: Vec::new(),
            alive: Vec::new(),
            stamp: Vec::new(),
            live: 0,
            degree: Vec::new(),
            vslots: Vec::new(),
            current: 0,
            loops: 0,
            stack: Vec::new(),
            buckets: vec![std::collections::VecDeque::new(); BUCKETS],
            lowest: BUCKETS,
            vstamp: Vec::new(),
            bufs: Bufs::default(),
            face_no: 0,
            faces: Vec::new(),
            splits: 0,
            merges: 0,
            max_vertices: 0,
            max_faces: 0,
            walk_budget: WALK_BASE,
        }
    }

    fn new_vertex(&mut self, degree: u32) -> Result<u32, DdError> {
        if self.degree.len() as u32 >= self.max_vertices {
            return err("more vertices than the stream declares");
        }
        if degree < 2 {
            return err("a vertex of degree below 2");
        }
        self.degree.push(degree);
        self.vstamp.push(0);
        self.vslots.push(Vec::new());
        Ok(self.degree.len() as u32 - 1)
    }

    /// A vertex degree, in the fine context `fine` (or, for a component's first face, in
    /// the coarse one alone).
    fn vertex_degree(&mut self, d: u32, n: u32, fine: Option<usize>) -> Result<u32, DdError> {
        let m = &mut self.models;
        let coarse = &mut m.vertex_coarse[face_class(n)];
        let v = match fine {
            Some(f) => two_level(
                &mut self.coder,
                &mut m.vertex[f],
                &mut m.vertex_seen[f],
                coarse,
                d.wrapping_sub(2),
                self.max_faces,
            )?,
            None => self.coder.uint(coarse, d.wrapping_sub(2), self.max_faces)?,
        };
        Ok(v + 2)
    }

    fn new_slot(&mut self, v: u32, r: u32) -> u32 {
        let s = self.next.len() as u32;
        self.next.push(s);
        self.prev.push(s);
        self.r.push(r);
        self.vertex.push(v);
        self.loop_id.push(self.current);
        self.gen.push(0);
        self.alive.push(true);
        self.stamp.push(0);
        self.vslots[v as usize].push(s);
        self.live += 1;
        self.walk_budget += WALK_PER_SLOT;
        s
    }

    /// Takes `steps` list steps from the budget: list walks (references, lists that change
    /// shape) are the only work not bounded by the symbols read, and a stream built to make
    /// them long would otherwise take quadratic time.
    fn walk(&mut self, steps: u64) -> Result<(), DdError> {
        if steps > self.walk_budget {
            return err("too many boundary list steps for the stream's size");
        }
        self.walk_budget -= steps;
        Ok(())
    }

    fn kill(&mut self, s: u32) {
        self.alive[s as usize] = false;
        self.live -= 1;
        let v = self.vertex[s as usize] as usize;
        self.vslots[v].retain(|&x| x != s);
    }

    fn push(&mut self, s: u32) {
        self.gen[s as usize] += 1;
        let b = (self.r[s as usize] as usize).min(BUCKETS - 1);
        self.buckets[b].push_back((s, self.gen[s as usize]));
        self.lowest = self.lowest.min(b);
    }

    /// The slot of the current list with the fewest faces left (among equals the one last
    /// changed).
    fn focus(&mut self) -> Option<u32> {
        while self.lowest < BUCKETS {
            while let Some((s, g)) = self.buckets[self.lowest].pop_front() {
                let i = s as usize;
                if self.alive[i] && self.gen[i] == g && self.loop_id[i] == self.current {
                    return Some(s);
                }
            }
            self.lowest += 1;
        }
        None
    }

    /// Makes the loop through `rep` current and puts its slots in the heap.
    fn make_current(&mut self, id: u32, rep: u32) -> Result<(), DdError> {
        self.current = id;
        let mut s = rep;
        let mut n = 0;
        loop {
            self.loop_id[s as usize] = id;
            self.push(s);
            s = self.next[s as usize];
            n += 1;
            if s == rep {
                break;
            }
            if n > self.live {
                return err("a broken boundary list");
            }
        }
        self.walk(n as u64)?;
        Ok(())
    }

    fn check_vertex(&self, pos: usize, v: u32) -> Result<(), DdError> {
        if let Some(o) = &self.oracle {
            if o.cur.get(pos) != Some(&o.to_mesh[v as usize]) {
                return err("internal: the conquest diverged from the mesh");
            }
        }
        Ok(())
    }

    fn record_face(&mut self, vs: &[u32], hole: bool) {
        if !hole {
            self.faces.extend(vs.iter().map(|&v| v as i32));
            self.faces.push(-1);
        }
    }

    fn component(&mut self) -> Result<(), DdError> {
        // The first face.
        let n = if let Some(o) = &mut self.oracle {
            while o.conquered[o.next_face] {
                o.next_face += 1;
            }
            let f = o.next_face;
            let first = o.mesh.face(f)[0];
            o.take_face(f as u32, first)?;
            o.cur.len() as u32
        } else {
            0
        };
        if self.face_no >= self.max_faces {
            return err("more faces than the stream declares");
        }
        self.coder.class = 0;
        let n = self.coder.uint(
            &mut self.models.face_coarse,
            n.wrapping_sub(3),
            self.max_vertices,
        )? + 3;
        if n as u64 > MAX_NEW_PER_FACE {
            return err("a face with more new vertices than a face may have (2^16)");
        }
        let mut vs = Vec::with_capacity(n as usize);
        for j in 0..n as usize {
            let d = match &self.oracle {
                Some(o) => {
                    let m = o.cur[j];
                    if o.to_engine[m as usize] != NONE {
                        return err("internal: a new component touches a vertex");
                    }
                    o.mesh.degree[m as usize]
                }
                None => 0,
            };
            self.coder.class = 0;
            let d = self.vertex_degree(d, n, None)?;
            let v = self.new_vertex(d)?;
            if let Some(o) = &mut self.oracle {
                let m = o.cur[j];
                o.to_mesh.push(m);
                o.to_engine[m as usize] = v;
            }
            vs.push(v);
        }
        self.record_face(&vs, false);
        self.face_no += 1;
        self.loops += 1;
        self.current = self.loops;
        let slots: Vec<u32> = vs
            .iter()
            .map(|&v| self.new_slot(v, self.degree[v as usize] - 1))
            .collect();
        for j in 0..slots.len() {
            let (a, b) = (slots[j], slots[(j + 1) % slots.len()]);
            self.next[a as usize] = b;
            self.prev[b as usize] = a;
        }
        for &s in &slots {
            self.push(s);
        }
        loop {
            match self.focus() {
                Some(v) => self.add_face(v)?,
                None => match self.stack.pop() {
                    Some((id, rep)) => self.make_current(id, rep)?,
                    None => return Ok(()),
                },
            }
        }
    }

    /// Where slot `s` is, for coding a reference: `Ok((false, offset, 0))` on the current list
    /// `offset` steps after `from`, `(true, k, t)` on the stacked list `t` from the top, `k` steps
    /// before its representative.
    fn locate(&self, from: u32, s: u32) -> Result<(bool, u32, u32), DdError> {
        let mut x = from;
        let mut k = 0;
        loop {
            if x == s {
                return Ok((false, k, 0));
            }
            x = self.next[x as usize];
            k += 1;
            if x == from || k > self.live {
                break;
            }
        }
        let mut x = s;
        let mut k = 0;
        loop {
            if let Some(i) = self.stack.iter().position(|&(_, rep)| rep == x) {
                return Ok((true, k, (self.stack.len() - 1 - i) as u32));
            }
            x = self.next[x as usize];
            k += 1;
            if x == s || k > self.live {
                return err("internal: a slot on no list");
            }
        }
    }

    fn add_face(&mut self, v: u32) -> Result<(), DdError> {
        let mut bufs = std::mem::take(&mut self.bufs);
        let r = self.add_face_with(v, &mut bufs);
        self.bufs = bufs;
        r
    }

    fn add_face_with(&mut self, v: u32, bufs: &mut Bufs) -> Result<(), DdError> {
        if self.face_no >= self.max_faces {
            return err("more faces than the stream declares");
        }
        self.face_no += 1;
        let stamp = self.face_no;
        let w = self.next[v as usize];
        if w == v {
            return err("a boundary list of one slot");
        }
        let fdeg = self.degree[self.vertex[v as usize] as usize];
        let rv = self.r[v as usize];
        // The face: degree and hole flag.
        let (n, hole) = if let Some(o) = &mut self.oracle {
            let a = o.to_mesh[self.vertex[v as usize] as usize];
            let b = o.to_mesh[self.vertex[w as usize] as usize];
            let h = *o
                .half_edge
                .get(&(b, a))
                .ok_or_else(|| DdError("internal: no face across a boundary edge".into()))?;
            let f = o.mesh.face_of[h as usize];
            o.take_face(f, a)?;
            (o.cur.len() as u32, f as usize >= o.mesh.real)
        } else {
            (0, false)
        };
        self.coder.class = 1;
        let hole = self.coder.bit(&mut self.models.hole, hole)?;
        let max = self.max_vertices;
        self.coder.class = 2;
        let n = if hole {
            self.coder
                .uint(&mut self.models.hole_degree, n.wrapping_sub(3), max)?
        } else {
            let f = face_ctx(fdeg, rv);
            let m = &mut self.models;
            two_level(
                &mut self.coder,
                &mut m.face[f],
                &mut m.face_seen[f],
                &mut m.face_coarse,
                n.wrapping_sub(3),
                max,
            )?
        } + 3;
        // A face's positions are slots already on the lists or new vertices, at most
        // MAX_NEW_PER_FACE of them: the arrays below are never larger than the lists and that.
        if n > self.max_vertices || n as u64 > self.live as u64 + MAX_NEW_PER_FACE {
            return err("a face with more new vertices than a face may have (2^16)");
        }
        let n = n as usize;
        // Per position: slot (or NONE for a new vertex), vertex, gap position.
        let Bufs {
            slot,
            vert,
            gpos,
            before,
            after,
            old_prev,
            touched,
        } = bufs;
        for b in [&mut *slot, &mut *vert, &mut *before, &mut *after] {
            b.clear();
            b.resize(n, NONE);
        }
        gpos.clear();
        gpos.resize(n, 0);
        slot[0] = v;
        vert[0] = self.vertex[v as usize];
        gpos[0] = 1;
        self.stamp[v as usize] = stamp;
        slot[n - 1] = w;
        vert[n - 1] = self.vertex[w as usize];
        gpos[n - 1] = self.r[w as usize];
        self.stamp[w as usize] = stamp;
        self.check_vertex(n - 1, vert[n - 1])?;
        // The w side: while the slot closes, the face takes the next boundary edge.
        let mut last = n - 1;
        while last > 1 && self.r[slot[last] as usize] == 1 {
            let s = self.next[slot[last] as usize];
            if self.stamp[s as usize] == stamp {
                return err("a face that meets itself");
            }
            last -= 1;
            slot[last] = s;
            vert[last] = self.vertex[s as usize];
            gpos[last] = self.r[s as usize];
            self.stamp[s as usize] = stamp;
            self.check_vertex(last, vert[last])?;
        }
        let mut references = false;
        let mut merged: Vec<u32> = Vec::new();
        for j in 0..last {
            let old_edge = slot[j] != NONE && gpos[j] == self.r[slot[j] as usize];
            if j + 1 == last {
                let y = slot[last];
                let ry = self.r[y as usize];
                if old_edge {
                    if self.prev[slot[j] as usize] != y || ry != 1 {
                        return err("a face that does not close on the boundary");
                    }
                    gpos[last] = 1;
                } else if ry < 2 {
                    return err("a face that does not close on the boundary");
                }
                break;
            }
            if old_edge {
                let s = self.prev[slot[j] as usize];
                if self.stamp[s as usize] == stamp {
                    return err("a face that meets itself");
                }
                slot[j + 1] = s;
                vert[j + 1] = self.vertex[s as usize];
                gpos[j + 1] = 1;
                self.stamp[s as usize] = stamp;
                self.check_vertex(j + 1, vert[j + 1])?;
                continue;
            }
            // A free position: a new vertex or a slot already on a list.
            let answer = match &self.oracle {
                Some(o) => {
                    let m = o.cur[j + 1];
                    let e = o.to_engine[m as usize];
                    if e == NONE {
                        Free::New(o.mesh.degree[m as usize])
                    } else {
                        let mut found = None;
                        for &s in &self.vslots[e as usize] {
                            // Rotate through the gap from the slot's outgoing boundary edge.
                            let nm =
                                o.to_mesh[self.vertex[self.next[s as usize] as usize] as usize];
                            let mut g = o.half_edge[&(nm, m)];
                            for i in 1..=self.r[s as usize] {
                                if o.mesh.face_of[g as usize] == o.cur_face {
                                    found = Some((s, i));
                                    break;
                                }
                                // g enters m; the face's half-edge out of m is next(g).
                                g = o.mesh.opposite[o.mesh.next(g) as usize];
                            }
                            if found.is_some() {
                                break;
                            }
                        }
                        match found {
                            Some((slot, gap_pos)) => Free::Existing { slot, gap_pos },
                            None => return err("internal: a face in no gap of its vertex"),
                        }
                    }
                }
                None => Free::New(0),
            };
            let is_existing = matches!(answer, Free::Existing { .. });
            self.coder.class = 3;
            let is_existing = self.coder.bit(&mut self.models.existing, is_existing)?;
            if !is_existing {
                let d = match answer {
                    Free::New(d) => d,
                    _ => 0,
                };
                self.coder.class = 4;
                let fine = vertex_ctx(n as u32, self.degree[vert[j] as usize]);
                let d = self.vertex_degree(d, n as u32, Some(fine))?;
                let x = self.new_vertex(d)?;
                if let Some(o) = &mut self.oracle {
                    let m = o.cur[j + 1];
                    o.to_mesh.push(m);
                    o.to_engine[m as usize] = x;
                }
                vert[j + 1] = x;
                slot[j + 1] = NONE;
                continue;
            }
            references = true;
            let (s_enc, g_enc) = match answer {
                Free::Existing { slot, gap_pos } => (slot, gap_pos),
                _ => (0, 2),
            };
            if g_enc < 2 {
                return err("internal: a face enters a gap at its first face");
            }
            let (is_merge, k, t) = if self.oracle.is_some() {
                self.locate(v, s_enc)?
            } else {
                (false, 0, 0)
            };
            self.coder.class = 5;
            let is_merge = self.coder.bit(&mut self.models.merge, is_merge)?;
            let s = if is_merge {
                let smax = self.stack.len() as u32;
                if smax == 0 {
                    return err("a merge with no stacked list");
                }
                let t = self.coder.uint(&mut self.models.stack, t, smax - 1)?;
                let k = self.coder.uint(&mut self.models.offset, k, self.live)?;
                let mut s = self.stack[(smax - 1 - t) as usize].1;
                self.walk(k as u64)?;
                for _ in 0..k {
                    s = self.prev[s as usize];
                }
                s
            } else {
                let k = self.coder.uint(&mut self.models.offset, k, self.live)?;
                let mut s = v;
                self.walk(k as u64)?;
                for _ in 0..k {
                    s = self.next[s as usize];
                }
                s
            };
            if self.stamp[s as usize] == stamp || self.r[s as usize] < 2 {
                return err("a reference to a slot the face cannot use");
            }
            let gp = self.coder.uint(
                &mut self.models.gap,
                g_enc.wrapping_sub(2),
                self.r[s as usize] - 2,
            )? + 2;
            if self.oracle.is_some() && s != s_enc {
                return err("internal: a reference resolved to another slot");
            }
            slot[j + 1] = s;
            vert[j + 1] = self.vertex[s as usize];
            gpos[j + 1] = gp;
            self.stamp[s as usize] = stamp;
            if is_merge {
                merged.push(self.loop_id[s as usize]);
                self.merges += 1;
            } else {
                self.splits += 1;
            }
        }
        if !merged.is_empty() {
            self.stack.retain(|&(l, _)| !merged.contains(&l));
        }
        // A vertex repeated in the face (through two of its slots) is corrupt data.
        for &x in vert.iter() {
            if self.vstamp[x as usize] == stamp {
                return err("a face with a repeated vertex");
            }
            self.vstamp[x as usize] = stamp;
        }
        self.record_face(vert, hole);
        // Surgery: before and after parts of every slot of the face.
        old_prev.clear();
        for &s in slot.iter() {
            old_prev.push(if s == NONE {
                NONE
            } else {
                self.prev[s as usize]
            });
        }
        for j in 0..n {
            let c = slot[j];
            if c == NONE {
                let r = self.degree[vert[j] as usize] - 1;
                let z = self.new_slot(vert[j], r);
                before[j] = z;
                after[j] = z;
                continue;
            }
            let (r, i) = (self.r[c as usize], gpos[j]);
            if i == 0 || i > r {
                return err("a face outside its slot's gap");
            }
            match (i > 1, i < r) {
                (true, true) => {
                    let c2 = self.new_slot(vert[j], r - i);
                    self.loop_id[c2 as usize] = self.loop_id[c as usize];
                    let p = old_prev[j];
                    self.prev[c2 as usize] = p;
                    self.next[p as usize] = c2;
                    self.r[c as usize] = i - 1;
                    before[j] = c;
                    after[j] = c2;
                }
                (false, true) => {
                    self.r[c as usize] = r - 1;
                    after[j] = c;
                }
                (true, false) => {
                    self.r[c as usize] = i - 1;
                    before[j] = c;
                }
                (false, false) => self.kill(c),
            }
        }
        for (j, &a) in after.iter().enumerate() {
            let b = before[(j + 1) % n];
            match (a != NONE, b != NONE) {
                (true, true) => {
                    self.next[a as usize] = b;
                    self.prev[b as usize] = a;
                }
                (false, false) => {}
                _ => return err("a face edge that is half on the boundary"),
            }
        }
        touched.clear();
        for &s in before.iter().chain(after.iter()) {
            if s != NONE && self.alive[s as usize] {
                touched.push(s);
            }
        }
        if !references {
            for &s in touched.iter() {
                self.loop_id[s as usize] = self.current;
                self.push(s);
            }
            return Ok(());
        }
        // Lists changed shape: find the lists through the face's slots.
        let mut first = true;
        let mark = u32::MAX - stamp;
        for &s in touched.iter() {
            if self.stamp[s as usize] == mark {
                continue;
            }
            self.loops += 1;
            let id = self.loops;
            let mut x = s;
            let mut count = 0;
            loop {
                self.stamp[x as usize] = mark;
                self.loop_id[x as usize] = id;
                x = self.next[x as usize];
                count += 1;
                if x == s {
                    break;
                }
                if count > self.live {
                    return err("a broken boundary list");
                }
            }
            self.walk(count as u64)?;
            if first {
                first = false;
                self.make_current(id, s)?;
            } else {
                self.stack.push((id, s));
            }
        }
        if first {
            // Nothing left of the current list.
            self.current = 0;
        }
        Ok(())
    }
}

/// Codes the connectivity of `coord_index` (faces separated by -1, any degree ≥ 3).
pub fn encode(coord_index: &[i32]) -> Result<Encoded, DdError> {
    encode_profiled(coord_index, false).map(|(e, _)| e)
}

/// [`encode`], and with `profile` the bytes each class of symbols ([`CLASSES`]) costs, each
/// coded alone with the same contexts (every such stream includes the coder's 4 bytes of flush).
pub fn encode_profiled(
    coord_index: &[i32],
    profile: bool,
) -> Result<(Encoded, Vec<usize>), DdError> {
    let mesh = Mesh::parse(coord_index)?;
    let nv = mesh.degree.len();
    let mut half_edge = HashMap::with_capacity(mesh.verts.len());
    for h in 0..mesh.verts.len() as u32 {
        half_edge.insert(
            (mesh.verts[h as usize], mesh.verts[mesh.next(h) as usize]),
            h,
        );
    }
    let real = mesh.real;
    let faces_total = mesh.start.len() - 1;
    let oracle = Oracle {
        conquered: vec![false; faces_total],
        next_face: 0,
        to_mesh: Vec::with_capacity(nv),
        to_engine: vec![NONE; nv],
        cur: Vec::new(),
        cur_face: 0,
        half_edge,
        mesh,
    };
    let coder = Coder {
        io: Io::Enc(RangeEncoder::new()),
        class: 0,
        profile: profile.then(|| (0..CLASSES.len()).map(|_| RangeEncoder::new()).collect()),
    };
    let mut c = Conquest::new(coder, Some(oracle));
    c.max_vertices = nv as u32;
    c.max_faces = faces_total as u32;
    loop {
        c.component()?;
        let o = c.oracle.as_mut().unwrap();
        while o.next_face < real && o.conquered[o.next_face] {
            o.next_face += 1;
        }
        let more = o.next_face < real;
        c.coder.class = 6;
        c.coder.bit(&mut c.models.more, more)?;
        if !more {
            break;
        }
    }
    let o = c.oracle.take().unwrap();
    let (splits, merges) = (c.splits, c.merges);
    if o.conquered.iter().any(|&x| !x) || o.to_mesh.len() != nv {
        return err("internal: faces or vertices left after the conquest");
    }
    let Io::Enc(e) = c.coder.io else {
        unreachable!()
    };
    let classes = c
        .coder
        .profile
        .map(|p| p.into_iter().map(|e| e.finish().len()).collect())
        .unwrap_or_default();
    Ok((
        Encoded {
            bytes: e.finish(),
            new_to_old: o.to_mesh,
            splits,
            merges,
        },
        classes,
    ))
}

/// Decodes a stream of [`encode`]: the faces as `coordIndex` with -1 after each, in the
/// decoder's vertex numbering.
pub fn decode(bytes: &[u8]) -> Result<Vec<i32>, DdError> {
    let coder = Coder {
        io: Io::Dec(RangeDecoder::new(bytes)),
        class: 0,
        profile: None,
    };
    let mut c = Conquest::new(coder, None);
    // No counts are coded: the mesh ends with the component flag. Every vertex and face costs
    // some of a bit at least (a context never gives a bit more than 4070/4096, §14.2), which
    // bounds what a stream of this length can hold.
    let bound = (bytes.len() as u32).saturating_add(1).saturating_mul(1024);
    c.max_vertices = bound;
    c.max_faces = bound;
    loop {
        c.component()?;
        if !c.coder.bit(&mut c.models.more, false)? {
            break;
        }
    }
    let Io::Dec(d) = c.coder.io else {
        unreachable!()
    };
    d.finish()?;
    Ok(c.faces)
}

#[cfg(test)]
mod tests;
