//! Property tests of the interpolator coder: random key sets (regular, irregular, repeated,
//! unsorted, 1 and 2 keys) printed the ways exporters print them, random positions and
//! rotations. Rotations are compared as rotations, at the keys and between them as a browser
//! interpolates (slerp along the shorter arc).

use proptest::prelude::*;
use wrl_codec::interpolators::*;

/// The case count: `PROPTEST_CASES` if set, else the default given.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// How an exporter prints a key.
#[derive(Clone, Copy, Debug)]
enum Style {
    Fixed(usize),
    FixedStripped(usize),
    /// `%g` with this many significant digits.
    Sig(usize),
    ShortestF32,
}

fn print(v: f64, style: Style) -> String {
    let strip = |s: String| {
        if s.contains('.') {
            let t = s.trim_end_matches('0').trim_end_matches('.').to_string();
            if t.is_empty() || t == "-" {
                "0".to_string()
            } else {
                t
            }
        } else {
            s
        }
    };
    match style {
        Style::Fixed(d) => format!("{:.*}", d, v),
        Style::FixedStripped(d) => strip(format!("{:.*}", d, v)),
        Style::Sig(p) => {
            if v == 0.0 {
                return "0".into();
            }
            let lead = v.abs().log10().floor() as i64;
            let d = (p as i64 - 1 - lead).max(0) as usize;
            strip(format!("{:.*}", d, v))
        }
        Style::ShortestF32 => format!("{}", v as f32),
    }
}

fn decimals(text: &str) -> i32 {
    text.find('.').map_or(0, |p| (text.len() - p - 1) as i32)
}

fn style() -> impl Strategy<Value = Style> {
    prop_oneof![
        (1usize..9).prop_map(Style::Fixed),
        (1usize..9).prop_map(Style::FixedStripped),
        (3usize..9).prop_map(Style::Sig),
        Just(Style::ShortestF32),
    ]
}

/// Key values: frames on a scale (with repeats), irregular sorted, or unsorted.
fn key_values() -> impl Strategy<Value = Vec<f64>> {
    let regular = (1i64..400, prop::collection::vec(0i64..6, 0..40)).prop_map(|(s, steps)| {
        let mut f = 0i64;
        let mut out = vec![0.0];
        for st in steps {
            f += st;
            out.push(f as f64 / s as f64);
        }
        out
    });
    let irregular = prop::collection::vec(0.0f64..1.0, 1..40).prop_map(|mut v| {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    });
    let unsorted = prop::collection::vec(-2.0f64..3.0, 1..12);
    prop_oneof![4 => regular, 2 => irregular, 1 => unsorted]
}

