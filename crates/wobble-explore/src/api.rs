//! The handlers of the JSON API (documented in `docs/explore.md`).

use crate::chart::{chart, chart_json};
use crate::error::ApiError;
use crate::json::{num, simulation_summary, stability_json_compared};
use crate::query::{pairs, resolve, Resolved};
use crate::AppState;
use axum::extract::{RawQuery, State};
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use serde_json::{json, Value};
use std::sync::Arc;
use std::time::Instant;
use wobble::simulate::{simulate, HistoryKind, SimOptions, TrajectoryOptions};
use wobble::sweep::{SweepAxis, SweepOptions};
use wobble::{cases, ModelKind, Params};

/// A JSON response with a `Server-Timing` header for the computation.
fn json_response(v: &Value, compute_ms: Option<f64>) -> Response {
    text_json_response(v.to_string(), compute_ms)
}

/// [`json_response`] of JSON text.
fn text_json_response(text: String, compute_ms: Option<f64>) -> Response {
    let mut r = ([(header::CONTENT_TYPE, "application/json")], text).into_response();
    if let Some(ms) = compute_ms {
        if let Ok(h) = HeaderValue::from_str(&format!("compute;dur={ms:.3}")) {
            r.headers_mut().insert("server-timing", h);
        }
    }
    r
}

/// Parse the query and check its length.
pub(crate) fn parsed(
    state: &AppState,
    raw: &Option<String>,
    extra: &[&str],
) -> Result<Resolved, ApiError> {
    let len = raw.as_deref().map_or(0, str::len);
    if len > state.limits.max_query_bytes {
        return Err(ApiError::TooLarge(format!(
            "query string of {len} bytes; the limit is {} bytes",
            state.limits.max_query_bytes
        )));
    }
    resolve(&pairs(raw.as_deref())?, extra)
}

/// Run a heavy computation on the blocking pool once the limiter admits it.
async fn heavy<T, F>(state: &AppState, f: F) -> Result<(T, f64), ApiError>
where
    T: Send + 'static,
    F: FnOnce() -> Result<T, ApiError> + Send + 'static,
{
    let permit = state.limiter.acquire().await?;
    let out = tokio::task::spawn_blocking(move || {
        let _permit = permit;
        let t0 = Instant::now();
        f().map(|v| (v, t0.elapsed().as_secs_f64() * 1e3))
    })
    .await
    .map_err(|e| ApiError::Internal(format!("the computation failed: {e}")))?;
    out
}

/// `GET /api/stability?…`: the document of `wobble stability --json`.
pub async fn stability(
    State(state): State<Arc<AppState>>,
    RawQuery(q): RawQuery,
) -> Result<Response, ApiError> {
    let r = parsed(&state, &q, &[])?;
    let (v, ms) = heavy(&state, move || {
        let s = wobble::linear::stability(r.model, &r.params)
            .map_err(|e| ApiError::Unprocessable(e.to_string()))?;
        // the case's verdict is compared only with its own model and parameters, as the
        // CLI does
        let why = r
            .case
            .as_ref()
            .and_then(|c| c.mismatch(r.model, &r.params, false));
        Ok(stability_json_compared(&s, r.case.as_ref(), why.as_deref()))
    })
    .await?;
    Ok(json_response(&v, Some(ms)))
}

