//! The JSON API through the router (tower `oneshot`): every endpoint, every error class,
//! the limits and the admission of heavy requests. Numbers are checked against the
//! library called directly and against an independent method (the sweep's verdict at a
//! point against `linear::stability`; the verdict against a simulation).

use axum::body::Body;
use axum::http::{header, Method, Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::Value;
use std::sync::Arc;
use tower::ServiceExt;
use wobble::cases;
use wobble::linear;
use wobble_explore::{router, AppState, Limits};

struct Reply {
    status: StatusCode,
    headers: axum::http::HeaderMap,
    body: String,
}

impl Reply {
    fn json(&self) -> Value {
        serde_json::from_str(&self.body).unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.body))
    }
    fn error(&self) -> String {
        self.json()["error"]
            .as_str()
            .unwrap_or_else(|| panic!("no error message: {}", self.body))
            .to_string()
    }
}

async fn call_with(state: Arc<AppState>, req: Request<Body>) -> Reply {
    let resp = router(state).oneshot(req).await.expect("infallible");
    let status = resp.status();
    let headers = resp.headers().clone();
    let bytes = resp.into_body().collect().await.expect("body").to_bytes();
    Reply {
        status,
        headers,
        body: String::from_utf8_lossy(&bytes).into_owned(),
    }
}

async fn get_with(state: Arc<AppState>, uri: &str) -> Reply {
    call_with(state, Request::get(uri).body(Body::empty()).unwrap()).await
}

async fn get(uri: &str) -> Reply {
    get_with(AppState::new(Limits::default()), uri).await
}

#[tokio::test]
async fn page_and_assets_are_served_from_the_binary() {
    for (uri, ctype, needle) in [
        ("/", "text/html", "wobble explore"),
        ("/app.js", "text/javascript", "class Channel"),
        ("/app.css", "text/css", ".param"),
        (
            "/vendor/uplot/uPlot.iife.min.js",
            "text/javascript",
            "uPlot",
        ),
        ("/vendor/uplot/uPlot.min.css", "text/css", ".uplot"),
        ("/vendor/uplot/LICENSE", "text/plain", "MIT"),
    ] {
        let r = get(uri).await;
        assert_eq!(r.status, StatusCode::OK, "{uri}");
        let ct = r.headers[header::CONTENT_TYPE].to_str().unwrap();
        assert!(ct.starts_with(ctype), "{uri}: {ct}");
        assert!(r.body.contains(needle), "{uri} lacks {needle}");
        let csp = r.headers[header::CONTENT_SECURITY_POLICY].to_str().unwrap();
        assert!(csp.contains("default-src 'self'"), "{uri}: {csp}");
    }
    // the page loads nothing from elsewhere
    let page = get("/").await.body;
    assert!(!page.contains("http://") && !page.contains("https://"));
}

#[tokio::test]
async fn stability_is_the_library_report() {
    for q in [
        "case=E.1",
        "case=E.4&V=3",
        "case=A.1",
        "case=table-3.2&tau=0",
        "case=D.2&P=120",
        "model=constant-speed&V=4&s_t=30",
    ] {
        let r = get(&format!("/api/stability?{q}")).await;
        assert_eq!(r.status, StatusCode::OK, "{q}: {}", r.body);
        assert!(r.headers.contains_key("server-timing"));
        // the same parameters resolved by hand, analysed by the library directly
        let mut case = None;
        let mut p = wobble::Params::default();
        let mut model = wobble::ModelKind::DelayedPd;
        for kv in q.split('&') {
            let (k, v) = kv.split_once('=').unwrap();
            match k {
                "case" => {
                    let c = cases::get(v).unwrap();
                    p = c.params;
                    model = c.model;
                    case = Some(c);
                }
                "model" => model = wobble::ModelKind::parse(v).unwrap(),
                _ => p.apply_override(kv).unwrap(),
            }
        }
        let s = linear::stability(model, &p).unwrap();
        // a case's verdict is compared only with its own model and parameters
        let why = case.as_ref().and_then(|c| c.mismatch(model, &p, false));
        let want = wobble_explore::json::stability_json_compared(&s, case.as_ref(), why.as_deref());
        // compared as text: parsing JSON numbers back need not round-trip the last bit
        assert_eq!(r.body, want.to_string(), "{q}");
    }
    // the verdicts the thesis states (Appendix E; E.4 dynamically unstable at V = 2)
    assert_eq!(
        get("/api/stability?case=E.1").await.json()["verdict"],
        "asymptotically-stable"
    );
    let e4 = get("/api/stability?case=E.4").await.json();
    assert_eq!(e4["verdict"], "dynamically-unstable");
    assert_eq!(e4["thesis"]["agree"], true);
}

