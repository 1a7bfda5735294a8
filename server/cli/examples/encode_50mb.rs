//! Where the time of `wrlc encode` goes on a big file: the same steps as `wrlc encode IN -o
//! OUT` (parse, syntax check, code, apply the edits, the gzip guard and the size summary),
//! timed one by one, without writing anything.
//!
//! Run (after `target/release/wrl-scenegen --ifs 50000000 /tmp/scene50.wrl`):
//! `cargo run --release -p wrlc --example encode_50mb -- /tmp/scene50.wrl`
//!
//! Results: docs/codec-benchmarks.md.

use std::time::Instant;

use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::gzip::gzip_size;

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "/tmp/scene50.wrl".into());
    let total = Instant::now();
    let t = Instant::now();
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    println!(
        "read        {:7.3} s  ({} bytes)",
        t.elapsed().as_secs_f64(),
        bytes.len()
    );

    let t = Instant::now();
    let tree = wrl_syntax::parse(bytes);
    println!("parse       {:7.3} s", t.elapsed().as_secs_f64());

    let t = Instant::now();
    let syntax = wrl_scene::check(&tree)
        .into_iter()
        .filter(|d| d.code == "syntax")
        .count();
    println!(
        "check       {:7.3} s  ({syntax} syntax errors)",
        t.elapsed().as_secs_f64()
    );

    let t = Instant::now();
    let options = EncodeOptions {
        tex_bits: Some(10),
        ..EncodeOptions::default()
    };
    let encoded = encode_tree(&tree, &options);
    let coded_nodes = encoded.nodes.iter().filter(|n| n.result.is_ok()).count();
    println!(
        "encode_tree {:7.3} s  ({coded_nodes} of {} nodes coded)",
        t.elapsed().as_secs_f64(),
        encoded.nodes.len()
    );

    let t = Instant::now();
    let coded = apply_edits(tree.text(), &encoded.edits);
    println!(
        "apply_edits {:7.3} s  ({} bytes)",
        t.elapsed().as_secs_f64(),
        coded.len()
    );
    let work = total.elapsed().as_secs_f64();

    for level in [9, 6, 1] {
        let t = Instant::now();
        let a = gzip_size(tree.text(), level);
        let ta = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let b = gzip_size(&coded, level);
        let tb = t.elapsed().as_secs_f64();
        println!(
            "gzip -{level} (flate2): original {ta:6.3} s ({a} bytes), coded {tb:6.3} s ({b} bytes)"
        );
    }
    println!("everything but gzip: {work:.3} s");
}
