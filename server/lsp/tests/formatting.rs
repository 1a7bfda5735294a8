//! Document and range formatting through the protocol: re-indentation with the client's
//! options, numbers untouched, re-wrapping only when `wrlc.wrapArrays` asks, and a refusal
//! that says why on a document with syntax errors.

mod support;

use serde_json::{json, Value};
use support::TestClient;

const URI: &str = "file:///format.wrl";

fn apply(text: &str, edits: &[Value]) -> String {
    let offset = |p: &Value| {
        let line = p["line"].as_u64().unwrap() as usize;
        let start: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
        start + p["character"].as_u64().unwrap() as usize
    };
    let mut edits: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|e| {
            (
                offset(&e["range"]["start"]),
                offset(&e["range"]["end"]),
                e["newText"].as_str().unwrap(),
            )
        })
        .collect();
    edits.sort();
    let mut out = String::new();
    let mut at = 0;
    for (a, b, t) in edits {
        out.push_str(&text[at..a]);
        out.push_str(t);
        at = b;
    }
    out + &text[at..]
}

fn scene() -> String {
    let points: Vec<String> = (0..60).map(|i| format!("{i}.25 0 {}", i * 2)).collect();
    format!("#VRML V2.0 utf8\nTransform {{\nchildren [\n    Shape {{ geometry PointSet {{ coord Coordinate {{ point [ {} ] }} }} }}\n]\n}}\n", points.join(", "))
}

#[tokio::test]
async fn formatting_reindents_and_wraps_only_when_asked() {
    let mut c = TestClient::start();
    let init = c
        .initialize(json!({"workspace": {"configuration": true}}))
        .await;
    assert_eq!(init["capabilities"]["documentFormattingProvider"], true);
    assert_eq!(
        init["capabilities"]["documentRangeFormattingProvider"],
        true
    );
    c.answer("workspace/configuration", json!([{}])).await;
    let text = scene();
    c.open(URI, &text).await;
    let r = c
        .request(
            "textDocument/formatting",
            json!({"textDocument": {"uri": URI}, "options": {"tabSize": 4, "insertSpaces": true}}),
        )
        .await;
    let formatted = apply(&text, r["result"].as_array().unwrap());
    assert!(
        formatted.contains("\n    children [\n        Shape { geometry PointSet"),
        "{formatted}"
    );
    assert_eq!(
        formatted.lines().count(),
        text.lines().count(),
        "no list was re-wrapped"
    );

    // Range formatting touches the lines in the range only.
    let r = c.request("textDocument/rangeFormatting", json!({"textDocument": {"uri": URI}, "range": {"start": {"line": 2, "character": 0}, "end": {"line": 2, "character": 3}}, "options": {"tabSize": 2, "insertSpaces": true}})).await;
    let edits = r["result"].as_array().unwrap();
    assert!(
        !edits.is_empty() && edits.iter().all(|e| e["range"]["start"]["line"] == 2),
        "{r}"
    );

    // With wrapArrays, the long point list is written in lines of whole points.
    c.notify("workspace/didChangeConfiguration", json!({"settings": {}}))
        .await;
    c.answer("workspace/configuration", json!([{"wrapArrays": true}]))
        .await;
    let mut wrapped = String::new();
    for _ in 0..50 {
        let r = c.request("textDocument/formatting", json!({"textDocument": {"uri": URI}, "options": {"tabSize": 2, "insertSpaces": false}})).await;
        wrapped = apply(&text, r["result"].as_array().unwrap());
        if wrapped.lines().count() > text.lines().count() {
            break;
        }
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    let point_lines: Vec<&str> = wrapped.lines().filter(|l| l.contains(".25 0 ")).collect();
    assert!(point_lines.len() > 3, "{wrapped}");
    for l in &point_lines {
        assert!(l.starts_with("\t\t\t\t\t") && l.len() <= 100, "{l:?}");
        assert!(
            l.trim()
                .trim_end_matches(',')
                .split(", ")
                .all(|p| p.split(' ').count() == 3),
            "whole points: {l}"
        );
    }
    let numbers = |s: &str| {
        s.split(|c: char| c.is_whitespace() || c == ',')
            .filter(|w| w.parse::<f64>().is_ok())
            .map(String::from)
            .collect::<Vec<_>>()
    };
    assert_eq!(numbers(&wrapped), numbers(&text));
}

#[tokio::test]
async fn a_document_with_syntax_errors_is_not_formatted() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    c.open(URI, "#VRML V2.0 utf8\nGroup { children [\n").await;
    let r = c
        .request(
            "textDocument/formatting",
            json!({"textDocument": {"uri": URI}, "options": {"tabSize": 2, "insertSpaces": true}}),
        )
        .await;
    assert_eq!(r["error"]["code"], -32803, "{r}");
    assert!(
        r["error"]["message"]
            .as_str()
            .unwrap()
            .contains("syntax errors"),
        "{r}"
    );
}

/// A big document's reformatted text is written into the reply in full (its texts travel beside
/// the reply's JSON value inside the server, `held_text`), and applying the edits gives the
/// formatted document: the same tokens, every line indented.
#[tokio::test]
async fn a_big_document_is_formatted_in_full() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    let shapes: String = (0..6000)
        .map(|i| format!("Transform {{\ntranslation {i} 0 0\nchildren [\nShape {{ geometry Box {{ }} }}\n]\n}}\n"))
        .collect();
    let text = format!("#VRML V2.0 utf8\nGroup {{\nchildren [\n{shapes}]\n}}\n");
    assert!(text.len() > 4 * 64 * 1024);
    c.open(URI, &text).await;
    let r = c
        .request(
            "textDocument/formatting",
            json!({"textDocument": {"uri": URI}, "options": {"tabSize": 2, "insertSpaces": true}}),
        )
        .await;
    let edits = r["result"].as_array().unwrap();
    assert!(
        edits
            .iter()
            .any(|e| e["newText"].as_str().unwrap().len() > 64 * 1024),
        "one edit carries a big text"
    );
    assert!(
        !r.to_string().contains("wrlc-held-text"),
        "no placeholder reaches the client"
    );
    let formatted = apply(&text, edits);
    assert!(
        formatted.contains("\n      translation 5999 0 0\n"),
        "deepest lines indented"
    );
    let words = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
    assert_eq!(words(&formatted), words(&text));
}
