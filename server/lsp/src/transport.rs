//! The base protocol on our side of the pipe: frames in, frames out, and the loop that joins
//! them to tower-lsp-server's `LspService`.
//!
//! tower-lsp-server's own `Server` reads through a codec whose buffer keeps the capacity of
//! the largest message it ever read, so one 50 MB `didOpen` left 50 MB behind for the life of
//! the server. [`FrameReader`] owns its buffer: a body is read into room reserved for exactly
//! its length, and once a message bigger than [`KEEP_AT_MOST`] has been parsed the buffer is
//! replaced by a small one.
//!
//! [`run`] joins three parts in one task:
//! * the reader takes frames in order, starts each request or notification on the service
//!   (poll_ready, then call) and hands the client's responses to the `ClientSocket`;
//! * the runner drives the service's futures together (a slow request does not hold up the
//!   next), first polling each in the order it arrived: a `didChange` queues its change
//!   before its first await, so changes are applied in order (see [`crate::server`]);
//! * the writer writes the service's responses and the server's own requests and
//!   notifications, one frame each, and nothing else.
//!
//! After `exit`, or at the end of the input, reading stops at once; the futures still running
//! are polled once more and dropped, what is done by then is written, and [`run`] returns
//! whether a `shutdown` request came first (the process's exit code follows it).
//!
//! Two things the service would pass over in silence are handled here: a request whose method
//! starts with `$/` (the protocol defines none, and the service drops what it does not know
//! under that prefix, leaving the client waiting) is answered with MethodNotFound, and a
//! `didOpen` whose parameters do not decode is reported to the client with
//! `window/logMessage`.

use std::future::Future;
use std::io;
use std::pin::pin;
use std::task::{Context, Poll, Waker};

use futures::stream::{FuturesUnordered, Stream, StreamExt};
use futures::{Sink, SinkExt};
use serde::Serialize;
use serde_json::Value;
use tokio::io::{AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt};
use tokio::sync::mpsc;
use tower_lsp_server::jsonrpc::{Error, Id, Request, Response};
use tower_lsp_server::ClientSocket;

use crate::held_text;
use tower_service::Service;

/// A buffer grown past this for a message is let go after it.
pub const KEEP_AT_MOST: usize = 1 << 20;
/// The buffer's size between big messages.
const SMALL: usize = 8 << 10;
/// Less room than this left in the buffer: make more before reading.
const MIN_READ: usize = 2 << 10;
/// Headers longer than this are garbage.
const MAX_HEADERS: usize = 8 << 10;
/// Bodies longer than this are refused (and skipped, unread).
const MAX_BODY: usize = 1 << 30;
/// What a header block starts with, looked for again after a block without a usable length.
const MARKER: &[u8] = b"Content-Length";

/// Why a frame gave no message. The reader has already moved past it.
#[derive(Debug)]
pub enum FrameError {
    /// Headers without a usable length or content type; the body was skipped when its length
    /// was known, else everything up to the next `Content-Length`.
    Headers(String),
    /// The body is not JSON.
    Json(serde_json::Error),
}

/// Reads base-protocol frames (`Content-Length: N`, optionally `Content-Type`, a blank line,
/// N bytes of JSON) into a buffer it owns.
pub struct FrameReader<R> {
    input: R,
    /// `buf[start..]` is read and not yet taken.
    buf: Vec<u8>,
    start: usize,
    /// The last header block had no usable length: skip to the next `Content-Length`.
    resync: bool,
}

impl<R: AsyncRead + Unpin> FrameReader<R> {
    pub fn new(input: R) -> FrameReader<R> {
        FrameReader {
            input,
            buf: Vec::with_capacity(SMALL),
            start: 0,
            resync: false,
        }
    }

    /// The buffer's capacity (for the tests: a big message must not keep it).
    pub fn capacity(&self) -> usize {
        self.buf.capacity()
    }

