//! OrientationInterpolator values (spec §7.3): 6-way axis projection, two quantized and
//! delta-coded axis components on a grid anchored at 0, quantized and delta-coded angles on a
//! grid anchored at the first angle.
//!
//! Each key's (axis, angle) is coded as given (not canonicalized), so (a, t), (−a, −t) and
//! t ± 2π all decode to the rotation they were. The tolerance τ is checked on rotations, as a
//! browser shows them: the angle between original and decoded key rotations, and between the
//! original and decoded animation at t = 1/8 … 7/8 between consecutive keys, with slerp along the
//! shorter arc. Where plain rounding fails that check (typically two keys nearly 180° apart, whose
//! shorter arc a small error could flip), the encoder tries the 26 neighbouring grid points of
//! that key. The steps start at the spec's (axs = τ·sqrt(2/3), ang = 2τ); when they do not
//! work, smaller steps are tried in order of their cost, then halved until they work.

use super::errors::{DecodeError, Refusal};
use super::key_scale::INT_LIMIT;
use super::quat::{
    quat_dot, quaternion_rotation_angle, rotation_to_quaternion, slerp_shorter_arc, unit_axis, Quat,
};
use super::CodedNumber;

/// Interpolation samples between two keys (t = k/8, k = 1..7).
const SAMPLES: usize = 8;
/// Consecutive keys whose quaternions have |dot| below this are diagonally opposite within f32
/// noise: VRML97 leaves their interpolation undefined, so only the keys themselves are checked.
const AMBIGUOUS_DOT: f64 = 1e-6;
/// Step halvings before giving up.
const MAX_ROUNDS: u32 = 48;
/// The step search tries the spec's steps times 2^(−i/4), i = 0..=STEP_QUARTERS.
const STEP_QUARTERS: u32 = 12;

/// What the rotation coder did; errors in degrees.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RotationReport {
    pub axs: f32,
    pub ang: f32,
    /// Largest angle between an original and a decoded key rotation.
    pub max_key_error_deg: f64,
    /// Largest angle between the original and decoded animation at t = k/8 between keys.
    pub max_interpolated_error_deg: f64,
    /// Largest angle between an original and a decoded (normalized) axis, keys 1.. only.
    pub max_axis_error_deg: f64,
    /// Largest |decoded angle − original angle|, keys 1.. only.
    pub max_angle_error_deg: f64,
    /// Halvings needed after the step search (0 when one of the searched step pairs worked).
    pub step_halvings: u32,
    /// Keys coded on a neighbouring grid point instead of the nearest one.
    pub adjusted_keys: usize,
    /// j such that keys j and j+1 are diagonally opposite (interpolation undefined).
    pub ambiguous_pairs: Vec<usize>,
}

pub(crate) struct RotationCoding {
    pub key_value: Vec<CodedNumber>,
    pub axs: f32,
    pub ang: f32,
    pub report: RotationReport,
}

fn widen(v: [f32; 4]) -> [f64; 4] {
    [v[0] as f64, v[1] as f64, v[2] as f64, v[3] as f64]
}

/// Raw values (`axs 0 ang 0`).
pub(crate) fn raw_rotations(vals: &[[f32; 4]]) -> RotationCoding {
    RotationCoding {
        key_value: vals
            .iter()
            .flatten()
            .map(|&x| CodedNumber::Raw(x))
            .collect(),
        axs: 0.0,
        ang: 0.0,
        report: RotationReport::default(),
    }
}

/// Projection code (0:+x 1:−x 2:+y 3:−y 4:+z 5:−z) and the two other components in index order.
fn project(axis: [f64; 3]) -> (usize, [f64; 2]) {
    let n = unit_axis(axis);
    let mut a = 0;
    for i in 1..3 {
        if n[i].abs() > n[a].abs() {
            a = i;
        }
    }
    let code = 2 * a + usize::from(n[a] < 0.0);
    let others: Vec<f64> = (0..3).filter(|&i| i != a).map(|i| n[i]).collect();
    (code, [others[0], others[1]])
}

