//! Input preparation (spec §2): turn any valid face list into a closed, oriented, manifold
//! polygon mesh with hole faces, by dropping what cannot render and by duplicating vertices.
//!
//! Steps, in order: split `coordIndex` at `-1`; drop consecutive duplicate corners (cyclically;
//! the first corner of a run stays); drop faces with fewer than 3 corners; give repeated
//! vertices inside one face copy vertices; pair edges (a twin only when exactly one half-edge
//! runs each way); cut every vertex with more than one fan (the fan holding the vertex's
//! corner in the lowest-numbered face keeps the vertex); zip 2-edge holes (slits); close every
//! other boundary loop with a hole face.

use super::error::{Refusal, RefusalKind};

pub const NONE: u32 = u32::MAX;

/// A face run of an index array: `start..start+len` holds the face's entries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Run {
    pub start: u32,
    pub len: u32,
}

/// The non-empty runs between `-1` terminators (a missing final `-1` is allowed).
/// These runs are the "input faces" the project counts, e.g. for per-face colors.
pub fn face_runs(index: &[i32]) -> Vec<Run> {
    let mut runs = Vec::new();
    let mut start = 0usize;
    for (i, &v) in index.iter().enumerate() {
        if v == -1 {
            if i > start {
                runs.push(Run {
                    start: start as u32,
                    len: (i - start) as u32,
                });
            }
            start = i + 1;
        }
    }
    if index.len() > start {
        runs.push(Run {
            start: start as u32,
            len: (index.len() - start) as u32,
        });
    }
    runs
}

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PrepareStats {
    /// Input faces dropped because fewer than 3 corners remained.
    pub dropped_faces: u32,
    /// Corners removed because they repeated the previous corner's vertex.
    pub removed_corners: u32,
    /// Copy vertices made for a vertex repeated inside one face.
    pub face_copies: u32,
    /// Copy vertices made for extra fans of a non-manifold vertex.
    pub fan_copies: u32,
    /// Half-edges left without a twin by the pairing rule because their edge is used by
    /// three or more faces or by two faces in the same direction.
    pub unpaired_nonmanifold: u32,
    /// Two-edge holes that were zipped.
    pub zipped_slits: u32,
    /// Hole faces added.
    pub holes: u32,
}

/// A closed manifold half-edge mesh. Half-edge `h` runs from `origin[h]` to the origin of the
/// next half-edge of its face. Faces `0..num_real` are real (in input order), the rest holes.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub num_input_points: u32,
    /// Internal vertex ids: input ids, then copies.
    pub vertex_source: Vec<u32>,
    pub origin: Vec<u32>,
    pub face_of: Vec<u32>,
    pub twin: Vec<u32>,
    pub face_start: Vec<u32>,
    pub num_real: u32,
    /// For each real half-edge (corner): its position in `coordIndex` (empty when not asked
    /// for, see [`prepare_with`]).
    pub corner_source: Vec<u32>,
    /// For each real face: its input face number (index into `face_runs`).
    pub face_source: Vec<u32>,
    /// Unreferenced input vertices, in increasing order (only with `keep_isolated`).
    pub isolated: Vec<u32>,
    pub stats: PrepareStats,
}

impl Prepared {
    #[inline]
    pub fn next(&self, h: u32) -> u32 {
        let f = self.face_of[h as usize] as usize;
        if h + 1 == self.face_start[f + 1] {
            self.face_start[f]
        } else {
            h + 1
        }
    }
    #[inline]
    pub fn prev(&self, h: u32) -> u32 {
        let f = self.face_of[h as usize] as usize;
        if h == self.face_start[f] {
            self.face_start[f + 1] - 1
        } else {
            h - 1
        }
    }
    #[inline]
    pub fn dest(&self, h: u32) -> u32 {
        self.origin[self.next(h) as usize]
    }
    pub fn num_faces_total(&self) -> u32 {
        (self.face_start.len() - 1) as u32
    }
    pub fn degree(&self, f: u32) -> u32 {
        self.face_start[f as usize + 1] - self.face_start[f as usize]
    }
    pub fn is_hole(&self, f: u32) -> bool {
        f >= self.num_real
    }
}

