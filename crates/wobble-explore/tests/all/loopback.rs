//! A real server on a loopback port, with concurrent clients (a short, bounded version of
//! the load test in `e2e/load.mjs`): every answer complete and correct, none lost. The
//! test bounds the work by request count, not by time, so it does not depend on speed.
//! Then what the connections themselves do (issue 26): slow clients cannot hold the
//! server at shutdown nor forever, every error hyper would answer by itself is the JSON
//! error, a foreign `Host` is refused, the connections are bounded. The deadlines below
//! are generous bounds against a hang, not measurements: without the behaviour tested
//! the awaited event never happens.

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use tokio::task::JoinHandle;
use wobble_explore::{serve_on, AppState, Limits, Options};

/// Far beyond any wait of these tests on a loaded machine; only a hang reaches it.
const HANG: Duration = Duration::from_secs(120);

/// A server on a free loopback port with these limits, and the sender that stops it.
async fn start(
    limits: Limits,
) -> (
    SocketAddr,
    tokio::sync::oneshot::Sender<()>,
    JoinHandle<std::io::Result<()>>,
) {
    let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let server = tokio::spawn(serve_on(listener, AppState::new(limits), async {
        let _ = stop_rx.await;
    }));
    (addr, stop_tx, server)
}

/// A response read to the end of the connection: (status, headers lower-cased, body).
struct Raw {
    status: u16,
    head: String,
    body: String,
}

impl Raw {
    fn header(&self, name: &str) -> Option<&str> {
        self.head.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case(name).then(|| v.trim())
        })
    }

    /// The documented error: JSON `{"error": "…"}` of one line, typed as JSON.
    fn error(&self) -> String {
        assert_eq!(
            self.header("content-type"),
            Some("application/json"),
            "{}\n{}",
            self.head,
            self.body
        );
        let v: serde_json::Value = serde_json::from_str(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {:?}", self.body));
        let msg = v["error"].as_str().expect("error message").to_string();
        assert!(!msg.is_empty() && !msg.contains('\n'), "{msg:?}");
        msg
    }
}

/// Send `request` as is and read the answer until the server closes the connection
/// (every request here ends with `Connection: close` or is refused).
async fn raw(addr: SocketAddr, request: &[u8]) -> Raw {
    let mut s = TcpStream::connect(addr).await.expect("connect");
    // the server may answer (and close) before it has read everything
    let _ = s.write_all(request).await;
    let mut buf = Vec::new();
    tokio::time::timeout(HANG, s.read_to_end(&mut buf))
        .await
        .expect("the server answers and closes")
        .expect("read");
    let text = String::from_utf8_lossy(&buf).into_owned();
    let (head, body) = text
        .split_once("\r\n\r\n")
        .unwrap_or_else(|| panic!("no complete answer: {text:?}"));
    let status = head
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .expect("status line");
    Raw {
        status,
        head: head.to_string(),
        body: body.to_string(),
    }
}

/// GET `path` over a fresh connection: (status, body).
async fn http_get(addr: SocketAddr, path: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).await.expect("connect");
    let req = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
    s.write_all(req.as_bytes()).await.expect("write");
    let mut buf = Vec::new();
    s.read_to_end(&mut buf).await.expect("read");
    let text = String::from_utf8_lossy(&buf).into_owned();
    let status = text
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .expect("status line");
    let (head, body) = text.split_once("\r\n\r\n").expect("headers end");
    // hyper answers with a content-length for these fixed bodies
    let len: usize = head
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case("content-length")
                .then(|| v.trim().parse().ok())?
        })
        .expect("content-length");
    assert_eq!(body.len(), len, "{path}: whole body");
    (status, body.to_string())
}