fn check_keys(
    texts: &[String],
    decoded: &[f32],
    report: &KeyReport,
    lossless: bool,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(decoded.len(), texts.len());
    let printed: Vec<f64> = texts.iter().map(|t| t.parse().unwrap()).collect();
    let f32s: Vec<f32> = texts.iter().map(|t| t.parse().unwrap()).collect();
    let lo = printed.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = printed.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    for j in 0..texts.len() {
        if j > 0 {
            prop_assert_eq!(
                decoded[j].partial_cmp(&decoded[j - 1]),
                f32s[j].partial_cmp(&f32s[j - 1]),
                "order at {}",
                j
            );
        }
        if lossless {
            prop_assert_eq!(decoded[j], f32s[j], "key {} {}", j, &texts[j]);
            continue;
        }
        let err = (decoded[j] as f64 - printed[j]).abs();
        let slack = 1e-7 * printed[j].abs().max(1e-30) + 1e-12;
        let bound = match report.source {
            ScaleSource::Quantized => 1e-4 * (hi - lo),
            _ => 10f64.powi(-decimals(&texts[j])),
        };
        prop_assert!(
            err <= bound + slack,
            "key {} {:?}: err {} bound {} ({:?})",
            j,
            texts[j],
            err,
            bound,
            report
        );
    }
    prop_assert_eq!(decoded[0], f32s[0]);
    prop_assert_eq!(*decoded.last().unwrap(), *f32s.last().unwrap());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(400), ..ProptestConfig::default() })]

    #[test]
    fn keys_round_trip(values in key_values(), style in style(), lossless in any::<bool>(), strict in any::<bool>()) {
        let texts: Vec<String> = values.iter().map(|&v| print(v, style)).collect();
        let keys: Vec<PrintedNumber> = texts.iter().map(|t| PrintedNumber::parse(t).unwrap()).collect();
        let vals: Vec<[f64; 3]> = (0..keys.len()).map(|i| [i as f64, 0.0, 0.0]).collect();
        let key_opts = KeyOptions { lossless, last_digit_repair: !strict, ..Default::default() };
        let opts = PositionOptions { keys: key_opts, values: PositionValues::Bits(12) };
        let enc = encode_position_interpolator(&keys, &vals, &opts).unwrap();
        let (k, _) = decode_position_interpolator(&enc.coded).unwrap();
        check_keys(&texts, &k, &enc.report.keys, lossless)?;
        if keys.len() <= 2 {
            prop_assert_eq!(enc.coded.ks, 0);
        }
    }

    #[test]
    fn positions_within_step(
        vals in prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 1..30),
        scale in -3i32..4,
        bits in 1u32..25,
    ) {
        let m = 10f64.powi(scale);
        let vals: Vec<[f64; 3]> = vals.iter().map(|v| [v[0] * m, v[1] * m, v[2] * m]).collect();
        let keys: Vec<PrintedNumber> = (0..vals.len()).map(|i| PrintedNumber::from_f32(i as f32)).collect();
        let opts = PositionOptions { values: PositionValues::Bits(bits), ..Default::default() };
        let enc = encode_position_interpolator(&keys, &vals, &opts).unwrap();
        let (_, dec) = decode_position_interpolator(&enc.coded).unwrap();
        let max_abs = vals.iter().flatten().fold(0.0f64, |a, &b| a.max(b.abs()));
        let bound = enc.coded.pos as f64 / 2.0 + max_abs * 1.2e-7;
        for (d, v) in dec.iter().zip(&vals) {
            for c in 0..3 {
                prop_assert!((d[c] as f64 - v[c] as f32 as f64).abs() <= bound);
            }
        }
    }

    #[test]
    fn positions_within_tolerance(
        vals in prop::collection::vec(prop::array::uniform3(-50.0f64..50.0), 2..30),
        tol_exp in -4i32..1,
    ) {
        let tol = 10f64.powi(tol_exp);
        let keys: Vec<PrintedNumber> = (0..vals.len()).map(|i| PrintedNumber::from_f32(i as f32)).collect();
        let opts = PositionOptions { values: PositionValues::Tolerance(tol), ..Default::default() };
        let enc = encode_position_interpolator(&keys, &vals, &opts).unwrap();
        let (_, dec) = decode_position_interpolator(&enc.coded).unwrap();
        for (d, v) in dec.iter().zip(&vals) {
            for c in 0..3 {
                prop_assert!((d[c] as f64 - v[c] as f32 as f64).abs() <= tol);
            }
        }
    }

    #[test]
    fn lossless_positions_are_exact_at_their_decimals(
        ints in prop::collection::vec(prop::array::uniform3(-100000i64..100000), 2..20),
        d in 0u32..5,
    ) {
        let vals: Vec<[f64; 3]> = ints.iter().map(|v| [0, 1, 2].map(|c| v[c] as f64 / 10f64.powi(d as i32))).collect();
        let keys: Vec<PrintedNumber> = (0..vals.len()).map(|i| PrintedNumber::from_f32(i as f32)).collect();
        let enc = encode_position_interpolator(&keys, &vals, &PositionOptions::lossless()).unwrap();
        let (_, dec) = decode_position_interpolator(&enc.coded).unwrap();
        prop_assert_eq!(enc.report.lossless, Some(LosslessValues::ExactF32));
        for (dv, v) in dec.iter().zip(&vals) {
            prop_assert_eq!(*dv, [v[0] as f32, v[1] as f32, v[2] as f32]);
        }
    }
}

