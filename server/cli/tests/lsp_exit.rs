//! `wrlc lsp` as a process: it exits with 0 on `exit` after `shutdown`, and with 1 on an
//! `exit` that came without one, as the protocol asks.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Command, Stdio};

fn frame(body: &str) -> Vec<u8> {
    format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
}

/// The next message's body from the server.
fn receive(out: &mut BufReader<std::process::ChildStdout>) -> String {
    let mut length = 0;
    loop {
        let mut line = String::new();
        assert!(out.read_line(&mut line).unwrap() > 0, "the server closed");
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(n) = line.strip_prefix("Content-Length: ") {
            length = n.parse().unwrap();
        }
    }
    let mut body = vec![0; length];
    out.read_exact(&mut body).unwrap();
    String::from_utf8(body).unwrap()
}

/// Runs a session: initialize, then `shutdown` when asked, then `exit`; the exit code.
fn session(shutdown: bool) -> i32 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_wrlc"))
        .arg("lsp")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("wrlc lsp starts");
    let mut input = child.stdin.take().unwrap();
    let mut output = BufReader::new(child.stdout.take().unwrap());
    input
        .write_all(&frame(
            r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#,
        ))
        .unwrap();
    assert!(receive(&mut output).contains("\"capabilities\""));
    input
        .write_all(&frame(
            r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#,
        ))
        .unwrap();
    if shutdown {
        input
            .write_all(&frame(r#"{"jsonrpc":"2.0","id":2,"method":"shutdown"}"#))
            .unwrap();
        assert!(receive(&mut output).contains("\"id\":2"));
    }
    input
        .write_all(&frame(r#"{"jsonrpc":"2.0","method":"exit"}"#))
        .unwrap();
    // The input stays open: `exit` alone ends the process.
    let status = child.wait().unwrap();
    drop(input);
    status.code().expect("an exit code")
}

#[test]
fn exit_code_says_whether_shutdown_came_first() {
    assert_eq!(session(true), 0);
    assert_eq!(session(false), 1);
}