#[test]
fn default_options_bind_loopback_only() {
    let o = Options::default();
    assert!(o.host.is_loopback());
    assert!(!wobble_explore::is_exposed(o.host));
    assert!(wobble_explore::is_exposed("0.0.0.0".parse().unwrap()));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn concurrent_clients_on_loopback_all_get_answers() {
    let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let server = tokio::spawn(serve_on(
        listener,
        AppState::new(Limits::default()),
        async {
            let _ = stop_rx.await;
        },
    ));
    let paths = [
        "/api/stability?case=E.1",
        "/api/chart?case=table-3.2&x=P:0:150:40&y=D:-20:60:40",
        "/api/simulate?case=E.1&t_end=5&samples=201",
        "/api/meta",
        "/",
    ];
    let reference: Vec<(u16, String)> = {
        let mut v = Vec::new();
        for p in paths {
            v.push(http_get(addr, p).await);
        }
        v
    };
    for (p, (s, _)) in paths.iter().zip(&reference) {
        assert_eq!(*s, 200, "{p}");
    }
    let mut tasks = Vec::new();
    for client in 0..20usize {
        let reference = reference.clone();
        tasks.push(tokio::spawn(async move {
            for k in 0..5usize {
                let idx = (client + k) % paths.len();
                let got = http_get(addr, paths[idx]).await;
                // deterministic answers: the same bytes as the first, sequential one
                assert_eq!(got, reference[idx], "client {client}, {}", paths[idx]);
            }
        }));
    }
    for t in tasks {
        t.await.expect("client");
    }
    stop_tx.send(()).unwrap();
    server.await.unwrap().unwrap();
}

/// A client that sends only the start of a head (`GET / HTTP/1.1\r\n`), and 200 others
/// that send a byte or nothing, do not keep the server from stopping: with a header read
/// timeout of an hour, only the bounded shutdown can end them.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn shutdown_ends_whatever_slow_clients_do() {
    let (addr, stop, server) = start(Limits {
        header_read_timeout: Duration::from_secs(3600),
        shutdown_grace: Duration::from_millis(200),
        ..Limits::default()
    })
    .await;
    let mut slow = Vec::new();
    for k in 0..201usize {
        let mut s = TcpStream::connect(addr).await.expect("connect");
        match k {
            0 => s.write_all(b"GET / HTTP/1.1\r\n").await.unwrap(),
            k if k % 2 == 1 => s.write_all(b"G").await.unwrap(),
            _ => {}
        }
        slow.push(s);
    }
    // the server still answers meanwhile
    let r = raw(
        addr,
        b"GET /api/meta HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n",
    )
    .await;
    assert_eq!(r.status, 403, "no port in Host: refused");
    let host = format!("GET /api/meta HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
    assert_eq!(raw(addr, host.as_bytes()).await.status, 200);
    stop.send(()).unwrap();
    tokio::time::timeout(HANG, server)
        .await
        .expect("the server stops although clients hold connections")
        .unwrap()
        .unwrap();
    // and the slow connections are closed, not left open
    let mut buf = [0u8; 64];
    let read = tokio::time::timeout(HANG, slow[0].read(&mut buf)).await;
    assert!(matches!(read, Ok(Ok(0)) | Ok(Err(_))), "closed: {read:?}");
    assert!(
        TcpStream::connect(addr).await.is_err(),
        "no longer listening"
    );
}

/// A client that never completes its head is disconnected after the header read timeout,
/// and the server goes on answering others.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn header_read_timeout_closes_a_slow_client() {
    let (addr, stop, server) = start(Limits {
        header_read_timeout: Duration::from_millis(300),
        ..Limits::default()
    })
    .await;
    for start in [&b"GET / HTTP/1.1\r\n"[..], b""] {
        let mut s = TcpStream::connect(addr).await.unwrap();
        s.write_all(start).await.unwrap();
        let mut buf = Vec::new();
        let read = tokio::time::timeout(HANG, s.read_to_end(&mut buf)).await;
        assert!(
            matches!(read, Ok(Ok(_)) | Ok(Err(_))),
            "the server closes a head it does not get"
        );
    }
    let ok = format!("GET /api/meta HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
    assert_eq!(raw(addr, ok.as_bytes()).await.status, 200);
    stop.send(()).unwrap();
    server.await.unwrap().unwrap();
}

/// What hyper and axum answer by themselves — a target over hyper's 64 KiB (here 100 kB),
/// headers beyond the buffer, a malformed head, a method other than GET, a body over the
/// limit, no such path — comes back as the documented JSON error with its status.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_error_of_the_connection_is_the_json_error() {
    let (addr, stop, server) = start(Limits::default()).await;
    let lim = Limits::default();
    let req = |line: &str, extra: &str| {
        format!("{line}\r\nHost: {addr}\r\n{extra}Connection: close\r\n\r\n").into_bytes()
    };
    let long_query = format!("GET /api/stability?V=2{} HTTP/1.1", "0".repeat(100_000));
    let r = raw(addr, &req(&long_query, "")).await;
    assert_eq!(r.status, 414);
    assert!(
        r.error()
            .contains(&format!("limit is {} bytes", lim.max_target_bytes)),
        "{}",
        r.error()
    );
    // between the query limit and the target limit: the handler's 413, as documented
    let mid = format!("GET /api/stability?V=2{} HTTP/1.1", "0".repeat(10_000));
    let r = raw(addr, &req(&mid, "")).await;
    assert_eq!(r.status, 413);
    assert!(r
        .error()
        .contains(&format!("limit is {} bytes", lim.max_query_bytes)));
    let big_header = format!("X-Big: {}\r\n", "b".repeat(70_000));
    let r = raw(addr, &req("GET /api/meta HTTP/1.1", &big_header)).await;
    assert_eq!(r.status, 431);
    assert!(r.error().contains("header"), "{}", r.error());
    let many: String = (0..150).map(|k| format!("X-H{k}: v\r\n")).collect();
    let r = raw(addr, &req("GET /api/meta HTTP/1.1", &many)).await;
    assert_eq!(r.status, 431);
    for bad in [
        &b"GET / HTTP/1.1\r\nBad Header\r\n\r\n"[..],
        b"G\x01T / HTTP/1.1\r\n\r\n",
        b"GET / HTTP/9.9\r\n\r\n",
        b"GET / HTTP/1.1\r\nContent-Length: x\r\n\r\n",
    ] {
        let r = raw(addr, bad).await;
        assert_eq!(r.status, 400, "{:?}", String::from_utf8_lossy(bad));
        assert!(r.error().contains("malformed"), "{}", r.error());
    }
    for method in ["POST", "PUT", "DELETE", "PATCH", "OPTIONS", "TRACE", "BREW"] {
        let r = raw(
            addr,
            &req(
                &format!("{method} /api/stability HTTP/1.1"),
                "Content-Length: 0\r\n",
            ),
        )
        .await;
        assert_eq!(r.status, 405, "{method}");
        assert!(r.error().contains(method), "{}", r.error());
        assert!(r.header("allow").is_some_and(|a| a.contains("GET")));
    }
    // a body announced beyond the limit: refused without reading it
    let r = raw(
        addr,
        &req("GET /api/stability HTTP/1.1", "Content-Length: 1000000\r\n"),
    )
    .await;
    assert_eq!(r.status, 413);
    assert!(r
        .error()
        .contains(&format!("limit of {} bytes", lim.max_body_bytes)));
    // a chunked body: answered, and the connection closed after it
    let chunked = format!(
        "POST /api/meta HTTP/1.1\r\nHost: {addr}\r\nTransfer-Encoding: chunked\r\n\r\n3\r\nabc\r\n0\r\n\r\n"
    );
    let r = raw(addr, chunked.as_bytes()).await;
    assert_eq!(r.status, 405);
    r.error();
    for path in ["/nothing", "/api/nothing"] {
        let r = raw(addr, &req(&format!("GET {path} HTTP/1.1"), "")).await;
        assert_eq!(r.status, 404, "{path}");
        r.error();
    }
    // a request after a body on a kept-alive connection is still checked
    let mut s = TcpStream::connect(addr).await.unwrap();
    let two = format!(
        "POST /api/meta HTTP/1.1\r\nHost: {addr}\r\nContent-Length: 5\r\n\r\nhelloGET /?q={} HTTP/1.1\r\nHost: {addr}\r\n\r\n",
        "x".repeat(40_000)
    );
    let _ = s.write_all(two.as_bytes()).await;
    let mut buf = Vec::new();
    tokio::time::timeout(HANG, s.read_to_end(&mut buf))
        .await
        .unwrap()
        .unwrap();
    let text = String::from_utf8_lossy(&buf);
    assert!(text.starts_with("HTTP/1.1 405"), "{text}");
    assert!(text.contains("HTTP/1.1 414"), "{text}");
    stop.send(()).unwrap();
    server.await.unwrap().unwrap();
}

