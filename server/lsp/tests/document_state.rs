//! `wrlc/documentState` over the protocol: the coded-node count of the latest version, as an
//! editor's status bar asks for it right after a change.

mod support;

use serde_json::json;
use support::{apply_lsp_edits, pos_of, TestClient};

const URI: &str = "file:///state.wrl";

/// Two plain meshes, each big enough that coding makes it smaller.
fn two_meshes() -> String {
    let (points, index) = support::quad_grid(7, (0.5, 0.25, 0.1));
    let mesh = |def: &str| {
        format!(
            "Shape {{ geometry DEF {def} IndexedFaceSet {{\n  coord Coordinate {{ point [ {points} ] }}\n  coordIndex [ {index} ]\n}} }}\n"
        )
    };
    format!("#VRML V2.0 utf8\n{}{}", mesh("A"), mesh("B"))
}

#[tokio::test]
async fn counts_the_coded_nodes_of_the_latest_version() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    let text = two_meshes();
    c.open(URI, &text).await;
    let state = |uri: &str| json!({"textDocument": {"uri": uri}});
    let r = c.request("wrlc/documentState", state(URI)).await;
    assert_eq!(r["result"], json!({"version": 1, "codedNodes": 0}), "{r}");

    // Encode all, applied as a client would, then asked at once: the answer is the new version's.
    let at = pos_of(&text, "IndexedFaceSet", 0);
    let r = c.request("textDocument/codeAction", json!({"textDocument": {"uri": URI}, "range": {"start": at, "end": at}, "context": {"diagnostics": []}})).await;
    let all = r["result"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["title"] == "Encode all")
        .cloned()
        .expect("an Encode all action");
    let coded = apply_lsp_edits(&text, all["edit"]["changes"][URI].as_array().unwrap());
    assert!(
        coded.contains("DEF A CodedIndexedFaceSet") && coded.contains("DEF B CodedIndexedFaceSet"),
        "{coded}"
    );
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [{"text": coded}]}),
    )
    .await;
    let r = c.request("wrlc/documentState", state(URI)).await;
    assert_eq!(r["result"], json!({"version": 2, "codedNodes": 2}), "{r}");

    // A document that is not open, and params without a URI: errors, not a guess.
    let r = c
        .request("wrlc/documentState", state("file:///other.wrl"))
        .await;
    assert!(
        r["error"]["message"].as_str().unwrap().contains("not open"),
        "{r}"
    );
    let r = c.request("wrlc/documentState", json!({})).await;
    assert_eq!(r["error"]["code"], -32602, "{r}");
}
