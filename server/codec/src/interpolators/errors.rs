//! Why an interpolator was not coded (encoder) or could not be decoded (decoder).

use std::fmt;

/// The encoder's reasons to leave an interpolator uncoded. The caller keeps the node as it is.
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// `key` is empty: there is nothing to code.
    NoKeys,
    /// `key` and `keyValue` do not have the same number of entries.
    LengthMismatch { keys: usize, values: usize },
    /// A key or value is NaN or infinite.
    NotFinite { what: &'static str, index: usize },
    /// A key's text reads as a different number than the value passed with it (a caller bug).
    KeyTextMismatch {
        index: usize,
        text: String,
        value: f64,
    },
    /// An option is out of range.
    BadOption(String),
    /// No step within the limits keeps the error under the requested tolerance.
    ToleranceUnreachable { what: &'static str, tolerance: f64 },
    /// The values are too large for the integer grid (more than 2^53 steps from the anchor).
    OutOfRange { what: &'static str, index: usize },
    /// `--lossless` and no decimal grid gives back every value's f32 (a CodedPointSet has no
    /// raw form to fall back on).
    NoLosslessGrid { what: &'static str },
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::NoKeys => write!(f, "the interpolator has no keys"),
            Refusal::LengthMismatch { keys, values } => {
                write!(f, "{keys} keys but {values} key values; the counts must be equal to code the node")
            }
            Refusal::NotFinite { what, index } => {
                write!(f, "{what} {index} is not a finite number")
            }
            Refusal::KeyTextMismatch { index, text, value } => {
                write!(
                    f,
                    "key {index}: the text {text:?} does not read as the value {value}"
                )
            }
            Refusal::BadOption(msg) => write!(f, "bad option: {msg}"),
            Refusal::ToleranceUnreachable { what, tolerance } => {
                write!(
                    f,
                    "{what}: no quantization step keeps the error within {tolerance}"
                )
            }
            Refusal::OutOfRange { what, index } => {
                write!(
                    f,
                    "{what} {index} is too far from the anchor for the integer grid"
                )
            }
            Refusal::NoLosslessGrid { what } => {
                write!(f, "no decimal grid gives back every {what} exactly")
            }
        }
    }
}

impl std::error::Error for Refusal {}

/// Why a coded interpolator does not decode.
#[derive(Clone, Debug, PartialEq)]
pub enum DecodeError {
    /// `version` is not 1.
    UnknownVersion(i32),
    /// An array has the wrong number of entries.
    BadLength {
        field: &'static str,
        expected: String,
        found: usize,
    },
    /// An entry that must be an integer is not one.
    NotAnInteger { field: &'static str, index: usize },
    /// An entry has a value that cannot be right (NaN, infinite, projection code outside 0..5, ...).
    BadValue {
        field: &'static str,
        index: usize,
        reason: &'static str,
    },
    /// A step or scale field holds an impossible value.
    BadStep { field: &'static str, value: f64 },
    /// Integer arithmetic would overflow: the residuals cannot come from a real encoder.
    Overflow { field: &'static str, index: usize },
    /// Version 3: `data` is not base64 (`at`: the character) or not a stream of its layout.
    Data { at: Option<usize>, message: String },
    /// Version 3: an error on an entry that was unpacked from `data`.
    Unpacked(Box<DecodeError>),
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DecodeError::UnknownVersion(v) => write!(
                f,
                "unknown coded interpolator version {v} (this decoder knows versions 1 and 3)"
            ),
            DecodeError::BadLength {
                field,
                expected,
                found,
            } => {
                write!(f, "field {field} has {found} entries, expected {expected}")
            }
            DecodeError::NotAnInteger { field, index } => {
                write!(f, "field {field}, entry {index}: expected an integer")
            }
            DecodeError::BadValue {
                field,
                index,
                reason,
            } => write!(f, "field {field}, entry {index}: {reason}"),
            DecodeError::BadStep { field, value } => {
                write!(f, "field {field} = {value} is not a valid step or scale")
            }
            DecodeError::Overflow { field, index } => {
                write!(
                    f,
                    "field {field}, entry {index}: the decoded integer overflows"
                )
            }
            DecodeError::Data {
                at: Some(at),
                message,
            } => {
                write!(f, "data, character {at}: {message}")
            }
            DecodeError::Data { at: None, message } => write!(f, "data: {message}"),
            DecodeError::Unpacked(inner) => write!(f, "data, unpacked {inner}"),
        }
    }
}

impl std::error::Error for DecodeError {}

/// Key values as f32, as a browser reads them (3 numbers for positions, 4 for rotations);
/// refuses NaN and infinities.
pub(crate) fn key_values_f32<const D: usize>(
    values: &[[f64; D]],
) -> Result<Vec<[f32; D]>, Refusal> {
    values
        .iter()
        .enumerate()
        .map(|(index, v)| {
            let f = v.map(|x| x as f32);
            if f.iter().all(|x| x.is_finite()) {
                Ok(f)
            } else {
                Err(Refusal::NotFinite {
                    what: "key value",
                    index,
                })
            }
        })
        .collect()
}

/// Entry `i` of a `keyValue` read as a raw float, which must be finite.
pub(crate) fn finite_key_value(kv: &[super::CodedNumber], i: usize) -> Result<f32, DecodeError> {
    let v = kv[i].as_f32();
    if v.is_finite() {
        Ok(v)
    } else {
        Err(DecodeError::BadValue {
            field: "keyValue",
            index: i,
            reason: "not a finite number",
        })
    }
}

/// Entry `i` of `field` as the integer of its f32 value (docs/coded-format.md: integers in a
/// float field must be within ±2^24).
pub(crate) fn int_entry(
    entries: &[super::CodedNumber],
    field: &'static str,
    i: usize,
) -> Result<i64, DecodeError> {
    crate::f32_to_exact_int(entries[i].as_f32()).map_err(|e| match e {
        crate::FloatIntError::NotInteger => DecodeError::NotAnInteger { field, index: i },
        crate::FloatIntError::NotExact => DecodeError::BadValue {
            field,
            index: i,
            reason: e.reason(),
        },
    })
}
