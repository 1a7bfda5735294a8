//! Worked examples of coding-spec §5.5, §6.8 and §8.7 as exact test vectors.

mod support;

use support::{index_faces, two_quads_seam};
use wrl_codec::mesh::*;

fn cube_input() -> MeshInput {
    let points = (0..8)
        .map(|i| [((i >> 2) & 1) as f32, ((i >> 1) & 1) as f32, (i & 1) as f32])
        .collect();
    let coord_index = vec![
        0, 1, 3, 2, -1, 4, 6, 7, 5, -1, 0, 4, 5, 1, -1, 2, 3, 7, 6, -1, 0, 2, 6, 4, -1, 1, 5, 7, 3,
        -1,
    ];
    MeshInput {
        points,
        coord_index,
        ..Default::default()
    }
}

fn opts(pred: PredictorChoice, bits: u32) -> MeshOptions {
    MeshOptions {
        positions: GeometryCoding::Bits(bits),
        predictor: pred,
        ..Default::default()
    }
}

fn flat3(g: &CodedPoints<3>) -> (Vec<i32>, [f32; 3], f32) {
    match g {
        CodedPoints::Grid {
            residuals, anchor, ..
        } => (
            residuals.iter().flatten().copied().collect(),
            *anchor,
            g.step_field(),
        ),
        CodedPoints::Raw(_) => panic!("raw"),
    }
}

#[test]
fn spec_6_8_cube_delta_1_bit() {
    let c = encode_mesh(&cube_input(), &opts(PredictorChoice::Delta, 1)).unwrap();
    let (r, anchor, step) = flat3(&c.coord);
    assert_eq!(
        r,
        vec![0, 1, 0, -1, 0, 0, 0, -1, 0, 0, 0, -1, 1, 0, 0, 0, 1, 0, -1, 0, 0]
    );
    assert_eq!(anchor, [1.0, 0.0, 1.0]);
    assert_eq!(step, 1.0);
    assert_eq!(c.pred, 0);
}

#[test]
fn spec_6_8_cube_parallelogram_1_bit() {
    let c = encode_mesh(&cube_input(), &opts(PredictorChoice::Parallelogram, 1)).unwrap();
    let (r, anchor, _) = flat3(&c.coord);
    assert_eq!(
        r,
        vec![0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, -1, 0, 0]
    );
    assert_eq!(anchor, [1.0, 0.0, 1.0]);
    assert_eq!(c.pred, 1);
    let d = decode_mesh(&c).unwrap();
    let want: Vec<[f32; 3]> = [
        [0, 1, 0],
        [0, 0, 0],
        [1, 0, 0],
        [1, 1, 0],
        [1, 1, 1],
        [0, 1, 1],
        [0, 0, 1],
        [1, 0, 1],
    ]
    .iter()
    .map(|p| [p[0] as f32, p[1] as f32, p[2] as f32])
    .collect();
    assert_eq!(d.points, want);
}

#[test]
fn spec_8_7_complete_cube() {
    let c = encode_mesh(&cube_input(), &opts(PredictorChoice::Delta, 1)).unwrap();
    assert_eq!(c.coord_index, vec![2, 1, 1, 4, 1, 1, 4, 1, 4, 1, 4, 4, 4]);
    assert_eq!(c.coord.step_field(), 1.0);
    assert_eq!((c.iso, c.dup.len(), c.tex_coord.is_none()), (0, 0, true));
    let d = decode_mesh(&c).unwrap();
    assert_eq!(
        d.coord_index,
        vec![
            0, 3, 2, 1, -1, 0, 5, 4, 3, -1, 1, 6, 5, 0, -1, 2, 7, 6, 1, -1, 4, 7, 2, 3, -1, 6, 7,
            4, 5, -1
        ]
    );
    let want: Vec<[f32; 3]> = [
        [0, 1, 0],
        [0, 0, 0],
        [1, 0, 0],
        [1, 1, 0],
        [1, 1, 1],
        [0, 1, 1],
        [0, 0, 1],
        [1, 0, 1],
    ]
    .iter()
    .map(|p| [p[0] as f32, p[1] as f32, p[2] as f32])
    .collect();
    assert_eq!(d.points, want);
}

