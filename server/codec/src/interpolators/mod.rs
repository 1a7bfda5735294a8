//! Interpolator coding (spec §7): key-scale recovery, predicted keys, quantized positions and
//! rotations, and a lossless mode.
//!
//! The coder knows nothing of VRML text, but keys are worked on *as printed*: the caller passes
//! each key's token with its value ([`PrintedNumber`]), because the number of printed digits says
//! how far a key may be repaired. The coded structs hold exactly the fields of
//! `CodedPositionInterpolator` and `CodedOrientationInterpolator` (spec §8.2), each array entry
//! as a [`CodedNumber`] that prints as the token to write.
//!
//! ```
//! use wrl_codec::interpolators::*;
//! let keys: Vec<_> = ["0", "0.2", "0.4", "0.8", "1"].iter().map(|t| PrintedNumber::parse(t).unwrap()).collect();
//! let values = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 1.0, 0.0], [3.0, 1.0, 0.0], [3.0, 0.0, 0.0]];
//! let opts = PositionOptions { values: PositionValues::Bits(2), ..Default::default() };
//! let enc = encode_position_interpolator(&keys, &values, &opts).unwrap();
//! assert_eq!(format_numbers(&enc.coded.key), "0.0 0 0 1 1.0");
//! assert_eq!(enc.coded.ks, 5);
//! let (k, v) = decode_position_interpolator(&enc.coded).unwrap();
//! assert_eq!(k, vec![0.0, 0.2, 0.4, 0.8, 1.0]);
//! assert_eq!(v[2], [2.0, 1.0, 0.0]);
//! ```

// `!(x > 0.0)` is used on purpose throughout: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod errors;
mod key_scale;
mod keys;
pub(crate) mod lossless;
pub mod packed;
pub(crate) mod positions;
mod printed;
mod quat;
mod rotations;

use std::fmt;

pub use errors::{DecodeError, Refusal};
pub use key_scale::ScaleSource;
pub use keys::{KeyOptions, KeyReport, RepairedKey};
pub use lossless::LosslessValues;
pub use printed::PrintedNumber;
pub use quat::{
    quaternion_rotation_angle, rotation_angle_between, rotation_to_quaternion, slerp_rotation,
    slerp_shorter_arc, Quat,
};
pub use rotations::RotationReport;

/// The format version of the text fields; [`packed`] writes and reads version 3 (the same
/// integers in `data`).
pub const VERSION: i32 = 1;

/// One entry of a coded array: an integer residual or a raw float (anchor, raw key).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CodedNumber {
    Int(i64),
    Raw(f32),
}

impl CodedNumber {
    /// Reads a token: integer syntax gives `Int`, any other float `Raw` (and so does `-0`,
    /// whose f32 is −0).
    pub fn parse(text: &str) -> Option<CodedNumber> {
        let t = text.trim();
        if let Ok(i) = t.parse::<i64>() {
            if i != 0 || !t.starts_with('-') {
                return Some(CodedNumber::Int(i));
            }
        }
        let f: f32 = t.parse().ok()?;
        Some(CodedNumber::Raw(f))
    }

    /// The integer the entry stands for in a float-typed field, from its f32 value (all that a
    /// browser holds, docs/coded-format.md): `None` unless that is an integer within ±2^24
    /// ([`crate::F32_EXACT_INT`]). So `3.0` is 3, and `16777217`, whose f32 is 2^24, is 2^24.
    pub fn as_int(self) -> Option<i64> {
        crate::f32_to_exact_int(self.as_f32()).ok()
    }

    /// The entry as a float, as a VRML parser reads the token (the nearest f32).
    pub fn as_f32(self) -> f32 {
        match self {
            CodedNumber::Int(i) => i as f32,
            CodedNumber::Raw(f) => f,
        }
    }
}

impl fmt::Display for CodedNumber {
    /// Integers plainly; raw floats as the shortest decimal that reads back as the same f32,
    /// with `.0` added when it has no point (spec §6.7).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CodedNumber::Int(i) => write!(f, "{i}"),
            CodedNumber::Raw(x) => write!(f, "{}", format_f32(*x)),
        }
    }
}

