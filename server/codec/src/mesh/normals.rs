//! Format version 2 for the attributes of a coded mesh (docs/coded-format.md §8.3, §11.9): normals on
//! an integer grid (`nrm m`: every vector is stored as round(m · n/|n|), read back as the
//! integer vector made unit length), and per-corner indices that are constant on every face
//! stored once per face.

/// The smallest grid scale m whose rounding turns no unit vector by more than `degrees`.
///
/// Rounding moves m·n by at most √3/2 (half a unit on each axis), so the angle between n and
/// the stored vector is at most asin(√3 / (2m)).
pub fn scale_for_angle(degrees: f64) -> i32 {
    let sin = degrees.to_radians().sin();
    if sin.is_nan() || sin <= 0.0 {
        return MAX_SCALE;
    }
    ((3f64.sqrt() / (2.0 * sin)).ceil() as i32).clamp(1, MAX_SCALE)
}

/// The largest turn, in degrees, that the grid of scale `m` can give a normal.
pub fn max_turn_degrees(m: i32) -> f64 {
    (3f64.sqrt() / (2.0 * f64::from(m.max(1))))
        .min(1.0)
        .asin()
        .to_degrees()
}

/// The largest scale written: finer than f32 normals are printed anyway.
pub const MAX_SCALE: i32 = 1 << 20;

/// The integer vectors of `values` on the grid of scale `m`; a zero vector stays zero.
pub(crate) fn quantize(values: &[[f32; 3]], m: i32) -> Vec<[i32; 3]> {
    values
        .iter()
        .map(|v| {
            let v = v.map(f64::from);
            let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if !len.is_finite() || len <= 0.0 {
                return [0; 3];
            }
            v.map(|x| (x / len * f64::from(m)).round() as i32)
        })
        .collect()
}

/// The unit vectors of stored integer vectors (a zero vector stays zero).
pub(crate) fn dequantize(stored: &[[i32; 3]]) -> Vec<[f32; 3]> {
    stored
        .iter()
        .map(|q| {
            let q = q.map(f64::from);
            let len = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
            if len == 0.0 {
                [0.0; 3]
            } else {
                q.map(|x| (x / len) as f32)
            }
        })
        .collect()
}

/// The largest angle in degrees between corresponding vectors (zero vectors count as exact).
pub fn max_angle_degrees(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let (x, y) = (x.map(f64::from), y.map(f64::from));
            let dot = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
            let lx = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            let ly = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
            if lx == 0.0 || ly == 0.0 {
                0.0
            } else {
                (dot / (lx * ly)).clamp(-1.0, 1.0).acos().to_degrees()
            }
        })
        .fold(0.0, f64::max)
}

/// A per-corner index (`-1` after every face) as one entry per face, when every face's
/// corners share one entry; `None` otherwise.
pub(crate) fn collapse_constant_faces(per_corner: &[i32]) -> Option<Vec<i32>> {
    let mut out = Vec::new();
    for face in per_corner.split(|&v| v == -1).filter(|f| !f.is_empty()) {
        if face.iter().any(|&v| v != face[0]) {
            return None;
        }
        out.push(face[0]);
    }
    (!out.is_empty()).then_some(out)
}

/// Undoes [`collapse_constant_faces`] for faces of the given degrees.
pub(crate) fn expand_faces(per_face: &[i32], degrees: impl Iterator<Item = usize>) -> Vec<i32> {
    let mut out = Vec::new();
    for (&v, d) in per_face.iter().zip(degrees) {
        out.extend(std::iter::repeat_n(v, d));
        out.push(-1);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_keeps_every_direction_within_the_angle() {
        for degrees in [0.1, 0.5, 1.0, 2.0, 5.0] {
            let m = scale_for_angle(degrees);
            // A dense spiral of directions over the whole sphere.
            let values: Vec<[f32; 3]> = (0..20_000)
                .map(|i| {
                    let z = 1.0 - 2.0 * (i as f64 + 0.5) / 20_000.0;
                    let r = (1.0 - z * z).sqrt();
                    let a = i as f64 * 2.399_963;
                    [(r * a.cos()) as f32, (r * a.sin()) as f32, z as f32]
                })
                .collect();
            let back = dequantize(&quantize(&values, m));
            let worst = max_angle_degrees(&values, &back);
            assert!(
                worst <= degrees,
                "{degrees}°: scale {m} turns a vector by {worst}°"
            );
        }
        assert_eq!(scale_for_angle(1.0), 50);
    }

    #[test]
    fn zero_and_unnormalized_vectors() {
        assert_eq!(
            quantize(&[[0.0, 0.0, 0.0], [0.0, 0.0, -3.0], [1.0, 1.0, 0.0]], 50),
            vec![[0, 0, 0], [0, 0, -50], [35, 35, 0]]
        );
        assert_eq!(
            dequantize(&[[0, 0, 0], [0, 0, -50]]),
            vec![[0.0, 0.0, 0.0], [0.0, 0.0, -1.0]]
        );
    }

    #[test]
    fn constant_faces_collapse_and_expand() {
        let index = [4, 4, 4, -1, 7, 7, 7, 7, -1];
        let per_face = collapse_constant_faces(&index).unwrap();
        assert_eq!(per_face, vec![4, 7]);
        assert_eq!(expand_faces(&per_face, [3, 4].into_iter()), index);
        assert_eq!(collapse_constant_faces(&[1, 1, 2, -1]), None);
        assert_eq!(collapse_constant_faces(&[]), None);
    }
}