/// A rotation key: random axis (sometimes zero or axis-aligned), or a variant of the previous
/// key: its equivalent form (−a, −t), the same axis turned by about 180° more, or 2π more.
#[derive(Clone, Debug)]
enum RotKey {
    Random([f64; 3], f64),
    Zero(f64),
    Aligned(usize, bool, f64),
    Negated,
    HalfTurn(f64),
    FullTurn,
    Near(f64),
}

fn rot_key() -> impl Strategy<Value = RotKey> {
    prop_oneof![
        4 => (prop::array::uniform3(-1.0f64..1.0), -10.0f64..10.0).prop_map(|(a, t)| RotKey::Random(a, t)),
        1 => (-4.0f64..4.0).prop_map(RotKey::Zero),
        1 => (0usize..3, any::<bool>(), -7.0f64..7.0).prop_map(|(i, n, t)| RotKey::Aligned(i, n, t)),
        1 => Just(RotKey::Negated),
        2 => (-0.05f64..0.05).prop_map(RotKey::HalfTurn),
        1 => Just(RotKey::FullTurn),
        3 => (-0.3f64..0.3).prop_map(RotKey::Near),
    ]
}

fn build_rotations(spec: &[RotKey]) -> Vec<[f64; 4]> {
    let mut out: Vec<[f64; 4]> = Vec::new();
    for k in spec {
        let prev = out.last().copied().unwrap_or([0.0, 0.0, 1.0, 0.0]);
        let r = match *k {
            RotKey::Random(a, t) => [a[0], a[1], a[2], t],
            RotKey::Zero(t) => [0.0, 0.0, 0.0, t],
            RotKey::Aligned(i, neg, t) => {
                let mut a = [0.0; 3];
                a[i] = if neg { -1.0 } else { 1.0 };
                [a[0], a[1], a[2], t]
            }
            RotKey::Negated => [-prev[0], -prev[1], -prev[2], -prev[3]],
            RotKey::HalfTurn(e) => [
                prev[0],
                prev[1],
                prev[2],
                prev[3] + std::f64::consts::PI + e,
            ],
            RotKey::FullTurn => [
                prev[0],
                prev[1],
                prev[2],
                prev[3] + 2.0 * std::f64::consts::PI,
            ],
            RotKey::Near(e) => [prev[0] + e, prev[1] - e, prev[2] + 0.5 * e, prev[3] + e],
        };
        out.push(r.map(|x| x as f32 as f64));
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(300), ..ProptestConfig::default() })]

    #[test]
    fn rotations_within_tolerance_at_keys_and_between(
        spec in prop::collection::vec(rot_key(), 1..20),
        tol in prop_oneof![Just(0.1f64), Just(0.5), Just(1.0), Just(2.0), Just(5.0)],
    ) {
        let rots = build_rotations(&spec);
        let keys: Vec<PrintedNumber> = (0..rots.len()).map(|i| PrintedNumber::from_f32(i as f32)).collect();
        let opts = OrientationOptions { values: OrientationValues::Tolerance { degrees: tol }, ..Default::default() };
        let enc = encode_orientation_interpolator(&keys, &rots, &opts).unwrap();
        let (_, dec) = decode_orientation_interpolator(&enc.coded).unwrap();
        let dec: Vec<[f64; 4]> = dec.iter().map(|d| d.map(|x| x as f64)).collect();
        let report = &enc.report.values;
        for j in 0..rots.len() {
            let e = rotation_angle_between(rots[j], dec[j]).to_degrees();
            prop_assert!(e <= tol + 1e-9, "key {}: {} > {} ({:?})", j, e, tol, report);
        }
        for j in 0..rots.len().saturating_sub(1) {
            if report.ambiguous_pairs.contains(&j) {
                continue;
            }
            for k in 1..64 {
                let t = k as f64 / 64.0;
                let a = slerp_rotation(rots[j], rots[j + 1], t);
                let b = slerp_rotation(dec[j], dec[j + 1], t);
                let e = quaternion_rotation_angle(a, b).to_degrees();
                // Exactly within at the encoder's samples (t = k/8, midpoints included); between
                // them the error may exceed the sampled maximum by a second-order amount.
                let limit = if k % 8 == 0 { tol + 1e-9 } else { tol * 1.02 };
                prop_assert!(e <= limit, "pair {} t {}: {} > {} ({:?})", j, t, e, limit, report);
            }
        }
    }

    #[test]
    fn decoders_never_panic(
        key in prop::collection::vec(prop_oneof![any::<i64>().prop_map(CodedNumber::Int), any::<f32>().prop_map(CodedNumber::Raw), (-5i64..5).prop_map(CodedNumber::Int)], 0..12),
        kv in prop::collection::vec(prop_oneof![any::<i64>().prop_map(CodedNumber::Int), any::<f32>().prop_map(CodedNumber::Raw), (-50i64..50).prop_map(CodedNumber::Int)], 0..48),
        ks in prop_oneof![any::<i32>(), 0i32..200],
        steps in prop::array::uniform3(prop_oneof![any::<f32>(), 0.0f32..1.0, Just(0.0)]),
        version in prop_oneof![Just(1), any::<i32>()],
    ) {
        let p = CodedPositionInterpolator { version, key: key.clone(), ks, key_value: kv.clone(), pos: steps[0] };
        let _ = decode_position_interpolator(&p);
        let o = CodedOrientationInterpolator { version, key, ks, key_value: kv, axs: steps[1], ang: steps[2] };
        if let Ok((k, v)) = decode_orientation_interpolator(&o) {
            prop_assert_eq!(k.len(), v.len());
            prop_assert!(v.iter().flatten().all(|x| x.is_finite()));
        }
    }
}

