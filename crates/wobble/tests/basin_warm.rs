//! The warm start of safe-push maps (`PushOptions::warm_start`, wobble::basin module docs)
//! against the full search at every point, on a 40 × 40 map of the timing map of
//! docs/speed-wobble.md (E.1 at τ = 0.1 s over V × P, σ(0) up to 6 rad/s), whose 200 × 200
//! version is the speed target of issue 18.

use wobble::basin::{basin_map, BasinMap, BasinOptions, PushOptions, PushStatus};
use wobble::sweep::SweepAxis;
use wobble::{cases, ModelKind};

fn map(warm_start: bool, threads: Option<usize>) -> BasinMap {
    let mut p = cases::get("E.1").unwrap().params;
    p.set("tau", 0.1).unwrap();
    let mut spec = BasinOptions::new(
        ModelKind::DelayedPd,
        p,
        SweepAxis::new("V", 2.3, 3.3, 40).unwrap(),
        SweepAxis::new("P", 60.0, 120.0, 40).unwrap(),
    )
    .unwrap();
    spec.push = PushOptions::default()
        .max_push(Some(6.0))
        .warm_start(warm_start);
    spec.threads = threads;
    basin_map(&spec, &|_, _| {}).unwrap()
}

/// Every bracket (safe, fall, its fall time, status, survivor above) equal to the full
/// search's at all but a few points, with far fewer simulations; the same map for 1 and
/// 2 threads.
#[test]
fn warm_start_finds_the_full_searchs_brackets() {
    let full = map(false, None);
    let warm = map(true, Some(2));
    let bracketed = full
        .cells
        .iter()
        .filter(|c| c.push.status == PushStatus::Bracketed)
        .count();
    // most of this map is stable and bracketed (docs/speed-wobble.md: 39 938 of 40 000)
    assert!(bracketed > 1500, "{bracketed} bracketed points");
    let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
    let mut differ = Vec::new();
    for (k, (f, w)) in full.cells.iter().zip(&warm.cells).enumerate() {
        assert_eq!(f.verdict, w.verdict);
        assert_eq!(f.abscissa.to_bits(), w.abscissa.to_bits());
        let equal = f.push.status == w.push.status
            && same(f.push.safe, w.push.safe)
            && same(f.push.fall, w.push.fall)
            && same(f.push.fall_time, w.push.fall_time)
            && f.push.survivor_above == w.push.survivor_above;
        if !equal {
            differ.push((k, f.push, w.push));
        }
    }
    // The documented tolerance (docs/performance.md): the brackets may differ only where
    // survival is not monotone in the push; at most 0.5 % of the bracketed points (measured
    // here: none, and none of 2 500 on the 50 × 50 map).
    assert!(
        differ.len() * 200 <= bracketed,
        "{} of {bracketed} points differ: {:?}",
        differ.len(),
        &differ[..differ.len().min(5)]
    );
    let (sf, sw) = (full.simulations(), warm.simulations());
    eprintln!(
        "warm start {sw} simulations, full search {sf}; {} points differ",
        differ.len()
    );
    // measured: 7 717 against 19 152 (40 %), no point different; the saved runs are the
    // long survivors below the threshold
    assert!(
        sw * 2 <= sf,
        "warm start {sw} simulations, full search {sf}: expected at most 50 %"
    );
    // one thread: the same cells, bit for bit
    let one = map(true, Some(1));
    assert_eq!(
        serde_json::to_string(&one.cells).unwrap(),
        serde_json::to_string(&warm.cells).unwrap()
    );
}
