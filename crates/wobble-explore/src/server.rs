//! Serving the router on a TCP listener: hyper's HTTP/1.1 connections with a header read
//! timeout and every request head checked first ([`crate::head`]), at most
//! [`Limits::max_connections`] connections at a time, the `Host` check of a loopback
//! server (DNS rebinding), and a shutdown that ends within a bounded grace period
//! whatever the clients do.

use crate::error::ApiError;
use crate::head::{HeadGuard, HeadLimits, Refusal};
use crate::{router, AppState, Limits};
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::Router;
use hyper::body::Incoming;
use hyper::service::Service as _;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use std::future::Future;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{watch, OwnedSemaphorePermit, Semaphore};
use tokio::task::JoinSet;

/// The `Host` values a server bound to a loopback address answers: `localhost`,
/// `127.0.0.1` or `[::1]` with its port (without one only on port 80). Anything else is
/// a name that resolves to this machine only by a trick (DNS rebinding: a foreign page
/// whose name points to 127.0.0.1) and is refused.
pub fn loopback_host_allowed(host: &str, port: u16) -> bool {
    let host = host.trim().to_ascii_lowercase();
    let (name, p) = match host.rsplit_once(':') {
        Some((n, p)) if !n.is_empty() && (n.ends_with(']') || !n.contains(':')) => (n, Some(p)),
        _ => (host.as_str(), None),
    };
    let port_ok = match p {
        Some(p) => p.parse::<u16>().ok() == Some(port) && !p.starts_with('+'),
        None => port == 80,
    };
    port_ok && matches!(name, "localhost" | "127.0.0.1" | "[::1]")
}

/// Refuse a request whose `Host` (or absolute request target) is not this loopback
/// server's (see [`loopback_host_allowed`]; also its own address, e.g. `127.0.0.2:7171`
/// when bound there).
async fn host_check(State(local): State<SocketAddr>, req: Request, next: Next) -> Response {
    let port = local.port();
    let host = req
        .uri()
        .authority()
        .map(|a| a.as_str().to_string())
        .or_else(|| {
            req.headers()
                .get(header::HOST)
                .map(|h| String::from_utf8_lossy(h.as_bytes()).into_owned())
        });
    match host {
        Some(h) if loopback_host_allowed(&h, port) || h.trim() == local.to_string() => {
            next.run(req).await
        }
        found => ApiError::Status(
            StatusCode::FORBIDDEN,
            format!(
                "Host `{}` refused: this server answers only localhost:{port}, 127.0.0.1:{port} or [::1]:{port} (a protection against DNS rebinding)",
                found.as_deref().map_or("(none)".into(), wobble::fmt::echo)
            ),
        )
        .into_response(),
    }
}

/// Serve the router of `state` on an already bound listener until `shutdown` resolves,
/// then stop: no new connections, idle ones closed, requests in flight given
/// [`Limits::shutdown_grace`] to finish, then every connection dropped. A listener on a
/// loopback address answers only requests for a loopback `Host` ([`loopback_host_allowed`]).
pub async fn serve_on(
    listener: TcpListener,
    state: Arc<AppState>,
    shutdown: impl Future<Output = ()> + Send,
) -> std::io::Result<()> {
    let local = listener.local_addr()?;
    let limits = state.limits.clone();
    let mut app = router(state);
    if local.ip().is_loopback() {
        app = app.layer(middleware::from_fn_with_state(local, host_check));
    }
    let slots = Arc::new(Semaphore::new(limits.max_connections.max(1)));
    let (close_tx, close_rx) = watch::channel(false);
    let mut connections = JoinSet::new();
    let mut shutdown = std::pin::pin!(shutdown);
    loop {
        let accepted = tokio::select! {
            () = &mut shutdown => break,
            Some(_) = connections.join_next(), if !connections.is_empty() => continue,
            r = listener.accept() => r,
        };
        match accepted {
            Ok((stream, _)) => {
                let slot = slots.clone().try_acquire_owned().ok();
                connections.spawn(connection(
                    stream,
                    app.clone(),
                    slot,
                    close_rx.clone(),
                    limits.clone(),
                ));
            }
            Err(e) if is_connection_error(&e) => {}
            Err(_) => {
                // out of file descriptors or the like: wait a moment rather than spin
                tokio::select! {
                    () = &mut shutdown => break,
                    () = tokio::time::sleep(Duration::from_millis(50)) => {}
                }
            }
        }
    }
    drop(listener);
    let _ = close_tx.send(true);
    let drain = async { while connections.join_next().await.is_some() {} };
    let _ = tokio::time::timeout(limits.shutdown_grace, drain).await;
    connections.abort_all();
    Ok(())
}