#[test]
fn spec_5_5_texture_seam() {
    let o = MeshOptions {
        tex_coords: GeometryCoding::Raw,
        ..Default::default()
    };
    let (c, rep) = encode_mesh_report(&two_quads_seam(), &o).unwrap();
    assert_eq!(rep.vertex_source, vec![0, 3, 5, 4, 1, 2]);
    assert_eq!(c.tex_coord_index, vec![0, 0, 0, 1, 1, 1, 1, 1, 1, 0]);
    let want = vec![
        [0., 0.],
        [0., 1.],
        [3., 1.],
        [1., 1.],
        [2., 1.],
        [2., 0.],
        [1., 0.],
        [3., 0.],
    ];
    assert_eq!(c.tex_coord, Some(CodedPoints::Raw(want)));
    // Decoding gives every corner its original (u, v).
    let d = decode_mesh(&c).unwrap();
    let input = two_quads_seam();
    let tc = d.tex_coords.as_ref().unwrap();
    let src_tc = input.tex_coords.as_ref().unwrap();
    let faces = d.faces();
    let tfaces = index_faces(&d.tex_coord_index);
    for (j, f) in faces.iter().enumerate() {
        let inface = rep.face_source[j] as usize;
        let orig = &input.coord_index[inface * 5..inface * 5 + 4];
        for (k, &v) in f.iter().enumerate() {
            let ov = rep.vertex_source[v as usize] as i32;
            let p = orig.iter().position(|&x| x == ov).unwrap();
            assert_eq!(
                tc[tfaces[j][k] as usize],
                src_tc[input.tex_coord_index[inface * 5 + p] as usize]
            );
        }
    }
}

#[test]
fn spec_5_5_quantized_texture_round_trip() {
    let c = encode_mesh(&two_quads_seam(), &MeshOptions::default()).unwrap();
    let d = decode_mesh(&c).unwrap();
    assert_eq!(d.tex_coords.as_ref().unwrap().len(), 8);
    assert_eq!(d.points.len(), 6);
}

#[test]
fn lossless_decimal_grid_is_exact_and_uses_negative_step() {
    // Three decimals, values far from the anchor: the f32 step 0.001 would not be exact.
    let mut input = cube_input();
    for (i, p) in input.points.iter_mut().enumerate() {
        *p = [
            format!("{}.{:03}", 1000 + i, 7 * i).parse().unwrap(),
            -0.125,
            format!("-12.3{}", i).parse().unwrap(),
        ];
    }
    let o = MeshOptions {
        positions: GeometryCoding::Lossless { decimals: 3 },
        ..Default::default()
    };
    let (c, rep) = encode_mesh_report(&input, &o).unwrap();
    assert!(!rep.position_lossless_fallback);
    assert_eq!(c.coord.step_field(), -3.0);
    let d = decode_mesh(&c).unwrap();
    for (v, p) in d.points.iter().enumerate() {
        assert_eq!(*p, input.points[rep.vertex_source[v] as usize]);
    }
    // More decimals than promised: falls back to raw floats, still exact.
    input.points[0][0] = 0.123_456_7;
    let (c, rep) = encode_mesh_report(&input, &o).unwrap();
    assert!(rep.position_lossless_fallback);
    assert_eq!(c.coord.step_field(), 0.0);
}

