//! Node completions come as snippets (braces and the usual fields as tab stops) for clients
//! that take snippets, and as plain names for the others.

mod support;

use serde_json::{json, Value};
use support::TestClient;

const URI: &str = "file:///complete.wrl";
const TEXT: &str = "#VRML V2.0 utf8\nGroup { children [ Sh ] }\n";

async fn shape_item(capabilities: Value) -> Value {
    let mut c = TestClient::start();
    c.initialize(capabilities).await;
    c.open(URI, TEXT).await;
    let at = TEXT.find("Sh ").unwrap() + 2 - TEXT.find('\n').unwrap() - 1;
    let r = c
        .request(
            "textDocument/completion",
            json!({"textDocument": {"uri": URI}, "position": {"line": 1, "character": at}}),
        )
        .await;
    let items = r["result"].as_array().expect("completion items").clone();
    items
        .into_iter()
        .find(|i| i["label"] == "Shape")
        .expect("Shape is offered")
}

#[tokio::test]
async fn node_snippets_only_for_clients_that_take_them() {
    let item = shape_item(
        json!({"textDocument": {"completion": {"completionItem": {"snippetSupport": true}}}}),
    )
    .await;
    assert_eq!(item["insertTextFormat"], 2, "{item}");
    let text = item["textEdit"]["newText"].as_str().unwrap();
    assert!(
        text.starts_with("Shape {\n\tappearance Appearance {")
            && text.contains("geometry ${2:Box} { $0 }")
            && text.ends_with("\n}"),
        "{text}"
    );
    // The snippet replaces the partial name typed so far.
    assert_eq!(
        item["textEdit"]["range"]["start"]["character"],
        TEXT.lines().nth(1).unwrap().find("Sh").unwrap()
    );

    let plain = shape_item(json!({})).await;
    assert_eq!(plain["textEdit"]["newText"], "Shape");
    assert!(
        plain.get("insertTextFormat").is_none_or(Value::is_null),
        "{plain}"
    );
}
