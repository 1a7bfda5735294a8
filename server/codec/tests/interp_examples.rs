//! Interpolator coding: the worked examples of spec §7.4, the seed's Figure 3 numbers
//! (key scale 160, position step 5.81/255) and key texts from real files of the corpus.

use wrl_codec::interpolators::*;

fn printed(texts: &[&'static str]) -> Vec<PrintedNumber<'static>> {
    texts
        .iter()
        .map(|t| PrintedNumber::parse(t).unwrap())
        .collect()
}

fn keys_only(texts: &[&'static str]) -> (CodedPositionInterpolator, PositionReport) {
    let keys = printed(texts);
    let values: Vec<[f64; 3]> = (0..keys.len()).map(|i| [i as f64, 0.0, 0.0]).collect();
    let enc = encode_position_interpolator(&keys, &values, &PositionOptions::default()).unwrap();
    (enc.coded, enc.report)
}

#[test]
fn spec_7_4_position_interpolator() {
    let keys = printed(&["0", "0.2", "0.4", "0.8", "1"]);
    let values = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [2.0, 1.0, 0.0],
        [3.0, 1.0, 0.0],
        [3.0, 0.0, 0.0],
    ];
    let opts = PositionOptions {
        values: PositionValues::Bits(2),
        ..Default::default()
    };
    let enc = encode_position_interpolator(&keys, &values, &opts).unwrap();
    let c = &enc.coded;
    assert_eq!(format_numbers(&c.key), "0.0 0 0 1 1.0");
    assert_eq!(c.ks, 5);
    assert_eq!(
        format_numbers(&c.key_value),
        "0.0 0.0 0.0 1 0 0 1 1 0 1 0 0 0 -1 0"
    );
    assert_eq!(format_f32(c.pos), "1.0");
    assert_eq!(enc.report.keys.source, ScaleSource::Exact);
    assert!(enc.report.keys.repaired.is_empty());
    let (k, v) = decode_position_interpolator(c).unwrap();
    assert_eq!(k, vec![0.0, 0.2, 0.4, 0.8, 1.0]);
    let expect: Vec<[f32; 3]> = values
        .iter()
        .map(|v| [v[0] as f32, v[1] as f32, v[2] as f32])
        .collect();
    assert_eq!(v, expect);
}

#[test]
fn spec_7_4_orientation_interpolator() {
    let keys = printed(&["0", "0.25", "0.5", "1"]);
    let values = [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.5],
        [0.6, 0.8, 0.0, 1.0],
        [0.0, 0.0, -1.0, 1.5],
    ];
    let enc =
        encode_orientation_interpolator(&keys, &values, &OrientationOptions::default()).unwrap();
    let c = &enc.coded;
    assert_eq!(c.ks, 4);
    assert_eq!(format_numbers(&c.key), "0.0 0 0 1.0");
    assert_eq!(format_f32(c.axs), "0.014250553");
    assert_eq!(format_f32(c.ang), "0.034906585");
    assert_eq!(
        format_numbers(&c.key_value),
        "1.0 0.0 0.0 0.0 0 0 0 14 2 42 0 15 5 -42 0 14"
    );
    let r = &enc.report.values;
    assert_eq!((r.step_halvings, r.adjusted_keys), (0, 0));
    assert!(r.max_axis_error_deg <= 0.11, "{r:?}");
    // The spec rounds this to 0.70: key 2 decodes to 29 * ang = 1.01229 rad, 0.704 degrees off.
    assert!(r.max_angle_error_deg <= 0.705, "{r:?}");
    assert!(
        r.max_key_error_deg <= 1.0 && r.max_interpolated_error_deg <= 1.0,
        "{r:?}"
    );
    let (k, v) = decode_orientation_interpolator(c).unwrap();
    assert_eq!(k, vec![0.0, 0.25, 0.5, 1.0]);
    for (o, d) in values.iter().zip(&v) {
        let d = [d[0] as f64, d[1] as f64, d[2] as f64, d[3] as f64];
        assert!(rotation_angle_between(*o, d).to_degrees() <= 0.712);
    }
}

/// The 35 keys of the seed's Jo_Hip-ROT-INTERP: frames 0, 3, 18, 21, …, 102, 138, 141, 159, 160
/// of 160, printed with 4 decimals from f32 as the seed's exporter did (0.0188 for 0.01875).
fn figure_3_key_texts() -> Vec<String> {
    let mut frames = vec![0, 3];
    frames.extend((18..=102).step_by(3));
    frames.extend([138, 141, 159, 160]);
    assert_eq!(frames.len(), 35);
    frames
        .iter()
        .map(|&f| match f {
            0 => "0".to_string(),
            160 => "1.0".to_string(),
            f => format!("{:.4}", f as f32 / 160.0),
        })
        .collect()
}

#[test]
fn figure_3_key_scale_160() {
    let texts = figure_3_key_texts();
    assert_eq!(&texts[1..4], ["0.0188", "0.1125", "0.1312"]);
    assert_eq!(texts[33], "0.9937");
    // The worked example of docs/interpolator-coding.md §6(c): this field decodes to frame/160
    // (0.0188 comes back as 3/160 = 0.01875).
    let mut expect = vec!["0.0".to_string(), "-1".into(), "11".into()];
    expect.extend(std::iter::repeat_n("-1".to_string(), 9));
    expect.extend(std::iter::repeat_n("-2".to_string(), 8));
    expect.extend(std::iter::repeat_n("-3".to_string(), 4));
    for r in [
        "-4", "-4", "-5", "-5", "-6", "-7", "-9", "22", "-4", "9", "1.0",
    ] {
        expect.push(r.to_string());
    }
    let coded = CodedOrientationInterpolator {
        version: 1,
        key: tokens(&expect.join(" ")),
        ks: 160,
        key_value: (0..35 * 4).map(|_| CodedNumber::Raw(0.0)).collect(),
        axs: 0.0,
        ang: 0.0,
    };
    let (k, _) = decode_orientation_interpolator(&coded).unwrap();
    assert_eq!(k[1], 0.01875);
    let frames: Vec<f32> = texts
        .iter()
        .map(|t| (t.parse::<f64>().unwrap() * 160.0).round() as f32 / 160.0)
        .collect();
    assert_eq!(k, frames);
    // The encoder does not make that repair: the printed keys are exact on their common
    // denominator 10^4, and an exact scale wins over one that moves keys.
    let keys: Vec<PrintedNumber> = texts
        .iter()
        .map(|t| PrintedNumber::parse(t).unwrap())
        .collect();
    let values: Vec<[f64; 4]> = (0..35).map(|i| [0.0, 1.0, 0.0, i as f64 * 0.01]).collect();
    let enc =
        encode_orientation_interpolator(&keys, &values, &OrientationOptions::default()).unwrap();
    assert_eq!(
        (enc.coded.ks, enc.report.keys.source),
        (10_000, ScaleSource::Exact)
    );
    let (k, _) = decode_orientation_interpolator(&enc.coded).unwrap();
    let printed: Vec<f32> = texts.iter().map(|t| t.parse().unwrap()).collect();
    assert_eq!(k, printed);
    assert!(enc.report.keys.repaired.is_empty());
}

#[test]
fn figure_3_position_step() {
    // Jo_Hip's position interpolator: 8 bits over the largest range 5.81 gives pos 0.022784313;
    // its first values give the deltas 0 1 -57 and 0 1 -55 printed in Figure 3.
    let values = [
        [0.053, 2.077, 2.896],
        [0.053, 2.096, 1.602],
        [0.053, 2.116, 0.348],
        [0.053, 2.077, -2.914],
    ];
    let keys = printed(&["0", "0.3", "0.6", "1"]);
    let opts = PositionOptions {
        values: PositionValues::Bits(8),
        ..Default::default()
    };
    let enc = encode_position_interpolator(&keys, &values, &opts).unwrap();
    assert_eq!(format_f32(enc.coded.pos), "0.022784313");
    let text = format_numbers(&enc.coded.key_value);
    assert!(
        text.starts_with("0.053 2.077 2.896 0 1 -57 0 1 -55"),
        "{text}"
    );
    assert!(enc.report.max_error <= enc.coded.pos as f64 / 2.0 + 1e-6);
}

#[test]
fn real_keys_off_by_one_in_the_last_digit_find_their_scale() {
    // animated/ICTS_index__2.wrl: i/9 with 0.333334 and 0.444445 (both more than half a unit off).
    let (c, r) = keys_only(&[
        "0", "0.111111", "0.222222", "0.333334", "0.444445", "0.555556", "0.777778", "1",
    ]);
    assert_eq!((c.ks, r.keys.source), (9, ScaleSource::LastDigit));
    // I = 0 1 2 3 4 5 7 9: the even-spacing prediction gets every one right.
    assert_eq!(format_numbers(&c.key), "0.0 0 0 0 0 0 0 1.0");
    assert!(r.keys.max_error <= 1e-6);
    // animated/Arcadia_index.wrl: 0.555555 for 5/9, and 5/6: scale 18.
    let (c, r) = keys_only(&[
        "0", "0.111111", "0.222222", "0.444444", "0.555555", "0.666667", "0.833333", "1",
    ]);
    assert_eq!((c.ks, r.keys.source), (18, ScaleSource::LastDigit));
    // animated/tactix.wrl: i/30 printed %g (0.0333333 has 7 decimals, 0.333334 is off), then
    // steps of 7/180: scale 180.
    let tactix = [
        "0",
        "0.0333333",
        "0.0666667",
        "0.1",
        "0.133333",
        "0.166667",
        "0.2",
        "0.233333",
        "0.266667",
        "0.3",
        "0.333334",
        "0.366667",
        "0.4",
        "0.433334",
        "0.466667",
        "0.5",
        "0.533334",
        "0.566667",
        "0.6",
        "0.633334",
        "0.666667",
        "0.7",
        "0.733334",
        "0.766667",
        "0.805556",
        "0.844445",
        "0.883333",
        "0.922222",
        "0.961111",
        "1",
    ];
    let (c, r) = keys_only(&tactix);
    assert_eq!((c.ks, r.keys.source), (180, ScaleSource::LastDigit));
    let (k, _) = decode_position_interpolator(&c).unwrap();
    assert_eq!(k[10], (60.0f64 / 180.0) as f32);
    assert!(r.keys.repaired.iter().any(|x| x.index == 10));
    // With only the spec's half-unit rule these keys find no scale and fall back to 10^d.
    let keys = printed(&tactix);
    let values: Vec<[f64; 3]> = (0..keys.len()).map(|i| [i as f64, 0.0, 0.0]).collect();
    let strict = PositionOptions {
        keys: KeyOptions {
            last_digit_repair: false,
            ..Default::default()
        },
        ..Default::default()
    };
    let enc = encode_position_interpolator(&keys, &values, &strict).unwrap();
    assert_eq!(
        (enc.coded.ks, enc.report.keys.source),
        (10_000_000, ScaleSource::DecimalGrid)
    );
}

#[test]
fn vattenfall_keys_have_no_scale_and_stay_lossless() {
    // animated/Vattenfall_scene.wrl, VP1PositionInterp_2 (first 24 of 979 keys). Spec §11 reads
    // 0.00102353 as 1/977, but 977·0.0102353 is off by 1.1 units of its last digit and later keys
    // drift (0.168871 vs 165/977 = 0.168884): no scale fits, and the keys are kept exactly on the
    // 10^-8 grid.
    let texts = [
        "0",
        "0.00102353",
        "0.00204707",
        "0.0030706",
        "0.00409414",
        "0.00511767",
        "0.0061412",
        "0.00716474",
        "0.00818827",
        "0.0092118",
        "0.0102353",
        "0.0112589",
        "0.0122824",
        "0.0133059",
        "0.0143295",
        "0.015353",
        "0.0163765",
        "0.0174001",
        "0.0184236",
        "0.0194471",
        "0.0204707",
        "0.0214942",
        "0.0225177",
        "0.0235413",
    ];
    let (c, r) = keys_only(&texts);
    assert_eq!(
        (c.ks, r.keys.source),
        (100_000_000, ScaleSource::DecimalGrid)
    );
    assert!(r.keys.repaired.is_empty());
    let (k, _) = decode_position_interpolator(&c).unwrap();
    for (d, t) in k.iter().zip(texts) {
        assert_eq!(*d, t.parse::<f32>().unwrap());
    }
}

#[test]
fn lossless_mode_reproduces_every_f32() {
    let keys = printed(&["0", "0.0188", "0.1125", "0.5", "1"]);
    let values = [
        [0.0, 1.25, -2.5],
        [0.25, 1.5, -2.0],
        [1.0, 0.0, 7.75],
        [1.0, 0.5, 7.75],
        [0.5, 0.5, 0.5],
    ];
    let enc = encode_position_interpolator(&keys, &values, &PositionOptions::lossless()).unwrap();
    assert_eq!(enc.report.lossless, Some(LosslessValues::ExactF32));
    assert_eq!(enc.coded.pos, 0.25);
    let (k, v) = decode_position_interpolator(&enc.coded).unwrap();
    let want: Vec<f32> = ["0", "0.0188", "0.1125", "0.5", "1"]
        .iter()
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(k, want);
    for (d, o) in v.iter().zip(&values) {
        assert_eq!(*d, [o[0] as f32, o[1] as f32, o[2] as f32]);
    }
    // Figure 3's values have 3 decimals: the decimal grid `pos -3` gives them back exactly.
    let fig3 = [
        [0.053, 2.077, 2.896],
        [0.053, 2.096, 1.602],
        [0.1, 2.116, 0.344],
        [0.0, 0.0, 0.0],
        [-1.5, 7.25, 0.001],
    ];
    let enc = encode_position_interpolator(&keys, &fig3, &PositionOptions::lossless()).unwrap();
    assert_eq!(enc.coded.pos, -3.0);
    let (_, v) = decode_position_interpolator(&enc.coded).unwrap();
    for (d, o) in v.iter().zip(&fig3) {
        assert_eq!(*d, [o[0] as f32, o[1] as f32, o[2] as f32]);
    }
    let rot = [
        [0.0, 1.0, 0.0, 0.1],
        [0.0, 1.0, 0.0, 0.2],
        [0.0, 0.0, 1.0, 0.3],
        [1.0, 0.0, 0.0, -3.0],
        [0.0, 0.0, 0.0, 0.0],
    ];
    let enc =
        encode_orientation_interpolator(&keys, &rot, &OrientationOptions::lossless()).unwrap();
    assert_eq!((enc.coded.axs, enc.coded.ang), (0.0, 0.0));
    let (k2, v) = decode_orientation_interpolator(&enc.coded).unwrap();
    assert_eq!(k2, want);
    for (d, o) in v.iter().zip(&rot) {
        assert_eq!(*d, [o[0] as f32, o[1] as f32, o[2] as f32, o[3] as f32]);
    }
}

#[test]
#[allow(clippy::approx_constant)] // the printed values are the point
fn spinning_wheel_keeps_its_direction() {
    // Keys half a turn apart, printed 3.14159 (a hair below pi): a browser turns the wheel the
    // positive way. The nearest grid angle (90 · 2°) is f32(pi), just above pi, which would turn
    // it backwards; the encoder must keep the direction.
    let keys = printed(&["0", "0.5", "1"]);
    let rot = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0, 3.14159],
        [0.0, 0.0, 1.0, 6.28318],
    ];
    let enc = encode_orientation_interpolator(&keys, &rot, &OrientationOptions::default()).unwrap();
    let (_, v) = decode_orientation_interpolator(&enc.coded).unwrap();
    let dec: Vec<[f64; 4]> = v
        .iter()
        .map(|d| [d[0] as f64, d[1] as f64, d[2] as f64, d[3] as f64])
        .collect();
    for j in 0..2 {
        for t in [0.25, 0.5, 0.75] {
            let a = slerp_rotation(rot[j], rot[j + 1], t);
            let b = slerp_rotation(dec[j], dec[j + 1], t);
            assert!(
                quaternion_rotation_angle(a, b).to_degrees() <= 1.0,
                "pair {j} t {t}: {:?}",
                enc.report
            );
        }
    }
}

