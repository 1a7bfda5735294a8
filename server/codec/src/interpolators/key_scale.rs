//! Recovering the integer time scale S of a key set (spec §7.1, §11 item 10).
//!
//! The keys of most animations are frame numbers divided by a frame count (the seed's 160).
//! The search below finds the smallest S such that every printed key is, within its printed
//! precision, a multiple of 1/S, and the integers keep the order of the keys. All arithmetic on
//! the printed digits is exact (i128), so no float margin is needed.
//!
//! Precision of a printed key (our reading of "one unit in the last printed digit"):
//! * the spec's strict bound is ε = ½·10^(−D), D = the most decimals of any key;
//! * the repair bound is one unit of the key's own last significant digit, where a key printed
//!   with fewer significant digits than the longest key (P digits) is taken to have had trailing
//!   zeros stripped (`%g` prints 0.1 for 0.100000), and never finer than 10^(−D).
//!
//! A scale that fits every key exactly changes nothing and wins: it is the smallest one, the
//! common denominator of the printed keys, whenever it is within the search. Only when there is
//! none may a scale change keys (a *repair*), and then by at most the key tolerance τ (the one
//! of the lossy fallback), and it must be plausible: the chance that keys this precise fit some
//! scale ≤ S by accident must be below 10% (see `plausible`).

use super::printed::{parse_decimal, pow10, Decimal};

/// Largest scale tried by the search (spec: S_max = min(10^D, 100000)).
pub(crate) const SEARCH_LIMIT: i128 = 100_000;
/// Largest scale of the lossy fallback (spec: 2^24).
pub(crate) const LOSSY_LIMIT: i64 = 1 << 24;
/// Integers must stay below 2^53 so that the decoder's f64 arithmetic is exact.
pub(crate) const INT_LIMIT: i128 = 1 << 53;

/// How the key scale was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScaleSource {
    /// No scale: keys are stored raw (`ks 0`). Always the case for 1 or 2 keys.
    Raw,
    /// Every key is an exact multiple of 1/S: nothing is changed.
    Exact,
    /// Keys repaired within half a unit of the D-th decimal (the spec's rule).
    Strict,
    /// Keys repaired within one unit of each key's last printed digit (§11 item 10).
    LastDigit,
    /// Lossless mode: I_j/S reads back as exactly the same f32 as each printed key.
    ExactF32,
    /// No scale fits: S = 10^D, the printed decimal grid (lossless).
    DecimalGrid,
    /// Lossy fallback: keys quantized to 1/S (too many decimals, or not plain decimals).
    Quantized,
}

/// One key as the scale search sees it.
#[derive(Clone, Debug)]
pub(crate) struct KeyInput {
    pub dec: Option<Decimal>,
    pub value: f64,
    pub f32v: f32,
}

impl KeyInput {
    pub fn new(text: &str, value: f64) -> KeyInput {
        let f32v = text.trim().parse::<f32>().unwrap_or(value as f32);
        KeyInput {
            dec: parse_decimal(text),
            value,
            f32v,
        }
    }
}

/// A scale and the key integers I_j on it.
#[derive(Clone, Debug)]
pub(crate) struct ScaleFit {
    pub scale: i64,
    pub ints: Vec<i64>,
    pub source: ScaleSource,
    /// Largest allowed |I_j/S − printed key| (before f32 rounding of the output).
    pub bound: f64,
    /// The decoded keys must equal the printed keys' f32 exactly.
    pub exact_f32: bool,
}

/// Options of the search (the public `KeyOptions` minus what does not concern it).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SearchOptions {
    pub lossless: bool,
    pub last_digit_repair: bool,
    pub fallback_tolerance: Option<f64>,
}

/// Finds the key scale. `None` means: store the keys raw.
pub(crate) fn recover_scale(keys: &[KeyInput], opts: SearchOptions) -> Option<ScaleFit> {
    if keys.len() < 3 {
        return None;
    }
    if let Some(fit) = exact_search(keys, opts) {
        return Some(fit);
    }
    if opts.lossless {
        return None;
    }
    lossy_fallback(keys, opts.fallback_tolerance)
}

/// Round half away from zero of n/d for d > 0.
pub(crate) fn rha_div(n: i128, d: i128) -> i128 {
    if n >= 0 {
        (2 * n + d) / (2 * d)
    } else {
        -((-2 * n + d) / (2 * d))
    }
}