/// DNS rebinding: a page of a foreign name that resolves to 127.0.0.1 reaches a loopback
/// server with its own name in `Host`; that is refused, loopback names with the port are
/// answered.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn foreign_host_is_refused_on_loopback() {
    let (addr, stop, server) = start(Limits::default()).await;
    let port = addr.port();
    for (host, status) in [
        (format!("Host: localhost:{port}\r\n"), 200),
        (format!("Host: 127.0.0.1:{port}\r\n"), 200),
        (format!("Host: [::1]:{port}\r\n"), 200),
        (format!("Host: evil.example:{port}\r\n"), 403),
        ("Host: evil.example\r\n".to_string(), 403),
        (format!("Host: localhost:{}\r\n", port.wrapping_add(1)), 403),
        (String::new(), 403),
    ] {
        let r = raw(
            addr,
            format!("GET /api/meta HTTP/1.1\r\n{host}Connection: close\r\n\r\n").as_bytes(),
        )
        .await;
        assert_eq!(r.status, status, "{host:?}");
        if status == 403 {
            assert!(r.error().contains("DNS rebinding"), "{}", r.error());
        }
    }
    // an absolute target names the host too
    let r = raw(
        addr,
        format!("GET http://evil.example:{port}/api/meta HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n").as_bytes(),
    )
    .await;
    assert_eq!(r.status, 403);
    stop.send(()).unwrap();
    server.await.unwrap().unwrap();
}

