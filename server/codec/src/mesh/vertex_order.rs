//! Order-preserving coding (docs/coded-format.md §7.1, field `order`): the decoder's vertex
//! order mapped back to the order of the coded IndexedFaceSet, for meshes whose vertex numbers
//! something else relies on (a shared or routed Coordinate, per-vertex values bound with IS).
//!
//! The field stores, for the decoded vertices 0 … M−1 (copies removed), their output positions
//! p_i as gaps: w_i = p_i − p_{i−1} − 1 with p_{−1} = −1, so a decoder order that follows the
//! original one is all zeros. Of the predictors measured on the corpus (gap from the previous,
//! from the smallest unused, from the largest so far, from the latest decoded neighbour), the
//! previous one gave the smallest gzip (docs/coded-format.md §11.12).

use super::error::DecodeError;

/// The stored gaps of the permutation `position` (decoded vertex → output vertex).
pub fn gaps(position: &[u32]) -> Vec<i32> {
    let mut previous = -1i64;
    position
        .iter()
        .map(|&p| {
            let gap = p as i64 - previous - 1;
            previous = p as i64;
            gap as i32
        })
        .collect()
}

/// Reads the stored gaps back into the permutation of `m` vertices; anything that is not
/// exactly a permutation of 0 … m−1 is an error naming the entry.
pub fn positions(stored: &[i32], m: usize) -> Result<Vec<u32>, DecodeError> {
    let mut seen = vec![false; m];
    let mut again = |p: usize| std::mem::replace(&mut seen[p], true);
    read_gaps(stored, m, m, ("vertex", ""), &mut again)
}

/// Reads the stored gaps of a node whose Coordinate is another node's (§7.3) back into the
/// indices of its `m` vertices there: distinct and below `bound`, the other node's point count.
pub fn indices(stored: &[i32], m: usize, bound: usize) -> Result<Vec<u32>, DecodeError> {
    // A set, not a flag per point: `bound` may be far larger than the mesh.
    let mut seen = std::collections::HashSet::with_capacity(m);
    let mut again = |p: usize| !seen.insert(p);
    read_gaps(
        stored,
        m,
        bound,
        ("point", "the shared Coordinate's "),
        &mut again,
    )
}

/// `m` distinct values below `bound` from their stored gaps; `again` marks a value and says
/// whether it was marked before; `(noun, range_owner)` word the errors.
fn read_gaps(
    stored: &[i32],
    m: usize,
    bound: usize,
    (noun, range_owner): (&str, &str),
    again: &mut dyn FnMut(usize) -> bool,
) -> Result<Vec<u32>, DecodeError> {
    if stored.len() != m {
        return Err(DecodeError::whole(
            "order",
            format!(
                "holds {} entries, but the mesh has {m} vertices",
                stored.len()
            ),
        ));
    }
    let limit = bound.min(u32::MAX as usize);
    let mut previous = -1i64;
    let mut out = Vec::with_capacity(m);
    for (i, &gap) in stored.iter().enumerate() {
        let p = previous + 1 + gap as i64;
        if p < 0 || p >= limit as i64 {
            return Err(DecodeError::at(
                "order",
                i,
                format!(
                    "gives {noun} {p}, outside {range_owner}0 … {}",
                    limit as i64 - 1
                ),
            ));
        }
        if again(p as usize) {
            return Err(DecodeError::at(
                "order",
                i,
                format!("gives {noun} {p} a second time"),
            ));
        }
        out.push(p as u32);
        previous = p;
    }
    Ok(out)
}

/// `values` (one per decoded vertex) moved to their output positions.
pub fn permuted<T: Copy + Default>(values: &[T], position: &[u32]) -> Vec<T> {
    let mut out = vec![T::default(); values.len()];
    for (v, &p) in values.iter().zip(position) {
        out[p as usize] = *v;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_identity_is_all_zeros_and_gaps_read_back() {
        assert_eq!(gaps(&[0, 1, 2, 3]), vec![0, 0, 0, 0]);
        assert_eq!(gaps(&[2, 0, 3, 1]), vec![2, -3, 2, -3]);
        assert_eq!(positions(&[2, -3, 2, -3], 4).unwrap(), vec![2, 0, 3, 1]);
        assert_eq!(
            permuted(&['a', 'b', 'c', 'd'], &[2, 0, 3, 1]),
            vec!['b', 'd', 'a', 'c']
        );
    }

    #[test]
    fn what_is_not_a_permutation_is_an_error() {
        let err = |s: &[i32], m| positions(s, m).unwrap_err().to_string();
        assert!(
            err(&[0, 0], 3).contains("holds 2 entries"),
            "{}",
            err(&[0, 0], 3)
        );
        assert!(err(&[0, 5, 0], 3).contains("outside"));
        assert!(err(&[1, -2, -1], 3).contains("a second time"));
        assert!(err(&[-2], 1).contains("outside"));
    }

    #[test]
    fn indices_into_a_shared_coordinate_may_skip_and_go_back() {
        assert_eq!(gaps(&[7, 2, 9]), vec![7, -6, 6]);
        assert_eq!(indices(&[7, -6, 6], 3, 10).unwrap(), vec![7, 2, 9]);
        let err = |s: &[i32], bound| indices(s, s.len(), bound).unwrap_err().to_string();
        assert!(
            err(&[7, -6, 6], 9).contains("gives point 9, outside the shared Coordinate's 0 … 8")
        );
        assert!(err(&[3, -1], 9).contains("gives point 3 a second time"));
        assert!(err(&[-2], 9).contains("outside"));
    }
}
