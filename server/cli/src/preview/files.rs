//! Which file a URL path names under a served folder: only files inside that folder, so a
//! scene's relative URLs (Inline, textures, EXTERNPROTO) reach its neighbours and nothing else.

use std::path::{Component, Path, PathBuf};

/// Why a path gives no file.
#[derive(Debug, PartialEq, Eq)]
pub enum Refused {
    /// Outside the folder (`..`, an absolute part, a link that leads out): 403.
    Outside,
    /// Inside, but no such file: 404.
    Missing,
}

/// The file that `rest` (the URL path after the folder's prefix, still percent-encoded) names
/// under `root` (a canonical folder).
pub fn resolve(root: &Path, rest: &str) -> Result<PathBuf, Refused> {
    let decoded = percent_decode(rest).ok_or(Refused::Outside)?;
    let relative = Path::new(&decoded);
    // Backslashes and drive letters would be separators or roots on Windows.
    if decoded.contains(['\\', '\0']) || decoded.contains(':') {
        return Err(Refused::Outside);
    }
    let mut path = root.to_path_buf();
    for part in relative.components() {
        match part {
            Component::Normal(name) => path.push(name),
            Component::CurDir => {}
            Component::ParentDir | Component::RootDir | Component::Prefix(_) => {
                return Err(Refused::Outside)
            }
        }
    }
    // A link inside the folder may point out of it.
    let real = path.canonicalize().map_err(|_| Refused::Missing)?;
    if !real.starts_with(root) {
        return Err(Refused::Outside);
    }
    if !real.is_file() {
        return Err(Refused::Missing);
    }
    Ok(real)
}

/// `%XX` escapes decoded; `None` when they do not make UTF-8 (or an escape is broken).
fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// `%XX`-escapes what a URL path segment may not hold as it is.
pub fn percent_encode(segment: &str) -> String {
    let mut out = String::with_capacity(segment.len());
    for b in segment.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The Content-Type of a served file, by its name.
pub fn content_type(path: &Path) -> &'static str {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default()
        .to_ascii_lowercase();
    let ext = name.rsplit('.').next().unwrap_or_default();
    match ext {
        "wrl" | "wrz" | "gz" => "model/vrml",
        "x3dv" => "model/x3d+vrml",
        "x3d" => "model/x3d+xml",
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css",
        "json" => "application/json",
        "wasm" => "application/wasm",
        "png" => "image/png",
        "jpg" | "jpeg" => "image/jpeg",
        "gif" => "image/gif",
        "svg" => "image/svg+xml",
        "woff2" => "font/woff2",
        "ttf" => "font/ttf",
        "mp3" => "audio/mpeg",
        "wav" => "audio/wav",
        "mp4" => "video/mp4",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder() -> (PathBuf, PathBuf) {
        let base = std::env::temp_dir().join(format!("wrlc-files-{}", std::process::id()));
        let root = base.join("scenes");
        std::fs::create_dir_all(root.join("textures")).unwrap();
        std::fs::write(root.join("a b.wrl"), "#VRML V2.0 utf8\n").unwrap();
        std::fs::write(root.join("textures/t.png"), "png").unwrap();
        std::fs::write(base.join("secret.txt"), "secret").unwrap();
        (base.canonicalize().unwrap(), root.canonicalize().unwrap())
    }

    #[test]
    fn files_inside_the_folder_are_found_and_nothing_outside() {
        let (base, root) = folder();
        assert_eq!(resolve(&root, "a%20b.wrl"), Ok(root.join("a b.wrl")));
        assert_eq!(
            resolve(&root, "./textures/t.png"),
            Ok(root.join("textures/t.png"))
        );
        assert_eq!(resolve(&root, "textures/none.png"), Err(Refused::Missing));
        assert_eq!(resolve(&root, "textures"), Err(Refused::Missing));
        for outside in [
            "../secret.txt",
            "textures/../../secret.txt",
            "%2e%2e/secret.txt",
            "%2E%2E%2Fsecret.txt",
            "/etc/passwd",
            "..%5csecret.txt",
            "C:/x",
            "a%00",
            "%zz",
        ] {
            assert_eq!(resolve(&root, outside), Err(Refused::Outside), "{outside}");
        }
        #[cfg(unix)]
        {
            let link = root.join("out");
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink(base.join("secret.txt"), &link).unwrap();
            assert_eq!(resolve(&root, "out"), Err(Refused::Outside));
        }
        std::fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn encoded_names_decode_to_themselves() {
        let name = "a b%#?é.wrl";
        assert_eq!(percent_decode(&percent_encode(name)).as_deref(), Some(name));
    }
}
