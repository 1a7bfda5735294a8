//! The server over an in-process pipe, spoken to in JSON-RPC as a client would: no editor.

mod support;

use std::time::Duration;

use serde_json::{json, Value};
use support::{apply_lsp_edits, pos_of, TestClient};

const URI: &str = "file:///scene.wrl";

const SCENE: &str = "#VRML V2.0 utf8
# A scene with one mistake: Box size has two numbers.
DEF Wheel Transform {
  translation 1 2 3
  children [
    Shape { geometry Box { size 1 2 } }
  ]
}
Group { children USE Wheel }
";

#[tokio::test]
async fn diagnostics_hover_folding_and_navigation() {
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-16");
    assert_eq!(
        init["capabilities"]["textDocumentSync"]["change"], 2,
        "incremental sync"
    );
    c.open(URI, SCENE).await;
    let d = c.diagnostics(URI).await;
    assert_eq!(d["version"], 1);
    let diags = d["diagnostics"].as_array().unwrap();
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["code"], "value-count");
    assert_eq!(diags[0]["severity"], 1);
    assert_eq!(diags[0]["range"]["start"], pos_of(SCENE, "1 2 }", 0));

    let hover = c
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "translation", 0)}),
        )
        .await;
    let md = hover["result"]["contents"]["value"].as_str().unwrap();
    assert!(
        md.starts_with("**translation** `SFVec3f` · exposedField · default `0 0 0`"),
        "{md}"
    );
    let hover = c
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "Wheel }", 0)}),
        )
        .await;
    let md = hover["result"]["contents"]["value"].as_str().unwrap();
    assert!(
        md.starts_with("USE **Wheel**: `Transform` node, defined at line 3"),
        "{md}"
    );

    let folds = c
        .request(
            "textDocument/foldingRange",
            json!({"textDocument": {"uri": URI}}),
        )
        .await;
    let folds: Vec<(u64, u64)> = folds["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            (
                f["startLine"].as_u64().unwrap(),
                f["endLine"].as_u64().unwrap(),
            )
        })
        .collect();
    assert!(
        folds.contains(&(2, 6)),
        "the Transform folds up to the line before its brace: {folds:?}"
    );
    assert!(folds.contains(&(4, 5)), "the children list: {folds:?}");

    let def = c
        .request(
            "textDocument/definition",
            json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "Wheel }", 0)}),
        )
        .await;
    assert_eq!(def["result"]["range"]["start"], pos_of(SCENE, "Wheel", 0));
    let refs = c.request("textDocument/references", json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "Wheel", 0), "context": {"includeDeclaration": true}})).await;
    assert_eq!(refs["result"].as_array().unwrap().len(), 2);
    let ren = c.request("textDocument/rename", json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "Wheel", 0), "newName": "Axle"})).await;
    assert_eq!(ren["result"]["changes"][URI].as_array().unwrap().len(), 2);
    let bad = c.request("textDocument/rename", json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "Wheel", 0), "newName": "1x"})).await;
    assert!(
        bad["error"]["message"]
            .as_str()
            .unwrap()
            .contains("not a valid VRML name"),
        "{bad}"
    );
    let syms = c
        .request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": URI}}),
        )
        .await;
    assert_eq!(syms["result"][0]["name"], "Wheel");
    assert_eq!(syms["result"][0]["detail"], "Transform");

    let comp = c
        .request(
            "textDocument/completion",
            json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "}\nGroup", 0)}),
        )
        .await;
    let labels: Vec<&str> = comp["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert!(
        labels.contains(&"rotation") && !labels.contains(&"translation"),
        "{labels:?}"
    );

    // Fix the mistake with an incremental change; diagnostics follow after the debounce.
    let at = pos_of(SCENE, "1 2 }", 0);
    let end = json!({"line": at["line"], "character": at["character"].as_u64().unwrap() + 3});
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [{"range": {"start": at, "end": end}, "text": "1 2 3"}]}),
    )
    .await;
    // A request right after the change sees it.
    let hover = c
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": URI}, "position": pos_of(SCENE, "Box {", 0)}),
        )
        .await;
    assert!(hover["result"]["contents"]["value"]
        .as_str()
        .unwrap()
        .starts_with("**Box**"));
    let d = c.diagnostics(URI).await;
    assert_eq!(d["version"], 2);
    assert_eq!(d["diagnostics"], json!([]));
}

