//! Peak heap use of a full parse, as a multiple of the file size, measured by a counting
//! global allocator. Parses the generated 50 MB IndexedFaceSet scene and the largest corpus
//! file (when the corpus is there).
//!
//! Run: `cargo run --release -p wrl-syntax --example peak_memory`

#[path = "../benches/support/mod.rs"]
mod support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::Instant;

/// Counts live heap bytes and their high-water mark.
struct Counting;

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(n: usize) {
    let now = CURRENT.fetch_add(n, Relaxed) + n;
    PEAK.fetch_max(now, Relaxed);
}

fn shrank(n: usize) {
    CURRENT.fetch_sub(n, Relaxed);
}

// The one unsafe code of this crate (Cargo.toml denies it elsewhere): a global allocator is an
// unsafe trait. It forwards realloc to the system's, so a buffer that grows in place counts
// only its growth, as it costs.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        System.dealloc(p, layout);
        shrank(layout.size());
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let q = System.realloc(p, layout, new_size);
        if !q.is_null() {
            if new_size >= layout.size() {
                grew(new_size - layout.size());
            } else {
                shrank(layout.size() - new_size);
            }
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn mb(n: usize) -> String {
    format!("{:.1} MB", n as f64 / 1e6)
}

/// Peak heap during a parse, text included, as a multiple of the file size.
fn peak_ratio(bytes: Vec<u8>) -> f64 {
    let len = bytes.len();
    let before = CURRENT.load(Relaxed); // includes the text, which the tree takes over
    PEAK.store(before, Relaxed);
    let tree = wrl_syntax::parse(bytes);
    let ratio = (PEAK.load(Relaxed) - before + len) as f64 / len as f64;
    drop(tree);
    ratio
}

fn measure(name: &str, bytes: Vec<u8>) {
    let len = bytes.len();
    let before = CURRENT.load(Relaxed); // includes the text, which the tree takes over
    PEAK.store(before, Relaxed);
    let started = Instant::now();
    let tree = wrl_syntax::parse(bytes);
    let elapsed = started.elapsed();
    let peak = PEAK.load(Relaxed);
    let after = CURRENT.load(Relaxed);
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
