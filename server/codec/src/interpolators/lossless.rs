//! Lossless position values: every value decodes to exactly its f32.
//!
//! Each f32 value is printed as its shortest round-trip decimal (no source text can have fewer
//! digits and still read back as the same f32); D is the most decimals of any value. Two grids
//! are tried, and the result is checked by decoding:
//! 1. a coarser common grid g·10^(−D) (g the gcd of all offsets from the anchor, when g > 1),
//!    as an ordinary step (a scene on a 0.25 grid gets `pos 0.25`);
//! 2. the decimal grid 10^(−D) written as `pos −D` (1 ≤ D ≤ 9), decoded as
//!    f32((rha(anchor·10^D) + q)/10^D): an exact integer divided by an exact power of ten. This
//!    is the mesh coder's lossless convention (docs/coded-format.md §6.6); with an ordinary step
//!    0.001 the anchor's and the step's f32 rounding would move values off their f32.
//!    D = 0 uses the ordinary step 1.0.
//!
//! Failing both, the caller stores the values raw.

use super::positions::{decode_values, encode_decimal, encode_values};
use super::printed::{parse_decimal, pow10, shortest_decimals};
use super::CodedNumber;

/// Most decimals a lossless grid may have.
const MAX_DECIMALS: u32 = 12;

fn gcd(mut a: i128, mut b: i128) -> i128 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a.abs()
}

/// What lossless mode achieved for the values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LosslessValues {
    /// Every value decodes to exactly the same f32 (`pos` is a step or `−d`).
    ExactF32,
    /// No grid works: the values are stored raw (`pos 0`).
    Raw,
}

/// The `pos` field and coded values of a lossless grid; `None` means store raw values.
pub(crate) fn lossless_positions(vals: &[[f32; 3]]) -> Option<(f32, Vec<CodedNumber>)> {
    let d_max = vals.iter().flatten().map(|&x| shortest_decimals(x)).max()?;
    let exact_check = |dec: &[[f32; 3]]| dec.iter().zip(vals).all(|(a, b)| a == b);
    if d_max <= MAX_DECIMALS {
        let scale_of = |x: f32| -> Option<i128> {
            let d = parse_decimal(&format!("{}", x))?;
            d.mantissa.checked_mul(pow10(d_max - d.decimals)?)
        };
        let mut g: i128 = 0;
        let anchor: Option<Vec<i128>> = vals[0].iter().map(|&x| scale_of(x)).collect();
        if let Some(anchor) = anchor {
            'values: for v in vals {
                for c in 0..3 {
                    match scale_of(v[c]) {
                        Some(n) => g = gcd(g, n - anchor[c]),
                        None => {
                            g = 0;
                            break 'values;
                        }
                    }
                }
            }
        }
        if g > 1 || d_max == 0 {
            let step = (g.max(1) as f64 / pow10(d_max)? as f64) as f32;
            if let Some(kv) = try_grid(vals, step, exact_check) {
                return Some((step, kv));
            }
        }
    }
    if (1..=9).contains(&d_max) {
        let kv = encode_decimal(vals, d_max).ok()?;
        let pos = -(d_max as f32);
        let dec = decode_values(&kv, vals.len(), pos).ok()?;
        if exact_check(&dec) {
            return Some((pos, kv));
        }
    }
    None
}

fn try_grid(
    vals: &[[f32; 3]],
    step: f32,
    accept: impl Fn(&[[f32; 3]]) -> bool,
) -> Option<Vec<CodedNumber>> {
    if !(step > 0.0) || !step.is_finite() {
        return None;
    }
    let kv = encode_values(vals, step).ok()?;
    let dec = decode_values(&kv, vals.len(), step).ok()?;
    accept(&dec).then_some(kv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_grid_is_found() {
        let vals = [[0.0, 1.25, -2.5], [0.25, 1.5, -2.0], [1.0, 0.0, 7.75]];
        let (step, kv) = lossless_positions(&vals).unwrap();
        assert_eq!(step, 0.25);
        assert_eq!(decode_values(&kv, 3, step).unwrap(), vals.to_vec());
    }

    #[test]
    fn decimal_grid_is_exact_where_a_step_is_not() {
        // z: 0.344 is far smaller than the anchor 2.896; with `pos 0.001` the anchor's f32
        // rounding survives (0.34399977), with `pos -3` every value is exact.
        let vals = [
            [0.053, 2.077, 2.896],
            [0.053, 2.096, 1.602],
            [0.1, 2.116, 0.344],
        ];
        let kv = encode_values(&vals, 0.001).unwrap();
        assert_ne!(decode_values(&kv, 3, 0.001).unwrap(), vals.to_vec());
        let (pos, kv) = lossless_positions(&vals).unwrap();
        assert_eq!(pos, -3.0);
        assert_eq!(decode_values(&kv, 3, pos).unwrap(), vals.to_vec());
    }

    #[test]
    fn integers_use_step_one() {
        let vals = [[1.0, 2.0, 3.0], [4.0, 5.0, 7.0]];
        let (pos, kv) = lossless_positions(&vals).unwrap();
        assert_eq!(pos, 1.0);
        assert_eq!(decode_values(&kv, 2, pos).unwrap(), vals.to_vec());
    }
}
