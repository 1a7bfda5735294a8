//! Decoder validation of whole coded meshes (spec §3.7, §5.3, §6, §8.3, §8.5): every corrupt
//! field gives an error naming the field, and no mutation makes the decoder panic.

mod support;

use proptest::prelude::*;
use wrl_codec::mesh::*;

/// The seam mesh with an isolated point, per-face colors and a per-corner normal index.
fn seam_mesh() -> MeshInput {
    let mut m = support::two_quads_seam();
    m.points.push([9., 9., 9.]);
    m.color = Some(Attribute {
        values: vec![[1., 0., 0.], [0., 1., 0.]],
        index: vec![],
        per_vertex: false,
    });
    m.normal = Some(Attribute {
        values: vec![[0., 0., 1.]],
        index: vec![0, 0, 0, 0, -1, 0, 0, 0, 0, -1],
        per_vertex: true,
    });
    m
}

fn coded() -> CodedMesh {
    let o = MeshOptions {
        keep_isolated: true,
        predictor: PredictorChoice::Parallelogram,
        ..Default::default()
    };
    encode_mesh(&seam_mesh(), &o).unwrap()
}

fn field_of(c: &CodedMesh) -> String {
    let e = decode_mesh(c).unwrap_err();
    format!("{}|{}", e.field, e)
}

#[test]
fn valid_mesh_decodes() {
    let c = coded();
    assert_eq!(c.iso, 1);
    assert_eq!(c.pred, 1);
    decode_mesh(&c).unwrap();
}

#[test]
fn rejects_unknown_version() {
    let mut c = coded();
    c.version = 4;
    assert!(field_of(&c).starts_with("version|"));
    c.version = 1;
    c.nrm = 50;
    assert!(
        field_of(&c).starts_with("nrm|"),
        "grid normals need version 2"
    );
}

#[test]
fn rejects_unknown_predictor() {
    let mut c = coded();
    c.pred = 2;
    assert!(field_of(&c).starts_with("pred|"));
}

#[test]
fn rejects_point_count_mismatch() {
    let mut c = coded();
    if let CodedPoints::Grid { residuals, .. } = &mut c.coord {
        residuals.pop();
    }
    assert!(field_of(&c).contains("coord.point"));
    let mut c = coded();
    c.iso = 0;
    assert!(field_of(&c).contains("coord.point"));
    let mut c = coded();
    c.iso = -1;
    assert!(field_of(&c).starts_with("iso|"));
    let mut c = coded();
    c.iso = i32::MAX;
    assert!(field_of(&c).contains("coord.point"));
}

#[test]
fn rejects_bad_steps_and_anchors() {
    for (step, ok) in [
        (0.0, true),
        (f32::NAN, false),
        (-0.5, false),
        (-10.0, false),
        (f32::INFINITY, false),
        (-3.0, true),
    ] {
        let r = CodedPoints::<3>::from_fields(step, vec![], vec![[0.0; 3]], "coord.point");
        assert_eq!(r.is_ok(), ok, "step {step}");
    }
    let mut c = coded();
    if let CodedPoints::Grid { anchor, .. } = &mut c.coord {
        anchor[1] = f32::NAN;
    }
    assert!(field_of(&c).contains("anchor"));
    let mut c = coded();
    if let CodedPoints::Grid { grid, .. } = &mut c.coord {
        *grid = Grid::Step(f32::MAX);
    }
    assert!(field_of(&c).contains("overflows"));
}

#[test]
fn rejects_huge_residuals() {
    // coord.point is MFVec3f, which browsers hold as f32: a residual beyond 2^24 is not exact.
    for r in [i32::MAX, (1 << 24) + 1, -(1 << 24) - 1] {
        let mut c = coded();
        if let CodedPoints::Grid { residuals, .. } = &mut c.coord {
            residuals[2][1] = r;
        }
        let e = field_of(&c);
        assert!(
            e.starts_with("coord.point|coord.point[2]: residual")
                && e.contains("not exactly representable as f32"),
            "{e}"
        );
    }
    let mut c = coded();
    if let CodedPoints::Grid { residuals, .. } = &mut c.coord {
        residuals[2][1] = 1 << 24;
    }
    decode_mesh(&c).unwrap();
    // (Residuals within 2^24 that sum to grid coordinates beyond ±2^30: the unit test
    // `sums_beyond_the_grid_limit_are_rejected` of src/mesh/predict.rs.)
}

#[test]
fn rejects_bad_texture_bits() {
    let mut c = coded();
    c.tex_coord_index.push(0);
    assert!(field_of(&c).contains("left over"));
    let mut c = coded();
    c.tex_coord_index.pop();
    assert!(field_of(&c).contains("ends early"));
    let mut c = coded();
    c.tex_coord_index[0] = 2;
    assert!(field_of(&c).starts_with("texCoordIndex|texCoordIndex[0]"));
    // A non-smooth vertex whose corner bits are all 0: the bits of §5.5 are
    // 0 0 0 1 1 1 1 1 1 0; vertex 3 is "1 1 1".
    let mut c = coded();
    c.tex_coord_index[4] = 0;
    c.tex_coord_index[5] = 0;
    assert!(field_of(&c).contains("all its corner bits are 0"));
    let mut c = coded();
    c.tex_coord = None;
    assert!(field_of(&c).contains("no texCoord"));
    let mut c = coded();
    if let Some(CodedPoints::Grid { residuals, .. }) = &mut c.tex_coord {
        residuals.push([0, 0]);
    }
    assert!(field_of(&c).contains("texCoord.point"));
}

