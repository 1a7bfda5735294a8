//! Work-done progress of the long commands: encode and decode the whole document, analyse a
//! file from disk. Each reports begin, percentages and end on a token the server creates (or
//! the client gave), and a cancel stops it with nothing changed.

mod support;

use std::time::Duration;

use serde_json::{json, Value};
use support::{apply_lsp_edits, TestClient};

/// A smooth 8 x 8 grid mesh, worth coding.
fn grid_scene() -> String {
    let (points, faces) = support::quad_grid(8, (1.0, 1.0, 0.5));
    format!(
        "#VRML V2.0 utf8\nShape {{ geometry DEF G IndexedFaceSet {{ coord Coordinate {{ point [ {points} ] }} coordIndex [ {faces} ] }} }}\n"
    )
}

async fn next_message(c: &mut TestClient) -> Value {
    tokio::time::timeout(Duration::from_secs(10), c.receive())
        .await
        .expect("a message in time")
}

/// Messages until the response to `id` and the end of a progress report have both come
/// (notifications and responses are written as they come, in either order); the response is
/// moved last.
async fn until_response(c: &mut TestClient, id: i64) -> Vec<Value> {
    let mut seen = std::mem::take(&mut c.notifications);
    let is_response = |m: &Value| m["id"] == id && m.get("method").is_none();
    let is_end = |m: &Value| m["method"] == "$/progress" && m["params"]["value"]["kind"] == "end";
    while !(seen.iter().any(is_response) && seen.iter().any(is_end)) {
        seen.push(next_message(c).await);
    }
    let at = seen.iter().position(is_response).unwrap();
    let response = seen.remove(at);
    seen.push(response);
    seen
}

/// The `$/progress` values sent on `token`, in order.
fn progress_of<'a>(messages: &'a [Value], token: &Value) -> Vec<&'a Value> {
    messages
        .iter()
        .filter(|m| m["method"] == "$/progress" && m["params"]["token"] == *token)
        .map(|m| &m["params"]["value"])
        .collect()
}

fn assert_well_formed(values: &[&Value], title: &str, end: &str) {
    assert!(values.len() >= 2, "{values:?}");
    assert_eq!(values[0]["kind"], "begin");
    assert_eq!(values[0]["title"], title);
    assert_eq!(values[0]["cancellable"], true);
    let last = values.last().unwrap();
    assert_eq!(last["kind"], "end");
    assert_eq!(last["message"], end);
    let percentages: Vec<u64> = values[1..values.len() - 1]
        .iter()
        .map(|v| {
            assert_eq!(v["kind"], "report", "{v}");
            v["percentage"].as_u64().unwrap()
        })
        .collect();
    assert!(
        percentages.windows(2).all(|w| w[0] < w[1]),
        "{percentages:?}"
    );
}

/// Waits for the server's `window/workDoneProgress/create`, without answering it.
async fn create_request(c: &mut TestClient) -> Value {
    loop {
        let msg = next_message(c).await;
        if msg["method"] == "window/workDoneProgress/create" {
            return msg;
        }
        c.notifications.push(msg);
    }
}

const URI: &str = "file:///grid.wrl";

#[tokio::test]
async fn encode_all_reports_progress_and_a_cancel_changes_nothing() {
    let mut c = TestClient::start();
    c.initialize(json!({"window": {"workDoneProgress": true}, "workspace": {"applyEdit": true}}))
        .await;
    let text = grid_scene();
    c.open(URI, &text).await;

    // Cancelled before its first node: an error, no edit offered.
    c.send(json!({"jsonrpc": "2.0", "id": 60, "method": "workspace/executeCommand", "params": {"command": "wrlc.encodeAll", "arguments": [URI]}})).await;
    let create = create_request(&mut c).await;
    let token = create["params"]["token"].clone();
    c.notify("window/workDoneProgress/cancel", json!({"token": token}))
        .await;
    // A round trip: the cancel has been taken in before the token is acknowledged.
    c.request("workspace/symbol", json!({"query": "G"})).await;
    c.send(json!({"jsonrpc": "2.0", "id": create["id"], "result": null}))
        .await;
    let seen = until_response(&mut c, 60).await;
    let response = seen.last().unwrap();
    assert_eq!(response["error"]["code"], -32800, "{response}");
    assert!(
        seen.iter().all(|m| m["method"] != "workspace/applyEdit"),
        "{seen:?}"
    );
    assert_well_formed(
        &progress_of(&seen, &token),
        "Encoding the document",
        "Cancelled",
    );

    // Not cancelled: progress to 100 percent, then the edit.
    c.send(json!({"jsonrpc": "2.0", "id": 61, "method": "workspace/executeCommand", "params": {"command": "wrlc.encodeAll", "arguments": [URI]}})).await;
    let create = c
        .answer("window/workDoneProgress/create", Value::Null)
        .await;
    let token2 = create["token"].clone();
    assert_ne!(token2, token, "a fresh token");
    let applied = c
        .answer("workspace/applyEdit", json!({"applied": true}))
        .await;
    let coded = apply_lsp_edits(&text, applied["edit"]["changes"][URI].as_array().unwrap());
    assert!(coded.contains("DEF G CodedIndexedFaceSet"), "{coded}");
    let seen = until_response(&mut c, 61).await;
    assert_eq!(seen.last().unwrap()["result"], Value::Null);
    let values = progress_of(&seen, &token2);
    assert_well_formed(&values, "Encoding the document", "Done");
    assert_eq!(values[values.len() - 2]["percentage"], 100);
}