#[test]
fn refusals() {
    let keys = printed(&["0", "1"]);
    assert_eq!(
        encode_position_interpolator(&keys, &[[0.0; 3]], &PositionOptions::default()).unwrap_err(),
        Refusal::LengthMismatch { keys: 2, values: 1 }
    );
    assert_eq!(
        encode_position_interpolator(&[], &[], &PositionOptions::default()).unwrap_err(),
        Refusal::NoKeys
    );
    let bad = [[0.0, f64::NAN, 0.0], [0.0; 3]];
    assert!(matches!(
        encode_position_interpolator(&keys, &bad, &PositionOptions::default()),
        Err(Refusal::NotFinite { index: 0, .. })
    ));
    let opts = PositionOptions {
        values: PositionValues::Bits(25),
        ..Default::default()
    };
    assert!(matches!(
        encode_position_interpolator(&keys, &[[0.0; 3]; 2], &opts),
        Err(Refusal::BadOption(_))
    ));
    let opts = OrientationOptions {
        values: OrientationValues::Tolerance { degrees: 0.0 },
        ..Default::default()
    };
    assert!(matches!(
        encode_orientation_interpolator(&keys, &[[0.0; 4]; 2], &opts),
        Err(Refusal::BadOption(_))
    ));
    let msg = Refusal::LengthMismatch { keys: 2, values: 1 }.to_string();
    assert!(msg.contains("2 keys but 1 key values"), "{msg}");
}

