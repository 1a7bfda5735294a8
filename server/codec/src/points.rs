//! PointSet coding (docs/coded-format.md §15): the points, in their order, on the position grid
//! of a PositionInterpolator's values (interpolator-coding.md §3: anchored at the first point,
//! `pos = R/(2^k − 1)` or a lossless decimal grid), delta coded, and the residuals range coded
//! into `data` as the value section of a version 3 CodedPositionInterpolator (§10.2) with an
//! empty key section. A point set's order is kept: a Color node beside it is per point, and a
//! Script may read the points by index.

use crate::interpolators::packed::{self, Streams};
use crate::interpolators::{
    lossless, positions, CodedNumber, DecodeError, PositionValues, Refusal,
};

/// The only version of a CodedPointSet: its integers travel in `data`, which every coded node
/// type calls version 3.
pub const VERSION: i32 = 3;

/// The fields of a CodedPointSet that the coder writes.
#[derive(Clone, Debug, PartialEq)]
pub struct CodedPointSet {
    /// The first point, raw: `coord.point` of the coded node.
    pub anchor: [f32; 3],
    /// The grid step (> 0), or −d for the decimal grid 10^−d.
    pub pos: f32,
    /// The base64 range-coded residuals.
    pub data: String,
}

/// What the coder chose, for reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSetReport {
    /// Bits over the largest coordinate range (`None` for a lossless grid).
    pub bits: Option<u32>,
    /// Largest distance between a point and its decoded point.
    pub max_error: f64,
}

/// Codes `points` (at least one) on the grid `values` asks for. `PositionValues::Raw` is
/// refused: a point set left raw is better left as text.
pub fn encode_point_set(
    points: &[[f64; 3]],
    values: &PositionValues,
) -> Result<(CodedPointSet, PointSetReport), Refusal> {
    // (The scene refuses an empty PointSet before it gets here, with its own reason.)
    if points.is_empty() {
        return Err(Refusal::NoKeys);
    }
    let vals: Vec<[f32; 3]> = points
        .iter()
        .enumerate()
        .map(|(index, p)| {
            let f = p.map(|x| x as f32);
            if f.iter().all(|x| x.is_finite()) {
                Ok(f)
            } else {
                Err(Refusal::NotFinite {
                    what: "point",
                    index,
                })
            }
        })
        .collect::<Result<_, _>>()?;
    let as_point = |r: Refusal| match r {
        Refusal::OutOfRange { index, .. } => Refusal::OutOfRange {
            what: "point",
            index,
        },
        Refusal::ToleranceUnreachable { tolerance, .. } => Refusal::ToleranceUnreachable {
            what: "points",
            tolerance,
        },
        other => other,
    };
    let (pos, bits, kv) = match *values {
        PositionValues::Bits(b) => {
            if !(1..=24).contains(&b) {
                return Err(Refusal::BadOption(format!(
                    "position bits must be 1 to 24, got {b}"
                )));
            }
            let step = positions::step_for_bits(&vals, b);
            let kv = positions::encode_values(&vals, step).map_err(as_point)?;
            (step, Some(b), kv)
        }
        PositionValues::Tolerance(t) => {
            if !(t > 0.0 && t.is_finite()) {
                return Err(Refusal::BadOption(format!(
                    "position tolerance must be positive, got {t}"
                )));
            }
            let (step, b, kv) = positions::choose_for_tolerance(&vals, t).map_err(as_point)?;
            (step, Some(b), kv)
        }
        PositionValues::Lossless => match lossless::lossless_positions(&vals) {
            Some((step, kv)) => (step, None, kv),
            None => return Err(Refusal::NoLosslessGrid { what: "point" }),
        },
        PositionValues::Raw => {
            return Err(Refusal::BadOption(
                "a CodedPointSet's points are always on a grid".into(),
            ))
        }
    };
    let decoded =
        positions::decode_values(&kv, vals.len(), pos).expect("the encoder's own output decodes");
    let max_error = positions::max_error(&vals, &decoded);
    let residuals = kv[3..]
        .chunks_exact(3)
        .map(|c| {
            let int = |n: &CodedNumber| n.as_int().expect("residuals are within ±2^24") as i32;
            [int(&c[0]), int(&c[1]), int(&c[2]), 0]
        })
        .collect();
    let data = packed::pack(
        &Streams {
            keys: Vec::new(),
            values: residuals,
        },
        false,
    );
    let anchor = [kv[0].as_f32(), kv[1].as_f32(), kv[2].as_f32()];
    Ok((
        CodedPointSet { anchor, pos, data },
        PointSetReport { bits, max_error },
    ))
}

