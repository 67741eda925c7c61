//! The request heads a connection receives, checked before hyper sees them.
//!
//! hyper answers a head it cannot take (a request target over 64 KiB, headers beyond its
//! buffer, a malformed request line) by itself, with an empty body. [`HeadGuard`] sits
//! between the socket and hyper: it reads each request head in full (httparse, as hyper
//! does) and hands hyper only complete heads it will accept, then the body the head
//! announces (`Content-Length`), byte for byte. After a chunked body (`Transfer-Encoding`)
//! the bytes pass unchecked; the router closes such a connection after its response.
//!
//! A head that is malformed or beyond the limits is refused: in its place hyper reads a
//! stand-in request, answered (after every request before it, in order) with the
//! documented JSON error by the connection's service, which takes it from the shared
//! [`Refusal`]; then the connection closes. The rest of the client's request is read and
//! dropped for a bounded time first, so that the client sees the answer and not a reset.

use crate::error::ApiError;
use axum::http::StatusCode;
use std::future::Future;
use std::io;
use std::pin::Pin;
use std::sync::{Arc, Mutex};
use std::task::{ready, Context, Poll};
use std::time::Duration;
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};

/// Bounds on one request head.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadLimits {
    /// Longest request target (path and query) \[bytes\]; beyond it 414.
    pub max_target_bytes: usize,
    /// Longest head (request line and headers) \[bytes\]; beyond it 431.
    pub max_head_bytes: usize,
    /// Most header fields; beyond them 431.
    pub max_headers: usize,
}

/// How long a refused connection is drained before it closes, and how much of it.
const LINGER: Duration = Duration::from_secs(2);
const LINGER_BYTES: usize = 1 << 20;

/// What hyper reads in place of a refused head: a request its service answers with the
/// refusal ([`Refusal::take`]), then the connection closes.
const STAND_IN: &[u8] = b"GET / HTTP/1.1\r\nconnection: close\r\n\r\n";

/// The refusal of one of a connection's request heads, shared by its [`HeadGuard`] and
/// the service that answers the stand-in request.
#[derive(Debug, Clone, Default)]
pub struct Refusal(Arc<Mutex<Option<(u64, ApiError)>>>);

impl Refusal {
    /// The error to answer as the connection's `n`-th request (counted from 1), if that
    /// request is the stand-in of a refused head.
    pub fn take(&self, n: u64) -> Option<ApiError> {
        let mut r = self.0.lock().unwrap_or_else(|e| e.into_inner());
        match &*r {
            Some((k, _)) if *k == n => r.take().map(|(_, e)| e),
            _ => None,
        }
    }

    fn set(&self, n: u64, err: ApiError) {
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = Some((n, err));
    }
}

/// What the next bytes from the socket are.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Framing {
    /// A request head (or empty lines before one).
    Head,
    /// This many bytes of a body with a `Content-Length`.
    Body(u64),
    /// A chunked body: everything passes unchecked.
    Unchecked,
    /// The socket's end: hyper reads the end of the stream.
    End,
    /// Refused: after the stand-in request nothing more is read until the shutdown.
    Held,
}

/// The close of a refused connection: the client's rest drained until its end, the
/// deadline or the byte bound.
enum Drain {
    No,
    Pending,
    Draining(Pin<Box<tokio::time::Sleep>>, usize),
    Done,
}

/// An IO stream whose reads deliver only request heads within [`HeadLimits`] (see the
/// module's documentation).
pub struct HeadGuard<S> {
    io: S,
    limits: HeadLimits,
    /// Bytes read from the socket: `buf[..ready]` checked, for hyper; the rest unchecked.
    buf: Vec<u8>,
    ready: usize,
    framing: Framing,
    /// Request heads handed to hyper.
    heads: u64,
    /// Bytes of the pending head already parsed without finding its end.
    scanned: usize,
    refusal: Refusal,
    drain: Drain,
}

impl<S> HeadGuard<S> {
    /// Guard `io` with `limits`; a refused head is announced in `refusal`.
    pub fn new(io: S, limits: HeadLimits, refusal: Refusal) -> Self {
        HeadGuard {
            io,
            limits,
            buf: Vec::new(),
            ready: 0,
            framing: Framing::Head,
            heads: 0,
            scanned: 0,
            refusal,
            drain: Drain::No,
        }
    }

