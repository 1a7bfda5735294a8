//! Corner adjacency on the *decoded* mesh (shared by encoder and decoder): corners around each
//! vertex, half-edge lookup, twins and corner rings (spec §5.1). A corner is an index into
//! `Connectivity::face_verts`; its half-edge runs from its vertex to the next corner's vertex.

use super::error::DecodeError;
use super::facefixer_decode::Connectivity;

pub const NONE: u32 = u32::MAX;

pub struct Adjacency<'a> {
    pub conn: &'a Connectivity,
    /// Next and previous corner of each corner in its face.
    pub nextc: Vec<u32>,
    pub prevc: Vec<u32>,
    /// Corners at vertex v: `vcorners[vstart[v]..vstart[v+1]]`, in increasing corner order
    /// (that is increasing (face, position)).
    pub vstart: Vec<u32>,
    pub vcorners: Vec<u32>,
}

impl<'a> Adjacency<'a> {
    /// Builds the adjacency of the real faces. With `check_edges`, rejects a mesh in which a
    /// directed edge is used twice (no valid stream decodes to one). Corner rings need that
    /// check. (The parallelogram predictor, which needs no such check because it takes the
    /// first matching edge in encoder and decoder alike, uses `edges::OutEdges` instead.)
    pub fn build(conn: &'a Connectivity, check_edges: bool) -> Result<Self, DecodeError> {
        let nv = conn.vertex_count as usize;
        let nc = conn.face_verts.len();
        let mut nextc = Vec::with_capacity(nc);
        let mut prevc = Vec::with_capacity(nc);
        for j in 0..conn.num_faces() {
            let (s, e) = (conn.face_start[j], conn.face_start[j + 1]);
            for c in s..e {
                nextc.push(if c + 1 == e { s } else { c + 1 });
                prevc.push(if c == s { e - 1 } else { c - 1 });
            }
        }
        let mut vstart = vec![0u32; nv + 1];
        for &v in &conn.face_verts {
            vstart[v as usize + 1] += 1;
        }
        for v in 0..nv {
            vstart[v + 1] += vstart[v];
        }
        let mut fill = vstart.clone();
        let mut vcorners = vec![0u32; nc];
        for (c, &v) in conn.face_verts.iter().enumerate() {
            vcorners[fill[v as usize] as usize] = c as u32;
            fill[v as usize] += 1;
        }
        let adj = Adjacency {
            conn,
            nextc,
            prevc,
            vstart,
            vcorners,
        };
        if !check_edges {
            return Ok(adj);
        }
        let mut mark = vec![NONE; nv];
        for v in 0..nv {
            for &c in adj.corners_at(v as u32) {
                let d = adj.vertex(adj.next(c));
                if mark[d as usize] == v as u32 {
                    return Err(DecodeError::whole(
                        "coordIndex",
                        format!(
                            "the decoded mesh uses the edge {v}→{d} twice in the same direction"
                        ),
                    ));
                }
                mark[d as usize] = v as u32;
            }
        }
        Ok(adj)
    }

    #[inline]
    pub fn corners_at(&self, v: u32) -> &[u32] {
        &self.vcorners[self.vstart[v as usize] as usize..self.vstart[v as usize + 1] as usize]
    }
    #[inline]
    pub fn vertex(&self, c: u32) -> u32 {
        self.conn.face_verts[c as usize]
    }
    #[inline]
    pub fn next(&self, c: u32) -> u32 {
        self.nextc[c as usize]
    }
    #[inline]
    pub fn prev(&self, c: u32) -> u32 {
        self.prevc[c as usize]
    }
    /// The corner at `a` whose half-edge runs a→b in a real face.
    #[inline]
    pub fn find_edge(&self, a: u32, b: u32) -> Option<u32> {
        self.corners_at(a)
            .iter()
            .copied()
            .find(|&c| self.vertex(self.next(c)) == b)
    }
    /// For every corner, the corner of its twin half-edge (NONE on a boundary).
    pub fn twins(&self) -> Vec<u32> {
        (0..self.conn.face_verts.len() as u32)
            .map(|c| {
                let a = self.vertex(c);
                let b = self.vertex(self.next(c));
                self.find_edge(b, a).unwrap_or(NONE)
            })
            .collect()
    }
}

/// The corner ring of every connected vertex (§5.1), as CSR lists.
pub struct Rings {
    pub start: Vec<u32>,
    pub corners: Vec<u32>,
    /// Whether the vertex lies on a boundary (its ring does not close).
    pub boundary: Vec<bool>,
}

impl Rings {
    pub fn ring(&self, v: u32) -> &[u32] {
        &self.corners[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }
}

/// CCW-next of corner c = the corner at c's vertex across the edge coming into c
/// (`twin(prev(c))`); CCW-previous = `next(twin(c))`.
pub fn rings(adj: &Adjacency, twins: &[u32]) -> Result<Rings, DecodeError> {
    let nv = adj.conn.vertex_count as usize;
    let mut start = Vec::with_capacity(nv + 1);
    let mut corners = Vec::with_capacity(adj.vcorners.len());
    let mut boundary = Vec::with_capacity(nv);
    start.push(0);
    for v in 0..nv as u32 {
        let at = adj.corners_at(v);
        let first = at[0];
        let deg = at.len();
        // Walk backwards to the boundary, or once round.
        let mut c = first;
        let mut is_boundary = false;
        for _ in 0..deg {
            let t = twins[c as usize];
            if t == NONE {
                is_boundary = true;
                break;
            }
            let p = adj.next(t);
            if p == first {
                break;
            }
            c = p;
        }
        let s = if is_boundary { c } else { first };
        let mut c = s;
        let mut n = 0;
        loop {
            corners.push(c);
            n += 1;
            let t = twins[adj.prev(c) as usize];
            if t == NONE || t == s || n > deg {
                break;
            }
            c = t;
        }
        if n != deg {
            return Err(DecodeError::whole(
                "coordIndex",
                format!(
                    "decoded vertex {v} is not manifold: its ring has {n} of its {deg} corners"
                ),
            ));
        }
        boundary.push(is_boundary);
        start.push(corners.len() as u32);
    }
    Ok(Rings {
        start,
        corners,
        boundary,
    })
}
