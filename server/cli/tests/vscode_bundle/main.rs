//! The platform package of the VS Code extension, made by editors/vscode/package.sh as CI and
//! users make it, with this build's `wrlc` as its server (the release build would cost CI
//! minutes; the script takes the binary it is given). The .vsix is unpacked as VS Code unpacks
//! it, and then: the server inside it answers an LSP session (initialize, didOpen, the
//! diagnostics of a known mistake, the status bar's `wrlc/documentState`), the package holds
//! no node_modules, and its one bundled extension file loads with nothing but `vscode` given
//! (editors/vscode/test/load-bundle.js).
//!
//! Needs node, npx and editors/vscode/node_modules (tests/e2e/setup.sh runs npm ci there):
//! skipped without them, except under CI (`CI` set), where their absence is a failure.

// package.sh is a bash script, and the server's mode is a Unix one.
#![cfg(unix)]

mod zip;

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use serde_json::{json, Value};

const SCENE_URI: &str = "file:///bundle-test.wrl";

/// One mistake: a Box size of two numbers, on line 3 (line 2 counted from zero).
const SCENE: &str =
    "#VRML V2.0 utf8\n# The bundled server's test scene\nShape { geometry Box { size 1 2 } }\n";

fn vscode_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../editors/vscode")
}

/// Whether `program --version` runs; a panic under CI when it does not.
fn have(program: &str, why: &str) -> bool {
    let ok = Command::new(program)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        if std::env::var_os("CI").is_some() {
            panic!("{program} is missing ({why}); under CI its absence is a failure");
        }
        eprintln!("skipping: no {program} on PATH ({why})");
    }
    ok
}

/// The packaging tools from editors/vscode/package-lock.json; a panic under CI without them.
fn node_modules() -> bool {
    let dir = vscode_dir().join("node_modules");
    let present = ["@vscode/vsce", "esbuild", "vscode-languageclient"]
        .iter()
        .all(|p| dir.join(p).join("package.json").is_file());
    if !present {
        if std::env::var_os("CI").is_some() {
            panic!(
                "{} is missing or old; tests/e2e/setup.sh runs npm ci there",
                dir.display()
            );
        }
        eprintln!(
            "skipping: no packaging tools in {} (run npm ci there)",
            dir.display()
        );
    }
    present
}

/// VS Code's name for this machine's platform, as package.sh picks it.
fn host_target() -> String {
    let os = match std::env::consts::OS {
        "macos" => "darwin",
        other => other,
    };
    let arch = match std::env::consts::ARCH {
        "x86_64" => "x64",
        "aarch64" => "arm64",
        "arm" => "armhf",
        other => other,
    };
    format!("{os}-{arch}")
}

/// The server's side of a stdio LSP session, read and written in base-protocol frames.
struct Session {
    child: Child,
    input: ChildStdin,
    output: BufReader<ChildStdout>,
}

impl Session {
    fn start(server: &Path) -> Session {
        let mut child = Command::new(server)
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap_or_else(|e| panic!("{} lsp does not start: {e}", server.display()));
        let input = child.stdin.take().unwrap();
        let output = BufReader::new(child.stdout.take().unwrap());
        Session {
            child,
            input,
            output,
        }
    }

    fn send(&mut self, msg: Value) {
        let body = msg.to_string();
        write!(self.input, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.input.flush().unwrap();
    }

    fn receive(&mut self) -> Value {
        let mut len = None;
        loop {
            let mut line = String::new();
            let n = self.output.read_line(&mut line).unwrap();
            assert!(n > 0, "the server closed its output");
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(v) = line.strip_prefix("Content-Length: ") {
                len = Some(v.parse::<usize>().unwrap());
            }
        }
        let mut body = vec![0; len.expect("a Content-Length header")];
        self.output.read_exact(&mut body).unwrap();
        serde_json::from_slice(&body).unwrap()
    }

    /// Sends a request and reads until its response.
    fn request(&mut self, id: u64, method: &str, params: Value) -> Value {
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let msg = self.receive();
            if msg["id"] == id && msg.get("method").is_none() {
                return msg;
            }
        }
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Reads until the diagnostics of `uri` are published.
    fn diagnostics(&mut self, uri: &str) -> Value {
        loop {
            let msg = self.receive();
            if msg["method"] == "textDocument/publishDiagnostics" && msg["params"]["uri"] == uri {
                return msg["params"].clone();
            }
        }
    }
}

/// Writes the entries under `dir`, with their Unix modes.
fn unpack(entries: &[zip::Entry], dir: &Path) {
    use std::os::unix::fs::PermissionsExt;
    for e in entries {
        assert!(
            !e.name.starts_with('/') && !e.name.split('/').any(|p| p == ".."),
            "{}: a name outside the package",
            e.name
        );
        let path = dir.join(&e.name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &e.data).unwrap();
        if let Some(mode) = e.unix_mode {
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode & 0o777)).unwrap();
        }
    }
}

