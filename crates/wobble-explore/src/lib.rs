//! # wobble-explore
//!
//! `wobble explore`: a local web server with an interactive stability explorer. The page
//! and its assets (the vendored uPlot 1.6.32, MIT) are embedded in the binary; nothing is
//! fetched from the network.
//!
//! - [`router`]: the axum [`Router`] of the page and the JSON API (`docs/explore.md`):
//!   `GET /api/stability`, `/api/chart`, `/api/simulate`, `/api/meta`, `/api/params.toml`;
//! - [`serve`]: bind (127.0.0.1 by default) and serve until Ctrl-C;
//! - [`json`]: the JSON documents shared with the command line (`wobble stability --json`);
//! - [`query`]: request parameters, resolved and validated as the command line does;
//! - [`limit`]: request bounds and the admission of heavy requests (a queue, then 503).
//!
//! Data flows one way: query → [`wobble::Params`] → the `wobble` analyses → JSON. The
//! numerics know nothing of HTTP.

#![warn(missing_docs)]

pub mod api;
pub mod chart;
pub mod error;
pub mod json;
pub mod limit;
pub mod query;

pub use error::ApiError;
pub use limit::{Limiter, Limits};

use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::Arc;
use tower_http::limit::RequestBodyLimitLayer;

/// What every handler shares: the limits and the admission of heavy requests.
#[derive(Debug)]
pub struct AppState {
    /// The bounds on requests.
    pub limits: Limits,
    /// The admission of heavy requests.
    pub limiter: Limiter,
}

impl AppState {
    /// State with these limits.
    pub fn new(limits: Limits) -> Arc<Self> {
        let limiter = Limiter::new(limits.workers, limits.queue);
        Arc::new(AppState { limits, limiter })
    }
}

/// Where and how to serve.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Address to bind (127.0.0.1 by default).
    pub host: IpAddr,
    /// Port (0: any free port).
    pub port: u16,
    /// Request bounds.
    pub limits: Limits,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            host: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: 7171,
            limits: Limits::default(),
        }
    }
}

const INDEX_HTML: &str = include_str!("../assets/index.html");
const APP_JS: &str = include_str!("../assets/app.js");
const APP_CSS: &str = include_str!("../assets/app.css");
const UPLOT_JS: &str = include_str!("../assets/vendor/uplot-1.6.32/uPlot.iife.min.js");
const UPLOT_CSS: &str = include_str!("../assets/vendor/uplot-1.6.32/uPlot.min.css");
const UPLOT_LICENSE: &str = include_str!("../assets/vendor/uplot-1.6.32/LICENSE");

/// Everything the page loads comes from this server; no inline scripts.
const CSP: &str = "default-src 'self'; img-src 'self' data: blob:; style-src 'self'; \
                   script-src 'self'; connect-src 'self'; object-src 'none'; base-uri 'none'; \
                   frame-ancestors 'none'";

fn asset(content_type: &'static str, body: &'static str) -> Response {
    let mut r = ([(header::CONTENT_TYPE, content_type)], body).into_response();
    let h = r.headers_mut();
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    r
}

/// The router of the page, its assets and the JSON API.
pub fn router(state: Arc<AppState>) -> Router {
    let body_limit = state.limits.max_body_bytes;
    Router::new()
        .route(
            "/",
            get(|| async { asset("text/html; charset=utf-8", INDEX_HTML) }),
        )
        .route(
            "/app.js",
            get(|| async { asset("text/javascript; charset=utf-8", APP_JS) }),
        )
        .route(
            "/app.css",
            get(|| async { asset("text/css; charset=utf-8", APP_CSS) }),
        )
        .route(
            "/vendor/uplot/uPlot.iife.min.js",
            get(|| async { asset("text/javascript; charset=utf-8", UPLOT_JS) }),
        )
        .route(
            "/vendor/uplot/uPlot.min.css",
            get(|| async { asset("text/css; charset=utf-8", UPLOT_CSS) }),
        )
        .route(
            "/vendor/uplot/LICENSE",
            get(|| async { asset("text/plain; charset=utf-8", UPLOT_LICENSE) }),
        )
        .route("/api/meta", get(api::meta))
        .route("/api/stability", get(api::stability))
        .route("/api/chart", get(api::chart_handler))
        .route("/api/simulate", get(api::simulate_handler))
        .route("/api/params.toml", get(api::params_toml))
        .route("/api/{*rest}", get(api::not_found))
        .fallback(|| async { ApiError::NotFound("no such page; the explorer is at /".into()) })
        .layer(RequestBodyLimitLayer::new(body_limit))
        .with_state(state)
}

/// Whether serving on `host` exposes the explorer beyond this machine.
pub fn is_exposed(host: IpAddr) -> bool {
    !host.is_loopback()
}

/// Serve `router` on an already bound listener until `shutdown` resolves.
pub async fn serve_on(
    listener: tokio::net::TcpListener,
    router: Router,
    shutdown: impl std::future::Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    axum::serve(listener, router)
        .with_graceful_shutdown(shutdown)
        .await
}

/// Bind `options.host:options.port`, call `ready` with the bound address, and serve until
/// Ctrl-C. Runs its own tokio runtime; returns when the server has stopped.
pub fn serve(options: Options, ready: impl FnOnce(SocketAddr)) -> std::io::Result<()> {
    options
        .limits
        .validate()
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind((options.host, options.port)).await?;
        ready(listener.local_addr()?);
        let app = router(AppState::new(options.limits));
        serve_on(listener, app, async {
            let _ = tokio::signal::ctrl_c().await;
        })
        .await
    })
}
