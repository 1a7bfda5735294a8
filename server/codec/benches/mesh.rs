//! Mesh coder benchmarks: encode and decode throughput, in triangles per second, on a
//! generated 1M-triangle bumpy sphere and on the corpus mesh `meshes/WAIST.wrl`.
//!
//! Run: `cargo bench -p wrl-codec --bench mesh -- --warm-up-time 1 --measurement-time 5`
//!
//! Every benchmark codes the positions at 12 bits (the default); the `auto` predictor is the
//! default `MeshOptions`, which computes both residual sets and keeps the cheaper one. Without
//! the corpus the WAIST benchmarks are skipped quietly. Results: docs/codec-benchmarks.md.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput};
use wrl_codec::mesh::{decode_mesh, encode_mesh, GeometryCoding, MeshInput, MeshOptions, PredictorChoice};

// ---- inputs (the same code is in examples/mesh_sizes.rs) ----------------------------------------

/// The generated sphere: 501 rings by 1000 segments, all triangles: 2·1000·500 = 1,000,000
/// triangles on 502,502 points (the seam and the poles repeat their points, as the scene
/// generator writes them). Radius and bumps as the Ball of `ifs_scene`; coordinates rounded to
/// the 4 decimals the scene writer prints.
fn sphere_1m() -> MeshInput {
    let mut rng = wrl_scenegen::Rng::new(1);
    let m = wrl_scenegen::bumpy_sphere(&mut rng, 501, 1000, 4.0, 0.3, 1.0);
    let points = m.points.iter().map(|p| p.map(|x| ((x * 1e4).round() / 1e4) as f32)).collect();
    let mut coord_index = Vec::with_capacity(m.faces.len() * 4);
    for f in &m.faces {
        coord_index.extend(f.iter().map(|&v| v as i32));
        coord_index.push(-1);
    }
    MeshInput { points, coord_index, ..Default::default() }
}

/// The numbers of the bracketed array after the first `keyword` (followed by whitespace and
/// `[`) at or after `from`, commas counting as white space, and the offset after its `]`.
fn number_array(text: &[u8], keyword: &[u8], from: usize) -> Option<(Vec<f64>, usize)> {
    let mut at = from;
    let open = loop {
        let k = at + text[at..].windows(keyword.len()).position(|w| w == keyword)?;
        let mut j = k + keyword.len();
        while j < text.len() && text[j].is_ascii_whitespace() {
            j += 1;
        }
        if j > k + keyword.len() && text.get(j) == Some(&b'[') {
            break j + 1;
        }
        at = k + 1;
    };
    let close = open + text[open..].iter().position(|&b| b == b']')?;
    let body = std::str::from_utf8(&text[open..close]).ok()?;
    let nums = body.split(|c: char| c.is_ascii_whitespace() || c == ',').filter(|s| !s.is_empty()).map(|s| s.parse().ok()).collect::<Option<Vec<f64>>>()?;
    Some((nums, close + 1))
}

/// `meshes/WAIST.wrl` (one IndexedFaceSet), read with a tiny ad-hoc reader: the first
/// `point [ … ]` and the `coordIndex [ … ]` after it. Returns the arrays and the original
/// text of the two arrays (for a plain-text gzip baseline).
fn waist() -> Option<(MeshInput, Vec<u8>)> {
    let path = wrl_corpus::corpus_dir()?.join("meshes/WAIST.wrl");
    let text = wrl_corpus::read_maybe_gzip(&path).ok()?;
    let (p, after) = number_array(&text, b"point", 0)?;
    let (ci, _) = number_array(&text, b"coordIndex", after)?;
    let points = p.chunks_exact(3).map(|c| [c[0] as f32, c[1] as f32, c[2] as f32]).collect();
    let coord_index = ci.iter().map(|&v| v as i32).collect();
    Some((MeshInput { points, coord_index, ..Default::default() }, text))
}

/// Σ (degree − 2) over the faces: the triangle count of a triangulation.
fn triangles(coord_index: &[i32]) -> u64 {
    coord_index.split(|&v| v == -1).filter(|f| f.len() >= 3).map(|f| f.len() as u64 - 2).sum()
}

// ---- benchmarks -------------------------------------------------------------------------------

fn options(pred: PredictorChoice) -> MeshOptions {
    MeshOptions { positions: GeometryCoding::Bits(12), predictor: pred, ..MeshOptions::default() }
}

const PREDICTORS: [(&str, PredictorChoice); 3] =
    [("delta", PredictorChoice::Delta), ("parallelogram", PredictorChoice::Parallelogram), ("auto", PredictorChoice::Auto)];

fn bench_input(c: &mut Criterion, name: &str, input: &MeshInput) {
    let tris = triangles(&input.coord_index);
    let mut enc = c.benchmark_group(format!("mesh_encode/{name}"));
    enc.sample_size(10).sampling_mode(SamplingMode::Flat).throughput(Throughput::Elements(tris));
    for (pname, pred) in PREDICTORS {
        let o = options(pred);
        enc.bench_with_input(BenchmarkId::from_parameter(pname), input, |b, input| {
            b.iter_with_large_drop(|| encode_mesh(black_box(input), &o).unwrap())
        });
    }
    enc.finish();

    let mut dec = c.benchmark_group(format!("mesh_decode/{name}"));
    dec.sample_size(10).sampling_mode(SamplingMode::Flat).throughput(Throughput::Elements(tris));
    for (pname, pred) in PREDICTORS {
        let coded = encode_mesh(input, &options(pred)).unwrap();
        let d = decode_mesh(&coded).unwrap();
        assert_eq!(triangles(&d.coord_index), tris, "{name}/{pname}: the decoded mesh lost triangles");
        dec.bench_with_input(BenchmarkId::from_parameter(pname), &coded, |b, coded| {
            b.iter_with_large_drop(|| decode_mesh(black_box(coded)).unwrap())
        });
    }
    dec.finish();
}

fn sphere(c: &mut Criterion) {
    let input = sphere_1m();
    assert_eq!(triangles(&input.coord_index), 1_000_000);
    bench_input(c, "sphere_1M", &input);
}

fn corpus_waist(c: &mut Criterion) {
    if let Some((input, _)) = waist() {
        bench_input(c, "WAIST", &input);
    }
}

criterion_group!(benches, sphere, corpus_waist);
criterion_main!(benches);
