//! `wobble explore` through the binary: it serves on a loopback port, and its API answers
//! with the same JSON as `wobble stability --json` and `wobble simulate --json` for the
//! same parameters (one function builds both, this checks the two faces end to end).

use crate::common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

struct Server {
    child: Child,
    addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start() -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(["explore", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start wobble explore");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .expect("address line");
    let addr = line
        .split("http://")
        .nth(1)
        .and_then(|s| s.split('/').next())
        .unwrap_or_else(|| panic!("no address in `{line}`"))
        .to_string();
    assert!(addr.starts_with("127.0.0.1:"), "binds loopback: {addr}");
    Server { child, addr }
}

fn get(addr: &str, path: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).expect("connect");
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    let status = text.split_whitespace().nth(1).unwrap().parse().unwrap();
    let body = text.split_once("\r\n\r\n").unwrap().1.to_string();
    (status, body)
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("{e}: {s}"))
}

#[test]
fn api_answers_as_the_command_line() {
    let server = start();
    let cases: [(&str, &[&str]); 5] = [
        ("case=E.1", &["--case", "E.1"]),
        ("case=E.4&V=3", &["--case", "E.4", "--set", "V=3"]),
        ("case=A.1", &["--case", "A.1"]),
        (
            "case=table-3.2&tau=0&model=delayed-pd",
            &[
                "--case",
                "table-3.2",
                "--set",
                "tau=0",
                "--model",
                "delayed-pd",
            ],
        ),
        (
            "model=pd&P=120&D=-30&a=-0.1",
            &[
                "--model", "pd", "--set", "P=120", "--set", "D=-30", "--set", "a=-0.1",
            ],
        ),
    ];
    for (q, args) in cases {
        let (status, body) = get(&server.addr, &format!("/api/stability?{q}"));
        assert_eq!(status, 200, "{q}: {body}");
        let mut cli = vec!["stability", "--json"];
        cli.extend_from_slice(args);
        let (code, out, err) = common::wobble(&cli);
        assert_eq!(code, 0, "{err}");
        assert_eq!(json(&body), json(&out), "{q}");
    }
    for (q, args) in [
        ("case=E.1&t_end=20", ["--case", "E.1", "--t-end", "20"]),
        ("case=A.3&t_end=10", ["--case", "A.3", "--t-end", "10"]),
    ] {
        let (status, body) = get(&server.addr, &format!("/api/simulate?{q}"));
        assert_eq!(status, 200, "{q}: {body}");
        let mut cli = vec!["simulate", "--json"];
        cli.extend_from_slice(&args);
        let (code, out, err) = common::wobble(&cli);
        assert_eq!(code, 0, "{err}");
        let mut want = json(&out);
        want.as_object_mut().unwrap().remove("files");
        assert_eq!(json(&body)["summary"], want, "{q}");
    }
    // a parameter the CLI rejects is rejected with the same message
    let (status, body) = get(&server.addr, "/api/stability?a=0.5");
    assert_eq!(status, 400);
    let (code, _, err) = common::wobble(&["stability", "--set", "a=0.5"]);
    assert_eq!(code, 2);
    let msg = json(&body)["error"].as_str().unwrap().to_string();
    assert!(err.contains(&msg), "CLI `{err}` vs API `{msg}`");
}

#[test]
fn exposed_host_warns() {
    let (code, _, err) = common::wobble(&[
        "explore",
        "--host",
        "0.0.0.0",
        "--port",
        "1",
        "--workers",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("not a loopback address"), "{err}");
    assert!(err.contains("--workers 0"), "{err}");
}

/// `--host localhost` is the loopback address (it was refused as "invalid IP address
/// syntax"; no name is looked up), a host name is refused on one line saying so, and
/// `--workers 0` still stops the run before binding — so the loopback host shows no
/// exposure warning.
#[test]
fn localhost_is_the_loopback_host_and_names_are_refused() {
    let (code, _, err) = common::wobble(&[
        "explore",
        "--host",
        "localhost",
        "--port",
        "1",
        "--workers",
        "0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains("not a loopback address"), "{err}");
    assert!(err.contains("--workers 0"), "{err}");
    let (code, _, err) = common::wobble(&["explore", "--host", "example.org", "--port", "1"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains("example.org") && err.contains("or localhost"),
        "{err}"
    );
}

/// `--workers` beyond 4 per core is refused before binding, on one line naming the limit,
/// with status 2 (2⁶⁴ − 1 used to reach tokio's semaphore and panic).
#[test]
fn workers_beyond_the_limit_are_refused() {
    for n in ["18446744073709551615", "100000"] {
        let (code, out, err) = common::wobble(&["explore", "--port", "0", "--workers", n]);
        assert_eq!(code, 2, "{out}{err}");
        assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
        assert!(err.contains(&format!("--workers {n}")), "{err}");
        assert!(err.contains("at most") && err.contains("per core"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// Ctrl-C (SIGINT) and SIGTERM stop the server, status 0, although clients hold
/// connections with half a request head (`GET / HTTP/1.1\r\n`) or nothing at all. The
/// deadline is a bound against a hang (the header read timeout is 10 s and the grace at
/// shutdown 0.5 s; before, the server ran on forever), not a measurement.
#[cfg(unix)]
#[test]
fn signals_stop_the_server_whatever_the_clients_do() {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        let mut server = start();
        let mut slow = Vec::new();
        for k in 0..50 {
            let mut s = TcpStream::connect(&server.addr).expect("connect");
            if k % 2 == 0 {
                s.write_all(b"GET / HTTP/1.1\r\n").unwrap();
            }
            slow.push(s);
        }
        // serving, the slow ones accepted before this one
        assert_eq!(get(&server.addr, "/api/meta").0, 200);
        // SAFETY: kill(2) on the child's pid, which `server` has not reaped yet
        let rc = unsafe { libc::kill(server.child.id() as libc::pid_t, sig) };
        assert_eq!(rc, 0);
        let deadline = Instant::now() + Duration::from_secs(120);
        let status = loop {
            if let Some(s) = server.child.try_wait().unwrap() {
                break s;
            }
            assert!(
                Instant::now() < deadline,
                "signal {sig}: still running with slow clients"
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        assert!(status.success(), "signal {sig}: {status:?}");
        drop(slow);
    }
}
