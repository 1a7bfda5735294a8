//! Semantic tokens, document links, selection ranges and workspace symbols through the
//! protocol, on the sample scene and small scenes written for each case.

mod support;

use serde_json::{json, Value};
use support::{offset_of, pos_of, TestClient};

const SAMPLE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../samples/sample.wrl"
));
const URI: &str = "file:///scenes/sample.wrl";

/// One decoded semantic token: its text, type and modifier names.
#[derive(Debug, Clone, PartialEq)]
struct Tok {
    text: String,
    start: usize,
    ty: String,
    modifiers: Vec<String>,
}

/// The tokens of a `semanticTokens` result, with the legend the server declared.
fn decode_tokens(text: &str, result: &Value, legend: &Value) -> Vec<Tok> {
    let types: Vec<&str> = legend["tokenTypes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    let mods: Vec<&str> = legend["tokenModifiers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    let data: Vec<u64> = result["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_u64().unwrap())
        .collect();
    assert_eq!(data.len() % 5, 0);
    let (mut line, mut col) = (0, 0);
    data.chunks(5)
        .map(|d| {
            if d[0] > 0 {
                line += d[0];
                col = d[1];
            } else {
                col += d[1];
            }
            let start = offset_of(text, &json!({"line": line, "character": col}));
            let end = offset_of(text, &json!({"line": line, "character": col + d[2]}));
            Tok {
                text: text[start..end].to_string(),
                start,
                ty: types[d[3] as usize].to_string(),
                modifiers: (0..mods.len())
                    .filter(|i| d[4] & (1 << i) != 0)
                    .map(|i| mods[i].to_string())
                    .collect(),
            }
        })
        .collect()
}

#[tokio::test]
async fn semantic_tokens_colour_names_by_what_they_are() {
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    let provider = &init["capabilities"]["semanticTokensProvider"];
    assert_eq!(provider["range"], true, "{provider}");
    assert_eq!(provider["full"], true, "{provider}");
    let legend = provider["legend"].clone();
    c.open(URI, SAMPLE).await;
    let full = c
        .request(
            "textDocument/semanticTokens/full",
            json!({"textDocument": {"uri": URI}}),
        )
        .await;
    let toks = decode_tokens(SAMPLE, &full["result"], &legend);
    let of = |text: &str| -> Vec<&Tok> { toks.iter().filter(|t| t.text == text).collect() };
    // DEF names are declared variables, their USEs variables.
    let shiny = of("Shiny");
    assert_eq!(shiny.len(), 2, "{shiny:?}");
    assert_eq!(shiny[0].ty, "variable");
    assert_eq!(shiny[0].modifiers, ["declaration", "definition"]);
    assert_eq!(
        (shiny[1].ty.as_str(), shiny[1].modifiers.len()),
        ("variable", 0)
    );
    assert_eq!(
        toks.iter()
            .find(|t| t.start + 4 == shiny[1].start)
            .map(|t| t.ty.as_str()),
        Some("keyword"),
        "USE"
    );
    // The PROTO: a class where declared and where instantiated.
    let marker = of("Marker");
    assert_eq!(marker.len(), 5, "one declaration and four instances");
    assert!(marker.iter().all(|t| t.ty == "class"));
    assert!(marker[0].modifiers.contains(&"declaration".to_string()));
    // Its interface field `height`: declared, the IS target and the instances' fields are
    // parameters; Cylinder's own `height` field is a property.
    let heights = of("height");
    let decl_at = SAMPLE.find("SFFloat height").unwrap() + "SFFloat ".len();
    let is_at = SAMPLE.find("IS height").unwrap() + "IS ".len();
    let cylinder_at = SAMPLE.find("height IS height").unwrap();
    let instance_at = SAMPLE.find("0.2 height 1.5").unwrap() + "0.2 ".len();
    let at = |start: usize| heights.iter().find(|t| t.start == start).copied().unwrap();
    assert_eq!(at(decl_at).ty, "parameter");
    assert_eq!(at(decl_at).modifiers, ["declaration"]);
    assert_eq!(at(is_at).ty, "parameter");
    assert_eq!(at(instance_at).ty, "parameter");
    assert_eq!(at(cylinder_at).ty, "property");
    // Built-in node types are types of the default library, ROUTE ends variables and events.
    assert!(of("Transform")
        .iter()
        .all(|t| t.ty == "type" && t.modifiers == ["defaultLibrary"]));
    assert_eq!(of("fraction_changed")[0].ty, "property");
    assert_eq!(of("Clock")[1].ty, "variable");
    // Numbers and strings are left to the grammar.
    assert!(toks.iter().all(|t| !t
        .text
        .starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '"')));
    // In text order, with no overlap.
    assert!(toks
        .windows(2)
        .all(|w| w[0].start + w[0].text.len() <= w[1].start));

    // A range: exactly the full result's tokens that lie in it.
    let from = pos_of(SAMPLE, "PROTO Marker", 0);
    let to = pos_of(SAMPLE, "# Terrain", 0);
    let ranged = c
        .request(
            "textDocument/semanticTokens/range",
            json!({"textDocument": {"uri": URI}, "range": {"start": from, "end": to}}),
        )
        .await;
    let some = decode_tokens(SAMPLE, &ranged["result"], &legend);
    let (a, b) = (offset_of(SAMPLE, &from), offset_of(SAMPLE, &to));
    let expected: Vec<Tok> = toks
        .iter()
        .filter(|t| t.start >= a && t.start < b)
        .cloned()
        .collect();
    assert!(!some.is_empty());
    assert_eq!(some, expected);
}

#[tokio::test]
async fn a_capitalised_interface_field_and_a_coded_node() {
    let text = "#VRML V2.0 utf8
PROTO CodedIndexedFaceSet [ field SFInt32 Bits 8 ] { IndexedFaceSet { } }
PROTO Lamp [ field SFColor Tint 1 1 0 ] { PointLight { color IS Tint } }
Lamp { Tint 0 0 1 }
Shape { geometry CodedIndexedFaceSet { Bits 6 } }
Shape { geometry IndexedFaceSet { } }
";
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    let legend = init["capabilities"]["semanticTokensProvider"]["legend"].clone();
    c.open("file:///t.wrl", text).await;
    let r = c
        .request(
            "textDocument/semanticTokens/full",
            json!({"textDocument": {"uri": "file:///t.wrl"}}),
        )
        .await;
    let toks = decode_tokens(text, &r["result"], &legend);
    let tint: Vec<&Tok> = toks.iter().filter(|t| t.text == "Tint").collect();
    assert_eq!(tint.len(), 3);
    assert!(tint.iter().all(|t| t.ty == "parameter"), "{tint:?}");
    let coded: Vec<&Tok> = toks
        .iter()
        .filter(|t| t.text == "CodedIndexedFaceSet")
        .collect();
    assert_eq!(coded.len(), 2);
    assert!(
        coded
            .iter()
            .all(|t| t.modifiers.contains(&"coded".to_string())),
        "{coded:?}"
    );
    let plain = toks
        .iter()
        .find(|t| t.text == "IndexedFaceSet" && t.start > text.find("Shape").unwrap() + 60);
    assert!(!plain.unwrap().modifiers.contains(&"coded".to_string()));
}

#[tokio::test]
async fn document_links_for_urls_and_externprotos() {
    let text = r##"#VRML V2.0 utf8
EXTERNPROTO Lamp [ field SFColor c ] [ "../lib/lamps.wrl#Lamp" "urn:example:lamp" ]
Inline { url "rooms/hall.wrl" }
Anchor { url "#Entrance" children [] }
Shape { appearance Appearance { texture ImageTexture { url [ "tex/brick wall.png" "data:image/png;base64,AA" ] } } }
Sound { source AudioClip { url "http://example.org/bell.wav" } }
Script { url "javascript: function initialize() {}" }
"##;
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    assert!(init["capabilities"]["documentLinkProvider"].is_object());
    let uri = "file:///home/me/scenes/city.wrl";
    c.open(uri, text).await;
    let r = c
        .request(
            "textDocument/documentLink",
            json!({"textDocument": {"uri": uri}}),
        )
        .await;
    let links: Vec<(String, String)> = r["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| {
            let a = offset_of(text, &l["range"]["start"]);
            let b = offset_of(text, &l["range"]["end"]);
            (
                text[a..b].to_string(),
                l["target"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let expected = [
        (
            "../lib/lamps.wrl#Lamp",
            "file:///home/me/lib/lamps.wrl#Lamp",
        ),
        ("rooms/hall.wrl", "file:///home/me/scenes/rooms/hall.wrl"),
        ("#Entrance", "file:///home/me/scenes/city.wrl#Entrance"),
        (
            "tex/brick wall.png",
            "file:///home/me/scenes/tex/brick%20wall.png",
        ),
        ("http://example.org/bell.wav", "http://example.org/bell.wav"),
    ];
    let expected: Vec<(String, String)> = expected
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    assert_eq!(links, expected);
}

#[tokio::test]
async fn selection_ranges_grow_from_the_token_to_the_file() {
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    assert_eq!(init["capabilities"]["selectionRangeProvider"], true);
    c.open(URI, SAMPLE).await;
    let at = pos_of(SAMPLE, "0.25 }", 0);
    let r = c
        .request(
            "textDocument/selectionRange",
            json!({"textDocument": {"uri": URI}, "positions": [at]}),
        )
        .await;
    let mut shown = Vec::new();
    let mut range = &r["result"][0];
    while range.is_object() {
        let a = offset_of(SAMPLE, &range["range"]["start"]);
        let b = offset_of(SAMPLE, &range["range"]["end"]);
        shown.push(&SAMPLE[a..b]);
        range = &range["parent"];
    }
    assert_eq!(shown[0], "0.25");
    assert_eq!(shown[1], "radius 0.25");
    assert_eq!(shown[2], "{ radius 0.25 }");
    assert_eq!(shown[3], "Sphere { radius 0.25 }");
    assert_eq!(shown[4], "geometry Sphere { radius 0.25 }");
    assert!(shown.iter().any(|s| s.starts_with("PROTO Marker [")));
    assert_eq!(*shown.last().unwrap(), SAMPLE);
    // Each range lies inside the next.
    for w in shown.windows(2) {
        assert!(w[1].len() > w[0].len() && w[1].contains(w[0]), "{w:?}");
    }
}

#[tokio::test]
async fn workspace_symbols_across_open_documents() {
    let mut c = TestClient::start();
    let init = c.initialize(json!({})).await;
    assert_eq!(init["capabilities"]["workspaceSymbolProvider"], true);
    c.open(URI, SAMPLE).await;
    let other = "file:///scenes/other.wrl";
    c.open(other, "#VRML V2.0 utf8\nDEF SpinningTop Transform { }\n")
        .await;
    let r = c
        .request("workspace/symbol", json!({"query": "SPIN"}))
        .await;
    let found: Vec<(String, String, u64)> = r["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["name"].as_str().unwrap().to_string(),
                s["location"]["uri"].as_str().unwrap().to_string(),
                s["location"]["range"]["start"]["line"].as_u64().unwrap(),
            )
        })
        .collect();
    let line_of = |needle: &str| pos_of(SAMPLE, needle, 0)["line"].as_u64().unwrap();
    assert_eq!(
        found,
        [
            ("Spin".to_string(), URI.to_string(), line_of("DEF Spin ")),
            ("SpinningTop".to_string(), other.to_string(), 1),
            (
                "TorusSpin".to_string(),
                URI.to_string(),
                line_of("DEF TorusSpin")
            ),
        ]
    );
    // The PROTO is a class; letters in order find it too.
    let r = c.request("workspace/symbol", json!({"query": "mkr"})).await;
    let first = &r["result"][0];
    assert_eq!(first["name"], "Marker", "{r}");
    assert_eq!(first["kind"], 5);
    // Closed documents are not searched.
    c.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": other}}),
    )
    .await;
    let r = c
        .request("workspace/symbol", json!({"query": "SpinningTop"}))
        .await;
    assert_eq!(r["result"], json!([]), "{r}");
}
