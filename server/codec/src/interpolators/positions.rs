//! PositionInterpolator values (spec §7.2): a uniform grid anchored at the first value, with
//! `pos = R/(2^k − 1)` from the largest coordinate range R, delta coded.

use super::errors::{DecodeError, Refusal};
use super::key_scale::INT_LIMIT;
use super::CodedNumber;

/// The largest per-coordinate range of the values, and their largest magnitude.
fn extent(vals: &[[f32; 3]]) -> (f64, f64) {
    let mut range: f64 = 0.0;
    let mut max_abs: f64 = 0.0;
    for c in 0..3 {
        let lo = vals
            .iter()
            .map(|v| v[c] as f64)
            .fold(f64::INFINITY, f64::min);
        let hi = vals
            .iter()
            .map(|v| v[c] as f64)
            .fold(f64::NEG_INFINITY, f64::max);
        range = range.max(hi - lo);
        max_abs = max_abs.max(lo.abs()).max(hi.abs());
    }
    (range, max_abs)
}

/// `pos` for `bits` (spec §6.1/§7.2): R/(2^bits − 1), 1 if R = 0, never below the f32 spacing
/// of the largest |value|, rounded to f32.
pub(crate) fn step_for_bits(vals: &[[f32; 3]], bits: u32) -> f32 {
    let (range, max_abs) = extent(vals);
    if range == 0.0 {
        return 1.0;
    }
    let step = range / ((1u64 << bits) - 1) as f64;
    let floor = (max_abs * (2f64).powi(-23)) as f32 as f64;
    let step = step.max(floor) as f32;
    if step > 0.0 && step.is_finite() {
        step
    } else {
        f32::MIN_POSITIVE
    }
}

/// The residual `q − prev` of value `index`, which must be exact in f32 (|Δq| ≤ 2^24: the
/// keyValue field is MFVec3f); `OutOfRange` otherwise, and the caller stores the values raw.
fn residual(q: i64, prev: i64, index: usize) -> Result<CodedNumber, Refusal> {
    let d = q - prev;
    if crate::fits_f32_exactly(d) {
        Ok(CodedNumber::Int(d))
    } else {
        Err(Refusal::OutOfRange {
            what: "key value",
            index,
        })
    }
}

/// `[x_0 y_0 z_0 (raw), Δq_1, …]` on the grid of `step` anchored at the first value.
pub(crate) fn encode_values(vals: &[[f32; 3]], step: f32) -> Result<Vec<CodedNumber>, Refusal> {
    let anchor = vals[0];
    let mut out: Vec<CodedNumber> = anchor.iter().map(|&x| CodedNumber::Raw(x)).collect();
    let mut prev = [0i64; 3];
    for (index, v) in vals.iter().enumerate().skip(1) {
        for c in 0..3 {
            let x = ((v[c] as f64 - anchor[c] as f64) / step as f64).round();
            if !(x.abs() < INT_LIMIT as f64) {
                return Err(Refusal::OutOfRange {
                    what: "key value",
                    index,
                });
            }
            let q = x as i64;
            out.push(residual(q, prev[c], index)?);
            prev[c] = q;
        }
    }
    Ok(out)
}

/// `[x_0 y_0 z_0 (raw), Δq_1, …]` on the lossless decimal grid 10^(−d) (`pos −d`, the mesh
/// coder's convention): q = rha(v·10^d) − rha(v_0·10^d). The anchor decodes on the grid too,
/// as f32(rha(v_0·10^d)/10^d).
pub(crate) fn encode_decimal(vals: &[[f32; 3]], d: u32) -> Result<Vec<CodedNumber>, Refusal> {
    let unit = 10f64.powi(d as i32);
    let anchor = vals[0];
    let grid = |x: f32, index: usize| {
        let g = (x as f64 * unit).round();
        if g.abs() < INT_LIMIT as f64 {
            Ok(g as i64)
        } else {
            Err(Refusal::OutOfRange {
                what: "key value",
                index,
            })
        }
    };
    let a = [
        grid(anchor[0], 0)?,
        grid(anchor[1], 0)?,
        grid(anchor[2], 0)?,
    ];
    let mut out: Vec<CodedNumber> = anchor.iter().map(|&x| CodedNumber::Raw(x)).collect();
    let mut prev = [0i64; 3];
    for (index, v) in vals.iter().enumerate().skip(1) {
        for c in 0..3 {
            let q = grid(v[c], index)? - a[c];
            out.push(residual(q, prev[c], index)?);
            prev[c] = q;
        }
    }
    Ok(out)
}

