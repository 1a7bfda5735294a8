//! Predictors (spec §6.3, §6.4). Points are decoded in the order N−1, N−2, …, 0; a predictor
//! for point i may only read points j > i. `pred 0` is delta (P_i = q_{i+1}); `pred 1` is
//! multi-parallelogram prediction over the decoded faces, with delta as fallback.

use super::edges::{OutEdges, NONE};
use super::error::DecodeError;
use super::quantize::QMAX;

/// Grid coordinates are i32 (|q| ≤ 2^30); predictions are i64 because a parallelogram
/// candidate q[n1] + q[p1] − q[o] can reach 3·2^30.
pub trait Predictor<const D: usize> {
    fn predict(&self, i: usize, q: &[[i32; D]]) -> [i64; D];
}

pub struct Delta;

impl<const D: usize> Predictor<D> for Delta {
    #[inline]
    fn predict(&self, i: usize, q: &[[i32; D]]) -> [i64; D] {
        q[i + 1].map(i64::from)
    }
}

/// Multi-parallelogram prediction: average of the quad and triangle parallelogram candidates
/// of vertex i's corners whose vertices are already known. Isolated vertices (ids ≥
/// `connected`) and vertices without a candidate use delta.
pub struct Parallelogram<'a> {
    pub edges: &'a OutEdges,
    pub connected: u32,
}

impl Predictor<3> for Parallelogram<'_> {
    #[inline]
    fn predict(&self, i: usize, q: &[[i32; 3]]) -> [i64; 3] {
        if i as u32 >= self.connected {
            return q[i + 1].map(i64::from);
        }
        let iv = i as u32;
        let mut sum = [0i64; 3];
        let mut k = 0i64;
        // Known means decoded already: id > i. `prev` is NONE (> every id) for faces of 5 or
        // more corners, which give no candidate, so it is tested first.
        for c in self.edges.at(iv) {
            let (n1, p1) = (c.next, c.prev);
            if p1 == NONE || n1 <= iv || p1 <= iv {
                continue;
            }
            let o = if c.next2 != p1 {
                // A quad: the corner opposite c.
                c.next2
            } else {
                // A triangle: the vertex after n1 in the real face across p1 → n1.
                match self.edges.across(p1, n1) {
                    Some(o) => o,
                    None => continue,
                }
            };
            if o <= iv {
                continue;
            }
            let (a, b, d) = (q[n1 as usize], q[p1 as usize], q[o as usize]);
            for j in 0..3 {
                sum[j] += a[j] as i64 + b[j] as i64 - d[j] as i64;
            }
            k += 1;
        }
        if k == 0 {
            return q[i + 1].map(i64::from);
        }
        // (2Σ + k) div 2k, floor division; a shift when 2k is a power of two (k = 1, 2, 4:
        // the usual counts), which is the same floor for negative values too.
        if k & (k - 1) == 0 {
            let sh = (2 * k).trailing_zeros();
            sum.map(|s| (2 * s + k) >> sh)
        } else {
            sum.map(|s| (2 * s + k).div_euclid(2 * k))
        }
    }
}

/// A residual as written: within ±2^24, so that the f32 of the MFVec3f / MFVec2f that holds it
/// is exact ([`crate::F32_EXACT_INT`]).
#[inline]
fn written(r: i64) -> Option<i32> {
    crate::fits_f32_exactly(r).then_some(r as i32)
}

/// Residuals r_i = q_i − P_i for i = 0..N−2. `None` if one is beyond ±2^24.
pub fn residuals<const D: usize, P: Predictor<D> + ?Sized>(
    q: &[[i32; D]],
    pred: &P,
) -> Option<Vec<[i32; D]>> {
    let n = q.len();
    let mut out = Vec::with_capacity(n.saturating_sub(1));
    for i in 0..n.saturating_sub(1) {
        let p = pred.predict(i, q);
        let mut r = [0i32; D];
        for d in 0..D {
            r[d] = written(q[i][d] as i64 - p[d])?;
        }
        out.push(r);
    }
    Some(out)
}

/// What [`delta_and_parallelogram`] finds. Each is `None` if one of its residuals is beyond
/// ±2^24; the costs equal [`cost`] of the full residual vectors.
pub struct BothCosts {
    /// The cost of the delta residuals, which are not stored (cheap to recompute if delta wins).
    pub delta: Option<f64>,
    /// The parallelogram residuals with their cost.
    pub parallelogram: Option<(f64, Vec<[i32; 3]>)>,
}