#[test]
fn platform_package_carries_a_working_server_and_no_node_modules() {
    if !(have("node", "bundling and loading the VS Code extension")
        && have("npx", "packaging the VS Code extension")
        && node_modules())
    {
        return;
    }
    let wrlc = env!("CARGO_BIN_EXE_wrlc");
    let dir = std::env::temp_dir().join(format!("wrlc-vscode-bundle-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let vsix = dir.join("wrlc-vrml.vsix");

    let out = Command::new("bash")
        .arg("package.sh")
        .arg("--server")
        .arg(wrlc)
        .arg("--out")
        .arg(&vsix)
        .current_dir(vscode_dir())
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(
        out.status.success(),
        "package.sh failed:\n{stdout}\n{stderr}"
    );
    let bytes =
        std::fs::read(&vsix).unwrap_or_else(|e| panic!("no .vsix ({e}):\n{stdout}\n{stderr}"));
    let entries = zip::entries(&bytes).unwrap_or_else(|e| panic!("the .vsix does not unzip: {e}"));
    let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
    eprintln!("{} bytes: {names:?}", bytes.len());

    // What it holds: the manifest, the one bundled file, the server, the icon; no node_modules,
    // no tests or sources of the bundle.
    for name in [
        "extension/package.json",
        "extension/dist/extension.js",
        "extension/server/wrlc",
        "extension/images/icon.png",
        "extension/syntaxes/vrml.tmLanguage.json",
        "extension/language-configuration.json",
    ] {
        assert!(names.contains(&name), "the .vsix has no {name}: {names:?}");
    }
    for name in &names {
        assert!(
            !name.contains("node_modules")
                && !name.starts_with("extension/test/")
                && *name != "extension/extension.js",
            "the .vsix ships {name}"
        );
    }
    let manifest = entries
        .iter()
        .find(|e| e.name == "extension.vsixmanifest")
        .expect("a vsixmanifest");
    let manifest = String::from_utf8_lossy(&manifest.data);
    let platform = format!("TargetPlatform=\"{}\"", host_target());
    assert!(
        manifest.contains(&platform),
        "not a {platform} package:\n{manifest}"
    );

    // The server: executable as packed, and the one given to package.sh.
    let server_entry = entries
        .iter()
        .find(|e| e.name == "extension/server/wrlc")
        .unwrap();
    let mode = server_entry
        .unix_mode
        .expect("the server's Unix mode in the .vsix");
    assert_ne!(
        mode & 0o111,
        0,
        "extension/server/wrlc is not executable (mode {mode:o})"
    );
    let root = dir.join("unpacked");
    unpack(&entries, &root);
    let server = root.join("extension/server/wrlc");
    let version = Command::new(&server).arg("--version").output().unwrap();
    let expected = Command::new(wrlc).arg("--version").output().unwrap();
    assert!(
        version.status.success() && version.stdout == expected.stdout,
        "{version:?}"
    );

    // One LSP session with it: the known mistake comes back as a diagnostic.
    let mut s = Session::start(&server);
    let init = s.request(
        1,
        "initialize",
        json!({"processId": null, "rootUri": null, "capabilities": {}}),
    );
    assert_eq!(init["result"]["serverInfo"]["name"], "wrlc", "{init}");
    s.notify("initialized", json!({}));
    s.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": SCENE_URI, "languageId": "vrml", "version": 1, "text": SCENE}}),
    );
    let published = s.diagnostics(SCENE_URI);
    let diags = published["diagnostics"].as_array().unwrap();
    assert_eq!(diags.len(), 1, "{published}");
    assert_eq!(diags[0]["code"], "value-count", "{published}");
    assert_eq!(diags[0]["severity"], 1, "an error: {published}");
    assert_eq!(diags[0]["range"]["start"]["line"], 2, "{published}");
    // What the status bar asks: the scene is plain.
    let state = s.request(
        2,
        "wrlc/documentState",
        json!({"textDocument": {"uri": SCENE_URI}}),
    );
    assert_eq!(
        state["result"],
        json!({"version": 1, "codedNodes": 0}),
        "{state}"
    );
    let shutdown = s.request(3, "shutdown", Value::Null);
    assert!(shutdown.get("error").is_none(), "{shutdown}");
    s.notify("exit", Value::Null);
    drop(s.input);
    let status = s.child.wait().unwrap();
    assert!(status.success(), "the server exited with {status}");

    // The bundled extension loads from the unpacked package alone.
    let load = Command::new("node")
        .arg(vscode_dir().join("test/load-bundle.js"))
        .arg(root.join("extension"))
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&load.stdout),
        String::from_utf8_lossy(&load.stderr),
    );
    assert!(
        load.status.success() && stdout.contains("bundle: ok"),
        "the bundled extension does not load:\n{stdout}\n{stderr}"
    );
    eprintln!("{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}
