//! Files analysed from disk (`wrlc.analyzeFile`, and `didSave` of a file that is not open):
//! clients do not send files past a size limit (VS Code stops at 50 MB), yet those are the
//! scenes where checking and coding matter most.
//!
//! The file may be gzip (`.wrz`, `.wrl.gz`), recognised by its magic bytes as `wrlc check`
//! does. Bytes that are not UTF-8 are read as U+FFFD: lines stay where they are, and columns
//! after such a byte on its line are off by two per byte.

use std::path::Path;

use wrl_scene::{Diagnostic, Severity};

use wrl_scene::watch::{Stopped, Watch};

use crate::diagnostics::problems_of;
use crate::document::Document;

/// What analysing one file found.
pub struct Analysis {
    /// The file as a document, for converting positions.
    pub doc: Document,
    /// Everything `wrlc check` reports, and the coded nodes that do not decode.
    pub diagnostics: Vec<Diagnostic>,
    /// Bytes on disk, and after gzip was undone.
    pub file_bytes: usize,
    pub text_bytes: usize,
    pub gzip: bool,
    /// Coded nodes in the file.
    pub coded_nodes: usize,
    /// Whether some bytes were not UTF-8.
    pub lossy: bool,
}

impl Analysis {
    pub fn count(&self, severity: Severity) -> usize {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == severity)
            .count()
    }

    /// A summary for the command's answer.
    pub fn summary(&self, path: &Path) -> serde_json::Value {
        serde_json::json!({
            "path": path.display().to_string(),
            "fileBytes": self.file_bytes,
            "textBytes": self.text_bytes,
            "gzip": self.gzip,
            "errors": self.count(Severity::Error),
            "warnings": self.count(Severity::Warning),
            "diagnostics": self.diagnostics.len(),
            "codedNodes": self.coded_nodes,
            "notUtf8": self.lossy,
        })
    }
}

/// Reads, checks and decode-validates a scene file.
pub fn analyze_file(path: &Path) -> Result<Analysis, String> {
    let go_on = |_: u32, _: &str| true;
    match analyze_file_watched(path, &go_on) {
        Ok(Ok(analysis)) => Ok(analysis),
        Ok(Err(Stopped)) => unreachable!("nobody stops it"),
        Err(e) => Err(e),
    }
}

/// [`analyze_file`], telling `phase` how far it is (a percentage and what it does), before
/// each step and before each coded node it decodes; `phase` answers false to stop it.
pub fn analyze_file_watched(
    path: &Path,
    phase: &dyn Fn(u32, &str) -> bool,
) -> Result<Result<Analysis, Stopped>, String> {
    let stop = |percentage, what: &str| (!phase(percentage, what)).then_some(Stopped);
    if let Some(s) = stop(0, "reading") {
        return Ok(Err(s));
    }
    let raw = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let gzip = wrl_scene::gzip::is_gzip(&raw);
    let bytes = wrl_scene::gzip::decompress_if_gzip(raw.clone())
        .map_err(|e| format!("{} is not valid gzip: {e}", path.display()))?;
    let text = String::from_utf8_lossy(&bytes);
    let lossy = matches!(text, std::borrow::Cow::Owned(_));
    if let Some(s) = stop(10, "parsing") {
        return Ok(Err(s));
    }
    let doc = Document::new(&text, 0);
    if let Some(s) = stop(30, "checking") {
        return Ok(Err(s));
    }
    let mut diagnostics: Vec<Diagnostic> = doc.diagnostics().to_vec();
    if let Some(s) = stop(60, "decoding the coded nodes") {
        return Ok(Err(s));
    }
    let decoding = DecodeSteps(phase);
    let decoded =
        match wrl_scene::decode::decode_selection_watched(doc.tree(), None, Some(&decoding)) {
            Ok(d) => d,
            Err(s) => return Ok(Err(s)),
        };
    diagnostics.extend(problems_of(&decoded));
    diagnostics.sort_by_key(|d| (d.start, d.end, d.severity));
    let coded_nodes = decoded.nodes.len();
    Ok(Ok(Analysis {
        file_bytes: raw.len(),
        text_bytes: bytes.len(),
        gzip,
        coded_nodes,
        lossy,
        diagnostics,
        doc,
    }))
}

/// The decoding's nodes as the last 40 percent of an analysis.
struct DecodeSteps<'a>(&'a dyn Fn(u32, &str) -> bool);

impl Watch for DecodeSteps<'_> {
    fn step(&self, done: usize, total: usize) -> bool {
        let share = (done * 40).checked_div(total).unwrap_or(40) as u32;
        (self.0)(
            60 + share,
            &format!("decoding coded node {done} of {total}"),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("wrl-lsp-analyze-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    const SCENE: &[u8] = b"#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 5 -1 ] } }\n";

    #[test]
    fn plain_gzip_and_latin1_files_give_the_checks_findings() {
        let plain = analyze_file(&temp("a.wrl", SCENE)).unwrap();
        assert_eq!(
            (plain.count(Severity::Error), plain.gzip, plain.lossy),
            (1, false, false)
        );
        assert_eq!(plain.diagnostics[0].code, "index-range");

        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        std::io::Write::write_all(&mut gz, SCENE).unwrap();
        let packed = analyze_file(&temp("a.wrz", &gz.finish().unwrap())).unwrap();
        assert!(packed.gzip && packed.text_bytes == SCENE.len());
        assert_eq!(packed.diagnostics, plain.diagnostics);

        // A Latin-1 comment before the node: the error is still found, on the same line.
        let mut latin1 = SCENE.to_vec();
        latin1.splice(16..16, b"# caf\xe9\n".iter().copied());
        let a = analyze_file(&temp("b.wrl", &latin1)).unwrap();
        assert!(a.lossy);
        assert_eq!(a.doc.line_number(a.diagnostics[0].start), 3);
        assert_eq!(a.summary(Path::new("b.wrl"))["errors"], 1);
    }

    #[test]
    fn missing_and_broken_files_are_errors_that_name_the_file() {
        let e = analyze_file(Path::new("/nonexistent/x.wrl")).err().unwrap();
        assert!(e.contains("/nonexistent/x.wrl"), "{e}");
        let e = analyze_file(&temp("bad.wrz", &[0x1f, 0x8b, 1, 2, 3]))
            .err()
            .unwrap();
        assert!(e.contains("not valid gzip"), "{e}");
    }
}