/// Beyond `max_connections` open connections a new one gets 503 (JSON) and is closed; once
/// one closes, connections are served again.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn connections_beyond_the_limit_get_503() {
    let (addr, stop, server) = start(Limits {
        max_connections: 1,
        ..Limits::default()
    })
    .await;
    // the one connection, certainly accepted: it got an answer and stays open
    let mut held = TcpStream::connect(addr).await.unwrap();
    held.write_all(format!("GET /api/meta HTTP/1.1\r\nHost: {addr}\r\n\r\n").as_bytes())
        .await
        .unwrap();
    let mut first = [0u8; 12];
    held.read_exact(&mut first).await.unwrap();
    assert_eq!(&first, b"HTTP/1.1 200");
    let ok = format!("GET /api/meta HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
    let r = raw(addr, ok.as_bytes()).await;
    assert_eq!(r.status, 503);
    assert!(r.error().contains("connections"), "{}", r.error());
    assert_eq!(r.header("retry-after"), Some("1"));
    drop(held);
    // the slot is free once the server has seen the close; bounded by HANG, not timed
    let served = tokio::time::timeout(HANG, async {
        loop {
            if raw(addr, ok.as_bytes()).await.status == 200 {
                break;
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    })
    .await;
    assert!(
        served.is_ok(),
        "served again after the held connection closed"
    );
    stop.send(()).unwrap();
    server.await.unwrap().unwrap();
}

#[test]
fn limits_of_the_server_are_checked() {
    assert!(Limits::default().check().is_ok());
    let huge = Limits {
        workers: usize::MAX,
        ..Limits::default()
    };
    let e = huge.check().unwrap_err();
    assert!(e.contains("at most") && e.contains("per core"), "{e}");
    assert!(Limits::check_workers(0).is_err());
    assert!(Limits::check_workers(1).is_ok());
    // serve refuses them before binding
    let e = wobble_explore::serve(
        Options {
            limits: huge,
            port: 0,
            ..Options::default()
        },
        |_| panic!("not served"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("workers"), "{e}");
    // and the limiter itself never panics on a huge count
    let _ = Arc::new(wobble_explore::Limiter::new(usize::MAX, usize::MAX));
}

/// A server bound to another loopback address (Linux routes all of 127.0.0.0/8 to lo)
/// answers its own address as `Host` too, and still refuses foreign names.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn own_loopback_address_is_a_host() {
    let listener = TcpListener::bind("127.0.0.2:0")
        .await
        .expect("bind 127.0.0.2");
    let addr = listener.local_addr().unwrap();
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let server = tokio::spawn(serve_on(
        listener,
        AppState::new(Limits::default()),
        async {
            let _ = stop_rx.await;
        },
    ));
    for (host, status) in [
        (addr.to_string(), 200),
        (format!("evil.example:{}", addr.port()), 403),
    ] {
        let r = raw(
            addr,
            format!("GET /api/meta HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n")
                .as_bytes(),
        )
        .await;
        assert_eq!(r.status, status, "{host}");
    }
    stop_tx.send(()).unwrap();
    server.await.unwrap().unwrap();
}

/// A client that half-closes its side right after its request (shutdown(SHUT_WR), as
/// `nc -N` or a one-shot script does) gets its whole answer, then the server closes: a
/// fast endpoint, a heavy one (computed on a worker while the end of the client's stream
/// has arrived — what hyper took for a client gone, answering nothing), with and without
/// `Connection: close`, and two pipelined requests. Expected: status 200 and the body of
/// the announced length, as for a client that keeps its side open (`http_get`).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_half_closed_client_gets_its_whole_answer() {
    let (addr, stop, server) = start(Limits::default()).await;
    let (_, meta) = http_get(addr, "/api/meta").await;
    let (_, stab) = http_get(addr, "/api/stability?case=E.1").await;
    for (path, want) in [("/api/meta", &meta), ("/api/stability?case=E.1", &stab)] {
        for close in ["", "Connection: close\r\n"] {
            let mut s = TcpStream::connect(addr).await.expect("connect");
            let req = format!("GET {path} HTTP/1.1\r\nHost: {addr}\r\n{close}\r\n");
            s.write_all(req.as_bytes()).await.expect("write");
            s.shutdown().await.expect("half-close");
            let mut buf = Vec::new();
            tokio::time::timeout(HANG, s.read_to_end(&mut buf))
                .await
                .expect("the server answers and closes")
                .expect("read");
            let text = String::from_utf8_lossy(&buf);
            assert!(
                text.starts_with("HTTP/1.1 200 "),
                "{path} {close:?}: {text:?}"
            );
            let (_, body) = text.split_once("\r\n\r\n").expect("headers end");
            assert_eq!(body, want.as_str(), "{path} {close:?}");
        }
    }
    // two requests in one write, then the half-close: both answered, in order
    let mut s = TcpStream::connect(addr).await.expect("connect");
    let one = format!("GET /api/stability?case=E.1 HTTP/1.1\r\nHost: {addr}\r\n\r\n");
    let two = format!("GET /api/meta HTTP/1.1\r\nHost: {addr}\r\n\r\n");
    s.write_all(format!("{one}{two}").as_bytes()).await.unwrap();
    s.shutdown().await.unwrap();
    let mut buf = Vec::new();
    tokio::time::timeout(HANG, s.read_to_end(&mut buf))
        .await
        .expect("the server answers and closes")
        .expect("read");
    let text = String::from_utf8_lossy(&buf);
    assert_eq!(text.matches("HTTP/1.1 200 ").count(), 2, "{text:?}");
    let (a, b) = (text.find(stab.as_str()), text.rfind(meta.as_str()));
    assert!(
        matches!((a, b), (Some(a), Some(b)) if a < b),
        "both bodies, in order"
    );
    let _ = stop.send(());
    tokio::time::timeout(HANG, server)
        .await
        .unwrap()
        .unwrap()
        .unwrap();
}