/// The two axes of a chart request (`x=P:0:100:200`, `y=D:0:40:200`), within the limits,
/// and `abscissa=true` to compute the delayed skater's spectral abscissa too (off by
/// default, as in the library, the CLI and Python: the chart shows verdicts and counts).
pub(crate) fn chart_spec(state: &AppState, r: &Resolved) -> Result<SweepOptions, ApiError> {
    let axis = |key: &str, default: &str| -> Result<SweepAxis, ApiError> {
        let s = r.options.get(key).map_or(default, String::as_str);
        SweepAxis::parse(s).map_err(|e| ApiError::BadRequest(format!("{key}: {e}")))
    };
    let (x, y) = (axis("x", "P:0:90:200")?, axis("y", "D:-10:35:200")?);
    let lim = &state.limits;
    for a in [&x, &y] {
        if a.points > lim.max_axis_points {
            return Err(ApiError::TooLarge(format!(
                "{} axis: {} points; the limit is {} points per axis",
                a.key, a.points, lim.max_axis_points
            )));
        }
    }
    let n = x.points * y.points;
    if n > lim.max_grid_points {
        return Err(ApiError::TooLarge(format!(
            "a {} × {} grid has {n} points; the limit is {} points",
            x.points, y.points, lim.max_grid_points
        )));
    }
    // abscissa: the declared chart option (wobble::sweep::ChartSettings)
    let settings: wobble::sweep::ChartSettings = r.declared()?;
    SweepOptions::new(r.model, r.params, x, y)
        .map(|s| s.abscissa(settings.abscissa))
        .map_err(|e| ApiError::BadRequest(e.to_string()))
}

/// `GET /api/chart?model=…&x=KEY:MIN:MAX:N&y=KEY:MIN:MAX:N&abscissa=false&…`: a stability chart
/// (the abscissa only with `abscissa=true`, as in the other faces).
pub async fn chart_handler(
    State(state): State<Arc<AppState>>,
    RawQuery(q): RawQuery,
) -> Result<Response, ApiError> {
    let r = parsed(&state, &q, &["x", "y", "abscissa"])?;
    let spec = chart_spec(&state, &r)?;
    let (text, ms) = heavy(&state, move || {
        let c = chart(&spec).map_err(|e| ApiError::BadRequest(e.to_string()))?;
        Ok(chart_json(&c))
    })
    .await?;
    Ok(text_json_response(text, Some(ms)))
}

/// The simulation settings of a request: `t_end` [s], `samples`, `history`.
pub(crate) fn sim_settings(
    state: &AppState,
    r: &Resolved,
) -> Result<(SimOptions, usize, HistoryKind), ApiError> {
    let lim = &state.limits;
    // t_end: the declared simulate option, its default, parsing and range the library's
    let t_end = r.declared::<SimOptions>()?.t_end;
    if t_end > lim.max_t_end {
        return Err(ApiError::TooLarge(format!(
            "t_end = {t_end} s; the limit is {} s",
            lim.max_t_end
        )));
    }
    // samples and history: the declared trajectory options (their default, parsing and
    // range the library's); the explorer caps the samples it sends
    let trajectory = r.declared::<TrajectoryOptions>()?;
    let samples = trajectory.samples;
    if samples > lim.max_samples {
        return Err(ApiError::TooLarge(format!(
            "samples = {samples}; the limit is {} samples",
            lim.max_samples
        )));
    }
    let history = trajectory.history;
    let opts = SimOptions::default()
        .t_end(t_end)
        .max_stored_steps(lim.max_stored_steps);
    Ok((opts, samples, history))
}

/// `GET /api/simulate?…&t_end=20&samples=1001`: a run from the initial conditions with
/// uniform samples of φ, σ, ψ, X, Y, β and M_c, and the summary of `wobble simulate --json`.
pub async fn simulate_handler(
    State(state): State<Arc<AppState>>,
    RawQuery(q): RawQuery,
) -> Result<Response, ApiError> {
    let r = parsed(&state, &q, &["t_end", "samples", "history"])?;
    r.reject_delay_without_model()?;
    let (opts, n, history) = sim_settings(&state, &r)?;
    let (v, ms) = heavy(&state, move || {
        let sim = simulate(r.model, &r.params, &opts, history)
            .map_err(|e| ApiError::Unprocessable(e.to_string()))?;
        let s = sim
            .sample(n)
            .map_err(|e| ApiError::Unprocessable(e.to_string()))?;
        let col = |v: &[f64]| -> Value { v.iter().map(|x| num(*x)).collect() };
        let p = &r.params;
        Ok(json!({
            "model": r.model.name(),
            "summary": simulation_summary(&sim),
            "samples": {
                "t": col(&s.t), "phi": col(&s.phi), "sigma": col(&s.sigma), "psi": col(&s.psi),
                "X": col(&s.x), "Y": col(&s.y), "beta": col(&s.beta), "M_c": col(&s.m_c),
            },
            "geometry": {"h": p.h, "l": p.l, "a": p.a, "kappa_deg": p.kappa_deg},
        }))
    })
    .await?;
    Ok(json_response(&v, Some(ms)))
}

