//! Reads the shared corpus for tests. Without the corpus a test skips, except under CI,
//! where it fails.

use std::io::Read;
use std::path::{Path, PathBuf};

pub fn corpus_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var_os("CI").is_some() {
        panic!("the corpus is missing at {} (CI is set, so this is a failure)", dir.display());
    }
    eprintln!("skipping: no corpus at {}", dir.display());
    None
}

/// Every VRML file of the corpus with its decompressed bytes; files that cannot be read or
/// decompressed come back as `Err`.
pub fn corpus_files() -> Vec<(String, Result<Vec<u8>, String>)> {
    let Some(dir) = corpus_dir() else { return Vec::new() };
    let mut out = Vec::new();
    walk(&dir, &dir, &mut out);
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(out.len() > 400, "expected the whole corpus, found {} files", out.len());
    out
}

fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, Result<Vec<u8>, String>)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            walk(root, &path, out);
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if name.ends_with(".md") || name.ends_with(".tsv") {
            continue;
        }
        let rel = path.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
        let bytes = std::fs::read(&path).unwrap();
        let content = if bytes.starts_with(&[0x1f, 0x8b]) {
            let mut out = Vec::new();
            flate2::read::MultiGzDecoder::new(&bytes[..])
                .read_to_end(&mut out)
                .map(|_| out)
                .map_err(|e| e.to_string())
        } else {
            Ok(bytes)
        };
        out.push((rel, content));
    }
}
