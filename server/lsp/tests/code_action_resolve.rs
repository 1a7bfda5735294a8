//! Code actions on big documents and big nodes, for clients that resolve an action's edit when
//! it is picked: the actions come without edits, and `codeAction/resolve` makes exactly the
//! edits a client that does not resolve gets at once; an action offered for an older version
//! is not resolved.

mod support;

use serde_json::{json, Value};
use support::{apply_lsp_edits, pos_of, TestClient};

const URI: &str = "file:///big.wrl";

/// A scene of a few IndexedFaceSets of more than 1 MB each (wrl_lsp::code_actions::DEFER_ABOVE).
fn big_scene() -> String {
    String::from_utf8(wrl_scenegen::ifs_scene(5_000_000, 3)).unwrap()
}

async fn actions_at(c: &mut TestClient, text: &str, needle: &str) -> Vec<Value> {
    let at = pos_of(text, needle, 0);
    let r = c.request("textDocument/codeAction", json!({"textDocument": {"uri": URI}, "range": {"start": at, "end": at}, "context": {"diagnostics": []}})).await;
    r["result"]
        .as_array()
        .unwrap_or_else(|| panic!("{r}"))
        .clone()
}

fn titled<'a>(actions: &'a [Value], title: &str) -> &'a Value {
    actions
        .iter()
        .find(|a| a["title"] == title)
        .unwrap_or_else(|| panic!("no {title:?} in {actions:?}"))
}

/// The edit of the action `title` at `needle`, as a client that does not resolve gets it.
async fn given_at_once(text: &str, needle: &str, title: &str) -> Value {
    let mut eager = TestClient::start();
    eager.initialize(json!({})).await;
    eager.open(URI, text).await;
    let given = actions_at(&mut eager, text, needle).await;
    let edit = titled(&given, title)["edit"].clone();
    assert!(edit.is_object(), "{given:?}");
    edit
}

#[tokio::test]
async fn big_actions_are_resolved_to_the_edits_given_at_once_otherwise() {
    let text = big_scene();
    let starts: Vec<usize> = text
        .match_indices("IndexedFaceSet {")
        .map(|(i, _)| i)
        .collect();
    let node_len = starts.get(1).copied().unwrap_or(text.len()) - starts[0];
    assert!(
        node_len > wrl_lsp::code_actions::DEFER_ABOVE,
        "the first mesh is big: {node_len} bytes"
    );

    let mut lazy = TestClient::start();
    let init = lazy.initialize(json!({"textDocument": {"codeAction": {"dataSupport": true, "resolveSupport": {"properties": ["edit"]}}}})).await;
    assert_eq!(
        init["capabilities"]["codeActionProvider"]["resolveProvider"], true,
        "{init}"
    );
    lazy.open(URI, &text).await;
    let offered = actions_at(&mut lazy, &text, "IndexedFaceSet {").await;
    let encode = titled(&offered, "Encode IndexedFaceSet");
    assert!(
        encode.get("edit").is_none() && encode["data"]["wrlc"]["kind"] == "encode",
        "{encode}"
    );
    assert!(titled(&offered, "Encode all").get("edit").is_none());

    let given_edit = &given_at_once(&text, "IndexedFaceSet {", "Encode IndexedFaceSet").await;

    let resolved = lazy.request("codeAction/resolve", encode.clone()).await;
    assert_eq!(
        &resolved["result"]["edit"], given_edit,
        "the resolved edit is the one given at once"
    );
    let coded = apply_lsp_edits(
        &text,
        resolved["result"]["edit"]["changes"][URI]
            .as_array()
            .unwrap(),
    );
    assert_eq!(
        coded.matches("CodedIndexedFaceSet {").count(),
        1,
        "one node coded"
    );
    assert!(wrl_scene::check(&wrl_syntax::parse(coded.into_bytes()))
        .iter()
        .all(|d| d.severity != wrl_scene::Severity::Error));

    // "Encode all", resolved, codes every mesh.
    let all = lazy
        .request("codeAction/resolve", titled(&offered, "Encode all").clone())
        .await;
    let coded_all = apply_lsp_edits(
        &text,
        all["result"]["edit"]["changes"][URI].as_array().unwrap(),
    );
    assert_eq!(
        coded_all.matches("CodedIndexedFaceSet {").count(),
        text.matches("IndexedFaceSet {").count()
    );

    // After an edit the offered action is out of date.
    lazy.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [{"range": {"start": {"line": 1, "character": 0}, "end": {"line": 1, "character": 0}}, "text": "# edited\n"}]}),
    )
    .await;
    let stale = lazy.request("codeAction/resolve", encode.clone()).await;
    assert_eq!(stale["error"]["code"], -32801, "{stale}");
}

/// A version 3 mesh is small text for what it decodes to: the decode of a mesh whose `data`
/// alone is far under 1 MB still comes deferred (it made one request take 166 ms), and
/// resolves to the edit a client that does not resolve gets at once.
#[tokio::test]
async fn a_dense_version_3_mesh_is_decoded_when_resolved() {
    let plain = wrl_scenegen::ifs_scene(5_000_000, 3);
    let tree = wrl_syntax::parse(plain);
    let options = wrl_scene::encode::EncodeOptions {
        format: wrl_scene::encode::MeshFormat::Version3,
        ..Default::default()
    };
    let encoded = wrl_scene::encode::encode_selection(&tree, &options, None);
    let text = String::from_utf8(wrl_scene::edit::apply_edits(tree.text(), &encoded.edits))
        .expect("ASCII");
    let first = text.find("CodedIndexedFaceSet {").expect("a coded mesh");
    let node_len = text[first + 1..]
        .find("CodedIndexedFaceSet {")
        .map_or(text.len() - first, |n| n + 1);
    assert!(
        node_len < wrl_lsp::code_actions::DEFER_ABOVE,
        "the first coded mesh is under the limit as text: {node_len} bytes"
    );

    let mut lazy = TestClient::start();
    lazy.initialize(json!({"textDocument": {"codeAction": {"dataSupport": true, "resolveSupport": {"properties": ["edit"]}}}})).await;
    lazy.open(URI, &text).await;
    let offered = actions_at(&mut lazy, &text, "CodedIndexedFaceSet {").await;
    let decode = titled(&offered, "Decode node");
    assert!(
        decode.get("edit").is_none() && decode["data"]["wrlc"]["kind"] == "decode",
        "{decode}"
    );

    let given_edit = &given_at_once(&text, "CodedIndexedFaceSet {", "Decode node").await;
    let resolved = lazy.request("codeAction/resolve", decode.clone()).await;
    assert_eq!(&resolved["result"]["edit"], given_edit);
}