/// Shortest round-trip decimal of an f32, with `.0` when it would look like an integer.
pub fn format_f32(x: f32) -> String {
    let s = format!("{}", x);
    if x.is_finite() && !s.contains('.') {
        format!("{s}.0")
    } else {
        s
    }
}

/// The entries separated by single spaces (no line breaks; the writer may add them).
pub fn format_numbers(nums: &[CodedNumber]) -> String {
    let mut out = String::new();
    for (i, n) in nums.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        out.push_str(&n.to_string());
    }
    out
}

/// The fields of a `CodedPositionInterpolator` (spec §8.2).
#[derive(Clone, Debug, PartialEq)]
pub struct CodedPositionInterpolator {
    pub version: i32,
    /// `[k_0 (raw), r_1 … r_{K−2}, k_{K−1} (raw)]`, or K raw keys when `ks` is 0.
    pub key: Vec<CodedNumber>,
    /// Key scale S; 0 means raw keys.
    pub ks: i32,
    /// `[x_0 y_0 z_0 (raw), Δq_1 …, Δq_{K−1}]` (3K entries), or 3K raw floats when `pos` is 0.
    pub key_value: Vec<CodedNumber>,
    /// Position step; 0 means raw values; −d (d in 1..9) the lossless decimal grid 10^(−d), as
    /// for meshes (docs/coded-format.md §6.6).
    pub pos: f32,
}

/// The fields of a `CodedOrientationInterpolator` (spec §8.2).
#[derive(Clone, Debug, PartialEq)]
pub struct CodedOrientationInterpolator {
    pub version: i32,
    pub key: Vec<CodedNumber>,
    pub ks: i32,
    /// `[x_0 y_0 z_0 α_0 (raw), then code_j Δqa1_j Δqa2_j Δqα_j]` (4K entries), or 4K raw floats
    /// when `axs` and `ang` are both 0.
    pub key_value: Vec<CodedNumber>,
    /// Axis component step; 0 (with `ang` 0) means raw values.
    pub axs: f32,
    /// Angle step in radians; 0 (with `axs` 0) means raw values.
    pub ang: f32,
}

/// How position values are coded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PositionValues {
    /// `pos = R/(2^bits − 1)`, 1 ≤ bits ≤ 24 (spec §7.2; default 10).
    Bits(u32),
    /// The fewest bits whose largest per-coordinate error is at most this (scene units).
    Tolerance(f64),
    /// Decode to exactly the same f32 values: a decimal grid if one works, else raw.
    Lossless,
    /// Raw values (`pos 0`); only the keys are coded.
    Raw,
}

/// Options of [`encode_position_interpolator`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionOptions {
    pub keys: KeyOptions,
    pub values: PositionValues,
}

impl Default for PositionOptions {
    fn default() -> Self {
        PositionOptions {
            keys: KeyOptions::default(),
            values: PositionValues::Bits(10),
        }
    }
}

impl PositionOptions {
    /// Keys and values decode to the same f32 values as the input.
    pub fn lossless() -> Self {
        PositionOptions {
            keys: KeyOptions::lossless(),
            values: PositionValues::Lossless,
        }
    }
}

/// How orientation values are coded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OrientationValues {
    /// Quantized so that, as rotations, the decoded keys and the animation a browser
    /// interpolates between them stay within this many degrees of the original.
    Tolerance { degrees: f64 },
    /// Raw values (`axs 0 ang 0`); only the keys are coded. This is the lossless mode.
    Raw,
}

/// Options of [`encode_orientation_interpolator`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationOptions {
    pub keys: KeyOptions,
    pub values: OrientationValues,
}

impl Default for OrientationOptions {
    fn default() -> Self {
        OrientationOptions {
            keys: KeyOptions::default(),
            values: OrientationValues::Tolerance { degrees: 1.0 },
        }
    }
}

impl OrientationOptions {
    /// Keys and values decode to the same f32 values as the input.
    pub fn lossless() -> Self {
        OrientationOptions {
            keys: KeyOptions::lossless(),
            values: OrientationValues::Raw,
        }
    }
}