/// VS Code's "Quick Fix..." asks only for `quickfix` actions, and only of servers that declare
/// the kind: the misspelled name's fix must come back, marked as the preferred one.
#[tokio::test]
async fn quick_fixes_are_declared_and_preferred() {
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    let kinds = &init["capabilities"]["codeActionProvider"]["codeActionKinds"];
    assert_eq!(
        kinds,
        &json!(["quickfix", "refactor.rewrite", "source"]),
        "{init}"
    );
    let text = "#VRML V2.0 utf8\nTransform { rotaton 0 1 0 1 }\n";
    c.open(URI, text).await;
    let diags = c.diagnostics(URI).await;
    let at = pos_of(text, "rotaton", 0);
    let r = c
        .request(
            "textDocument/codeAction",
            json!({"textDocument": {"uri": URI}, "range": {"start": at, "end": at},
                   "context": {"diagnostics": diags["diagnostics"], "only": ["quickfix"]}}),
        )
        .await;
    let actions = r["result"].as_array().expect("actions");
    let fix = actions
        .iter()
        .find(|a| a["title"] == "Change to 'rotation'")
        .unwrap_or_else(|| panic!("{r}"));
    assert_eq!(fix["kind"], "quickfix");
    assert_eq!(fix["isPreferred"], true);
    let fixed = apply_lsp_edits(text, fix["edit"]["changes"][URI].as_array().unwrap());
    assert!(fixed.contains("Transform { rotation 0 1 0 1 }"), "{fixed}");
}

#[tokio::test]
async fn errors_for_unknown_documents_and_bad_positions() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    let r = c.request("textDocument/hover", json!({"textDocument": {"uri": "file:///nowhere.wrl"}, "position": {"line": 0, "character": 0}})).await;
    assert!(
        r["error"]["message"].as_str().unwrap().contains("not open"),
        "{r}"
    );
    c.open(URI, SCENE).await;
    let r = c
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": URI}, "position": {"line": 999, "character": 999}}),
        )
        .await;
    assert_eq!(r["result"], Value::Null);
    let r = c
        .request(
            "textDocument/completion",
            json!({"textDocument": {"uri": URI}, "position": {"line": 2, "character": 9999}}),
        )
        .await;
    assert!(r["result"].is_array(), "{r}");
}

#[tokio::test]
async fn utf8_positions_and_pull_diagnostics_when_offered() {
    let mut c = TestClient::start();
    let caps = json!({"general": {"positionEncodings": ["utf-8", "utf-16"]}, "textDocument": {"diagnostic": {"dynamicRegistration": false}}});
    let init = c.initialize(caps).await;
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-8");
    assert_eq!(
        init["capabilities"]["diagnosticProvider"]["identifier"],
        "wrlc"
    );
    let text = "#VRML V2.0 utf8\nWorldInfo { title \"é𝄞\" infx [ ] }\n";
    c.open(URI, text).await;
    let r = c
        .request(
            "textDocument/diagnostic",
            json!({"textDocument": {"uri": URI}}),
        )
        .await;
    let items = r["result"]["items"].as_array().unwrap();
    assert_eq!(items.len(), 1);
    assert_eq!(items[0]["code"], "unknown-field");
    // UTF-8 columns count bytes: é is 2, 𝄞 is 4.
    let line = "WorldInfo { title \"é𝄞\" ";
    assert_eq!(
        items[0]["range"]["start"],
        json!({"line": 1, "character": line.len()})
    );
    // Nothing is pushed to a client that pulls.
    let _ = c.request("shutdown", Value::Null).await;
    assert!(
        !c.notifications
            .iter()
            .any(|n| n["method"] == "textDocument/publishDiagnostics"),
        "{:?}",
        c.notifications
    );
}