/// coord.point is MFVec3f, held as f32 by browsers: a residual beyond 2^24 is not exact. The
/// decimal grid of 9 decimals over a range of 2 needs residuals of up to 2·10^9, so a lossless
/// request falls back to raw floats, and the automatic preference to the lossy grid.
#[test]
fn residuals_beyond_2_pow_24_fall_back() {
    let mut input = cube_input();
    for (i, p) in input.points.iter_mut().enumerate() {
        p[0] = format!("{}.{:09}", i % 2, (i * 104_729 + 7) % 1_000_000_000)
            .parse()
            .unwrap();
    }
    let (c, rep) = encode_mesh_report(
        &input,
        &MeshOptions {
            positions: GeometryCoding::Lossless { decimals: 9 },
            ..Default::default()
        },
    )
    .unwrap();
    assert!(rep.position_lossless_fallback);
    assert_eq!(c.coord.step_field(), 0.0);
    let d = decode_mesh(&c).unwrap();
    for (v, p) in d.points.iter().enumerate() {
        assert_eq!(*p, input.points[rep.vertex_source[v] as usize]);
    }
    let o = MeshOptions {
        positions: GeometryCoding::PreferLossless {
            decimals: 9,
            bits: 12,
            max_growth: 0.1,
        },
        ..Default::default()
    };
    let (c, rep) = encode_mesh_report(&input, &o).unwrap();
    assert_eq!(
        (c.coord.step_field() > 0.0, rep.position_bits),
        (true, Some(12))
    );
    // Without the limit this grid would have been used: its grid coordinates,
    // rha(x·10^9) − rha(anchor·10^9) with the last point as anchor, are within 2^30.
    let anchor = input.points[input.points.len() - 1];
    let q: Vec<f64> = input
        .points
        .iter()
        .flat_map(|p| {
            (0..3).map(move |c| (p[c] as f64 * 1e9).round() - (anchor[c] as f64 * 1e9).round())
        })
        .collect();
    assert!(q.iter().all(|x| x.abs() <= (1u32 << 30) as f64));
    assert!(q.iter().any(|x| x.abs() > (1u32 << 24) as f64));
    // 24 bits with the parallelogram predictor would exceed 2^24 too; delta does not.
    for predictor in [
        PredictorChoice::Auto,
        PredictorChoice::Delta,
        PredictorChoice::Parallelogram,
    ] {
        let o = MeshOptions {
            positions: GeometryCoding::Bits(24),
            predictor,
            ..Default::default()
        };
        let c = encode_mesh(&input, &o).unwrap();
        if let CodedPoints::Grid { residuals, .. } = &c.coord {
            assert!(
                residuals.iter().flatten().all(|r| r.abs() <= 1 << 24),
                "{predictor:?}"
            );
        }
        decode_mesh(&c).unwrap();
    }
}

#[test]
fn prefer_lossless_picks_the_cheaper_coding() {
    let mut input = cube_input();
    for p in input.points.iter_mut() {
        p[0] *= 0.5;
    }
    // The cube's coordinates have one decimal: lossless is as cheap as 12 bits.
    let o = MeshOptions {
        positions: GeometryCoding::PreferLossless {
            decimals: 1,
            bits: 12,
            max_growth: 0.1,
        },
        ..Default::default()
    };
    let c = encode_mesh(&input, &o).unwrap();
    assert_eq!(c.coord.step_field(), -1.0);
    // With 6 decimals of distinct values promised but only 2 position bits allowed, lossy wins.
    for (i, p) in input.points.iter_mut().enumerate() {
        p[1] = format!("0.{:06}", (i * i * 7919 + i * 104729 + 17) % 1000000)
            .parse()
            .unwrap();
    }
    let o = MeshOptions {
        positions: GeometryCoding::PreferLossless {
            decimals: 6,
            bits: 2,
            max_growth: 0.0,
        },
        ..Default::default()
    };
    let c = encode_mesh(&input, &o).unwrap();
    assert!(c.coord.step_field() > 0.0, "{:?}", c.coord);
}

