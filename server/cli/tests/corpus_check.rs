//! `wrlc check` on every corpus file against `tests/corpus-check.tsv`: files whose point is
//! an error report that error (at that line when the table gives one), correct files report
//! no error, and the exit code says which. Items written `warn:code@line` are warnings the
//! file must also report (X3D names in VRML97 files, vendor extensions); with `--strict` they
//! are errors.

use std::path::Path;
use std::process::Command;

struct Expectation {
    path: String,
    /// (code, line) pairs; empty means the file is correct.
    errors: Vec<(String, Option<u64>)>,
    /// Warnings the file must report, as (code, line) pairs.
    warnings: Vec<(String, Option<u64>)>,
}

fn code_at(item: &str) -> (String, Option<u64>) {
    match item.split_once('@') {
        Some((code, line)) => (code.to_string(), Some(line.parse().unwrap())),
        None => (item.to_string(), None),
    }
}

fn expectations() -> Vec<Expectation> {
    let table = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/corpus-check.tsv");
    let text = std::fs::read_to_string(table).expect("tests/corpus-check.tsv");
    text.lines()
        .skip(1)
        .map(|line| {
            let mut cols = line.split('\t');
            let path = cols.next().unwrap().to_string();
            let expect = cols.next().unwrap();
            let items = expect.split(',').filter(|i| *i != "ok");
            let (warnings, errors): (Vec<&str>, Vec<&str>) =
                items.partition(|i| i.starts_with("warn:"));
            Expectation {
                path,
                errors: errors.into_iter().map(code_at).collect(),
                warnings: warnings
                    .into_iter()
                    .map(|w| code_at(w.trim_start_matches("warn:")))
                    .collect(),
            }
        })
        .collect()
}

#[test]
fn check_reports_exactly_the_expected_errors_on_the_corpus() {
    let Some(corpus) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let table = expectations();
    assert!(table.len() > 400, "the table covers the whole corpus");
    let mut failures = Vec::new();
    for exp in &table {
        let path = corpus.join(&exp.path);
        let out = Command::new(env!("CARGO_BIN_EXE_wrlc"))
            .args(["check", "--format", "json"])
            .arg(&path)
            .output()
            .expect("wrlc runs");
        let stdout = String::from_utf8(out.stdout).unwrap();
        let all: Vec<serde_json::Value> = stdout
            .lines()
            .map(|l| {
                serde_json::from_str::<serde_json::Value>(l).expect("one JSON object per line")
            })
            .collect();
        let errors: Vec<&serde_json::Value> =
            all.iter().filter(|d| d["severity"] == "error").collect();
        for (want, line) in &exp.warnings {
            let found = all.iter().any(|d| {
                d["severity"] == "warning"
                    && d["code"] == want.as_str()
                    && line.is_none_or(|l| d["line"] == l)
            });
            if !found {
                failures.push(format!(
                    "{}: expected warning {want}{}",
                    exp.path,
                    line.map(|l| format!(" at line {l}")).unwrap_or_default()
                ));
            }
        }
        let code = out.status.code();
        if exp.errors.is_empty() {
            if !errors.is_empty() || code != Some(0) {
                failures.push(format!(
                    "{}: expected no errors (exit 0), got exit {code:?}: {errors:?}",
                    exp.path
                ));
            }
            continue;
        }
        if code != Some(1) {
            failures.push(format!("{}: expected exit code 1, got {code:?}", exp.path));
        }
        for (want, line) in &exp.errors {
            let found = errors
                .iter()
                .any(|d| d["code"] == want.as_str() && line.is_none_or(|l| d["line"] == l));
            if !found {
                failures.push(format!(
                    "{}: expected {want}{}, got {errors:?}",
                    exp.path,
                    line.map(|l| format!(" at line {l}")).unwrap_or_default()
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Of the real scenes (animated/, meshes/, cad/), at most two report errors, and each is a
/// genuine mistake the table names as such (the test above holds each file to the table).
#[test]
fn at_most_two_real_scenes_report_errors_and_each_is_genuine() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/corpus-check.tsv"),
    )
    .unwrap();
    let notes: std::collections::HashMap<&str, &str> = text
        .lines()
        .filter_map(|l| {
            let mut c = l.split('\t');
            Some((c.next()?, c.nth(1)?))
        })
        .collect();
    let real = ["animated/", "meshes/", "cad/"];
    let with_errors: Vec<Expectation> = expectations()
        .into_iter()
        .filter(|e| real.iter().any(|r| e.path.starts_with(r)) && !e.errors.is_empty())
        .collect();
    assert!(
        with_errors.len() <= 2,
        "real scenes with errors: {}",
        with_errors.len()
    );
    for e in &with_errors {
        assert!(
            notes[e.path.as_str()].starts_with("GENUINE"),
            "{}: an error in a real scene must be named GENUINE with its reason",
            e.path
        );
    }
}

/// `--strict` makes the X3D-in-VRML97 and vendor warnings errors: every file the table expects
/// such warnings of fails with them.
#[test]
fn strict_makes_x3d_names_and_vendor_extensions_errors() {
    let Some(corpus) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let table = expectations();
    let warned: Vec<&Expectation> = table.iter().filter(|e| !e.warnings.is_empty()).collect();
    assert!(
        warned.len() >= 10,
        "the table expects warnings of {} files",
        warned.len()
    );
    for exp in warned {
        let out = Command::new(env!("CARGO_BIN_EXE_wrlc"))
            .args(["check", "--strict", "--format", "json"])
            .arg(corpus.join(&exp.path))
            .output()
            .expect("wrlc runs");
        assert_eq!(out.status.code(), Some(1), "{}", exp.path);
        let stdout = String::from_utf8(out.stdout).unwrap();
        for (want, line) in &exp.warnings {
            let found = stdout.lines().any(|l| {
                let d: serde_json::Value = serde_json::from_str(l).unwrap();
                d["severity"] == "error"
                    && d["code"] == want.as_str()
                    && line.is_none_or(|n| d["line"] == n)
            });
            assert!(found, "{}: --strict reports {want} as an error", exp.path);
        }
    }
}

#[test]
fn corrupt_gzip_is_one_clear_error() {
    let Some(corpus) = wrl_corpus::corpus_for_test() else {
        return;
    };
    let out = Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .args(["check"])
        .arg(corpus.join("malformed/FreeWRL-HEAD_sarge.wrl"))
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(
        stdout.contains("error: cannot decompress the gzip data")
            && stdout.ends_with("[read-error]\n"),
        "{stdout}"
    );
}
