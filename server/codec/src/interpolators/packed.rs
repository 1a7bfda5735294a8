//! Version 3 of the coded interpolators (docs/interpolator-coding.md §10): the integers of a
//! version 1 node (key residuals, position residuals, projection codes and rotation residuals)
//! range-coded with adaptive contexts into one base64 text, the node's `data` field. The
//! symbols are those of version 1; only their transport changes, so decoding unpacks them back
//! into version 1 fields and runs the version 1 decoder.

use super::errors::DecodeError;
use super::{CodedNumber, CodedOrientationInterpolator, CodedPositionInterpolator};
use crate::entropy::counts::SectionCounts;
use crate::entropy::integers::UnsignedModel;
use crate::entropy::vectors::VectorModels;
use crate::entropy::{base64, Bit, RangeDecoder, RangeEncoder, StreamError};

/// The version whose integers are in `data` (the number meshes use for the same transport).
pub const VERSION_3: i32 = 3;

/// Residuals are integers within ±2^24, as in version 1's float fields.
const MAX_RESIDUAL: u32 = 1 << 24;
/// "No previous code": the context of the first rotation's projection code.
const NO_CODE: usize = 6;

/// The integers that version 3 moves into `data`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Streams {
    /// r_1 … r_{K−2} of the keys (empty when the keys are raw).
    pub keys: Vec<i32>,
    /// Positions: Δq per value after the anchor; orientations: [code, Δqa1, Δqa2, Δqα] per
    /// rotation after the first.
    pub values: Vec<[i32; 4]>,
}

/// The projection codes with the previous code as context (§10.2): "the same code again",
/// else the code in three bits of a binary tree.
struct CodeModels {
    same: [Bit; NO_CODE],
    tree: [Bit; 7],
    previous: usize,
}

impl CodeModels {
    fn new() -> Self {
        CodeModels {
            same: [Bit::default(); NO_CODE],
            tree: [Bit::default(); 7],
            previous: NO_CODE,
        }
    }
    fn encode(&mut self, e: &mut RangeEncoder, code: usize) {
        let repeat = self.previous != NO_CODE && code == self.previous;
        if self.previous != NO_CODE {
            e.bit(&mut self.same[self.previous], !repeat);
        }
        if !repeat {
            let mut node = 1;
            for shift in [2, 1, 0] {
                let b = (code >> shift) & 1 == 1;
                e.bit(&mut self.tree[node - 1], b);
                node = 2 * node + b as usize;
            }
        }
        self.previous = code;
    }
    fn decode(&mut self, d: &mut RangeDecoder<'_>) -> Result<usize, StreamError> {
        if self.previous != NO_CODE && !d.bit(&mut self.same[self.previous]) {
            return Ok(self.previous);
        }
        let mut node = 1;
        for _ in 0..3 {
            node = 2 * node + d.bit(&mut self.tree[node - 1]) as usize;
        }
        let code = node - 8;
        if code >= NO_CODE || code == self.previous {
            return Err(StreamError::Invalid(format!(
                "a projection code of {code} where 0 to 5, other than the previous one, are possible"
            )));
        }
        self.previous = code;
        Ok(code)
    }
}

/// The text of `data` for these streams; `orientation` says how `values` are laid out.
pub fn pack(s: &Streams, orientation: bool) -> String {
    let mut e = RangeEncoder::new();
    let mut counts: [UnsignedModel; 2] = Default::default();
    counts[0].encode(&mut e, s.keys.len() as u32);
    let mut km = VectorModels::<1>::new();
    for &r in &s.keys {
        km.encode(&mut e, [r]);
    }
    counts[1].encode(&mut e, s.values.len() as u32);
    let mut vm = VectorModels::<3>::new();
    let mut cm = CodeModels::new();
    for v in &s.values {
        if orientation {
            cm.encode(&mut e, v[0] as usize);
            vm.encode(&mut e, [v[1], v[2], v[3]]);
        } else {
            vm.encode(&mut e, [v[0], v[1], v[2]]);
        }
    }
    base64::encode(&e.finish())
}

fn in_data(e: StreamError) -> DecodeError {
    DecodeError::Data {
        at: None,
        message: e.to_string(),
    }
}

