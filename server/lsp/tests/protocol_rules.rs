//! What the protocol asks of a server in edge cases: `$/` requests it does not know are
//! answered with MethodNotFound (such notifications are ignored), and a `didOpen` it cannot
//! use is reported with `window/logMessage`.

mod support;

use std::time::Duration;

use serde_json::{json, Value};
use support::TestClient;

/// Messages until the response to `id`.
async fn until_response(c: &mut TestClient, id: i64) -> Vec<Value> {
    let mut seen = std::mem::take(&mut c.notifications);
    loop {
        let msg = tokio::time::timeout(Duration::from_secs(10), c.receive())
            .await
            .expect("a message in time");
        let done = msg["id"] == id && msg.get("method").is_none();
        seen.push(msg);
        if done {
            return seen;
        }
    }
}

#[tokio::test]
async fn unknown_dollar_requests_get_method_not_found_and_notifications_nothing() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    c.notify("$/somethingNew", json!({"x": 1})).await;
    c.send(json!({"jsonrpc": "2.0", "id": 41, "method": "$/somethingNew", "params": {}}))
        .await;
    let seen = until_response(&mut c, 41).await;
    // Only the answer to the request: the notification had none.
    assert_eq!(seen.len(), 1, "{seen:?}");
    assert_eq!(seen[0]["error"]["code"], -32601);
    // An unknown request without the prefix is MethodNotFound too, as before.
    let r = c.request("wrlc/noSuchThing", json!({})).await;
    assert_eq!(r["error"]["code"], -32601);
}

#[tokio::test]
async fn a_did_open_that_cannot_be_used_is_logged() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    // Another language: logged, and not opened.
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": "file:///notes.json", "languageId": "json", "version": 1, "text": "{}"}}),
    )
    .await;
    // Parameters that do not decode (a version that is not a number).
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": "file:///a.wrl", "languageId": "vrml", "version": "one", "text": "#VRML V2.0 utf8\n"}}),
    )
    .await;
    let r = c
        .request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": "file:///notes.json"}}),
        )
        .await;
    assert!(
        r["error"]["message"].as_str().unwrap().contains("not open"),
        "{r}"
    );
    // The log of the languageId may be written after that answer: wait for both.
    let mut logs: Vec<String> = Vec::new();
    let mut pending = std::mem::take(&mut c.notifications);
    while logs.len() < 2 {
        let msg = match pending.pop() {
            Some(m) => m,
            None => tokio::time::timeout(Duration::from_secs(10), c.receive())
                .await
                .expect("the logs in time"),
        };
        if msg["method"] == "window/logMessage" {
            assert_eq!(msg["params"]["type"], 2, "a warning");
            logs.push(msg["params"]["message"].as_str().unwrap().to_string());
        }
    }
    assert_eq!(logs.len(), 2, "{logs:?}");
    assert!(
        logs.iter()
            .any(|l| l.contains("file:///notes.json") && l.contains("json")),
        "{logs:?}"
    );
    assert!(
        logs.iter()
            .any(|l| l.contains("file:///a.wrl") && l.contains("version")),
        "{logs:?}"
    );
    let r = c
        .request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": "file:///a.wrl"}}),
        )
        .await;
    assert!(r["error"].is_object(), "{r}");
}
