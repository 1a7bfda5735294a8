//! `wrlc preview`: the page it serves shows the scene in X_ITE, in headless Chromium, exactly as
//! the X_ITE test page (tests/browser/page.html, the reference of browser_xite.rs) renders the
//! same file; it loads the file again by itself when the file changes on disk; and the server
//! gives out the scene's folder and nothing outside it.
//!
//! The scenes: samples/sample.wrl plain, coded (`wrlc encode`, decoders embedded) and coded with
//! `--decoders extern:wrlc-decoders.wrl` beside the file `wrlc decoders` writes (a relative URL
//! that the preview must serve from the scene's folder). Each preview is held to the test page's
//! render of the same file, and the coded ones also to the render of `wrlc decode`'s plain form
//! (browser_xite.rs's first rule: the decoders in X_ITE give the arrays the Rust decoder gives).
//! The plain and the coded files are then changed on disk, and their pages must show the change
//! by themselves; the plain one is last saved broken, and its page must say so. tests/browser/preview.mjs drives the
//! browser; frames and a | b | diff images go to target/browser-artifacts/preview/. The browser
//! and the npm packages come from tests/browser/setup.sh (which .ci/run runs); without them the
//! browser test skips, except under CI, where it fails.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use serde_json::{json, Value};

mod browser_support;
use browser_support::{browser_dir, tools, wrlc};

/// Frames are taken at this scene time after the TimeSensors were restarted (as browser_xite.rs).
const FRAME_TIME: f64 = 0.25;
/// The same file through the two pages: the most pixels that may differ, as a fraction of the
/// scene's pixels (browser_xite.rs's EXACT_SLACK: depth ties). None have differed.
const EXACT_SLACK: f64 = 0.0001;
/// The edit (the ground's Matte material from green to red) must change at least this share of
/// the scene's pixels by more than this colour difference (browser_xite.rs's lossy threshold:
/// 8 of 255, largest channel).
const EDIT_VISIBLE: f64 = 0.05;
const EDIT_THRESHOLD: u64 = 8;

/// What the plain scene's file becomes last: X_ITE cannot load it, and the page must say so.
const BROKEN: &str = "#VRML V2.0 utf8\nShape { geometry Box {\n";

const EDIT_FIND: &str = "diffuseColor 0.55 0.75 0.45";
const EDIT_REPLACE: &str = "diffuseColor 0.9 0.1 0.1";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn xite_dist() -> PathBuf {
    browser_dir().join("node_modules/x_ite/dist")
}

fn artifacts_dir() -> PathBuf {
    browser_support::artifacts_dir().join("preview")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wrlc-preview-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A running `wrlc preview`, stopped when dropped.
struct Preview {
    child: Child,
    url: String,
    port: u16,
}

impl Preview {
    fn start(file: &Path, extra: &[&str]) -> Preview {
        let mut child = Command::new(env!("CARGO_BIN_EXE_wrlc"))
            .arg("preview")
            .arg(file)
            .args(["--no-open"])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("wrlc preview starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line.trim().to_owned();
        let port = url
            .strip_prefix("http://127.0.0.1:")
            .and_then(|rest| rest.strip_suffix('/'))
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("wrlc preview printed {line:?}, not http://127.0.0.1:PORT/"));
        Preview { child, url, port }
    }

    /// Sends a raw request head (paths as written: a browser would have removed the `..`) and
    /// returns the status and the body.
    fn get(&self, path: &str, host: &str) -> (u16, Vec<u8>) {
        let mut stream = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        write!(stream, "GET {path} HTTP/1.1\r\nHost: {host}\r\n\r\n").unwrap();
        let mut answer = Vec::new();
        stream.read_to_end(&mut answer).unwrap();
        let split = answer
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .expect("a response head");
        let head = String::from_utf8_lossy(&answer[..split]).into_owned();
        let status = head
            .split_whitespace()
            .nth(1)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("no status in {head:?}"));
        (status, answer[split + 4..].to_vec())
    }

    fn local_get(&self, path: &str) -> (u16, Vec<u8>) {
        self.get(path, &format!("127.0.0.1:{}", self.port))
    }
}

