//! A stability chart over any two parameters ([`wobble::sweep`]) with the thesis's
//! closed-form boundaries overlaid where they exist: in the P–D plane of the delayed
//! skater the saddle-node line P = P_SN (3.4.11), the lines |d̃| = 1 of the neutral
//! difference operator and the Hopf curves (3.4.24); in the V–s_t plane of the
//! self-balancing boards the critical stiffness s_t,c(V) (2.1.47a); in the delay plane
//! (τ_P, τ_D) of the delayed skater the Gu–Niculescu–Chen crossing curves with their
//! direction ticks.

use crate::json::num;
use serde_json::{json, Value};
use wobble::linear::critical::s_t_c_at;
use wobble::linear::hopf_branch::hopf_branch_dimensional;
use wobble::linear::Verdict;
use wobble::sweep::{gains_to_dimensional, sweep, SweepError, SweepGrid, SweepOptions};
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
    /// What it is: `sn`, `neutral`, `hopf`, `s_t_c`, `crossing`, `crossing_tick`.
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
pub fn chart(spec: &SweepOptions) -> Result<Chart, SweepError> {
    let grid = sweep(spec, &|_, _| {})?;
    let overlays = overlays(spec);
    Ok(Chart { grid, overlays })
}

/// Clip a polyline to the box (with a margin of 2 % of each side), breaking it where
/// it leaves.
fn clip(
    points: impl IntoIterator<Item = (f64, f64)>,
    spec: &SweepOptions,
) -> Vec<Option<(f64, f64)>> {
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
pub fn overlays(spec: &SweepOptions) -> Vec<Overlay> {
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
            if let (Some(_), true) = (g.r, g.tau_tilde > 0.0) {
                for k in 0..HOPF_BRANCHES {
                    let pts = hopf_branch_dimensional(&p, k, HOPF_SAMPLES)
                        .into_iter()
                        .map(|(pp, dd)| orient(pp, dd));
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
        (ModelKind::DelayedPd, "tau_P", "tau_D") | (ModelKind::DelayedPd, "tau_D", "tau_P") => {
            out.extend(delay_plane(spec, xk == "tau_D"));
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

/// Direction ticks along the delay plane's crossing curves: one every [`TICK_SPACING`] of the
/// box along a curve, [`TICK_LENGTH`] of the box long (the CLI figure's; the library's
/// [`wobble::linear::two_delays::direction_ticks`]).
pub const TICK_SPACING: f64 = 0.06;

/// The length of a direction tick, a fraction of the box.
pub const TICK_LENGTH: f64 = 0.018;

/// The delay plane (τ_P, τ_D) of the delayed skater (`swap`: τ_D on the x axis): the
/// Gu–Niculescu–Chen stability crossing curves in closed form through the box
/// ([`wobble::linear::two_delays::plane_curves`], as the CLI's figure and its
/// `NAME_crossing_curves.csv`), one overlay `crossing` per curve, and their direction ticks
/// (`crossing_tick`, pairs of points broken by `None`) towards the side where the crossing
/// pair has Re λ > 0. None where the plane has no curves at these gains (a gain 0, damped
/// trucks, |d̃| ≥ 1: the map alone says it).
fn delay_plane(spec: &SweepOptions, swap: bool) -> Vec<Overlay> {
    let (xr, yr) = ((spec.x.min, spec.x.max), (spec.y.min, spec.y.max));
    let (tp, td) = if swap { (yr, xr) } else { (xr, yr) };
    let orient = |(a, b): (f64, f64)| if swap { (b, a) } else { (a, b) };
    let Ok(curves) =
        wobble::linear::two_delays::plane_curves(&spec.base, tp.1.max(0.0), td.1.max(0.0))
    else {
        return Vec::new();
    };
    let mut out: Vec<Overlay> = curves
        .iter()
        .map(|c| Overlay {
            kind: "crossing",
            label: "crossing curve (Gu–Niculescu–Chen)".into(),
            points: clip(c.points.iter().map(|q| orient((q.tau_p, q.tau_d))), spec),
        })
        .filter(|o| !o.points.is_empty())
        .collect();
    let ticks: Vec<Option<(f64, f64)>> =
        wobble::linear::two_delays::direction_ticks(&curves, tp, td, TICK_SPACING, TICK_LENGTH)
            .into_iter()
            .flat_map(|(a, b)| [Some(orient(a)), Some(orient(b)), None])
            .collect();
    if !ticks.is_empty() {
        out.push(Overlay {
            kind: "crossing_tick",
            label: "tick: side where that root pair is unstable".into(),
            points: ticks[..ticks.len() - 1].to_vec(),
        });
    }
    out
}

/// The columns a chart holds, the CLI's `computed` (`wobble-report` `grid_metadata`):
/// the two keys, `verdict`, `abscissa` where [`SweepOptions::computes_abscissa`], `unstable`.
pub fn computed(spec: &SweepOptions) -> Value {
    if spec.computes_abscissa() {
        json!([spec.x.key, spec.y.key, "verdict", "abscissa", "unstable"])
    } else {
        json!([spec.x.key, spec.y.key, "verdict", "unstable"])
    }
}

/// The chart as JSON text: axes, row-major cells (`cells[j·nx + i]`, x fastest) as
/// verdict codes ([`VERDICT_CODES`]), unstable-root counts (`null`: undefined) and
/// spectral abscissae [1/s] (`null`: undecided, or not computed), the verdict counts, the
/// overlays, the current point (the base parameters' values of the two keys) and
/// `computed`, the columns computed (as the CLI's grid JSON: without `abscissa` unless the
/// request asked for it, when the delayed skater's abscissa is `null` except at
/// essentially unstable points) and `notes`, what the verdicts mean beyond the linear
/// analysis ([`SweepGrid::notes`]: torque limits).
///
/// The three cell arrays are written directly (numbers formatted by `ryu`, as serde_json
/// formats them), which is 5–10 times faster than building a `serde_json::Value` of
/// 3 · nx · ny elements; the small parts go through serde_json.
pub fn chart_json(c: &Chart) -> String {
    use std::fmt::Write;
    let g = &c.grid;
    let spec = &g.spec;
    let axis = |a: &wobble::sweep::SweepAxis| json!({"key": a.key, "min": num(a.min), "max": num(a.max), "points": a.points});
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
    let current = json!({
        "x": spec.base.get(&spec.x.key).map_or(Value::Null, num),
        "y": spec.base.get(&spec.y.key).map_or(Value::Null, num),
    });
    let mut out = String::with_capacity(g.cells.len() * 28 + 64 * 1024);
    let field = |out: &mut String, key: &str, v: &Value| {
        out.push_str(&Value::from(key).to_string());
        out.push(':');
        out.push_str(&v.to_string());
        out.push(',');
    };
    out.push('{');
    field(&mut out, "model", &spec.model.name().into());
    field(&mut out, "x", &axis(&spec.x));
    field(&mut out, "y", &axis(&spec.y));
    field(&mut out, "current", &current);
    field(&mut out, "computed", &computed(spec));
    // what the verdicts mean beyond the linear analysis (torque limits; empty otherwise)
    field(&mut out, "notes", &json!(g.notes()));
    field(&mut out, "verdict_codes", &json!(VERDICT_CODES));
    out.push_str("\"verdict\":[");
    for (k, cell) in g.cells.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push(char::from(b'0' + code(cell.verdict)));
    }
    out.push_str("],\"unstable\":[");
    for (k, cell) in g.cells.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        match cell.unstable {
            Some(n) => {
                let _ = write!(out, "{n}");
            }
            None => out.push_str("null"),
        }
    }
    out.push_str("],\"abscissa\":[");
    let mut buf = ryu::Buffer::new();
    for (k, cell) in g.cells.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        if cell.abscissa.is_finite() {
            out.push_str(buf.format_finite(cell.abscissa));
        } else {
            out.push_str("null");
        }
    }
    out.push_str("],");
    field(&mut out, "counts", &Value::Object(counts));
    field(&mut out, "overlays", &Value::Array(overlays));
    out.push_str("\"wobble_version\":");
    out.push_str(&Value::from(wobble::sweep::VERSION).to_string());
    out.push('}');
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use wobble::sweep::SweepAxis;

    /// The hand-written JSON is byte for byte what serde_json writes for the same
    /// document built as a `Value` (the slow, obvious way).
    #[test]
    fn direct_json_equals_serde_json() {
        let spec = SweepOptions::new(
            ModelKind::DelayedPd,
            wobble::cases::get("E.1").unwrap().params,
            SweepAxis::parse("P:0:90:23").unwrap(),
            // D up to 250 N m s reaches |d̃| ≥ 1: essentially unstable cells, null counts
            SweepAxis::parse("D:-10:250:17").unwrap(),
        )
        .unwrap()
        // with the abscissa: its numbers are what the hand-written formatting must get right
        .abscissa(true);
        let c = chart(&spec).unwrap();
        let g = &c.grid;
        assert!(g.cells.iter().any(|x| x.unstable.is_none()));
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
        let want = json!({
            "model": "delayed-pd",
            "x": {"key": "P", "min": 0.0, "max": 90.0, "points": 23},
            "y": {"key": "D", "min": -10.0, "max": 250.0, "points": 17},
            "current": {"x": spec.base.P, "y": spec.base.D},
            "computed": ["P", "D", "verdict", "abscissa", "unstable"],
            // always present in the explorer's chart (empty without torque limits)
            "notes": g.notes(),
            "verdict_codes": VERDICT_CODES,
            "verdict": g.cells.iter().map(|x| code(x.verdict)).collect::<Vec<_>>(),
            "unstable": g.cells.iter().map(|x| x.unstable).collect::<Vec<_>>(),
            "abscissa": g.cells.iter().map(|x| num(x.abscissa)).collect::<Vec<_>>(),
            "counts": counts,
            "overlays": overlays,
            "wobble_version": wobble::sweep::VERSION,
        });
        assert_eq!(chart_json(&c), want.to_string());
    }
}
