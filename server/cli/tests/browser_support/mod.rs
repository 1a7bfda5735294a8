//! What the tests that render in X_ITE in headless Chromium (browser_xite.rs, preview_xite.rs)
//! share: where tests/browser/setup.sh put the tools, where renders are kept, and running wrlc.

use std::path::{Path, PathBuf};
use std::process::Command;

/// tests/browser, where setup.sh installs the pinned npm packages.
pub fn browser_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/browser")
}

/// Where the renders are written for a person to look at (under the target directory).
pub fn artifacts_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"))
        .join("browser-artifacts")
}

/// The browser tests' directory when Chromium, node and the npm packages are there; `None`
/// (skip) when they are missing outside CI, a failure under CI.
pub fn tools() -> Option<PathBuf> {
    let dir = browser_dir();
    let chromium = std::env::var_os("WRLC_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    let mut missing = Vec::new();
    if !chromium.is_file() {
        missing.push(chromium.display().to_string());
    }
    for package in ["x_ite", "puppeteer-core", "pngjs"] {
        if !dir
            .join("node_modules")
            .join(package)
            .join("package.json")
            .is_file()
        {
            missing.push(format!("tests/browser/node_modules/{package}"));
        }
    }
    if !Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
    {
        missing.push("node".into());
    }
    if missing.is_empty() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "run tests/browser/setup.sh first: missing {} (CI is set, so this fails)",
        missing.join(", ")
    );
    eprintln!(
        "skipping: run tests/browser/setup.sh (missing {})",
        missing.join(", ")
    );
    None
}

/// Runs tests/browser/run.mjs (in `dir`, from [`tools`]) on a spec file: the raw JSON report
/// it prints. Its log goes to the test's stderr; a failing run fails the test.
#[allow(dead_code)] // preview_xite.rs renders through its own page, not run.mjs
pub fn run_scenes(dir: &Path, spec: &Path) -> Vec<u8> {
    let out = Command::new("node")
        .arg(dir.join("run.mjs"))
        .arg(spec)
        .output()
        .expect("node runs");
    eprint!("{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "run.mjs failed");
    out.stdout
}

/// Runs the test build of wrlc, which must succeed.
pub fn wrlc(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .args(args)
        .output()
        .expect("wrlc runs");
    assert!(
        out.status.success(),
        "wrlc {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