impl Drop for Preview {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn preview_serves_the_scene_folder_and_nothing_outside_it() {
    let work = temp_dir("files");
    let scenes = work.join("scenes");
    std::fs::create_dir_all(scenes.join("textures")).unwrap();
    let scene = scenes.join("my scene.wrl");
    std::fs::copy(root().join("samples/sample.wrl"), &scene).unwrap();
    std::fs::write(scenes.join("textures/wood.png"), b"not really a png").unwrap();
    std::fs::write(work.join("secret.txt"), b"secret").unwrap();
    let xite = temp_dir("xite");
    std::fs::write(xite.join("x_ite.min.js"), b"// a stand-in").unwrap();
    let preview = Preview::start(&scene, &["--xite", xite.to_str().unwrap()]);

    // The page names the scene and the local X_ITE under the same origin.
    let (status, page) = preview.local_get("/");
    let page = String::from_utf8(page).unwrap();
    assert_eq!(status, 200);
    assert!(page.contains("\"/scene/my%20scene.wrl\""), "{page}");
    assert!(page.contains("src=\"/x_ite/x_ite.min.js\""), "{page}");
    assert_eq!(
        preview.local_get("/x_ite/x_ite.min.js"),
        (200, b"// a stand-in".to_vec())
    );
    // The scene, read from disk on each request, and its neighbours.
    let sample = std::fs::read(&scene).unwrap();
    assert_eq!(preview.local_get("/scene/my%20scene.wrl"), (200, sample));
    std::fs::write(&scene, b"#VRML V2.0 utf8\nShape { geometry Box { } }\n").unwrap();
    assert_eq!(
        preview.local_get("/scene/my%20scene.wrl"),
        (
            200,
            b"#VRML V2.0 utf8\nShape { geometry Box { } }\n".to_vec()
        )
    );
    assert_eq!(
        preview.local_get("/scene/textures/wood.png"),
        (200, b"not really a png".to_vec())
    );
    assert_eq!(preview.local_get("/scene/textures/none.png").0, 404);
    // The version the page polls changes when the file does.
    let version = |p: &Preview| -> String {
        let (status, body) = p.local_get("/state");
        assert_eq!(status, 200);
        let v: Value = serde_json::from_slice(&body).unwrap();
        v["version"].as_str().expect("a version").to_owned()
    };
    let before = version(&preview);
    std::fs::write(&scene, b"#VRML V2.0 utf8\nShape { geometry Sphere { } }\n").unwrap();
    assert_ne!(version(&preview), before);

    // Nothing outside the folder, however it is asked for.
    for path in [
        "/../../etc/passwd",
        "/scene/../../etc/passwd",
        "/scene/../secret.txt",
        "/scene/textures/../../secret.txt",
        "/scene/%2e%2e/secret.txt",
        "/scene/%2E%2E%2Fsecret.txt",
        "/scene/..%5Csecret.txt",
        "/scene//etc/passwd",
        "/x_ite/../secret.txt",
    ] {
        let (status, body) = preview.local_get(path);
        assert!(
            status == 403 || status == 404,
            "{path}: {status} {}",
            String::from_utf8_lossy(&body)
        );
        assert!(!body.starts_with(b"secret") && !body.starts_with(b"root:"));
    }
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(work.join("secret.txt"), scenes.join("link.txt")).unwrap();
        assert_eq!(preview.local_get("/scene/link.txt").0, 403);
    }
    // Another site's name pointed at 127.0.0.1 reads nothing.
    assert_eq!(preview.get("/", "attacker.example:80").0, 403);
    assert_eq!(preview.get("/scene/my%20scene.wrl", "localhost:1").0, 200);
    drop(preview);
    std::fs::remove_dir_all(&work).unwrap();
    std::fs::remove_dir_all(&xite).unwrap();
}