#[tokio::test]
async fn many_quick_changes_apply_in_order() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    c.open(URI, "#VRML V2.0 utf8\nWorldInfo { info [ ] }\n")
        .await;
    let _ = c.diagnostics(URI).await;
    // Type `"abc…"` one character at a time inside the brackets.
    let word = "\"hello world\" ";
    for (i, ch) in word.chars().enumerate() {
        let col = "WorldInfo { info [ ".len() + i;
        let p = json!({"line": 1, "character": col});
        c.notify("textDocument/didChange", json!({"textDocument": {"uri": URI, "version": 2 + i}, "contentChanges": [{"range": {"start": p, "end": p}, "text": ch.to_string()}]})).await;
    }
    let last = 1 + word.len();
    let d = c.diagnostics(URI).await;
    assert_eq!(
        d["version"], last,
        "only the last version is published after the debounce"
    );
    assert_eq!(d["diagnostics"], json!([]));
    let syms = c
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": URI}, "position": {"line": 1, "character": 13}}),
        )
        .await;
    assert!(
        syms["result"]["contents"]["value"]
            .as_str()
            .unwrap()
            .starts_with("**info** `MFString`"),
        "{syms}"
    );
}

/// A 6 × 6 grid of quads in a Shape: big enough that coding makes it smaller.
fn grid_scene() -> String {
    let (points, index) = support::quad_grid(7, (0.5, 0.25, 0.1));
    format!(
        "#VRML V2.0 utf8\n# comment kept\nShape {{\n  geometry DEF G IndexedFaceSet {{\n    coord Coordinate {{ point [ {points} ] }}\n    coordIndex [ {index} ]\n  }}\n}}\n"
    )
}

#[tokio::test]
async fn encode_action_round_trip_through_the_protocol() {
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    assert_eq!(
        init["capabilities"]["executeCommandProvider"]["commands"],
        json!([
            "wrlc.encodeAll",
            "wrlc.decodeAll",
            "wrlc.analyzeFile",
            "wrlc.encode",
            "wrlc.decode"
        ])
    );
    assert!(init["capabilities"]["codeActionProvider"].is_object());
    assert_eq!(init["capabilities"]["textDocumentSync"]["save"], true);
    let text = grid_scene();
    c.open(URI, &text).await;
    assert_eq!(c.diagnostics(URI).await["diagnostics"], json!([]));
    let at = pos_of(&text, "IndexedFaceSet", 0);
    let r = c.request("textDocument/codeAction", json!({"textDocument": {"uri": URI}, "range": {"start": at, "end": at}, "context": {"diagnostics": []}})).await;
    let actions = r["result"].as_array().unwrap();
    let titles: Vec<&str> = actions
        .iter()
        .map(|a| a["title"].as_str().unwrap())
        .collect();
    assert_eq!(titles, ["Encode IndexedFaceSet", "Encode all"], "{r}");
    let edits = actions[0]["edit"]["changes"][URI].as_array().unwrap();
    let coded = apply_lsp_edits(&text, edits);
    assert!(
        coded.contains("DEF G CodedIndexedFaceSet")
            && coded.contains("PROTO CodedIndexedFaceSet")
            && coded.contains("# comment kept"),
        "{coded}"
    );
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [{"text": coded}]}),
    )
    .await;
    let d = c.diagnostics(URI).await;
    assert_eq!(d["version"], 2);
    assert_eq!(d["diagnostics"], json!([]));
    // Saved: every coded node is decoded too, and this one decodes.
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": URI}}),
    )
    .await;
    let d = c.diagnostics(URI).await;
    assert_eq!(d["diagnostics"], json!([]));
    // On the coded node: decode it, back to a plain file without the declarations.
    let at = pos_of(&coded, "CodedIndexedFaceSet {", 0);
    let r = c.request("textDocument/codeAction", json!({"textDocument": {"uri": URI}, "range": {"start": at, "end": at}, "context": {"diagnostics": []}})).await;
    let decode = r["result"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["title"] == "Decode node")
        .cloned()
        .expect("a decode action");
    let back = apply_lsp_edits(&coded, decode["edit"]["changes"][URI].as_array().unwrap());
    assert!(!back.contains("Coded") && !back.contains("PROTO"), "{back}");
}

