//! Uniform quantization on an anchored grid (spec §6.1, §6.2, §6.7) and the decimal grid of
//! the lossless mode. All arithmetic is f64 on f32 inputs; outputs are rounded to f32.

/// Largest |grid coordinate| a coded mesh may use (decoders reject larger values).
pub const QMAX: i64 = 1 << 30;

/// A quantization grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grid {
    /// `x = f32(anchor + q·step)`; the `pos`/`tex` field holds `step` (> 0).
    Step(f32),
    /// Lossless decimal grid with spacing 10^-d (d in 1..=9); the field holds `-d`.
    /// `x = f32((rha(anchor·10^d) + q) / 10^d)`.
    Decimal(u32),
}

impl Grid {
    /// The value of the `pos` / `tex` field.
    pub fn field_value(self) -> f32 {
        match self {
            Grid::Step(s) => s,
            Grid::Decimal(d) => -(d as f32),
        }
    }
    /// Interprets a `pos` / `tex` field: `Ok(None)` means raw values.
    pub fn from_field(v: f32) -> Result<Option<Grid>, String> {
        if v == 0.0 {
            Ok(None)
        } else if v.is_finite() && v > 0.0 {
            Ok(Some(Grid::Step(v)))
        } else if v.is_finite() && v < 0.0 && v.fract() == 0.0 && v >= -9.0 {
            Ok(Some(Grid::Decimal((-v) as u32)))
        } else {
            Err(format!(
                "{v} is not a step: expected 0, a positive step or -d for d in 1..9"
            ))
        }
    }
}

/// Round half away from zero.
#[inline]
pub fn rha(x: f64) -> f64 {
    x.round()
}

/// The step for `bits` bits (1..=24): largest coordinate range / (2^bits − 1), rounded to f32;
/// 1 when the range is 0; never below the f32 spacing 2^-23·max|v| of the values.
pub fn step_for_bits<const D: usize>(values: &[[f32; D]], bits: u32) -> f32 {
    let bits = bits.clamp(1, 24);
    let mut range = 0f64;
    let mut maxabs = 0f64;
    // One pass for all coordinates (min and max do not depend on the order).
    let (mut lo, mut hi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
    for v in values {
        for c in 0..D {
            let x = v[c] as f64;
            lo[c] = lo[c].min(x);
            hi[c] = hi[c].max(x);
            maxabs = maxabs.max(x.abs());
        }
    }
    for c in 0..D {
        if hi[c] >= lo[c] {
            range = range.max(hi[c] - lo[c]);
        }
    }
    if range == 0.0 {
        return 1.0;
    }
    let step = (range / ((1u64 << bits) - 1) as f64) as f32;
    let spacing = (maxabs * (2f64).powi(-23)) as f32;
    if step < spacing {
        spacing
    } else {
        step
    }
}

#[inline]
fn pow10(d: u32) -> f64 {
    10f64.powi(d as i32)
}

/// Grid coordinates of `values` relative to `anchor`. `None` if one is out of range.
/// Grid coordinates are i32: |q| ≤ QMAX = 2^30 by the format's limit.
pub fn to_grid<const D: usize>(
    values: &[[f32; D]],
    anchor: [f32; D],
    grid: Grid,
) -> Option<Vec<[i32; D]>> {
    let mut out = Vec::with_capacity(values.len());
    for v in values {
        let mut q = [0i32; D];
        for c in 0..D {
            let x = match grid {
                Grid::Step(s) => rha((v[c] as f64 - anchor[c] as f64) / s as f64),
                Grid::Decimal(d) => {
                    let p = pow10(d);
                    rha(v[c] as f64 * p) - rha(anchor[c] as f64 * p)
                }
            };
            // Also rejects NaN.
            if x.is_nan() || x.abs() > QMAX as f64 {
                return None;
            }
            q[c] = x as i32;
        }
        out.push(q);
    }
    Some(out)
}

/// The decoded value of grid coordinates `q`.
#[inline]
pub fn from_grid<const D: usize>(q: [i32; D], anchor: [f32; D], grid: Grid) -> [f32; D] {
    let mut x = [0f32; D];
    for c in 0..D {
        x[c] = match grid {
            Grid::Step(s) => (anchor[c] as f64 + q[c] as f64 * s as f64) as f32,
            Grid::Decimal(d) => {
                let p = pow10(d);
                ((rha(anchor[c] as f64 * p) + q[c] as f64) / p) as f32
            }
        };
    }
    x
}

/// Largest Euclidean distance between values and their decoded grid points.
pub fn max_error<const D: usize>(
    values: &[[f32; D]],
    q: &[[i32; D]],
    anchor: [f32; D],
    grid: Grid,
) -> f64 {
    let mut worst = 0f64;
    for (v, &qq) in values.iter().zip(q) {
        let y = from_grid(qq, anchor, grid);
        let mut s = 0f64;
        for c in 0..D {
            let d = v[c] as f64 - y[c] as f64;
            s += d * d;
        }
        worst = worst.max(s);
    }
    // sqrt is monotonic, so the root of the largest square is the largest root.
    worst.sqrt()
}

/// Whether every value decodes to exactly itself (`==` on f32, so −0 matches 0).
pub fn exact<const D: usize>(
    values: &[[f32; D]],
    q: &[[i32; D]],
    anchor: [f32; D],
    grid: Grid,
) -> bool {
    values
        .iter()
        .zip(q)
        .all(|(v, &qq)| from_grid(qq, anchor, grid) == *v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The values the position interpolator's decoder gives for the same anchor and grid
    /// coordinates (tests/interp_examples.rs): one rule for the decimal grid, where the anchor
    /// itself decodes on the grid.
    #[test]
    fn the_decimal_grid_anchor_decodes_on_the_grid() {
        let anchor = [0.1237f32, -2.0004, 5.0];
        let grid = Grid::Decimal(3);
        assert_eq!(from_grid([0, 0, 0], anchor, grid), [0.124, -2.0, 5.0]);
        assert_eq!(from_grid([1, -1, 0], anchor, grid), [0.125, -2.001, 5.0]);
    }
}
