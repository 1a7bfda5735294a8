//! `wrlc encode` and `wrlc decode`: code whole scenes or decode them back, with refusals and
//! problems reported per node, and a size summary.

use serde_json::json;
use wrl_scene::decode::decode_tree;
use wrl_scene::edit::apply_edits;
use wrl_scene::encode::{encode_tree, EncodeOptions};
use wrl_scene::gzip::gzip_size;
use wrl_syntax::{LineIndex, Tree};

use crate::batch::{self, Outputs, Transformed};

/// How reports are printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Report {
    Text,
    Json,
}

fn position(text: &[u8], index: &LineIndex, offset: u32) -> (u32, u32) {
    index.line_col(text, offset)
}

/// Syntax errors stop coding (unless forced), printed as `wrlc check` prints them.
fn syntax_errors(path: &str, tree: &Tree) -> Vec<String> {
    let index = LineIndex::new(tree.text());
    wrl_scene::check(tree)
        .into_iter()
        .filter(|d| d.code == "syntax")
        .map(|d| {
            let (l, c) = position(tree.text(), &index, d.start);
            format!(
                "{path}:{l}:{c}: {}: {} [{}]",
                d.severity.as_str(),
                d.message,
                d.code
            )
        })
        .collect()
}

/// The deflate level of the size summary for a file of `len` bytes: the level at which the
/// whole-file rule compares sizes (gzip -9 up to 16 MB, level 6 beyond, so the summary does not
/// dominate the command). `wrlc stats` always measures gzip -9.
fn summary_level(len: usize) -> u32 {
    wrl_scene::encode::whole_file_gzip_level(len)
}

/// The summary's sizes at one level, so the two are comparable.
struct GzipSizes {
    level: u32,
    before: usize,
    after: usize,
}

fn size_line(
    path: &str,
    before: &[u8],
    after: &[u8],
    gz: &GzipSizes,
) -> (String, serde_json::Value) {
    let (gb, ga, level) = (gz.before, gz.after, gz.level);
    let ratio = |a: usize, b: usize| if b == 0 { 1.0 } else { a as f64 / b as f64 };
    (
        format!(
            "{path}: {} → {} bytes ({:.2}), gzip -{level} {} → {} bytes ({:.2})",
            before.len(),
            after.len(),
            ratio(after.len(), before.len()),
            gb,
            ga,
            ratio(ga, gb)
        ),
        json!({"bytes_before": before.len(), "bytes_after": after.len(), "gzip_level": level, "gzip_before": gb, "gzip_after": ga}),
    )
}

/// Parses and codes one file: the tree, the coding report, the coded text and its gzip size.
fn code_scene(
    path: &str,
    bytes: &[u8],
    options: &EncodeOptions,
    force: bool,
    level: u32,
) -> Result<(Tree, wrl_scene::encode::Encoded, Vec<u8>, Option<usize>), String> {
    let tree = wrl_syntax::parse(bytes.to_vec());
    let errors = syntax_errors(path, &tree);
    if !errors.is_empty() && !force {
        return Err(format!("{}\n{path}: not coded: the file has syntax errors (--force codes the nodes that parse cleanly)", errors.join("\n")));
    }
    let encoded = encode_tree(&tree, options);
    let coded = apply_edits(tree.text(), &encoded.edits);
    // Nothing coded: the text is the original, whose size the caller measures.
    let gzip_after = (!encoded.edits.is_empty()).then(|| gzip_size(&coded, level));
    Ok((tree, encoded, coded, gzip_after))
}

