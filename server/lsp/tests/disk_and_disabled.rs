//! Files analysed from disk (`wrlc.analyzeFile`, and `didSave` of a file that is not open),
//! and disabled code actions only for clients that can show them.

mod support;

use serde_json::{json, Value};
use support::{pos_of, TestClient};

fn temp_file(name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("wrl-lsp-disk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn file_uri(p: &std::path::Path) -> String {
    format!("file://{}", p.display())
}

/// One index out of range on line 3, and a coded node whose coordIndex is cut short.
const BROKEN: &str = "#VRML V2.0 utf8
Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] }
  coordIndex [ 0 1 7 -1 ] } }
Shape { geometry CodedIndexedFaceSet { version 1 coordIndex [ 3 ] coord Coordinate { point [ 0 0 0 ] } } }
";

#[tokio::test]
async fn analyze_file_reads_gzip_from_disk_and_publishes() {
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    let commands = init["capabilities"]["executeCommandProvider"]["commands"]
        .as_array()
        .unwrap()
        .clone();
    assert!(
        commands.contains(&json!("wrlc.analyzeFile")),
        "{commands:?}"
    );

    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    std::io::Write::write_all(&mut gz, BROKEN.as_bytes()).unwrap();
    let path = temp_file("big.wrz", &gz.finish().unwrap());
    let uri = file_uri(&path);
    let r = c
        .request(
            "workspace/executeCommand",
            json!({"command": "wrlc.analyzeFile", "arguments": [uri]}),
        )
        .await;
    let summary = &r["result"];
    assert_eq!(summary["gzip"], true, "{r}");
    assert_eq!(summary["textBytes"], BROKEN.len());
    assert_eq!(summary["codedNodes"], 1);
    let d = c.diagnostics(&uri).await;
    let codes: Vec<&str> = d["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap())
        .collect();
    assert!(
        codes.contains(&"index-range") && codes.contains(&"coded-decode"),
        "{d}"
    );
    let range = d["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["code"] == "index-range")
        .unwrap()["range"]
        .clone();
    assert_eq!(range["start"], json!({"line": 2, "character": 19}), "{d}");
    assert_eq!(summary["errors"].as_u64().unwrap() as usize, codes.len());

    // A missing file is an error response that names it.
    let r = c
        .request(
            "workspace/executeCommand",
            json!({"command": "wrlc.analyzeFile", "arguments": ["file:///no/such/file.wrl"]}),
        )
        .await;
    assert!(
        r["error"]["message"]
            .as_str()
            .unwrap()
            .contains("/no/such/file.wrl"),
        "{r}"
    );
}

#[tokio::test]
async fn saving_a_file_that_is_not_open_analyses_it_from_disk() {
    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    let path = temp_file("saved.wrl", BROKEN.as_bytes());
    let uri = file_uri(&path);
    c.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": uri}}),
    )
    .await;
    let d = c.diagnostics(&uri).await;
    assert_eq!(d["diagnostics"].as_array().unwrap().len(), 2, "{d}");
}

/// A mesh that USEs another node's Normal (a coded node holds its own attribute nodes): the
/// encode action exists, disabled with the reason.
const SHARED: &str = "#VRML V2.0 utf8
Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0, 1 1 0 ] } coordIndex [ 0 1 2 -1 ] normal DEF N Normal { vector [ 0 0 1 ] } normalIndex [ 0 0 0 -1 ] } }
Shape { geometry IndexedFaceSet { coord Coordinate { point [ 0 0 0, 1 0 0, 0 1 0, 1 1 0 ] } coordIndex [ 0 1 2 -1 1 3 2 -1 ] normal USE N normalIndex [ 0 0 0 -1 0 0 0 -1 ] } }
";

async fn actions(c: &mut TestClient) -> Vec<Value> {
    let uri = "file:///shared.wrl";
    c.open(uri, SHARED).await;
    let at = pos_of(SHARED, "IndexedFaceSet", 1);
    let r = c.request("textDocument/codeAction", json!({"textDocument": {"uri": uri}, "range": {"start": at, "end": at}, "context": {"diagnostics": []}})).await;
    r["result"].as_array().unwrap().clone()
}

#[tokio::test]
async fn disabled_actions_only_for_clients_that_show_them() {
    let mut c = TestClient::start();
    c.initialize(json!({"textDocument": {"codeAction": {"disabledSupport": true}}}))
        .await;
    let shown = actions(&mut c).await;
    let encode = shown
        .iter()
        .find(|a| a["title"] == "Encode IndexedFaceSet")
        .expect("the action, disabled");
    assert!(
        encode["disabled"]["reason"]
            .as_str()
            .unwrap()
            .contains("shared (USE)"),
        "{encode}"
    );
    assert!(encode.get("edit").is_none_or(|e| e.is_null()), "{encode}");

    let mut c = TestClient::start();
    c.initialize(json!({})).await;
    let offered = actions(&mut c).await;
    assert!(
        offered
            .iter()
            .all(|a| a.get("disabled").is_none_or(|d| d.is_null())),
        "{offered:?}"
    );
    assert!(
        !offered
            .iter()
            .any(|a| a["title"] == "Encode IndexedFaceSet"),
        "{offered:?}"
    );
}
