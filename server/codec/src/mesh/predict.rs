//! Predictors (spec §6.3, §6.4). Points are decoded in the order N−1, N−2, …, 0; a predictor
//! for point i may only read points j > i. `pred 0` is delta (P_i = q_{i+1}); `pred 1` is
//! multi-parallelogram prediction over the decoded faces, with delta as fallback.

use super::error::DecodeError;
use super::quantize::QMAX;
use super::rings::Adjacency;

pub trait Predictor<const D: usize> {
    fn predict(&self, i: usize, q: &[[i64; D]]) -> [i64; D];
}

pub struct Delta;

impl<const D: usize> Predictor<D> for Delta {
    #[inline]
    fn predict(&self, i: usize, q: &[[i64; D]]) -> [i64; D] {
        q[i + 1]
    }
}

/// Multi-parallelogram prediction: average of the quad and triangle parallelogram candidates
/// of vertex i's corners whose vertices are already known. Isolated vertices (ids ≥
/// `connected`) and vertices without a candidate use delta.
pub struct Parallelogram<'a> {
    pub adj: &'a Adjacency<'a>,
    pub connected: u32,
}

impl Predictor<3> for Parallelogram<'_> {
    fn predict(&self, i: usize, q: &[[i64; 3]]) -> [i64; 3] {
        if i as u32 >= self.connected {
            return q[i + 1];
        }
        let a = self.adj;
        let known = |v: u32| v as usize > i;
        let mut sum = [0i64; 3];
        let mut k = 0i64;
        for &c in a.corners_at(i as u32) {
            let n1 = a.vertex(a.next(c));
            let p1 = a.vertex(a.prev(c));
            if !known(n1) || !known(p1) {
                continue;
            }
            let o = match a.small_degree(c) {
                4 => a.vertex(a.next(a.next(c))),
                3 => match a.find_edge(p1, n1) {
                    Some(e) => a.vertex(a.next(a.next(e))),
                    None => continue,
                },
                _ => continue,
            };
            if !known(o) {
                continue;
            }
            for d in 0..3 {
                sum[d] += q[n1 as usize][d] + q[p1 as usize][d] - q[o as usize][d];
            }
            k += 1;
        }
        if k == 0 {
            return q[i + 1];
        }
        let mut p = [0i64; 3];
        for d in 0..3 {
            p[d] = (2 * sum[d] + k).div_euclid(2 * k);
        }
        p
    }
}

/// Residuals r_i = q_i − P_i for i = 0..N−2. `None` if one does not fit in i32.
pub fn residuals<const D: usize, P: Predictor<D> + ?Sized>(q: &[[i64; D]], pred: &P) -> Option<Vec<[i32; D]>> {
    let n = q.len();
    let mut out = Vec::with_capacity(n.saturating_sub(1));
    for i in 0..n.saturating_sub(1) {
        let p = pred.predict(i, q);
        let mut r = [0i32; D];
        for d in 0..D {
            r[d] = i32::try_from(q[i][d] - p[d]).ok()?;
        }
        out.push(r);
    }
    Some(out)
}

/// Rebuilds grid coordinates from residuals (N−1 of them; q_{N−1} = 0).
pub fn reconstruct<const D: usize, P: Predictor<D> + ?Sized>(
    residuals: &[[i32; D]],
    pred: &P,
    field: &'static str,
) -> Result<Vec<[i64; D]>, DecodeError> {
    let n = residuals.len() + 1;
    let mut q = vec![[0i64; D]; n];
    for i in (0..n - 1).rev() {
        let p = pred.predict(i, &q);
        for d in 0..D {
            let v = p[d] + residuals[i][d] as i64;
            if v.abs() > QMAX {
                return Err(DecodeError::at(
                    field,
                    i,
                    format!("grid coordinate {v} is outside ±2^30"),
                ));
            }
            q[i][d] = v;
        }
    }
    Ok(q)
}

/// Order-0 entropy (bits) of the residual values: the size estimate used to choose `pred`.
pub fn cost<const D: usize>(r: &[[i32; D]]) -> f64 {
    const SMALL: i32 = 1024;
    let mut small = vec![0u64; (2 * SMALL + 1) as usize];
    let mut large: std::collections::HashMap<i32, u64> = std::collections::HashMap::new();
    for &v in r.iter().flatten() {
        if v.abs() <= SMALL {
            small[(v + SMALL) as usize] += 1;
        } else {
            *large.entry(v).or_insert(0) += 1;
        }
    }
    let n = (r.len() * D) as f64;
    small
        .iter()
        .chain(large.values())
        .filter(|&&c| c > 0)
        .map(|&c| c as f64 * (n / c as f64).log2())
        .sum()
}