fn exact_search(keys: &[KeyInput], opts: SearchOptions) -> Option<ScaleFit> {
    let decs: Vec<Decimal> = keys.iter().map(|k| k.dec).collect::<Option<Vec<_>>>()?;
    let d_max = decs.iter().map(|d| d.decimals).max()?;
    let pow = pow10(d_max)?;
    // A_j = key_j · 10^D, exact.
    let mut a = Vec::with_capacity(decs.len());
    for d in &decs {
        a.push(d.mantissa.checked_mul(pow10(d_max - d.decimals)?)?);
    }
    let order: Vec<std::cmp::Ordering> = a.windows(2).map(|w| w[1].cmp(&w[0])).collect();
    let p_max = decs.iter().map(|d| d.sig_digits).max().unwrap_or(0) as i64;
    // Repair tolerance of key j as a multiple of 10^(−D): one unit of its last significant digit.
    let tol_units: Vec<i128> = decs
        .iter()
        .map(|d| {
            let t = match d.lead_exp {
                None => d_max as i64,
                Some(lead) => (d.decimals as i64)
                    .max(p_max - 1 - lead as i64)
                    .min(d_max as i64),
            };
            pow10((d_max as i64 - t) as u32).unwrap_or(1)
        })
        .collect();
    let is_integer: Vec<bool> = a.iter().map(|&x| x % pow == 0).collect();
    let s_max = pow.min(SEARCH_LIMIT);
    if !opts.lossless {
        if let Some(fit) = common_denominator(&a, pow).filter(|f| f.scale as i128 <= s_max) {
            return Some(fit);
        }
    }
    // No exact scale in the search: a repair may move a key by τ at most (0: no repairs).
    let tau = key_tolerance(keys, opts.fallback_tolerance).unwrap_or(0.0);
    let mut ints = vec![0i64; a.len()];
    let mut errs = vec![0i128; a.len()];

    for s in 1..=s_max {
        if opts.lossless {
            if fits(&a, &order, pow, s, &mut ints, &mut errs, |j, i, _| {
                ((i as f64) / (s as f64)) as f32 == keys[j].f32v
            }) {
                return Some(ScaleFit {
                    scale: s as i64,
                    ints,
                    source: ScaleSource::ExactF32,
                    bound: 0.0,
                    exact_f32: true,
                });
            }
            continue;
        }
        // |key − I/S| = err/(S·10^D) must stay within τ.
        let moved_max = tau * s as f64 * pow as f64;
        let ok = if opts.last_digit_repair {
            fits(&a, &order, pow, s, &mut ints, &mut errs, |j, _, e| {
                e <= s * tol_units[j] && e as f64 <= moved_max
            })
        } else {
            fits(&a, &order, pow, s, &mut ints, &mut errs, |_, _, e| {
                2 * e <= s && e as f64 <= moved_max
            })
        };
        if !ok {
            continue;
        }
        let strict = errs.iter().all(|&e| 2 * e <= s);
        // Chance per key of an accidental fit: 2·ε_j·S (ε_j in units of 10^(−D): half or tol).
        let per_key_units: Vec<f64> = (0..a.len())
            .map(|j| if strict { 0.5 } else { tol_units[j] as f64 })
            .collect();
        if plausible(&a, &is_integer, &per_key_units, pow, s) {
            let digit_bound = if strict {
                0.5 / pow as f64
            } else {
                (0..a.len())
                    .map(|j| tol_units[j] as f64)
                    .fold(0.0, f64::max)
                    / pow as f64
            };
            let bound = digit_bound.min(tau);
            let source = if strict {
                ScaleSource::Strict
            } else {
                ScaleSource::LastDigit
            };
            return Some(ScaleFit {
                scale: s as i64,
                ints,
                source,
                bound,
                exact_f32: false,
            });
        }
    }
    // No scale: the printed decimal grid itself, when it fits SFInt32 and the f64 decoder.
    if d_max <= 9 && a.iter().all(|x| x.abs() < INT_LIMIT) {
        let ints = a.iter().map(|&x| x as i64).collect();
        return Some(ScaleFit {
            scale: pow as i64,
            ints,
            source: ScaleSource::DecimalGrid,
            bound: 0.0,
            exact_f32: opts.lossless,
        });
    }
    None
}