#[test]
fn decoder_checks_version_and_lengths() {
    let keys = printed(&["0", "0.5", "1"]);
    let enc = encode_position_interpolator(
        &keys,
        &[[0.0; 3], [1.0; 3], [2.0; 3]],
        &PositionOptions::default(),
    )
    .unwrap();
    let mut c = enc.coded.clone();
    c.version = 2;
    assert_eq!(
        decode_position_interpolator(&c).unwrap_err(),
        DecodeError::UnknownVersion(2)
    );
    let mut c = enc.coded.clone();
    c.key.pop();
    let e = decode_position_interpolator(&c).unwrap_err();
    assert!(
        e.to_string()
            .contains("field key has 2 entries, expected 3"),
        "{e}"
    );
    let mut c = enc.coded.clone();
    c.key_value.pop();
    assert!(matches!(
        decode_position_interpolator(&c),
        Err(DecodeError::BadLength {
            field: "keyValue",
            ..
        })
    ));
    let mut c = enc.coded.clone();
    for bad in [-1.5, -10.0, f32::NAN, f32::INFINITY] {
        c.pos = bad;
        assert!(
            matches!(
                decode_position_interpolator(&c),
                Err(DecodeError::BadStep { field: "pos", .. })
            ),
            "{bad}"
        );
    }
    let mut c = enc.coded.clone();
    c.key_value[4] = CodedNumber::Raw(0.5);
    assert!(matches!(
        decode_position_interpolator(&c),
        Err(DecodeError::NotAnInteger {
            field: "keyValue",
            index: 4
        })
    ));
    // Empty interpolators decode to nothing.
    let empty = CodedPositionInterpolator {
        version: 1,
        key: vec![],
        ks: 0,
        key_value: vec![],
        pos: 0.0,
    };
    assert_eq!(
        decode_position_interpolator(&empty).unwrap(),
        (vec![], vec![])
    );
}