#[test]
fn auto_bits_meets_the_tolerance_with_the_fewest_bits() {
    let input = two_quads_seam();
    for tol in [1.0, 0.1, 0.01, 0.001] {
        let o = MeshOptions {
            positions: GeometryCoding::AutoBits { tolerance: tol },
            ..Default::default()
        };
        let (_, rep) = encode_mesh_report(&input, &o).unwrap();
        assert!(rep.position_error <= tol);
        let k = rep.position_bits.unwrap();
        if k > 1 {
            let o = MeshOptions {
                positions: GeometryCoding::Bits(k - 1),
                ..Default::default()
            };
            let (_, r2) = encode_mesh_report(&input, &o).unwrap();
            assert!(
                r2.position_error > tol,
                "tol {tol}: {} bits would do",
                k - 1
            );
        }
    }
}

#[test]
fn refusals_carry_reasons() {
    let mut m = cube_input();
    m.coord_index[3] = 8;
    let e = encode_mesh(&m, &MeshOptions::default()).unwrap_err();
    assert_eq!(e.kind, RefusalKind::BadIndex);
    assert!(e.message.contains("coordIndex[3] = 8"), "{}", e.message);
    let m = MeshInput {
        points: vec![[0.0; 3]; 3],
        coord_index: vec![0, 0, 0, -1, 1, 2, -1],
        ..Default::default()
    };
    assert_eq!(
        encode_mesh(&m, &MeshOptions::default()).unwrap_err().kind,
        RefusalKind::NoValidFace
    );
    let mut m = two_quads_seam();
    m.tex_coord_index = vec![0, 1, 2, -1, 4, 5, 6, 7, -1];
    assert_eq!(
        encode_mesh(&m, &MeshOptions::default()).unwrap_err().kind,
        RefusalKind::IndexStructure
    );
    let mut m = two_quads_seam();
    m.tex_coord_index[0] = 8;
    assert_eq!(
        encode_mesh(&m, &MeshOptions::default()).unwrap_err().kind,
        RefusalKind::BadIndex
    );
    let mut m = two_quads_seam();
    m.tex_coords = None;
    assert_eq!(
        encode_mesh(&m, &MeshOptions::default()).unwrap_err().kind,
        RefusalKind::IndexStructure
    );
    let mut m = cube_input();
    m.points[2][1] = f32::NAN;
    assert_eq!(
        encode_mesh(&m, &MeshOptions::default()).unwrap_err().kind,
        RefusalKind::NonFinite
    );
    let mut m = cube_input();
    m.color = Some(Attribute {
        values: vec![[0.0; 3]; 5],
        index: vec![],
        per_vertex: false,
    });
    assert_eq!(
        encode_mesh(&m, &MeshOptions::default()).unwrap_err().kind,
        RefusalKind::TooFewValues
    );
}

#[test]
fn isolated_points_and_copies() {
    // A bow tie (two triangles sharing only vertex 0) plus an unreferenced point 5.
    let m = MeshInput {
        points: vec![
            [0., 0., 0.],
            [1., 0., 0.],
            [1., 1., 0.],
            [-1., 0., 0.],
            [-1., -1., 0.],
            [7., 7., 7.],
        ],
        coord_index: vec![0, 1, 2, -1, 0, 3, 4, -1],
        ..Default::default()
    };
    let o = MeshOptions {
        keep_isolated: true,
        ..Default::default()
    };
    let (c, rep) = encode_mesh_report(&m, &o).unwrap();
    assert_eq!(c.iso, 1);
    assert_eq!(rep.vertex_source.last(), Some(&5));
    assert_eq!(c.dup.len(), 2);
    let (copy, orig) = (c.dup[0] as usize, c.dup[1] as usize);
    assert_eq!(rep.vertex_source[copy], 0);
    assert_eq!(rep.vertex_source[orig], 0);
    let d = decode_mesh(&c).unwrap();
    assert_eq!(d.points.len(), 6);
    let raw = decode_mesh_with(&c, false).unwrap();
    assert_eq!(raw.points.len(), 7);
    let c2 = encode_mesh(&m, &MeshOptions::default()).unwrap();
    assert_eq!(c2.iso, 0);
    assert_eq!(decode_mesh(&c2).unwrap().points.len(), 5);
}

