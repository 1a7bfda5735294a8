//! `wrlc lsp` as a process: on each kind of standard stream it may be given (pipes, as Emacs
//! and Vim give them; one socket pair for both, as Node.js and libuv do, so VS Code and
//! Neovim; input from a file), and its exit code (0 on `exit` after `shutdown`, 1 on an
//! `exit` without one, as the protocol asks). The server drives pipes and sockets itself, without blocking
//! threads; a message much bigger than a pipe's buffer must arrive whole both ways.

use std::io::{BufRead, BufReader, Write};
use std::os::unix::net::UnixStream;
use std::process::{Command, Stdio};

fn frame(body: &str) -> Vec<u8> {
    format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
}

/// The next message from the server.
fn message(out: &mut impl BufRead) -> serde_json::Value {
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
    serde_json::from_slice(&body).unwrap()
}

/// The next response (notifications are skipped).
fn response(out: &mut impl BufRead) -> serde_json::Value {
    loop {
        let message = message(out);
        if message.get("id").is_some() {
            return message;
        }
    }
}

/// A scene of about 3 MB (far more than a pipe or socket buffer) with `errors` unknown nodes
/// in it, one a line, so that the diagnostics reply is big too.
fn big_scene(errors: usize) -> String {
    let mut text = String::from("#VRML V2.0 utf8\n");
    for i in 0..errors {
        text.push_str(&format!("Nonesuch{i} {{ }}\n"));
    }
    text.push_str("Shape { geometry IndexedFaceSet { coord Coordinate { point [\n");
    while text.len() < 3 << 20 {
        text.push_str("0.125 0.25 0.5, 1.5 2.5 3.5, 4.25 5.75 6.125,\n");
    }
    text.push_str("] } coordIndex [0 1 2 -1] } }\n");
    text
}

/// Whether the process's standard input and output are non-blocking: the reactor drives them.
fn driven_by_the_reactor(pid: u32) -> bool {
    const O_NONBLOCK: u32 = 0o4000;
    [0, 1].iter().all(|fd| {
        let info = std::fs::read_to_string(format!("/proc/{pid}/fdinfo/{fd}")).unwrap();
        let flags = info
            .lines()
            .find_map(|l| l.strip_prefix("flags:"))
            .map(|f| u32::from_str_radix(f.trim(), 8).unwrap())
            .unwrap();
        flags & O_NONBLOCK != 0
    })
}

/// Initialize, open a big scene with [`ERRORS`] unknown nodes, pull its diagnostics (one for
/// each at least), shutdown, exit (code 0). `input`/`output` are the client's ends.
fn session(mut input: impl Write, mut output: impl BufRead, mut child: std::process::Child) {
    let send = |input: &mut dyn Write, body: serde_json::Value| {
        input.write_all(&frame(&body.to_string())).unwrap();
    };
    send(
        &mut input,
        serde_json::json!({"jsonrpc": "2.0", "id": 1, "method": "initialize",
            "params": {"capabilities": {"textDocument": {"diagnostic": {}}}}}),
    );
    assert!(response(&mut output)["result"]["capabilities"].is_object());
    assert!(
        driven_by_the_reactor(child.id()),
        "the server's standard streams are non-blocking"
    );
    send(
        &mut input,
        serde_json::json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}),
    );
    send(
        &mut input,
        serde_json::json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
            "textDocument": {"uri": "file:///big.wrl", "languageId": "vrml", "version": 1,
            "text": big_scene(ERRORS)}}}),
    );
    send(
        &mut input,
        serde_json::json!({"jsonrpc": "2.0", "id": 2, "method": "textDocument/diagnostic",
            "params": {"textDocument": {"uri": "file:///big.wrl"}}}),
    );
    let reply = response(&mut output);
    let items = reply["result"]["items"]
        .as_array()
        .unwrap_or_else(|| panic!("a diagnostics report: {reply}"))
        .len();
    send(
        &mut input,
        serde_json::json!({"jsonrpc": "2.0", "id": 3, "method": "shutdown"}),
    );
    assert_eq!(response(&mut output)["id"], 3);
    send(
        &mut input,
        serde_json::json!({"jsonrpc": "2.0", "method": "exit"}),
    );
    assert!(
        items >= ERRORS,
        "{items} diagnostics for {ERRORS} unknown nodes"
    );
    assert_eq!(child.wait().unwrap().code(), Some(0));
}

fn server() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_wrlc"));
    command.arg("lsp").stderr(Stdio::null());
    command
}

const ERRORS: usize = 20_000;

#[test]
fn pipes_carry_big_messages_both_ways() {
    let mut child = server()
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("wrlc lsp starts");
    let input = child.stdin.take().unwrap();
    let output = BufReader::new(child.stdout.take().unwrap());
    session(input, output, child);
}

#[test]
fn one_socket_for_both_streams_as_libuv_gives_it() {
    let (ours, theirs) = UnixStream::pair().unwrap();
    let theirs_too = theirs.try_clone().unwrap();
    let child = server()
        .stdin(Stdio::from(std::os::fd::OwnedFd::from(theirs)))
        .stdout(Stdio::from(std::os::fd::OwnedFd::from(theirs_too)))
        .spawn()
        .expect("wrlc lsp starts");
    let reading = BufReader::new(ours.try_clone().unwrap());
    session(&ours, reading, child);
}

#[test]
fn input_from_a_file_is_read_too() {
    let dir = std::env::temp_dir().join(format!("wrlc-lsp-stdio-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let recorded = dir.join("session.jsonrpc");
    let mut session_text = Vec::new();
    for body in [
        r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#,
        r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":2,"method":"shutdown"}"#,
        r#"{"jsonrpc":"2.0","method":"exit"}"#,
    ] {
        session_text.extend(frame(body));
    }
    std::fs::write(&recorded, session_text).unwrap();
    let out = server()
        .stdin(std::fs::File::open(&recorded).unwrap())
        .output()
        .expect("wrlc lsp runs");
    let _ = std::fs::remove_dir_all(&dir);
    // The whole session is read at once, and `exit` (like the end of the input) ends the
    // server at once, so the requests still running are answered as cancelled: what counts
    // is that a file, which the reactor cannot wait on, is read at all.
    let mut reader = &out.stdout[..];
    let mut answered = [
        response(&mut reader)["id"].clone(),
        response(&mut reader)["id"].clone(),
    ];
    answered.sort_by_key(|id| id.as_i64());
    assert_eq!(answered, [1, 2], "each request answered");
    assert_eq!(out.status.code(), Some(0));
}

/// Initialize, then `shutdown` when asked, then `exit` with the input left open: the exit code.
fn exit_code(shutdown: bool) -> i32 {
    let mut child = server()
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("wrlc lsp starts");
    let mut input = child.stdin.take().unwrap();
    let mut output = BufReader::new(child.stdout.take().unwrap());
    let mut send = |body: &str| input.write_all(&frame(body)).unwrap();
    send(r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#);
    assert!(response(&mut output)["result"]["capabilities"].is_object());
    send(r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#);
    if shutdown {
        send(r#"{"jsonrpc":"2.0","id":2,"method":"shutdown"}"#);
        assert_eq!(response(&mut output)["id"], 2);
    }
    send(r#"{"jsonrpc":"2.0","method":"exit"}"#);
    // The input stays open: `exit` alone ends the process.
    let status = child.wait().unwrap();
    drop(input);
    status.code().expect("an exit code")
}

#[test]
fn exit_code_says_whether_shutdown_came_first() {
    assert_eq!(exit_code(true), 0);
    assert_eq!(exit_code(false), 1);
}