    /// A connection refused before its first request (e.g. too many connections): its
    /// first request is the stand-in, answered with `err`.
    pub fn refused(io: S, limits: HeadLimits, refusal: Refusal, err: ApiError) -> Self {
        let mut g = HeadGuard::new(io, limits, refusal);
        g.refuse(err);
        g
    }

    /// Refuse what follows the checked bytes: hyper still gets those (the requests before
    /// the refused head are answered first), then the stand-in request.
    fn refuse(&mut self, err: ApiError) {
        self.buf.truncate(self.ready);
        self.buf.extend_from_slice(STAND_IN);
        self.ready = self.buf.len();
        self.heads += 1;
        self.refusal.set(self.heads, err);
        self.framing = Framing::Held;
        self.drain = Drain::Pending;
    }

    /// Check the unchecked bytes at the front of `buf[ready..]` and move what is checked
    /// into the ready part; refuse a head beyond the limits.
    fn advance(&mut self, at_end: bool) {
        loop {
            let rest = self.buf.len() - self.ready;
            if rest == 0 {
                return;
            }
            match self.framing {
                Framing::End | Framing::Held => return,
                Framing::Unchecked => {
                    self.ready = self.buf.len();
                    return;
                }
                Framing::Body(n) => {
                    let k = (rest as u64).min(n);
                    self.ready += k as usize;
                    self.framing = if k == n {
                        Framing::Head
                    } else {
                        Framing::Body(n - k)
                    };
                }
                Framing::Head => {
                    let pending = &self.buf[self.ready..];
                    // a head ends only at the end of a line: parse again only when a line
                    // has ended since the last parse (a client sending a byte at a time
                    // costs one parse a line, at most `max_headers` + 1 of them)
                    let fresh = &pending[self.scanned.min(pending.len())..];
                    let verdict = if at_end || fresh.contains(&b'\n') {
                        check_head(pending, &self.limits)
                    } else {
                        partial_limits(pending, &self.limits).map(|()| None)
                    };
                    match verdict {
                        Ok(Some((len, framing))) => {
                            self.ready += len;
                            self.heads += 1;
                            self.scanned = 0;
                            self.framing = framing;
                        }
                        Ok(None) if at_end => {
                            // an incomplete head at the end of the stream: hyper sees it end
                            self.ready = self.buf.len();
                            return;
                        }
                        Ok(None) => {
                            self.scanned = pending.len();
                            return;
                        }
                        Err(e) => {
                            self.refuse(e);
                            return;
                        }
                    }
                }
            }
        }
    }
}

fn too_long_target(n: usize, lim: &HeadLimits) -> ApiError {
    ApiError::Status(
        StatusCode::URI_TOO_LONG,
        format!(
            "request target of {n} bytes or more; the limit is {} bytes",
            lim.max_target_bytes
        ),
    )
}

fn too_large_head(lim: &HeadLimits) -> ApiError {
    ApiError::Status(
        StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE,
        format!(
            "request head over {} bytes or {} header fields (the limits)",
            lim.max_head_bytes, lim.max_headers
        ),
    )
}

/// The limits an incomplete head `bytes` is already beyond, if any.
fn partial_limits(bytes: &[u8], lim: &HeadLimits) -> Result<(), ApiError> {
    // the request line so far: its target cannot be much shorter than that
    let line = bytes
        .iter()
        .position(|&b| b == b'\n')
        .unwrap_or(bytes.len());
    if line > lim.max_target_bytes + 32 {
        return Err(too_long_target(line.saturating_sub(32), lim));
    }
    if bytes.len() > lim.max_head_bytes {
        return Err(too_large_head(lim));
    }
    Ok(())
}