#[test]
fn coded_numbers_print_and_parse() {
    assert_eq!(CodedNumber::Raw(1.0).to_string(), "1.0");
    assert_eq!(CodedNumber::Raw(-0.5).to_string(), "-0.5");
    assert_eq!(CodedNumber::Int(-57).to_string(), "-57");
    assert_eq!(CodedNumber::parse("-57"), Some(CodedNumber::Int(-57)));
    assert_eq!(
        CodedNumber::parse("0.022784313"),
        Some(CodedNumber::Raw(0.022784313))
    );
    assert_eq!(
        CodedNumber::parse("3.0").and_then(CodedNumber::as_int),
        Some(3)
    );
    assert_eq!(CodedNumber::parse("x"), None);
}

#[test]
fn large_interpolators_are_fast_enough() {
    // 3000 keys of a tumbling rotation and 3000 keys with 8 decimals and no scale: the scale
    // search (up to 100000 scales) and the rotation step search must stay cheap.
    let n = 3000;
    let texts: Vec<String> = (0..n)
        .map(|i| format!("{:.8}", (i as f64 / (n - 1) as f64).powf(1.1)))
        .collect();
    let keys: Vec<PrintedNumber> = texts
        .iter()
        .map(|t| PrintedNumber::parse(t).unwrap())
        .collect();
    let rots: Vec<[f64; 4]> = (0..n)
        .map(|i| {
            let t = i as f64 * 0.01;
            [
                t.sin(),
                (1.3 * t).cos(),
                0.5 + 0.3 * (0.7 * t).sin(),
                3.0 * (0.2 * t).sin(),
            ]
        })
        .collect();
    let start = std::time::Instant::now();
    let enc =
        encode_orientation_interpolator(&keys, &rots, &OrientationOptions::default()).unwrap();
    let elapsed = start.elapsed();
    let (_, dec) = decode_orientation_interpolator(&enc.coded).unwrap();
    assert_eq!(dec.len(), n);
    assert!(enc.report.values.max_key_error_deg <= 1.0);
    eprintln!("{n} keys in {elapsed:?}: {:?}", enc.report.values);
    assert!(elapsed.as_secs_f64() < 20.0, "{elapsed:?}");
}