/// Not a check: prints how often the rotation coder needed its special paths, so one can see
/// that the properties above exercise them. Run with `--ignored --nocapture`.
#[test]
#[ignore]
fn rotation_path_statistics() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strat = prop::collection::vec(rot_key(), 2..20);
    let (mut halved, mut adjusted, mut ambiguous, mut n) = (0, 0, 0, 0);
    let mut sources = std::collections::BTreeMap::new();
    for _ in 0..3000 {
        let spec = strat.new_tree(&mut runner).unwrap().current();
        let rots = build_rotations(&spec);
        let keys: Vec<PrintedNumber> = (0..rots.len())
            .map(|i| PrintedNumber::from_f32(i as f32))
            .collect();
        let enc =
            encode_orientation_interpolator(&keys, &rots, &OrientationOptions::default()).unwrap();
        let r = &enc.report.values;
        n += 1;
        halved += (r.step_halvings > 0) as usize;
        adjusted += (r.adjusted_keys > 0) as usize;
        ambiguous += (!r.ambiguous_pairs.is_empty()) as usize;
        *sources.entry(r.step_halvings).or_insert(0) += 1;
    }
    println!("{n} interpolators: {halved} halved a step, {adjusted} adjusted a key, {ambiguous} had an ambiguous pair");
    println!("halvings histogram: {sources:?}");
    let strat = (key_values(), style());
    let mut by_source = std::collections::BTreeMap::new();
    for _ in 0..3000 {
        let (values, style) = strat.new_tree(&mut runner).unwrap().current();
        let texts: Vec<String> = values.iter().map(|&v| print(v, style)).collect();
        let keys: Vec<PrintedNumber> = texts
            .iter()
            .map(|t| PrintedNumber::parse(t).unwrap())
            .collect();
        let vals: Vec<[f64; 3]> = (0..keys.len()).map(|i| [i as f64, 0.0, 0.0]).collect();
        let enc = encode_position_interpolator(&keys, &vals, &PositionOptions::default()).unwrap();
        *by_source
            .entry(format!("{:?}", enc.report.keys.source))
            .or_insert(0) += 1;
    }
    println!("key sources: {by_source:?}");
}