/// `GET /api/params.toml?…`: the resolved parameters as a TOML file for `--params`.
pub async fn params_toml(
    State(state): State<Arc<AppState>>,
    RawQuery(q): RawQuery,
) -> Result<Response, ApiError> {
    let r = parsed(&state, &q, &[])?;
    let mut text = format!(
        "# wobble parameters (model: {m}; use with --params FILE --model {m})\n",
        m = r.model.name()
    );
    if let Some(c) = &r.case {
        text.push_str(&format!("# starting from case {}\n", c.name));
    }
    text.push_str(&r.params.to_toml());
    Ok((
        [
            (header::CONTENT_TYPE, "application/toml; charset=utf-8"),
            (
                header::CONTENT_DISPOSITION,
                "attachment; filename=\"wobble-params.toml\"",
            ),
        ],
        text,
    )
        .into_response())
}

/// One parameter of the page: symbol, unit, slider range and the validation rule.
struct ParamMeta {
    key: &'static str,
    min: f64,
    max: f64,
    step: f64,
    allowed: &'static str,
}

const fn pm(
    key: &'static str,
    (min, max, step): (f64, f64, f64),
    allowed: &'static str,
) -> ParamMeta {
    ParamMeta {
        key,
        min,
        max,
        step,
        allowed,
    }
}

/// The sliders' ranges span the thesis's tables (Table 2.1, 3.2, A–E); the number
/// fields accept anything that [`Params::validate`] accepts. Symbol, unit and meaning are
/// the library's ([`wobble::params::PARAMETERS`]), not the page's.
const PARAMS: [ParamMeta; 23] = [
    pm("V", (-4.0, 10.0, 0.01), "any"),
    pm("P", (-100.0, 1000.0, 0.5), "any"),
    pm("D", (-100.0, 300.0, 0.1), "any"),
    pm("tau", (0.0, 1.0, 0.001), "τ ≥ 0"),
    // separate reflex delays (issue 27): sent only when moved off the case's value, so
    // unmoved they follow τ
    pm("tau_P", (0.0, 1.0, 0.001), "τ_P ≥ 0 (default: τ)"),
    pm("tau_D", (0.0, 1.0, 0.001), "τ_D ≥ 0 (default: τ)"),
    // the controller picker (issue 27): the kernel's order and width, the torque limit
    // and the dead zone, sent only when moved (unset: no kernel, no limit); the kernel
    // and the saturation are the choices of `controller` below
    pm(
        "kernel_order",
        (1.0, wobble::controller::MAX_KERNEL_ORDER as f64, 1.0),
        "an integer 1..100 (kernel gamma only)",
    ),
    pm(
        "window",
        (0.0, 1.0, 0.001),
        "0 < w ≤ 2τ (kernel window only)",
    ),
    pm("M_max", (0.1, 100.0, 0.1), "M_max > 0 (none: no limit)"),
    pm(
        "phi_0",
        (0.0, 0.2, 0.001),
        "0 ≤ φ₀ below the fall angle (none: no dead zone)",
    ),
    pm(
        "s_t",
        (0.0, 1000.0, 1.0),
        "s_t ≥ 0 (> 0 for the controlled models)",
    ),
    pm(
        "c_t",
        (0.0, 20.0, 0.01),
        "c_t ≥ 0 (0 = the thesis; > 0 only for the controlled models)",
    ),
    pm("a", (-0.39, 0.39, 0.001), "|a| ≤ l"),
    pm("h", (0.3, 1.2, 0.01), "h > 0"),
    pm("m", (20.0, 150.0, 0.5), "m > 0"),
    pm("g", (1.0, 20.0, 0.01), "g > 0"),
    pm("l", (0.2, 0.6, 0.001), "l > 0"),
    pm("kappa_deg", (1.0, 89.0, 0.5), "0 < κ < 90°"),
    pm("initial.sigma", (-2.0, 2.0, 0.01), "any"),
    pm("initial.phi", (-1.5, 1.5, 0.01), "any"),
    pm(
        "initial.psi",
        (-std::f64::consts::PI, std::f64::consts::PI, 0.01),
        "any",
    ),
    pm("initial.X", (-10.0, 10.0, 0.1), "any"),
    pm("initial.Y", (-10.0, 10.0, 0.1), "any"),
];

