//! The editor packages in editors/: the VS Code extension's manifest against the server (its
//! settings and commands), its grammar, language configuration and packaging metadata, the
//! grammar's scopes under VS Code's tokenizer (editors/vscode/test/grammar.js), and its smoke
//! test (its platform package is tests/vscode_bundle); and the Neovim plugin driven by headless
//! Neovim through
//! tests/editors/neovim/plugin_test.lua, coding and decoding the sample scene.
//!
//! The tests that need Node (with editors/vscode/node_modules, which tests/e2e/setup.sh
//! installs) or Neovim are skipped without them, except under CI (`CI` set), where a missing
//! tool is a failure.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{json, Map, Value};
use wrl_lsp::commands::Command as ServerCommand;
use wrl_lsp::settings::{Settings, SETTINGS};

// Only its `tool` is used here.
#[allow(dead_code)]
mod editor_client;
use editor_client::tool;

/// Settings of the extension itself, which the server does not read.
const CLIENT_SETTINGS: [&str; 3] = ["wrlc.server.path", "wrlc.preview.xite", "wrlc.trace.server"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn vscode_dir() -> PathBuf {
    root().join("editors/vscode")
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{} is not JSON: {e}", path.display()))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// editors/vscode/node_modules, as `npm ci` leaves it; a panic under CI when it is missing.
fn node_modules() -> bool {
    let dir = vscode_dir().join("node_modules");
    let present = [
        "@vscode/vsce",
        "vscode-languageclient",
        "vscode-textmate",
        "vscode-oniguruma",
        "tm-grammars",
    ]
    .iter()
    .all(|package| dir.join(package).join("package.json").is_file());
    if !present {
        if std::env::var_os("CI").is_some() {
            panic!(
                "{} is missing; tests/e2e/setup.sh runs npm ci there",
                dir.display()
            );
        }
        eprintln!(
            "skipping: no {} (run npm ci in editors/vscode)",
            dir.display()
        );
    }
    present
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wrlc-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn get<'a>(v: &'a Value, path: &str) -> &'a Value {
    path.split('.').fold(v, |v, k| {
        v.get(k)
            .unwrap_or_else(|| panic!("package.json has no {path}"))
    })
}

/// A quoted value of the root Cargo.toml's `[workspace.package]` (license, repository).
fn workspace_value(key: &str) -> String {
    let cargo = read(&root().join("Cargo.toml"));
    let line = cargo
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{key} =")))
        .unwrap_or_else(|| panic!("no {key} in the root Cargo.toml"));
    line.split('"')
        .nth(1)
        .unwrap_or_else(|| panic!("{key} is not quoted"))
        .to_string()
}

/// The `wrlc.*` properties of `contributes.configuration` (an object or a list of them).
fn configuration_properties(manifest: &Value) -> Map<String, Value> {
    let configuration = get(manifest, "contributes.configuration");
    let sections: Vec<&Value> = match configuration {
        Value::Array(a) => a.iter().collect(),
        v => vec![v],
    };
    let mut all = Map::new();
    for s in sections {
        for (k, v) in s
            .get("properties")
            .and_then(Value::as_object)
            .expect("configuration properties")
        {
            assert!(
                all.insert(k.clone(), v.clone()).is_none(),
                "{k} is contributed twice"
            );
        }
    }
    all
}

/// A value other than the default that the property's schema allows.
fn other_value(name: &str, schema: &Value) -> Value {
    let default = &schema["default"];
    if let Some(options) = schema.get("enum").and_then(Value::as_array) {
        return options
            .iter()
            .find(|o| *o != default && !o.is_null())
            .cloned()
            .unwrap_or_else(|| panic!("{name}: one enum value"));
    }
    let types: Vec<&str> = match &schema["type"] {
        Value::String(t) => vec![t.as_str()],
        Value::Array(a) => a.iter().filter_map(Value::as_str).collect(),
        _ => panic!("{name} has no type"),
    };
    if types.contains(&"boolean") {
        json!(!default.as_bool().unwrap_or(false))
    } else if types.contains(&"integer") {
        let (lo, hi) = (
            schema["minimum"].as_u64().unwrap_or(1),
            schema["maximum"].as_u64().unwrap_or(24),
        );
        let pick = (lo + hi) / 2;
        json!(if default.as_u64() == Some(pick) {
            pick + 1
        } else {
            pick
        })
    } else if types.contains(&"number") {
        json!(default.as_f64().expect("a number default") / 2.0)
    } else if types.contains(&"string") {
        // A string setting with a pattern (wrlc.decoders): another value the pattern allows.
        json!(if default == "none" { "embed" } else { "none" })
    } else {
        panic!("{name}: no value to try for type {types:?}")
    }
}

#[test]
fn vscode_manifest_matches_the_server() {
    let dir = vscode_dir();
    let manifest = read_json(&dir.join("package.json"));

    // The language, its files and its configuration.
    let language = &get(&manifest, "contributes.languages")[0];
    assert_eq!(language["id"], "vrml");
    let extensions: Vec<&str> = language["extensions"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        extensions.contains(&".wrl") && extensions.contains(&".x3dv"),
        "{extensions:?}"
    );
    let langconf = read_json(&dir.join(language["configuration"].as_str().unwrap()));
    assert_eq!(langconf["comments"]["lineComment"], "#");
    assert_eq!(langconf["brackets"], json!([["{", "}"], ["[", "]"]]));
    let pairs: Vec<&str> = langconf["autoClosingPairs"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|p| p["open"].as_str())
        .collect();
    assert_eq!(pairs, ["{", "[", "\""]);

    // The grammar parses, and is the one the manifest names.
    let grammar_entry = &get(&manifest, "contributes.grammars")[0];
    assert_eq!(grammar_entry["language"], "vrml");
    let grammar = read_json(&dir.join(grammar_entry["path"].as_str().unwrap()));
    assert_eq!(
        grammar["scopeName"], grammar_entry["scopeName"],
        "the grammar's scopeName"
    );
    let repository = grammar["repository"]
        .as_object()
        .expect("a grammar repository");
    for rule in [
        "header",
        "comment",
        "string",
        "number",
        "keywords",
        "constants",
        "access",
        "node-type",
        "field-name",
    ] {
        assert!(
            repository.contains_key(rule),
            "the grammar has no {rule} rule"
        );
    }
    let text = read(&dir.join(grammar_entry["path"].as_str().unwrap()));
    for word in [
        "DEF",
        "USE",
        "PROTO",
        "EXTERNPROTO",
        "IS",
        "ROUTE",
        "TO",
        "NULL",
        "TRUE",
        "FALSE",
        "exposedField",
        "eventIn",
        "eventOut",
        "inputOnly",
        "outputOnly",
        "initializeOnly",
        "inputOutput",
        "VRML",
    ] {
        assert!(text.contains(word), "the grammar does not mention {word}");
    }

    // The settings: exactly those the server reads, plus the extension's own.
    let properties = configuration_properties(&manifest);
    let contributed: BTreeSet<&str> = properties
        .keys()
        .map(String::as_str)
        .filter(|k| !CLIENT_SETTINGS.contains(k))
        .collect();
    let served: BTreeSet<String> = SETTINGS.iter().map(|s| format!("wrlc.{s}")).collect();
    assert_eq!(
        contributed,
        served.iter().map(String::as_str).collect(),
        "contributes.configuration against wrl_lsp::settings::SETTINGS"
    );
    for k in CLIENT_SETTINGS {
        assert!(properties.contains_key(k), "{k} is not contributed");
    }
    // Empty: the bundled server, else `wrlc` on the PATH (extension.js, chooseServer).
    assert_eq!(properties["wrlc.server.path"]["default"], "");

    // Their defaults are the server's (which are `wrlc encode`'s), and each of them matters.
    let reads = Settings::from_json;
    let defaults: Map<String, Value> = SETTINGS
        .iter()
        .map(|s| {
            (
                s.to_string(),
                properties[&format!("wrlc.{s}")]["default"].clone(),
            )
        })
        .collect();
    assert_eq!(
        reads(&Value::Object(defaults)),
        Settings::default(),
        "the contributed defaults"
    );
    for s in SETTINGS {
        let value = other_value(s, &properties[&format!("wrlc.{s}")]);
        assert_ne!(
            reads(&json!({ s: value })),
            reads(&json!({})),
            "wrlc.{s} = {value} changes nothing"
        );
    }

    // The commands: every one the server offers is sent by the extension and the Neovim plugin.
    // The source of the bundle that `main` names (package.sh makes the bundle).
    assert_eq!(manifest["main"], "./dist/extension.js");
    let extension = read(&dir.join("extension.js"));
    let plugin = read(&root().join("editors/neovim/lua/wrlc/init.lua"));
    for command in ServerCommand::ALL.map(ServerCommand::name) {
        assert!(
            extension.contains(&format!("'{command}'")),
            "extension.js does not send {command}"
        );
        assert!(
            plugin.contains(&format!("'{command}'")),
            "the Neovim plugin does not send {command}"
        );
    }
    for c in get(&manifest, "contributes.commands").as_array().unwrap() {
        let id = c["command"].as_str().unwrap();
        assert!(
            extension.contains(&format!("registerCommand('{id}'")),
            "extension.js does not register {id}"
        );
        assert!(
            ServerCommand::parse(id).is_none(),
            "{id}: the language client registers the server's own command names"
        );
    }

    // Packaging metadata: what vsce asks for, with the workspace's values.
    assert_eq!(manifest["license"], workspace_value("license").as_str());
    assert_eq!(
        manifest["repository"]["url"],
        workspace_value("repository").as_str()
    );
    for file in [
        "LICENSE",
        "README.md",
        "CHANGELOG.md",
        ".vscodeignore",
        "package.sh",
    ] {
        assert!(dir.join(file).is_file(), "editors/vscode has no {file}");
    }
    let icon = std::fs::read(dir.join(manifest["icon"].as_str().expect("an icon"))).unwrap();
    assert!(icon.starts_with(b"\x89PNG\r\n\x1a\n"), "the icon is a PNG");
    let (width, height) = (&icon[16..20], &icon[20..24]);
    assert_eq!(
        (width, height),
        (&[0, 0, 0, 128][..], &[0, 0, 0, 128][..]),
        "the icon is 128 × 128"
    );
    // The package carries one bundled file, so the language client is a build dependency.
    assert!(
        manifest.get("dependencies").is_none(),
        "runtime dependencies: the bundle has them"
    );
    for tool in ["@vscode/vsce", "esbuild", "vscode-languageclient"] {
        assert!(
            manifest["devDependencies"][tool].is_string(),
            "no {tool} in devDependencies"
        );
    }
    let lock = read_json(&dir.join("package-lock.json"));
    assert_eq!(
        lock["name"], manifest["name"],
        "package-lock.json is this package's"
    );
    assert!(read(&dir.join(".gitignore"))
        .lines()
        .any(|l| l.trim_end_matches('/') == "node_modules"));
}

#[test]
fn vscode_extension_passes_its_smoke_test() {
    let Some(node) = tool("node", &["--version"], "the VS Code extension's tests") else {
        return;
    };
    if !node_modules() {
        return;
    }
    eprintln!("node {node}");
    let dir = vscode_dir();
    let smoke = Command::new("node")
        .arg("test/smoke.js")
        .current_dir(&dir)
        // Preview Scene runs this build's `wrlc preview`.
        .env("WRLC_BIN", env!("CARGO_BIN_EXE_wrlc"))
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&smoke.stdout),
        String::from_utf8_lossy(&smoke.stderr),
    );
    assert!(
        smoke.status.success() && stdout.contains("smoke: ok"),
        "the smoke test failed:\n{stdout}\n{stderr}"
    );
}