#[test]
fn rejects_bad_attributes() {
    let mut c = coded();
    c.color.as_mut().unwrap().values.push([0.0; 3]);
    assert!(field_of(&c).starts_with("color|"));
    let mut c = coded();
    c.normal.as_mut().unwrap().index[4] = 0;
    assert!(field_of(&c).contains("expected -1"));
    let mut c = coded();
    c.normal.as_mut().unwrap().index[0] = 1;
    assert!(field_of(&c).starts_with("normalIndex|normalIndex[0]"));
    let mut c = coded();
    c.normal.as_mut().unwrap().index.pop();
    assert!(field_of(&c).starts_with("normalIndex|"));
}

#[test]
fn rejects_bad_dup() {
    for (dup, what) in [
        (vec![0], "odd"),
        (vec![0, 99], "not a vertex"),
        (vec![1, 1], "own copy"),
        (vec![1, 0, 1, 2], "copy twice"),
        (vec![1, 0, 2, 1], "itself a copy"),
        (vec![-1, 0], "not a vertex"),
    ] {
        let mut c = coded();
        c.dup = dup;
        let e = field_of(&c);
        assert!(e.starts_with("dup|") && e.contains(what), "{e}");
    }
}

#[test]
fn error_messages_name_the_place() {
    let mut c = coded();
    c.coord_index[0] = 4;
    assert_eq!(
        decode_mesh(&c).unwrap_err().to_string(),
        "coordIndex[0]: the stream must start with E (2), found 4"
    );
}

fn mutate(c: &mut CodedMesh, rng: &mut u64) {
    let mut r = || {
        *rng ^= *rng << 13;
        *rng ^= *rng >> 7;
        *rng ^= *rng << 17;
        *rng
    };
    let vals = [
        -3i64,
        -2,
        -1,
        0,
        1,
        2,
        3,
        4,
        7,
        1000,
        i32::MAX as i64,
        i32::MIN as i64,
    ];
    let v = vals[(r() % vals.len() as u64) as usize] as i32;
    match r() % 9 {
        0 if !c.coord_index.is_empty() => {
            let i = (r() % c.coord_index.len() as u64) as usize;
            c.coord_index[i] = v;
        }
        1 => {
            let i = (r() % (c.coord_index.len() as u64 + 1)) as usize;
            c.coord_index.truncate(i);
        }
        2 if !c.tex_coord_index.is_empty() => {
            let i = (r() % c.tex_coord_index.len() as u64) as usize;
            c.tex_coord_index[i] = v;
        }
        3 => {
            if let CodedPoints::Grid { residuals, .. } = &mut c.coord {
                if !residuals.is_empty() {
                    let i = (r() % residuals.len() as u64) as usize;
                    residuals[i][(r() % 3) as usize] = v;
                }
            }
        }
        4 => c.iso = v,
        5 => c.dup.push(v),
        6 => c.pred = (r() % 3) as i32,
        7 => {
            if let Some(a) = c.normal.as_mut() {
                if !a.index.is_empty() {
                    let i = (r() % a.index.len() as u64) as usize;
                    a.index[i] = v;
                }
            }
        }
        _ => {
            let i = (r() % (c.tex_coord_index.len() as u64 + 1)) as usize;
            c.tex_coord_index.truncate(i);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn mutated_meshes_never_panic(seed in any::<u64>(), n in 1usize..6) {
        let mut c = coded();
        let mut rng = seed | 1;
        for _ in 0..n {
            mutate(&mut c, &mut rng);
        }
        let _ = decode_mesh(&c);
        let _ = decode_mesh_with(&c, false);
    }
}

/// Version 3: a cut or damaged `data` text is an error naming `data` (base64 errors with the
/// character), never a panic; what a damaged text decodes to goes through the full validation.
#[test]
fn version_3_data_cut_anywhere_is_an_error() {
    let (node, data) = v3::to_version_3(&coded());
    for cut in 0..data.len() {
        let mut c = node.clone();
        let e = v3::from_version_3(&mut c, &data[..cut], true).unwrap_err();
        assert_eq!(e.field, "data", "cut at {cut}: {e}");
    }
    let mut c = node.clone();
    v3::from_version_3(&mut c, &data, true).unwrap();
    decode_mesh(&c).unwrap();
}

#[test]
fn version_3_rejects_text_that_is_not_its_base64() {
    let (node, data) = v3::to_version_3(&coded());
    for (bad, at) in [
        (format!("{}\"", &data[..5]), 5),
        (format!("{} {}", &data[..3], &data[3..]), 3),
        (format!("{}=", data), data.len()),
    ] {
        let mut c = node.clone();
        let e = v3::from_version_3(&mut c, &bad, true).unwrap_err();
        assert_eq!((e.field, e.index), ("data", Some(at)), "{e}");
    }
    // The streams belong in data: a version 3 node with labels of its own is rejected.
    let mut c = node.clone();
    c.coord_index = vec![2];
    assert_eq!(
        v3::from_version_3(&mut c, &data, true).unwrap_err().field,
        "coordIndex"
    );
}

proptest! {
    #[test]
    fn damaged_version_3_data_never_panics(flips in prop::collection::vec((any::<usize>(), 0u8..64), 1..5)) {
        const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let (node, data) = v3::to_version_3(&coded());
        let mut bytes = data.into_bytes();
        for (at, v) in flips {
            let n = bytes.len();
            bytes[at % n] = ALPHABET[v as usize];
        }
        let text = String::from_utf8(bytes).unwrap();
        let mut c = node.clone();
        if v3::from_version_3(&mut c, &text, true).is_ok() {
            let _ = decode_mesh(&c);
        }
    }
}