/// The smallest scale on which every key is exact: the least common multiple of the keys'
/// denominators 10^D / gcd(A_j, 10^D). `None` if it or an integer overflows the limits.
fn common_denominator(a: &[i128], pow: i128) -> Option<ScaleFit> {
    let mut scale: i128 = 1;
    for &x in a {
        let den = pow / gcd(x.abs(), pow);
        scale = scale.checked_mul(den / gcd(scale, den))?;
        if scale > i64::MAX as i128 {
            return None;
        }
    }
    let ints = a
        .iter()
        .map(|&x| {
            let i = x.checked_mul(scale)? / pow;
            (i.abs() < INT_LIMIT).then_some(i as i64)
        })
        .collect::<Option<Vec<i64>>>()?;
    Some(ScaleFit {
        scale: scale as i64,
        ints,
        source: ScaleSource::Exact,
        bound: 0.0,
        exact_f32: false,
    })
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The key tolerance τ: as set, or 1e−4 of the key span. `None` if it is not a positive number.
fn key_tolerance(keys: &[KeyInput], tolerance: Option<f64>) -> Option<f64> {
    let lo = keys.iter().map(|k| k.value).fold(f64::INFINITY, f64::min);
    let hi = keys
        .iter()
        .map(|k| k.value)
        .fold(f64::NEG_INFINITY, f64::max);
    let tau = tolerance.unwrap_or(1e-4 * (hi - lo));
    (tau > 0.0 && tau.is_finite()).then_some(tau)
}

/// Checks scale `s`: computes I_j = rha(A_j·s/10^D) and err_j = |A_j·s − I_j·10^D|, asks
/// `accept(j, I_j, err_j)` and checks that the I_j keep the order of the keys. Stops at the
/// first failure.
fn fits(
    a: &[i128],
    order: &[std::cmp::Ordering],
    pow: i128,
    s: i128,
    ints: &mut [i64],
    errs: &mut [i128],
    accept: impl Fn(usize, i64, i128) -> bool,
) -> bool {
    for j in 0..a.len() {
        let Some(n) = a[j].checked_mul(s) else {
            return false;
        };
        let i = rha_div(n, pow);
        if i.abs() >= INT_LIMIT {
            return false;
        }
        let err = (n - i * pow).abs();
        if !accept(j, i as i64, err) {
            return false;
        }
        if j > 0 && (i as i64).cmp(&ints[j - 1]) != order[j - 1] {
            return false;
        }
        ints[j] = i as i64;
        errs[j] = err;
    }
    true
}

/// A repairing scale is plausible when keys this precise would fit some scale ≤ s by accident
/// with a chance below 10%: Σ_j −log10(2·ε_j·s) ≥ log10(s) + 1 over the distinct non-integer
/// keys (an integer key fits every scale and proves nothing).
fn plausible(a: &[i128], is_integer: &[bool], eps_units: &[f64], pow: i128, s: i128) -> bool {
    let mut evidence = 0.0;
    for j in 0..a.len() {
        if is_integer[j] || (j > 0 && a[j] == a[j - 1]) {
            continue;
        }
        let p = (2.0 * eps_units[j] * s as f64 / pow as f64).min(1.0);
        evidence -= p.log10();
    }
    evidence >= (s as f64).log10() + 1.0
}

/// Spec §7.1 fallback: S = ⌈1/(2τ)⌉, doubled until the integers keep the order of the keys.
fn lossy_fallback(keys: &[KeyInput], tolerance: Option<f64>) -> Option<ScaleFit> {
    let tau = key_tolerance(keys, tolerance)?;
    let s0 = (1.0 / (2.0 * tau)).ceil().max(1.0);
    if s0 > LOSSY_LIMIT as f64 {
        return None;
    }
    let mut s = s0 as i64;
    'scale: while s <= LOSSY_LIMIT {
        let mut ints = Vec::with_capacity(keys.len());
        for (j, k) in keys.iter().enumerate() {
            let x = k.value * s as f64;
            if !(x.abs() < INT_LIMIT as f64) {
                return None;
            }
            let i = rha_f64(x) as i64;
            if j > 0 {
                let want = k.value.partial_cmp(&keys[j - 1].value)?;
                if i.cmp(&ints[j - 1]) != want {
                    s *= 2;
                    continue 'scale;
                }
            }
            ints.push(i);
        }
        return Some(ScaleFit {
            scale: s,
            ints,
            source: ScaleSource::Quantized,
            bound: 0.5 / s as f64,
            exact_f32: false,
        });
    }
    None
}

