//! Version 3 of the coded interpolators (docs/interpolator-coding.md §10): the worked examples
//! token for token with their exact `data`, round trips of coded interpolators through `data`,
//! and damaged `data` texts, which must be errors naming `data` (never a panic).

use wrl_codec::interpolators::packed::*;
use wrl_codec::interpolators::*;

fn printed(texts: &[&'static str]) -> Vec<PrintedNumber<'static>> {
    texts
        .iter()
        .map(|t| PrintedNumber::parse(t).unwrap())
        .collect()
}

fn example_a() -> CodedPositionInterpolator {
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
    encode_position_interpolator(&keys, &values, &opts)
        .unwrap()
        .coded
}

fn example_b() -> CodedOrientationInterpolator {
    let keys = printed(&["0", "0.25", "0.5", "1"]);
    let values = [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.5],
        [0.6, 0.8, 0.0, 1.0],
        [0.0, 0.0, -1.0, 1.5],
    ];
    encode_orientation_interpolator(&keys, &values, &OrientationOptions::default())
        .unwrap()
        .coded
}

#[test]
fn spec_10_5_position_example() {
    let c = example_a();
    let (c3, data) = position_to_version_3(&c).unwrap();
    assert_eq!(c3.version, 3);
    assert_eq!(format_numbers(&c3.key), "0.0 1.0");
    assert_eq!(format_numbers(&c3.key_value), "0.0 0.0 0.0");
    assert_eq!((c3.ks, format_f32(c3.pos)), (5, "1.0".to_string()));
    assert_eq!(data, SPEC_A_DATA);
    assert_eq!(
        unpack(&data, false).unwrap(),
        Streams {
            keys: vec![0, 0, 1],
            values: vec![[1, 0, 0, 0], [1, 1, 0, 0], [1, 0, 0, 0], [0, -1, 0, 0]],
        }
    );
    assert_eq!(
        decode_position_version_3(&c3, &data).unwrap(),
        decode_position_interpolator(&c).unwrap()
    );
}

#[test]
fn spec_10_5_orientation_example() {
    let c = example_b();
    let (c3, data) = orientation_to_version_3(&c).unwrap();
    assert_eq!(format_numbers(&c3.key), "0.0 1.0");
    assert_eq!(format_numbers(&c3.key_value), "1.0 0.0 0.0 0.0");
    assert_eq!(data, SPEC_B_DATA);
    assert_eq!(
        unpack(&data, true).unwrap(),
        Streams {
            keys: vec![0, 0],
            values: vec![[0, 0, 0, 14], [2, 42, 0, 15], [5, -42, 0, 14]],
        }
    );
    assert_eq!(
        decode_orientation_version_3(&c3, &data).unwrap(),
        decode_orientation_interpolator(&c).unwrap()
    );
}

const SPEC_A_DATA: &str = "wrMbkZbIAAA";
const SPEC_B_DATA: &str = "qQIqOWHU3t8PURPAAA";

#[test]
fn raw_interpolators_have_nothing_to_move() {
    let keys = printed(&["0", "1"]);
    let enc = encode_position_interpolator(
        &keys,
        &[[0.0; 3], [1.0, 2.0, 3.0]],
        &PositionOptions {
            values: PositionValues::Raw,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(position_to_version_3(&enc.coded), None);
}

#[test]
fn only_what_is_coded_moves() {
    // Raw values (lossless rotations) keep keyValue whole; raw keys (K ≤ 2) keep key whole.
    let keys = printed(&["0", "0.5", "1"]);
    let enc = encode_orientation_interpolator(
        &keys,
        &[
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 2.0],
        ],
        &OrientationOptions::lossless(),
    )
    .unwrap();
    let (c3, data) = orientation_to_version_3(&enc.coded).unwrap();
    assert_eq!(c3.key.len(), 2);
    assert_eq!(c3.key_value, enc.coded.key_value);
    assert_eq!(
        decode_orientation_version_3(&c3, &data).unwrap(),
        decode_orientation_interpolator(&enc.coded).unwrap()
    );
    let keys = printed(&["0", "1"]);
    let enc =
        encode_position_interpolator(&keys, &[[0.0; 3], [1.0, 2.0, 3.0]], &Default::default())
            .unwrap();
    let (c3, data) = position_to_version_3(&enc.coded).unwrap();
    assert_eq!(c3.key, enc.coded.key);
    assert_eq!(c3.key_value.len(), 3);
    assert_eq!(
        decode_position_version_3(&c3, &data).unwrap(),
        decode_position_interpolator(&enc.coded).unwrap()
    );
}

#[test]
fn damaged_data_is_an_error_naming_data() {
    let c = example_b();
    let (c3, data) = orientation_to_version_3(&c).unwrap();
    decode_orientation_version_3(&c3, &data).unwrap();
    let named = |e: DecodeError| {
        let m = e.to_string();
        assert!(m.starts_with("data"), "{m}");
        m
    };
    for cut in 0..data.len() {
        named(decode_orientation_version_3(&c3, &data[..cut]).unwrap_err());
    }
    let m = named(decode_orientation_version_3(&c3, &format!("{data}=")).unwrap_err());
    assert!(
        m.starts_with(&format!("data, character {}", data.len())),
        "{m}"
    );
    let m = named(decode_orientation_version_3(&c3, &format!("{data}AAAA")).unwrap_err());
    assert!(m.contains("left over"), "{m}");
    // Every single-character change either fails naming data or decodes to other rotations
    // (a range coder has no checksum); it never panics.
    let alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut errors = 0;
    for at in 0..data.len() {
        for c in alphabet.chars().step_by(7) {
            let mut d: Vec<char> = data.chars().collect();
            d[at] = c;
            let d: String = d.into_iter().collect();
            if let Err(e) = decode_orientation_version_3(&c3, &d) {
                named(e);
                errors += 1;
            }
        }
    }
    assert!(errors > 0);
    // The text fields must agree with what data holds.
    let mut more_keys = c3.clone();
    more_keys.key.push(CodedNumber::Raw(1.0));
    named(decode_orientation_version_3(&more_keys, &data).unwrap_err());
    let mut raw_steps = c3.clone();
    (raw_steps.axs, raw_steps.ang) = (0.0, 0.0);
    named(decode_orientation_version_3(&raw_steps, &data).unwrap_err());
    let mut v1 = c3.clone();
    v1.version = 1;
    named(decode_orientation_version_3(&v1, &data).unwrap_err());
    named(decode_orientation_version_3(&c3, "").unwrap_err());
}

#[test]
fn an_unpacked_entry_that_fails_is_reported_as_unpacked() {
    // A residual that drives the axis off the unit sphere: version 1's check, on an entry of
    // data.
    let c = example_b();
    let mut bad = c.clone();
    bad.key_value[4 + 1] = CodedNumber::Int(1000);
    let (c3, data) = orientation_to_version_3(&bad).unwrap();
    let m = decode_orientation_version_3(&c3, &data)
        .unwrap_err()
        .to_string();
    assert!(
        m.starts_with("data, unpacked field keyValue, entry 4"),
        "{m}"
    );
}

#[test]
fn random_interpolators_round_trip() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for case in 0..200 {
        let k = 1 + (next() % 60) as usize;
        let texts: Vec<String> = (0..k)
            .map(|i| format!("{}", (i as f64 + (next() % 3) as f64 * 0.1) / k as f64))
            .collect();
        let keys: Vec<PrintedNumber<'_>> = texts
            .iter()
            .map(|t| PrintedNumber::parse(t).unwrap())
            .collect();
        let mut walk = [0.0f64; 4];
        let positions: Vec<[f64; 3]> = (0..k)
            .map(|_| {
                for w in walk.iter_mut().take(3) {
                    *w += (next() % 2001) as f64 / 1000.0 - 1.0;
                }
                [walk[0], walk[1], walk[2]]
            })
            .collect();
        let rotations: Vec<[f64; 4]> = positions
            .iter()
            .map(|p| [p[0], p[1] + 0.5, p[2], (next() % 628) as f64 / 100.0])
            .collect();
        let enc = encode_position_interpolator(&keys, &positions, &Default::default()).unwrap();
        if let Some((c3, data)) = position_to_version_3(&enc.coded) {
            assert_eq!(
                decode_position_version_3(&c3, &data),
                decode_position_interpolator(&enc.coded),
                "case {case}"
            );
        }
        let enc = encode_orientation_interpolator(&keys, &rotations, &Default::default()).unwrap();
        if let Some((c3, data)) = orientation_to_version_3(&enc.coded) {
            assert_eq!(
                decode_orientation_version_3(&c3, &data),
                decode_orientation_interpolator(&enc.coded),
                "case {case}"
            );
        }
    }
}
