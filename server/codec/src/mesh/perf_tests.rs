//! Rough throughput check on a generated 1M-triangle mesh (ignored by default; run with
//! `cargo test --release -p wrl-codec --lib perf_tests -- --ignored --nocapture`). A unit test
//! module because the stage timings call the crate's private algorithms.

use super::*;
use std::time::Instant;

/// A bumpy w×h grid of quads split into triangles: 2·w·h triangles.
pub fn bumpy_grid(w: usize, h: usize) -> MeshInput {
    let mut points = Vec::with_capacity((w + 1) * (h + 1));
    for j in 0..=h {
        for i in 0..=w {
            let (x, y) = (i as f32 / w as f32, j as f32 / h as f32);
            points.push([x, y, 0.05 * (x * 40.0).sin() * (y * 30.0).cos()]);
        }
    }
    let v = |i: usize, j: usize| (i + (w + 1) * j) as i32;
    let mut ci = Vec::with_capacity(w * h * 8);
    for j in 0..h {
        for i in 0..w {
            ci.extend_from_slice(&[
                v(i, j),
                v(i + 1, j),
                v(i + 1, j + 1),
                -1,
                v(i, j),
                v(i + 1, j + 1),
                v(i, j + 1),
                -1,
            ]);
        }
    }
    MeshInput {
        points,
        coord_index: ci,
        ..Default::default()
    }
}

#[test]
#[ignore]
fn throughput_1m_triangles() {
    let input = bumpy_grid(1000, 500);
    let tris = 1_000_000f64;
    for pred in [
        PredictorChoice::Delta,
        PredictorChoice::Parallelogram,
        PredictorChoice::Auto,
    ] {
        let o = MeshOptions {
            predictor: pred,
            positions: GeometryCoding::Bits(12),
            ..Default::default()
        };
        let t = Instant::now();
        let c = encode_mesh(&input, &o).unwrap();
        let te = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let d = decode_mesh(&c).unwrap();
        let td = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let conn = decode_connectivity(&c.coord_index).unwrap();
        let tc = t.elapsed().as_secs_f64();
        assert_eq!(d.points.len(), input.points.len());
        assert_eq!(conn.num_faces(), 1_000_000);
        eprintln!(
            "{pred:?}: encode {:.2} Mtri/s, decode {:.2} Mtri/s, connectivity-only decode {:.2} Mtri/s",
            tris / te / 1e6,
            tris / td / 1e6,
            tris / tc / 1e6
        );
    }
}

#[test]
#[ignore]
fn encoder_stages() {
    let input = bumpy_grid(1000, 500);
    let t = Instant::now();
    let p = prepare::prepare_with(input.points.len(), &input.coord_index, false, true).unwrap();
    eprintln!("prepare {:.3}s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let ff = facefixer_encode::encode(&p).unwrap();
    eprintln!("facefixer {:.3}s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let s = ff.stream.clone();
    let conn = decode_connectivity(&s).unwrap();
    eprintln!("decode {:.3}s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let (_n, derived) = numbering::number(&p, &ff, true).unwrap();
    eprintln!("numbering {:.3}s", t.elapsed().as_secs_f64());
    assert_eq!(derived, conn);
    let t = Instant::now();
    let _e = edges::OutEdges::build(&conn);
    eprintln!("out-edge table {:.3}s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let adj = rings::Adjacency::build(&conn, true).unwrap();
    eprintln!("adjacency {:.3}s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let tw = adj.twins();
    let _r = rings::rings(&adj, &tw).unwrap();
    eprintln!("twins+rings {:.3}s", t.elapsed().as_secs_f64());
}

#[test]
#[ignore]
fn encode_only() {
    let input = bumpy_grid(1000, 500);
    if std::env::var("WRL_SKIP").is_ok() {
        return;
    }
    let pred = match std::env::var("WRL_PRED").as_deref() {
        Ok("delta") => PredictorChoice::Delta,
        Ok("par") => PredictorChoice::Parallelogram,
        _ => PredictorChoice::Auto,
    };
    let o = MeshOptions {
        predictor: pred,
        ..Default::default()
    };
    let c = encode_mesh(&input, &o).unwrap();
    if std::env::var("WRL_DECODE").is_ok() {
        for _ in 0..3 {
            decode_mesh(&c).unwrap();
        }
    }
}