#[test]
fn vscode_grammar_scopes_what_a_user_sees() {
    let Some(node) = tool("node", &["--version"], "the TextMate grammar's test") else {
        return;
    };
    if !node_modules() {
        return;
    }
    eprintln!("node {node}");
    // A scene as `wrlc encode` writes it: its coded PROTOs carry their JavaScript decoders in
    // Script urls, which the grammar hands to the JavaScript grammar.
    let dir = temp_dir("grammar");
    let coded = dir.join("coded.wrl");
    let out = Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .arg("encode")
        .arg(root().join("samples/sample.wrl"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(&coded, &out.stdout).unwrap();

    let test = Command::new("node")
        .arg("test/grammar.js")
        .arg(&coded)
        .current_dir(vscode_dir())
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&test.stdout),
        String::from_utf8_lossy(&test.stderr),
    );
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!("{stdout}");
    assert!(
        test.status.success() && stdout.contains(" passed, 0 failed"),
        "the grammar's test failed:\n{stdout}\n{stderr}"
    );
    assert!(
        stdout.contains("ok - the decoders in coded.wrl"),
        "the coded scene was not checked:\n{stdout}"
    );
}

/// The posBits setting the Neovim test gives the plugin; the CLI's default is chosen by
/// tolerance, so an edit coded with it shows the setting arrived.
const POS_BITS: &str = "9";

