//! What the editor client tests (editor_emacs.rs, editor_vim.rs) share: finding the editor,
//! the scene they open, and reading the checks their scripts report.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The first line of `program args` when it runs, `None` (skip) when it does not, a panic
/// when it does not under CI (`CI` set), where .ci/run must have installed it.
pub fn tool(program: &str, args: &[&str], why: &str) -> Option<String> {
    let out = Command::new(program)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success());
    match out {
        Some(o) => Some(
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .next()
                .unwrap_or_default()
                .to_string(),
        ),
        None => {
            if std::env::var_os("CI").is_some() {
                panic!("{program} {args:?} fails ({why}); under CI that is a failure");
            }
            eprintln!("skipping: {program} {args:?} fails ({why})");
            None
        }
    }
}

/// A fresh directory for one client's run.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wrlc-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The field `speed` of the sample's NavigationInfo, misspelled: the scene's one mistake.
pub const MISTAKE: (&str, &str) = ("  speed 2\n", "  sped 2\n");

/// A copy of samples/sample.wrl in `dir` with [`MISTAKE`] made, after checking that
/// `wrlc check` finds exactly that mistake in it.
pub fn scene_with_a_mistake(dir: &Path) -> PathBuf {
    let sample = std::fs::read_to_string(root().join("samples/sample.wrl")).unwrap();
    let (right, wrong) = MISTAKE;
    assert_eq!(
        sample.matches(right).count(),
        1,
        "the sample has one `speed`"
    );
    let scene = dir.join("scene.wrl");
    std::fs::write(&scene, sample.replace(right, wrong)).unwrap();
    let problems = check(&scene);
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(
        problems[0].contains("\"code\":\"unknown-field\""),
        "{problems:?}"
    );
    scene
}

/// `wrlc check --format json` on a file: one line per diagnostic.
pub fn check(path: &Path) -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .args(["check", "--format", "json"])
        .arg(path)
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_string)
        .collect()
}

/// Asserts that a client script passed all its checks: it exited successfully and its report
/// (`ok: ...` and `FAILED: ...` lines, then `N passed, N failed`) has no failure.
pub fn assert_passed(client: &str, out: &Output, report: &str) {
    eprintln!("{report}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "the {client} checks failed:\n{report}\n{stderr}"
    );
    assert!(report.contains(" passed, 0 failed"), "{report}\n{stderr}");
    assert!(!report.contains("FAILED"), "{report}");
}
