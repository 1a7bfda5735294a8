//! The JavaScript decoders (decoders/) against the Rust decoder: vectors written here (every
//! coded node of the corpus under each option set of `wrlc encode`, the worked examples and
//! hand-made edge cases; see js_vectors/) are checked by `node decoders/test/vectors.js`, which
//! compares the decoded arrays value for value as f32 bit patterns and requires an error exactly
//! where the Rust decoder gives one.
//!
//! Without node or the corpus the test skips, except under CI, where both are failures.
//! `WRLC_JS_VECTORS_KEEP=DIR` writes the vectors to DIR and keeps them.
//!
//! Time, measured on the 2-core machine (other builds running): writing the vectors codes the
//! 117 corpus files six times, 243 s of CPU with every crate at opt-level 0, 50 s with the
//! crates that parse, code and decode (and serde_json) at opt-level 2 (32 s in release); node
//! then checks the ~25,000 vectors (120 MB) in about 30 s. The opt-level 2 override, in the
//! workspace Cargo.toml, makes the debug build of this test's dependencies cost 180 s of CPU
//! instead of 132 s: much less than it saves here, and the other corpus tests gain too. Running
//! a release example instead would mean a second build of the workspace in release.

use std::path::{Path, PathBuf};
use std::process::Command;

mod js_vectors;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `node`, or `None` (skip) when it is missing outside CI.
fn node() -> Option<PathBuf> {
    let ok = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some(PathBuf::from("node"));
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "node is missing (CI is set, so this fails)"
    );
    eprintln!("skipping: node is not installed");
    None
}

#[test]
fn javascript_decoders_give_the_rust_decoders_arrays() {
    let Some(node) = node() else { return };
    let runner = repo().join("decoders/test/vectors.js");
    assert!(runner.is_file(), "{} is missing", runner.display());
    let files = js_vectors::corpus();
    let keep = std::env::var_os("WRLC_JS_VECTORS_KEEP").map(PathBuf::from);
    let dir = keep.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("wrlc-js-vectors-{}", std::process::id()))
    });
    let started = std::time::Instant::now();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let written = js_vectors::write_all(&dir, &files, threads);
    eprintln!(
        "vectors written in {:.1} s:",
        started.elapsed().as_secs_f64()
    );
    for (path, counts) in &written {
        eprintln!(
            "  {}: {} ({})",
            path.file_name().unwrap().to_string_lossy(),
            counts.total(),
            counts.summary()
        );
        assert_eq!(
            counts.skipped,
            0,
            "{}: coded nodes that cannot be given to a browser's decoder",
            path.display()
        );
    }
    if !files.is_empty() {
        assert_eq!(written.len(), 2 + js_vectors::option_sets().len());
    }
    let started = std::time::Instant::now();
    let out = Command::new(node)
        .arg(&runner)
        .args(written.iter().map(|(p, _)| p))
        .current_dir(repo())
        .output()
        .expect("node runs");
    eprintln!(
        "node checked them in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the JavaScript decoders disagree with the Rust decoder (vectors kept in {}):\n{stdout}\n{stderr}", dir.display());
    eprintln!("{stdout}");
    if keep.is_none() {
        std::fs::remove_dir_all(&dir).ok();
    }
}