/// The streams of a `data` text (§10.2, §10.3).
pub fn unpack(text: &str, orientation: bool) -> Result<Streams, DecodeError> {
    let bytes = base64::decode(text).map_err(|e| DecodeError::Data {
        at: Some(e.at),
        message: e.message.to_string(),
    })?;
    let mut d = RangeDecoder::new(&bytes);
    let mut counts = SectionCounts::<2>::new(bytes.len());
    let mut count =
        |d: &mut RangeDecoder<'_>, i: usize, per: usize| counts.next(d, i, per).map_err(in_data);
    let mut s = Streams::default();
    let n = count(&mut d, 0, 1)?;
    let mut km = VectorModels::<1>::new();
    s.keys.reserve(n);
    for _ in 0..n {
        s.keys
            .push(km.decode(&mut d, MAX_RESIDUAL).map_err(in_data)?[0]);
    }
    let n = count(&mut d, 1, if orientation { 4 } else { 3 })?;
    let mut vm = VectorModels::<3>::new();
    let mut cm = CodeModels::new();
    s.values.reserve(n);
    for _ in 0..n {
        let code = if orientation {
            cm.decode(&mut d).map_err(in_data)? as i32
        } else {
            0
        };
        let [a, b, c] = vm.decode(&mut d, MAX_RESIDUAL).map_err(in_data)?;
        s.values.push(if orientation {
            [code, a, b, c]
        } else {
            [a, b, c, 0]
        });
    }
    d.finish().map_err(in_data)?;
    Ok(s)
}

/// The integers of a version 1 `key` (r_1 … r_{K−2}), or none when the keys are raw.
fn key_residuals(key: &[CodedNumber], ks: i32) -> Vec<i32> {
    if ks == 0 || key.len() < 3 {
        return Vec::new();
    }
    key[1..key.len() - 1].iter().map(int_of).collect()
}

fn int_of(n: &CodedNumber) -> i32 {
    n.as_int()
        .expect("the encoder writes integers within ±2^24") as i32
}

/// The version 3 form of a version 1 interpolator (`dims` 3 or 4 numbers a value; `grid`:
/// the values are residuals after the first), or `None` when it has no integers to move.
fn split(
    key: &[CodedNumber],
    ks: i32,
    key_value: &[CodedNumber],
    dims: usize,
    grid: bool,
) -> Option<(Vec<CodedNumber>, Vec<CodedNumber>, String)> {
    let keys = key_residuals(key, ks);
    let values: Vec<[i32; 4]> = if grid && key_value.len() > dims {
        key_value[dims..]
            .chunks_exact(dims)
            .map(|c| std::array::from_fn(|i| c.get(i).map_or(0, int_of)))
            .collect()
    } else {
        Vec::new()
    };
    if keys.is_empty() && values.is_empty() {
        return None;
    }
    let key = if keys.is_empty() {
        key.to_vec()
    } else {
        vec![key[0], key[key.len() - 1]]
    };
    let key_value = if values.is_empty() {
        key_value.to_vec()
    } else {
        key_value[..dims].to_vec()
    };
    let data = pack(&Streams { keys, values }, dims == 4);
    Some((key, key_value, data))
}

/// The version 3 form of a version 1 CodedPositionInterpolator and its `data` text, or `None`
/// when neither its keys nor its values are integers (nothing would move).
pub fn position_to_version_3(
    c: &CodedPositionInterpolator,
) -> Option<(CodedPositionInterpolator, String)> {
    let (key, key_value, data) = split(&c.key, c.ks, &c.key_value, 3, c.pos != 0.0)?;
    Some((
        CodedPositionInterpolator {
            version: VERSION_3,
            key,
            key_value,
            ..c.clone()
        },
        data,
    ))
}

/// As [`position_to_version_3`], for a CodedOrientationInterpolator.
pub fn orientation_to_version_3(
    c: &CodedOrientationInterpolator,
) -> Option<(CodedOrientationInterpolator, String)> {
    let grid = c.axs != 0.0 || c.ang != 0.0;
    let (key, key_value, data) = split(&c.key, c.ks, &c.key_value, 4, grid)?;
    Some((
        CodedOrientationInterpolator {
            version: VERSION_3,
            key,
            key_value,
            ..c.clone()
        },
        data,
    ))
}

/// What [`merge`] put back, to tell the unpacked entries of an error from those of the text.
#[derive(Clone, Copy, Debug, Default)]
struct Unpacked {
    /// Entries 1 ..= keys of `key` came from `data`.
    keys: usize,
    /// Entries from this index on of `keyValue` came from `data` (`None`: none did).
    values_from: Option<usize>,
}

