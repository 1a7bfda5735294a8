//! Mesh coder benchmarks: encode and decode throughput, in triangles per second, on a
//! generated 1M-triangle bumpy sphere and on the corpus mesh `meshes/WAIST.wrl` (the corpus's
//! largest single mesh: 67,210 triangles).
//!
//! Groups `mesh_encode/*` and `mesh_decode/*` are format versions 1 and 2 (the streams as
//! arrays); `mesh_encode_v3/*` and `mesh_decode_v3/*` are format version 3
//! (docs/coded-format.md §14): encode is the mesh coder plus packing the streams into the
//! base64 `data` text, decode is unpacking `data` into the node plus the mesh decoder.
//!
//! Run: `cargo bench -p wrl-codec --bench mesh -- --warm-up-time 1 --measurement-time 5`
//!
//! Every benchmark codes the positions at 12 bits (the default); the `auto` predictor is the
//! default `MeshOptions`, which estimates both predictors (one pass) and keeps the cheaper one. Without
//! the corpus the WAIST benchmarks are skipped quietly. Results: docs/codec-benchmarks.md.

use std::hint::black_box;

use criterion::BatchSize;
use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};
use wrl_codec::mesh::{
    decode_mesh, encode_mesh, v3, GeometryCoding, MeshInput, MeshOptions, PredictorChoice,
};

#[path = "support/inputs.rs"]
mod inputs;

use inputs::{sphere_1m, triangles, waist};

// ---- benchmarks -------------------------------------------------------------------------------

fn options(pred: PredictorChoice) -> MeshOptions {
    MeshOptions {
        positions: GeometryCoding::Bits(12),
        predictor: pred,
        ..MeshOptions::default()
    }
}

const PREDICTORS: [(&str, PredictorChoice); 3] = [
    ("delta", PredictorChoice::Delta),
    ("parallelogram", PredictorChoice::Parallelogram),
    ("auto", PredictorChoice::Auto),
];

fn bench_input(c: &mut Criterion, name: &str, input: &MeshInput) {
    let tris = triangles(&input.coord_index);
    let mut enc = c.benchmark_group(format!("mesh_encode/{name}"));
    enc.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .throughput(Throughput::Elements(tris));
    for (pname, pred) in PREDICTORS {
        let o = options(pred);
        enc.bench_with_input(BenchmarkId::from_parameter(pname), input, |b, input| {
            b.iter_with_large_drop(|| encode_mesh(black_box(input), &o).unwrap())
        });
    }
    enc.finish();

    let mut dec = c.benchmark_group(format!("mesh_decode/{name}"));
    dec.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .throughput(Throughput::Elements(tris));
    for (pname, pred) in PREDICTORS {
        let coded = encode_mesh(input, &options(pred)).unwrap();
        let d = decode_mesh(&coded).unwrap();
        assert_eq!(
            triangles(&d.coord_index),
            tris,
            "{name}/{pname}: the decoded mesh lost triangles"
        );
        dec.bench_with_input(BenchmarkId::from_parameter(pname), &coded, |b, coded| {
            b.iter_with_large_drop(|| decode_mesh(black_box(coded)).unwrap())
        });
    }
    dec.finish();

    let mut enc = c.benchmark_group(format!("mesh_encode_v3/{name}"));
    enc.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .throughput(Throughput::Elements(tris));
    for (pname, pred) in PREDICTORS {
        let o = options(pred);
        enc.bench_with_input(BenchmarkId::from_parameter(pname), input, |b, input| {
            b.iter_with_large_drop(|| v3::to_version_3(&encode_mesh(black_box(input), &o).unwrap()))
        });
    }
    enc.finish();

    let mut dec = c.benchmark_group(format!("mesh_decode_v3/{name}"));
    dec.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .throughput(Throughput::Elements(tris));
    for (pname, pred) in PREDICTORS {
        let coded = encode_mesh(input, &options(pred)).unwrap();
        // The node as a reader has it: version 3, its streams only in `data`.
        let (node, data) = v3::to_version_3(&coded);
        let mut filled = node.clone();
        v3::from_version_3(&mut filled, &data, true).unwrap();
        filled.version = coded.version;
        assert!(filled == coded, "{name}/{pname}: version 3 lost symbols");
        dec.bench_with_input(BenchmarkId::from_parameter(pname), &data, |b, data| {
            b.iter_batched(
                || node.clone(),
                |mut c| {
                    v3::from_version_3(&mut c, black_box(data), true).unwrap();
                    decode_mesh(&c).unwrap()
                },
                BatchSize::LargeInput,
            )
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
