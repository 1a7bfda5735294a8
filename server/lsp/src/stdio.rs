//! Standard input and output as the runtime's own non-blocking streams, where they can be.
//!
//! tokio's `stdin()` and `stdout()` work on a blocking thread: every read waits there and then
//! wakes an async thread, and every write is handed to such a thread and its end handed back.
//! After the user pauses, each of those hand-offs wakes a thread that has gone idle, which on
//! the machines measured here cost more than the server's own work for a keystroke. An editor
//! starts the server with pipes (Emacs, Vim) or socket pairs (Node.js and libuv, so VS Code
//! and Neovim) on both streams: those are made non-blocking and driven by the runtime's
//! reactor, so a message is read by the async thread that the kernel wakes and a reply is
//! written by the thread that made it. Anything else (a terminal, a file) keeps tokio's
//! streams.

use std::fs::File;
use std::io;
use std::os::fd::{AsFd, OwnedFd};
use std::os::unix::fs::FileTypeExt;
use std::pin::Pin;
use std::task::{Context, Poll};

use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};

/// The server's input: a pipe or socket read by the reactor, or tokio's `stdin()`.
pub enum Input {
    Pipe(tokio::net::unix::pipe::Receiver),
    Socket(tokio::net::UnixStream),
    Blocking(tokio::io::Stdin),
}

/// The server's output, likewise.
pub enum Output {
    Pipe(tokio::net::unix::pipe::Sender),
    Socket(tokio::net::UnixStream),
    Blocking(tokio::io::Stdout),
}

/// What a standard stream is, for the choice above.
enum Kind {
    Pipe,
    Socket,
    Other,
}

/// A duplicate of `fd` and its kind (the duplicate shares the open file, so making it
/// non-blocking makes the standard stream so).
fn duplicate(fd: impl AsFd) -> Option<(OwnedFd, Kind)> {
    let owned = fd.as_fd().try_clone_to_owned().ok()?;
    let file = File::from(owned);
    let kind = file.metadata().ok().map(|m| m.file_type());
    let kind = match kind {
        Some(t) if t.is_fifo() => Kind::Pipe,
        Some(t) if t.is_socket() => Kind::Socket,
        _ => Kind::Other,
    };
    Some((OwnedFd::from(file), kind))
}

fn socket(fd: OwnedFd) -> io::Result<tokio::net::UnixStream> {
    let stream = std::os::unix::net::UnixStream::from(fd);
    stream.set_nonblocking(true)?;
    tokio::net::UnixStream::from_std(stream)
}

/// Standard input for the server (needs the runtime it will be used in).
pub fn input() -> Input {
    let made = duplicate(io::stdin()).and_then(|(fd, kind)| match kind {
        Kind::Pipe => tokio::net::unix::pipe::Receiver::from_owned_fd(fd)
            .ok()
            .map(Input::Pipe),
        Kind::Socket => socket(fd).ok().map(Input::Socket),
        Kind::Other => None,
    });
    made.unwrap_or_else(|| Input::Blocking(tokio::io::stdin()))
}

/// Standard output for the server (needs the runtime it will be used in).
pub fn output() -> Output {
    let made = duplicate(io::stdout()).and_then(|(fd, kind)| match kind {
        Kind::Pipe => tokio::net::unix::pipe::Sender::from_owned_fd(fd)
            .ok()
            .map(Output::Pipe),
        Kind::Socket => socket(fd).ok().map(Output::Socket),
        Kind::Other => None,
    });
    made.unwrap_or_else(|| Output::Blocking(tokio::io::stdout()))
}

impl AsyncRead for Input {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        match self.get_mut() {
            Input::Pipe(p) => Pin::new(p).poll_read(cx, buf),
            Input::Socket(s) => Pin::new(s).poll_read(cx, buf),
            Input::Blocking(b) => Pin::new(b).poll_read(cx, buf),
        }
    }
}

impl AsyncWrite for Output {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        match self.get_mut() {
            Output::Pipe(p) => Pin::new(p).poll_write(cx, buf),
            Output::Socket(s) => Pin::new(s).poll_write(cx, buf),
            Output::Blocking(b) => Pin::new(b).poll_write(cx, buf),
        }
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        match self.get_mut() {
            Output::Pipe(p) => Pin::new(p).poll_flush(cx),
            Output::Socket(s) => Pin::new(s).poll_flush(cx),
            Output::Blocking(b) => Pin::new(b).poll_flush(cx),
        }
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        match self.get_mut() {
            Output::Pipe(p) => Pin::new(p).poll_shutdown(cx),
            // A socket's write side is not shut: it may be the client's input too.
            Output::Socket(_) => Poll::Ready(Ok(())),
            Output::Blocking(b) => Pin::new(b).poll_shutdown(cx),
        }
    }
}
