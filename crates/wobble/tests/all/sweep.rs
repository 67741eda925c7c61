//! The sweep engine: chart cells against the closed-form boundaries, against the full
//! stability analysis, warm against cold starts, determinism across thread counts, and
//! every bad input.
#![allow(non_snake_case)]

use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use wobble::linear::critical::{hopf_curve, s_t_c_at};
use wobble::linear::{self, Verdict};
use wobble::sweep::*;
use wobble::{cases, Groups, ModelKind, Params};

fn table_3_2() -> Params {
    cases::get("table-3.2").unwrap().params
}

fn run(model: ModelKind, base: Params, x: &str, y: &str) -> SweepGrid {
    let spec = SweepOptions::new(
        model,
        base,
        SweepAxis::parse(x).unwrap(),
        SweepAxis::parse(y).unwrap(),
    )
    .unwrap()
    // the abscissa too: the tests below compare it with `evaluate` and the references
    .abscissa(true);
    sweep(&spec, &|_, _| {}).unwrap()
}

/// Every cell whose 3 × 3 neighbourhood of nodes lies on one side of the formula's
/// boundary (the formula gives the same answer at all nine) must have that answer.
/// Returns (cells checked, cells skipped as within one cell of the boundary).
fn check_against_formula(grid: &SweepGrid, formula: impl Fn(f64, f64) -> bool) -> (usize, usize) {
    let (nx, ny) = (grid.nx(), grid.ny());
    let (xs, ys) = (grid.spec.x.values(), grid.spec.y.values());
    let f: Vec<bool> = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| formula(xs[i], ys[j]))
        .collect();
    let (mut checked, mut skipped) = (0, 0);
    for j in 0..ny {
        for i in 0..nx {
            let me = f[j * nx + i];
            let uniform = (j.saturating_sub(1)..=(j + 1).min(ny - 1)).all(|jj| {
                (i.saturating_sub(1)..=(i + 1).min(nx - 1)).all(|ii| f[jj * nx + ii] == me)
            });
            if !uniform {
                skipped += 1;
                continue;
            }
            checked += 1;
            assert_eq!(
                grid.cell(i, j).is_stable(),
                me,
                "cell ({i}, {j}) at {} = {}, {} = {}: sweep {:?}, formula says stable = {me}",
                grid.spec.x.key,
                xs[i],
                grid.spec.y.key,
                ys[j],
                grid.cell(i, j)
            );
        }
    }
    (checked, skipped)
}

/// Fig. 2.4: the self-balancing board is (marginally) stable iff a V > 0 and
/// s_t > s_t,c(V) (2.1.46); the sweep of the s_t–V plane agrees cell by cell.
#[test]
fn fig_2_4_cells_match_2_1_46() {
    let base = Params::default();
    let grid = run(
        ModelKind::SelfBalancing,
        base,
        "V:0.02:2.5:120",
        "s_t:0:800:100",
    );
    let (checked, skipped) =
        check_against_formula(&grid, |v, s_t| base.a * v > 0.0 && s_t > s_t_c_at(&base, v));
    assert!(checked > 10_000 && skipped < 600, "{checked} {skipped}");
    // the zero root is always there: stable cells are marginally stable
    assert!(grid
        .cells
        .iter()
        .filter(|c| c.is_stable())
        .all(|c| c.verdict == Some(Verdict::MarginallyStable)));
}

/// (3.3.13a–c) at the parameters of p with (a, D) replaced.
fn pd_signs(p: &Params, a: f64, D: f64) -> [f64; 3] {
    let (m, h, l, tk, s_t, V, P, g) = (p.m, p.h, p.l, p.tan_kappa(), p.s_t, p.V, p.P, p.g);
    [
        a * P * m * h * V * tk + D * (m * h * V * V * tk + l * s_t),
        a * D * V * tk + h * l * s_t,
        l * s_t * (P - m * g * h) + h * m * P * V * V * tk,
    ]
}

