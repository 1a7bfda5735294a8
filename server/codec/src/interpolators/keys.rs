//! The `key` field (spec §7.1): even-spacing prediction residuals on the recovered scale.
//!
//! Layout `[k_0 (raw), r_1 … r_{K−2}, k_{K−1} (raw)]` with `ks S`, or K raw keys with `ks 0`.
//! The encoder uses the integers the decoder will compute for the two raw ends
//! (rha(f32(k)·S)), decodes its own output and checks it; if anything is off it stores the keys
//! raw. Keys are never reordered or dropped.

use super::errors::{DecodeError, Refusal};
use super::key_scale::{recover_scale, KeyInput, ScaleFit, ScaleSource, SearchOptions, INT_LIMIT};
use super::printed::PrintedNumber;
use super::CodedNumber;

/// How keys are coded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyOptions {
    /// Decoded keys must read back as exactly the same f32 as the printed keys.
    pub lossless: bool,
    /// Allow repairs of one unit in each key's last printed digit (§11 item 10), not only the
    /// spec's half unit of the longest key's last decimal.
    pub last_digit_repair: bool,
    /// The key tolerance: the most a repair or the lossy fallback may move a key; default 1e−4
    /// times the key span.
    pub fallback_tolerance: Option<f64>,
}

impl Default for KeyOptions {
    fn default() -> Self {
        KeyOptions {
            lossless: false,
            last_digit_repair: true,
            fallback_tolerance: None,
        }
    }
}

impl KeyOptions {
    pub fn lossless() -> Self {
        KeyOptions {
            lossless: true,
            ..Default::default()
        }
    }
}

/// A key whose decoded value differs from the printed one.
#[derive(Clone, Debug, PartialEq)]
pub struct RepairedKey {
    pub index: usize,
    pub printed: f64,
    pub decoded: f32,
}

/// What the key coder did.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyReport {
    /// The `ks` written (0 = raw keys).
    pub scale: i32,
    pub source: ScaleSource,
    /// Keys that decode to a different f32 than printed (repairs, or quantization).
    pub repaired: Vec<RepairedKey>,
    /// Largest |decoded − printed| over all keys.
    pub max_error: f64,
}

impl KeyReport {
    fn raw() -> KeyReport {
        KeyReport {
            scale: 0,
            source: ScaleSource::Raw,
            repaired: Vec::new(),
            max_error: 0.0,
        }
    }
}

