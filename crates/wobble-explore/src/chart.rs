//! A stability chart over any two parameters ([`wobble::sweep`]) with the thesis's
//! closed-form boundaries overlaid where they exist: in the P–D plane of the delayed
//! skater the saddle-node line P = P_SN (3.4.11), the lines |d̃| = 1 of the neutral
//! difference operator and the Hopf curves (3.4.24); in the V–s_t plane of the
//! self-balancing boards the critical stiffness s_t,c(V) (2.1.47a).

use crate::json::num;
use serde_json::{json, Value};
use wobble::linear::critical::{hopf_curve, s_t_c_at};
use wobble::linear::Verdict;
use wobble::sweep::{gains_to_dimensional, sweep, SweepError, SweepGrid, SweepSpec};
use wobble::{Groups, ModelKind};

/// The verdict codes of [`chart_json`]'s `verdict` array, by index.
pub const VERDICT_CODES: [&str; 6] = [
    "asymptotically-stable",
    "marginally-stable",
    "statically-unstable",
    "dynamically-unstable",
    "essentially-unstable",
    "undecided",
];

/// Hopf branches drawn: ω̃τ̃ ∈ [kπ, (k+1)π) for k = 0 … HOPF_BRANCHES − 1.
pub const HOPF_BRANCHES: usize = 4;

/// Samples per Hopf branch.
const HOPF_SAMPLES: usize = 600;

/// A closed-form curve over the chart: points in chart coordinates, a `None` breaking the
/// line where it leaves the box.
#[derive(Debug, Clone, PartialEq)]
pub struct Overlay {
    /// What it is: `sn`, `neutral`, `hopf`, `s_t_c`.
    pub kind: &'static str,
    /// Legend text with the equation number.
    pub label: String,
    /// Points (x, y); `None` breaks the line.
    pub points: Vec<Option<(f64, f64)>>,
}

/// A computed chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// The sweep.
    pub grid: SweepGrid,
    /// Closed-form boundaries.
    pub overlays: Vec<Overlay>,
}

fn code(v: Option<Verdict>) -> u8 {
    match v {
        Some(Verdict::AsymptoticallyStable) => 0,
        Some(Verdict::MarginallyStable) => 1,
        Some(Verdict::StaticallyUnstable) => 2,
        Some(Verdict::DynamicallyUnstable) => 3,
        Some(Verdict::EssentiallyUnstable) => 4,
        None => 5,
    }
}

/// Run the sweep and compute the overlays of its plane.
pub fn chart(spec: &SweepSpec) -> Result<Chart, SweepError> {
    let grid = sweep(spec, &|_, _| {})?;
    let overlays = overlays(spec);
    Ok(Chart { grid, overlays })
}

/// Clip a polyline to the box (with a margin of 2 % of each side), breaking it where
/// it leaves.
fn clip(points: impl IntoIterator<Item = (f64, f64)>, spec: &SweepSpec) -> Vec<Option<(f64, f64)>> {
    let (x0, x1, y0, y1) = (spec.x.min, spec.x.max, spec.y.min, spec.y.max);
    let (mx, my) = (0.02 * (x1 - x0), 0.02 * (y1 - y0));
    let mut out: Vec<Option<(f64, f64)>> = Vec::new();
    for (x, y) in points {
        let inside = x.is_finite()
            && y.is_finite()
            && x >= x0 - mx
            && x <= x1 + mx
            && y >= y0 - my
            && y <= y1 + my;
        if inside {
            out.push(Some((x, y)));
        } else if matches!(out.last(), Some(Some(_))) {
            out.push(None);
        }
    }
    while matches!(out.last(), Some(None)) {
        out.pop();
    }
    out
}