#[tokio::test]
async fn chart_cells_agree_with_the_stability_report_and_carry_the_overlays() {
    let uri = "/api/chart?case=table-3.2&x=P:40:70:31&y=D:0:40:21";
    let r = get(uri).await;
    assert_eq!(r.status, StatusCode::OK, "{}", r.body);
    let c = r.json();
    assert_eq!(c["x"]["points"], 31);
    assert_eq!(c["y"]["points"], 21);
    let verdict = c["verdict"].as_array().unwrap();
    assert_eq!(verdict.len(), 31 * 21);
    assert_eq!(c["unstable"].as_array().unwrap().len(), 31 * 21);
    assert_eq!(c["abscissa"].as_array().unwrap().len(), 31 * 21);
    let codes: Vec<&str> = c["verdict_codes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    // an independent method at every 7th cell: the full stability report (pseudospectral
    // roots + argument-principle count) against the sweep's certified rightmost root
    let base = cases::get("table-3.2").unwrap().params;
    let mut stable = 0;
    for k in (0..31 * 21).step_by(7) {
        let (i, j) = (k % 31, k / 31);
        let mut p = base;
        p.P = 40.0 + 30.0 * i as f64 / 30.0;
        p.D = 40.0 * j as f64 / 20.0;
        let s = linear::stability(wobble::ModelKind::DelayedPd, &p).unwrap();
        let code = verdict[k].as_u64().unwrap() as usize;
        assert_eq!(
            codes[code],
            s.verdict.name(),
            "cell ({i}, {j}) P = {}, D = {}",
            p.P,
            p.D
        );
        stable += usize::from(s.verdict.is_stable());
    }
    assert!(stable > 0, "the box holds a stable domain");
    // overlays: the SN line at P_SN (3.4.11) = closed form p_SN · s_t, Hopf branches
    let ov = c["overlays"].as_array().unwrap();
    let sn = ov.iter().find(|o| o["kind"] == "sn").expect("SN line");
    let psn = linear::critical::p_sn(&base).unwrap() * base.s_t;
    for pt in sn["points"].as_array().unwrap() {
        let x = pt[0].as_f64().unwrap();
        assert!(
            (x - psn).abs() <= 1e-9 * psn,
            "SN at {x}, closed form {psn}"
        );
    }
    assert!(ov.iter().any(|o| o["kind"] == "hopf"));
    // the current point is the base's (P, D)
    assert_eq!(c["current"]["x"], base.P);
    assert_eq!(c["current"]["y"], base.D);
    // deterministic: the same request gives the same bytes
    assert_eq!(get(uri).await.body, r.body);
}

/// `abscissa=true` computes the delayed skater's spectral abscissa, as `wobble chart
/// --abscissa` and Python's `sweep(..., abscissa=True)`; without it (the default of every
/// face) only where it is free (essentially unstable points). Both settings give the
/// library's sweep with the same setting (what the CLI and Python run), the same verdicts
/// and counts, and say what was computed.
#[tokio::test]
async fn chart_abscissa_only_when_asked_for_as_in_the_other_faces() {
    let base = cases::get("table-3.2").unwrap().params;
    // D up to 300 N m s reaches |d̃| ≥ 1: essentially unstable cells
    let (x, y) = ("P:-200:800:17", "D:-100:300:13");
    let mut charts = Vec::new();
    for (query, abscissa) in [
        ("", false),
        ("&abscissa=false", false),
        ("&abscissa=true", true),
    ] {
        let r = get(&format!("/api/chart?case=table-3.2&x={x}&y={y}{query}")).await;
        assert_eq!(r.status, StatusCode::OK, "{}", r.body);
        let c = r.json();
        let spec = wobble::sweep::SweepOptions::new(
            wobble::ModelKind::DelayedPd,
            base,
            wobble::sweep::SweepAxis::parse(x).unwrap(),
            wobble::sweep::SweepAxis::parse(y).unwrap(),
        )
        .unwrap()
        .abscissa(abscissa);
        let lib = wobble::sweep::sweep(&spec, &|_, _| {}).unwrap();
        let computed: Vec<&str> = c["computed"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(computed.contains(&"abscissa"), abscissa, "{query}");
        let a = c["abscissa"].as_array().unwrap();
        let mut essential = 0;
        for (k, cell) in lib.cells.iter().enumerate() {
            assert_eq!(
                c["unstable"][k].as_u64(),
                cell.unstable.map(u64::from),
                "{k}"
            );
            match a[k].as_f64() {
                // JSON text of the shortest round-trip form: equal to the last bits but
                // for the parser's rounding
                Some(v) => assert!((v - cell.abscissa).abs() <= 1e-15 * cell.abscissa.abs()),
                None => assert!(!cell.abscissa.is_finite(), "{k}: {}", cell.abscissa),
            }
            if cell.verdict == Some(linear::Verdict::EssentiallyUnstable) {
                essential += 1;
                assert!(a[k].is_f64(), "{k}: free at |d̃| ≥ 1");
            } else if !abscissa {
                assert!(a[k].is_null(), "{k}: computed although not asked for");
            }
        }
        assert!(essential > 0);
        charts.push(c);
    }
    assert_eq!(charts[0], charts[1]);
    assert_eq!(charts[0]["verdict"], charts[2]["verdict"]);
    assert_eq!(charts[0]["unstable"], charts[2]["unstable"]);
    assert_eq!(charts[0]["counts"], charts[2]["counts"]);
}

#[tokio::test]
async fn chart_over_any_two_parameters_and_models() {
    let r = get("/api/chart?model=self-balancing&x=V:0.1:4:20&y=s_t:0:200:20").await;
    assert_eq!(r.status, StatusCode::OK, "{}", r.body);
    let c = r.json();
    assert_eq!(c["model"], "self-balancing");
    // the s_t,c(V) curve (2.1.47a): s_t,c = m g h − m V² (h/l) tan κ
    let o = &c["overlays"][0];
    assert_eq!(o["kind"], "s_t_c");
    let p = wobble::Params::default();
    for pt in o["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| !v.is_null())
    {
        let (v, s) = (pt[0].as_f64().unwrap(), pt[1].as_f64().unwrap());
        let want = p.m * p.g * p.h - p.m * v * v * p.h / p.l * p.tan_kappa();
        assert!((s - want).abs() < 1e-9 * want.abs().max(1.0));
    }
    let r = get("/api/chart?case=E.1&x=tau:0.01:0.6:15&y=V:0.5:5:12").await;
    assert_eq!(r.status, StatusCode::OK, "{}", r.body);
    assert!(r.json()["overlays"].as_array().unwrap().is_empty());
}

#[tokio::test]
async fn simulation_follows_the_verdict() {
    // E.1: asymptotically stable, so the perturbation decays; E.4 (dynamically unstable)
    // settles on the limit cycle of amplitude ≈ 0.165 rad (issue 5's finding, from the
    // periodic-orbit continuation)
    let r = get("/api/simulate?case=E.1&t_end=20&samples=401").await;
    assert_eq!(r.status, StatusCode::OK, "{}", r.body);
    let v = r.json();
    let phi: Vec<f64> = v["samples"]["phi"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(phi.len(), 401);
    assert_eq!(v["samples"]["t"][400], 20.0);
    let peak = phi.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let tail = phi[360..].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(tail < 0.05 * peak, "E.1 decays: tail {tail}, peak {peak}");
    assert_eq!(v["summary"]["ending"], "completed");
    for k in ["t", "phi", "sigma", "psi", "X", "Y", "beta", "M_c"] {
        assert_eq!(v["samples"][k].as_array().unwrap().len(), 401, "{k}");
    }
    // the summary is the CLI's, computed by the library on the same run
    let c = cases::get("E.1").unwrap();
    let sim = wobble::simulate::simulate(
        c.model,
        &c.params,
        &wobble::simulate::SimOptions::default()
            .t_end(20.0)
            .max_stored_steps(Limits::default().max_stored_steps),
        wobble::simulate::HistoryKind::StraightLine,
    )
    .unwrap();
    assert_eq!(v["summary"], wobble_explore::json::simulation_summary(&sim));

    let r = get("/api/simulate?case=E.4&t_end=60&samples=601").await;
    let v = r.json();
    let phi: Vec<f64> = v["samples"]["phi"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let early = phi[..50].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let late = phi[500..].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    // no decay: the oscillation settles on the limit cycle instead
    assert!(
        late > early,
        "E.4 does not decay: early {early}, late {late}"
    );
    assert!((late - 0.165).abs() < 0.02, "limit cycle amplitude {late}");
}

#[tokio::test]
async fn params_toml_reads_back() {
    let r = get("/api/params.toml?case=E.4&V=3.25&initial.sigma=0.2").await;
    assert_eq!(r.status, StatusCode::OK);
    assert!(r.headers[header::CONTENT_DISPOSITION]
        .to_str()
        .unwrap()
        .contains("wobble-params.toml"));
    let mut p = wobble::Params::default();
    p.apply_toml(&r.body).expect("valid TOML for --params");
    let mut want = cases::get("E.4").unwrap().params;
    want.V = 3.25;
    want.initial.sigma = 0.2;
    assert_eq!(p, want);
}

#[tokio::test]
async fn meta_lists_parameters_models_cases() {
    let m = get("/api/meta").await.json();
    let keys: Vec<&str> = m["params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["key"].as_str().unwrap())
        .collect();
    for k in wobble::params::KEYS {
        assert!(keys.contains(&k), "{k}");
    }
    assert_eq!(m["models"].as_array().unwrap().len(), 5);
    assert_eq!(m["cases"].as_array().unwrap().len(), cases::all().len());
    assert_eq!(m["defaults"]["tau"], 0.294);
}

/// Every class of bad input: status and a one-line message naming what is wrong.
#[tokio::test]
async fn bad_input_gets_400_with_the_cli_message() {
    let cases: &[(&str, &str)] = &[
        ("/api/stability?a=0.5", "|a| ≤ l"),
        ("/api/stability?m=-1", "m"),
        ("/api/stability?kappa_deg=90", "κ"),
        ("/api/stability?tau=-0.1", "tau"),
        ("/api/stability?V=abc", "a number"),
        ("/api/stability?V=inf", "V"),
        ("/api/stability?Vv=3", "did you mean"),
        ("/api/stability?V=1&V=2", "given twice"),
        ("/api/stability?tau=0.3&tau=0.4", "`tau` given twice"),
        // τ is an alias of tau, σ and sigma of initial.sigma: both spellings named
        ("/api/stability?tau=0.3&%CF%84=0.4", "`tau` and `τ`"),
        ("/api/stability?%CF%84=0.3&tau=0.4", "`τ` and `tau`"),
        (
            "/api/simulate?sigma=0.1&initial.sigma=0.2",
            "`sigma` and `initial.sigma`",
        ),
        (
            "/api/stability?%CE%BA=30&kappa_deg=40",
            "`κ` and `kappa_deg`",
        ),
        ("/api/chart?x=P:0:1:2&x=P:0:2:2", "`x` given twice"),
        ("/api/stability?case=Z.9", "Z.9"),
        ("/api/stability?model=bicycle", "bicycle"),
        ("/api/stability?spring=cubic", "spring"),
        ("/api/stability?=3", "without a name"),
        ("/api/stability?V=", "V="),
        ("/api/chart?x=P:0:100", "KEY:MIN:MAX:POINTS"),
        ("/api/chart?x=P:10:0:20&y=D:0:1:20", "min must be smaller"),
        ("/api/chart?x=P:0:10:20&y=P:0:1:20", "both axes"),
        ("/api/chart?x=speed:0:10:20&y=D:0:1:20", "unknown parameter"),
        ("/api/chart?x=a:-1:1:20&y=D:0:1:20", "grid point"),
        (
            "/api/chart?abscissa=maybe",
            "abscissa = maybe: true or false",
        ),
        ("/api/simulate?t_end=-1", "t_end"),
        ("/api/simulate?t_end=x", "t_end"),
        ("/api/simulate?samples=1", "samples"),
        ("/api/simulate?history=random", "history"),
        ("/api/simulate?model=pd&tau=0.2", "has no delay"),
        // an alias is the canonical key to the rule (the library's resolver)
        ("/api/simulate?model=pd&%CF%84=0.2", "has no delay"),
        ("/api/simulate?x=P:0:1:2", "unknown key `x`"),
    ];
    for (uri, needle) in cases {
        let r = get(uri).await;
        assert_eq!(r.status, StatusCode::BAD_REQUEST, "{uri}: {}", r.body);
        let msg = r.error();
        assert!(msg.contains(needle), "{uri}: `{msg}` lacks `{needle}`");
        assert!(!msg.contains('\n'), "{uri}: one line");
        assert_eq!(
            r.headers[header::CONTENT_TYPE].to_str().unwrap(),
            "application/json"
        );
    }
}

#[tokio::test]
async fn unanalysable_parameters_get_422() {
    // s_t = 0 passes validation (s_t ≥ 0) but the controlled models need a spring
    for uri in ["/api/stability?s_t=0", "/api/simulate?s_t=0&model=pd"] {
        let r = get(uri).await;
        assert_eq!(
            r.status,
            StatusCode::UNPROCESSABLE_ENTITY,
            "{uri}: {}",
            r.body
        );
        assert!(r.error().contains("s_t"), "{uri}: {}", r.error());
    }
}

#[tokio::test]
async fn limits_are_named_in_413() {
    let lim = Limits::default();
    let cases = [
        (
            format!("/api/chart?x=P:0:1:{}&y=D:0:1:2", lim.max_axis_points + 1),
            format!("limit is {} points per axis", lim.max_axis_points),
        ),
        (
            "/api/chart?x=P:0:1:1000&y=D:0:1:1000".to_string(),
            format!("limit is {} points", lim.max_grid_points),
        ),
        (
            format!("/api/simulate?t_end={}", lim.max_t_end * 2.0),
            format!("limit is {} s", lim.max_t_end),
        ),
        (
            format!("/api/simulate?samples={}", lim.max_samples + 1),
            format!("limit is {} samples", lim.max_samples),
        ),
        (
            format!("/api/stability?V=2{}", "0".repeat(lim.max_query_bytes)),
            format!("limit is {} bytes", lim.max_query_bytes),
        ),
    ];
    for (uri, needle) in &cases {
        let r = get(uri).await;
        assert_eq!(r.status, StatusCode::PAYLOAD_TOO_LARGE, "{}", r.body);
        assert!(r.error().contains(needle.as_str()), "{}", r.error());
    }
    // a request body beyond the limit (the API takes none)
    let body = vec![b'x'; lim.max_body_bytes + 1];
    let req = Request::builder()
        .method(Method::GET)
        .uri("/api/stability")
        .header(header::CONTENT_LENGTH, body.len())
        .body(Body::from(body))
        .unwrap();
    let r = call_with(AppState::new(Limits::default()), req).await;
    assert_eq!(r.status, StatusCode::PAYLOAD_TOO_LARGE);
    assert_eq!(r.headers[header::CONTENT_TYPE], "application/json");
    assert!(
        r.error()
            .contains(&format!("limit of {} bytes", lim.max_body_bytes)),
        "{}",
        r.error()
    );
}

/// Unknown paths and methods, and what axum and tower-http answer by themselves (405, the
/// body limit's 413): the documented JSON error with its status, not an empty or plain-text
/// body.
#[tokio::test]
async fn unknown_paths_and_methods() {
    let r = get("/api/nothing").await;
    assert_eq!(r.status, StatusCode::NOT_FOUND);
    assert!(r.error().contains("docs/explore.md"));
    for uri in ["/etc/passwd", "/../Cargo.toml"] {
        let r = get(uri).await;
        assert_eq!(r.status, StatusCode::NOT_FOUND);
        assert!(r.error().contains("no such page"));
    }
    for method in [
        Method::POST,
        Method::PUT,
        Method::DELETE,
        Method::PATCH,
        Method::OPTIONS,
        Method::from_bytes(b"BREW").unwrap(),
    ] {
        for uri in ["/api/stability", "/", "/api/meta", "/app.js"] {
            let req = Request::builder()
                .method(method.clone())
                .uri(uri)
                .body(Body::empty())
                .unwrap();
            let r = call_with(AppState::new(Limits::default()), req).await;
            assert_eq!(r.status, StatusCode::METHOD_NOT_ALLOWED, "{method} {uri}");
            assert_eq!(r.headers[header::CONTENT_TYPE], "application/json");
            assert!(r.error().contains(method.as_str()), "{}", r.error());
            assert!(r.headers[header::ALLOW].to_str().unwrap().contains("GET"));
        }
    }
    // HEAD is GET without the body
    let req = Request::head("/api/meta").body(Body::empty()).unwrap();
    let r = call_with(AppState::new(Limits::default()), req).await;
    assert_eq!(r.status, StatusCode::OK);
}

/// With every worker busy and the queue full a heavy request gets 503 at once, light
/// ones still answer; once the worker is free the request goes through. No timing: the
/// test holds the worker itself and waits for the queue's state.
#[tokio::test]
async fn busy_server_answers_503_and_recovers() {
    let state = AppState::new(Limits {
        workers: 1,
        queue: 0,
        ..Limits::default()
    });
    let held = state.limiter.acquire().await.unwrap();
    for uri in [
        "/api/stability?case=E.1",
        "/api/chart?x=P:0:10:2&y=D:0:1:2",
        "/api/simulate?t_end=1",
    ] {
        let r = get_with(state.clone(), uri).await;
        assert_eq!(r.status, StatusCode::SERVICE_UNAVAILABLE, "{uri}");
        assert_eq!(r.headers[header::RETRY_AFTER], "1");
        assert!(r.error().contains("busy"), "{}", r.error());
    }
    assert_eq!(
        get_with(state.clone(), "/api/meta").await.status,
        StatusCode::OK
    );
    drop(held);
    assert_eq!(
        get_with(state.clone(), "/api/stability?case=E.1")
            .await
            .status,
        StatusCode::OK
    );
}

#[tokio::test]
async fn queued_request_waits_for_a_worker() {
    let state = AppState::new(Limits {
        workers: 1,
        queue: 1,
        ..Limits::default()
    });
    let held = state.limiter.acquire().await.unwrap();
    let s2 = state.clone();
    let queued = tokio::spawn(async move { get_with(s2, "/api/stability?case=E.4").await });
    while state.limiter.waiting() < 1 {
        tokio::task::yield_now().await;
    }
    // the queue is full now
    let r = get_with(state.clone(), "/api/stability?case=E.1").await;
    assert_eq!(r.status, StatusCode::SERVICE_UNAVAILABLE);
    drop(held);
    let r = queued.await.unwrap();
    assert_eq!(r.status, StatusCode::OK);
    assert_eq!(r.json()["verdict"], "dynamically-unstable");
    assert_eq!(state.limiter.waiting(), 0);
    assert_eq!(state.limiter.running(), 0);
}
