//! The explorer's delay plane (τ_P, τ_D): `/api/chart` over tau_P × tau_D carries the
//! Gu–Niculescu–Chen crossing curves (the library's closed form,
//! `linear::two_delays::plane_curves`, the curves of the CLI's figure and of its
//! `NAME_crossing_curves.csv`) and their direction ticks, and `/api/meta` the axis labels
//! of the metadata table.
//!
//! Expected values: the library's curves, clipped to the box as every overlay is; at curve
//! points the stability report's rightmost root on the imaginary axis (|Re λ| ≤ 1e-6 1/s:
//! the report's roots are Newton-refined on D, an independent method from the crossing
//! formulas); across a tick the report's unstable count (argument principle) rising by
//! exactly 2 (one simple pair crossing to Re λ > 0, the tick's side).

use axum::body::Body;
use axum::http::{Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::Value;
use tower::ServiceExt;
use wobble::linear::{self, two_delays};
use wobble::ModelKind;
use wobble_explore::{router, AppState, Limits};

async fn get_json(uri: &str) -> Value {
    let resp = router(AppState::new(Limits::default()))
        .oneshot(Request::get(uri).body(Body::empty()).unwrap())
        .await
        .expect("infallible");
    assert_eq!(resp.status(), StatusCode::OK, "{uri}");
    let bytes = resp.into_body().collect().await.unwrap().to_bytes();
    serde_json::from_slice(&bytes).unwrap()
}

fn e1_with(tau_p: f64, tau_d: f64) -> wobble::Params {
    let mut p = wobble::cases::get("E.1").unwrap().params;
    p.set("tau_P", tau_p).unwrap();
    p.set("tau_D", tau_d).unwrap();
    p
}

/// Whether `q` is one of `pts` (to 1e-15 s: serde_json's parser may miss the last bit of the
/// shortest round-trip text the server writes).
fn on(pts: &[(f64, f64)], q: (f64, f64)) -> bool {
    pts.iter()
        .any(|p| (p.0 - q.0).abs() <= 1e-15 && (p.1 - q.1).abs() <= 1e-15)
}

fn points(o: &Value) -> Vec<Option<(f64, f64)>> {
    o["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|q| {
            q.as_array()
                .map(|xy| (xy[0].as_f64().unwrap(), xy[1].as_f64().unwrap()))
        })
        .collect()
}

#[tokio::test]
async fn the_delay_plane_carries_the_crossing_curves_and_ticks_towards_the_unstable_side() {
    let c = get_json("/api/chart?case=E.1&x=tau_P:0:0.6:11&y=tau_D:0:0.6:11").await;
    let ov = c["overlays"].as_array().unwrap();
    let curves: Vec<&Value> = ov.iter().filter(|o| o["kind"] == "crossing").collect();
    let ticks: Vec<&Value> = ov.iter().filter(|o| o["kind"] == "crossing_tick").collect();
    assert_eq!(ticks.len(), 1, "one overlay of ticks");
    assert_eq!(
        curves.len() + 1,
        ov.len(),
        "nothing else in the delay plane"
    );
    // the library's curves through the box, each its points in order (none leaves the box
    // [0, 0.6]² by more than the 2 % margin of every overlay)
    let lib = two_delays::plane_curves(&e1_with(0.294, 0.294), 0.6, 0.6).unwrap();
    let lib_pts: Vec<(f64, f64)> = lib
        .iter()
        .flat_map(|k| k.points.iter().map(|q| (q.tau_p, q.tau_d)))
        .collect();
    assert!(curves.len() >= 2, "{} curves", curves.len());
    let mut checked = 0;
    for o in &curves {
        assert_eq!(o["label"], "crossing curve (Gu–Niculescu–Chen)");
        let pts = points(o);
        for q in pts.iter().flatten() {
            assert!(on(&lib_pts, *q), "{q:?} is no point of plane_curves");
            assert!((-0.012..=0.612).contains(&q.0) && (-0.012..=0.612).contains(&q.1));
        }
        // a point of each curve checked by the stability report itself
        let flat: Vec<(f64, f64)> = pts.iter().flatten().copied().collect();
        let (tp, td) = flat[flat.len() / 2];
        if tp > 0.0 && td > 0.0 {
            let s = linear::stability(ModelKind::DelayedPd, &e1_with(tp, td)).unwrap();
            let re = s.rightmost_roots[0].re;
            assert!(re.abs() <= 1e-6, "({tp}, {td}): rightmost Re λ = {re}");
            checked += 1;
        }
    }
    assert!(checked >= 2, "{checked} curve points checked");
    // each tick starts on a curve and points to where its pair is unstable: stepping
    // ±1e-4 s along it changes the report's count by +2 (away from the axes, where a
    // delay 0 is the one-delay skater's other branch)
    let tick_pts = points(ticks[0]);
    let mut crossed = 0;
    for t in tick_pts.split(Option::is_none) {
        let [Some(a), Some(b)] = t else {
            panic!("a tick is two points: {t:?}");
        };
        assert!(on(&lib_pts, *a), "{a:?}: a tick starts on a curve");
        if a.0 < 0.01 || a.1 < 0.01 {
            continue;
        }
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let n = dx.hypot(dy);
        // 1.8 % of the square 0.6 s box (the CLI figure's tick)
        assert!((n - 0.018 * 0.6).abs() <= 1e-12, "{n}");
        let count = |s: f64| {
            linear::stability(
                ModelKind::DelayedPd,
                &e1_with(a.0 + s * dx / n, a.1 + s * dy / n),
            )
            .unwrap()
            .unstable_root_count
            .unwrap() as i64
        };
        assert_eq!(count(1e-4) - count(-1e-4), 2, "tick at {a:?} towards {b:?}");
        crossed += 1;
    }
    assert!(crossed >= 4, "only {crossed} ticks stepped across");
}

/// τ_D on the x axis: the same curves and ticks, mirrored.
#[tokio::test]
async fn the_swapped_delay_plane_mirrors_its_overlays() {
    let a = get_json("/api/chart?case=E.1&x=tau_P:0:0.5:5&y=tau_D:0:0.4:5").await;
    let b = get_json("/api/chart?case=E.1&x=tau_D:0:0.4:5&y=tau_P:0:0.5:5").await;
    let (oa, ob) = (
        a["overlays"].as_array().unwrap(),
        b["overlays"].as_array().unwrap(),
    );
    assert!(!oa.is_empty());
    assert_eq!(oa.len(), ob.len());
    for (x, y) in oa.iter().zip(ob) {
        assert_eq!(x["kind"], y["kind"]);
        let mirrored: Vec<Option<(f64, f64)>> = points(y)
            .into_iter()
            .map(|q| q.map(|(u, v)| (v, u)))
            .collect();
        assert_eq!(points(x), mirrored);
    }
}

/// The page's axis titles are the metadata table's labels (`τ_P (s)`, `M_max (N m)`), not
/// the raw keys.
#[tokio::test]
async fn meta_gives_each_parameter_its_axis_label() {
    let m = get_json("/api/meta").await;
    let label = |k: &str| {
        m["params"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["key"] == k)
            .unwrap()["label"]
            .clone()
    };
    assert_eq!(label("tau_P"), "τ_P (s)");
    assert_eq!(label("tau_D"), "τ_D (s)");
    assert_eq!(label("M_max"), "M_max (N m)");
    for p in m["params"].as_array().unwrap() {
        let info = wobble::params::param_info(p["key"].as_str().unwrap()).unwrap();
        assert_eq!(p["label"], info.label());
    }
}