fn is_connection_error(e: &std::io::Error) -> bool {
    use std::io::ErrorKind::*;
    matches!(
        e.kind(),
        ConnectionRefused | ConnectionAborted | ConnectionReset | Interrupted
    )
}

/// One connection: its heads checked, hyper's HTTP/1.1 with the header read timeout; at
/// shutdown a graceful close (the serving loop bounds how long it waits for it).
async fn connection(
    stream: TcpStream,
    app: Router,
    slot: Option<OwnedSemaphorePermit>,
    mut close: watch::Receiver<bool>,
    limits: Limits,
) {
    let _ = stream.set_nodelay(true);
    let head = HeadLimits {
        max_target_bytes: limits.max_target_bytes,
        max_head_bytes: limits.max_head_bytes,
        max_headers: limits.max_headers,
    };
    let refusal = Refusal::default();
    let guard = match slot {
        Some(_) => HeadGuard::new(stream, head, refusal.clone()),
        None => HeadGuard::refused(
            stream,
            head,
            refusal.clone(),
            ApiError::Busy(format!(
                "the server is busy: {} connections open (the limit); retry in a moment",
                limits.max_connections
            )),
        ),
    };
    // the router, except for the stand-in of a refused head (crate::head): its error
    let inner = TowerToHyperService::new(app);
    let requests = AtomicU64::new(0);
    let service = hyper::service::service_fn(move |req: axum::http::Request<Incoming>| {
        let n = requests.fetch_add(1, Ordering::Relaxed) + 1;
        let answer = match refusal.take(n) {
            Some(err) => Err(err),
            None => Ok(inner.call(req)),
        };
        async move {
            match answer {
                Ok(routed) => routed.await,
                Err(err) => {
                    let mut r = err.into_response();
                    r.headers_mut()
                        .insert(header::CONNECTION, HeaderValue::from_static("close"));
                    Ok(r)
                }
            }
        }
    });
    let mut builder = hyper::server::conn::http1::Builder::new();
    // a client may shut its side after its request (shutdown(SHUT_WR): `nc -N`, one-shot
    // scripts): without half_close hyper takes the end of its stream while an answer is
    // pending for a client gone, drops the request and closes without an answer. With it
    // the answer is written, then the connection closes at the read side's end. (A client
    // that did go away is then noticed when its answer is written, not while its request
    // waits for a worker: the queue stays bounded either way.)
    builder
        .half_close(true)
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_read_timeout)
        .max_headers(limits.max_headers)
        .max_buf_size(limits.max_head_bytes.max(8192) + 8192);
    let conn = builder.serve_connection(TokioIo::new(guard), service);
    let mut conn = std::pin::pin!(conn);
    tokio::select! {
        _ = conn.as_mut() => return,
        _ = close.wait_for(|c| *c) => {}
    }
    conn.as_mut().graceful_shutdown();
    let _ = conn.await;
    drop(slot);
}

/// Resolves at the first SIGINT (Ctrl-C) or SIGTERM; the handlers are installed when
/// this is called, so a signal right after it is not lost.
pub fn stop_signal() -> std::io::Result<impl Future<Output = ()> + Send> {
    #[cfg(unix)]
    {
        use tokio::signal::unix::{signal, SignalKind};
        let mut int = signal(SignalKind::interrupt())?;
        let mut term = signal(SignalKind::terminate())?;
        Ok(async move {
            tokio::select! {
                _ = int.recv() => {}
                _ = term.recv() => {}
            }
        })
    }
    #[cfg(not(unix))]
    {
        Ok(async {
            if tokio::signal::ctrl_c().await.is_err() {
                std::future::pending::<()>().await
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::loopback_host_allowed as ok;

    #[test]
    fn loopback_hosts_with_the_port_only() {
        for h in [
            "localhost:7171",
            "LOCALHOST:7171",
            "127.0.0.1:7171",
            "[::1]:7171",
        ] {
            assert!(ok(h, 7171), "{h}");
        }
        for h in [
            "localhost",
            "localhost:7172",
            "localhost:+7171",
            "evil.example:7171",
            "127.0.0.2:7171",
            "localhost.:7171",
            "127.0.0.1.nip.io:7171",
            "[::1]",
            "::1:7171",
            "",
            ":7171",
        ] {
            assert!(!ok(h, 7171), "{h}");
        }
        assert!(ok("localhost", 80) && ok("[::1]", 80) && ok("127.0.0.1:80", 80));
    }
}
