//! The fast path of safe-push maps — the warm start (`PushOptions::warm_start`) and the
//! early stop of survived runs (`PushOptions::capture`, wobble::basin module docs) — against
//! the full search with every survivor run to the horizon (`warm_start = false`,
//! `capture = 0`), on a 40 × 40 map of the timing map of docs/speed-wobble.md (E.1 at
//! τ = 0.1 s over V × P, σ(0) up to 6 rad/s), whose 200 × 200 version is the speed target of
//! issue 18.

use wobble::basin::{
    basin_map, push_run, BasinMap, BasinOptions, PushOptions, PushOutcome, PushStatus,
};
use wobble::sweep::SweepAxis;
use wobble::{cases, ModelKind};

fn spec(push: PushOptions, threads: Option<usize>) -> BasinOptions {
    let mut p = cases::get("E.1").unwrap().params;
    p.set("tau", 0.1).unwrap();
    let mut spec = BasinOptions::new(
        ModelKind::DelayedPd,
        p,
        SweepAxis::new("V", 2.3, 3.3, 40).unwrap(),
        SweepAxis::new("P", 60.0, 120.0, 40).unwrap(),
    )
    .unwrap();
    spec.push = push.max_push(Some(6.0));
    spec.threads = threads;
    spec
}

fn map(push: PushOptions, threads: Option<usize>) -> BasinMap {
    basin_map(&spec(push, threads), &|_, _| {}).unwrap()
}

/// Every bracket (safe, fall, status, survivor above; the fall time within the
/// integrator's error) equal to the full search's at all but a documented few points, with
/// far fewer simulations and, in the survived runs, far fewer steps; the same map for 1
/// and 2 threads.
#[test]
fn fast_path_finds_the_full_searchs_brackets() {
    let full = map(PushOptions::default().warm_start(false).capture(0.0), None);
    let fast = map(PushOptions::default(), Some(2));
    let bracketed = full
        .cells
        .iter()
        .filter(|c| c.push.status == PushStatus::Bracketed)
        .count();
    // most of this map is stable and bracketed (docs/speed-wobble.md: 39 938 of 40 000)
    assert!(bracketed > 1500, "{bracketed} bracketed points");
    let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
    // The fall time of the same push differs between one run to the horizon and the chunks
    // of the early stop by the integrator's error (rtol 1e-5; measured ≤ 1e-4 s on the
    // maps of docs/performance.md), not more.
    let close = |a: f64, b: f64| same(a, b) || (a - b).abs() <= 1e-3 * a.abs();
    let mut differ = Vec::new();
    for (k, (f, w)) in full.cells.iter().zip(&fast.cells).enumerate() {
        assert_eq!(f.verdict, w.verdict);
        assert_eq!(f.abscissa.to_bits(), w.abscissa.to_bits());
        let equal = f.push.status == w.push.status
            && same(f.push.safe, w.push.safe)
            && same(f.push.fall, w.push.fall)
            && close(f.push.fall_time, w.push.fall_time)
            && f.push.survivor_above == w.push.survivor_above;
        if !equal {
            differ.push((k, f.push, w.push));
        }
    }
    // The documented tolerance (docs/performance.md): the brackets may differ only where
    // survival is not monotone in the push; at most 0.5 % of the bracketed points (measured
    // here: none; none of 2 500 on the 50 × 50 map either).
    assert!(
        differ.len() * 200 <= bracketed,
        "{} of {bracketed} points differ: {:?}",
        differ.len(),
        &differ[..differ.len().min(5)]
    );
    let (sf, sw) = (full.simulations(), fast.simulations());
    eprintln!(
        "fast path {sw} simulations, full search {sf}; {} points differ",
        differ.len()
    );
    // measured: 7 558 against 19 152 (39 %); the saved runs are the long survivors below
    // the threshold
    assert!(
        sw * 2 <= sf,
        "fast path {sw} simulations, full search {sf}: expected at most 50 %"
    );
    // The steps of the expensive runs, the survivor `safe` just below each threshold, at
    // every 4th bracketed point: with the early stop against the run to the horizon.
    let (sp, to_horizon) = (
        spec(PushOptions::default(), None),
        spec(PushOptions::default().capture(0.0), None),
    );
    let (mut steps_fast, mut steps_full, mut t_fast, mut runs) = (0, 0, 0.0, 0);
    for (k, c) in fast.cells.iter().enumerate().step_by(4) {
        if c.push.status != PushStatus::Bracketed {
            continue;
        }
        let p = sp.params_at(k % 40, k / 40).unwrap();
        let a = push_run(ModelKind::DelayedPd, &p, &sp.push, c.push.safe).unwrap();
        let b = push_run(ModelKind::DelayedPd, &p, &to_horizon.push, c.push.safe).unwrap();
        assert!(
            matches!(a.outcome, PushOutcome::Survived { .. }),
            "{k}: {a:?}"
        );
        assert!(
            matches!(b.outcome, PushOutcome::Survived { .. }),
            "{k}: {b:?}"
        );
        // capture 0: every survivor runs to the horizon
        assert_eq!(b.t, 20.0, "{k}: {b:?}");
        // (near the stability edge, where Re λ₁ → 0, the window of the early stop grows and a
        // survivor may still run to the horizon)
        (steps_fast, steps_full, t_fast, runs) = (
            steps_fast + a.steps,
            steps_full + b.steps,
            t_fast + a.t,
            runs + 1,
        );
    }
    eprintln!(
        "{runs} survivors: {:.1} steps to {:.2} s a run with the early stop, {:.1} to 20 s",
        steps_fast as f64 / runs as f64,
        t_fast / runs as f64,
        steps_full as f64 / runs as f64
    );
    // measured: 25 % of the steps (83.9 against 339.2 a run, 2.63 s of 20)
    assert!(runs > 300, "{runs} survivors");
    assert!(
        steps_fast * 10 <= steps_full * 4,
        "early stop {steps_fast} steps, to the horizon {steps_full}: expected at most 40 %"
    );
    // one thread: the same cells, bit for bit
    let one = map(PushOptions::default(), Some(1));
    assert_eq!(
        serde_json::to_string(&one.cells).unwrap(),
        serde_json::to_string(&fast.cells).unwrap()
    );
}
