//! Rough timings, not a benchmark suite: code actions at random line starts of a scene file,
//! through the same `Document` and `code_actions` the server uses (with edits deferred, as
//! for a client that resolves actions).
//!
//! cargo run --release -p wrl-lsp --example action_latency -- SCENE.wrl [REQUESTS]

use std::time::Instant;

use wrl_lsp::code_actions::code_actions;
use wrl_lsp::lines::{Encoding, LinePos};
use wrl_lsp::{Change, Document};
use wrl_scene::encode::EncodeOptions;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("a scene file");
    let requests: usize = args
        .next()
        .map_or(100, |n| n.parse().expect("a number of requests"));
    let text = String::from_utf8_lossy(&std::fs::read(&path).expect("readable")).into_owned();
    let doc = Document::new(&text, 1);
    let _ = doc.diagnostics();
    let starts: Vec<u32> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i as u32 + 1))
        .collect();
    let options = EncodeOptions::default();
    // The first request of a version measures the scene's extent (for the quantization step).
    let t = Instant::now();
    let _ = code_actions(&doc, (0, 0), &options, true);
    println!(
        "first request of the version, at the top: {:.2} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    let mut seed = 0x9e3779b97f4a7c15u64;
    let mut times = Vec::with_capacity(requests);
    let mut actions = 0;
    let mut slowest = (0.0, 0);
    for _ in 0..requests {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let at = starts[(seed % starts.len() as u64) as usize];
        let t = Instant::now();
        actions += code_actions(&doc, (at, at), &options, true).len();
        let ms = t.elapsed().as_secs_f64() * 1e3;
        if ms > slowest.0 {
            slowest = (
                ms,
                doc.lines().position(at as usize, Encoding::Utf16).line + 1,
            );
        }
        times.push(ms);
    }
    times.sort_by(f64::total_cmp);
    let q = |v: &[f64], f: f64| v[((v.len() - 1) as f64 * f) as usize];
    println!(
        "{path}: {requests} code action requests at random line starts: p50 {:.2} ms, p95 {:.2} ms, max {:.2} ms at line {} ({actions} actions)",
        q(&times, 0.5),
        q(&times, 0.95),
        q(&times, 1.0),
        slowest.1
    );
    // As an editor asks: a keystroke, then the code actions at the cursor, of the new version.
    let mut doc = doc;
    let mut after_edit = Vec::new();
    for v in 0..requests.min(100) {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let line = (seed % starts.len() as u64) as u32;
        let p = LinePos { line, col: 0 };
        let change = Change {
            range: Some((p, p)),
            text: " ".into(),
        };
        doc = doc.apply(&[change], v as i32 + 2, Encoding::Utf16);
        let _ = doc.diagnostics();
        let at = doc.lines().offset(p, Encoding::Utf16) as u32;
        let t = Instant::now();
        let _ = code_actions(&doc, (at, at), &options, true);
        after_edit.push(t.elapsed().as_secs_f64() * 1e3);
    }
    after_edit.sort_by(f64::total_cmp);
    println!(
        "{} edits, each followed by the code actions at it: p50 {:.2} ms, p95 {:.2} ms, max {:.2} ms",
        after_edit.len(),
        q(&after_edit, 0.5),
        q(&after_edit, 0.95),
        q(&after_edit, 1.0)
    );
}
