//! The built `wrlc` run as a user runs it: arguments, standard input, and what it printed.

use std::io::Write;
use std::process::{Command, Stdio};

/// Runs `wrlc args` with `stdin` as its input: its exit code, standard output and standard
/// error. A refused argument ends wrlc before it reads its input, so the pipe may be closed by
/// then.
pub fn wrlc(args: &[&str], stdin: &[u8]) -> (i32, Vec<u8>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Err(e) = child.stdin.take().unwrap().write_all(stdin) {
        assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{e}");
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().expect("wrlc ended by a signal"),
        out.stdout,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