#[test]
fn high_degree_vertex_many_faces_on_one_edge_and_a_huge_polygon() {
    // A closed fan of 5000 triangles around vertex 0, 40 extra triangles on the edge 0–1
    // (a heavily non-manifold edge), and one polygon with 3000 corners.
    let k = 5000;
    let mut points = vec![[0.0f32, 0.0, 1.0]];
    let mut ci = Vec::new();
    for i in 0..k {
        let a = (i as f32) / k as f32 * std::f32::consts::TAU;
        points.push([a.cos(), a.sin(), 0.0]);
    }
    for i in 0..k {
        ci.extend_from_slice(&[0, 1 + i as i32, 1 + ((i + 1) % k) as i32, -1]);
    }
    for j in 0..40 {
        points.push([0.5, 0.5, j as f32]);
        ci.extend_from_slice(&[0, 1, points.len() as i32 - 1, -1]);
    }
    let base = points.len() as i32;
    for i in 0..3000 {
        let a = i as f32 / 3000.0 * std::f32::consts::TAU;
        points.push([a.cos() + 5.0, a.sin(), 0.0]);
    }
    ci.extend((0..3000).map(|i| base + i));
    let m = MeshInput {
        points,
        coord_index: ci,
        ..Default::default()
    };
    for pred in [PredictorChoice::Delta, PredictorChoice::Parallelogram] {
        let o = MeshOptions {
            predictor: pred,
            ..Default::default()
        };
        let (c, rep) = encode_mesh_report(&m, &o).unwrap();
        assert!(rep.stats.unpaired_nonmanifold > 0);
        let d = decode_mesh(&c).unwrap();
        assert_eq!(d.faces().len(), k + 40 + 1);
        assert!(d.faces().iter().any(|f| f.len() == 3000));
    }
}

#[test]
fn report_counts_labels() {
    // The 3×3 torus of §3.8d: 9 F4, one S, one M, one E; 9 vertices = R + L + 2E.
    let v = |i: i32, j: i32| 3 * i.rem_euclid(3) + j.rem_euclid(3);
    let mut ci = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            ci.extend_from_slice(&[v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1), -1]);
        }
    }
    let points = (0..9).map(|k| [k as f32, (k * k) as f32, 0.0]).collect();
    let (_, rep) = encode_mesh_report(
        &MeshInput {
            points,
            coord_index: ci,
            ..Default::default()
        },
        &MeshOptions::default(),
    )
    .unwrap();
    let c = rep.labels;
    assert_eq!((c.f, c.h, c.s, c.m, c.e), (9, 0, 1, 1, 1));
    assert_eq!(c.r + c.l + 2 * c.e, 9);
    assert_eq!(c.total(), 18 + 1);
}

/// §14.7: the cube of §9 in version 3. Its symbols are those of §4.7(a) and §6.8 (delta,
/// 1 bit); `data` is their range-coded bytes as base64.
#[test]
fn spec_14_7_cube_in_version_3() {
    let c = encode_mesh(&cube_input(), &opts(PredictorChoice::Delta, 1)).unwrap();
    let (node, data) = wrl_codec::mesh::v3::to_version_3(&c);
    assert_eq!(data, SPEC_14_7_DATA);
    let (residuals, anchor, _) = flat3(&node.coord);
    assert!(residuals.is_empty() && node.coord_index.is_empty());
    assert_eq!(anchor, [1.0, 0.0, 1.0]);
    let mut back = node.clone();
    wrl_codec::mesh::v3::from_version_3(&mut back, SPEC_14_7_DATA, true).unwrap();
    assert_eq!(
        back.coord_index,
        vec![2, 1, 1, 4, 1, 1, 4, 1, 4, 1, 4, 4, 4]
    );
    assert_eq!(decode_mesh(&back).unwrap(), decode_mesh(&c).unwrap());
}

const SPEC_14_7_DATA: &str = "7cJ8l/+Qo7Zs46KEgAA";