/// Check one request head at the start of `bytes`: `Ok(Some((length, what follows)))` when
/// complete and acceptable, `Ok(None)` when more bytes are needed, an error to answer.
fn check_head(bytes: &[u8], lim: &HeadLimits) -> Result<Option<(usize, Framing)>, ApiError> {
    let bad = |what: &str| ApiError::BadRequest(format!("malformed HTTP request: {what}"));
    let mut headers = vec![httparse::EMPTY_HEADER; lim.max_headers];
    let mut req = httparse::Request::new(&mut headers);
    let status = match req.parse(bytes) {
        Ok(s) => s,
        Err(httparse::Error::TooManyHeaders) => return Err(too_large_head(lim)),
        Err(e) => return Err(bad(&e.to_string())),
    };
    let len = match status {
        httparse::Status::Complete(len) => len,
        httparse::Status::Partial => return partial_limits(bytes, lim).map(|()| None),
    };
    let target = req.path.unwrap_or("");
    if target.len() > lim.max_target_bytes {
        return Err(too_long_target(target.len(), lim));
    }
    if len > lim.max_head_bytes {
        return Err(too_large_head(lim));
    }
    if target.parse::<axum::http::Uri>().is_err() {
        return Err(bad(&format!(
            "request target `{}`",
            wobble::fmt::echo(&String::from_utf8_lossy(target.as_bytes()))
        )));
    }
    // the body's framing, as hyper reads it (RFC 9112 §6.3)
    let mut length: Option<u64> = None;
    let mut chunked = false;
    for h in req.headers.iter() {
        if h.name.eq_ignore_ascii_case("transfer-encoding") {
            let v = String::from_utf8_lossy(h.value);
            chunked = v
                .rsplit(',')
                .next()
                .is_some_and(|c| c.trim().eq_ignore_ascii_case("chunked"));
            if !chunked || req.version != Some(1) {
                return Err(bad("a Transfer-Encoding other than chunked (HTTP/1.1)"));
            }
        } else if h.name.eq_ignore_ascii_case("content-length") {
            let n = std::str::from_utf8(h.value)
                .ok()
                .map(str::trim)
                .filter(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()))
                .and_then(|s| s.parse::<u64>().ok())
                .ok_or_else(|| bad("a Content-Length that is not a number"))?;
            if length.is_some_and(|m| m != n) {
                return Err(bad("two different Content-Length values"));
            }
            length = Some(n);
        }
    }
    let framing = match (chunked, length) {
        (true, Some(_)) => return Err(bad("both Content-Length and Transfer-Encoding")),
        (true, None) => Framing::Unchecked,
        (false, Some(n)) if n > 0 => Framing::Body(n),
        (false, _) => Framing::Head,
    };
    Ok(Some((len, framing)))
}

impl<S: AsyncRead + Unpin> AsyncRead for HeadGuard<S> {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        out: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = &mut *self;
        loop {
            if this.ready > 0 {
                let n = this.ready.min(out.remaining());
                out.put_slice(&this.buf[..n]);
                this.buf.drain(..n);
                this.ready -= n;
                return Poll::Ready(Ok(()));
            }
            match this.framing {
                Framing::End => return Poll::Ready(Ok(())),
                // not the end of the stream: hyper, still answering, would take it for a
                // client gone and drop the answers; the stand-in's answer closes instead
                Framing::Held => return Poll::Pending,
                _ => {}
            }
            let mut chunk = [0u8; 8192];
            let mut rb = ReadBuf::new(&mut chunk);
            ready!(Pin::new(&mut this.io).poll_read(cx, &mut rb))?;
            let got = rb.filled();
            if got.is_empty() {
                this.advance(true);
                if this.ready == 0 {
                    this.framing = Framing::End;
                }
                continue;
            }
            this.buf.extend_from_slice(got);
            this.advance(false);
        }
    }
}

