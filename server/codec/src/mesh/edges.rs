//! The outgoing half-edges of every vertex, for the parallelogram predictor (§6.4) in encoder
//! and decoder alike. For each corner c of a real face (in increasing corner order, grouped by
//! c's vertex) it stores the vertices of next(c) and next(next(c)), and of prev(c) unless every
//! face is a triangle, so that both the corner loop of a vertex and the `find_edge` look-up of
//! the across-edge triangle read one short contiguous list instead of chasing corner and face
//! arrays.

use super::facefixer_decode::Connectivity;

pub const NONE: u32 = u32::MAX;

pub struct OutEdges {
    /// Corners at v: entries `start[v]..start[v + 1]`.
    start: Vec<u32>,
    /// `[next(c), next(next(c))]` as vertices; the half-edge runs from v to the first.
    nn: Vec<[u32; 2]>,
    /// prev(c) as a vertex for faces of 3 or 4 corners, NONE for 5 or more; empty when every
    /// face is a triangle (then prev(c) = next(next(c))). A face never repeats a vertex (the
    /// decoder rejects that), so `next2 == prev` exactly for triangles.
    prev: Vec<u32>,
}

/// One corner at a vertex.
#[derive(Clone, Copy)]
pub struct Out {
    pub next: u32,
    pub next2: u32,
    pub prev: u32,
}

impl OutEdges {
    pub fn build(conn: &Connectivity) -> Self {
        let nv = conn.vertex_count as usize;
        let fv = &conn.face_verts;
        let all_triangles = fv.len() == 3 * conn.num_faces();
        // Counting sort by vertex: counts go to start[v + 2], so that after the prefix sum
        // start[v + 1] is v's fill cursor, and after filling it is v's end.
        let mut start = vec![0u32; nv + 2];
        for &v in fv {
            start[v as usize + 2] += 1;
        }
        for v in 2..nv + 2 {
            start[v] += start[v - 1];
        }
        let mut nn: Vec<[u32; 2]> = vec![[0; 2]; fv.len()];
        if all_triangles {
            for f in fv.chunks_exact(3) {
                let [x, y, z] = [f[0], f[1], f[2]];
                for (a, e) in [(x, [y, z]), (y, [z, x]), (z, [x, y])] {
                    let slot = &mut start[a as usize + 1];
                    nn[*slot as usize] = e;
                    *slot += 1;
                }
            }
            start.pop();
            return OutEdges {
                start,
                nn,
                prev: Vec::new(),
            };
        }
        let mut prev = vec![0u32; fv.len()];
        for w in conn.face_start.windows(2) {
            let f = &fv[w[0] as usize..w[1] as usize];
            let n = f.len();
            for k in 0..n {
                let p = match n {
                    3 | 4 => f[(k + n - 1) % n],
                    _ => NONE,
                };
                let slot = &mut start[f[k] as usize + 1];
                nn[*slot as usize] = [f[(k + 1) % n], f[(k + 2) % n]];
                prev[*slot as usize] = p;
                *slot += 1;
            }
        }
        start.pop();
        OutEdges { start, nn, prev }
    }

    /// The corners at v, in increasing corner order.
    #[inline]
    pub fn at(&self, v: u32) -> impl Iterator<Item = Out> + '_ {
        let r = self.start[v as usize] as usize..self.start[v as usize + 1] as usize;
        let prev = if self.prev.is_empty() {
            &[][..]
        } else {
            &self.prev[r.clone()]
        };
        self.nn[r]
            .iter()
            .enumerate()
            .map(move |(k, &[next, next2])| Out {
                next,
                next2,
                prev: if prev.is_empty() { next2 } else { prev[k] },
            })
    }

    /// `next(next(e))`'s vertex for the first corner e at a whose half-edge runs a → b.
    #[inline]
    pub fn across(&self, a: u32, b: u32) -> Option<u32> {
        let r = self.start[a as usize] as usize..self.start[a as usize + 1] as usize;
        self.nn[r].iter().find(|e| e[0] == b).map(|e| e[1])
    }
}