#[tokio::test]
async fn settings_from_configuration_and_commands_through_apply_edit() {
    let mut c = TestClient::start();
    c.initialize(json!({"workspace": {"configuration": true, "applyEdit": true}}))
        .await;
    // The delta predictor: no `pred 1` in the coded node (`pred 0` is the default, not written)
    // says the setting was read; the default picks parallelogram here.
    let asked = c
        .answer("workspace/configuration", json!([{"predictor": "delta"}]))
        .await;
    assert_eq!(asked["items"][0]["section"], "wrlc");
    let text = grid_scene();
    c.open(URI, &text).await;
    let at = pos_of(&text, "IndexedFaceSet", 0);
    let params = json!({"textDocument": {"uri": URI}, "range": {"start": at, "end": at}, "context": {"diagnostics": []}});
    let inserted = |r: &Value| -> String {
        let first = &r["result"][0];
        assert_eq!(first["title"], "Encode IndexedFaceSet", "{r}");
        first["edit"]["changes"][URI]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["newText"].as_str().unwrap().to_string())
            .collect()
    };
    // The settings are stored once the answer has arrived, which races with the next request.
    let mut r = Value::Null;
    for _ in 0..50 {
        r = c.request("textDocument/codeAction", params.clone()).await;
        if !inserted(&r).contains("pred 1") {
            break;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    assert!(!inserted(&r).contains("pred 1"), "{r}");
    // Back to the defaults after a change of configuration.
    c.notify("workspace/didChangeConfiguration", json!({"settings": {}}))
        .await;
    c.answer("workspace/configuration", json!([null])).await;
    for _ in 0..50 {
        r = c.request("textDocument/codeAction", params.clone()).await;
        if inserted(&r).contains("pred 1") {
            break;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    // The default picks parallelogram prediction for this smooth grid.
    assert!(inserted(&r).contains("pred 1"), "{r}");
    // The command asks the client to apply the edit.
    c.send(json!({"jsonrpc": "2.0", "id": 99, "method": "workspace/executeCommand", "params": {"command": "wrlc.encodeAll", "arguments": [URI]}})).await;
    let applied = c
        .answer("workspace/applyEdit", json!({"applied": true}))
        .await;
    let coded = apply_lsp_edits(&text, applied["edit"]["changes"][URI].as_array().unwrap());
    assert!(coded.contains("DEF G CodedIndexedFaceSet"), "{coded}");
    let r = c
        .request(
            "workspace/executeCommand",
            json!({"command": "wrlc.decodeAll", "arguments": [URI]}),
        )
        .await;
    assert!(
        r["error"]["message"]
            .as_str()
            .unwrap()
            .contains("no coded node"),
        "{r}"
    );

    // wrlc.encode codes the nodes in a range; outside any node it says so; without a range
    // it is a bad request.
    let range = json!({"start": at, "end": at});
    c.send(json!({"jsonrpc": "2.0", "id": 100, "method": "workspace/executeCommand", "params": {"command": "wrlc.encode", "arguments": [URI, range]}})).await;
    let applied = c
        .answer("workspace/applyEdit", json!({"applied": true}))
        .await;
    let coded = apply_lsp_edits(&text, applied["edit"]["changes"][URI].as_array().unwrap());
    assert!(
        coded.contains("DEF G CodedIndexedFaceSet") && coded.contains("PROTO CodedIndexedFaceSet"),
        "{coded}"
    );
    let header = json!({"start": {"line": 0, "character": 1}, "end": {"line": 0, "character": 2}});
    let r = c
        .request(
            "workspace/executeCommand",
            json!({"command": "wrlc.encode", "arguments": [URI, header]}),
        )
        .await;
    assert!(
        r["error"]["message"]
            .as_str()
            .unwrap()
            .contains("no node to encode"),
        "{r}"
    );
    let r = c
        .request(
            "workspace/executeCommand",
            json!({"command": "wrlc.decode", "arguments": [URI]}),
        )
        .await;
    assert_eq!(r["error"]["code"], -32602, "{r}");
}
