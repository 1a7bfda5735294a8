//! End-to-end: the ALE linter in editors/vim and `wrlc lsp` in a real client, headless Vim
//! with ALE (Debian's vim-nox 9.0 and vim-ale 3.3), through the script
//! tests/editors/vim/ale_test.vim: the diagnostic of a known mistake, the encode code action
//! on an IndexedFaceSet and the quick fix, both picked from `:ALECodeAction`. Without Vim
//! and ALE the test is skipped, except under CI (`CI` set), where their absence is a failure.

mod editor_client;

use std::path::PathBuf;
use std::process::Command;

use editor_client::{assert_passed, check, root, scene_with_a_mistake, temp_dir, tool};

/// ALE's directory: `WRLC_ALE_DIR`, else where Debian's vim-ale puts it.
fn ale_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("WRLC_ALE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/share/vim-ale"));
    if dir.join("plugin/ale.vim").is_file() {
        return Some(dir);
    }
    if std::env::var_os("CI").is_some() {
        panic!(
            "ALE is missing at {} (.ci/run installs vim-ale); under CI that is a failure",
            dir.display()
        );
    }
    eprintln!("skipping: no ALE at {} (set WRLC_ALE_DIR)", dir.display());
    None
}

#[test]
fn vim_with_ale_gets_diagnostics_and_code_actions() {
    let Some(version) = tool("vim", &["--version"], ".ci/run installs vim-nox") else {
        return;
    };
    let Some(ale) = ale_dir() else { return };
    eprintln!("client: {version}");
    let dir = temp_dir("vim");
    let scene = scene_with_a_mistake(&dir);
    let script = root().join("tests/editors/vim/ale_test.vim");
    let result = dir.join("result.txt");
    let out = Command::new("vim")
        .args(["-N", "-u", "NONE", "-i", "NONE", "-n", "-es", "-S"])
        .arg(&script)
        .env("WRLC", env!("CARGO_BIN_EXE_wrlc"))
        .env("ALE", &ale)
        .env("SCENE", &scene)
        .env("RESULT", &result)
        .env("HOME", &dir)
        .output()
        .expect("vim runs");
    let report = std::fs::read_to_string(&result).unwrap_or_default();
    assert_passed("Vim", &out, &report);

    // What Vim saved (after the code action and the quick fix) is checked clean.
    let saved = std::fs::read_to_string(&scene).unwrap();
    assert_eq!(saved.matches("CodedIndexedFaceSet {").count(), 1);
    assert_eq!(check(&scene), Vec::<String>::new());
    let _ = std::fs::remove_dir_all(&dir);
}
