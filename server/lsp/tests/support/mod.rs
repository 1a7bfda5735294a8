//! Helpers shared by the protocol tests: a JSON-RPC client over an in-process pipe.
#![allow(dead_code)]

use std::time::Duration;

use serde_json::{json, Value};
use tokio::io::{AsyncBufReadExt, AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt, BufReader};

type Reader = Box<dyn AsyncRead + Unpin + Send>;
type Writer = Box<dyn AsyncWrite + Unpin + Send>;

pub struct TestClient {
    write: Writer,
    read: BufReader<Reader>,
    next_id: i64,
    /// Notifications received while waiting for a response.
    pub notifications: Vec<Value>,
    /// The server's process, when it runs in one of its own.
    pub child: Option<tokio::process::Child>,
}

/// A JSON-RPC message with its `Content-Length` header.
pub fn frame(msg: &Value) -> Vec<u8> {
    let body = msg.to_string();
    let mut framed = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    framed.extend_from_slice(body.as_bytes());
    framed
}

impl TestClient {
    /// A client of a server in this process, over an in-process pipe.
    pub fn start() -> TestClient {
        let (client_end, server_end) = tokio::io::duplex(1 << 20);
        let (server_read, server_write) = tokio::io::split(server_end);
        tokio::spawn(wrl_lsp::serve(server_read, server_write));
        let (read, write) = tokio::io::split(client_end);
        TestClient::over(Box::new(read), Box::new(write), None)
    }

    /// A client of `command`, a server on its standard input and output (pipes), as an
    /// editor runs one.
    pub fn spawn(mut command: tokio::process::Command) -> TestClient {
        let mut child = command
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .kill_on_drop(true)
            .spawn()
            .expect("the server's process");
        let write = child.stdin.take().expect("its standard input");
        let read = child.stdout.take().expect("its standard output");
        TestClient::over(Box::new(read), Box::new(write), Some(child))
    }

    fn over(read: Reader, write: Writer, child: Option<tokio::process::Child>) -> TestClient {
        TestClient {
            write,
            read: BufReader::new(read),
            next_id: 1,
            notifications: Vec::new(),
            child,
        }
    }

    pub async fn send(&mut self, msg: Value) {
        self.send_framed(&frame(&msg)).await;
    }

    /// Writes a message framed beforehand with [`frame`] (benchmarks time the server, not the
    /// client's serializing).
    pub async fn send_framed(&mut self, framed: &[u8]) {
        self.write.write_all(framed).await.unwrap();
    }

    pub async fn receive(&mut self) -> Value {
        let mut len = 0usize;
        loop {
            let mut line = String::new();
            self.read.read_line(&mut line).await.unwrap();
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(v) = line.strip_prefix("Content-Length: ") {
                len = v.parse().unwrap();
            }
        }
        let mut body = vec![0; len];
        self.read.read_exact(&mut body).await.unwrap();
        serde_json::from_slice(&body).unwrap()
    }

    pub async fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}))
            .await;
        loop {
            let msg = tokio::time::timeout(Duration::from_secs(10), self.receive())
                .await
                .expect("a response in time");
            if msg.get("id") == Some(&json!(id)) && msg.get("method").is_none() {
                return msg;
            }
            self.notifications.push(msg);
        }
    }

    pub async fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}))
            .await;
    }

    /// The next `publishDiagnostics` for `uri`.
    pub async fn diagnostics(&mut self, uri: &str) -> Value {
        if let Some(i) = self.notifications.iter().position(|n| {
            n["method"] == "textDocument/publishDiagnostics" && n["params"]["uri"] == uri
        }) {
            return self.notifications.remove(i)["params"].clone();
        }
        loop {
            let msg = tokio::time::timeout(Duration::from_secs(10), self.receive())
                .await
                .expect("diagnostics in time");
            if msg["method"] == "textDocument/publishDiagnostics" && msg["params"]["uri"] == uri {
                return msg["params"].clone();
            }
        }
    }

    pub async fn initialize(&mut self, capabilities: Value) -> Value {
        let r = self
            .request(
                "initialize",
                json!({"processId": null, "rootUri": null, "capabilities": capabilities}),
            )
            .await;
        self.notify("initialized", json!({})).await;
        r["result"].clone()
    }

    pub async fn open(&mut self, uri: &str, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "vrml", "version": 1, "text": text}}),
        )
        .await;
    }
}

/// Line and UTF-16 column of the `nth` occurrence of `needle`.
pub fn pos_of(text: &str, needle: &str, nth: usize) -> Value {
    let at = text.match_indices(needle).nth(nth).unwrap().0;
    let line = text[..at].matches('\n').count();
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    json!({"line": line, "character": text[start..at].encode_utf16().count()})
}

/// Line and UTF-16 column of a byte offset.
pub fn pos_at(text: &str, at: usize) -> Value {
    let line = text[..at].matches('\n').count();
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    json!({"line": line, "character": text[start..at].encode_utf16().count()})
}

/// The byte offset of an LSP position (UTF-16 columns).
pub fn offset_of(text: &str, pos: &Value) -> usize {
    let (line, col) = (
        pos["line"].as_u64().unwrap() as usize,
        pos["character"].as_u64().unwrap() as usize,
    );
    let start = text
        .split_inclusive('\n')
        .take(line)
        .map(str::len)
        .sum::<usize>();
    let mut units = 0;
    for (i, ch) in text[start..].char_indices() {
        if units >= col || ch == '\n' {
            return start + i;
        }
        units += ch.len_utf16();
    }
    text.len()
}

/// Applies a list of LSP text edits (all against the original text) as a client would.
pub fn apply_lsp_edits(text: &str, edits: &[Value]) -> String {
    let mut spans: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|e| {
            (
                offset_of(text, &e["range"]["start"]),
                offset_of(text, &e["range"]["end"]),
                e["newText"].as_str().unwrap(),
            )
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse(s.0));
    let mut out = text.to_string();
    for (a, b, insert) in spans {
        out.replace_range(a..b, insert);
    }
    out
}

impl TestClient {
    /// Waits for the server's request `method` and answers it with `result`; returns its params.
    pub async fn answer(&mut self, method: &str, result: Value) -> Value {
        let msg = match self
            .notifications
            .iter()
            .position(|n| n["method"] == method && n.get("id").is_some())
        {
            Some(i) => self.notifications.remove(i),
            None => loop {
                let msg = tokio::time::timeout(Duration::from_secs(10), self.receive())
                    .await
                    .expect("the request in time");
                if msg["method"] == method && msg.get("id").is_some() {
                    break msg;
                }
                self.notifications.push(msg);
            },
        };
        self.send(json!({"jsonrpc": "2.0", "id": msg["id"], "result": result}))
            .await;
        msg["params"].clone()
    }
}

/// The point and coordIndex lists of a `(n - 1) × (n - 1)` grid of quads, gently bumped: a
/// mesh big enough that coding makes it smaller. Its points are `k % n * x_step`,
/// `k / n * y_step`, `k % 3 * z_step`.
pub fn quad_grid(n: usize, steps: (f64, f64, f64)) -> (String, String) {
    let points: Vec<String> = (0..n * n)
        .map(|k| {
            format!(
                "{} {} {}",
                (k % n) as f64 * steps.0,
                (k / n) as f64 * steps.1,
                (k % 3) as f64 * steps.2
            )
        })
        .collect();
    let index: Vec<String> = (0..n - 1)
        .flat_map(|j| (0..n - 1).map(move |i| j * n + i))
        .map(|a| format!("{} {} {} {} -1", a, a + 1, a + n + 1, a + n))
        .collect();
    (points.join(", "), index.join(" "))
}