/// Figs. 3.3–3.4: in the a–D plane the PD skater is stable iff the three expressions
/// (3.3.13) have the same sign, for P below and above P_c.
#[test]
fn pd_a_d_plane_matches_3_3_13() {
    for P in [20.0, 200.0] {
        let mut base = table_3_2();
        base.P = P;
        base.V = 2.0;
        let grid = run(ModelKind::Pd, base, "a:-0.39:0.39:121", "D:-100:100:101");
        let (checked, skipped) = check_against_formula(&grid, |a, D| {
            let s = pd_signs(&base, a, D);
            s.iter().all(|x| *x > 0.0) || s.iter().all(|x| *x < 0.0)
        });
        assert!(
            checked > 10_000,
            "P = {P}: {checked} checked, {skipped} skipped"
        );
        assert!(grid.cells.iter().any(|c| c.is_stable()), "P = {P}");
    }
}

/// Distance, in cells, from a node to a set of polylines in the (x, y) plane.
fn cell_distance(grid: &SweepGrid, x: f64, y: f64, curves: &[Vec<(f64, f64)>]) -> f64 {
    let (dx, dy) = (grid.spec.x.step(), grid.spec.y.step());
    let mut best = f64::INFINITY;
    for c in curves {
        for w in c.windows(2) {
            let (ax, ay) = ((w[0].0 - x) / dx, (w[0].1 - y) / dy);
            let (bx, by) = ((w[1].0 - x) / dx, (w[1].1 - y) / dy);
            if !(ax.is_finite() && ay.is_finite() && bx.is_finite() && by.is_finite()) {
                continue;
            }
            let (ex, ey) = (bx - ax, by - ay);
            let l2 = ex * ex + ey * ey;
            let t = if l2 > 0.0 {
                (-(ax * ex + ay * ey) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (px, py) = (ax + t * ex, ay + t * ey);
            best = best.min((px * px + py * py).sqrt());
        }
    }
    best
}

/// The segments of `curves` with an end inside the chart (widened by two cells).
fn clip(grid: &SweepGrid, curves: Vec<Vec<(f64, f64)>>) -> Vec<Vec<(f64, f64)>> {
    let (x, y) = (&grid.spec.x, &grid.spec.y);
    let inside = |p: &(f64, f64)| {
        p.0 >= x.min - 2.0 * x.step()
            && p.0 <= x.max + 2.0 * x.step()
            && p.1 >= y.min - 2.0 * y.step()
            && p.1 <= y.max + 2.0 * y.step()
    };
    let mut out = Vec::new();
    for c in curves {
        if c.len() == 2 {
            out.push(c); // straight lines
            continue;
        }
        for w in c.windows(2) {
            if inside(&w[0]) || inside(&w[1]) {
                out.push(w.to_vec());
            }
        }
    }
    out
}

/// Every D-curve of the delayed skater in the P–D plane: the saddle-node line P = P_SN,
/// the Hopf curves (3.4.24) for ω̃ up to `w_max` (all k-branches) and the lines |d̃| = 1.
fn d_curves(p: &Params, w_max: f64) -> Vec<Vec<(f64, f64)>> {
    let g = Groups::new(p);
    let r = g.r.unwrap();
    let (psn, _) = gains_to_dimensional(p, 1.0, 0.0);
    let (_, d1) = gains_to_dimensional(p, 0.0, 1.0);
    let big = 1e7;
    let mut curves = vec![
        vec![(psn, -big), (psn, big)],
        vec![(-big, d1), (big, d1)],
        vec![(-big, -d1), (big, -d1)],
    ];
    let n = 200_000;
    let hopf: Vec<(f64, f64)> = (1..=n)
        .map(|k| {
            let w = w_max * k as f64 / n as f64;
            let (pt, dt) = hopf_curve(r, g.tau_tilde, w);
            gains_to_dimensional(p, pt, dt)
        })
        .collect();
    curves.push(hopf);
    curves
}

/// The delayed P–D plane: (1) cells that are not within 1.5 cells of any D-curve have the
/// number of unstable roots that the full analysis (`linear::stability`, argument
/// principle plus pseudospectral roots) finds at that point; (2) wherever the count changes
/// between neighbouring cells, a D-curve passes within 1.5 cells; (3) every stretch of a
/// D-curve crossing the chart separates cells of different counts somewhere.
#[test]
fn delayed_p_d_plane_changes_only_on_d_curves() {
    for V in [0.5, 1.0, 2.0] {
        let mut base = table_3_2();
        base.V = V;
        let grid = run(ModelKind::DelayedPd, base, "P:0:800:81", "D:-100:300:81");
        let curves = clip(&grid, d_curves(&base, 400.0));
        let (xs, ys) = (grid.spec.x.values(), grid.spec.y.values());
        let key = |c: &Cell| (c.verdict.map(|v| v.is_stable()), c.unstable);
        let mut compared = 0;
        for j in 0..grid.ny() {
            for i in 0..grid.nx() {
                let c = grid.cell(i, j);
                // (2) changes happen next to a D-curve
                for (ii, jj) in [(i + 1, j), (i, j + 1)] {
                    if ii < grid.nx() && jj < grid.ny() && key(grid.cell(ii, jj)) != key(c) {
                        let (mx, my) = (0.5 * (xs[i] + xs[ii]), 0.5 * (ys[j] + ys[jj]));
                        let d = cell_distance(&grid, mx, my, &curves);
                        assert!(
                            d < 1.5,
                            "V = {V}: count changes between ({i},{j}) and ({ii},{jj}) \
                             ({c:?} vs {:?}) {d:.2} cells away from every D-curve",
                            grid.cell(ii, jj)
                        );
                    }
                }
                // (1) away from the curves: the full analysis at every 4th cell
                if i % 4 == 0 && j % 4 == 0 && cell_distance(&grid, xs[i], ys[j], &curves) >= 1.5 {
                    let p = grid.spec.params_at(i, j).unwrap();
                    // the report without the delay margins, which this test does not read
                    let s = linear::local_stability(ModelKind::DelayedPd, &p).unwrap();
                    assert_eq!(s.verdict.is_stable(), c.is_stable(), "V = {V}, ({i},{j})");
                    if s.verdict != Verdict::EssentiallyUnstable {
                        assert_eq!(
                            s.unstable_root_count.map(|n| n as u32),
                            c.unstable,
                            "V = {V}, ({i},{j})"
                        );
                    }
                    compared += 1;
                }
            }
        }
        assert!(compared > 200, "{compared}");
        // (3) the saddle-node line: P_SN lies inside the chart, and along it the stability
        // of neighbouring cells differs in the rows where the Hopf curve is to its right.
        let (psn, _) = gains_to_dimensional(&base, 1.0, 0.0);
        let i = ((psn - grid.spec.x.min) / grid.spec.x.step()).floor() as usize;
        let flips = (0..grid.ny())
            .filter(|&j| key(grid.cell(i, j)) != key(grid.cell(i + 1, j)))
            .count();
        assert!(flips > 0, "V = {V}: nothing changes across P_SN = {psn}");
        assert!(grid.cells.iter().any(|c| c.is_stable()), "V = {V}");
    }
}

/// Sweep cells agree with `linear::stability` at random parameter points of every model.
#[test]
fn cells_agree_with_the_full_analysis() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for model in [
        ModelKind::SelfBalancing,
        ModelKind::ConstantSpeed,
        ModelKind::Pd,
        ModelKind::DelayedPd,
    ] {
        let mut agree = 0;
        for _ in 0..300 {
            let mut p = table_3_2();
            p.V = rng.gen_range(-3.0..4.0);
            p.a = rng.gen_range(-0.35..0.35);
            p.s_t = rng.gen_range(5.0..700.0);
            p.P = rng.gen_range(-100.0..800.0);
            p.D = rng.gen_range(-100.0..300.0);
            p.tau = rng.gen_range(0.01..0.6);
            p.validate().unwrap();
            let Ok(s) = linear::stability(model, &p) else {
                continue;
            };
            let (c, _) = evaluate(model, &p, None).unwrap();
            assert_eq!(c.verdict, Some(s.verdict), "{model:?} at {p:?}");
            let a = s.rightmost_roots.first().map_or(f64::NAN, |z| z.re);
            if s.verdict != Verdict::EssentiallyUnstable {
                assert!(
                    (c.abscissa - a).abs() <= 1e-6 * (1.0 + a.abs()),
                    "{model:?}: abscissa {} vs {a}",
                    c.abscissa
                );
            }
            agree += 1;
        }
        assert!(agree > 250, "{model:?}: {agree}");
    }
}

/// Warm starts from the previous point of a row give the same abscissa and count as cold
/// starts.
#[test]
fn warm_starts_agree_with_cold_starts() {
    let base = table_3_2();
    let grid = run(ModelKind::DelayedPd, base, "P:0:800:200", "D:-100:300:40");
    let mut checked = 0;
    for j in 0..grid.ny() {
        for i in 0..grid.nx() {
            let p = grid.spec.params_at(i, j).unwrap();
            let (cold, _) = evaluate(ModelKind::DelayedPd, &p, None).unwrap();
            let warm = grid.cell(i, j);
            assert_eq!(cold.verdict, warm.verdict, "({i},{j})");
            assert_eq!(cold.unstable, warm.unstable, "({i},{j})");
            assert!(
                (cold.abscissa - warm.abscissa).abs() <= 1e-7 * (1.0 + cold.abscissa.abs()),
                "({i},{j}): cold {} warm {}",
                cold.abscissa,
                warm.abscissa
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 8000);
    // a deliberately bad warm start changes nothing either
    let p = grid.spec.params_at(100, 20).unwrap();
    let (a, _) = evaluate(ModelKind::DelayedPd, &p, None).unwrap();
    let (b, _) = evaluate(ModelKind::DelayedPd, &p, Some(Complex64::new(50.0, 300.0))).unwrap();
    assert_eq!(a.verdict, b.verdict);
    assert!((a.abscissa - b.abscissa).abs() <= 1e-7 * (1.0 + a.abscissa.abs()));
}

fn bits(g: &SweepGrid) -> Vec<(Option<Verdict>, u64, Option<u32>)> {
    g.cells
        .iter()
        .map(|c| (c.verdict, c.abscissa.to_bits(), c.unstable))
        .collect()
}

/// The same bits with one thread and with two.
#[test]
fn deterministic_across_thread_counts() {
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        table_3_2(),
        SweepAxis::parse("P:0:800:150").unwrap(),
        SweepAxis::parse("D:-100:300:120").unwrap(),
    )
    .unwrap()
    // with the abscissa: its warm starts along a row are what could depend on threads
    .abscissa(true);
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let one = pool(1).install(|| sweep(&spec, &|_, _| {}).unwrap());
    let two = pool(2).install(|| sweep(&spec, &|_, _| {}).unwrap());
    let again = pool(2).install(|| sweep(&spec, &|_, _| {}).unwrap());
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(bits(&two), bits(&again));
}

/// The progress callback ends at the total.
#[test]
fn progress_reaches_the_total() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let last = AtomicUsize::new(0);
    let calls = AtomicUsize::new(0);
    let spec = SweepOptions::new(
        ModelKind::Pd,
        table_3_2(),
        SweepAxis::parse("P:0:800:30").unwrap(),
        SweepAxis::parse("D:-100:300:20").unwrap(),
    )
    .unwrap();
    sweep(&spec, &|done, total| {
        assert_eq!(total, 600);
        last.fetch_max(done, Ordering::Relaxed);
        calls.fetch_add(1, Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(last.load(Ordering::Relaxed), 600);
    assert_eq!(calls.load(Ordering::Relaxed), 20);
}

fn err(r: Result<SweepAxis, wobble::grid::AxisError>) -> String {
    r.unwrap_err().to_string()
}

#[test]
fn bad_ranges_are_clear_errors() {
    let e = err(SweepAxis::parse("P:800:0:10"));
    assert!(e.contains("min must be smaller than max"), "{e}");
    let e = err(SweepAxis::parse("P:1:1:10"));
    assert!(e.contains("min must be smaller"), "{e}");
    let e = err(SweepAxis::parse("P:0:800:0"));
    assert!(e.contains("0 points"), "{e}");
    let e = err(SweepAxis::parse("Q:0:800:10"));
    assert!(
        e.contains("unknown parameter `Q`") && e.contains("s_t") && e.contains("tau"),
        "{e}"
    );
    let e = err(SweepAxis::parse("P:0:inf:10"));
    assert!(e.contains("finite"), "{e}");
    let e = err(SweepAxis::parse("P:nan:1:10"));
    assert!(e.contains("finite"), "{e}");
    // found by fuzzing (fuzz/corpus/sweep_axis/seed_huge_range): a range wider than a
    // double gave infinite grid values and step; bounds are now held to the parameters'
    // largest magnitude, 1e9 (issue 12)
    let e = err(SweepAxis::parse("V:-1e308:1e308:3"));
    assert!(e.contains("both bounds must lie within ±1e9"), "{e}");
    let a = SweepAxis::parse("V:-1e9:1e9:3").unwrap();
    assert_eq!(a.values(), [-1e9, 0.0, 1e9]);
    let e = err(SweepAxis::parse("P:0:800"));
    assert!(e.contains("KEY:MIN:MAX:POINTS"), "{e}");
    let e = err(SweepAxis::parse("P:0:x:10"));
    assert!(e.contains("`x` is not a number"), "{e}");
    let e = err(SweepAxis::parse("P:0:1:-3"));
    assert!(e.contains("not a whole number"), "{e}");
    let x = SweepAxis::parse("P:0:1:3").unwrap();
    let e = SweepOptions::new(ModelKind::Pd, Params::default(), x.clone(), x)
        .unwrap_err()
        .to_string();
    assert!(e.contains("both axes sweep `P`"), "{e}");
}

/// Issue 12: an axis of one point (`P:0:100:1`) was the value at P = 0 painted over the
/// whole 0–100 width; an axis beyond the parameters' range (±1e9) made no sense; an axis
/// over a parameter the model does not contain, or over an initial condition, drew a flat
/// chart. Each is refused, naming the key and what is allowed.
#[test]
fn axes_that_cannot_make_a_chart_are_refused() {
    let e = err(SweepAxis::parse("P:0:100:1"));
    assert!(
        e.contains("1 points") && e.contains("at least 2") && e.contains("--set P="),
        "{e}"
    );
    let e = err(SweepAxis::parse("V:0:1e300:10"));
    assert!(e.contains("±1e9") && e.contains("max = 1e300"), "{e}");
    let d = SweepAxis::parse("D:0:40:3").unwrap();
    let unused = |model, x: &str| {
        SweepOptions::new(
            model,
            Params::default(),
            SweepAxis::parse(x).unwrap(),
            d.clone(),
        )
        .unwrap_err()
        .to_string()
    };
    let e = unused(ModelKind::DelayedPd, "initial.sigma:0:1:3");
    assert!(e.contains("initial condition") && e.contains("flat"), "{e}");
    // the self-balancing board has no gains at all: D on the other axis is refused too
    let e = SweepOptions::new(
        ModelKind::SelfBalancing,
        Params::default(),
        SweepAxis::parse("V:0:4:3").unwrap(),
        d.clone(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("self-balancing model has no D"), "{e}");
    let e = unused(ModelKind::Pd, "tau:0:1:3");
    assert!(e.contains("pd model has no tau"), "{e}");
    // what the model does use is accepted
    SweepOptions::new(
        ModelKind::Pd,
        Params::default(),
        SweepAxis::parse("P:0:100:3").unwrap(),
        d,
    )
    .unwrap();
}

#[test]
fn a_grid_too_large_is_refused_before_allocating() {
    let spec = SweepOptions::new(
        ModelKind::Pd,
        Params::default(),
        // the most points an axis may have (MAX_AXIS_POINTS) on both
        SweepAxis::parse("P:0:800:1000000").unwrap(),
        SweepAxis::parse("D:-100:300:1000000").unwrap(),
    )
    .unwrap();
    let e = sweep(&spec, &|_, _| panic!("must not start")).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, SweepError::TooLarge { .. }));
    // 10¹² cells of 24 bytes
    assert!(
        msg.contains("1000000 × 1000000") && msg.contains("21.8 TiB"),
        "{msg}"
    );
    // a small limit refuses a small grid too
    let spec = SweepOptions::new(
        ModelKind::Pd,
        Params::default(),
        SweepAxis::parse("P:0:800:100").unwrap(),
        SweepAxis::parse("D:-100:300:100").unwrap(),
    )
    .unwrap()
    .max_bytes(1000);
    assert!(sweep(&spec, &|_, _| {})
        .unwrap_err()
        .to_string()
        .contains("234.4 KiB"));
}

#[test]
fn invalid_points_are_named_not_panics() {
    // s_t < 0 at the first rows
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        Params::default(),
        SweepAxis::parse("P:0:800:10").unwrap(),
        SweepAxis::parse("s_t:-10:100:12").unwrap(),
    )
    .unwrap();
    let e = sweep(&spec, &|_, _| {}).unwrap_err().to_string();
    assert!(
        e.contains("(i = 0, j = 0)") && e.contains("s_t = -10") && e.contains("≥ 0"),
        "{e}"
    );
    // s_t = 0 is a valid parameter but the controlled models need a spring
    let spec = SweepOptions::new(
        ModelKind::Pd,
        Params::default(),
        SweepAxis::parse("P:0:800:10").unwrap(),
        SweepAxis::parse("s_t:0:100:11").unwrap(),
    )
    .unwrap();
    let e = sweep(&spec, &|_, _| {}).unwrap_err().to_string();
    assert!(
        e.contains("(i = 0, j = 0)") && e.contains("need s_t > 0"),
        "{e}"
    );
    // |a| > l in the last column only: the first bad point in row-major order is named
    let spec = SweepOptions::new(
        ModelKind::Pd,
        Params::default(),
        SweepAxis::parse("a:0:0.5:11").unwrap(),
        SweepAxis::parse("D:0:100:50").unwrap(),
    )
    .unwrap();
    let e = sweep(&spec, &|_, _| {}).unwrap_err().to_string();
    assert!(e.contains("(i = 8, j = 0)") && e.contains("a = 0.4"), "{e}");
}

/// (3.4.28) against root counting in the (r, τ̃) plane: they agree for r ≥ 1 and r ≤ −1
/// away from the boundary, and root counting finds stable gains for some 0 < r < 1 where
/// (3.4.28) fails (docs/ERRATA.md).
#[test]
fn existence_condition_against_root_counting() {
    use wobble::linear::critical::existence_margin;
    for &r in &[1.2, 1.5, 2.0, 4.0, -1.5, -2.5, -4.0] {
        for k in 1..30 {
            let tt = 0.1 * k as f64;
            let m = existence_margin(r, tt);
            if m.abs() < 0.15 {
                continue;
            }
            let found = stable_gains_exist(r, tt, 30).is_some();
            assert_eq!(found, m > 0.0, "r = {r}, τ̃ = {tt}, margin {m}");
        }
    }
    assert!(existence_margin(0.8, 0.5) < 0.0);
    assert!(stable_gains_exist(0.8, 0.5, 30).is_some());
}

/// Points next to the saddle-node line where the count-bracketed Newton of `rightmost_root`
/// gives up are still decided (pseudospectral fallback), and a dense sweep of the stable
/// D-shaped domain has no undecided cell.
#[test]
fn no_undecided_cells_next_to_the_saddle_node_line() {
    let mut p = table_3_2();
    p.V = 2.0;
    for (P, D) in [
        (45.762634264378114, 13.465442006272559),
        (46.20084624402341, 14.378996402141981),
    ] {
        p.P = P;
        p.D = D;
        let (c, _) = evaluate(ModelKind::DelayedPd, &p, None).unwrap();
        assert_eq!(
            c.verdict,
            Some(Verdict::AsymptoticallyStable),
            "P = {P}, D = {D}"
        );
        // `linear::stability` fails here too (it calls `rightmost_root`): compare with the
        // pseudospectral roots directly
        let d = linear::delayed_quasi_polynomial(&p).unwrap();
        let mut ps = wobble_spectrum::Pseudospectral::new(Default::default()).unwrap();
        let a = ps.spectrum_quasi(&d).unwrap().roots[0].value.re;
        assert!(
            (c.abscissa - a).abs() < 1e-8 * (1.0 + a.abs()),
            "{} vs {a}",
            c.abscissa
        );
    }
    let g = run(ModelKind::DelayedPd, p, "P:44:57:300", "D:10:27:300");
    let undecided = g.cells.iter().filter(|c| c.verdict.is_none()).count();
    assert_eq!(undecided, 0);
}

/// Issue 26: an axis of 2⁶³ points (numpy's uint64 from Python) fitted a usize, and the
/// grid's point count overflowed (a panic, InternalError in Python); every axis now has
/// at most MAX_AXIS_POINTS, so nx · ny always fits.
#[test]
fn an_axis_has_at_most_max_axis_points() {
    for n in [1usize << 63, usize::MAX, MAX_AXIS_POINTS + 1] {
        let e = SweepAxis::new("P", 0.0, 1.0, n).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("range of P: {n} points; an axis has at most 1000000")
        );
    }
    let a = SweepAxis::new("P", 0.0, 1.0, MAX_AXIS_POINTS).unwrap();
    assert!(
        (MAX_AXIS_POINTS as u128).pow(2) < usize::MAX as u128,
        "{a:?}"
    );
    // the bounds of a refused range are printed with every digit
    let e = SweepAxis::new("P", 0.0, 1.0000001e9, 3)
        .unwrap_err()
        .to_string();
    assert!(e.contains("max = 1.0000001e9"), "{e}");
}