/// `corners`: whether to fill `corner_source` (texture coordinates, attributes and reports
/// need it; plain positions do not).
pub fn prepare_with(
    num_points: usize,
    coord_index: &[i32],
    keep_isolated: bool,
    corners: bool,
) -> Result<Prepared, Refusal> {
    if coord_index.len() >= (i32::MAX as usize) / 2 || num_points >= (i32::MAX as usize) / 2 {
        return Err(Refusal::new(
            RefusalKind::TooLarge,
            "the mesh is too large to code",
        ));
    }
    let mut stats = PrepareStats::default();
    let mut vertex_source: Vec<u32> = (0..num_points as u32).collect();
    let mut origin: Vec<u32> = Vec::with_capacity(coord_index.len());
    let mut corner_source: Vec<u32> =
        Vec::with_capacity(if corners { coord_index.len() } else { 0 });
    let mut face_of: Vec<u32> = Vec::with_capacity(coord_index.len() + coord_index.len() / 8);
    let mut face_start: Vec<u32> = vec![0];
    let mut face_source: Vec<u32> = Vec::with_capacity(coord_index.len() / 4 + 1);
    // mark[v] = 1 + the face that last used v (to find repeated vertices in one face); 0 for a
    // vertex that no face uses.
    let mut mark: Vec<u32> = vec![0; num_points];
    let mut kept: Vec<(u32, u32)> = Vec::new();
    let bad_index = |pos: u32, v: i32| {
        Refusal::new(
            RefusalKind::BadIndex,
            format!("coordIndex[{pos}] = {v} is not a vertex index (the Coordinate has {num_points} points)"),
        )
    };

    // The runs of `face_runs`, found on the fly (one pass over coordIndex instead of two).
    let mut next_pos = 0usize;
    let mut runs_seen = 0u32;
    while next_pos < coord_index.len() {
        let start = next_pos;
        let mut end = start;
        while end < coord_index.len() && coord_index[end] != -1 {
            end += 1;
        }
        next_pos = end + 1;
        if end == start {
            continue;
        }
        let run = Run {
            start: start as u32,
            len: (end - start) as u32,
        };
        // This run's input face number.
        let fi = runs_seen;
        runs_seen += 1;
        if run.len == 3 {
            // The common case, a triangle of three distinct vertices, without the general
            // bookkeeping below (which gives the same result for it).
            let at = run.start as usize;
            let t = [coord_index[at], coord_index[at + 1], coord_index[at + 2]];
            for (k, &v) in t.iter().enumerate() {
                if v < 0 || v as usize >= num_points {
                    return Err(bad_index(run.start + k as u32, v));
                }
            }
            if t[0] != t[1] && t[1] != t[2] && t[2] != t[0] {
                let f = face_source.len() as u32;
                for (k, &v) in t.iter().enumerate() {
                    mark[v as usize] = f + 1;
                    origin.push(v as u32);
                    if corners {
                        corner_source.push(run.start + k as u32);
                    }
                    face_of.push(f);
                }
                face_source.push(fi);
                face_start.push(origin.len() as u32);
                continue;
            }
        }
        kept.clear();
        for pos in run.start..run.start + run.len {
            let v = coord_index[pos as usize];
            if v < 0 || v as usize >= num_points {
                return Err(bad_index(pos, v));
            }
            let v = v as u32;
            if kept.last().map(|&(u, _)| u) != Some(v) {
                kept.push((v, pos));
            } else {
                stats.removed_corners += 1;
            }
        }
        while kept.len() >= 2 && kept[0].0 == kept[kept.len() - 1].0 {
            kept.pop();
            stats.removed_corners += 1;
        }
        if kept.len() < 3 {
            stats.dropped_faces += 1;
            continue;
        }
        let f = face_source.len() as u32;
        for &(v, pos) in &kept {
            let mut vv = v;
            if mark[v as usize] == f + 1 {
                // Second or later occurrence in this face: a copy vertex.
                vv = vertex_source.len() as u32;
                vertex_source.push(v);
                mark.push(f + 1);
                stats.face_copies += 1;
            } else {
                mark[v as usize] = f + 1;
            }
            origin.push(vv);
            if corners {
                corner_source.push(pos);
            }
            face_of.push(f);
        }
        face_source.push(fi);
        face_start.push(origin.len() as u32);
    }
    if face_source.is_empty() {
        return Err(Refusal::new(
            RefusalKind::NoValidFace,
            "no face has 3 or more distinct consecutive corners",
        ));
    }
    let num_real = face_source.len() as u32;
    let num_real_he = origin.len();
    let mut p = Prepared {
        num_input_points: num_points as u32,
        vertex_source,
        origin,
        face_of,
        twin: vec![NONE; num_real_he],
        face_start,
        num_real,
        corner_source,
        face_source,
        isolated: Vec::new(),
        stats,
    };

    let paired = pair_edges(&mut p);
    cut_vertices(&mut p);
    // (A closed mesh has no boundary and needs no pass to find it.)
    if paired < p.origin.len() {
        close_holes(&mut p)?;
    }

    if keep_isolated {
        p.isolated = (0..num_points as u32)
            .filter(|&v| mark[v as usize] == 0)
            .collect();
    }
    Ok(p)
}