/// The version 1 fields of a version 3 node (§10.4): the unpacked key residuals between the
/// two raw end keys, the unpacked values after the anchor.
fn merge(
    key: &[CodedNumber],
    ks: i32,
    key_value: &[CodedNumber],
    dims: usize,
    grid: bool,
    s: Streams,
) -> Result<(Vec<CodedNumber>, Vec<CodedNumber>, Unpacked), DecodeError> {
    let mut unpacked = Unpacked::default();
    let key = if s.keys.is_empty() {
        key.to_vec()
    } else {
        if ks <= 0 || key.len() != 2 {
            return Err(DecodeError::Data {
                at: None,
                message: format!(
                    "holds key residuals, which need ks > 0 and exactly the first and last keys in key (ks {ks}, {} keys)",
                    key.len()
                ),
            });
        }
        unpacked.keys = s.keys.len();
        let mut k = vec![key[0]];
        k.extend(s.keys.iter().map(|&r| CodedNumber::Int(r as i64)));
        k.push(key[1]);
        k
    };
    let key_value = if s.values.is_empty() {
        key_value.to_vec()
    } else {
        if !grid || key_value.len() != dims {
            return Err(DecodeError::Data {
                at: None,
                message: format!(
                    "holds value residuals, which need a grid and exactly the first value in keyValue ({} numbers)",
                    key_value.len()
                ),
            });
        }
        unpacked.values_from = Some(dims);
        let mut v = key_value.to_vec();
        for r in &s.values {
            v.extend(r[..dims].iter().map(|&x| CodedNumber::Int(x as i64)));
        }
        v
    };
    Ok((key, key_value, unpacked))
}

/// An error of the version 1 decoder on a merged node, marked when it is about an entry that
/// came from `data`.
fn mark(e: DecodeError, u: Unpacked) -> DecodeError {
    let from_data = match &e {
        DecodeError::NotAnInteger { field, index }
        | DecodeError::BadValue { field, index, .. }
        | DecodeError::Overflow { field, index } => match *field {
            "key" => (1..=u.keys).contains(index),
            "keyValue" => u.values_from.is_some_and(|f| *index >= f),
            _ => false,
        },
        _ => false,
    };
    if from_data {
        DecodeError::Unpacked(Box::new(e))
    } else {
        e
    }
}

fn check_version_3(version: i32, data: &str) -> Result<(), DecodeError> {
    if version != VERSION_3 {
        return Err(DecodeError::Data {
            at: None,
            message: "only a version 3 node has a data field".into(),
        });
    }
    if data.is_empty() {
        return Err(DecodeError::Data {
            at: None,
            message: "a version 3 node needs its data".into(),
        });
    }
    Ok(())
}

/// Decodes a version 3 CodedPositionInterpolator (its text fields in `c`, its `data` text).
pub fn decode_position_version_3(
    c: &CodedPositionInterpolator,
    data: &str,
) -> Result<(Vec<f32>, Vec<[f32; 3]>), DecodeError> {
    check_version_3(c.version, data)?;
    let s = unpack(data, false)?;
    let (key, key_value, u) = merge(&c.key, c.ks, &c.key_value, 3, c.pos != 0.0, s)?;
    let v1 = CodedPositionInterpolator {
        version: super::VERSION,
        key,
        key_value,
        ..c.clone()
    };
    super::decode_position_interpolator(&v1).map_err(|e| mark(e, u))
}

/// Decodes a version 3 CodedOrientationInterpolator (its text fields in `c`, its `data`).
pub fn decode_orientation_version_3(
    c: &CodedOrientationInterpolator,
    data: &str,
) -> Result<(Vec<f32>, Vec<[f32; 4]>), DecodeError> {
    check_version_3(c.version, data)?;
    let s = unpack(data, true)?;
    let grid = c.axs != 0.0 || c.ang != 0.0;
    let (key, key_value, u) = merge(&c.key, c.ks, &c.key_value, 4, grid, s)?;
    let v1 = CodedOrientationInterpolator {
        version: super::VERSION,
        key,
        key_value,
        ..c.clone()
    };
    super::decode_orientation_interpolator(&v1).map_err(|e| mark(e, u))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_round_trip_and_every_cut_is_an_error() {
        let s = Streams {
            keys: vec![0, -1, 11, 0, 0, 22, -4],
            values: vec![[0, 1, 2, 3], [0, -1, 0, 5], [2, 40, 0, -3], [5, 0, 0, 0]],
        };
        let text = pack(&s, true);
        assert_eq!(unpack(&text, true), Ok(s.clone()));
        for cut in 0..text.len() {
            assert!(unpack(&text[..cut], true).is_err(), "cut at {cut}");
        }
    }

    #[test]
    fn a_repeated_code_cannot_be_written_as_a_new_one() {
        // Codes 6 and 7 and "a different code that is the same" are not in the stream's
        // language; a decoder rejects them instead of passing them on.
        let mut e = RangeEncoder::new();
        let mut counts: [UnsignedModel; 2] = Default::default();
        counts[0].encode(&mut e, 0);
        counts[1].encode(&mut e, 1);
        let mut tree = [Bit::default(); 7];
        let mut node = 1;
        for b in [true, true, false] {
            e.bit(&mut tree[node - 1], b);
            node = 2 * node + b as usize;
        }
        VectorModels::<3>::new().encode(&mut e, [0, 0, 0]);
        let text = base64::encode(&e.finish());
        let err = unpack(&text, true).unwrap_err().to_string();
        assert!(err.contains("projection code of 6"), "{err}");
    }
}
