//! The worked examples of the format documents and the hand-made edge cases, as small VRML
//! scenes.

use super::{field_words, node_text, option_sets, remove_field, set_field, VectorFile};

const HEADER: &str = "#VRML V2.0 utf8\n";

/// Codes a small scene: every node, also those that coding makes longer (these are).
pub(super) fn encode(text: &[u8], options: &wrl_scene::encode::EncodeOptions) -> Vec<u8> {
    super::encode(
        text,
        &wrl_scene::encode::EncodeOptions {
            only_if_smaller: false,
            ..options.clone()
        },
    )
}

/// A scene holding one mesh node.
pub(super) fn mesh_scene(node: &str) -> String {
    format!("{HEADER}Shape {{ geometry {node} }}\n")
}

fn scene(node: &str) -> String {
    format!("{HEADER}{node}\n")
}

/// §8.7 of the spec, the complete cube node (docs/coded-format.md §9, §12).
pub const CUBE: &str = "DEF Box-FACES CodedIndexedFaceSet {
  coord DEF Box-COORD Coordinate {
    point [0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0]
  }
  coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4]
  pos 1.0
}";

/// The plain cube of §3.8a / §6.8.
pub const PLAIN_CUBE: &str = "IndexedFaceSet {
  coord Coordinate { point [0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1] }
  coordIndex [0 1 3 2 -1 4 6 7 5 -1 0 4 5 1 -1 2 3 7 6 -1 0 2 6 4 -1 1 5 7 3 -1]
}";

/// Two quads with a texture seam (§5.5).
pub const PLAIN_SEAM: &str = "IndexedFaceSet {
  coord Coordinate { point [0 0 0, 1 0 0, 2 0 0, 0 3 0, 1 3 0, 2 3 0] }
  coordIndex [0 1 4 3 -1 1 2 5 4 -1]
  texCoord TextureCoordinate { point [0 0, 1 0, 1 1, 0 1, 2 0, 3 0, 3 1, 2 1] }
  texCoordIndex [0 1 2 3 -1 4 5 6 7 -1]
}";

/// A coded mesh whose points are raw (`pos 0`), for connectivity streams: the number of points
/// the stream needs is found by trying (the decoder says when the count is wrong).
fn raw_points_node(stream: &str) -> String {
    for n in 0..200 {
        let points: Vec<String> = (0..n)
            .map(|i| format!("{} {} {}", i % 3, (i / 3) % 5, i as f32 * 0.25))
            .collect();
        let node = format!(
            "CodedIndexedFaceSet {{ coord Coordinate {{ point [{}] }} coordIndex [{stream}] }}",
            points.join(", ")
        );
        let tree = wrl_syntax::parse(mesh_scene(&node).into_bytes());
        if wrl_scene::decode::decode_tree(&tree)
            .nodes
            .iter()
            .all(|n| n.result.is_ok())
        {
            return node;
        }
    }
    panic!("no point count decodes the stream {stream}");
}

/// The worked examples: the spec's coded nodes as printed there, its connectivity streams, and
/// its plain inputs coded with every option set.
pub fn spec_vectors() -> VectorFile {
    let mut v = VectorFile::default();
    v.add_case(
        "spec §8.7 complete cube",
        mesh_scene(CUBE).as_bytes(),
        false,
    );
    let parallelogram = set_field(
        &set_field(
            CUBE,
            "CodedIndexedFaceSet",
            "coord.point",
            "[0 0 0 0 0 0 0 0 0 0 0 -1 0 0 0 0 1 0 -1 0 0 1 0 1]",
        ),
        "CodedIndexedFaceSet",
        "pred",
        "1",
    );
    v.add_case(
        "spec §6.8 cube pred 1",
        mesh_scene(&parallelogram).as_bytes(),
        false,
    );
    for (name, stream) in [
        ("§3.8a cube", "2 1 1 4 1 1 4 1 4 1 4 4 4"),
        ("§3.8b open box", "2 1 1 -4 1 1 4 1 4 1 4 4 4"),
        ("§3.8c two quads", "2 2 0 1 4 1 -6 4"),
        (
            "§3.8d torus",
            "2 1 -2 0 1 3 1 1 0 1 4 1 4 4 1 4 4 1 4 4 4 4",
        ),
        (
            "§3.8e two components",
            "2 1 1 4 1 1 4 1 4 1 4 4 4 2 1 3 1 3 3 3",
        ),
    ] {
        v.add_case(
            &format!("spec {name} (raw points)"),
            mesh_scene(&raw_points_node(stream)).as_bytes(),
            false,
        );
    }
    v.add_case(
        "spec §14.7 cube in version 3",
        mesh_scene(super::version3::SPEC_CUBE).as_bytes(),
        false,
    );
    v.add_case(
        "spec §15.4 point set",
        scene("Shape { geometry DEF Stars CodedPointSet { color Color { color [ 1 0 0, 0 1 0, 0 0 1, 1 1 1 ] } coord Coordinate { point [0.0 0.0 0.0] } version 3 pos 1.0 data \"YhMFEAAAAA\" } }").as_bytes(),
        false,
    );
    v.add_case(
        "spec §7.4 position interpolator",
        scene("CodedPositionInterpolator { key [0.0 0 0 1 1.0] ks 5 keyValue [0.0 0.0 0.0 1 0 0 1 1 0 1 0 0 0 -1 0] pos 1.0 }").as_bytes(),
        false,
    );
    v.add_case(
        "spec §7.4 orientation interpolator",
        scene("CodedOrientationInterpolator { key [0.0 0 0 1.0] ks 4 keyValue [1.0 0.0 0.0 0.0 0 0 0 14 2 42 0 15 5 -42 0 14] axs 0.014250553 ang 0.034906585 }").as_bytes(),
        false,
    );
    for (set, options) in option_sets() {
        for (name, plain) in [("§3.8a cube", PLAIN_CUBE), ("§5.5 seam", PLAIN_SEAM)] {
            v.add_scene(
                &format!("spec {name}"),
                set,
                &encode(mesh_scene(plain).as_bytes(), &options),
                false,
            );
        }
    }
    v
}

