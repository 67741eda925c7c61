//! Robustness harness of the explorer's query parser: arbitrary bytes as the query string
//! of every endpoint (`/api/stability`, `/api/chart`, `/api/simulate`), through the same
//! functions the handlers call (length check, [`crate::query::pairs`],
//! [`crate::query::resolve`], the chart axes and the simulation settings). It is the body
//! of the cargo-fuzz target `explore_query` (`fuzz/`) and of the corpus replay test
//! (`tests/all/fuzz_corpus.rs`): whatever the input, the parser answers with parameters or a
//! 400/413 error with a message of one line and bounded length, never panics, never
//! loops — and what it accepts is
//! usable: validated, finite parameters; every key given once, under one spelling; the
//! endpoint options within the limits.

use crate::api::{chart_spec, parsed, sim_settings};
use crate::error::ApiError;
use crate::query::Resolved;
use crate::{AppState, Limits};
use axum::http::StatusCode;

/// The endpoints' own option keys, as the handlers pass them.
const ENDPOINTS: [&[&str]; 3] = [
    &[],
    &["x", "y", "abscissa"],
    &["t_end", "samples", "history"],
];

fn check_error(e: &ApiError) {
    assert!(
        matches!(
            e.status(),
            StatusCode::BAD_REQUEST | StatusCode::PAYLOAD_TOO_LARGE
        ),
        "{e:?}"
    );
    let body: serde_json::Value = serde_json::from_str(&e.body()).expect("JSON error body");
    let msg = body["error"].as_str().expect("an error message");
    assert!(!msg.trim().is_empty() && !msg.contains('\n'), "{msg:?}");
    // user values are echoed truncated (wobble::fmt::echo): a long query, a short message
    assert!(
        msg.chars().count() <= 1000,
        "{} characters: {msg}",
        msg.len()
    );
}

fn check_accepted(r: &Resolved, extra: &[&str], raw: &str) {
    r.params.validate().expect("accepted parameters validate");
    for k in wobble::params::KEYS {
        let v = r.params.get(k).expect("known key");
        assert!(v.is_finite(), "{k} = {v} accepted from `{raw}`");
    }
    for k in r.options.keys() {
        assert!(
            extra.contains(&k.as_str()),
            "option `{k}` not of this endpoint"
        );
    }
    // one spelling per parameter: no two explicit keys stand for the same one
    let canon: Vec<&str> = r
        .explicit
        .iter()
        .map(|k| wobble::params::canonical_key(k).unwrap_or(k))
        .collect();
    for (i, a) in canon.iter().enumerate() {
        assert!(!canon[..i].contains(a), "`{a}` twice in `{raw}`");
    }
}

/// The fuzz target `explore_query`: `data` (as UTF-8, invalid bytes replaced) as the raw
/// query string of each endpoint.
pub fn query(data: &[u8]) {
    let raw = String::from_utf8_lossy(data).into_owned();
    let state = AppState::new(Limits::default());
    let lim = &state.limits;
    let q = Some(raw.clone());
    for (i, extra) in ENDPOINTS.iter().enumerate() {
        let r = match parsed(&state, &q, extra) {
            Ok(r) => r,
            Err(e) => {
                check_error(&e);
                continue;
            }
        };
        check_accepted(&r, extra, &raw);
        match i {
            1 => match chart_spec(&state, &r) {
                Ok(spec) => {
                    let (x, y) = (&spec.x, &spec.y);
                    assert!(x.points <= lim.max_axis_points && y.points <= lim.max_axis_points);
                    assert!(x.points * y.points <= lim.max_grid_points);
                    assert!(x.min.is_finite() && x.max.is_finite() && x.min < x.max);
                    assert!(y.min.is_finite() && y.max.is_finite() && y.min < y.max);
                }
                Err(e) => check_error(&e),
            },
            2 => match r
                .reject_delay_without_model()
                .and_then(|()| sim_settings(&state, &r))
            {
                Ok((opts, samples, _)) => {
                    assert!((2..=lim.max_samples).contains(&samples));
                    assert!(opts.t_end > 0.0 && opts.t_end <= lim.max_t_end);
                }
                Err(e) => check_error(&e),
            },
            _ => {}
        }
    }
}