/// §2.3: twins only for edges with exactly one half-edge each way. Half-edges are bucketed by
/// their smaller endpoint (counting sort), so both directions of an edge share a bucket; each
/// bucket is sorted, so no input costs more than O(n log n).
/// Returns the number of half-edges that got a twin.
fn pair_edges(p: &mut Prepared) -> usize {
    let n = p.origin.len();
    let nv = p.vertex_source.len();
    let mut start = vec![0u32; nv + 2];
    for f in 0..p.num_real as usize {
        let (s, e) = (p.face_start[f] as usize, p.face_start[f + 1] as usize);
        for h in s..e {
            let (a, b) = (p.origin[h], p.origin[if h + 1 == e { s } else { h + 1 }]);
            start[a.min(b) as usize + 2] += 1;
        }
    }
    for v in 0..nv {
        start[v + 2] += start[v + 1];
    }
    // Entry: (larger endpoint << 32) | (half-edge << 1) | (1 if it runs from the larger one).
    let mut bucket = vec![0u64; n];
    for f in 0..p.num_real as usize {
        let (s, e) = (p.face_start[f] as usize, p.face_start[f + 1] as usize);
        for h in s..e {
            let (a, b) = (p.origin[h], p.origin[if h + 1 == e { s } else { h + 1 }]);
            let (lo, hi, dir) = if a < b { (a, b, 0) } else { (b, a, 1) };
            let slot = &mut start[lo as usize + 1];
            bucket[*slot as usize] = ((hi as u64) << 32) | ((h as u64) << 1) | dir;
            *slot += 1;
        }
    }
    let mut paired = 0;
    // Now bucket v is bucket[start[v]..start[v+1]]. Sorting it puts the entries of one edge
    // next to each other (small buckets, the usual case, sort by insertion).
    for v in 0..nv {
        let b = &mut bucket[start[v] as usize..start[v + 1] as usize];
        sort_bucket(b);
        let mut i = 0;
        while i < b.len() {
            let hi = b[i] >> 32;
            // The group of entries with the same larger endpoint: b[i..j].
            let mut j = i + 1;
            while j < b.len() && b[j] >> 32 == hi {
                j += 1;
            }
            let cnt = j - i;
            if cnt == 2 && (b[i] & 1) != (b[i + 1] & 1) {
                let x = ((b[i] & 0xFFFF_FFFF) >> 1) as usize;
                let y = ((b[i + 1] & 0xFFFF_FFFF) >> 1) as usize;
                p.twin[x] = y as u32;
                p.twin[y] = x as u32;
                paired += 2;
            } else if cnt >= 2 {
                p.stats.unpaired_nonmanifold += cnt as u32;
            }
            i = j;
        }
    }
    paired
}

/// Sorts a bucket: by insertion when small (a handful of entries per vertex is the usual
/// case, where this beats the general sort), else `sort_unstable`.
#[inline]
fn sort_bucket(b: &mut [u64]) {
    if b.len() > 16 {
        b.sort_unstable();
        return;
    }
    for i in 1..b.len() {
        let x = b[i];
        let mut j = i;
        while j > 0 && b[j - 1] > x {
            b[j] = b[j - 1];
            j -= 1;
        }
        b[j] = x;
    }
}