    /// The next message's body as JSON, or why that frame was no good; `None` at the end of
    /// the input (a message cut short there is dropped).
    pub async fn next(&mut self) -> io::Result<Option<Result<Value, FrameError>>> {
        loop {
            if self.resync && !self.skip_to_marker() {
                if !self.fill().await? {
                    return Ok(None);
                }
                continue;
            }
            let pending = &self.buf[self.start..];
            let searched = &pending[..pending.len().min(MAX_HEADERS + 4)];
            let Some(end) = searched.windows(4).position(|w| w == b"\r\n\r\n") else {
                if pending.len() > MAX_HEADERS {
                    self.start = self.buf.len();
                    self.resync = true;
                    return Ok(Some(Err(FrameError::Headers(format!(
                        "no end of the headers in {MAX_HEADERS} bytes"
                    )))));
                }
                if !self.fill().await? {
                    return Ok(None);
                }
                continue;
            };
            let headers = parse_headers(&pending[..end]);
            self.start += end + 4;
            let message = match headers {
                Ok(length) if length <= MAX_BODY => {
                    if !self.fill_to(length).await? {
                        return Ok(None);
                    }
                    let body = &self.buf[self.start..self.start + length];
                    let parsed = serde_json::from_slice(body).map_err(FrameError::Json);
                    self.start += length;
                    parsed
                }
                Ok(length) => {
                    if !self.skip(length).await? {
                        return Ok(None);
                    }
                    Err(FrameError::Headers(format!(
                        "a body of {length} bytes is more than the {MAX_BODY} taken"
                    )))
                }
                Err((Some(length), why)) => {
                    if !self.skip(length).await? {
                        return Ok(None);
                    }
                    Err(FrameError::Headers(why))
                }
                Err((None, why)) => {
                    self.resync = true;
                    Err(FrameError::Headers(why))
                }
            };
            self.release_if_big();
            return Ok(Some(message));
        }
    }

    /// Reads once more; false at the end of the input.
    async fn fill(&mut self) -> io::Result<bool> {
        if self.start == self.buf.len() {
            self.buf.clear();
            self.start = 0;
        }
        if self.buf.capacity() - self.buf.len() < MIN_READ {
            self.buf.drain(..self.start);
            self.start = 0;
            if self.buf.capacity() - self.buf.len() < MIN_READ {
                self.buf.reserve(SMALL);
            }
        }
        Ok(self.input.read_buf(&mut self.buf).await? > 0)
    }