/// One decoded key, exactly as the decoder computes it.
fn decode_key(
    code: usize,
    qa: [i64; 2],
    qalpha: i64,
    axs: f32,
    ang: f32,
    alpha0: f32,
) -> Result<[f32; 4], &'static str> {
    let (axs, ang) = (axs as f64, ang as f64);
    let c = [qa[0] as f64 * axs, qa[1] as f64 * axs];
    if c.iter().any(|x| x.abs() > 1.0 + 2.0 * axs) {
        return Err("axis component outside [-1, 1]");
    }
    let big = (1.0 - c[0] * c[0] - c[1] * c[1]).max(0.0).sqrt();
    let a = code / 2;
    let mut v = [0.0f64; 3];
    v[a] = if code % 2 == 1 { -big } else { big };
    let mut m = 0;
    for (i, slot) in v.iter_mut().enumerate() {
        if i != a {
            *slot = c[m];
            m += 1;
        }
    }
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !(n > 0.0) {
        return Err("zero axis");
    }
    let alpha = (alpha0 as f64 + qalpha as f64 * ang) as f32;
    if !alpha.is_finite() {
        return Err("angle overflows f32");
    }
    Ok([
        (v[0] / n) as f32,
        (v[1] / n) as f32,
        (v[2] / n) as f32,
        alpha,
    ])
}

fn rha_int(x: f64) -> Option<i64> {
    let r = x.round();
    (r.abs() < INT_LIMIT as f64).then_some(r as i64)
}

/// A candidate grid point: (key error, pair error, decoded key, its quaternion).
type Evaluated = (f64, f64, [f32; 4], Quat);

enum Fail {
    Refuse(Refusal),
    HalveAxis,
    HalveAngle,
    HalveBoth,
}

/// Codes the values within `tol` radians (see the module comment).
pub(crate) fn encode_rotations(vals: &[[f32; 4]], tol: f64) -> Result<RotationCoding, Refusal> {
    let orig: Vec<Quat> = vals
        .iter()
        .map(|&v| rotation_to_quaternion(widen(v)))
        .collect();
    let ambiguous: Vec<bool> = orig
        .windows(2)
        .map(|w| quat_dot(w[0], w[1]).abs() < AMBIGUOUS_DOT)
        .collect();
    let samples: Vec<Vec<Quat>> = orig
        .windows(2)
        .map(|w| {
            (1..SAMPLES)
                .map(|k| slerp_shorter_arc(w[0], w[1], k as f64 / SAMPLES as f64))
                .collect()
        })
        .collect();
    let axs0 = tol * (2.0f64 / 3.0).sqrt();
    let ang0 = 2.0 * tol;
    let finish = |mut coding: RotationCoding, halvings: u32| {
        coding.report.step_halvings = halvings;
        coding.report.ambiguous_pairs = (0..ambiguous.len()).filter(|&j| ambiguous[j]).collect();
        coding
    };
    // First the spec's steps scaled by 2^(−i/4) and 2^(−k/4), cheapest first: the text costs
    // about 2·i/4 bits per key for the two axis components and k/4 for the angle.
    let mut pairs: Vec<(u32, u32)> = (0..=STEP_QUARTERS)
        .flat_map(|i| (0..=STEP_QUARTERS).map(move |k| (i, k)))
        .collect();
    pairs.sort_by_key(|&(i, k)| (2 * i + k, i));
    for (i, k) in pairs {
        let axs = (axs0 * 2f64.powf(-(i as f64) / 4.0)) as f32;
        let ang = (ang0 * 2f64.powf(-(k as f64) / 4.0)) as f32;
        match attempt(vals, &orig, &ambiguous, &samples, axs, ang, tol) {
            Ok(coding) => return Ok(finish(coding, 0)),
            Err(Fail::Refuse(r)) => return Err(r),
            Err(_) => {}
        }
    }
    // Then halve from the finest of those until it works.
    let mut axs = (axs0 * 2f64.powf(-(STEP_QUARTERS as f64) / 4.0)) as f32;
    let mut ang = (ang0 * 2f64.powf(-(STEP_QUARTERS as f64) / 4.0)) as f32;
    for round in 1..=MAX_ROUNDS {
        match attempt(vals, &orig, &ambiguous, &samples, axs, ang, tol) {
            Ok(coding) => return Ok(finish(coding, round)),
            Err(Fail::Refuse(r)) => return Err(r),
            Err(Fail::HalveAxis) => axs /= 2.0,
            Err(Fail::HalveAngle) => ang /= 2.0,
            Err(Fail::HalveBoth) => {
                axs /= 2.0;
                ang /= 2.0;
            }
        }
    }
    Err(Refusal::ToleranceUnreachable {
        what: "orientation values",
        tolerance: tol.to_degrees(),
    })
}

