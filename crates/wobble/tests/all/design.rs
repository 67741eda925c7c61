//! `wobble::design`: the global optimiser against a synthetic two-peak function and a
//! brute-force lattice, the best delay margin against the closed form (3.4.28), the
//! region's area against the sweep engine's verdicts, the highest-speed chart against a
//! direct scan over speed, the stance finding, and bad input.
#![allow(non_snake_case)]

use wobble::design::*;
use wobble::linear::critical::tau_tilde_max;
use wobble::sweep::{sweep, SweepAxis, SweepOptions};
use wobble::{cases, Groups, ModelKind, Params};

/// Table 3.2 (the thesis's stability-chart parameters, Table 2.1 with s_t = 100 N m,
/// a = 0.05 m, τ = 0.294 s, V = 2 m/s).
fn thesis() -> Params {
    cases::get("table-3.2").unwrap().params
}

#[test]
fn maximise_finds_the_narrow_higher_peak() {
    // a narrow peak of height 1 at (0.81, 0.79) and a wide one of height 0.9 at
    // (−0.3, −0.2): the lattice (spacing 0.05) sees both as local maxima of similar
    // height; only refining more than one seed finds the global one, exactly 1.
    let f = |x: f64, y: f64| {
        f64::max(
            (-((x - 0.81).powi(2) + (y - 0.79).powi(2)) / 0.002).exp(),
            0.9 * (-((x + 0.3).powi(2) + (y + 0.2).powi(2)) / 0.5).exp(),
        )
    };
    let m = maximise(&f, (-1.0, -1.0), (1.0, 1.0), 41, 6);
    assert!((m.value - 1.0).abs() < 1e-6, "{m:?}");
    assert!(
        (m.at.0 - 0.81).abs() < 1e-3 && (m.at.1 - 0.79).abs() < 1e-3,
        "{m:?}"
    );
}

#[test]
fn best_gains_beat_a_brute_force_lattice() {
    // the optimiser (41² lattice + compass search) against the best of a 10× finer
    // lattice (401²) over the same box, with the same static margin: it must not lose by
    // more than 0.1 %, and the lattice must not beat it by more than rounding.
    let p = thesis();
    let o = SearchOptions::default();
    let d = design_at(&p, &o).unwrap();
    let sc_p = d.P_c;
    let r = d.r;
    let ql = r.abs() * (1.0 - 1e-9);
    let (lo, hi) = (
        (1.0 + o.static_margin, (-6.0f64).max(-ql)),
        (5.0 + o.static_margin, 6.0f64.min(ql)),
    );
    let g = Groups::new(&p);
    let d_unit = p.s_t * g.alpha_g / g.stiffness();
    let n = 401;
    let mut brute: f64 = 0.0;
    for j in 0..n {
        for i in 0..n {
            let pt = lo.0 + (hi.0 - lo.0) * i as f64 / (n - 1) as f64;
            let q = lo.1 + (hi.1 - lo.1) * j as f64 / (n - 1) as f64;
            let mut x = p;
            x.P = pt * sc_p;
            x.D = q * d_unit;
            brute = brute.max(wobble::linear::delay_margin(&x).unwrap_or(0.0));
        }
    }
    assert!(
        d.delay_margin >= brute * (1.0 - 1e-3),
        "{} vs brute {brute}",
        d.delay_margin
    );
    assert!(
        d.delay_margin <= brute * (1.0 + 1e-2),
        "{} vs brute {brute}",
        d.delay_margin
    );
    // and the gains it reports have that margin
    let mut x = p;
    x.P = d.P;
    x.D = d.D;
    let m = wobble::linear::delay_margin(&x).unwrap();
    assert!((m - d.delay_margin).abs() <= 1e-12 * m);
}