/// A plain grid of `w` × `h` vertices, quads or (`triangles`) each quad split in two, with a
/// bumpy height so that the parallelogram predictor has work to do.
pub fn plain_grid(w: usize, h: usize, triangles: bool) -> String {
    let mut points = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let z = ((i * 7 + j * 13) % 5) as f32 * 0.1 - 0.2;
            points.push(format!("{} {} {z}", i as f32 * 0.5, j as f32 * 0.25));
        }
    }
    let mut index = Vec::new();
    for j in 0..h - 1 {
        for i in 0..w - 1 {
            let (a, b, c, d) = (
                j * w + i,
                j * w + i + 1,
                (j + 1) * w + i + 1,
                (j + 1) * w + i,
            );
            if triangles {
                index.push(format!("{a} {b} {c} -1 {a} {c} {d} -1"));
            } else {
                index.push(format!("{a} {b} {c} {d} -1"));
            }
        }
    }
    format!(
        "IndexedFaceSet {{ coord Coordinate {{ point [{}] }} coordIndex [{}] }}",
        points.join(", "),
        index.join(" ")
    )
}

/// The plain cube with per-corner normals whose index is constant in each face, per-corner
/// colors likewise: version 2 with `nrm` and face-constant indices.
pub(super) fn plain_cube_attributes(normals_per_vertex: bool, colors_per_vertex: bool) -> String {
    let faces = [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ];
    let normals = "-1 0 0, 1 0 0, 0 -1 0, 0 1 0, 0 0 -1, 0 0 1";
    let colors = "1 0 0, 0 1 0, 0 0 1, 1 1 0, 0 1 1, 1 0 1, 0.5 0.5 0.5, 0.25 0.75 0.125";
    let per_corner = |f: &dyn Fn(usize) -> usize| {
        faces
            .iter()
            .enumerate()
            .map(|(k, face)| {
                format!(
                    "{} -1",
                    face.iter()
                        .map(|_| f(k).to_string())
                        .collect::<Vec<_>>()
                        .join(" ")
                )
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    let normal_index = if normals_per_vertex {
        per_corner(&|k| k)
    } else {
        (0..6).map(|k| k.to_string()).collect::<Vec<_>>().join(" ")
    };
    let color_index = if colors_per_vertex {
        per_corner(&|k| (k * 5) % 8)
    } else {
        (0..6)
            .map(|k| ((k + 3) % 8).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    format!(
        "IndexedFaceSet {{
  coord Coordinate {{ point [0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1] }}
  coordIndex [0 1 3 2 -1 4 6 7 5 -1 0 4 5 1 -1 2 3 7 6 -1 0 2 6 4 -1 1 5 7 3 -1]
  normal Normal {{ vector [{normals}] }}
  normalIndex [{normal_index}]
  normalPerVertex {}
  color Color {{ color [{colors}] }}
  colorIndex [{color_index}]
  colorPerVertex {}
}}",
        if normals_per_vertex { "TRUE" } else { "FALSE" },
        if colors_per_vertex { "TRUE" } else { "FALSE" }
    )
}

/// The cube with per-vertex normals and colors, no indices.
const PLAIN_CUBE_VERTEX_ATTRIBUTES: &str = "IndexedFaceSet {
  coord Coordinate { point [0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1] }
  coordIndex [0 1 3 2 -1 4 6 7 5 -1 0 4 5 1 -1 2 3 7 6 -1 0 2 6 4 -1 1 5 7 3 -1]
  normal Normal { vector [-1 -1 -1, -1 -1 1, -1 1 -1, -1 1 1, 1 -1 -1, 1 -1 1, 1 1 -1, 0.577 0.577 0.577] }
  color Color { color [0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1] }
}";

/// Small deterministic random numbers (xorshift64*).
pub(super) struct Rng(pub(super) u64);

impl Rng {
    pub(super) fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    pub(super) fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    /// A residual: mostly small, sometimes large, rarely at the f32-exact limit 2^24.
    fn residual(&mut self) -> i64 {
        let sign = if self.below(2) == 0 { 1 } else { -1 };
        sign * match self.below(20) {
            0..=13 => self.below(4) as i64,
            14..=18 => self.below(2000) as i64,
            _ => (1 << 24) - self.below(3) as i64,
        }
    }
}

fn join(words: &[String]) -> String {
    format!("[{}]", words.join(" "))
}

pub(super) const IFS: &str = "CodedIndexedFaceSet";
pub(super) const PI: &str = "CodedPositionInterpolator";
pub(super) const OI: &str = "CodedOrientationInterpolator";

/// `text` with the words of `field` changed by `f`.
fn edit_words(text: &str, ty: &str, field: &str, f: impl FnOnce(&mut Vec<String>)) -> String {
    let mut words = field_words(text, ty, field);
    f(&mut words);
    set_field(text, ty, field, &join(&words))
}

/// The hand-made edge cases.
pub fn edge_vectors() -> VectorFile {
    let mut v = VectorFile::default();
    let cube = mesh_scene(CUBE);
    let residuals = "0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0";
    let with_points = |pos: &str, points: &str| {
        set_field(
            &set_field(&cube, IFS, "pos", pos),
            IFS,
            "coord.point",
            &format!("[{points}]"),
        )
    };
    // The option sets whose coded nodes the cases below edit field by field: in version 2,
    // whose streams are fields (version 3 has its own cases, version3.rs).
    let version_2 = |set: &str| wrl_scene::encode::EncodeOptions {
        format: wrl_scene::encode::MeshFormat::Version2,
        ..option_sets()
            .into_iter()
            .find(|(s, _)| *s == set)
            .unwrap()
            .1
    };
    let lossless = version_2("lossless");
    let default = version_2("default");
    let delta = version_2("delta");
    let parallelogram = version_2("parallelogram");

    // Half-way roundings: lossless anchors exactly between two grid values (rha: away from 0).
    for (d, anchor) in [
        (1, "0.25 -0.25 0.75"),
        (1, "-0.75 1.25 -1.25"),
        (2, "0.125 -0.375 0.625"),
        (3, "0.0625 -0.0625 1.0625"),
        (9, "0.0009765625 -0.0009765625 0.0029296875"),
    ] {
        v.add_case(
            &format!("half-way lossless anchor, pos -{d}, anchor {anchor}"),
            with_points(&format!("-{d}"), &format!("{residuals} {anchor}")).as_bytes(),
            true,
        );
    }
    // An ordinary grid whose f64 sums fall half-way between two f32s (ties to even): step 2^-24
    // at 1 and -1.
    for anchor in ["1 1 1", "-1 -1 -1", "1 -1 0.5"] {
        let odd = "1 3 -1 -3 5 1 1 1 1 -1 -1 -1 3 3 3 -3 -3 -3 1 -1 1";
        v.add_case(
            &format!("half-way f32 rounding, pos 2^-24, anchor {anchor}"),
            with_points("5.9604645e-8", &format!("{odd} {anchor}")).as_bytes(),
            true,
        );
    }
    // Half-way texture anchors on a lossless grid (`tex -1`), and raw texture coordinates.
    let seam_lossless = encode(mesh_scene(PLAIN_SEAM).as_bytes(), &lossless);
    let seam_lossless = String::from_utf8(seam_lossless).unwrap();
    let seam_default =
        String::from_utf8(encode(mesh_scene(PLAIN_SEAM).as_bytes(), &default)).unwrap();
    for anchor in ["0.25 -0.25", "-0.75 2.5"] {
        let t = edit_words(
            &set_field(&seam_default, IFS, "tex", "-1"),
            IFS,
            "texCoord.point",
            |w| {
                let n = w.len();
                w.truncate(n - 2);
                w.extend(anchor.split(' ').map(String::from));
            },
        );
        v.add_case(
            &format!("half-way texture anchor, tex -1, anchor {anchor}"),
            t.as_bytes(),
            true,
        );
    }
    let raw_tex = set_field(
        &set_field(&seam_default, IFS, "tex", "0"),
        IFS,
        "texCoord.point",
        "[0 0, 0 1, 3 1, 1 1, 2 1, 2 0, 1 0, 3 0]",
    );
    v.add_case("raw texture coordinates (tex 0)", raw_tex.as_bytes(), true);
    v.add_case("seam, lossless", seam_lossless.as_bytes(), true);

    // Lossless grids with 9 decimals.
    v.add_case(
        "pos -9, anchor with 9 decimals",
        with_points(
            "-9",
            &format!("{residuals} 1.234567891 -0.000000001 987.654321987"),
        )
        .as_bytes(),
        true,
    );
    v.add_case("pos -9, residuals 2^24", with_points("-9", "16777216 -16777216 16777216 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -16777216 16777216 1 1.234567891 0.5 -0.5").as_bytes(), true);
    let nine = "IndexedFaceSet { coord Coordinate { point [0.123456789 1.000000001 -2.999999999, 0.5 0.25 0.125, 1.123456789 2.000000002 3.000000003, 4 5 6] } coordIndex [0 1 2 -1 0 2 3 -1] }";
    for (set, options) in option_sets() {
        v.add_scene(
            "9-decimal points",
            set,
            &encode(mesh_scene(nine).as_bytes(), &options),
            true,
        );
    }

    // The largest residuals in a float field (2^24, D4), and beyond.
    for r in [
        "16777216",
        "-16777216",
        "16777217",
        "16777218",
        "-16777218",
        "16777216.0",
        "1.6777216e7",
        "33554432",
    ] {
        let points = format!("{r} 0 0 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 {r} 1 0 1");
        v.add_case(
            &format!("residual {r} in coord.point"),
            with_points("1", &points).as_bytes(),
            true,
        );
    }
    // Grid values at 2^30 and beyond, reached by summing residuals of 2^24 along a chain.
    let strip = String::from_utf8(encode(
        mesh_scene(&plain_grid(2, 33, false)).as_bytes(),
        &delta,
    ))
    .unwrap();
    for (name, zeros) in [
        ("reaching 64 * 2^24 = 2^30", 1),
        ("reaching 65 * 2^24", 0),
        ("reaching 62 * 2^24", 3),
    ] {
        let t = edit_words(
            &set_field(&strip, IFS, "pos", "1"),
            IFS,
            "coord.point",
            |w| {
                let n = w.len() / 3 - 1;
                for i in 0..n {
                    w[3 * i] = if i < zeros {
                        "0".into()
                    } else {
                        "16777216".into()
                    };
                    w[3 * i + 1] = if i < zeros {
                        "0".into()
                    } else {
                        "-16777216".into()
                    };
                    w[3 * i + 2] = "0".into();
                }
            },
        );
        v.add_case(
            &format!("delta chain of 2^24 residuals {name}"),
            t.as_bytes(),
            true,
        );
    }
    // Interpolator sums beyond 2^31 (an int32 would overflow), ordinary and lossless.
    let many = 200;
    let kv = |r: &str| {
        let mut w = vec!["0.5".to_string(), "-0.25".into(), "1".into()];
        for _ in 1..many {
            w.extend([r.to_string(), format!("-{r}"), "3".into()]);
        }
        join(&w)
    };
    let keys = join(
        &(0..many)
            .map(|i| format!("{}", i as f32 / (many - 1) as f32))
            .collect::<Vec<_>>(),
    );
    for (pos, r) in [
        ("1", "16777216"),
        ("-9", "16777216"),
        ("-3", "16777215"),
        ("0.001", "16777216"),
        ("1", "16777218"),
    ] {
        let t = scene(&format!(
            "CodedPositionInterpolator {{ key {keys} keyValue {} pos {pos} }}",
            kv(r)
        ));
        v.add_case(
            &format!("position residuals {r} x {many}, pos {pos}"),
            t.as_bytes(),
            true,
        );
    }

    // Keys: half-way ends, negative keys, floor division of negative spans.
    for (name, key, ks) in [
        ("half-way ends", "0.125 0 0 0.875", 4),
        ("negative half-way ends", "-0.125 0 0 0.875", 4),
        ("negative keys", "-2.0 0 0 0 -1.0", 4),
        ("negative keys and residuals", "-1.0 -3 5 -2 1.0", 7),
        ("decreasing keys", "1.0 0 0 0 -1.0", 3),
        ("floor of a negative span", "-1.0 0 -1 0 -1 -0.5", 7),
        ("scale 160", "0 1 -1 2 -2 0 1.0", 160),
        ("key residual 2^24", "0 16777216 1", 1),
        ("key residual beyond 2^24", "0 16777218 1", 1),
        ("two keys", "0.5 0.75", 8),
        ("one key", "0.5", 2),
    ] {
        let k = key.split(' ').count();
        let mut values = vec!["0.5 -0.5 1".to_string()];
        values.extend((1..k).map(|i| format!("{} {} 0", i as i64 - 1, -(i as i64))));
        let t = scene(&format!(
            "CodedPositionInterpolator {{ key [{key}] ks {ks} keyValue [{}] pos 0.25 }}",
            values.join(" ")
        ));
        v.add_case(&format!("keys: {name} (ks {ks})"), t.as_bytes(), true);
    }
    // Lossless position values with half-way anchors (D1), and raw values.
    for (pos, values) in [
        ("-1", "0.25 -0.25 0.75 1 2 3 -4 -5 -6"),
        ("-2", "-0.125 0.375 -0.625 -1 0 1 1 0 -1"),
        ("0", "0.25 -0.25 0.75 1 2 3 -4 -5 -6"),
    ] {
        let t = scene(&format!(
            "CodedPositionInterpolator {{ key [0 0.5 1] keyValue [{values}] pos {pos} }}"
        ));
        v.add_case(
            &format!("position values pos {pos}: {values}"),
            t.as_bytes(),
            true,
        );
    }

    // Fields in unusual order.
    let reordered = mesh_scene("DEF R CodedIndexedFaceSet { pos 1.0 pred 0 coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4] solid FALSE coord DEF RC Coordinate { point [0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0] } version 1 }");
    v.add_case("mesh fields in unusual order", reordered.as_bytes(), true);
    let seam_mixed = {
        let node = node_text(&seam_default, IFS);
        let tree = wrl_syntax::parse(mesh_scene(&node).into_bytes());
        let view = wrl_scene::extract::find_nodes(&tree, IFS)[0].node;
        let mut fields: Vec<String> = view
            .fields()
            .map(|f| String::from_utf8_lossy(f.0.text()).into_owned())
            .collect();
        fields.reverse();
        mesh_scene(&format!(
            "CodedIndexedFaceSet {{ {} }}",
            fields.join("\n  ")
        ))
    };
    v.add_case(
        "seam with every field in reverse order",
        seam_mixed.as_bytes(),
        true,
    );
    v.add_case(
        "position interpolator fields in unusual order",
        scene("CodedPositionInterpolator { pos 1.0 keyValue [0.0 0.0 0.0 1 0 0 1 1 0 1 0 0 0 -1 0] ks 5 key [0.0 0 0 1 1.0] version 1 }").as_bytes(),
        true,
    );
    v.add_case(
        "orientation interpolator fields in unusual order",
        scene("CodedOrientationInterpolator { ang 0.034906585 keyValue [1.0 0.0 0.0 0.0 0 0 0 14 2 42 0 15 5 -42 0 14] axs 0.014250553 ks 4 version 1 key [0.0 0 0 1.0] }").as_bytes(),
        true,
    );
    v.add_case(
        "a field given twice (the last counts)",
        set_field(
            &cube,
            IFS,
            "coordIndex",
            "[2 1 9] coordIndex [2 1 1 4 1 1 4 1 4 1 4 4 4]",
        )
        .as_bytes(),
        true,
    );

    // Absent fields: the PROTO defaults.
    v.add_case(
        "no pos: the residuals read as raw points",
        remove_field(&cube, IFS, "pos").as_bytes(),
        true,
    );
    v.add_case(
        "no coord",
        remove_field(&cube, IFS, "coord").as_bytes(),
        true,
    );
    v.add_case(
        "coord NULL",
        set_field(&cube, IFS, "coord", "NULL").as_bytes(),
        true,
    );
    v.add_case(
        "Coordinate without point",
        set_field(&cube, IFS, "coord", "Coordinate { }").as_bytes(),
        true,
    );
    v.add_case(
        "no coordIndex",
        remove_field(&cube, IFS, "coordIndex").as_bytes(),
        true,
    );
    v.add_case(
        "empty coordIndex",
        set_field(&cube, IFS, "coordIndex", "[]").as_bytes(),
        true,
    );
    v.add_case(
        "empty coordIndex and points",
        set_field(
            &set_field(&cube, IFS, "coordIndex", "[]"),
            IFS,
            "coord.point",
            "[]",
        )
        .as_bytes(),
        true,
    );
    v.add_case(
        "empty position interpolator",
        scene("CodedPositionInterpolator { }").as_bytes(),
        true,
    );
    v.add_case(
        "empty orientation interpolator",
        scene("CodedOrientationInterpolator { }").as_bytes(),
        true,
    );
    v.add_case(
        "position interpolator without ks and pos (raw)",
        scene(
            "CodedPositionInterpolator { key [0 0.25 1] keyValue [1 2 3, -1 -2 -3, 0.1 0.2 0.3] }",
        )
        .as_bytes(),
        true,
    );
    v.add_case(
        "orientation interpolator without ks, axs, ang (raw)",
        scene("CodedOrientationInterpolator { key [0 1] keyValue [0 1 0 0.5, 1 0 0 -1.5] }")
            .as_bytes(),
        true,
    );
    v.add_case("orientation interpolator, raw keys, quantized values", scene("CodedOrientationInterpolator { key [0.0 0.25 0.5 1.0] keyValue [1.0 0.0 0.0 0.0 0 0 0 14 2 42 0 15 5 -42 0 14] axs 0.014250553 ang 0.034906585 }").as_bytes(), true);

    // Version 2: normals on a grid, face-constant indices; colors and normals in every layout.
    for (name, plain) in [
        (
            "per-corner normals and colors, constant in each face",
            plain_cube_attributes(true, true),
        ),
        (
            "per-face normals and colors with indices",
            plain_cube_attributes(false, false),
        ),
        (
            "per-corner normals, per-face colors",
            plain_cube_attributes(true, false),
        ),
        (
            "per-vertex normals and colors without index",
            PLAIN_CUBE_VERTEX_ATTRIBUTES.to_string(),
        ),
    ] {
        for (set, options) in option_sets() {
            v.add_scene(
                &format!("cube with {name}"),
                set,
                &encode(mesh_scene(&plain).as_bytes(), &options),
                true,
            );
        }
    }
    // Faces sharing normals and colours (pairs of faces, thirds of them): the indices stay,
    // stored once per face (face-constant, version 2); an index giving each face its own value
    // would be replaced by values per face (docs/coded-format.md §11.8).
    let palette = |per_face: fn(usize) -> usize| {
        (0..6)
            .map(|k| format!("{0} {0} {0} {0} -1", per_face(k)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let shared_values = plain_cube_attributes(true, true)
        .replace(
            &format!("normalIndex [{}]", palette(|k| k)),
            &format!("normalIndex [{}]", palette(|k| k / 2)),
        )
        .replace(
            &format!("colorIndex [{}]", palette(|k| (k * 5) % 8)),
            &format!("colorIndex [{}]", palette(|k| k % 3)),
        );
    assert!(
        shared_values.contains("colorIndex [0 0 0 0 -1 1 1 1 1"),
        "{shared_values}"
    );
    assert!(
        shared_values.contains("normalIndex [0 0 0 0 -1 0 0 0 0"),
        "{shared_values}"
    );
    let v2 = String::from_utf8(encode(mesh_scene(&shared_values).as_bytes(), &default)).unwrap();
    assert!(
        field_words(&v2, IFS, "nrm")
            .first()
            .is_some_and(|m| m != "0"),
        "the cube's normals go on a grid: {v2}"
    );
    v.add_case(
        "version 2, nrm 0 (plain normals), face-constant indices",
        set_field(&v2, IFS, "nrm", "0").as_bytes(),
        true,
    );
    for m in ["1", "3", "1048576", "1048577", "-1"] {
        let t = edit_words(&set_field(&v2, IFS, "nrm", m), IFS, "normal.vector", |w| {
            for (i, x) in w.iter_mut().enumerate() {
                *x = (((i * 7) % 5) as i64 - 2).to_string();
            }
        });
        v.add_case(&format!("normals on the grid nrm {m}"), t.as_bytes(), true);
    }
    let zero_normal = edit_words(&v2, IFS, "normal.vector", |w| {
        w[..3].iter_mut().for_each(|x| *x = "0".into())
    });
    v.add_case(
        "a zero vector on the normal grid",
        zero_normal.as_bytes(),
        true,
    );
    let m: i64 = field_words(&v2, IFS, "nrm")[0].parse().unwrap();
    for (name, value) in [
        ("grid value m + 1", (m + 1).to_string()),
        ("grid value m + 2", (m + 2).to_string()),
        ("grid value 0.5", "0.5".into()),
        ("grid value -m", (-m).to_string()),
        ("grid value 2.0", "2.0".into()),
    ] {
        let t = edit_words(&v2, IFS, "normal.vector", |w| w[1] = value);
        v.add_case(&format!("normal {name}"), t.as_bytes(), true);
    }
    v.add_case(
        "nrm in a version-1 node",
        set_field(&v2, IFS, "version", "1").as_bytes(),
        true,
    );
    v.add_case(
        "version 2 node without its version field",
        remove_field(&v2, IFS, "version").as_bytes(),
        true,
    );
    v.add_case(
        "face-constant normalIndex one short",
        edit_words(&v2, IFS, "normalIndex", |w| drop(w.pop())).as_bytes(),
        true,
    );
    v.add_case(
        "face-constant colorIndex out of range",
        edit_words(&v2, IFS, "colorIndex", |w| w[0] = "8".into()).as_bytes(),
        true,
    );
    v.add_case(
        "colors per vertex too few",
        edit_words(&v2, IFS, "color.color", |w| w.truncate(3)).as_bytes(),
        true,
    );

    // Raw points (pos 0).
    v.add_case(
        "raw points (pos 0)",
        with_points(
            "0",
            "0 0 0, 0 0 1, 0 1 0, 0 1 1, -1 0 0, 1 0 1, 1 1 0, 1e-30 -0 1e30",
        )
        .as_bytes(),
        true,
    );
    v.add_case(
        "raw points (pos 0) with pred 1",
        set_field(
            &with_points(
                "0",
                "0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1",
            ),
            IFS,
            "pred",
            "1",
        )
        .as_bytes(),
        true,
    );

    // Corrupt nodes.
    for (name, field, value) in [
        ("bad label", "coordIndex", "[2 1 9]"),
        (
            "label stream cut short",
            "coordIndex",
            "[2 1 1 4 1 1 4 1 4 1 4 4]",
        ),
        ("label stream of one", "coordIndex", "[7]"),
        (
            "negative label",
            "coordIndex",
            "[-2 1 1 4 1 1 4 1 4 1 4 4 4]",
        ),
        (
            "one point too few",
            "coord.point",
            "[0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 1.0 0.0 1.0]",
        ),
        (
            "one point too many",
            "coord.point",
            "[0 0 0 0 1 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0]",
        ),
        (
            "residual 0.5",
            "coord.point",
            "[0 0.5 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0]",
        ),
        (
            "residual -1e-3",
            "coord.point",
            "[0 -1e-3 0 -1 0 0 0 -1 0 0 0 -1 1 0 0 0 1 0 -1 0 0 1.0 0.0 1.0]",
        ),
        ("dup of odd length", "dup", "[1]"),
        ("dup out of range", "dup", "[9 0]"),
        ("dup of itself", "dup", "[1 1]"),
        ("dup", "dup", "[1 0]"),
        ("iso -1", "iso", "-1"),
        ("iso 1 without its point", "iso", "1"),
        ("pred 2", "pred", "2"),
        ("pred -1", "pred", "-1"),
        ("version 3", "version", "3"),
        ("version 0", "version", "0"),
        ("pos -10", "pos", "-10"),
        ("pos -1.5", "pos", "-1.5"),
        ("pos -0", "pos", "-0"),
        ("pos 1e-45", "pos", "1e-45"),
        ("pos 3e38", "pos", "3e38"),
        (
            "texture bits without texCoord",
            "texCoordIndex",
            "[0 0 0 1 1 1 1 1 1 0]",
        ),
        ("nrm without version 2", "nrm", "20"),
        // The largest int32 values: counts that must not be trusted (no allocation by them).
        (
            "label 2^31 - 1",
            "coordIndex",
            "[2 2147483647 1 4 1 1 4 1 4 1 4 4 4]",
        ),
        (
            "label -2^31",
            "coordIndex",
            "[2 1 1 -2147483648 1 1 4 1 4 1 4 4 4]",
        ),
        ("iso 2^31 - 1", "iso", "2147483647"),
        ("dup 2^31 - 1", "dup", "[2147483647 0]"),
        ("version 2^31 - 1", "version", "2147483647"),
    ] {
        v.add_case(
            &format!("corrupt: {name}"),
            set_field(&cube, IFS, field, value).as_bytes(),
            true,
        );
    }
    v.add_case(
        "iso 1 with its point",
        set_field(
            &with_points("1", &format!("5 5 5 {residuals} 1.0 0.0 1.0")),
            IFS,
            "iso",
            "1",
        )
        .as_bytes(),
        true,
    );
    let seam_bits = String::from_utf8(encode(mesh_scene(PLAIN_SEAM).as_bytes(), &default)).unwrap();
    v.add_case(
        "corrupt: texture bits cut short",
        edit_words(&seam_bits, IFS, "texCoordIndex", |w| drop(w.pop())).as_bytes(),
        true,
    );
    v.add_case(
        "corrupt: texture bits not 0 or 1",
        edit_words(&seam_bits, IFS, "texCoordIndex", |w| w[0] = "2".into()).as_bytes(),
        true,
    );
    v.add_case(
        "corrupt: one texture coordinate too few",
        edit_words(&seam_bits, IFS, "texCoord.point", |w| drop(w.drain(0..2))).as_bytes(),
        true,
    );
    let pi = "CodedPositionInterpolator { key [0.0 0 0 1 1.0] ks 5 keyValue [0.0 0.0 0.0 1 0 0 1 1 0 1 0 0 0 -1 0] pos 1.0 }";
    let oi = "CodedOrientationInterpolator { key [0.0 0 0 1.0] ks 4 keyValue [1.0 0.0 0.0 0.0 0 0 0 14 2 42 0 15 5 -42 0 14] axs 0.014250553 ang 0.034906585 }";
    for (name, ty, node, field, value) in [
        ("key count", PI, pi, "key", "[0.0 0 1 1.0]"),
        (
            "keyValue one number short",
            PI,
            pi,
            "keyValue",
            "[0.0 0.0 0.0 1 0 0 1 1 0 1 0 0 0 -1]",
        ),
        ("ks -1", PI, pi, "ks", "-1"),
        ("key residual 0.5", PI, pi, "key", "[0.0 0.5 0 1 1.0]"),
        (
            "keyValue residual 0.5",
            PI,
            pi,
            "keyValue",
            "[0.0 0.0 0.0 1 0.5 0 1 1 0 1 0 0 0 -1 0]",
        ),
        ("pos -10", PI, pi, "pos", "-10"),
        ("pos -2.5", PI, pi, "pos", "-2.5"),
        ("version 2", PI, pi, "version", "2"),
        ("ks 2^31 - 1", PI, pi, "ks", "2147483647"),
        (
            "orientation keyValue of 15 numbers",
            OI,
            oi,
            "keyValue",
            "[1.0 0.0 0.0 0.0 0 0 0 14 2 42 0 15 5 -42 0]",
        ),
        ("orientation key count", OI, oi, "key", "[0.0 0 1.0]"),
        ("orientation axs -10", OI, oi, "axs", "-10"),
        (
            "orientation code out of range",
            OI,
            oi,
            "keyValue",
            "[1.0 0.0 0.0 0.0 0 0 0 14 2 4200000 0 15 5 -42 0 14]",
        ),
        (
            "orientation projection 9",
            OI,
            oi,
            "keyValue",
            "[1.0 0.0 0.0 0.0 9 0 0 14 2 42 0 15 5 -42 0 14]",
        ),
        ("orientation version 2", OI, oi, "version", "2"),
    ] {
        v.add_case(
            &format!("corrupt: {name}"),
            set_field(&scene(node), ty, field, value).as_bytes(),
            true,
        );
    }
    let huge_scale = set_field(&scene(pi), PI, "ks", "2147483647");
    v.add_case(
        "keys: residual -2^24 at ks 2^31 - 1",
        set_field(&huge_scale, PI, "key", "[0.0 -16777216 16777216 1 1.0]").as_bytes(),
        true,
    );

    // Small coded nodes with their residuals changed at random: every predictor's rounding
    // (half-way averages of the parallelogram predictor, floor divisions of the key predictor)
    // with negative and large values.
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let bases = [
        ("cube", cube.clone()),
        (
            "cube pred 1",
            mesh_scene(&set_field(CUBE, IFS, "pred", "1")),
        ),
        (
            "quad grid",
            String::from_utf8(encode(
                mesh_scene(&plain_grid(5, 4, false)).as_bytes(),
                &parallelogram,
            ))
            .unwrap(),
        ),
        (
            "triangle grid",
            String::from_utf8(encode(
                mesh_scene(&plain_grid(4, 4, true)).as_bytes(),
                &parallelogram,
            ))
            .unwrap(),
        ),
        ("seam", seam_bits.clone()),
        (
            "seam lossless",
            String::from_utf8(encode(mesh_scene(PLAIN_SEAM).as_bytes(), &lossless)).unwrap(),
        ),
        (
            "lossless cube",
            with_points("-3", &format!("{residuals} 0.0625 -0.0625 1.0625")),
        ),
    ];
    for (name, base) in &bases {
        for k in 0..40 {
            let mut t = edit_words(base, IFS, "coord.point", |w| {
                let n = w.len() - 3;
                for x in &mut w[..n] {
                    *x = rng.residual().to_string();
                }
            });
            if !field_words(&t, IFS, "texCoordIndex").is_empty() {
                t = edit_words(&t, IFS, "texCoord.point", |w| {
                    let n = w.len() - 2;
                    for x in &mut w[..n] {
                        *x = rng.residual().to_string();
                    }
                });
            }
            v.add_case(
                &format!("random residuals: {name} #{k}"),
                t.as_bytes(),
                true,
            );
        }
    }
    let long_keys = {
        let k = 12;
        let key: Vec<String> = std::iter::once("-0.25".to_string())
            .chain((1..k - 1).map(|i| (i as i64 % 5 - 2).to_string()))
            .chain(std::iter::once("0.75".into()))
            .collect();
        let mut values = vec!["0.5".to_string(), "-0.5".into(), "2".into()];
        values.extend((1..k).flat_map(|i| [(i as i64 - 3).to_string(), "1".into(), "-1".into()]));
        scene(&format!(
            "CodedPositionInterpolator {{ key {} ks 7 keyValue {} pos 0.1 }}",
            join(&key),
            join(&values)
        ))
    };
    for (name, ty, base, step) in [
        ("position", PI, scene(pi), 1),
        ("position, 12 keys, ks 7", PI, long_keys, 1),
        ("orientation", OI, scene(oi), 2),
    ] {
        for k in 0..40 {
            let t = edit_words(&base, ty, "key", |w| {
                let n = w.len() - 1;
                for x in &mut w[1..n] {
                    *x = rng.residual().to_string();
                }
            });
            let t = edit_words(&t, ty, "keyValue", |w| {
                let first = if ty == PI { 3 } else { 4 };
                for (i, x) in w.iter_mut().enumerate().skip(first) {
                    *x = match (step, i % 4) {
                        // Orientations: a projection code (0 to 5, rarely a bad one), then
                        // two axis and one angle residual.
                        (2, 0) => rng.below(if k == 39 { 7 } else { 6 }).to_string(),
                        (2, _) => (rng.residual() % 300).to_string(),
                        _ => rng.residual().to_string(),
                    };
                }
                if step == 2 {
                    let axes = [
                        ["0.6", "0.8", "0"],
                        ["0", "0", "-1"],
                        ["0.48", "-0.6", "0.64"],
                        ["-0.267261", "0.534522", "0.801784"],
                    ];
                    let a = axes[k % axes.len()];
                    w[..3]
                        .iter_mut()
                        .zip(a)
                        .for_each(|(x, v)| *x = v.to_string());
                    w[3] = ["0.5", "-1.25", "3.14159", "0"][k % 4].to_string();
                }
            });
            v.add_case(
                &format!("random residuals: {name} #{k}"),
                t.as_bytes(),
                true,
            );
        }
    }
    order_and_plain_cases(&mut v, &default);
    super::version3::add_cases(&mut v);
    v
}

/// A mesh on a PointSet's Coordinate (docs/coded-format.md §7.3): only its faces are coded;
/// then its vertex map damaged.
fn plain_coord_cases(v: &mut VectorFile, options: &wrl_scene::encode::EncodeOptions) {
    let user = String::from_utf8(encode(
        format!("{HEADER}Shape {{ geometry PointSet {{ coord DEF C Coordinate {{ point [0 0 0, 0 0 1, 0 1 0, 0 1 1, 1 0 0, 1 0 1, 1 1 0, 1 1 1, 5 5 5] }} }} }}\nShape {{ geometry IndexedFaceSet {{ coord USE C coordIndex [7 3 1 5 -1 6 2 3 7 -1] color Color {{ color [1 0 0, 0 1 0] }} colorPerVertex FALSE }} }}\n").as_bytes(),
        options,
    ))
    .unwrap();
    let order = field_words(&user, IFS, "order");
    assert_eq!(order.len(), 6, "{user}");
    v.add_case(
        "plain coord: a mesh on a PointSet's points",
        user.as_bytes(),
        true,
    );
    let mut beyond = order.clone();
    beyond[0] = "9".into();
    let mut repeated = order.clone();
    repeated[1] = "-1".into();
    for (name, t) in [
        (
            "an index beyond the shared points",
            set_field(&user, IFS, "order", &format!("[{}]", beyond.join(" "))),
        ),
        (
            "an index twice",
            set_field(&user, IFS, "order", &format!("[{}]", repeated.join(" "))),
        ),
        ("without order", remove_field(&user, IFS, "order")),
        (
            "per-vertex colours coded",
            remove_field(&user, IFS, "colorPerVertex"),
        ),
    ] {
        v.add_case(&format!("plain coord: {name}"), t.as_bytes(), true);
    }
}

/// `order` and `plain` (docs/coded-format.md §7.1, §7.2): a mesh whose Coordinate another mesh
/// USEs keeps its vertex order; one in a PROTO body whose texCoord is bound with IS passes it
/// through. Each as coded, then with the fields damaged in the ways the decoders reject.
fn order_and_plain_cases(v: &mut VectorFile, options: &wrl_scene::encode::EncodeOptions) {
    let shared_cube = PLAIN_CUBE.replace("coord Coordinate", "coord DEF C Coordinate");
    let shared = String::from_utf8(encode(
        format!("{HEADER}Shape {{ geometry {shared_cube} }}\nShape {{ geometry IndexedFaceSet {{ coord USE C coordIndex [0 1 3 -1] }} }}\n").as_bytes(),
        options,
    ))
    .unwrap();
    let order = field_words(&shared, IFS, "order");
    assert_eq!(order.len(), 8, "the shared cube keeps its order: {shared}");
    v.add_case_of(
        "order: a shared Coordinate and a mesh on it (plain coord)",
        shared.as_bytes(),
        true,
        2,
    );
    let with_colors = String::from_utf8(encode(
        (mesh_scene(&PLAIN_CUBE.replace(
            "coordIndex",
            "color Color { color [1 0 0, 0 1 0, 0 0 1, 1 1 0, 1 0 1, 0 1 1, 1 1 1, 0 0 0] } normal Normal { vector [1 0 0, 0 1 0, 0 0 1, 0.6 0.8 0, 0.8 0.6 0, 0 0.6 0.8, 0 0.8 0.6, 0.6 0 0.8] } coordIndex",
        ).replace("coord Coordinate", "coord DEF C Coordinate"))
            + "Shape { geometry PointSet { coord USE C } }\n")
        .as_bytes(),
        options,
    ))
    .unwrap();
    assert!(
        !field_words(&with_colors, IFS, "order").is_empty(),
        "{with_colors}"
    );
    v.add_case(
        "order: per-vertex colours and normals move with their vertices",
        with_colors.as_bytes(),
        true,
    );
    let mut reversed = order.clone();
    reversed
        .iter_mut()
        .enumerate()
        .for_each(|(i, w)| *w = if i == 0 { "7" } else { "-2" }.to_string());
    for (name, value) in [
        ("reversed", reversed.join(" ")),
        ("one entry short", order[1..].join(" ")),
        ("one entry more", format!("{} 0", order.join(" "))),
        ("a position repeated", "0 0 0 0 0 0 0 -1".to_string()),
        ("a position beyond the last", "0 0 0 0 0 0 0 1".to_string()),
        ("a negative position", "-1 0 0 0 0 0 0 0".to_string()),
    ] {
        let t = set_field(&shared, IFS, "order", &format!("[{value}]"));
        v.add_case_of(&format!("order: {name}"), t.as_bytes(), true, 2);
    }
    v.add_case_of(
        "order in version 1",
        set_field(&shared, IFS, "version", "1").as_bytes(),
        true,
        2,
    );
    plain_coord_cases(v, options);

    let body = PLAIN_CUBE.replace("coordIndex", "texCoord IS t coordIndex");
    let proto = String::from_utf8(encode(
        format!("{HEADER}PROTO P [ exposedField SFNode t NULL ] {{ Shape {{ geometry {body} }} }}\nP {{ t TextureCoordinate {{ point [0 0, 0 1, 1 0, 1 1, 0.5 0, 0.5 1, 0.25 0, 0.25 1] }} }}\n").as_bytes(),
        options,
    ))
    .unwrap();
    assert!(proto.contains("plain [\"texCoord\"]"), "{proto}");
    v.add_case("plain: texCoord bound with IS", proto.as_bytes(), true);
    for (name, t) in [
        ("without order", remove_field(&proto, IFS, "order")),
        (
            "with a texCoordIndex",
            set_field(&proto, IFS, "texCoordIndex", "[0]"),
        ),
        (
            "naming coord",
            set_field(&proto, IFS, "plain", "[\"texCoord\" \"coord\"]"),
        ),
        (
            "naming texCoord twice",
            set_field(&proto, IFS, "plain", "[\"texCoord\" \"texCoord\"]"),
        ),
        (
            "a colour with colorIndex",
            set_field(
                &set_field(&proto, IFS, "plain", "[\"texCoord\" \"color\"]"),
                IFS,
                "colorIndex",
                "[0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1 0 0 0 0 -1]",
            ),
        ),
        (
            "a normal per face",
            set_field(
                &set_field(&proto, IFS, "plain", "[\"texCoord\" \"normal\"]"),
                IFS,
                "normalPerVertex",
                "FALSE",
            ),
        ),
        (
            "a colour, per vertex",
            set_field(&proto, IFS, "plain", "[\"texCoord\" \"color\"]"),
        ),
    ] {
        v.add_case(&format!("plain: {name}"), t.as_bytes(), true);
    }
}
