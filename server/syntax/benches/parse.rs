//! Parser benchmarks: full parse of a generated 50 MB IndexedFaceSet scene and of the three
//! largest corpus files, and incremental reparse after one-character edits.
//!
//! Run: `cargo bench -p wrl-syntax --bench parse -- --warm-up-time 1 --measurement-time 3`

mod support;

use std::hint::black_box;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use wrl_syntax::{parse, reparse, reparse_buffer, Edit, ReparseOutcome, TextBuffer, Tree};

fn ifs_text() -> &'static Vec<u8> {
    static TEXT: OnceLock<Vec<u8>> = OnceLock::new();
    TEXT.get_or_init(support::ifs_scene)
}

/// Times `parse` alone: the copy of the text it takes over, and dropping the tree, are not
/// timed.
fn time_parses(text: &[u8], iters: u64) -> Duration {
    let mut total = Duration::ZERO;
    for _ in 0..iters {
        let owned = text.to_vec();
        let t = Instant::now();
        let tree = parse(black_box(owned));
        total += t.elapsed();
        drop(tree);
    }
    total
}

/// Times `reparse` alone: the new text goes in by value and is taken back out of the new tree
/// for the next iteration, so no copy is made; dropping the tree is not timed.
fn time_reparses(
    old: &Tree,
    edit: &Edit,
    new_text: &mut Option<TextBuffer>,
    iters: u64,
) -> Duration {
    let mut total = Duration::ZERO;
    for _ in 0..iters {
        let text = new_text.take().expect("the text came back");
        let t = Instant::now();
        let (tree, _) = reparse_buffer(black_box(old), black_box(edit), text);
        total += t.elapsed();
        *new_text = tree.into_text_buffer();
    }
    total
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
    group.bench_function("ifs_scene_50MB", |b| {
        b.iter_custom(|iters| time_parses(text, iters))
    });

    // The corpus is optional: without it these are skipped quietly.
    for (name, bytes) in support::largest_corpus_files(3) {
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_function(format!("corpus/{name}"), |b| {
            b.iter_custom(|iters| time_parses(&bytes, iters))
        });
    }
    group.finish();
}

/// Builds the edit and the new text (outside any timed code) and checks once that the
/// reparse takes the expected path and agrees with a full parse.
fn prepare(
    old: &Tree,
    edit: support::OneChar,
    expected: ReparseOutcome,
) -> (Edit, Option<TextBuffer>) {
    let (edit, new_text) = Edit::apply(old.text(), edit.at, edit.at + 1, edit.with);
    let (tree, outcome) = reparse(old, &edit, new_text.clone());
    assert_eq!(outcome, expected, "unexpected reparse path for {edit:?}");
    assert!(
        tree.green() == parse(new_text.clone()).green(),
        "reparse differs from a full parse for {edit:?}"
    );
    (edit, Some(new_text.into()))
}

fn incremental(c: &mut Criterion) {
    let old = ifs_tree();
    let text = old.text();
    let mut group = c.benchmark_group("reparse_50MB");

    let (edit, mut new_text) = prepare(
        old,
        support::digit_in_big_array(text),
        ReparseOutcome::ArrayWords,
    );
    group.bench_function("digit_in_big_number_array", |b| {
        b.iter_custom(|iters| time_reparses(old, &edit, &mut new_text, iters))
    });

    let (edit, mut new_text) = prepare(
        old,
        support::digit_in_material(text),
        ReparseOutcome::Region(wrl_syntax::NodeKind::Body),
    );
    group.bench_function("digit_in_material_diffuseColor", |b| {
        b.iter_custom(|iters| time_reparses(old, &edit, &mut new_text, iters))
    });

    // The fallback is a full parse of 50 MB: few, long samples.
    let (edit, mut new_text) = prepare(old, support::brace_of_material(text), ReparseOutcome::Full);
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    group.throughput(Throughput::Bytes(
        new_text.as_ref().map_or(0, TextBuffer::len) as u64,
    ));
    group.bench_function("delete_brace_full_fallback", |b| {
        b.iter_custom(|iters| time_reparses(old, &edit, &mut new_text, iters))
    });
    group.finish();
}

criterion_group!(benches, full_parse, incremental);
criterion_main!(benches);
