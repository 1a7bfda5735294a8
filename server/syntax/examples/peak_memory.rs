//! Peak heap use of a full parse, as a multiple of the file size, measured by a counting
//! global allocator (peak_alloc). Parses the generated 50 MB IndexedFaceSet scene and the largest corpus
//! file (when the corpus is there).
//!
//! Run: `cargo run --release -p wrl-syntax --example peak_memory`

#[path = "../benches/support/mod.rs"]
mod support;

use std::time::Instant;

use peak_alloc::PeakAlloc;

/// Counts live heap bytes and their high-water mark (the crate keeps the allocator's unsafe
/// code out of this workspace, which forbids it).
#[global_allocator]
static ALLOCATOR: PeakAlloc = PeakAlloc;

fn mb(n: usize) -> String {
    format!("{:.1} MB", n as f64 / 1e6)
}

/// Peak heap during a parse, text included, as a multiple of the file size.
fn peak_ratio(bytes: Vec<u8>) -> f64 {
    let len = bytes.len();
    let before = ALLOCATOR.current_usage(); // includes the text, which the tree takes over
    ALLOCATOR.reset_peak_usage();
    let tree = wrl_syntax::parse(bytes);
    let ratio = (ALLOCATOR.peak_usage() - before + len) as f64 / len as f64;
    drop(tree);
    ratio
}

fn measure(name: &str, bytes: Vec<u8>) {
    let len = bytes.len();
    let before = ALLOCATOR.current_usage(); // includes the text, which the tree takes over
    ALLOCATOR.reset_peak_usage();
    let started = Instant::now();
    let tree = wrl_syntax::parse(bytes);
    let elapsed = started.elapsed();
    let peak = ALLOCATOR.peak_usage();
    let after = ALLOCATOR.current_usage();
    let during = peak - before;
    let retained = after - before;
    println!(
        "{name}: {} ({} bytes), {} errors, parsed in {:.3} s",
        mb(len),
        len,
        tree.errors().len(),
        elapsed.as_secs_f64()
    );
    println!(
        "  peak heap above the text while parsing: {} = {:.2}x the file size",
        mb(during),
        during as f64 / len as f64
    );
    println!(
        "  peak heap including the text:           {} = {:.2}x the file size",
        mb(during + len),
        (during + len) as f64 / len as f64
    );
    println!(
        "  tree retained after the parse:          {} = {:.2}x the file size",
        mb(retained),
        retained as f64 / len as f64
    );
    drop(tree);
}

fn main() {
    measure(
        "generated IFS scene (wrl_scenegen::ifs_scene(50_000_000, 1))",
        support::ifs_scene(),
    );
    match support::largest_corpus_files(1).pop() {
        Some((name, bytes)) => measure(&format!("largest corpus file {name}"), bytes),
        None => println!("corpus missing: skipped the corpus file"),
    }
    if let Some(path) = std::env::args().nth(1) {
        let bytes = std::fs::read(&path).expect("a readable file");
        measure(&path, bytes);
        return;
    }
    let mut worst: Option<(f64, String)> = None;
    let files = support::largest_corpus_files(30);
    for (name, bytes) in files.iter().cloned() {
        let r = peak_ratio(bytes);
        if worst.as_ref().is_none_or(|w| r > w.0) {
            worst = Some((r, name));
        }
    }
    if let Some((r, name)) = worst {
        println!("worst of the {} largest corpus files: {name}, peak {r:.2}x the file size (text included)", files.len());
    }
}
