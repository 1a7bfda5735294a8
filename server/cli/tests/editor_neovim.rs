//! End-to-end: `wrlc lsp` driven by a real client, headless Neovim 0.7.2, with the Lua script
//! in tests/editors/neovim/lsp_test.lua. Without Neovim the test is skipped, except under CI
//! (`CI` set), where a missing Neovim is a failure; so is a missing corpus.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The test scene: one mistake (a Box size of two numbers) on line 6.
const SCENE: &str = "#VRML V2.0 utf8
# The Neovim test scene: one mistake on line 6.
DEF Wheel Transform {
  translation 1 2 3
  children [
    Shape { geometry Box { size 1 2 } }
    Shape { geometry PointSet { coord Coordinate { point [ 0 0 0, 1 0 0,
      0 1 0, 1 1 1 ] } } }
  ]
}
Group { children USE Wheel }
";

/// A corpus scene with known mistakes (tests/corpus-check.tsv lists six unknown fields).
const CORPUS_SCENE: &str = "meshes/room_for_parallax.wrl";

fn nvim() -> Option<PathBuf> {
    let found = Command::new("nvim")
        .arg("--version")
        .output()
        .ok()
        .filter(|o| o.status.success());
    if found.is_none() {
        if std::env::var_os("CI").is_some() {
            panic!("Neovim (nvim) is missing; .ci/run installs it, and under CI its absence is a failure");
        }
        eprintln!("skipping: no nvim on PATH");
        return None;
    }
    Some(PathBuf::from("nvim"))
}

#[test]
fn neovim_gets_diagnostics_hover_folding_and_definition() {
    let Some(nvim) = nvim() else { return };
    let version = Command::new(&nvim).arg("--version").output().unwrap();
    let version = String::from_utf8_lossy(&version.stdout)
        .lines()
        .next()
        .unwrap_or_default()
        .to_string();
    eprintln!("client: {version}");
    let wrlc = env!("CARGO_BIN_EXE_wrlc");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let script = root.join("tests/editors/neovim/lsp_test.lua");
    let dir = std::env::temp_dir().join(format!("wrlc-nvim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.wrl");
    std::fs::write(&scene, SCENE).unwrap();

    let mut cmd = Command::new(&nvim);
    cmd.args(["--headless", "-u", "NONE", "-i", "NONE", "-n", "-c"])
        .arg(format!("luafile {}", script.display()))
        .env("WRLC", wrlc)
        .env("SCENE", &scene)
        .env("XDG_STATE_HOME", &dir)
        .env("XDG_CACHE_HOME", &dir);
    if let Some(corpus) = wrl_corpus::corpus_for_test() {
        let path = corpus.join(CORPUS_SCENE);
        let check = Command::new(wrlc)
            .args(["check", "--format", "json"])
            .arg(&path)
            .output()
            .unwrap();
        let count = String::from_utf8_lossy(&check.stdout).lines().count();
        assert_eq!(count, 6, "wrlc check on {CORPUS_SCENE}");
        cmd.env("CORPUS", &path)
            .env("CORPUS_COUNT", count.to_string())
            .env("OUT", dir.join("coded.wrl"));
    }
    let out = cmd.output().expect("nvim runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!("{stdout}");
    assert!(
        out.status.success(),
        "the Neovim checks failed:\n{stdout}\n{stderr}"
    );
    assert!(stdout.contains(" passed, 0 failed"), "{stdout}\n{stderr}");
    assert!(!stdout.contains("FAILED"), "{stdout}");

    // The corpus scene Neovim saved after "Encode all" decodes to the original's geometry.
    if let Some(corpus) = wrl_corpus::corpus_for_test() {
        let (saved, decoded) = (dir.join("coded.wrl"), dir.join("decoded.wrl"));
        let coded = std::fs::read(&saved).expect("Neovim saved the coded scene");
        assert!(String::from_utf8_lossy(&coded).contains("CodedIndexedFaceSet"));
        let dec = Command::new(wrlc)
            .arg("decode")
            .arg(&saved)
            .arg("-o")
            .arg(&decoded)
            .output()
            .unwrap();
        assert!(
            dec.status.success(),
            "wrlc decode: {}",
            String::from_utf8_lossy(&dec.stderr)
        );
        let original = std::fs::read(corpus.join(CORPUS_SCENE)).unwrap();
        let differences =
            common::geometry_differences(&original, &std::fs::read(&decoded).unwrap());
        assert!(differences.is_empty(), "{differences:?}");
        assert!(
            common::meshes(&original).iter().flatten().count() > 0,
            "the scene has meshes to compare"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