/// Decodes a CodedPointSet from its fields as read: `version`, the numbers of `coord.point`
/// (exactly the anchor), `pos` and `data`.
pub fn decode_point_set(
    version: i32,
    anchor: &[CodedNumber],
    pos: f32,
    data: &str,
) -> Result<Vec<[f32; 3]>, DecodeError> {
    if version != VERSION {
        return Err(DecodeError::UnknownVersion(version));
    }
    if data.is_empty() {
        return Err(DecodeError::Data {
            at: None,
            message: "a CodedPointSet needs its data".into(),
        });
    }
    // Raw points have no place in the node: every CodedPointSet is on a grid.
    if pos == 0.0 {
        return Err(DecodeError::BadStep {
            field: "pos",
            value: 0.0,
        });
    }
    if anchor.len() != 3 {
        return Err(DecodeError::BadLength {
            field: "coord.point",
            expected: "3 (the first point)".into(),
            found: anchor.len(),
        });
    }
    let s = packed::unpack(data, false)?;
    if !s.keys.is_empty() {
        return Err(DecodeError::Data {
            at: None,
            message: format!(
                "holds {} key residuals, which a CodedPointSet does not have",
                s.keys.len()
            ),
        });
    }
    let mut kv = anchor.to_vec();
    for r in &s.values {
        kv.extend(r[..3].iter().map(|&x| CodedNumber::Int(x as i64)));
    }
    positions::decode_values(&kv, 1 + s.values.len(), pos).map_err(point_error)
}

