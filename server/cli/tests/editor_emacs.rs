//! End-to-end: editors/emacs/wrlc-mode.el and `wrlc lsp` in a real client, Emacs in batch
//! mode with Eglot (Debian's emacs-nox 28 and elpa-eglot 1.9), through the script
//! tests/editors/emacs/eglot_test.el: highlighting and indentation, then the diagnostic of a
//! known mistake, the encode code action on an IndexedFaceSet, Decode all (the server's
//! command and its workspace/applyEdit), the quick fix. Without Emacs and Eglot the test is
//! skipped, except under CI (`CI` set), where their absence is a failure.

mod editor_client;

use std::process::Command;

use editor_client::{assert_passed, check, root, scene_with_a_mistake, temp_dir, tool};

#[test]
fn emacs_with_eglot_gets_diagnostics_and_encodes() {
    let Some(version) = tool("emacs", &["--version"], ".ci/run installs emacs-nox") else {
        return;
    };
    // -q, not -Q: the site files are what make Debian's elpa-eglot available.
    let eglot = ["-q", "--batch", "--eval", "(require 'eglot)"];
    if tool("emacs", &eglot, ".ci/run installs elpa-eglot").is_none() {
        return;
    }
    eprintln!("client: {version}");
    let dir = temp_dir("emacs");
    let scene = scene_with_a_mistake(&dir);
    let script = root().join("tests/editors/emacs/eglot_test.el");
    let out = Command::new("emacs")
        .args(["-q", "--batch", "-l"])
        .arg(&script)
        .env("WRLC", env!("CARGO_BIN_EXE_wrlc"))
        .env("SCENE", &scene)
        // Whatever Emacs writes for itself stays in the test's directory.
        .env("HOME", &dir)
        .output()
        .expect("emacs runs");
    assert_passed("Emacs", &out, &String::from_utf8_lossy(&out.stdout));

    // What Emacs saved last (after Decode all and the quick fix) is a clean plain scene.
    let saved = std::fs::read_to_string(&scene).unwrap();
    assert!(!saved.contains("Coded"), "no coded node is left");
    assert_eq!(check(&scene), Vec::<String>::new());
    let _ = std::fs::remove_dir_all(&dir);
}