#[tokio::test]
async fn decode_all_and_analyze_from_disk_report_on_the_clients_token() {
    let mut c = TestClient::start();
    // No window/workDoneProgress: only a token the client gives is reported on.
    c.initialize(json!({"workspace": {"applyEdit": true}}))
        .await;
    let plain = grid_scene();
    let tree = wrl_syntax::parse(plain.clone().into_bytes());
    let encoded = wrl_scene::encode::encode_tree(&tree, &Default::default());
    let coded =
        String::from_utf8(wrl_scene::edit::apply_edits(tree.text(), &encoded.edits)).unwrap();
    assert!(coded.contains("CodedIndexedFaceSet {"));
    c.open(URI, &coded).await;
    c.send(json!({"jsonrpc": "2.0", "id": 70, "method": "workspace/executeCommand", "params": {"command": "wrlc.decodeAll", "arguments": [URI], "workDoneToken": "decode-1"}})).await;
    c.answer("workspace/applyEdit", json!({"applied": true}))
        .await;
    let seen = until_response(&mut c, 70).await;
    assert!(
        seen.iter()
            .all(|m| m["method"] != "window/workDoneProgress/create"),
        "the client's token is used as it is"
    );
    assert_well_formed(
        &progress_of(&seen, &json!("decode-1")),
        "Decoding the document",
        "Done",
    );

    // From disk: reading, parsing, checking, decoding, each a step further.
    let dir = std::env::temp_dir().join(format!("wrl-lsp-progress-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("coded.wrl");
    std::fs::write(&path, &coded).unwrap();
    let file_uri = format!("file://{}", path.display());
    c.send(json!({"jsonrpc": "2.0", "id": 71, "method": "workspace/executeCommand", "params": {"command": "wrlc.analyzeFile", "arguments": [file_uri], "workDoneToken": 7}})).await;
    let seen = until_response(&mut c, 71).await;
    assert_eq!(seen.last().unwrap()["result"]["codedNodes"], 1, "{seen:?}");
    let values = progress_of(&seen, &json!(7));
    assert_well_formed(&values, "Analysing the file", "Analysed");
    let messages: Vec<&str> = values
        .iter()
        .filter_map(|v| v["message"].as_str())
        .collect();
    assert!(messages.contains(&"checking"), "{messages:?}");
    assert!(
        messages
            .iter()
            .any(|m| m.starts_with("decoding coded node")),
        "{messages:?}"
    );
}

#[tokio::test]
async fn a_cancelled_analysis_publishes_nothing() {
    let mut c = TestClient::start();
    c.initialize(json!({"window": {"workDoneProgress": true}}))
        .await;
    let dir = std::env::temp_dir().join(format!("wrl-lsp-cancel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.wrl");
    // An index out of range: an analysis that ran would publish an error.
    std::fs::write(&path, "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ 0 1 5 -1 ] } }\n").unwrap();
    let file_uri = format!("file://{}", path.display());
    c.send(json!({"jsonrpc": "2.0", "id": 80, "method": "workspace/executeCommand", "params": {"command": "wrlc.analyzeFile", "arguments": [file_uri]}})).await;
    let create = create_request(&mut c).await;
    let token = create["params"]["token"].clone();
    c.notify("window/workDoneProgress/cancel", json!({"token": token}))
        .await;
    c.request("workspace/symbol", json!({"query": ""})).await;
    c.send(json!({"jsonrpc": "2.0", "id": create["id"], "result": null}))
        .await;
    let seen = until_response(&mut c, 80).await;
    assert_eq!(seen.last().unwrap()["error"]["code"], -32800);
    assert!(seen
        .iter()
        .all(|m| m["method"] != "textDocument/publishDiagnostics"));
    assert_well_formed(
        &progress_of(&seen, &token),
        "Analysing the file",
        "Cancelled",
    );
    // Run again without a cancel, it does publish the error.
    c.send(json!({"jsonrpc": "2.0", "id": 81, "method": "workspace/executeCommand", "params": {"command": "wrlc.analyzeFile", "arguments": [file_uri]}})).await;
    c.answer("window/workDoneProgress/create", Value::Null)
        .await;
    let seen = until_response(&mut c, 81).await;
    assert_eq!(seen.last().unwrap()["result"]["errors"], 1);
    let published = seen
        .iter()
        .find(|m| m["method"] == "textDocument/publishDiagnostics")
        .expect("diagnostics");
    assert_eq!(published["params"]["diagnostics"][0]["code"], "index-range");
}