/// The positions decoder names its array `keyValue`: here entries 0–2 are `coord.point` and
/// the rest came from `data`.
fn point_error(e: DecodeError) -> DecodeError {
    let rename = |field: &'static str, index: usize| {
        if field == "keyValue" && index < 3 {
            ("coord.point", false)
        } else if field == "keyValue" {
            ("point", true)
        } else {
            (field, false)
        }
    };
    let (renamed, unpacked) = match e {
        DecodeError::BadValue {
            field,
            index,
            reason,
        } => {
            let (field, u) = rename(field, index);
            (
                DecodeError::BadValue {
                    field,
                    index,
                    reason,
                },
                u,
            )
        }
        DecodeError::Overflow { field, index } => {
            let (field, u) = rename(field, index);
            (DecodeError::Overflow { field, index }, u)
        }
        DecodeError::NotAnInteger { field, index } => {
            let (field, u) = rename(field, index);
            (DecodeError::NotAnInteger { field, index }, u)
        }
        other => (other, false),
    };
    if unpacked {
        DecodeError::Unpacked(Box::new(renamed))
    } else {
        renamed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points() -> Vec<[f64; 3]> {
        // A spiral with a far outlier: residuals of every size and sign.
        let mut p: Vec<[f64; 3]> = (0..200)
            .map(|i| {
                let t = i as f64 * 0.1;
                [t.cos() * t, t.sin() * t, 0.05 * t - 3.0]
            })
            .collect();
        p.push([150.0, -80.0, 12.5]);
        p
    }

    #[test]
    fn points_come_back_within_half_a_step_in_their_order() {
        let p = points();
        let (c, report) = encode_point_set(&p, &PositionValues::Bits(12)).unwrap();
        let anchor: Vec<CodedNumber> = c.anchor.iter().map(|&x| CodedNumber::Raw(x)).collect();
        let back = decode_point_set(VERSION, &anchor, c.pos, &c.data).unwrap();
        assert_eq!(back.len(), p.len());
        let half_diag = (3f64).sqrt() * c.pos as f64 / 2.0 + 1e-9;
        for (a, b) in p.iter().zip(&back) {
            let d = (0..3)
                .map(|i| (a[i] - b[i] as f64).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(d <= half_diag + 1e-4 * a[0].abs().max(1.0), "{a:?} {b:?}");
        }
        assert_eq!(back[0], c.anchor);
        assert!(report.max_error > 0.0 && report.max_error <= half_diag + 1e-5);
    }

    #[test]
    fn lossless_gives_back_every_f32_or_refuses() {
        let p = [[0.5, 1.25, -2.0], [0.75, 1.0, -2.5], [3.0, 0.0, 7.125]];
        let (c, report) = encode_point_set(&p, &PositionValues::Lossless).unwrap();
        let anchor: Vec<CodedNumber> = c.anchor.iter().map(|&x| CodedNumber::Raw(x)).collect();
        let back = decode_point_set(VERSION, &anchor, c.pos, &c.data).unwrap();
        let want: Vec<[f32; 3]> = p.iter().map(|v| v.map(|x| x as f32)).collect();
        assert_eq!(back, want);
        assert_eq!(report.max_error, 0.0);
        // Two points always lie on a grid of their difference; a third with 14 decimals does not.
        let odd = [
            [1.2345678e-7, 0.0, 0.0],
            [0.5, 0.0, 0.0],
            [0.25, 0.125, 0.3],
        ];
        assert_eq!(
            encode_point_set(&odd, &PositionValues::Lossless),
            Err(Refusal::NoLosslessGrid { what: "point" })
        );
    }

    #[test]
    fn one_point_is_its_anchor() {
        let (c, _) = encode_point_set(&[[1.5, -2.0, 3.0]], &PositionValues::Bits(12)).unwrap();
        let anchor: Vec<CodedNumber> = c.anchor.iter().map(|&x| CodedNumber::Raw(x)).collect();
        assert_eq!(
            decode_point_set(VERSION, &anchor, c.pos, &c.data).unwrap(),
            vec![[1.5, -2.0, 3.0]]
        );
    }

    #[test]
    fn malformed_nodes_are_rejected() {
        let p = points();
        let (c, _) = encode_point_set(&p, &PositionValues::Bits(10)).unwrap();
        let anchor: Vec<CodedNumber> = c.anchor.iter().map(|&x| CodedNumber::Raw(x)).collect();
        let err = |v: i32, a: &[CodedNumber], pos: f32, d: &str| {
            decode_point_set(v, a, pos, d).unwrap_err().to_string()
        };
        assert!(err(1, &anchor, c.pos, &c.data).contains("version 1"));
        assert!(err(3, &anchor, c.pos, "").contains("needs its data"));
        assert!(err(3, &anchor, 0.0, &c.data).contains("pos"));
        assert!(err(3, &anchor[..2], c.pos, &c.data).contains("coord.point"));
        for cut in 0..c.data.len() {
            assert!(
                decode_point_set(VERSION, &anchor, c.pos, &c.data[..cut]).is_err(),
                "cut at {cut}"
            );
        }
        // An interpolator's data with key residuals is not a point set's.
        let keyed = packed::pack(
            &Streams {
                keys: vec![1, 2],
                values: vec![[1, 0, 0, 0]],
            },
            false,
        );
        assert!(err(3, &anchor, c.pos, &keyed).contains("key residuals"));
        // A residual that takes a coordinate beyond f32 is an error on an unpacked entry.
        let far = packed::pack(
            &Streams {
                keys: Vec::new(),
                values: vec![[1 << 24, 0, 0, 0]],
            },
            false,
        );
        let big = [
            CodedNumber::Raw(3.0e38),
            CodedNumber::Raw(0.0),
            CodedNumber::Raw(0.0),
        ];
        assert!(err(3, &big, 1.0e31, &far).starts_with("data, unpacked field point"));
    }
}