fn position(key_value: Vec<CodedNumber>, pos: f32) -> CodedPositionInterpolator {
    let k = key_value.len() / 3;
    CodedPositionInterpolator {
        version: 1,
        key: (0..k).map(|i| CodedNumber::Raw(i as f32)).collect(),
        ks: 0,
        key_value,
        pos,
    }
}

fn tokens(texts: &str) -> Vec<CodedNumber> {
    texts
        .split_whitespace()
        .map(|t| CodedNumber::parse(t).unwrap())
        .collect()
}

/// One rule for the lossless decimal grid (docs/coded-format.md §6.6): the anchor decodes on
/// the grid as f32(rha(anchor·10^d)/10^d), as the mesh decoder does, not as its raw f32.
#[test]
fn the_decimal_grid_anchor_decodes_on_the_grid() {
    let (_, v) =
        decode_position_interpolator(&position(tokens("0.1237 -2.0004 5 1 -1 0"), -3.0)).unwrap();
    assert_eq!(v[0], [0.124, -2.0, 5.0]);
    assert_eq!(v[1], [0.125, -2.001, 5.0]);
    // The mesh decoder gives the same two values for the same anchor and grid coordinates
    // (the unit test `the_decimal_grid_anchor_decodes_on_the_grid` of src/mesh/quantize.rs).
    // An ordinary step keeps the raw anchor.
    let anchor = [0.1237f32, -2.0004, 5.0];
    let (_, v) =
        decode_position_interpolator(&position(tokens("0.1237 -2.0004 5 1 -1 0"), 0.001)).unwrap();
    assert_eq!(v[0], anchor);
}