/// The closed-form boundaries of the chart's plane (empty for planes without one).
pub fn overlays(spec: &SweepSpec) -> Vec<Overlay> {
    let p = spec.base;
    let (xk, yk) = (spec.x.key.as_str(), spec.y.key.as_str());
    let mut out = Vec::new();
    match (spec.model, xk, yk) {
        (ModelKind::DelayedPd, "P", "D") | (ModelKind::DelayedPd, "D", "P") if p.s_t > 0.0 => {
            let swap = xk == "D";
            let orient = |pp: f64, dd: f64| if swap { (dd, pp) } else { (pp, dd) };
            // P–D box in the gains, whatever the orientation
            let (plo, phi, dlo, dhi) = if swap {
                (spec.y.min, spec.y.max, spec.x.min, spec.x.max)
            } else {
                (spec.x.min, spec.x.max, spec.y.min, spec.y.max)
            };
            let (psn, d1) = gains_to_dimensional(&p, 1.0, 1.0);
            if psn.is_finite() {
                out.push(Overlay {
                    kind: "sn",
                    label: "SN: P = P_SN (3.4.11)".into(),
                    points: clip([orient(psn, dlo), orient(psn, dhi)], spec),
                });
            }
            if d1.is_finite() {
                for d in [d1, -d1] {
                    let pts = clip([orient(plo, d), orient(phi, d)], spec);
                    if !pts.is_empty() {
                        out.push(Overlay {
                            kind: "neutral",
                            label: "|d̃| = 1: neutral difference operator".into(),
                            points: pts,
                        });
                    }
                }
            }
            let g = Groups::new(&p);
            if let (Some(r), true) = (g.r, g.tau_tilde > 0.0) {
                for k in 0..HOPF_BRANCHES {
                    let w0 = k as f64 * std::f64::consts::PI / g.tau_tilde;
                    let w1 = (k + 1) as f64 * std::f64::consts::PI / g.tau_tilde;
                    let pts = (0..=HOPF_SAMPLES).map(|s| {
                        let t = s as f64 / HOPF_SAMPLES as f64;
                        let w = (w0 + t * (w1 - w0)).max(1e-6);
                        let (pt, dt) = hopf_curve(r, g.tau_tilde, w);
                        let (pp, dd) = gains_to_dimensional(&p, pt, dt);
                        orient(pp, dd)
                    });
                    let pts = clip(pts, spec);
                    if !pts.is_empty() {
                        out.push(Overlay {
                            kind: "hopf",
                            label: format!("Hopf (3.4.24), k = {k}"),
                            points: pts,
                        });
                    }
                }
            }
        }
        (ModelKind::SelfBalancing | ModelKind::ConstantSpeed | ModelKind::Rigid, "V", "s_t") => {
            let n = 400;
            let pts = (0..=n).map(|k| {
                let v = spec.x.min + (spec.x.max - spec.x.min) * k as f64 / n as f64;
                (v, s_t_c_at(&p, v))
            });
            out.push(Overlay {
                kind: "s_t_c",
                label: "s_t,c(V) (2.1.47a)".into(),
                points: clip(pts, spec),
            });
        }
        _ => {}
    }
    out
}

/// The chart as JSON: axes, row-major cells (`cells[j·nx + i]`, x fastest) as verdict
/// codes ([`VERDICT_CODES`]), unstable-root counts (`null`: undefined) and spectral
/// abscissae [1/s] (`null`: undecided), the overlays, the verdict counts and the current
/// point (the base parameters' values of the two keys).
pub fn chart_json(c: &Chart) -> Value {
    let g = &c.grid;
    let spec = &g.spec;
    let axis = |a: &wobble::sweep::SweepAxis| {
        json!({"key": a.key, "min": num(a.min), "max": num(a.max), "points": a.points})
    };
    let verdict: Vec<u8> = g.cells.iter().map(|c| code(c.verdict)).collect();
    let unstable: Vec<Value> = g
        .cells
        .iter()
        .map(|c| c.unstable.map_or(Value::Null, |n| n.into()))
        .collect();
    let abscissa: Vec<Value> = g.cells.iter().map(|c| num(c.abscissa)).collect();
    let overlays: Vec<Value> = c
        .overlays
        .iter()
        .map(|o| {
            let pts: Vec<Value> = o
                .points
                .iter()
                .map(|p| p.map_or(Value::Null, |(x, y)| json!([num(x), num(y)])))
                .collect();
            json!({"kind": o.kind, "label": o.label, "points": pts})
        })
        .collect();
    let counts: serde_json::Map<String, Value> = g
        .verdict_counts()
        .into_iter()
        .map(|(k, n)| (k.to_string(), n.into()))
        .collect();
    json!({
        "model": spec.model.name(),
        "x": axis(&spec.x),
        "y": axis(&spec.y),
        "current": {
            "x": spec.base.get(&spec.x.key).map_or(Value::Null, num),
            "y": spec.base.get(&spec.y.key).map_or(Value::Null, num),
        },
        "verdict_codes": VERDICT_CODES,
        "verdict": verdict,
        "unstable": unstable,
        "abscissa": abscissa,
        "counts": counts,
        "overlays": overlays,
        "wobble_version": wobble::sweep::VERSION,
    })
}
