//! Version 3 nodes (docs/coded-format.md §14) for the vectors: the worked example, and coded
//! nodes whose `data` is cut short, has characters changed or added, or carries changed bytes
//! (valid base64 of a corrupt stream), and whose other fields break the rules of §14.6. The
//! Rust decoder says which of them decode; the JavaScript decoders must agree.

use super::cases::{
    encode, mesh_scene, plain_cube_attributes, plain_grid, Rng, IFS, OI, PI, PLAIN_CUBE, PLAIN_SEAM,
};
use super::{option_sets, remove_field, set_field, VectorFile};
use wrl_codec::entropy::base64;

/// The cube of §14.7, as printed there.
pub const SPEC_CUBE: &str = "DEF Box-FACES CodedIndexedFaceSet {
  version 3
  coord DEF Box-COORD Coordinate { point [1.0 0.0 1.0] }
  data \"7cJ8l/+Qo7Zs46KEgAA\"
  pos 1.0
}";

/// The text of the `data` string of the first coded mesh.
fn data_of(text: &str) -> String {
    let start = text.find("data \"").expect("a data field") + 6;
    let len = text[start..].find('"').expect("the string's end");
    text[start..start + len].to_string()
}

fn with_data(text: &str, data: &str) -> String {
    set_field(text, IFS, "data", &format!("\"{data}\""))
}

pub fn add_cases(v: &mut VectorFile) {
    let format_3 = option_sets()
        .into_iter()
        .find(|(s, _)| *s == "format-3")
        .expect("a format-3 option set")
        .1;
    let coded = |plain: &str| {
        let t = String::from_utf8(encode(mesh_scene(plain).as_bytes(), &format_3)).unwrap();
        assert!(t.contains("version 3"), "{t}");
        t
    };
    let bases = [
        ("cube", mesh_scene(SPEC_CUBE)),
        ("seam", coded(PLAIN_SEAM)),
        ("grid normals", coded(&plain_cube_attributes(true, true))),
        ("quad grid", coded(&plain_grid(6, 5, false))),
        ("triangle grid", coded(&plain_grid(5, 5, true))),
    ];
    let mut rng = Rng(0x5851_f42d_4c95_7f2d);
    for (name, base) in &bases {
        let data = data_of(base);
        for cut in 0..data.len() {
            v.add_case(
                &format!("version 3 {name}: data cut to {cut} characters"),
                with_data(base, &data[..cut]).as_bytes(),
                true,
            );
        }
        for extra in ["A", "AA", "AAA", "AAAA", "AAAAAA", "/w"] {
            v.add_case(
                &format!("version 3 {name}: data with {extra} added"),
                with_data(base, &format!("{data}{extra}")).as_bytes(),
                true,
            );
        }
        for (at, c) in [
            (0, '='),
            (data.len() / 2, ' '),
            (data.len() - 1, '-'),
            (1, '*'),
        ] {
            let mut d: Vec<char> = data.chars().collect();
            d[at] = c;
            let d: String = d.into_iter().collect();
            v.add_case(
                &format!("version 3 {name}: data character {at} is {c:?}"),
                with_data(base, &d).as_bytes(),
                true,
            );
        }
        // The last character with bits beyond the last byte.
        let last = data.chars().last().unwrap();
        let changed = if last == 'B' { 'A' } else { 'B' };
        v.add_case(
            &format!("version 3 {name}: last character {changed}"),
            with_data(base, &format!("{}{changed}", &data[..data.len() - 1])).as_bytes(),
            true,
        );
        // Valid base64 of changed bytes: the range decoder reads other decisions, counts and
        // values, and ends in the wrong place (or, rarely, decodes another mesh).
        let bytes = base64::decode(&data).expect("the encoder writes base64");
        for k in 0..60 {
            let mut b = bytes.clone();
            for _ in 0..=k % 3 {
                let at = rng.below(b.len() as u64) as usize;
                b[at] ^= 1 << rng.below(8);
            }
            v.add_case(
                &format!("version 3 {name}: data bytes changed #{k}"),
                with_data(base, &base64::encode(&b)).as_bytes(),
                true,
            );
        }
        for cut in 1..bytes.len().min(8) {
            v.add_case(
                &format!("version 3 {name}: data without its last {cut} bytes"),
                with_data(base, &base64::encode(&bytes[..bytes.len() - cut])).as_bytes(),
                true,
            );
        }
        for tail in [&[0u8][..], &[0, 0], &[0xff]] {
            let mut b = bytes.clone();
            b.extend_from_slice(tail);
            v.add_case(
                &format!("version 3 {name}: data with {} bytes added", tail.len()),
                with_data(base, &base64::encode(&b)).as_bytes(),
                true,
            );
        }
    }
    let cube = mesh_scene(SPEC_CUBE);
    for (name, text) in [
        (
            "coordIndex not empty",
            set_field(&cube, IFS, "coordIndex", "[2 1 1 4 1 1 4 1 4 1 4 4 4]"),
        ),
        (
            "texCoordIndex not empty",
            set_field(&cube, IFS, "texCoordIndex", "[0]"),
        ),
        ("no data", remove_field(&cube, IFS, "data")),
        ("empty data", with_data(&cube, "")),
        ("an empty stream (AAAAAA)", with_data(&cube, "AAAAAA")),
        ("data in version 2", set_field(&cube, IFS, "version", "2")),
        ("data in version 1", set_field(&cube, IFS, "version", "1")),
        ("version 4", set_field(&cube, IFS, "version", "4")),
        (
            "residuals before the anchor",
            set_field(&cube, IFS, "coord.point", "[0 0 0 1.0 0.0 1.0]"),
        ),
        ("no anchor", set_field(&cube, IFS, "coord.point", "[]")),
        (
            "pos 0 with residuals in data",
            set_field(&cube, IFS, "pos", "0"),
        ),
        ("no coord", remove_field(&cube, IFS, "coord")),
    ] {
        v.add_case(&format!("version 3: {name}"), text.as_bytes(), true);
    }
    let normals = &bases[2].1;
    let seam = &bases[1].1;
    for (name, text) in [
        (
            "grid normals with nrm 0",
            set_field(normals, IFS, "nrm", "0"),
        ),
        (
            "grid normals and a vector",
            set_field(normals, IFS, "normal.vector", "[1 0 0]"),
        ),
        (
            "grid normals without a Normal",
            remove_field(normals, IFS, "normal"),
        ),
        (
            "texture residuals with tex 0",
            set_field(seam, IFS, "tex", "0"),
        ),
        (
            "texture bits without texCoord",
            remove_field(seam, IFS, "texCoord"),
        ),
    ] {
        v.add_case(&format!("version 3: {name}"), text.as_bytes(), true);
    }
    add_interpolator_cases(v);
    add_point_set_cases(v);
    // Plain version 3 streams for PLAIN_CUBE under every option set but format-3 itself (those
    // are in spec.jsonl): version 3 of each coded form.
    for (set, options) in option_sets() {
        let options = wrl_scene::encode::EncodeOptions {
            format: wrl_scene::encode::MeshFormat::Version3,
            ..options
        };
        v.add_scene(
            "version 3 cube",
            set,
            &encode(mesh_scene(PLAIN_CUBE).as_bytes(), &options),
            false,
        );
    }
}