/// §2.4: one fan per vertex; every other fan gets a copy vertex.
fn cut_vertices(p: &mut Prepared) {
    let n = p.origin.len();
    let mut visited = vec![false; n];
    let mut has_fan = vec![false; p.vertex_source.len()];
    for h in 0..n as u32 {
        if visited[h as usize] {
            continue;
        }
        let v = p.origin[h as usize];
        let vv = if !has_fan[v as usize] {
            has_fan[v as usize] = true;
            v
        } else {
            let copy = p.vertex_source.len() as u32;
            p.vertex_source.push(p.vertex_source[v as usize]);
            has_fan.push(true);
            p.stats.fan_copies += 1;
            copy
        };
        // The fan of h: forward (CCW-next = twin(prev(c))) until the ring closes at h or a
        // boundary is hit, then in the second case backward (next(twin(c))) from h to the
        // other boundary. Twins are an involution, so both walks end; the step limits only
        // guard against a broken pairing.
        let mut c = h;
        let mut closed = false;
        for _ in 0..=n {
            visited[c as usize] = true;
            p.origin[c as usize] = vv;
            let t = p.twin[p.prev(c) as usize];
            if t == NONE {
                break;
            }
            if t == h {
                closed = true;
                break;
            }
            c = t;
        }
        if !closed {
            let mut c = h;
            for _ in 0..=n {
                let t = p.twin[c as usize];
                if t == NONE {
                    break;
                }
                c = p.next(t);
                if visited[c as usize] {
                    break;
                }
                visited[c as usize] = true;
                p.origin[c as usize] = vv;
            }
        }
    }
}

/// §2.6: zip slits, then add one hole face per boundary loop.
fn close_holes(p: &mut Prepared) -> Result<(), Refusal> {
    let n = p.origin.len() as u32;
    // The boundary half-edges in increasing order; a closed mesh has none and is done.
    let boundary: Vec<u32> = (0..n).filter(|&h| p.twin[h as usize] == NONE).collect();
    if boundary.is_empty() {
        return Ok(());
    }
    let nv = p.vertex_source.len();
    let mut in_boundary = vec![NONE; nv];
    for &h in &boundary {
        let d = p.dest(h) as usize;
        if in_boundary[d] != NONE {
            return Err(Refusal::new(
                RefusalKind::Internal,
                "vertex cutting left two boundary edges ending at one vertex",
            ));
        }
        in_boundary[d] = h;
    }
    // Zip two-edge holes.
    for &h in &boundary {
        if p.twin[h as usize] != NONE {
            continue;
        }
        let a = p.origin[h as usize];
        let b = p.dest(h);
        let h2 = in_boundary[a as usize];
        if h2 != NONE && h2 != h && p.twin[h2 as usize] == NONE && p.origin[h2 as usize] == b {
            p.twin[h as usize] = h2;
            p.twin[h2 as usize] = h;
            in_boundary[a as usize] = NONE;
            in_boundary[b as usize] = NONE;
            p.stats.zipped_slits += 1;
        }
    }
    // Hole faces. The hole half-edge of boundary h (a→b) runs b→a; after it comes the hole
    // half-edge of the boundary edge ending at a.
    let mut done = vec![false; n as usize];
    for &h in &boundary {
        if p.twin[h as usize] != NONE || done[h as usize] {
            continue;
        }
        let f = p.num_faces_total();
        let mut c = h;
        loop {
            done[c as usize] = true;
            let x = p.origin.len() as u32;
            let d = p.dest(c);
            p.origin.push(d);
            p.face_of.push(f);
            p.twin.push(c);
            p.twin[c as usize] = x;
            let nxt = in_boundary[p.origin[c as usize] as usize];
            if nxt == NONE || done[nxt as usize] {
                if nxt != h {
                    return Err(Refusal::new(
                        RefusalKind::Internal,
                        "a boundary loop does not close",
                    ));
                }
                break;
            }
            c = nxt;
        }
        p.face_start.push(p.origin.len() as u32);
        if p.degree(f) < 3 {
            return Err(Refusal::new(
                RefusalKind::Internal,
                "a hole with fewer than 3 edges remained",
            ));
        }
        p.stats.holes += 1;
    }
    Ok(())
}