/// Checks the key inputs and codes them.
pub(crate) fn encode_keys(
    keys: &[PrintedNumber<'_>],
    opts: &KeyOptions,
) -> Result<(Vec<CodedNumber>, i32, KeyReport), Refusal> {
    let mut inputs = Vec::with_capacity(keys.len());
    for (index, k) in keys.iter().enumerate() {
        if !k.value.is_finite() {
            return Err(Refusal::NotFinite { what: "key", index });
        }
        if let Ok(t) = k.text.trim().parse::<f64>() {
            if t as f32 != k.value as f32 {
                return Err(Refusal::KeyTextMismatch {
                    index,
                    text: k.text.to_string(),
                    value: k.value,
                });
            }
        }
        inputs.push(KeyInput::new(&k.text, k.value));
    }
    let search = SearchOptions {
        lossless: opts.lossless,
        last_digit_repair: opts.last_digit_repair,
        fallback_tolerance: opts.fallback_tolerance,
    };
    if let Some(fit) = recover_scale(&inputs, search) {
        if let Some(done) = layout(&inputs, &fit) {
            return Ok(done);
        }
    }
    let raw = inputs.iter().map(|k| CodedNumber::Raw(k.f32v)).collect();
    Ok((raw, 0, KeyReport::raw()))
}

/// The prediction of spec §7.1: the next key is the current one plus the remaining time divided
/// by the number of gaps left, rounded down.
fn predict(current: i64, last: i64, gaps_left: i64) -> Option<i64> {
    current.checked_add(last.checked_sub(current)?.div_euclid(gaps_left))
}

/// Lays out the key field for a fit, decodes it and checks order and errors.
fn layout(inputs: &[KeyInput], fit: &ScaleFit) -> Option<(Vec<CodedNumber>, i32, KeyReport)> {
    let k = inputs.len();
    let scale = i32::try_from(fit.scale).ok().filter(|&s| s > 0)?;
    let s = fit.scale as f64;
    let mut ints = fit.ints.clone();
    // The decoder rebuilds the ends from the raw f32 keys.
    for j in [0, k - 1] {
        let x = inputs[j].f32v as f64 * s;
        if !(x.abs() < INT_LIMIT as f64) {
            return None;
        }
        ints[j] = x.round() as i64;
    }
    let mut key = Vec::with_capacity(k);
    key.push(CodedNumber::Raw(inputs[0].f32v));
    for j in 0..k - 2 {
        let pred = predict(ints[j], ints[k - 1], (k - 1 - j) as i64)?;
        // `key` is MFFloat: a residual must be exact in f32, else the keys are stored raw.
        let r = ints[j + 1]
            .checked_sub(pred)
            .filter(|&r| crate::fits_f32_exactly(r))?;
        key.push(CodedNumber::Int(r));
    }
    key.push(CodedNumber::Raw(inputs[k - 1].f32v));

    let decoded = decode_keys(&key, scale).ok()?;
    let mut report = KeyReport {
        scale,
        source: fit.source,
        repaired: Vec::new(),
        max_error: 0.0,
    };
    for j in 0..k {
        let d = decoded[j];
        if j > 0 {
            let want = inputs[j].f32v.partial_cmp(&inputs[j - 1].f32v)?;
            if d.partial_cmp(&decoded[j - 1])? != want {
                return None;
            }
        }
        let err = (d as f64 - inputs[j].value).abs();
        let ok = if fit.exact_f32 {
            d == inputs[j].f32v
        } else {
            // The bound, plus the f32 rounding of the output and of the printed key.
            let slack = (d.abs().max(inputs[j].f32v.abs()) as f64) * f32::EPSILON as f64;
            err <= fit.bound * (1.0 + 1e-9) + slack
        };
        if !ok {
            return None;
        }
        if d != inputs[j].f32v {
            report.repaired.push(RepairedKey {
                index: j,
                printed: inputs[j].value,
                decoded: d,
            });
        }
        report.max_error = report.max_error.max(err);
    }
    Some((key, scale, report))
}

/// Decodes the `key` field.
pub(crate) fn decode_keys(key: &[CodedNumber], ks: i32) -> Result<Vec<f32>, DecodeError> {
    if ks < 0 {
        return Err(DecodeError::BadStep {
            field: "ks",
            value: ks as f64,
        });
    }
    let k = key.len();
    let raw = |j: usize| -> Result<f32, DecodeError> {
        let v = key[j].as_f32();
        if v.is_finite() {
            Ok(v)
        } else {
            Err(DecodeError::BadValue {
                field: "key",
                index: j,
                reason: "a key must be a finite number",
            })
        }
    };
    if ks == 0 || k <= 2 {
        return (0..k).map(raw).collect();
    }
    let s = ks as f64;
    let end_int = |j: usize| -> Result<i64, DecodeError> {
        let x = raw(j)? as f64 * s;
        if x.abs() < INT_LIMIT as f64 {
            Ok(x.round() as i64)
        } else {
            Err(DecodeError::Overflow {
                field: "key",
                index: j,
            })
        }
    };
    let first = end_int(0)?;
    let last = end_int(k - 1)?;
    let mut out = Vec::with_capacity(k);
    out.push(raw(0)?);
    let mut cur = first;
    for j in 0..k - 2 {
        let idx = j + 1;
        let r = super::errors::int_entry(key, "key", idx)?;
        let next = predict(cur, last, (k - 1 - j) as i64)
            .and_then(|p| p.checked_add(r))
            .filter(|i| (*i as i128).abs() < INT_LIMIT)
            .ok_or(DecodeError::Overflow {
                field: "key",
                index: idx,
            })?;
        out.push((next as f64 / s) as f32);
        cur = next;
    }
    out.push(raw(k - 1)?);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn printed(texts: &[&'static str]) -> Vec<PrintedNumber<'static>> {
        texts
            .iter()
            .map(|t| PrintedNumber::parse(t).unwrap())
            .collect()
    }

    #[test]
    fn one_and_two_keys_are_raw() {
        for texts in [&["0.5"][..], &["0", "1"][..]] {
            let (key, ks, rep) = encode_keys(&printed(texts), &KeyOptions::default()).unwrap();
            assert_eq!(ks, 0);
            assert_eq!(rep.source, ScaleSource::Raw);
            assert_eq!(decode_keys(&key, ks).unwrap().len(), texts.len());
        }
    }

    #[test]
    fn decoder_rejects_bad_fields() {
        let key = vec![
            CodedNumber::Raw(0.0),
            CodedNumber::Raw(0.5),
            CodedNumber::Raw(1.0),
        ];
        assert!(matches!(
            decode_keys(&key, 4),
            Err(DecodeError::NotAnInteger { index: 1, .. })
        ));
        assert!(matches!(
            decode_keys(&key, -1),
            Err(DecodeError::BadStep { .. })
        ));
        // `key` is MFFloat: a residual beyond 2^24 is not exact in f32.
        for r in [i64::MAX, (1 << 24) + 2] {
            let key = vec![
                CodedNumber::Raw(0.0),
                CodedNumber::Int(r),
                CodedNumber::Raw(1.0),
            ];
            let e = decode_keys(&key, 4).unwrap_err();
            assert!(
                e.to_string()
                    .starts_with("field key, entry 1: not exactly representable as f32"),
                "{e}"
            );
        }
        let key = vec![
            CodedNumber::Raw(f32::NAN),
            CodedNumber::Int(0),
            CodedNumber::Raw(1.0),
        ];
        assert!(matches!(
            decode_keys(&key, 4),
            Err(DecodeError::BadValue { .. })
        ));
        let key = vec![
            CodedNumber::Raw(1e30),
            CodedNumber::Int(0),
            CodedNumber::Raw(1.0),
        ];
        assert!(matches!(
            decode_keys(&key, 1_000_000),
            Err(DecodeError::Overflow { .. })
        ));
    }

    #[test]
    fn residuals_beyond_2_pow_24_store_the_keys_raw() {
        // Keys on the 10^-9 grid that are far from evenly spaced: the residuals of S = 10^9
        // would exceed 2^24, so the keys are stored raw (lossless mode).
        let texts = ["0", "0.000000001", "0.5", "0.999999999", "1"];
        let keys = printed(&texts);
        let (key, ks, _) = encode_keys(&keys, &KeyOptions::lossless()).unwrap();
        assert_eq!(ks, 0, "{key:?}");
        let want: Vec<f32> = texts.iter().map(|t| t.parse().unwrap()).collect();
        assert_eq!(decode_keys(&key, ks).unwrap(), want);
        // Integral floats are residuals too, and the f32 of a token is all that counts.
        let key = [
            CodedNumber::Raw(0.0),
            CodedNumber::Raw(2.0),
            CodedNumber::parse("-1e0").unwrap(),
            CodedNumber::Raw(1.0),
        ];
        let ints = [
            CodedNumber::Raw(0.0),
            CodedNumber::Int(2),
            CodedNumber::Int(-1),
            CodedNumber::Raw(1.0),
        ];
        assert_eq!(
            decode_keys(&key, 6).unwrap(),
            decode_keys(&ints, 6).unwrap()
        );
    }

    #[test]
    fn text_value_mismatch_is_refused() {
        let keys = vec![
            PrintedNumber::new("0", 0.0),
            PrintedNumber::new("0.5", 0.25),
        ];
        assert!(matches!(
            encode_keys(&keys, &KeyOptions::default()),
            Err(Refusal::KeyTextMismatch { index: 1, .. })
        ));
    }
}