#[test]
fn preview_loads_the_pinned_xite_by_default() {
    let package: Value =
        serde_json::from_str(&std::fs::read_to_string(browser_dir().join("package.json")).unwrap())
            .unwrap();
    let version = package["dependencies"]["x_ite"].as_str().unwrap();
    let url = format!("https://cdn.jsdelivr.net/npm/x_ite@{version}/dist/x_ite.min.js");
    let help = Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .args(["preview", "--help"])
        .output()
        .unwrap();
    assert!(
        String::from_utf8_lossy(&help.stdout).contains(&url),
        "wrlc preview --help does not name {url}"
    );
    let work = temp_dir("default");
    let scene = work.join("a.wrl");
    std::fs::write(&scene, "#VRML V2.0 utf8\n").unwrap();
    let preview = Preview::start(&scene, &[]);
    let page = String::from_utf8(preview.local_get("/").1).unwrap();
    assert!(page.contains(&format!("src=\"{url}\"")), "{page}");
    assert_eq!(preview.local_get("/x_ite/x_ite.min.js").0, 404);
    drop(preview);
    std::fs::remove_dir_all(&work).unwrap();
}

#[test]
fn preview_page_renders_the_scene_like_the_test_page_and_follows_saves() {
    if tools().is_none() {
        return;
    }
    let work = temp_dir("browser");
    let artifacts = artifacts_dir();
    let _ = std::fs::remove_dir_all(&artifacts);
    let sample = root().join("samples/sample.wrl");
    let mut previews = Vec::new();
    let mut files = Vec::new();
    for label in ["plain", "coded", "extern"] {
        let dir = work.join(label);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("sample.wrl");
        let (file_s, sample_s) = (file.to_str().unwrap(), sample.to_str().unwrap());
        match label {
            "plain" => {
                std::fs::copy(&sample, &file).unwrap();
            }
            "coded" => wrlc(&["encode", sample_s, "-o", file_s]),
            _ => {
                wrlc(&[
                    "encode",
                    "--decoders=extern:wrlc-decoders.wrl",
                    sample_s,
                    "-o",
                    file_s,
                ]);
                wrlc(&["decoders", "-o", dir.to_str().unwrap()]);
            }
        }
        if label != "plain" {
            let coded = std::fs::read_to_string(&file).unwrap();
            assert!(
                coded.contains("CodedIndexedFaceSet {"),
                "{label}: not coded"
            );
        }
        if label == "coded" {
            let decoded = work.join("decoded.wrl");
            wrlc(&["decode", file_s, "-o", decoded.to_str().unwrap()]);
        }
        let preview = Preview::start(&file, &["--xite", xite_dist().to_str().unwrap()]);
        let mut spec = json!({ "label": label, "url": preview.url, "file": file });
        if label != "extern" {
            spec["edit"] = json!({ "find": EDIT_FIND, "replace": EDIT_REPLACE });
        }
        if label == "plain" {
            spec["broken"] = json!(BROKEN);
        }
        previews.push(spec);
        files.push(preview);
    }
    let mut comparisons = Vec::new();
    for label in ["plain", "coded", "extern"] {
        comparisons.push(json!({"a": format!("{label}:reference"), "b": format!("{label}:preview"), "threshold": 0}));
        if label == "extern" {
            continue;
        }
        comparisons.push(json!({"a": format!("{label}:edited-reference"), "b": format!("{label}:edited-preview"), "threshold": 0}));
        comparisons.push(json!({"a": format!("{label}:preview"), "b": format!("{label}:edited-preview"), "threshold": EDIT_THRESHOLD}));
    }
    for label in ["coded", "extern"] {
        comparisons.push(
            json!({"a": "decoded:reference", "b": format!("{label}:preview"), "threshold": 0}),
        );
    }
    let spec = work.join("spec.json");
    std::fs::write(
        &spec,
        serde_json::to_vec_pretty(&json!({
            "out": artifacts, "time": FRAME_TIME, "previews": previews, "comparisons": comparisons,
            "references": [{"label": "decoded", "file": work.join("decoded.wrl")}],
        }))
        .unwrap(),
    )
    .unwrap();
    let out = Command::new("node")
        .arg(browser_dir().join("preview.mjs"))
        .arg(&spec)
        .output()
        .expect("node runs");
    eprint!("{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "preview.mjs failed");
    drop(files);
    let report: Value =
        serde_json::from_slice(&out.stdout).expect("preview.mjs prints a JSON report");
    std::fs::write(artifacts.join("report.json"), &out.stdout).unwrap();

    let mut failures: Vec<String> = report["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.to_string())
        .collect();
    for (label, p) in report["previews"].as_object().unwrap() {
        for e in p["errors"].as_array().unwrap() {
            failures.push(format!("{label}: {e}"));
        }
        // Pixels that differed from the edited reference in each frame taken after the reload
        // (the driver takes up to four, until one matches).
        if !p["editedAttempts"].is_null() {
            eprintln!(
                "{label}: after the reload, frames differing by {}",
                p["editedAttempts"]
            );
        }
        // One load, then one more after the edit, each shown as loaded; the plain scene's
        // page then loads the broken file and says that it could not.
        let mut states = p["states"].as_array().unwrap().clone();
        let broken = if label == "plain" { states.pop() } else { None };
        let loads: Vec<_> = states.iter().map(|s| s["loads"].as_u64()).collect();
        let expected: &[_] = if label == "extern" {
            &[Some(1)]
        } else {
            &[Some(1), Some(2), Some(2)]
        };
        if loads != expected {
            failures.push(format!(
                "{label}: the page's loads were {loads:?}, not {expected:?}"
            ));
        }
        for s in &states {
            if s["state"] != "ready" {
                failures.push(format!("{label}: the page says {s}"));
            }
        }
        if label == "plain" {
            let s = broken.unwrap_or_default();
            let message = s["message"].as_str().unwrap_or_default();
            if s["loads"] != 3 || s["state"] != "error" || !message.contains("sample.wrl") {
                failures.push(format!(
                    "{label}: after the broken save the page says {s}, not an error"
                ));
            }
        }
        // The clock is the sample's looping TimeSensor: restarted for every frame.
        let frames = if label == "extern" { 1 } else { 2 };
        if p["restarted"] != json!(vec![1; frames]) {
            failures.push(format!(
                "{label}: TimeSensors restarted {}, not once for each of {frames} frames",
                p["restarted"]
            ));
        }
        for m in p["console"].as_array().unwrap() {
            let text = m["text"].as_str().unwrap_or_default();
            if m["type"] == "pageerror" || text.contains("Coded") || text.contains("Error") {
                failures.push(format!("{label}: in the console: {text}"));
            }
        }
    }
    for c in report["comparisons"].as_array().unwrap() {
        let (a, b) = (c["a"].as_str().unwrap(), c["b"].as_str().unwrap());
        if let Some(e) = c["error"].as_str() {
            failures.push(format!("{a}~{b}: {e}"));
            continue;
        }
        let n = |k: &str| c[k].as_u64().unwrap();
        let scene = n("scenePixels");
        let within = c["withinShiftedFraction"].as_f64().unwrap();
        eprintln!(
            "{a:>24} ~ {b:<22} scene pixels {scene:>6}  differing {:>6} (max {:>3})  beyond {}: {:>6}, within {within:.4}",
            n("changed"),
            n("maxDiff"),
            n("threshold"),
            n("beyond"),
        );
        let image = c["image"].as_str().unwrap_or_default();
        let slack = (EXACT_SLACK * scene as f64).floor() as u64;
        let failure = if b.ends_with("edited-preview") && a.ends_with(":preview") {
            let changed = n("beyond") as f64 / scene.max(1) as f64;
            (changed < EDIT_VISIBLE).then(|| {
                format!(
                    "the edit changed {:.2}% of the scene's pixels by more than {EDIT_THRESHOLD}, fewer than {}%",
                    100.0 * changed,
                    100.0 * EDIT_VISIBLE
                )
            })
        } else {
            (n("changed") > slack)
                .then(|| format!("{} pixels differ, at most {slack} may", n("changed")))
        };
        if let Some(why) = failure {
            failures.push(format!("{a}~{b}: {why} ({image})"));
        }
    }
    eprintln!("artifacts: {}", artifacts.display());
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    std::fs::remove_dir_all(&work).unwrap();
}