/// The largest error between the original samples of a pair and the decoded pair's samples.
fn pair_error(samples: &[Quat], a: Quat, b: Quat) -> f64 {
    samples
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            quaternion_rotation_angle(s, slerp_shorter_arc(a, b, (k + 1) as f64 / SAMPLES as f64))
        })
        .fold(0.0, f64::max)
}

fn axis_angle_error(orig: [f32; 4], dec: [f32; 4]) -> f64 {
    let a = unit_axis([orig[0] as f64, orig[1] as f64, orig[2] as f64]);
    let b = unit_axis([dec[0] as f64, dec[1] as f64, dec[2] as f64]);
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let s = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
    s.atan2(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
}

#[allow(clippy::too_many_arguments)]
fn attempt(
    vals: &[[f32; 4]],
    orig: &[Quat],
    ambiguous: &[bool],
    samples: &[Vec<Quat>],
    axs: f32,
    ang: f32,
    tol: f64,
) -> Result<RotationCoding, Fail> {
    let alpha0 = vals[0][3];
    let grid = |c: f64, step: f32, index: usize| {
        rha_int(c / step as f64).ok_or(Fail::Refuse(Refusal::OutOfRange {
            what: "key value",
            index,
        }))
    };
    let (_, c0) = project([vals[0][0] as f64, vals[0][1] as f64, vals[0][2] as f64]);
    let mut prev_qa = [grid(c0[0], axs, 0)?, grid(c0[1], axs, 0)?];
    let mut prev_qalpha = 0i64;
    let mut prev_q = orig[0];
    let mut key_value: Vec<CodedNumber> = vals[0].iter().map(|&x| CodedNumber::Raw(x)).collect();
    let mut report = RotationReport {
        axs,
        ang,
        ..Default::default()
    };
    let within = |x: f64| x <= tol;

    for j in 1..vals.len() {
        let v = vals[j];
        let (code, c) = project([v[0] as f64, v[1] as f64, v[2] as f64]);
        let base = [
            grid(c[0], axs, j)?,
            grid(c[1], axs, j)?,
            grid(v[3] as f64 - alpha0 as f64, ang, j)?,
        ];
        let evaluate = |g: [i64; 3]| -> Option<Evaluated> {
            let d = decode_key(code, [g[0], g[1]], g[2], axs, ang, alpha0).ok()?;
            let q = rotation_to_quaternion(widen(d));
            let ke = quaternion_rotation_angle(orig[j], q);
            let pe = if ambiguous[j - 1] {
                0.0
            } else {
                pair_error(&samples[j - 1], prev_q, q)
            };
            Some((ke, pe, d, q))
        };
        let mut chosen = None;
        let first = evaluate(base);
        if let Some(e) = first {
            if within(e.0) && within(e.1) {
                chosen = Some((base, e));
            }
        }
        if chosen.is_none() {
            let mut best: Option<([i64; 3], Evaluated)> = None;
            for da in -1..=1i64 {
                for db in -1..=1i64 {
                    for dc in -1..=1i64 {
                        if da == 0 && db == 0 && dc == 0 {
                            continue;
                        }
                        let g = [base[0] + da, base[1] + db, base[2] + dc];
                        if let Some(e) = evaluate(g) {
                            let score = e.0.max(e.1);
                            if within(e.0)
                                && within(e.1)
                                && best.as_ref().is_none_or(|b| score < b.1 .0.max(b.1 .1))
                            {
                                best = Some((g, e));
                            }
                        }
                    }
                }
            }
            if best.is_some() {
                report.adjusted_keys += 1;
            }
            chosen = best;
        }
        let Some((g, (ke, pe, d, q))) = chosen else {
            // Which step limits this key? A failure with a good key error is a pair problem.
            return Err(match first {
                Some((ke, ..)) if within(ke) => Fail::HalveBoth,
                Some((_, _, d, _)) => {
                    let e_angle = (d[3] as f64 - v[3] as f64).abs();
                    let e_axis = 2.0 * (v[3] as f64 / 2.0).sin().abs() * axis_angle_error(v, d);
                    if e_angle >= e_axis {
                        Fail::HalveAngle
                    } else {
                        Fail::HalveAxis
                    }
                }
                None => Fail::HalveBoth,
            });
        };
        key_value.push(CodedNumber::Int(code as i64));
        for d in [g[0] - prev_qa[0], g[1] - prev_qa[1], g[2] - prev_qalpha] {
            // keyValue is MFRotation: its integers must be exact in f32.
            if !crate::fits_f32_exactly(d) {
                return Err(Fail::Refuse(Refusal::OutOfRange {
                    what: "key value",
                    index: j,
                }));
            }
            key_value.push(CodedNumber::Int(d));
        }
        prev_qa = [g[0], g[1]];
        prev_qalpha = g[2];
        prev_q = q;
        report.max_key_error_deg = report.max_key_error_deg.max(ke.to_degrees());
        report.max_interpolated_error_deg = report.max_interpolated_error_deg.max(pe.to_degrees());
        report.max_axis_error_deg = report
            .max_axis_error_deg
            .max(axis_angle_error(v, d).to_degrees());
        report.max_angle_error_deg = report
            .max_angle_error_deg
            .max((d[3] as f64 - v[3] as f64).abs().to_degrees());
    }
    Ok(RotationCoding {
        key_value,
        axs,
        ang,
        report,
    })
}

/// Decodes `k` rotations; `axs` and `ang` both 0 mean raw values.
pub(crate) fn decode_rotations(
    kv: &[CodedNumber],
    k: usize,
    axs: f32,
    ang: f32,
) -> Result<Vec<[f32; 4]>, DecodeError> {
    if kv.len() != 4 * k {
        return Err(DecodeError::BadLength {
            field: "keyValue",
            expected: format!("{}", 4 * k),
            found: kv.len(),
        });
    }
    for (field, s) in [("axs", axs), ("ang", ang)] {
        if !(s >= 0.0) || !s.is_finite() {
            return Err(DecodeError::BadStep {
                field,
                value: s as f64,
            });
        }
    }
    let raw = |i: usize| super::errors::finite_key_value(kv, i);
    let mut out = Vec::with_capacity(k);
    if k == 0 || (axs == 0.0 && ang == 0.0) {
        for j in 0..k {
            out.push([
                raw(4 * j)?,
                raw(4 * j + 1)?,
                raw(4 * j + 2)?,
                raw(4 * j + 3)?,
            ]);
        }
        return Ok(out);
    }
    if axs == 0.0 || ang == 0.0 {
        let (field, value) = if axs == 0.0 {
            ("axs", axs)
        } else {
            ("ang", ang)
        };
        return Err(DecodeError::BadStep {
            field,
            value: value as f64,
        });
    }
    let first = [raw(0)?, raw(1)?, raw(2)?, raw(3)?];
    out.push(first);
    let (_, c0) = project([first[0] as f64, first[1] as f64, first[2] as f64]);
    let mut qa = [
        (c0[0] / axs as f64).round() as i64,
        (c0[1] / axs as f64).round() as i64,
    ];
    let mut qalpha = 0i64;
    for j in 1..k {
        let base = 4 * j;
        let int = |i: usize| super::errors::int_entry(kv, "keyValue", i);
        let code = int(base)?;
        if !(0..=5).contains(&code) {
            return Err(DecodeError::BadValue {
                field: "keyValue",
                index: base,
                reason: "projection code must be 0 to 5",
            });
        }
        let add = |acc: i64, i: usize| -> Result<i64, DecodeError> {
            acc.checked_add(int(i)?)
                .filter(|x| (*x as i128).abs() < INT_LIMIT)
                .ok_or(DecodeError::Overflow {
                    field: "keyValue",
                    index: i,
                })
        };
        qa = [add(qa[0], base + 1)?, add(qa[1], base + 2)?];
        qalpha = add(qalpha, base + 3)?;
        let d = decode_key(code as usize, qa, qalpha, axs, ang, first[3]).map_err(|reason| {
            DecodeError::BadValue {
                field: "keyValue",
                index: base,
                reason,
            }
        })?;
        out.push(d);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_codes() {
        assert_eq!(project([1.0, 0.0, 0.0]).0, 0);
        assert_eq!(project([0.0, -2.0, 0.0]).0, 3);
        assert_eq!(project([0.0, 0.0, 0.0]), (4, [0.0, 0.0]));
        // Ties: the lowest index wins.
        assert_eq!(project([-1.0, 1.0, 1.0]).0, 1);
        assert_eq!(project([0.6, 0.8, 0.0]), (2, [0.6, 0.0]));
    }

    #[test]
    fn residuals_beyond_2_pow_24_are_refused_as_out_of_range() {
        // With steps this fine the axis residuals (about 0.7/1e-9) are not exact in f32: the
        // attempt is refused as out of range, and the caller stores the rotations raw.
        let vals = [[1.0f32, 0.0, 0.0, 0.5], [0.6, 0.8, 0.0, 0.5]];
        let orig: Vec<Quat> = vals
            .iter()
            .map(|&v| rotation_to_quaternion(widen(v)))
            .collect();
        let samples = vec![vec![orig[0]; SAMPLES - 1]];
        let tol = std::f64::consts::PI;
        let r = attempt(&vals, &orig, &[true], &samples, 1e-9, 0.01, tol);
        assert!(matches!(
            r,
            Err(Fail::Refuse(Refusal::OutOfRange { index: 1, .. }))
        ));
        let ok = attempt(&vals, &orig, &[true], &samples, 1e-6, 0.01, tol)
            .ok()
            .unwrap();
        assert!(ok
            .key_value
            .iter()
            .all(|n| n.as_int().is_some() || matches!(n, CodedNumber::Raw(_))));
    }

    #[test]
    fn decoder_rejects_bad_codes_and_steps() {
        let kv = |code| {
            vec![
                CodedNumber::Raw(1.0),
                CodedNumber::Raw(0.0),
                CodedNumber::Raw(0.0),
                CodedNumber::Raw(0.0),
                CodedNumber::Int(code),
                CodedNumber::Int(0),
                CodedNumber::Int(0),
                CodedNumber::Int(1),
            ]
        };
        assert!(decode_rotations(&kv(5), 2, 0.01, 0.02).is_ok());
        assert!(matches!(
            decode_rotations(&kv(6), 2, 0.01, 0.02),
            Err(DecodeError::BadValue { index: 4, .. })
        ));
        assert!(matches!(
            decode_rotations(&kv(-1), 2, 0.01, 0.02),
            Err(DecodeError::BadValue { .. })
        ));
        assert!(matches!(
            decode_rotations(&kv(0), 2, 0.0, 0.02),
            Err(DecodeError::BadStep { field: "axs", .. })
        ));
        assert!(matches!(
            decode_rotations(&kv(0), 2, f32::NAN, 0.02),
            Err(DecodeError::BadStep { .. })
        ));
        let mut bad = kv(0);
        bad[5] = CodedNumber::Int(1000);
        assert!(matches!(
            decode_rotations(&bad, 2, 0.01, 0.02),
            Err(DecodeError::BadValue { .. })
        ));
        bad[5] = CodedNumber::Raw(0.5);
        assert!(matches!(
            decode_rotations(&bad, 2, 0.01, 0.02),
            Err(DecodeError::NotAnInteger { index: 5, .. })
        ));
    }
}
