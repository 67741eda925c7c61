//! A real server on a loopback port, with concurrent clients (a short, bounded version of
//! the load test in `e2e/load.mjs`): every answer complete and correct, none lost. The
//! test bounds the work by request count, not by time, so it does not depend on speed.

use std::net::SocketAddr;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use wobble_explore::{router, serve_on, AppState, Limits, Options};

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
        router(AppState::new(Limits::default())),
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
