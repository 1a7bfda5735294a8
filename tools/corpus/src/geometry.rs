//! Comparing meshes as polygons, for round-trip tests: the decoded faces must be the original
//! faces (position cycles within a tolerance), one to one.

use std::collections::HashMap;

/// Faces as the coder keeps them: consecutive repeated corners removed (cyclically), faces with
/// fewer than 3 corners dropped. Each face is its corners' positions.
pub fn faces(points: &[[f64; 3]], coord_index: &[i32]) -> Vec<Vec<[f64; 3]>> {
    let mut out = Vec::new();
    for run in coord_index.split(|&i| i == -1) {
        let mut f: Vec<i32> = Vec::new();
        for &v in run {
            if f.last() != Some(&v) {
                f.push(v);
            }
        }
        while f.len() > 1 && f.first() == f.last() {
            f.pop();
        }
        if f.len() >= 3 {
            out.push(f.iter().map(|&v| points[v as usize]).collect());
        }
    }
    out
}

pub fn close(a: &[f64; 3], b: &[f64; 3], tol: f64) -> bool {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt() <= tol
}

/// Whether a decoded face is an original face: same corner count, corners within `tol` in the
/// same cyclic order (any starting corner).
pub fn same_face(o: &[[f64; 3]], d: &[[f64; 3]], tol: f64) -> bool {
    let n = o.len();
    n == d.len() && (0..n).any(|r| (0..n).all(|j| close(&o[(j + r) % n], &d[j], tol)))
}

/// Whether the decoded faces are the original ones, one to one (a bipartite matching over the
/// faces whose centroids are near, so faces that quantization made alike still pair up).
pub fn same_polygons(
    original: &[Vec<[f64; 3]>],
    decoded: &[Vec<[f64; 3]>],
    tol: f64,
) -> Result<(), String> {
    if original.len() != decoded.len() {
        return Err(format!("{} faces became {}", original.len(), decoded.len()));
    }
    let cell = (tol * 4.0).max(1e-9);
    let key = |f: &Vec<[f64; 3]>| {
        let n = f.len() as f64;
        let c = f.iter().fold([0.0; 3], |s, p| {
            [s[0] + p[0] / n, s[1] + p[1] / n, s[2] + p[2] / n]
        });
        c.map(|x| (x / cell).floor() as i64)
    };
    let mut buckets: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, f) in original.iter().enumerate() {
        buckets.entry(key(f)).or_default().push(i);
    }
    let candidates: Vec<Vec<usize>> = decoded
        .iter()
        .map(|d| {
            let k = key(d);
            let mut c = Vec::new();
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        for &i in buckets
                            .get(&[k[0] + dx, k[1] + dy, k[2] + dz])
                            .map_or(&[][..], |v| v)
                        {
                            if same_face(&original[i], d, tol) {
                                c.push(i);
                            }
                        }
                    }
                }
            }
            c
        })
        .collect();
    if let Some(d) = candidates.iter().position(|c| c.is_empty()) {
        return Err(format!(
            "decoded face {:?} matches no original face (tolerance {tol})",
            decoded[d]
        ));
    }
    // Kuhn's augmenting paths, iteratively, starting from the exact greedy choice.
    let mut owner: Vec<Option<usize>> = vec![None; original.len()];
    for d in 0..decoded.len() {
        if let Some(&i) = candidates[d].iter().find(|&&i| owner[i].is_none()) {
            owner[i] = Some(d);
            continue;
        }
        let mut seen = vec![false; original.len()];
        if !augment(d, &candidates, &mut owner, &mut seen) {
            return Err(format!(
                "decoded face {:?} has no original face left to pair with",
                decoded[d]
            ));
        }
    }
    Ok(())
}

fn augment(
    d: usize,
    candidates: &[Vec<usize>],
    owner: &mut [Option<usize>],
    seen: &mut [bool],
) -> bool {
    for &i in &candidates[d] {
        if seen[i] {
            continue;
        }
        seen[i] = true;
        if owner[i].is_none_or(|other| augment(other, candidates, owner, seen)) {
            owner[i] = Some(d);
            return true;
        }
    }
    false
}
