//! Parser benchmarks: full parse of a generated 50 MB IndexedFaceSet scene and of the three
//! largest corpus files, and incremental reparse after one-character edits.
//!
//! Run: `cargo bench -p wrl-syntax --bench parse -- --warm-up-time 1 --measurement-time 3`

mod support;

use std::hint::black_box;
use std::sync::{Arc, OnceLock};

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use wrl_syntax::{parse, reparse, Edit, ReparseOutcome, Tree};

fn ifs_text() -> &'static Arc<[u8]> {
    static TEXT: OnceLock<Arc<[u8]>> = OnceLock::new();
    TEXT.get_or_init(|| support::ifs_scene().into())
}

fn ifs_tree() -> &'static Tree {
    static TREE: OnceLock<Tree> = OnceLock::new();
    TREE.get_or_init(|| parse(ifs_text().clone()))
}

fn full_parse(c: &mut Criterion) {
    let text = ifs_text();
    let mut group = c.benchmark_group("parse_full");
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.bench_function("ifs_scene_50MB", |b| b.iter_with_large_drop(|| parse(black_box(text.clone()))));

    // The corpus is optional: without it these are skipped quietly.
    for (name, bytes) in support::largest_corpus_files(3) {
        let text: Arc<[u8]> = bytes.into();
        group.throughput(Throughput::Bytes(text.len() as u64));
        group.bench_function(format!("corpus/{name}"), |b| b.iter_with_large_drop(|| parse(black_box(text.clone()))));
    }
    group.finish();
}

/// Builds the edit and the new text (outside any timed code) and checks once that the
/// reparse takes the expected path and agrees with a full parse.
fn prepare(old: &Tree, edit: support::OneChar, expected: ReparseOutcome) -> (Edit, Arc<[u8]>) {
    let (edit, new_text) = Edit::apply(old.text(), edit.at, edit.at + 1, edit.with);
    let new_text: Arc<[u8]> = new_text.into();
    let (tree, outcome) = reparse(old, &edit, new_text.clone());
    assert_eq!(outcome, expected, "unexpected reparse path for {edit:?}");
    assert!(tree.green() == parse(new_text.clone()).green(), "reparse differs from a full parse for {edit:?}");
    (edit, new_text)
}

fn incremental(c: &mut Criterion) {
    let old = ifs_tree();
    let text = old.text();
    let mut group = c.benchmark_group("reparse_50MB");

    let (edit, new_text) = prepare(old, support::digit_in_big_array(text), ReparseOutcome::ArrayWords);
    group.bench_function("digit_in_big_number_array", |b| {
        b.iter(|| reparse(black_box(old), black_box(&edit), new_text.clone()))
    });

    let (edit, new_text) =
        prepare(old, support::digit_in_material(text), ReparseOutcome::Region(wrl_syntax::NodeKind::Body));
    group.bench_function("digit_in_material_diffuseColor", |b| {
        b.iter(|| reparse(black_box(old), black_box(&edit), new_text.clone()))
    });

    // The fallback is a full parse of 50 MB: few, long samples.
    let (edit, new_text) = prepare(old, support::brace_of_material(text), ReparseOutcome::Full);
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    group.throughput(Throughput::Bytes(new_text.len() as u64));
    group.bench_function("delete_brace_full_fallback", |b| {
        b.iter_with_large_drop(|| reparse(black_box(old), black_box(&edit), new_text.clone()))
    });
    group.finish();
}

criterion_group!(benches, full_parse, incremental);
criterion_main!(benches);
