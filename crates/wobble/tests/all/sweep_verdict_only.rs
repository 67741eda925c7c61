//! The sweep without the spectral abscissa (the default, `SweepOptions::abscissa(false)`,
//! `classify_quasi_count`) against the full method (certified rightmost root): the same
//! verdict and the same root count at every point of the thesis's delayed charts.

use wobble::linear::Verdict;
use wobble::sweep::*;
use wobble::{cases, ModelKind};

/// Count the points whose verdict or count differ, and how many of each verdict were seen.
fn compare(full: &SweepGrid, fast: &SweepGrid) -> (usize, Vec<(&'static str, usize)>) {
    assert_eq!(full.cells.len(), fast.cells.len());
    let differ = full
        .cells
        .iter()
        .zip(&fast.cells)
        .filter(|(a, b)| a.verdict != b.verdict || a.unstable != b.unstable)
        .count();
    for (a, b) in full.cells.iter().zip(&fast.cells) {
        if a.verdict != Some(Verdict::EssentiallyUnstable) && b.verdict.is_some() {
            assert!(
                b.abscissa.is_nan(),
                "abscissa computed although not asked for"
            );
        }
    }
    (differ, full.verdict_counts())
}

fn both(model: ModelKind, case: &str, x: &str, y: &str) -> (SweepGrid, SweepGrid) {
    let spec = SweepOptions::new(
        model,
        cases::get(case).unwrap().params,
        SweepAxis::parse(x).unwrap(),
        SweepAxis::parse(y).unwrap(),
    )
    .unwrap();
    // the default is the verdict-only sweep (issue 18: the abscissa only where asked for)
    assert!(!spec.abscissa);
    let full = sweep(&spec.clone().abscissa(true), &|_, _| {}).unwrap();
    let fast = sweep(&spec, &|_, _| {}).unwrap();
    (full, fast)
}

/// The E.1 chart of the issue (P ∈ [0, 100], D ∈ [0, 40]) and the wider box of the
/// thesis's table 3.2 charts (negative gains and |d̃| ≥ 1 included), 120 × 120 each:
/// every verdict kind occurs, and none differs from the full method.
#[test]
fn same_verdicts_as_the_rightmost_root_on_the_delayed_charts() {
    for (case, x, y) in [
        ("E.1", "P:0:100:120", "D:0:40:120"),
        ("table-3.2", "P:-200:800:120", "D:-100:300:120"),
    ] {
        let (full, fast) = both(ModelKind::DelayedPd, case, x, y);
        let (differ, counts) = compare(&full, &fast);
        assert_eq!(differ, 0, "{case}: {differ} points differ; {counts:?}");
        // the comparison must have covered both unstable kinds
        let n = |name: &str| counts.iter().find(|c| c.0 == name).unwrap().1;
        assert!(n("asymptotically-stable") > 0, "{case}: {counts:?}");
        assert!(n("statically-unstable") > 0, "{case}: {counts:?}");
        assert!(n("dynamically-unstable") > 0, "{case}: {counts:?}");
    }
}

/// The dimensionless charts (figs. 3.7–3.9: p̃ ∈ [−8, 12], d̃ ∈ [−1.6, 1.6]) at several
/// r and τ̃, point by point.
#[test]
fn same_verdicts_on_dimensionless_grids() {
    let n = 90;
    let mut kinds = [0usize; 3];
    for &(r, tt) in &[(2.0, 1.0), (0.5, 0.3), (4.0, 2.5), (-1.5, 1.0)] {
        for j in 0..n {
            let dt = -1.6 + 3.2 * j as f64 / (n - 1) as f64;
            let mut warm = None;
            for i in 0..n {
                let pt = -8.0 + 20.0 * i as f64 / (n - 1) as f64;
                let (full, root) = evaluate_dimensionless(pt, dt, r, tt, warm).unwrap();
                warm = root;
                let (c, b, k, g) = dimensionless_coefficients(pt, dt, r);
                let fast = classify_quasi_count(c, b, k, g, tt).unwrap();
                assert_eq!(
                    (full.verdict, full.unstable),
                    (fast.verdict, fast.unstable),
                    "r = {r}, τ̃ = {tt}, p̃ = {pt}, d̃ = {dt}"
                );
                match fast.verdict {
                    Some(Verdict::AsymptoticallyStable) => kinds[0] += 1,
                    // static with D(0) = p̃ − 1 > 0: decided on the real half-line
                    Some(Verdict::StaticallyUnstable) if pt > 1.0 => kinds[1] += 1,
                    Some(Verdict::DynamicallyUnstable) => kinds[2] += 1,
                    _ => {}
                }
            }
        }
    }
    eprintln!("stable, static with D(0) > 0, dynamic: {kinds:?}");
    assert!(kinds.iter().all(|&k| k > 0), "{kinds:?}");
}
