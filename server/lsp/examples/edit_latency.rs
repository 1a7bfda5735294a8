//! Rough timings, not a benchmark suite: open (parse + check) and one-character edits
//! (reparse + check) on a scene file, through the same `Document` the server uses.
//!
//! cargo run --release -p wrl-lsp --example edit_latency -- SCENE.wrl [EDITS] [LINE]
//!
//! Edits go to random line starts, or all to the start of LINE when given. With
//! `EDIT_PAUSE_MS` set, each edit comes that long after the last (the cost of cold caches,
//! without the protocol's threads).

use std::time::Instant;

use wrl_lsp::lines::{Encoding, LinePos};
use wrl_lsp::{Change, Document};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("a scene file");
    let edits: usize = args
        .next()
        .map_or(200, |n| n.parse().expect("a number of edits"));
    let at: Option<u32> = args.next().map(|l| l.parse().expect("a line"));
    let text = String::from_utf8_lossy(&std::fs::read(&path).expect("readable")).into_owned();
    let t = Instant::now();
    let mut doc = Document::new(&text, 1);
    let n = doc.diagnostics().len();
    println!(
        "{path}: {} bytes, open to diagnostics {:.1} ms ({n} diagnostics)",
        text.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    let lines = doc.lines().line_count() as u64;
    let mut seed = 0x9e3779b97f4a7c15u64;
    let mut times = Vec::with_capacity(edits);
    let mut reparse = Vec::with_capacity(edits);
    let mut by_outcome = std::collections::BTreeMap::new();
    let mut retired: Option<Document> = None;
    let pause_ms: Option<u64> = std::env::var("EDIT_PAUSE_MS")
        .ok()
        .map(|ms| ms.parse().expect("a number of milliseconds"));
    for v in 0..edits {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let line = at.map_or((seed % lines) as u32, |l| l.min(lines as u32 - 1));
        let p = LinePos { line, col: 0 };
        if let Some(ms) = pause_ms {
            std::thread::sleep(std::time::Duration::from_millis(ms));
        }
        let t = Instant::now();
        // As the server does: the version before last gives its text buffer to the next one.
        let spare = retired.take().and_then(Document::into_spare);
        let next = doc.apply_reusing(
            &[Change {
                range: Some((p, p)),
                text: " ".into(),
            }],
            v as i32 + 2,
            Encoding::Utf16,
            spare,
        );
        let r = t.elapsed().as_secs_f64() * 1e3;
        reparse.push(r);
        by_outcome
            .entry(format!("{:?}", next.last_outcome()))
            .or_insert_with(Vec::new)
            .push(r);
        let _ = next.diagnostics();
        times.push(t.elapsed().as_secs_f64() * 1e3);
        retired = Some(std::mem::replace(&mut doc, next));
    }
    times.sort_by(|a, b| a.total_cmp(b));
    reparse.sort_by(|a, b| a.total_cmp(b));
    let q = |v: &[f64], f: f64| v[((v.len() - 1) as f64 * f) as usize];
    println!(
        "{edits} one-character edits to diagnostics: p50 {:.2} ms, p95 {:.2} ms",
        q(&times, 0.5),
        q(&times, 0.95)
    );
    println!(
        "  of which text + reparse: p50 {:.2} ms, p95 {:.2} ms",
        q(&reparse, 0.5),
        q(&reparse, 0.95)
    );
    for (outcome, mut t) in by_outcome {
        t.sort_by(|a, b| a.total_cmp(b));
        println!(
            "    {outcome}: {} edits, text + reparse p50 {:.2} ms, max {:.2} ms",
            t.len(),
            q(&t, 0.5),
            t[t.len() - 1]
        );
    }
}