/// What the position encoder did.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionReport {
    pub keys: KeyReport,
    /// The value written to `pos` (0 = raw, −d = decimal grid).
    pub step: f32,
    /// The bit count behind the step (`None` for raw and lossless grids).
    pub bits: Option<u32>,
    /// In lossless mode, what the values achieved (`None` in the lossy modes).
    pub lossless: Option<LosslessValues>,
    /// Largest |decoded − original| over all coordinates (the original read as f32).
    pub max_error: f64,
}

/// What the orientation encoder did.
#[derive(Clone, Debug, PartialEq)]
pub struct OrientationReport {
    pub keys: KeyReport,
    /// Steps and errors of the values (all zero for raw values).
    pub values: RotationReport,
}

/// An encoder's result: the coded fields and what was done.
#[derive(Clone, Debug, PartialEq)]
pub struct Encoded<C, R> {
    pub coded: C,
    pub report: R,
}

fn check_common(keys: &[PrintedNumber<'_>], n_values: usize) -> Result<(), Refusal> {
    if keys.is_empty() {
        return Err(Refusal::NoKeys);
    }
    if keys.len() != n_values {
        return Err(Refusal::LengthMismatch {
            keys: keys.len(),
            values: n_values,
        });
    }
    Ok(())
}

/// Codes a PositionInterpolator. `keys` are the key tokens as printed with their values;
/// `values` the key values. Keys are never reordered or dropped.
pub fn encode_position_interpolator(
    keys: &[PrintedNumber<'_>],
    values: &[[f64; 3]],
    opts: &PositionOptions,
) -> Result<Encoded<CodedPositionInterpolator, PositionReport>, Refusal> {
    check_common(keys, values.len())?;
    let vals = errors::key_values_f32(values)?;
    let (key, ks, key_report) = keys::encode_keys(keys, &opts.keys)?;
    let lossless_mode =
        matches!(opts.values, PositionValues::Lossless).then_some(LosslessValues::Raw);
    let raw = |key, ks, key_report| {
        let coded = CodedPositionInterpolator {
            version: VERSION,
            key,
            ks,
            key_value: vals
                .iter()
                .flatten()
                .map(|&x| CodedNumber::Raw(x))
                .collect(),
            pos: 0.0,
        };
        let report = PositionReport {
            keys: key_report,
            step: 0.0,
            bits: None,
            lossless: lossless_mode,
            max_error: 0.0,
        };
        Ok(Encoded { coded, report })
    };
    if vals.len() == 1 {
        return raw(key, ks, key_report);
    }
    let coding = match opts.values {
        PositionValues::Raw => return raw(key, ks, key_report),
        PositionValues::Bits(b) => {
            if !(1..=24).contains(&b) {
                return Err(Refusal::BadOption(format!(
                    "position bits must be 1 to 24, got {b}"
                )));
            }
            let step = positions::step_for_bits(&vals, b);
            positions::encode_values(&vals, step).map(|kv| (step, Some(b), kv, None))
        }
        PositionValues::Tolerance(t) => {
            if !(t > 0.0) || !t.is_finite() {
                return Err(Refusal::BadOption(format!(
                    "position tolerance must be positive, got {t}"
                )));
            }
            positions::choose_for_tolerance(&vals, t).map(|(step, b, kv)| (step, Some(b), kv, None))
        }
        PositionValues::Lossless => match lossless::lossless_positions(&vals) {
            Some((step, kv)) => Ok((step, None, kv, Some(LosslessValues::ExactF32))),
            None => return raw(key, ks, key_report),
        },
    };
    // A value too far from the anchor for the grid, or a residual beyond ±2^24 (not exact in
    // the f32 of an MFVec3f): the values are stored raw.
    let (step, bits, key_value, lossless) = match coding {
        Err(Refusal::OutOfRange { .. }) => return raw(key, ks, key_report),
        other => other?,
    };
    let decoded = positions::decode_values(&key_value, vals.len(), step)
        .expect("the encoder's own output decodes");
    let max_error = positions::max_error(&vals, &decoded);
    let coded = CodedPositionInterpolator {
        version: VERSION,
        key,
        ks,
        key_value,
        pos: step,
    };
    Ok(Encoded {
        coded,
        report: PositionReport {
            keys: key_report,
            step,
            bits,
            lossless,
            max_error,
        },
    })
}

/// Decodes a CodedPositionInterpolator into its keys and key values (f32, as a browser holds
/// them; print them with [`format_f32`]).
pub fn decode_position_interpolator(
    coded: &CodedPositionInterpolator,
) -> Result<(Vec<f32>, Vec<[f32; 3]>), DecodeError> {
    if coded.version != VERSION {
        return Err(DecodeError::UnknownVersion(coded.version));
    }
    if !coded.key_value.len().is_multiple_of(3) {
        return Err(DecodeError::BadLength {
            field: "keyValue",
            expected: "a multiple of 3".into(),
            found: coded.key_value.len(),
        });
    }
    let k = coded.key_value.len() / 3;
    if coded.key.len() != k {
        return Err(DecodeError::BadLength {
            field: "key",
            expected: format!("{k} (keyValue/3)"),
            found: coded.key.len(),
        });
    }
    let keys = keys::decode_keys(&coded.key, coded.ks)?;
    let values = positions::decode_values(&coded.key_value, k, coded.pos)?;
    Ok((keys, values))
}

/// Codes an OrientationInterpolator. `values` are (x, y, z, angle in radians) as given.
pub fn encode_orientation_interpolator(
    keys: &[PrintedNumber<'_>],
    values: &[[f64; 4]],
    opts: &OrientationOptions,
) -> Result<Encoded<CodedOrientationInterpolator, OrientationReport>, Refusal> {
    check_common(keys, values.len())?;
    let vals = errors::key_values_f32(values)?;
    let (key, ks, key_report) = keys::encode_keys(keys, &opts.keys)?;
    let tolerance = match opts.values {
        OrientationValues::Raw => None,
        OrientationValues::Tolerance { degrees } => {
            if !(degrees > 0.0) || degrees > 90.0 {
                return Err(Refusal::BadOption(format!(
                    "angle tolerance must be in (0, 90] degrees, got {degrees}"
                )));
            }
            Some(degrees.to_radians())
        }
    };
    let coding = match tolerance {
        // Out of range (a residual beyond ±2^24, not exact in the f32 of an MFRotation): raw.
        Some(tol) if vals.len() > 1 => match rotations::encode_rotations(&vals, tol) {
            Err(Refusal::OutOfRange { .. }) => rotations::raw_rotations(&vals),
            other => other?,
        },
        _ => rotations::raw_rotations(&vals),
    };
    let coded = CodedOrientationInterpolator {
        version: VERSION,
        key,
        ks,
        key_value: coding.key_value,
        axs: coding.axs,
        ang: coding.ang,
    };
    Ok(Encoded {
        coded,
        report: OrientationReport {
            keys: key_report,
            values: coding.report,
        },
    })
}

/// Decodes a CodedOrientationInterpolator into its keys and (x, y, z, angle) key values.
pub fn decode_orientation_interpolator(
    coded: &CodedOrientationInterpolator,
) -> Result<(Vec<f32>, Vec<[f32; 4]>), DecodeError> {
    if coded.version != VERSION {
        return Err(DecodeError::UnknownVersion(coded.version));
    }
    if !coded.key_value.len().is_multiple_of(4) {
        return Err(DecodeError::BadLength {
            field: "keyValue",
            expected: "a multiple of 4".into(),
            found: coded.key_value.len(),
        });
    }
    let k = coded.key_value.len() / 4;
    if coded.key.len() != k {
        return Err(DecodeError::BadLength {
            field: "key",
            expected: format!("{k} (keyValue/4)"),
            found: coded.key.len(),
        });
    }
    let keys = keys::decode_keys(&coded.key, coded.ks)?;
    let values = rotations::decode_rotations(&coded.key_value, k, coded.axs, coded.ang)?;
    Ok((keys, values))
}