fn params_object(p: &Params) -> Value {
    let mut m = serde_json::Map::new();
    for k in PARAMS.iter().map(|x| x.key) {
        m.insert(k.into(), p.get(k).map_or(Value::Null, num));
    }
    m.insert("spring".into(), p.spring.name().into());
    m.insert("kernel".into(), p.kernel.name().into());
    m.insert("saturation".into(), p.saturation.name().into());
    Value::Object(m)
}

/// `GET /api/meta`: what the page needs to build itself: the parameters with symbols,
/// units and ranges, the models, the cases with their parameters, and the limits.
pub async fn meta(State(state): State<Arc<AppState>>) -> Response {
    let params: Vec<Value> = PARAMS
        .iter()
        .map(|m| {
            let info = wobble::params::param_info(m.key);
            json!({"key": m.key, "symbol": info.map_or(m.key, |i| i.symbol),
                   "label": info.map_or_else(|| m.key.to_string(), |i| i.label()),
                   "unit": info.map_or("", |i| i.unit), "min": m.min,
                   "max": m.max, "step": m.step, "allowed": m.allowed,
                   "meaning": info.map_or("", |i| i.description),
                   "default": Params::default().get(m.key).map_or(Value::Null, num)})
        })
        .collect();
    let cases: Vec<Value> = cases::all()
        .iter()
        .map(|c| {
            json!({"name": c.name, "caption": c.caption, "model": c.model.name(),
                   "stated": c.stated.map(|s| s.label()), "params": params_object(&c.params)})
        })
        .collect();
    let models: Vec<&str> = ModelKind::ALL.iter().map(|m| m.name()).collect();
    let l = &state.limits;
    let v = json!({
        "params": params,
        "defaults": params_object(&Params::default()),
        "models": models,
        "cases": cases,
        "verdict_codes": crate::chart::VERDICT_CODES,
        // the controller picker's choices, the library's names
        "controller": {
            "kernel": wobble::controller::Kernel::ALL.map(|k| k.name()),
            "saturation": wobble::controller::Saturation::ALL.map(|k| k.name()),
        },
        "limits": {"max_axis_points": l.max_axis_points, "max_grid_points": l.max_grid_points,
                   "max_t_end": l.max_t_end, "max_samples": l.max_samples},
        "wobble_version": wobble::sweep::VERSION,
        // every analysis's declared options (key, type, default, unit, range, doc, the
        // faces that leave one out): the explorer offers those not omitted for it
        "options": wobble::options::all_json(),
        // which analysis takes which model variant, and which face offers it
        "capabilities": wobble::capability::to_json(),
    });
    json_response(&v, None)
}

/// Any other path under `/api/`.
pub async fn not_found() -> ApiError {
    ApiError::NotFound(
        "no such endpoint; see docs/explore.md (/api/stability, /api/chart, /api/simulate, /api/meta, /api/params.toml)"
            .into(),
    )
}

#[cfg(test)]
mod param_table_tests {
    /// Every slider is a parameter of the library's table (its symbol, unit and meaning
    /// come from there).
    #[test]
    fn every_slider_is_a_library_parameter() {
        for m in super::PARAMS.iter() {
            assert!(wobble::params::param_info(m.key).is_some(), "{}", m.key);
        }
    }
}