#[test]
fn best_margin_approaches_the_closed_form_3_4_28() {
    // (3.4.28): no gains keep a stable domain beyond τ̃ = 1/r + √(2 − 1/r²); the delay
    // margin's supremum over the gains is that τ, reached on the saddle-node line p̃ = 1.
    // With P ≥ (1 + 10⁻⁴) P_c the best margin lies just below it: it falls as √(p̃ − 1) (0.9 % at Table 3.2, V = 2 m/s).
    let mut o = SearchOptions::default();
    o.static_margin = 1e-4;
    for (a, v) in [
        (0.05, 2.0),
        (0.05, 6.0),
        (-0.05, 2.0),
        (0.0, 3.0),
        (0.2, 1.0),
    ] {
        let mut p = thesis();
        p.a = a;
        p.V = v;
        let d = design_at(&p, &o).unwrap();
        let r = d.r;
        if r.is_finite() && r > -1.2 && r < 0.75 {
            continue; // (3.4.28) is not the bound there
        }
        let tmax = tau_tilde_max(r).unwrap() / Groups::new(&p).alpha_g;
        assert!(
            d.delay_margin <= tmax * (1.0 + 1e-9) && d.delay_margin >= tmax * (1.0 - 1.5e-2),
            "a = {a}, V = {v}, r = {r}: {} vs {tmax}",
            d.delay_margin
        );
        assert!((d.p_tilde - 1.0).abs() < 2e-3, "best p̃ {}", d.p_tilde);
    }
}

#[test]
fn region_is_what_the_sweep_engine_calls_stable() {
    // the region {delay margin > τ} on a P–D lattice against the verdicts of the sweep
    // engine (argument-principle root count at τ), at the thesis's point: they must agree
    // everywhere except in cells next to the boundary (the sweep samples nodes, we too,
    // but both decide the sign of a quantity that vanishes there).
    let p = thesis();
    let (nx, ny) = (60, 60);
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        p,
        SweepAxis::new("P", 40.0, 65.0, nx).unwrap(),
        SweepAxis::new("D", 5.0, 35.0, ny).unwrap(),
    )
    .unwrap();
    let grid = sweep(&spec, &|_, _| {}).unwrap();
    let ours: Vec<bool> = (0..nx * ny)
        .map(|k| {
            let mut x = p;
            x.P = spec.x.value(k % nx);
            x.D = spec.y.value(k / nx);
            wobble::linear::delay_margin(&x).unwrap_or(0.0) > p.tau
        })
        .collect();
    let theirs = grid.stable_mask();
    let stable = theirs.iter().filter(|s| **s).count();
    assert!(
        stable > 100,
        "the chart has a stable region ({stable} cells)"
    );
    let mut off_boundary_mismatch = 0;
    for j in 1..ny - 1 {
        for i in 1..nx - 1 {
            let k = j * nx + i;
            let uniform = [k - 1, k + 1, k - nx, k + nx]
                .iter()
                .all(|&m| theirs[m] == theirs[k]);
            if uniform && ours[k] != theirs[k] {
                off_boundary_mismatch += 1;
            }
        }
    }
    assert_eq!(off_boundary_mismatch, 0);
}

#[test]
fn region_area_converges_with_the_lattice() {
    // the area at 80² and 240² cells agree within 2 % (the boundary cells' share at 80²)
    let p = thesis();
    let mut o = SearchOptions::default();
    o.area_grid = 80;
    let a80 = design_at(&p, &o).unwrap().region_area;
    o.area_grid = 240;
    let a240 = design_at(&p, &o).unwrap().region_area;
    assert!(a240 > 0.0);
    assert!((a80 - a240).abs() <= 0.02 * a240, "{a80} vs {a240}");
}

#[test]
fn highest_speed_chart_matches_a_direct_scan_over_speed() {
    // the chart's r-scaling shortcut against the full search at each speed: for a board
    // with a = 0.1 m, the speed up to which a 0.4 s rider keeps 0.44 s of margin (more
    // than √2/α_g = 0.416 s, so only speeds near V* = 0.56 m/s qualify) by a scan of 60
    // speeds from 0.5 m/s lies within one scan step below the chart's.
    let mut base = thesis();
    base.tau = 0.4;
    let mut o = ChartOptions::new(
        base,
        SweepAxis::new("a", 0.05, 0.15, 3).unwrap(),
        SweepAxis::new("s_t", 80.0, 120.0, 3).unwrap(),
        0.5,
        8.0,
    )
    .unwrap();
    o.r_scan = 61;
    let chart = highest_speed_chart(&o).unwrap();
    let mut p = base;
    p.a = 0.1;
    p.s_t = 100.0;
    let target = 1.1 * base.tau;
    let n = 60;
    let step = 7.5 / (n - 1) as f64;
    // the last speed of the scan before the first one that misses the margin
    let mut scan = f64::NAN;
    for k in 0..n {
        let mut x = p;
        x.V = 0.5 + step * k as f64;
        if design_at(&x, &SearchOptions::default())
            .unwrap()
            .delay_margin
            < target
        {
            break;
        }
        scan = x.V;
    }
    let ours = chart.speed[4]; // (i, j) = (1, 1): a = 0.1, s_t = 100
    assert!(scan.is_finite() && ours.is_finite(), "{scan} {ours}");
    assert!(
        ours >= scan - 1e-9 && ours <= scan + step,
        "{ours} vs scan {scan}"
    );
}