/// Decodes `k` values; `pos` 0 means raw, `pos −d` (d in 1..9) the decimal grid 10^(−d), on
/// which every value, the anchor included, is f32((rha(anchor·10^d) + q)/10^d) (the mesh rule,
/// docs/coded-format.md §6.6). Only the f32 value of each entry counts; residuals must be
/// integers within ±2^24.
pub(crate) fn decode_values(
    kv: &[CodedNumber],
    k: usize,
    pos: f32,
) -> Result<Vec<[f32; 3]>, DecodeError> {
    if kv.len() != 3 * k {
        return Err(DecodeError::BadLength {
            field: "keyValue",
            expected: format!("{}", 3 * k),
            found: kv.len(),
        });
    }
    let decimal = (-9.0..0.0).contains(&pos) && pos.fract() == 0.0;
    if !(pos >= 0.0 || decimal) || !pos.is_finite() {
        return Err(DecodeError::BadStep {
            field: "pos",
            value: pos as f64,
        });
    }
    let raw = |i: usize| super::errors::finite_key_value(kv, i);
    let mut out = Vec::with_capacity(k);
    if pos == 0.0 || k == 0 {
        for j in 0..k {
            out.push([raw(3 * j)?, raw(3 * j + 1)?, raw(3 * j + 2)?]);
        }
        return Ok(out);
    }
    let anchor = [raw(0)?, raw(1)?, raw(2)?];
    let unit = 10f64.powi(-pos as i32);
    let a = anchor.map(|x| (x as f64 * unit).round());
    let value = |c: usize, q: i64, i: usize| {
        let x = if decimal {
            ((a[c] + q as f64) / unit) as f32
        } else {
            (anchor[c] as f64 + q as f64 * pos as f64) as f32
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(DecodeError::BadValue {
                field: "keyValue",
                index: i,
                reason: "the value overflows f32",
            })
        }
    };
    out.push([value(0, 0, 0)?, value(1, 0, 1)?, value(2, 0, 2)?]);
    let mut q = [0i64; 3];
    for j in 1..k {
        let mut v = [0f32; 3];
        for c in 0..3 {
            let i = 3 * j + c;
            let d = super::errors::int_entry(kv, "keyValue", i)?;
            q[c] = q[c]
                .checked_add(d)
                .filter(|x| (*x as i128).abs() < INT_LIMIT)
                .ok_or(DecodeError::Overflow {
                    field: "keyValue",
                    index: i,
                })?;
            v[c] = value(c, q[c], i)?;
        }
        out.push(v);
    }
    Ok(out)
}

/// Largest distance between a value and its decoded value (the same measure as the mesh
/// coder's tolerance: a point may not move further than the tolerance).
pub(crate) fn max_error(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            (0..3)
                .map(|c| (x[c] as f64 - y[c] as f64).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max)
}

/// The fewest bits (1..=24) whose measured error is within `tol`.
pub(crate) fn choose_for_tolerance(
    vals: &[[f32; 3]],
    tol: f64,
) -> Result<(f32, u32, Vec<CodedNumber>), Refusal> {
    let (range, _) = extent(vals);
    // The distance error is at most sqrt(3)·step/2, and at least step/2 on some axis: start
    // at the bits where step/2 ≤ tol, and measure.
    let first = ((range / (2.0 * tol) + 1.0).log2().ceil() as i64).clamp(1, 24) as u32;
    for bits in first..=24 {
        let step = step_for_bits(vals, bits);
        let kv = encode_values(vals, step)?;
        let dec = decode_values(&kv, vals.len(), step).expect("the encoder's own output decodes");
        if max_error(vals, &dec) <= tol {
            return Ok((step, bits, kv));
        }
    }
    Err(Refusal::ToleranceUnreachable {
        what: "position values",
        tolerance: tol,
    })
}