/// Round half away from zero on f64.
pub(crate) fn rha_f64(x: f64) -> f64 {
    x.round()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(texts: &[&str]) -> Vec<KeyInput> {
        texts
            .iter()
            .map(|t| KeyInput::new(t, t.parse().unwrap()))
            .collect()
    }

    const DEFAULT: SearchOptions = SearchOptions {
        lossless: false,
        last_digit_repair: true,
        fallback_tolerance: None,
    };

    #[test]
    fn exact_scale_of_the_worked_example() {
        let fit = recover_scale(&inputs(&["0", "0.2", "0.4", "0.8", "1"]), DEFAULT).unwrap();
        assert_eq!((fit.scale, fit.source), (5, ScaleSource::Exact));
        assert_eq!(fit.ints, vec![0, 1, 2, 4, 5]);
    }

    #[test]
    fn implausible_repair_is_rejected() {
        // 0.34 is within half a unit of 10/29 but nothing suggests 29 frames: keep 34/100.
        let fit = recover_scale(&inputs(&["0", "0.34", "1"]), DEFAULT).unwrap();
        assert_eq!((fit.scale, fit.source), (50, ScaleSource::Exact));
        // 0.33 would be a plausible repair for 1/3, but 33/100 is exact and moving the key by
        // 0.0033 is beyond the key tolerance (1e-4 of the span).
        let fit = recover_scale(&inputs(&["0", "0.33", "1"]), DEFAULT).unwrap();
        assert_eq!((fit.scale, fit.source), (100, ScaleSource::Exact));
        // Six %g digits of i/3 have no exact scale in the search: the repair moves them by 3.3e-7.
        let fit = recover_scale(&inputs(&["0", "0.333333", "0.666667", "1"]), DEFAULT).unwrap();
        assert_eq!((fit.scale, fit.source), (3, ScaleSource::Strict));
    }

    #[test]
    fn an_exact_scale_wins_over_a_repair() {
        // animated/bicman.wrl: S = 30 fits within half a unit (0.03 → 1/30) but 100 is exact.
        let keys = inputs(&["0", "0.03", "0.1", "0.13", "0.5", "0.7", "1"]);
        for last_digit_repair in [true, false] {
            let opts = SearchOptions {
                last_digit_repair,
                ..DEFAULT
            };
            let fit = recover_scale(&keys, opts).unwrap();
            assert_eq!((fit.scale, fit.source), (100, ScaleSource::Exact));
            assert_eq!(fit.ints, vec![0, 3, 10, 13, 50, 70, 100]);
        }
        // The smallest exact scale is the common denominator, not 10^D.
        let fit = recover_scale(&inputs(&["0", "0.125", "0.5", "0.75", "1"]), DEFAULT).unwrap();
        assert_eq!((fit.scale, fit.source), (8, ScaleSource::Exact));
    }

    #[test]
    fn a_repair_never_moves_a_key_beyond_the_key_tolerance() {
        // i/7 printed with 7 digits: S = 7 moves each key by < 5e-8, fine at the default τ, but
        // not when τ is set below that.
        let keys = inputs(&["0", "0.1428571", "0.2857143", "0.4285714", "1"]);
        let fit = recover_scale(&keys, DEFAULT).unwrap();
        assert_eq!(fit.scale, 7);
        let tight = SearchOptions {
            fallback_tolerance: Some(1e-8),
            ..DEFAULT
        };
        let fit = recover_scale(&keys, tight).unwrap();
        assert_eq!(
            (fit.scale, fit.source),
            (10_000_000, ScaleSource::DecimalGrid)
        );
        for (k, i) in keys.iter().zip(&fit.ints) {
            assert!((*i as f64 / fit.scale as f64 - k.value).abs() <= fit.bound.max(1e-8));
        }
    }

    #[test]
    fn exponent_notation_is_read_exactly() {
        let fit = recover_scale(&inputs(&["0", "2.5e-1", "5E-1", "1"]), DEFAULT).unwrap();
        assert_eq!(fit.scale, 4);
    }

    #[test]
    fn long_keys_fall_back_to_quantized() {
        let fit = recover_scale(&inputs(&["0", "0.12345678901", "0.3", "1"]), DEFAULT).unwrap();
        assert_eq!(fit.source, ScaleSource::Quantized);
        assert_eq!(fit.scale, 5000);
        // In lossless mode any scale on which every key reads back as the same f32 will do.
        let lossless = SearchOptions {
            lossless: true,
            ..DEFAULT
        };
        let keys = inputs(&["0", "0.12345678901", "0.3", "1"]);
        let fit = recover_scale(&keys, lossless).unwrap();
        assert_eq!(fit.source, ScaleSource::ExactF32);
        for (k, i) in keys.iter().zip(&fit.ints) {
            assert_eq!((*i as f64 / fit.scale as f64) as f32, k.f32v);
        }
    }

    #[test]
    fn order_and_equal_keys_are_kept() {
        let fit = recover_scale(&inputs(&["0", "0.5", "0.5", "1", "0.75"]), DEFAULT).unwrap();
        assert_eq!(fit.ints, vec![0, 2, 2, 4, 3]);
    }
}