#[test]
fn standing_ahead_of_the_centre_raises_the_delay_margin() {
    // Várszegi et al. 2016: standing ahead of the board's centre (a > 0) helps. At the
    // thesis's point (V = 2 m/s, |a| = 5 cm) r = ±12.70 (3.4.14): (3.4.28) gives the bounds
    // τ̃ = 1/r + √(2 − 1/r²) = 1.4908 (a > 0), 1.3333 (a < 0), and √2 at a = 0; the best
    // margins (P ≥ 1.0001 P_c) lie within 1.5 % below them, in that order.
    let mut o = SearchOptions::default();
    o.static_margin = 1e-4;
    let m = |a: f64| {
        let mut p = thesis();
        p.a = a;
        design_at(&p, &o).unwrap()
    };
    let (ahead, centre, behind) = (m(0.05), m(0.0), m(-0.05));
    let ag = Groups::new(&thesis()).alpha_g;
    assert!((ahead.r - 12.70).abs() < 0.01, "r = {}", ahead.r);
    assert!(ahead.delay_margin > centre.delay_margin && centre.delay_margin > behind.delay_margin);
    for (d, tt) in [(ahead, 1.4908), (centre, 2f64.sqrt()), (behind, 1.3333)] {
        let bound = tt / ag;
        assert!(
            d.delay_margin <= bound * 1.0001 && d.delay_margin >= 0.985 * bound,
            "{} vs {bound}",
            d.delay_margin
        );
    }
}

#[test]
fn bad_input_is_refused_with_the_field_named() {
    let speeds = SweepAxis::new("V", 0.5, 5.0, 10).unwrap();
    let e = DesignOptions::new(thesis(), SweepAxis::new("P", 0.0, 5.0, 10).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("speeds") && e.contains("V:MIN:MAX"), "{e}");
    let mut p = thesis();
    p.tau = 0.0;
    let e = DesignOptions::new(p, speeds.clone())
        .unwrap_err()
        .to_string();
    assert!(e.contains("tau"), "{e}");
    let mut o = DesignOptions::new(thesis(), speeds).unwrap();
    o.search.static_margin = f64::NAN;
    assert!(o
        .validate()
        .unwrap_err()
        .to_string()
        .contains("static_margin"));
    let e = ChartOptions::new(
        thesis(),
        SweepAxis::new("P", 0.0, 5.0, 4).unwrap(),
        SweepAxis::new("a", 0.0, 0.1, 4).unwrap(),
        0.5,
        5.0,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("chart axis") && e.contains("kappa_deg"), "{e}");
    let e = ChartOptions::new(
        thesis(),
        SweepAxis::new("a", 0.0, 0.1, 4).unwrap(),
        SweepAxis::new("s_t", 50.0, 100.0, 4).unwrap(),
        5.0,
        5.0,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("speeds"), "{e}");
    let e = ChartOptions::new(
        thesis(),
        SweepAxis::new("a", 0.0, 0.1, 4).unwrap(),
        SweepAxis::new("s_t", -50.0, 100.0, 4).unwrap(),
        0.5,
        5.0,
    )
    .unwrap();
    let e = highest_speed_chart(&e).unwrap_err().to_string();
    assert!(e.contains("s_t"), "{e}");
}

#[test]
fn damped_trucks_approach_the_undamped_design_as_c_t_vanishes() {
    // issue 16 item 1: as c_t → 0 the damped (retarded) skater's roots converge to the
    // neutral one's, so the best margin at c_t = 10⁻³ N m s lies within 1 % of the
    // undamped best margin at Table 3.2 (V = 2 m/s), and the bound (3.4.28), which holds
    // for the neutral equation only, is not reported for c_t > 0.
    let o = SearchOptions::default();
    let undamped = design_at(&thesis(), &o).unwrap();
    let mut p = thesis();
    p.c_t = 1e-3;
    let damped = design_at(&p, &o).unwrap();
    assert!(
        (damped.delay_margin - undamped.delay_margin).abs() <= 0.01 * undamped.delay_margin,
        "{} vs {}",
        damped.delay_margin,
        undamped.delay_margin
    );
    assert!(damped.tau_max.is_nan());
}