    /// Reads until `length` bytes are there after `start`, in room reserved for exactly that
    /// (a big body is read once, without the copies of a buffer that doubles); false at the
    /// end of the input.
    async fn fill_to(&mut self, length: usize) -> io::Result<bool> {
        if self.buf.len() - self.start >= length {
            return Ok(true);
        }
        self.buf.drain(..self.start);
        self.start = 0;
        self.buf.reserve_exact(length - self.buf.len());
        while self.buf.len() < length {
            if self.input.read_buf(&mut self.buf).await? == 0 {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Reads past `length` bytes without keeping them; false at the end of the input.
    async fn skip(&mut self, mut length: usize) -> io::Result<bool> {
        loop {
            let here = (self.buf.len() - self.start).min(length);
            self.start += here;
            length -= here;
            if length == 0 {
                return Ok(true);
            }
            if !self.fill().await? {
                return Ok(false);
            }
        }
    }

    /// Drops what comes before the next `Content-Length`; false when it is not there yet (the
    /// bytes that could be its start are kept).
    fn skip_to_marker(&mut self) -> bool {
        let pending = &self.buf[self.start..];
        match pending
            .windows(MARKER.len())
            .position(|w| w.eq_ignore_ascii_case(MARKER))
        {
            Some(at) => {
                self.start += at;
                self.resync = false;
                true
            }
            None => {
                self.start += pending.len().saturating_sub(MARKER.len() - 1);
                false
            }
        }
    }

    /// After a big message, a small buffer takes over what is left.
    fn release_if_big(&mut self) {
        if self.buf.capacity() > KEEP_AT_MOST {
            let rest = &self.buf[self.start..];
            let mut small = Vec::with_capacity(SMALL.max(rest.len()));
            small.extend_from_slice(rest);
            self.buf = small;
            self.start = 0;
        }
    }
}

/// The body's length from a header block (without the blank line), or why there is none
/// (with the length when that much was readable, so that the body can be skipped).
fn parse_headers(block: &[u8]) -> Result<usize, (Option<usize>, String)> {
    let mut length = None;
    let mut bad_type = None;
    for line in block.split(|&b| b == b'\n') {
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let Ok(line) = std::str::from_utf8(line) else {
            return Err((length, "a header is not UTF-8".into()));
        };
        let Some((name, value)) = line.split_once(':') else {
            return Err((length, format!("not a header: {line:?}")));
        };
        let (name, value) = (name.trim(), value.trim());
        if name.eq_ignore_ascii_case("Content-Length") {
            match value.parse::<usize>() {
                Ok(n) => length = Some(n),
                Err(e) => return Err((None, format!("Content-Length {value:?}: {e}"))),
            }
        } else if name.eq_ignore_ascii_case("Content-Type") {
            // The protocol's only charset is UTF-8, also when none is named.
            let charset = value
                .split(';')
                .skip(1)
                .find_map(|p| p.trim().strip_prefix("charset="));
            if let Some(c) = charset
                .map(|c| c.trim_matches('"'))
                .filter(|c| !c.eq_ignore_ascii_case("utf-8") && !c.eq_ignore_ascii_case("utf8"))
            {
                bad_type = Some(format!("charset {c:?} (only UTF-8 is taken)"));
            }
        }
    }
    match (length, bad_type) {
        (Some(n), None) => Ok(n),
        (n, Some(why)) => Err((n, why)),
        (None, None) => Err((None, "no Content-Length header".into())),
    }
}

/// A message from the client: a request or notification when it has a method, else a
/// response to one of ours. `from_value` moves the strings: a big document's text is not
/// copied again.
fn message(value: Value) -> Result<Incoming, serde_json::Error> {
    if value.get("method").is_some() {
        serde_json::from_value(value).map(Incoming::Request)
    } else {
        serde_json::from_value(value).map(Incoming::Response)
    }
}

enum Incoming {
    Request(Request),
    Response(Response),
}

/// What the writer writes: a response, or a notification of the transport's own.
#[derive(Serialize)]
#[serde(untagged)]
enum Outgoing {
    Response(Response),
    Notification(Request),
}

/// Why a `didOpen`'s parameters cannot be used, checked on the JSON without copying the text
/// (the service would drop such a notification without a word).
fn bad_did_open(params: Option<&Value>) -> Option<String> {
    let Some(item) = params.and_then(|p| p.get("textDocument")) else {
        return Some("didOpen without a textDocument".into());
    };
    let uri = item.get("uri").and_then(Value::as_str);
    let Some(uri) = uri else {
        return Some("didOpen without a string uri".into());
    };
    if uri.parse::<tower_lsp_server::ls_types::Uri>().is_err() {
        return Some(format!("didOpen of {uri:?}: the URI does not parse"));
    }
    if item.get("text").and_then(Value::as_str).is_none() {
        return Some(format!("didOpen of {uri}: no text string"));
    }
    if item.get("languageId").and_then(Value::as_str).is_none() {
        return Some(format!("didOpen of {uri}: no languageId string"));
    }
    let version = item.get("version").and_then(Value::as_i64);
    if version.is_none_or(|v| i32::try_from(v).is_err()) {
        return Some(format!("didOpen of {uri}: the version is not an integer"));
    }
    None
}

/// A `window/logMessage` notification of a warning.
fn log_warning(message: String) -> Request {
    Request::build("window/logMessage")
        .params(serde_json::json!({"type": 2, "message": message}))
        .finish()
}

/// Serves `service` over `input` and `output` until `exit` or the end of the input; `socket`
/// is the service's way to the client (from `LspService::new`). True when the client asked
/// for `shutdown` before it stopped.
pub async fn run<I, O, S>(input: I, output: O, service: S, socket: ClientSocket) -> bool
where
    I: AsyncRead + Unpin,
    O: AsyncWrite,
    S: Service<Request, Response = Option<Response>>,
{
    let (to_client, from_client) = socket.split();
    let (calls_tx, calls_rx) = mpsc::unbounded_channel();
    let (out_tx, out_rx) = mpsc::unbounded_channel();
    let (shut_down, (), ()) = tokio::join!(
        read(
            FrameReader::new(input),
            service,
            from_client,
            calls_tx,
            out_tx.clone()
        ),
        drive(calls_rx, out_tx),
        write(output, out_rx, to_client),
    );
    shut_down
}

/// The reader: starts each request and notification on the service, in order, and routes the
/// client's responses; malformed frames are answered with an error (id null). Returns whether
/// a `shutdown` request came.
async fn read<R, S, K>(
    mut frames: FrameReader<R>,
    mut service: S,
    mut from_client: K,
    calls: mpsc::UnboundedSender<S::Future>,
    out: mpsc::UnboundedSender<Outgoing>,
) -> bool
where
    R: AsyncRead + Unpin,
    S: Service<Request, Response = Option<Response>>,
    K: Sink<Response> + Unpin,
{
    let mut shut_down = false;
    while let Ok(Some(frame)) = frames.next().await {
        let error = match frame.map(message) {
            Ok(Ok(Incoming::Request(request))) => {
                if let Some(id) = request.id().filter(|_| request.method().starts_with("$/")) {
                    let _ = out.send(Outgoing::Response(Response::from_error(
                        id.clone(),
                        Error::method_not_found(),
                    )));
                    continue;
                }
                if request.method() == "textDocument/didOpen" {
                    if let Some(why) = bad_did_open(request.params()) {
                        let _ = out.send(Outgoing::Notification(log_warning(format!(
                            "{why}; the document is not opened"
                        ))));
                        continue;
                    }
                }
                shut_down |= request.method() == "shutdown";
                if std::future::poll_fn(|cx| service.poll_ready(cx))
                    .await
                    .is_err()
                {
                    break; // The service has exited.
                }
                // The protocol's exit is immediate, whether or not the client closes its end.
                let exit = request.method() == "exit";
                let _ = calls.send(service.call(request));
                if exit {
                    break;
                }
                continue;
            }
            Ok(Ok(Incoming::Response(response))) => {
                let _ = from_client.send(response).await;
                continue;
            }
            Ok(Err(e)) if e.is_data() => Error::invalid_request(),
            Ok(Err(_)) | Err(_) => Error::parse_error(),
        };
        let _ = out.send(Outgoing::Response(Response::from_error(Id::Null, error)));
    }
    shut_down
}

/// The runner: drives the service's futures together and queues their responses. A future
/// pushed is first polled after those pushed before it, so they start in arrival order. When
/// the reader has stopped, each future left is polled once more, so that what is done by then
/// is still answered (a request before `exit`: exit cancels it, or a `shutdown` that came just
/// before), and the rest is dropped.
async fn drive<F, E>(mut calls: mpsc::UnboundedReceiver<F>, out: mpsc::UnboundedSender<Outgoing>)
where
    F: Future<Output = Result<Option<Response>, E>>,
{
    let mut running = FuturesUnordered::new();
    loop {
        tokio::select! {
            call = calls.recv() => match call {
                Some(call) => running.push(call),
                None => {
                    let mut cx = Context::from_waker(Waker::noop());
                    for call in std::pin::Pin::new(&mut running).iter_pin_mut() {
                        if let Poll::Ready(Ok(Some(response))) = call.poll(&mut cx) {
                            let _ = out.send(Outgoing::Response(response));
                        }
                    }
                    return;
                }
            },
            Some(done) = running.next(), if !running.is_empty() => {
                if let Ok(Some(response)) = done {
                    let _ = out.send(Outgoing::Response(response));
                }
            }
        }
    }
}

/// The writer: one frame per response and per server-to-client message, until the reader and
/// the runner have both stopped; then the output is shut down (the client sees its end).
async fn write<O, Q>(output: O, mut out: mpsc::UnboundedReceiver<Outgoing>, mut to_client: Q)
where
    O: AsyncWrite,
    Q: Stream<Item = Request> + Unpin,
{
    let mut output = pin!(output);
    let mut client_open = true;
    loop {
        let written = tokio::select! {
            response = out.recv() => match response {
                Some(Outgoing::Response(response)) => write_response(&mut output, response).await,
                Some(notification) => write_frame(&mut output, notification).await,
                None => break,
            },
            request = to_client.next(), if client_open => match request {
                Some(request) => write_frame(&mut output, request).await,
                None => {
                    client_open = false;
                    Ok(())
                }
            },
        };
        if written.is_err() {
            // The client has gone; the reader will see the end of its input.
            return;
        }
    }
    let _ = output.shutdown().await;
}

/// A response, with the texts its result holds in [`held_text`] written in their places.
async fn write_response<W: AsyncWrite + Unpin>(
    output: &mut W,
    response: Response,
) -> io::Result<()> {
    let texts = response.result().map(held_text::take).unwrap_or_default();
    if texts.is_empty() {
        return write_frame(output, response).await;
    }
    let (id, result) = response.into_parts();
    let result = result.unwrap_or_default();
    write_frame(output, HeldReply { id, result, texts }).await
}

/// A successful response whose result holds placeholders of held texts.
struct HeldReply {
    id: Id,
    result: Value,
    texts: std::collections::HashMap<u64, String>,
}

impl Serialize for HeldReply {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(3))?;
        map.serialize_entry("jsonrpc", "2.0")?;
        let result = held_text::Resolved {
            value: &self.result,
            texts: &self.texts,
        };
        map.serialize_entry("result", &result)?;
        map.serialize_entry("id", &self.id)?;
        map.end()
    }
}

/// A body up to this size is serialized whole, then written; a longer one is serialized piece
/// by piece while it is written, so a 50 MB formatting reply never exists as one more 50 MB
/// buffer beside its JSON value.
const WHOLE_BODY_AT_MOST: usize = 1 << 20;
/// The size of the pieces of a streamed body.
const PIECE: usize = 256 << 10;

async fn write_frame<W, T>(output: &mut W, message: T) -> io::Result<()>
where
    W: AsyncWrite + Unpin,
    T: Serialize + Send + 'static,
{
    let mut small = CappedBody::default();
    match serde_json::to_writer(&mut small, &message) {
        Ok(()) => {
            write_header(output, small.bytes.len()).await?;
            output.write_all(&small.bytes).await?;
        }
        Err(_) if small.overflowed => {
            drop(small);
            let mut counted = CountedBody(0);
            serde_json::to_writer(&mut counted, &message)?;
            write_header(output, counted.0).await?;
            let (pieces_tx, mut pieces) = mpsc::channel(2);
            let serializing = tokio::task::spawn_blocking(move || {
                let mut out = PiecedBody {
                    piece: Vec::with_capacity(PIECE),
                    pieces: pieces_tx,
                };
                serde_json::to_writer(&mut out, &message)?;
                out.send()
            });
            while let Some(piece) = pieces.recv().await {
                output.write_all(&piece).await?;
            }
            serializing.await.map_err(io::Error::other)??;
        }
        Err(e) => return Err(e.into()),
    }
    output.flush().await
}

async fn write_header<W: AsyncWrite + Unpin>(output: &mut W, length: usize) -> io::Result<()> {
    output
        .write_all(format!("Content-Length: {length}\r\n\r\n").as_bytes())
        .await
}

/// A body that refuses to grow past [`WHOLE_BODY_AT_MOST`].
#[derive(Default)]
struct CappedBody {
    bytes: Vec<u8>,
    overflowed: bool,
}

impl io::Write for CappedBody {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.bytes.len() + buf.len() > WHOLE_BODY_AT_MOST {
            self.overflowed = true;
            return Err(io::Error::other("the body is streamed"));
        }
        self.bytes.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Counts a body's bytes without keeping them (its Content-Length comes first).
struct CountedBody(usize);

impl io::Write for CountedBody {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0 += buf.len();
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Hands a body to the writer in pieces of [`PIECE`] bytes (on a blocking thread: serde's
/// serializer cannot await).
struct PiecedBody {
    piece: Vec<u8>,
    pieces: mpsc::Sender<Vec<u8>>,
}

impl PiecedBody {
    fn send(&mut self) -> io::Result<()> {
        let piece = std::mem::replace(&mut self.piece, Vec::with_capacity(PIECE));
        self.pieces
            .blocking_send(piece)
            .map_err(|_| io::Error::from(io::ErrorKind::BrokenPipe))
    }
}

impl io::Write for PiecedBody {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.piece.extend_from_slice(buf);
        if self.piece.len() >= PIECE {
            self.send()?;
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::collections::VecDeque;
    use std::pin::Pin;

    use serde_json::json;
    use tokio::io::{AsyncBufReadExt, BufReader, ReadBuf};

    use super::*;

    /// Input that hands out one chunk per read.
    struct Chunks(VecDeque<Vec<u8>>);

    impl AsyncRead for Chunks {
        fn poll_read(
            mut self: Pin<&mut Self>,
            _: &mut Context<'_>,
            buf: &mut ReadBuf<'_>,
        ) -> Poll<io::Result<()>> {
            if let Some(mut chunk) = self.0.pop_front() {
                let n = chunk.len().min(buf.remaining());
                buf.put_slice(&chunk[..n]);
                if n < chunk.len() {
                    self.0.push_front(chunk.split_off(n));
                }
            }
            Poll::Ready(Ok(()))
        }
    }

    fn frame(body: &str) -> Vec<u8> {
        format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
    }

    fn reader(chunks: Vec<Vec<u8>>) -> FrameReader<Chunks> {
        FrameReader::new(Chunks(chunks.into()))
    }

    async fn next_value<R: AsyncRead + Unpin>(r: &mut FrameReader<R>) -> Value {
        r.next()
            .await
            .unwrap()
            .expect("a message")
            .expect("a good frame")
    }

    /// Frames written whole and frames written in pieces read back as what was sent, each with
    /// its exact length, in order.
    #[tokio::test]
    async fn small_and_streamed_bodies_are_framed_exactly() {
        let big = "a\"\u{e9}\\".repeat(3 * WHOLE_BODY_AT_MOST / 4);
        let messages = [
            json!({"small": 1}),
            json!({"big": [big, 7]}),
            json!("after"),
        ];
        let mut out: Vec<u8> = Vec::new();
        for m in &messages {
            write_frame(&mut out, m.clone()).await.unwrap();
        }
        assert!(
            out.len() > 2 * WHOLE_BODY_AT_MOST,
            "the big body is streamed"
        );
        let mut r = reader(out.chunks(100_000).map(<[u8]>::to_vec).collect());
        for m in &messages {
            assert_eq!(&next_value(&mut r).await, m);
        }
        assert!(r.next().await.unwrap().is_none());
    }

    #[tokio::test]
    async fn a_message_split_across_reads() {
        let whole = frame(r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#);
        let chunks = vec![
            whole[..5].to_vec(),
            whole[5..17].to_vec(),
            whole[17..19].to_vec(),
            whole[19..30].to_vec(),
            whole[30..].to_vec(),
        ];
        let mut r = reader(chunks);
        assert_eq!(next_value(&mut r).await["method"], "initialized");
        assert!(r.next().await.unwrap().is_none());
    }

    #[tokio::test]
    async fn every_byte_in_its_own_read() {
        let whole = [frame(r#"{"a":1}"#), frame(r#"{"b":2}"#)].concat();
        let mut r = reader(whole.iter().map(|&b| vec![b]).collect());
        assert_eq!(next_value(&mut r).await, json!({"a": 1}));
        assert_eq!(next_value(&mut r).await, json!({"b": 2}));
        assert!(r.next().await.unwrap().is_none());
    }

    #[tokio::test]
    async fn two_messages_in_one_read() {
        let mut both = frame(r#"{"a":1}"#);
        both.extend(frame(r#"{"b":[2]}"#));
        let mut r = reader(vec![both]);
        assert_eq!(next_value(&mut r).await, json!({"a": 1}));
        assert_eq!(next_value(&mut r).await, json!({"b": [2]}));
        assert!(r.next().await.unwrap().is_none());
    }

    #[tokio::test]
    async fn content_type_and_other_headers() {
        let body = r#"{"a":1}"#;
        let typed = format!("Content-Type: application/vscode-jsonrpc; charset=utf-8\r\ncontent-length: {}\r\nX-Other: 1\r\n\r\n{body}", body.len());
        let latin = format!("Content-Length: {}\r\nContent-Type: application/vscode-jsonrpc; charset=latin1\r\n\r\n{body}", body.len());
        let mut r = reader(vec![
            typed.into_bytes(),
            latin.into_bytes(),
            frame(r#"{"b":2}"#),
        ]);
        assert_eq!(next_value(&mut r).await, json!({"a": 1}));
        // Another charset: refused, and its body is skipped by its length.
        assert!(matches!(
            r.next().await.unwrap(),
            Some(Err(FrameError::Headers(_)))
        ));
        assert_eq!(next_value(&mut r).await, json!({"b": 2}));
    }

    #[tokio::test]
    async fn a_bad_content_length_then_a_good_message() {
        let body = r#"{"a":1}"#;
        let bad = format!("Content-Length: seven\r\n\r\n{body}");
        let missing = format!("Content-Size: 7\r\n\r\n{body}");
        for headers in [bad, missing] {
            let mut r = reader(vec![headers.into_bytes(), frame(r#"{"b":2}"#)]);
            match r.next().await.unwrap() {
                Some(Err(FrameError::Headers(why))) => {
                    assert!(why.contains("Content-Length"), "{why}")
                }
                other => panic!("{other:?}"),
            }
            // Without a length the body is passed over up to the next message.
            assert_eq!(next_value(&mut r).await, json!({"b": 2}));
            assert!(r.next().await.unwrap().is_none());
        }
        // Garbage with no header end at all: one error, then the next message.
        let mut r = reader(vec![vec![b'x'; 3 * MAX_HEADERS], frame(r#"{"b":2}"#)]);
        assert!(matches!(
            r.next().await.unwrap(),
            Some(Err(FrameError::Headers(_)))
        ));
        assert_eq!(next_value(&mut r).await, json!({"b": 2}));
    }

    #[tokio::test]
    async fn bad_json_is_an_error_and_the_next_message_is_read() {
        let mut r = reader(vec![
            frame(r#"{"jsonrpc":"2.0","method":"#),
            frame(r#"{"b":2}"#),
        ]);
        assert!(matches!(
            r.next().await.unwrap(),
            Some(Err(FrameError::Json(_)))
        ));
        assert_eq!(next_value(&mut r).await, json!({"b": 2}));
    }

    #[tokio::test]
    async fn a_message_cut_short_by_the_end_is_dropped() {
        let whole = frame(r#"{"a":1}"#);
        let mut r = reader(vec![whole[..whole.len() - 2].to_vec()]);
        assert!(r.next().await.unwrap().is_none());
    }

    #[tokio::test]
    async fn a_big_message_does_not_keep_its_buffer() {
        let text = "x".repeat(3 * KEEP_AT_MOST);
        let big =
            frame(&json!({"jsonrpc": "2.0", "method": "m", "params": {"text": text}}).to_string());
        let small = frame(r#"{"b":2}"#);
        // In pieces of 64 KiB, as a pipe gives them, with the small message behind the big one.
        let mut input = big.clone();
        input.extend(&small);
        let mut r = reader(input.chunks(64 << 10).map(<[u8]>::to_vec).collect());
        let before = r.capacity();
        assert!(before <= KEEP_AT_MOST);
        assert_eq!(
            next_value(&mut r).await["params"]["text"]
                .as_str()
                .map(str::len),
            Some(text.len())
        );
        assert!(r.capacity() <= KEEP_AT_MOST, "{} bytes kept", r.capacity());
        assert_eq!(next_value(&mut r).await, json!({"b": 2}));
        assert!(r.capacity() <= KEEP_AT_MOST);
    }

    /// The whole server over a pipe: raw frames in, frames out.
    struct Raw {
        write: tokio::io::WriteHalf<tokio::io::DuplexStream>,
        read: BufReader<tokio::io::ReadHalf<tokio::io::DuplexStream>>,
    }

    impl Raw {
        fn start() -> (Raw, tokio::task::JoinHandle<bool>) {
            let (client, server) = tokio::io::duplex(1 << 16);
            let (server_read, server_write) = tokio::io::split(server);
            let served = tokio::spawn(crate::serve(server_read, server_write));
            let (read, write) = tokio::io::split(client);
            (
                Raw {
                    write,
                    read: BufReader::new(read),
                },
                served,
            )
        }

        async fn send(&mut self, bytes: &[u8]) {
            self.write.write_all(bytes).await.unwrap();
        }

        /// The next frame, or `None` when the server has closed its end.
        async fn receive(&mut self) -> Option<Value> {
            let mut length = None;
            loop {
                let mut line = String::new();
                if self.read.read_line(&mut line).await.unwrap() == 0 {
                    return None;
                }
                match line.trim_end() {
                    "" => break,
                    l => {
                        length = Some(
                            l.strip_prefix("Content-Length: ")
                                .expect("only Content-Length")
                                .parse::<usize>()
                                .unwrap(),
                        )
                    }
                }
            }
            let mut body = vec![0; length.expect("a length")];
            self.read.read_exact(&mut body).await.unwrap();
            Some(serde_json::from_slice(&body).expect("JSON"))
        }

        async fn response(&mut self, id: Value) -> Value {
            loop {
                let msg = self.receive().await.expect("a response");
                if msg.get("method").is_none() && msg["id"] == id {
                    return msg;
                }
            }
        }
    }

    fn message(msg: Value) -> Vec<u8> {
        frame(&msg.to_string())
    }

    #[tokio::test]
    async fn malformed_frames_are_answered_with_id_null() {
        let (mut c, _) = Raw::start();
        c.send(&frame(r#"{"jsonrpc":"2.0","method":"#)).await;
        let r = c.receive().await.unwrap();
        assert_eq!(
            r,
            json!({"jsonrpc": "2.0", "error": {"code": -32700, "message": "Parse error"}, "id": null})
        );
        c.send(b"Content-Length: x\r\n\r\n{}").await;
        assert_eq!(c.receive().await.unwrap()["error"]["code"], -32700);
        // JSON, but not a message.
        c.send(&frame(r#"{"jsonrpc":"2.0","method":7,"id":1}"#))
            .await;
        let r = c.receive().await.unwrap();
        assert_eq!(
            (r["error"]["code"].clone(), r["id"].clone()),
            (json!(-32600), Value::Null)
        );
        // And the server still serves.
        c.send(&message(json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}))).await;
        assert!(c.response(json!(1)).await["result"]["capabilities"].is_object());
    }

    #[tokio::test]
    async fn exit_stops_the_server_with_the_input_still_open() {
        let (mut c, served) = Raw::start();
        c.send(&message(json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}))).await;
        c.response(json!(1)).await;
        c.send(&message(
            json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}),
        ))
        .await;
        c.send(&message(
            json!({"jsonrpc": "2.0", "id": 2, "method": "shutdown"}),
        ))
        .await;
        assert_eq!(c.response(json!(2)).await["result"], Value::Null);
        c.send(&message(json!({"jsonrpc": "2.0", "method": "exit"})))
            .await;
        // `c.write` stays open; the server ends and closes its output, and says that the
        // client shut it down first.
        assert!(served.await.unwrap());
        while c.receive().await.is_some() {}
    }

    #[tokio::test]
    async fn a_request_waiting_on_the_client_neither_blocks_others_nor_outlives_its_cancel() {
        let (mut c, _) = Raw::start();
        c.send(&message(json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}))).await;
        c.response(json!(1)).await;
        c.send(&message(
            json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}),
        ))
        .await;
        let n = 6;
        let points: Vec<String> = (0..n * n)
            .map(|k| format!("{} {} {}", k % n, k / n, k % 3))
            .collect();
        let faces: Vec<String> = (0..n - 1)
            .flat_map(|j| (0..n - 1).map(move |i| j * n + i))
            .map(|a| format!("{} {} {} {} -1", a, a + 1, a + n + 1, a + n))
            .collect();
        let text = format!("#VRML V2.0 utf8\nShape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ {} ] }} coordIndex [ {} ] }} }}\n", points.join(", "), faces.join(" "));
        let uri = "file:///grid.wrl";
        c.send(&message(json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": {"uri": uri, "languageId": "vrml", "version": 1, "text": text}}}))).await;
        // "Encode all" waits for the client to apply its edit, which this client never does.
        c.send(&message(json!({"jsonrpc": "2.0", "id": 2, "method": "workspace/executeCommand", "params": {"command": "wrlc.encodeAll", "arguments": [uri]}}))).await;
        loop {
            let msg = c.receive().await.expect("the server's applyEdit");
            assert_ne!(msg["id"], json!(2), "{msg}");
            if msg["method"] == "workspace/applyEdit" {
                break;
            }
        }
        // Meanwhile another request is answered,
        let at = json!({"textDocument": {"uri": uri}, "position": {"line": 1, "character": 3}});
        c.send(&message(
            json!({"jsonrpc": "2.0", "id": 3, "method": "textDocument/hover", "params": at}),
        ))
        .await;
        assert!(c.response(json!(3)).await["result"]["contents"].is_object());
        // and the waiting one ends when it is cancelled.
        c.send(&message(
            json!({"jsonrpc": "2.0", "method": "$/cancelRequest", "params": {"id": 2}}),
        ))
        .await;
        assert_eq!(c.response(json!(2)).await["error"]["code"], -32800);
    }
}