/// Runs `wrlc encode`; returns the exit code.
pub fn encode(
    files: &[String],
    outputs: &Outputs,
    options: &EncodeOptions,
    force: bool,
    report: Report,
) -> i32 {
    let jobs = match batch::plan(files, outputs) {
        Ok(j) => j,
        Err(e) => {
            eprintln!("wrlc encode: {e}");
            return 2;
        }
    };
    let to_file = jobs.iter().all(|j| j.output.is_some());
    batch::run(&jobs, outputs, |path, bytes| {
        let level = summary_level(bytes.len());
        // The original's gzip size needs only the input: it is measured while the file is coded.
        let (coded_result, gzip_before) = std::thread::scope(|s| {
            let before = s.spawn(|| gzip_size(bytes, level));
            let result = code_scene(path, bytes, options, force, level);
            (result, before.join().expect("gzip does not panic"))
        });
        let (tree, mut encoded, mut coded, gzip_after) = coded_result?;
        let mut gz = GzipSizes {
            level,
            before: gzip_before,
            after: gzip_after.unwrap_or(gzip_before),
        };
        // Small files can grow after gzip: then the file is left as it was.
        if !wrl_scene::encode::keep_if_smaller_after_gzip(&mut encoded, gz.before, gz.after) {
            gz.after = gz.before;
            coded = tree.text().to_vec();
        }
        let index = LineIndex::new(tree.text());
        let mut messages = Vec::new();
        let mut nodes = Vec::new();
        for n in &encoded.nodes {
            let (l, c) = position(tree.text(), &index, n.start);
            let name = n
                .def_name
                .as_ref()
                .map(|d| format!(" '{d}'"))
                .unwrap_or_default();
            match &n.result {
                Ok(coded) => nodes.push(json!({"line": l, "column": c, "type": n.type_name, "def": n.def_name, "coded": true, "detail": coded.detail, "max_error": coded.max_error})),
                Err(reason) => {
                    if report == Report::Text {
                        messages.push(format!("{path}:{l}:{c}: warning: {}{name} left uncoded: {reason}", n.type_name));
                    }
                    nodes.push(json!({"line": l, "column": c, "type": n.type_name, "def": n.def_name, "coded": false, "reason": reason.to_string(), "code": reason.code()}));
                }
            }
        }
        let coded_count = encoded.nodes.iter().filter(|n| n.result.is_ok()).count();
        let (line, sizes) = size_line(path, tree.text(), &coded, &gz);
        match report {
            Report::Text if to_file => {
                messages.push(format!(
                    "{line}; {coded_count} of {} nodes coded",
                    encoded.nodes.len()
                ));
            }
            Report::Text => {}
            Report::Json => {
                messages.push(json!({"path": path, "nodes": nodes, "sizes": sizes}).to_string())
            }
        }
        Ok(Transformed {
            bytes: coded,
            messages,
        })
    })
}

/// Runs `wrlc decode`; returns the exit code.
pub fn decode(files: &[String], outputs: &Outputs, report: Report) -> i32 {
    let jobs = match batch::plan(files, outputs) {
        Ok(j) => j,
        Err(e) => {
            eprintln!("wrlc decode: {e}");
            return 2;
        }
    };
    batch::run(&jobs, outputs, |path, bytes| {
        let tree = wrl_syntax::parse(bytes.to_vec());
        let decoded = decode_tree(&tree);
        let out = apply_edits(tree.text(), &decoded.edits);
        let index = LineIndex::new(tree.text());
        let mut messages = Vec::new();
        let mut failed = Vec::new();
        for n in &decoded.nodes {
            if let Err(p) = &n.result {
                let (l, c) = position(tree.text(), &index, p.start);
                let name = n
                    .def_name
                    .as_ref()
                    .map(|d| format!(" '{d}'"))
                    .unwrap_or_default();
                failed.push(json!({"line": l, "column": c, "type": n.type_name, "def": n.def_name, "message": p.message}));
                messages.push(format!(
                    "{path}:{l}:{c}: error: {}{name} does not decode: {}",
                    n.type_name, p.message
                ));
            }
        }
        if report == Report::Json {
            messages = vec![json!({"path": path, "decoded": decoded.nodes.iter().filter(|n| n.result.is_ok()).count(), "failed": failed}).to_string()];
        }
        if !failed.is_empty() {
            // The output is still written, with those nodes left coded; the exit code says so.
            return Err(messages.join("\n"));
        }
        Ok(Transformed {
            bytes: out,
            messages,
        })
    })
}