#[test]
fn the_speed_scan_agrees_with_the_r_scaling_on_an_undamped_board() {
    // issue 16 gap: the direct scan over speed (used for damped trucks) against the exact
    // r-scaling shortcut on the same undamped 2 × 2 chart (τ = 0.4 s, margin 0.44 s, as in
    // the test above): every board's scanned speed lies within one speed step below the
    // shortcut's (the scan reports the last scanned speed that keeps the margin).
    let mut base = thesis();
    base.tau = 0.4;
    let mut o = ChartOptions::new(
        base,
        SweepAxis::new("a", 0.05, 0.1, 2).unwrap(),
        SweepAxis::new("s_t", 80.0, 120.0, 2).unwrap(),
        0.5,
        2.0,
    )
    .unwrap();
    o.r_scan = 61;
    o.speed_points = 16;
    let fast = highest_speed_chart(&o).unwrap();
    assert_eq!(fast.method, ChartMethod::RScaling);
    o.force_scan = true;
    let scan = highest_speed_chart(&o).unwrap();
    assert_eq!(scan.method, ChartMethod::SpeedScan);
    let step = 1.5 / 15.0;
    // a = 5 cm keeps no such margin at 0.5 m/s (NaN in both); the a = 10 cm boards do
    assert!(fast.speed.iter().filter(|v| v.is_finite()).count() >= 2);
    for (k, (&f, &s)) in fast.speed.iter().zip(&scan.speed).enumerate() {
        if f.is_nan() {
            assert!(
                s.is_nan(),
                "board {k}: scan {s} where the shortcut has none"
            );
            continue;
        }
        assert!(
            s <= f + 1e-9 && s >= f - step - 1e-9,
            "board {k}: scan {s} vs {f}"
        );
    }
    // the current board (a = 5 cm, s_t = 100): the same verdict
    let (fc, sc) = (fast.current.2, scan.current.2);
    assert!(
        (fc.is_nan() && sc.is_nan()) || (sc <= fc + 1e-9 && sc >= fc - step - 1e-9),
        "{sc} vs {fc}"
    );
}

#[test]
fn a_damped_chart_scans_speed_and_matches_design_at_each_board() {
    // a c_t axis: the chart takes the scan path, and each board's speed is the last of the
    // scanned speeds before the first whose best margin (design_at) misses 1.1 τ; checked
    // independently here on the four boards with design_at over the same speeds.
    let mut base = thesis();
    base.tau = 0.4;
    let mut o = ChartOptions::new(
        base,
        SweepAxis::new("c_t", 0.0, 2.0, 2).unwrap(),
        SweepAxis::new("a", 0.05, 0.1, 2).unwrap(),
        0.5,
        2.0,
    )
    .unwrap();
    o.speed_points = 6;
    let chart = highest_speed_chart(&o).unwrap();
    assert_eq!(chart.method, ChartMethod::SpeedScan);
    assert!(chart.set.is_none());
    for (k, (c_t, a)) in [(0.0, 0.05), (2.0, 0.05), (0.0, 0.1), (2.0, 0.1)]
        .into_iter()
        .enumerate()
    {
        let mut p = base;
        p.c_t = c_t;
        p.a = a;
        let mut want = f64::NAN;
        for i in 0..6 {
            p.V = 0.5 + 0.3 * i as f64;
            if design_at(&p, &o.search).unwrap().delay_margin < 1.1 * base.tau {
                break;
            }
            want = p.V;
        }
        let got = chart.speed[k];
        assert!(
            (got - want).abs() < 1e-9 || (got.is_nan() && want.is_nan()),
            "c_t = {c_t}, a = {a}: {got} vs {want}"
        );
    }
    // at least one board keeps the margin somewhere (the chart is not empty)
    assert!(
        chart.speed.iter().any(|v| v.is_finite()),
        "{:?}",
        chart.speed
    );
}
