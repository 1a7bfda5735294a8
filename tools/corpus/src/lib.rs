//! The shared corpus for tests and benchmarks: where it is, and its files decompressed (gzip
//! is recognised by its magic bytes). Tests must not pass silently without it: with `CI` set,
//! a missing corpus panics; elsewhere the caller skips.

pub mod geometry;

use std::io::Read;
use std::path::{Path, PathBuf};

/// `../shared/corpus` beside the checkout.
pub fn corpus_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    dir.is_dir().then_some(dir)
}

/// The corpus for a test: `None` (skip, with a message) when it is missing, except under CI,
/// where a missing corpus is a failure.
pub fn corpus_for_test() -> Option<PathBuf> {
    let dir = corpus_dir();
    if dir.is_none() {
        if std::env::var_os("CI").is_some() {
            panic!("the corpus is missing at ../shared/corpus (CI is set, so this is a failure)");
        }
        eprintln!("skipping: no corpus at ../shared/corpus");
    }
    dir
}

/// Reads a file, decompressing it when it starts with the gzip magic bytes.
pub fn read_maybe_gzip(path: &Path) -> Result<Vec<u8>, String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    if !bytes.starts_with(&[0x1f, 0x8b]) {
        return Ok(bytes);
    }
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(&bytes[..])
        .read_to_end(&mut out)
        .map_err(|e| e.to_string())?;
    Ok(out)
}

/// Every VRML file below `dir` (not the MANIFEST.md and manifest.tsv), relative path first,
/// sorted.
pub fn scene_paths(dir: &Path) -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    walk(dir, &mut out);
    let mut named: Vec<(String, PathBuf)> = out
        .into_iter()
        .map(|p| {
            (
                p.strip_prefix(dir)
                    .unwrap_or(&p)
                    .to_string_lossy()
                    .replace('\\', "/"),
                p,
            )
        })
        .collect();
    named.sort();
    named
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            walk(&path, out);
        } else if !matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("md" | "tsv")
        ) {
            out.push(path);
        }
    }
}

/// Every corpus file for a test, decompressed; files that cannot be read or decompressed come
/// back as `Err`. Empty when the corpus is missing outside CI.
pub fn corpus_files() -> Vec<(String, Result<Vec<u8>, String>)> {
    let Some(dir) = corpus_for_test() else {
        return Vec::new();
    };
    let out: Vec<_> = scene_paths(&dir)
        .into_iter()
        .map(|(rel, p)| (rel, read_maybe_gzip(&p)))
        .collect();
    assert!(
        out.len() > 400,
        "expected the whole corpus, found {} files",
        out.len()
    );
    out
}

/// The `n` largest corpus files by decompressed size, largest first. Empty without a corpus.
pub fn largest_corpus_files(n: usize) -> Vec<(String, Vec<u8>)> {
    let Some(dir) = corpus_dir() else {
        return Vec::new();
    };
    let mut files: Vec<(String, Vec<u8>)> = scene_paths(&dir)
        .into_iter()
        .filter_map(|(rel, p)| Some((rel, read_maybe_gzip(&p).ok()?)))
        .collect();
    files.sort_by(|a, b| b.1.len().cmp(&a.1.len()).then_with(|| a.0.cmp(&b.0)));
    files.truncate(n);
    files
}
