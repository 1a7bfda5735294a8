//! End to end on the corpus, with the built `wrlc` and independent VRML97 parsers: every file
//! of animated/, meshes/, cad/ and features/ is encoded and decoded; the decoded scene has the
//! original polygons (within the tolerance), the coded file passes `wrlc check` with no error
//! the original did not have, Castle's tovrmlx3d reads the coded and decoded files with no
//! warning the original did not give, and three.js's VRMLLoader counts the same triangles in
//! the decoded file as in the original (for the originals it can read). The files of meshes/
//! go through all of it twice: with the default format and with `--format 3`.
//!
//! The parsers come from `tests/e2e/setup.sh` (which `.ci/run` runs). Without them the test
//! skips, except under CI, where it fails.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

fn tools() -> Option<(PathBuf, PathBuf)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/e2e");
    let tovrmlx3d = dir.join(".tools/usr/bin/tovrmlx3d");
    let three = dir.join("node_modules/three");
    if tovrmlx3d.is_file() && three.is_dir() {
        return Some((tovrmlx3d, dir.join("three-triangles.mjs")));
    }
    assert!(std::env::var_os("CI").is_none(), "run tests/e2e/setup.sh first: the independent parsers are missing (CI is set, so this fails)");
    eprintln!("skipping: run tests/e2e/setup.sh to install tovrmlx3d and three.js");
    None
}

fn wrlc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .args(args)
        .output()
        .expect("wrlc runs")
}

/// tovrmlx3d's complaints, with positions taken out (they move when nodes are coded).
fn castle_warnings(tovrmlx3d: &Path, file: &Path) -> Vec<String> {
    let out = Command::new(tovrmlx3d)
        .arg(file)
        .output()
        .expect("tovrmlx3d runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let mut lines: Vec<String> = stderr
        .lines()
        .filter(|l| l.contains("Warning") || l.contains("Error"))
        .map(|l| {
            let mut s = String::new();
            let mut digits = false;
            for c in l.chars() {
                if c.is_ascii_digit() {
                    if !digits {
                        s.push('#');
                    }
                    digits = true;
                } else {
                    digits = false;
                    s.push(c);
                }
            }
            s
        })
        .collect();
    lines.sort();
    lines.dedup();
    lines
}

fn three_triangles(script: &Path, file: &Path) -> Option<u64> {
    let out = Command::new("node")
        .arg(script)
        .arg(file)
        .output()
        .expect("node runs");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).ok()?;
    (v["ok"] == true).then(|| v["triangles"].as_u64()).flatten()
}

fn errors(file: &Path) -> Vec<String> {
    let out = wrlc(&["check", "--format", "json", file.to_str().unwrap()]);
    let mut v: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|d| d["severity"] == "error")
        .map(|d| format!("{} {}", d["code"], d["message"]))
        .collect();
    v.sort();
    v
}

#[test]
fn encode_decode_every_corpus_file_through_independent_parsers() {
    let Some(corpus) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let Some((tovrmlx3d, three)) = tools() else {
        return;
    };
    let work = std::env::temp_dir().join(format!("wrlc-e2e-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    let mut failures = Vec::new();
    let (mut files, mut three_compared) = (0, 0);
    for (name, path) in wrl_corpus::scene_paths(&corpus) {
        if !["animated/", "meshes/", "cad/", "features/"]
            .iter()
            .any(|c| name.starts_with(c))
        {
            continue;
        }
        let Ok(original_text) = wrl_corpus::read_maybe_gzip(&path) else {
            continue;
        };
        let stem = name.replace('/', "_").trim_end_matches(".gz").to_string();
        std::fs::write(work.join(format!("o_{stem}")), &original_text).unwrap();
        // The meshes also in format version 3 (their streams range coded into `data`, which
        // only wrlc decodes): the coded file must still read in the other parsers.
        let mut passes: Vec<(&str, &str, &[&str])> = vec![("", "", &[])];
        if name.starts_with("meshes/") {
            passes.push((
                " (version 3)",
                "3",
                &["--format", "3", "--decoders", "none"],
            ));
        }
        for (pass, tag, format) in passes {
            let (original, coded, decoded) = (
                work.join(format!("o_{stem}")),
                work.join(format!("c{tag}_{stem}")),
                work.join(format!("d{tag}_{stem}")),
            );
            let mut args = vec![
                "encode",
                original.to_str().unwrap(),
                "-o",
                coded.to_str().unwrap(),
            ];
            args.extend_from_slice(format);
            let enc = wrlc(&args);
            if !enc.status.success() {
                // Files with syntax errors are not coded; that is checked in code_cli.rs.
                assert!(
                    String::from_utf8_lossy(&enc.stderr).contains("syntax errors"),
                    "{name}: encode failed: {}",
                    String::from_utf8_lossy(&enc.stderr)
                );
                continue;
            }
            files += 1;
            let name = format!("{name}{pass}");
            let dec = wrlc(&[
                "decode",
                coded.to_str().unwrap(),
                "-o",
                decoded.to_str().unwrap(),
            ]);
            if !dec.status.success() {
                failures.push(format!(
                    "{name}: decode failed: {}",
                    String::from_utf8_lossy(&dec.stderr)
                ));
                continue;
            }
            let before = errors(&original);
            for e in errors(&coded) {
                if !before.contains(&e) {
                    failures.push(format!("{name}: the coded file has a new error: {e}"));
                }
            }
            for e in common::geometry_differences(&original_text, &std::fs::read(&decoded).unwrap())
            {
                failures.push(format!("{name}: {e}"));
            }
            let castle_before = castle_warnings(&tovrmlx3d, &original);
            for (which, file) in [("coded", &coded), ("decoded", &decoded)] {
                for w in castle_warnings(&tovrmlx3d, file) {
                    if !castle_before.contains(&w) {
                        failures.push(format!("{name}: tovrmlx3d on the {which} file: {w}"));
                    }
                }
            }
            if let Some(t0) = three_triangles(&three, &original) {
                three_compared += 1;
                match three_triangles(&three, &decoded) {
                    Some(t1) if t1 == t0 => {}
                    other => failures.push(format!(
                        "{name}: three.js counts {t0} triangles in the original, {other:?} decoded"
                    )),
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    eprintln!("{files} files coded and decoded; three.js compared {three_compared}");
    assert!(
        failures.is_empty(),
        "{} problems:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(files > 100 && three_compared > 20);
}