/// The worked examples of docs/interpolator-coding.md §10.5, as printed there.
pub const SPEC_POSITIONS: &str = "CodedPositionInterpolator { version 3 key [0.0 1.0] ks 5
  keyValue [0.0 0.0 0.0] pos 1.0 data \"wrMbkZbIAAA\" }";
pub const SPEC_ROTATIONS: &str = "CodedOrientationInterpolator { version 3 key [0.0 1.0] ks 4
  keyValue [1.0 0.0 0.0 0.0] axs 0.014250553 ang 0.034906585 data \"qQIqOWHU3t8PURPAAA\" }";

/// Version 3 interpolators (docs/interpolator-coding.md §10): the worked examples, their
/// `data` cut, extended, with characters or bytes changed, and text fields that disagree with
/// what `data` holds.
fn add_interpolator_cases(v: &mut VectorFile) {
    let scene = |node: &str| format!("#VRML V2.0 utf8\n{node}\n");
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for (name, node_type, node, data) in [
        ("positions", PI, SPEC_POSITIONS, "wrMbkZbIAAA"),
        ("rotations", OI, SPEC_ROTATIONS, "qQIqOWHU3t8PURPAAA"),
    ] {
        let base = scene(node);
        v.add_case(&format!("version 3 {name}: §10.5"), base.as_bytes(), false);
        let with = |d: &str| set_field(&base, node_type, "data", &format!("\"{d}\""));
        for cut in 0..data.len() {
            v.add_case(
                &format!("version 3 {name}: data cut to {cut} characters"),
                with(&data[..cut]).as_bytes(),
                true,
            );
        }
        for extra in ["A", "AA", "AAAA", "=", "/w"] {
            v.add_case(
                &format!("version 3 {name}: data with {extra} added"),
                with(&format!("{data}{extra}")).as_bytes(),
                true,
            );
        }
        let bytes = base64::decode(data).expect("base64");
        for k in 0..40 {
            let mut b = bytes.clone();
            for _ in 0..=k % 3 {
                let at = rng.below(b.len() as u64) as usize;
                b[at] ^= 1 << rng.below(8);
            }
            v.add_case(
                &format!("version 3 {name}: data bytes changed #{k}"),
                with(&base64::encode(&b)).as_bytes(),
                true,
            );
        }
        let steps: &[&str] = if node_type == PI {
            &["pos"]
        } else {
            &["axs", "ang"]
        };
        let mut raw = base.clone();
        for s in steps {
            raw = set_field(&raw, node_type, s, "0");
        }
        for (what, text) in [
            ("no data", remove_field(&base, node_type, "data")),
            ("empty data", with("")),
            ("an empty stream", with("AAAAAA")),
            (
                "data in version 1",
                set_field(&base, node_type, "version", "1"),
            ),
            ("version 2", set_field(&base, node_type, "version", "2")),
            (
                "ks 0 with key residuals",
                set_field(&base, node_type, "ks", "0"),
            ),
            (
                "three keys in key",
                set_field(&base, node_type, "key", "[0.0 0.5 1.0]"),
            ),
            ("raw values with residuals in data", raw),
            (
                "two values in keyValue",
                set_field(
                    &base,
                    node_type,
                    "keyValue",
                    if node_type == PI {
                        "[0 0 0 1 1 1]"
                    } else {
                        "[1 0 0 0 1 0 0 0]"
                    },
                ),
            ),
        ] {
            v.add_case(&format!("version 3 {name}: {what}"), text.as_bytes(), true);
        }
    }
}