/// Integral floats are residuals wherever an integer is expected in a float field; the f32 of
/// a token is all that counts; an integer beyond 2^24 is not exact in f32 and is rejected.
#[test]
fn residuals_are_the_f32_of_their_tokens_within_2_pow_24() {
    let ints = decode_position_interpolator(&position(tokens("1.5 0 0 3 -100 0"), 0.5)).unwrap();
    let floats =
        decode_position_interpolator(&position(tokens("1.5 0 0 3.0 -1e2 0.0"), 0.5)).unwrap();
    assert_eq!(ints, floats);
    // 16777217 reads as the f32 2^24.
    let a = decode_position_interpolator(&position(tokens("0 0 0 16777217 0 0"), 1.0)).unwrap();
    let b = decode_position_interpolator(&position(tokens("0 0 0 16777216 0 0"), 1.0)).unwrap();
    assert_eq!(a, b);
    for bad in ["16777218", "-16777218", "1e9", "9223372036854775807"] {
        let e = decode_position_interpolator(&position(tokens(&format!("0 0 0 0 {bad} 0")), 1.0))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "field keyValue, entry 4: not exactly representable as f32 (an integer in a float field must be within ±2^24)"
        );
    }
    // Orientations: codes and residuals alike.
    let o = |kv: &str| CodedOrientationInterpolator {
        version: 1,
        key: tokens("0 1"),
        ks: 0,
        key_value: tokens(kv),
        axs: 0.01,
        ang: 0.02,
    };
    assert_eq!(
        decode_orientation_interpolator(&o("1 0 0 0 4 0 0 3")).unwrap(),
        decode_orientation_interpolator(&o("1 0 0 0 4.0 0e0 -0.0 3.0")).unwrap()
    );
    let e = decode_orientation_interpolator(&o("1 0 0 0 4 0 0 16777218")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("field keyValue, entry 7: not exactly representable as f32"),
        "{e}"
    );
}

/// Lossless values with many decimals over a wide range would need residuals beyond 2^24 on
/// the decimal grid: they are stored raw, and still decode exactly.
#[test]
fn lossless_values_whose_residuals_exceed_2_pow_24_are_stored_raw() {
    let keys = printed(&["0", "0.5", "1"]);
    let values = [[0.000000001, 0.0, 0.0], [0.5, 0.0, 0.0], [1.5, 0.0, 0.0]];
    let enc = encode_position_interpolator(&keys, &values, &PositionOptions::lossless()).unwrap();
    assert_eq!(enc.coded.pos, 0.0);
    assert_eq!(enc.report.lossless, Some(LosslessValues::Raw));
    let (_, v) = decode_position_interpolator(&enc.coded).unwrap();
    for (d, o) in v.iter().zip(&values) {
        assert_eq!(*d, o.map(|x| x as f32));
    }
    // Every integer the encoders write fits; here the decimal grid does (6 decimals, range 1).
    let values = [[0.000001, 0.0, 0.0], [0.5, 0.25, 0.0], [1.0, 0.0, 0.0]];
    let enc = encode_position_interpolator(&keys, &values, &PositionOptions::lossless()).unwrap();
    assert_eq!(enc.coded.pos, -6.0);
    assert!(enc.coded.key_value.iter().all(|n| match n {
        CodedNumber::Int(i) => i.abs() <= 1 << 24,
        CodedNumber::Raw(_) => true,
    }));
}
