//! Reading scene files: a path or `-` for stdin, gzip recognised by its magic bytes (real
//! files are gzip under a plain `.wrl` name).

use std::io::Read;
use std::path::{Path, PathBuf};

/// The decompressed bytes of `path` (`-` is stdin), or a message saying why there are none.
pub fn read_scene(path: &str) -> Result<Vec<u8>, String> {
    let raw = if path == "-" {
        let mut buf = Vec::new();
        std::io::stdin()
            .read_to_end(&mut buf)
            .map_err(|e| format!("cannot read standard input: {e}"))?;
        buf
    } else {
        std::fs::read(path).map_err(|e| format!("cannot read the file: {e}"))?
    };
    wrl_scene::gzip::decompress_if_gzip(raw)
        .map_err(|e| format!("cannot decompress the gzip data: {e}"))
}

/// Expands directories into the scene files below them, sorted; other arguments pass through.
pub fn expand_inputs(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for arg in args {
        let path = Path::new(arg);
        if arg != "-" && path.is_dir() {
            let mut found = Vec::new();
            walk(path, &mut found);
            found.sort();
            out.extend(found.into_iter().map(|p| p.to_string_lossy().into_owned()));
        } else {
            out.push(arg.clone());
        }
    }
    out
}

fn is_scene_name(name: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    [".wrl", ".wrz", ".wrl.gz", ".x3dv", ".x3dvz", ".x3dv.gz"]
        .iter()
        .any(|ext| lower.ends_with(ext))
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            walk(&path, out);
        } else if is_scene_name(&entry.file_name().to_string_lossy()) {
            out.push(path);
        }
    }
}