const PS: &str = "CodedPointSet";

/// A PointSet of `n` points spread over a few units, each with its colour.
fn plain_points(n: usize, rng: &mut Rng) -> String {
    let mut points = Vec::new();
    let mut colors = Vec::new();
    for _ in 0..n {
        let c = |r: &mut Rng| (r.below(200_000) as f64 - 100_000.0) / 20_000.0;
        points.push(format!("{} {} {}", c(rng), c(rng), c(rng) / 8.0));
        colors.push(format!("{} 0.5 1", rng.below(11) as f64 / 10.0));
    }
    format!(
        "#VRML V2.0 utf8\nShape {{ geometry DEF Stars PointSet {{\n  color Color {{ color [ {} ] }}\n  coord Coordinate {{ point [ {} ] }}\n}} }}\n",
        colors.join(", "),
        points.join(", ")
    )
}

/// CodedPointSets (docs/coded-format.md §15): coded with each option set, then with `data`
/// cut, extended and changed, and text fields that break §15.3.
fn add_point_set_cases(v: &mut VectorFile) {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let plain = plain_points(60, &mut rng);
    for (set, options) in option_sets() {
        let coded = String::from_utf8(encode(plain.as_bytes(), &options)).unwrap();
        if coded.contains(PS) {
            v.add_scene("point set", set, coded.as_bytes(), false);
        }
    }
    let base = String::from_utf8(encode(
        plain.as_bytes(),
        &wrl_scene::encode::EncodeOptions::default(),
    ))
    .unwrap();
    assert!(base.contains(PS), "{base}");
    let data = {
        let start = base.find("data \"").expect("a data field") + 6;
        let len = base[start..].find('"').expect("the string's end");
        base[start..start + len].to_string()
    };
    let with = |d: &str| set_field(&base, PS, "data", &format!("\"{d}\""));
    for cut in (0..data.len()).step_by(3) {
        v.add_case(
            &format!("point set: data cut to {cut} characters"),
            with(&data[..cut]).as_bytes(),
            true,
        );
    }
    for extra in ["A", "AA", "AAAA", "/w"] {
        v.add_case(
            &format!("point set: data with {extra} added"),
            with(&format!("{data}{extra}")).as_bytes(),
            true,
        );
    }
    let bytes = base64::decode(&data).expect("base64");
    for k in 0..20 {
        let mut b = bytes.clone();
        let at = rng.below(b.len() as u64) as usize;
        b[at] ^= 1 << rng.below(8);
        v.add_case(
            &format!("point set: data bytes changed #{k}"),
            with(&base64::encode(&b)).as_bytes(),
            true,
        );
    }
    let keyed = base64::encode(&{
        // An interpolator's stream: two key residuals, one value (interpolator-coding §10.2).
        let text = set_field(
            &format!("#VRML V2.0 utf8\n{SPEC_POSITIONS}\n"),
            PI,
            "version",
            "3",
        );
        let start = text.find("data \"").unwrap() + 6;
        let len = text[start..].find('"').unwrap();
        base64::decode(&text[start..start + len]).unwrap()
    });
    for (what, text) in [
        ("no data", remove_field(&base, PS, "data")),
        ("empty data", with("")),
        ("an empty stream", with("AAAAAA")),
        ("an interpolator's stream with keys", with(&keyed)),
        ("version 1", set_field(&base, PS, "version", "1")),
        ("pos 0", set_field(&base, PS, "pos", "0")),
        ("pos -3", set_field(&base, PS, "pos", "-3")),
        ("pos 1e30", set_field(&base, PS, "pos", "1e30")),
        ("no version", remove_field(&base, PS, "version")),
    ] {
        v.add_case(&format!("point set: {what}"), text.as_bytes(), true);
    }
    for (what, anchor) in [
        ("two numbers", "[ 1 2 ]"),
        ("two points", "[ 1 2 3, 4 5 6 ]"),
        ("no points", "[ ]"),
        ("a huge anchor", "[ 3e38 0 0 ]"),
    ] {
        let t = base.replacen(
            &base[base.find("point [").unwrap()..]
                [..base[base.find("point [").unwrap()..].find(']').unwrap() + 1],
            &format!("point {anchor}"),
            1,
        );
        v.add_case(&format!("point set: anchor of {what}"), t.as_bytes(), true);
    }
}