#[test]
fn neovim_plugin_encodes_and_decodes_the_sample() {
    let Some(version) = tool("nvim", &["--version"], "the Neovim plugin's test") else {
        return;
    };
    eprintln!("client: {version}");
    let wrlc = env!("CARGO_BIN_EXE_wrlc");
    let root = root();
    let sample = root.join("samples/sample.wrl");
    let dir = temp_dir("nvim-plugin");
    let scene = dir.join("scene.wrl");
    let decoded = dir.join("decoded.wrl");
    std::fs::copy(&sample, &scene).unwrap();
    // The help file, copied: the test makes its tags file beside it.
    let help = dir.join("help");
    std::fs::create_dir_all(help.join("doc")).unwrap();
    std::fs::copy(
        root.join("editors/neovim/doc/wrlc.txt"),
        help.join("doc/wrlc.txt"),
    )
    .unwrap();

    let out = Command::new("nvim")
        .args(["--headless", "-u", "NONE", "-i", "NONE", "-n", "-c"])
        .arg(format!(
            "luafile {}",
            root.join("tests/editors/neovim/plugin_test.lua").display()
        ))
        .env("WRLC", wrlc)
        .env("PLUGIN", root.join("editors/neovim"))
        .env("SCENE", &scene)
        .env("DECODED", &decoded)
        .env("POS_BITS", POS_BITS)
        .env("X3DV", dir.join("new.x3dv"))
        .env("HELP", &help)
        .env("XDG_STATE_HOME", &dir)
        .env("XDG_CACHE_HOME", &dir)
        .current_dir(&dir)
        .output()
        .expect("nvim runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "the Neovim plugin checks failed:\n{stdout}\n{stderr}"
    );
    assert!(
        stdout.contains(" passed, 0 failed") && !stdout.contains("FAILED"),
        "{stdout}\n{stderr}"
    );

    // The file Neovim wrote after :WrlcEncodeAll is coded, with the plugin's settings: what
    // `wrlc encode` gives with the same option.
    let coded = read(&scene);
    assert!(
        coded.contains("CodedIndexedFaceSet"),
        "the written file is not coded"
    );
    let cli = Command::new(wrlc)
        .args(["encode", "--pos-bits", POS_BITS])
        .arg(&sample)
        .output()
        .unwrap();
    assert!(
        cli.status.success(),
        "{}",
        String::from_utf8_lossy(&cli.stderr)
    );
    assert!(
        coded == String::from_utf8_lossy(&cli.stdout),
        "the editor's Encode all differs from `wrlc encode --pos-bits {POS_BITS}`"
    );

    // It decodes with the CLI, to what :WrlcDecodeAll gave, and that checks clean.
    let dec = Command::new(wrlc)
        .arg("decode")
        .arg(&scene)
        .output()
        .unwrap();
    assert!(
        dec.status.success(),
        "wrlc decode failed on the written file: {}",
        String::from_utf8_lossy(&dec.stderr)
    );
    let plain = String::from_utf8_lossy(&dec.stdout);
    assert!(
        !plain.contains("CodedIndexedFaceSet") && plain.contains("IndexedFaceSet {"),
        "the decoded scene"
    );
    assert!(
        read(&decoded) == plain,
        "the editor's Decode all differs from `wrlc decode`"
    );
    let check = Command::new(wrlc)
        .arg("check")
        .arg(&decoded)
        .output()
        .unwrap();
    assert!(
        check.status.success(),
        "wrlc check on the decoded scene: {}",
        String::from_utf8_lossy(&check.stdout)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Neovim plugin's help lists every setting the server reads, in its settings section.
#[test]
fn neovim_help_lists_every_server_setting() {
    let help = read(&root().join("editors/neovim/doc/wrlc.txt"));
    let section = help
        .split("*wrlc-settings*")
        .nth(1)
        .and_then(|rest| rest.split("*wrlc-commands*").next())
        .expect("doc/wrlc.txt has a *wrlc-settings* section before *wrlc-commands*");
    for s in SETTINGS {
        assert!(
            section
                .lines()
                .any(|l| l.split_whitespace().next() == Some(s)),
            "doc/wrlc.txt: *wrlc-settings* has no line for {s}"
        );
    }
}