/// The `Auto` choice in one pass over the vertices, without a second residual vector.
pub fn delta_and_parallelogram(q: &[[i32; 3]], par: &Parallelogram) -> BothCosts {
    let m = q.len().saturating_sub(1);
    let (mut hd, mut hp) = (Histogram::new(), Histogram::new());
    let (mut delta_ok, mut par_ok) = (true, true);
    let mut out = Vec::with_capacity(m);
    for i in 0..m {
        let (qi, qn) = (q[i], q[i + 1]);
        let p = par.predict(i, q);
        for d in 0..3 {
            match written(qi[d] as i64 - qn[d] as i64) {
                Some(v) => hd.add(v),
                None => delta_ok = false,
            }
        }
        if par_ok {
            let mut r = [0i32; 3];
            for d in 0..3 {
                match written(qi[d] as i64 - p[d]) {
                    Some(v) => r[d] = v,
                    None => par_ok = false,
                }
            }
            for v in r {
                hp.add(v);
            }
            out.push(r);
        }
    }
    let n = m * 3;
    BothCosts {
        delta: delta_ok.then(|| hd.bits(n)),
        parallelogram: par_ok.then(|| (hp.bits(n), out)),
    }
}

/// Rebuilds grid coordinates from residuals (N−1 of them; q_{N−1} = 0). A residual beyond
/// ±2^24 is an error: no f32 field holds it exactly.
pub fn reconstruct<const D: usize, P: Predictor<D> + ?Sized>(
    residuals: &[[i32; D]],
    pred: &P,
    field: &'static str,
) -> Result<Vec<[i32; D]>, DecodeError> {
    let n = residuals.len() + 1;
    let mut q = vec![[0i32; D]; n];
    for i in (0..n - 1).rev() {
        let p = pred.predict(i, &q);
        for d in 0..D {
            let r = residuals[i][d];
            if !crate::fits_f32_exactly(r as i64) {
                return Err(DecodeError::at(
                    field,
                    i,
                    format!(
                        "residual {r} is {}",
                        crate::FloatIntError::NotExact.reason()
                    ),
                ));
            }
            let v = p[d] + r as i64;
            if v.abs() > QMAX {
                return Err(DecodeError::at(
                    field,
                    i,
                    format!("grid coordinate {v} is outside ±2^30"),
                ));
            }
            q[i][d] = v as i32;
        }
    }
    Ok(q)
}

/// Counts of residual values: an array for small ones, a map for the rest.
struct Histogram {
    small: Vec<u64>,
    large: std::collections::HashMap<i32, u64>,
}

impl Histogram {
    const SMALL: i32 = 1024;
    fn new() -> Self {
        Histogram {
            small: vec![0u64; (2 * Self::SMALL + 1) as usize],
            large: std::collections::HashMap::new(),
        }
    }
    #[inline]
    fn add(&mut self, v: i32) {
        if v.unsigned_abs() <= Self::SMALL as u32 {
            self.small[(v + Self::SMALL) as usize] += 1;
        } else {
            *self.large.entry(v).or_insert(0) += 1;
        }
    }
    /// Order-0 entropy in bits of the `n` counted values. The terms are summed in increasing
    /// order of their counts, so the result depends only on the multiset of counts: two
    /// residual sets with the same counts tie exactly (and delta wins), whatever their values
    /// and whatever the map's iteration order.
    fn bits(&self, n: usize) -> f64 {
        let n = n as f64;
        let mut counts: Vec<u64> = self
            .small
            .iter()
            .copied()
            .filter(|&c| c > 0)
            .chain(self.large.values().copied())
            .collect();
        counts.sort_unstable();
        counts
            .iter()
            .map(|&c| c as f64 * (n / c as f64).log2())
            .sum()
    }
}

/// Order-0 entropy (bits) of the residual values: the size estimate used to choose `pred`.
pub fn cost<const D: usize>(r: &[[i32; D]]) -> f64 {
    let mut h = Histogram::new();
    for &v in r.iter().flatten() {
        h.add(v);
    }
    h.bits(r.len() * D)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_beyond_the_grid_limit_are_rejected() {
        // Each residual fits an f32 field exactly, but 65 of them add up beyond ±2^30.
        let e = reconstruct(&vec![[1 << 24]; 65], &Delta, "coord.point").unwrap_err();
        assert!(e.message.contains("outside"), "{e}");
    }
}