impl<S: AsyncRead + AsyncWrite + Unpin> AsyncWrite for HeadGuard<S> {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.io).poll_write(cx, buf)
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.io).poll_write_vectored(cx, bufs)
    }

    fn is_write_vectored(&self) -> bool {
        self.io.is_write_vectored()
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.io).poll_flush(cx)
    }

    /// A refused connection: the write side shut, then the client's rest drained
    /// (bounded in time and bytes) before the socket closes.
    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        let this = &mut *self;
        loop {
            match &mut this.drain {
                Drain::No | Drain::Done => return Pin::new(&mut this.io).poll_shutdown(cx),
                Drain::Pending => {
                    ready!(Pin::new(&mut this.io).poll_shutdown(cx))?;
                    this.drain = Drain::Draining(Box::pin(tokio::time::sleep(LINGER)), 0);
                }
                Drain::Draining(deadline, drained) => {
                    if deadline.as_mut().poll(cx).is_ready() || *drained > LINGER_BYTES {
                        this.drain = Drain::Done;
                        return Poll::Ready(Ok(()));
                    }
                    let mut chunk = [0u8; 8192];
                    let mut rb = ReadBuf::new(&mut chunk);
                    match ready!(Pin::new(&mut this.io).poll_read(cx, &mut rb)) {
                        Ok(()) if !rb.filled().is_empty() => *drained += rb.filled().len(),
                        // the client's end (or an error): nothing more to wait for
                        _ => {
                            this.drain = Drain::Done;
                            return Poll::Ready(Ok(()));
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIM: HeadLimits = HeadLimits {
        max_target_bytes: 100,
        max_head_bytes: 300,
        max_headers: 4,
    };

    fn status(bytes: &[u8]) -> Result<Option<(usize, Framing)>, u16> {
        check_head(bytes, &LIM).map_err(|e| e.status().as_u16())
    }

    #[test]
    fn heads_and_their_bodies() {
        let get = b"GET /api/meta HTTP/1.1\r\nHost: x\r\n\r\nGET";
        assert_eq!(status(get), Ok(Some((get.len() - 3, Framing::Head))));
        assert_eq!(status(b"GET /api/meta HTTP/1.1\r\nHo"), Ok(None));
        let post = b"POST / HTTP/1.1\r\nContent-Length: 12\r\n\r\n";
        assert_eq!(status(post), Ok(Some((post.len(), Framing::Body(12)))));
        let chunked = b"POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n";
        assert_eq!(
            status(chunked),
            Ok(Some((chunked.len(), Framing::Unchecked)))
        );
    }

    /// A head sent a byte at a time reaches hyper whole, not before its end; a head beyond
    /// a limit reaches it as the stand-in whose answer is the refusal.
    #[tokio::test]
    async fn heads_are_handed_over_whole_and_refusals_as_the_stand_in() {
        use tokio::io::{AsyncReadExt, AsyncWriteExt};
        let (mut client, server) = tokio::io::duplex(1 << 16);
        let refusal = Refusal::default();
        let mut guard = HeadGuard::new(server, LIM, refusal.clone());
        let head = b"GET /a HTTP/1.1\r\nHost: x\r\n\r\n";
        for b in &head[..head.len() - 1] {
            client.write_all(&[*b]).await.unwrap();
        }
        let mut got = vec![0u8; head.len()];
        // nothing of an incomplete head (a bound on the wait, not a measurement: a
        // broken guard hands bytes over at once)
        let early = tokio::time::timeout(Duration::from_millis(50), guard.read(&mut got)).await;
        assert!(early.is_err(), "bytes of an incomplete head: {early:?}");
        client.write_all(&head[head.len() - 1..]).await.unwrap();
        guard.read_exact(&mut got).await.unwrap();
        assert_eq!(&got[..], &head[..]);
        assert_eq!(refusal.take(1), None);
        // the second head is too long: hyper reads the stand-in, request 2 is refused
        client
            .write_all(format!("GET /{} HTTP/1.1\r\n\r\n", "x".repeat(200)).as_bytes())
            .await
            .unwrap();
        let mut stand_in = vec![0u8; STAND_IN.len()];
        guard.read_exact(&mut stand_in).await.unwrap();
        assert_eq!(&stand_in[..], STAND_IN);
        assert_eq!(refusal.take(1), None);
        assert_eq!(refusal.take(2).map(|e| e.status().as_u16()), Some(414));
        assert_eq!(refusal.take(2), None, "taken once");
    }

    #[test]
    fn refusals_name_their_status() {
        let long = format!("GET /?q={} HTTP/1.1\r\n\r\n", "x".repeat(200));
        assert_eq!(status(long.as_bytes()), Err(414));
        // known too long before the line ends
        assert_eq!(
            status(format!("GET /{}", "x".repeat(200)).as_bytes()),
            Err(414)
        );
        let many = "GET / HTTP/1.1\r\n".to_string() + &"A: b\r\n".repeat(5) + "\r\n";
        assert_eq!(status(many.as_bytes()), Err(431));
        let big = format!("GET / HTTP/1.1\r\nA: {}\r\n", "b".repeat(400));
        assert_eq!(status(big.as_bytes()), Err(431));
        assert_eq!(status(b"G\x01T / HTTP/1.1\r\n\r\n"), Err(400));
        assert_eq!(status(b"GET / HTTP/2.0\r\n\r\n"), Err(400));
        assert_eq!(
            status(b"POST / HTTP/1.1\r\nContent-Length: 1\r\nContent-Length: 2\r\n\r\n"),
            Err(400)
        );
        assert_eq!(
            status(b"POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n"),
            Err(400)
        );
        assert_eq!(
            status(b"POST / HTTP/1.1\r\nTransfer-Encoding: gzip\r\n\r\n"),
            Err(400)
        );
    }
}
