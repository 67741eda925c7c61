//! Design with a distributed reflex delay (issue 27, item 4): the mean-delay margin of a
//! gamma kernel or a uniform window ([`delay_margin`], crossing equations in ω alone)
//! against Routh–Hurwitz on the gamma skater's exact characteristic polynomial (order 1 in
//! closed form, orders 2 and 4 bisected), against the argument-principle root count of
//! `linear::distributed` either side of it and before it, against a scan 32 times finer;
//! its convergence to the fixed delay (gamma n → ∞ at rate 1, the window's w/τ → 0 at
//! rate 2); the design's best gains, margin and stable area through the same search
//! against the fixed-delay design, a brute-force lattice and a brute-force area; the
//! highest-speed chart's r-scaling against its direct speed scan.
#![allow(non_snake_case)]

use wobble::controller::Kernel;
use wobble::design::{design_at, highest_speed_chart, ChartMethod, ChartOptions, SearchOptions};
use wobble::linear::distributed::{count, delay_margin, delay_margin_sampled};
use wobble::linear::two_delays::skater_plant;
use wobble::sweep::SweepAxis;
use wobble::{cases, Groups, Params};
use wobble_spectrum::Poly;

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

fn gamma(p: &Params, n: u32) -> Params {
    let mut q = *p;
    q.kernel = Kernel::Gamma;
    q.kernel_order = Some(n as f64);
    q.validate().unwrap();
    q
}

/// A window of width ρτ (its shape w/τ = ρ).
fn window(p: &Params, rho: f64) -> Params {
    let mut q = *p;
    q.kernel = Kernel::Window;
    q.window = Some(rho * q.tau);
    q.validate().unwrap();
    q
}

fn gains(p: &Params, P: f64, D: f64) -> Params {
    let mut q = *p;
    (q.P, q.D) = (P, D);
    q
}

/// `p` at mean delay `tau`, the kernel's shape kept (the window's w/τ).
fn at_mean(p: &Params, tau: f64) -> Params {
    let mut q = *p;
    if let Some(w) = p.window {
        q.window = Some(w * tau / p.tau);
    }
    q.tau = tau;
    q
}

/// The plant (g, s, a) and the gains (p, d) = (P, D)/s_t of (3.3.3).
fn plant(p: &Params) -> (f64, f64, f64, f64, f64) {
    let g = Groups::new(p);
    (
        g.alpha_g * g.alpha_g,
        g.stiffness(),
        g.alpha_V * g.theta_a,
        p.P / p.s_t,
        p.D / p.s_t,
    )
}

/// The unstable count of the kernel skater (argument principle on D itself, independent
/// of the crossing equations).
fn unstable(p: &Params) -> usize {
    let (pl, _, _) = skater_plant(p).unwrap();
    count(&pl, &p.control_law().unwrap())
        .unwrap()
        .unstable()
        .unwrap()
}

const GAINS: [(f64, f64); 6] = [
    (50.0, 20.0),
    (70.0, 12.0),
    (40.0, 25.0),
    (90.0, 30.0),
    (60.0, 5.0),
    (100.0, 8.0),
];

/// Gamma order 1: the skater is the ODE with one extra state, its characteristic function
/// times (1 + λτ) the cubic τλ³ + (1 + ad)λ² + (sd + ap − gτ)λ + (sp − g). Routh–Hurwitz:
/// stable iff every coefficient is positive and (1 + ad)(sd + ap − gτ) > τ(sp − g), i.e.
/// τ < (1 + ad)(sd + ap)/(sp + g a d) (which also keeps sd + ap − gτ > 0, as sp > g). The
/// margin from the crossing equation in ω must be that closed form to 1e-10, at every gain
/// pair of a lattice where the PD skater is stable.
#[test]
fn gamma_order_one_margin_is_the_routh_hurwitz_closed_form() {
    let base = gamma(&e1(), 1);
    let mut compared = 0;
    for P in [35.0, 50.0, 70.0, 100.0, 140.0] {
        for D in [3.0, 5.0, 12.0, 20.0, 30.0] {
            let p = gains(&base, P, D);
            let (g, s, a, pp, d) = plant(&p);
            let pd_stable = 1.0 + a * d > 0.0 && s * d + a * pp > 0.0 && s * pp > g;
            let m = delay_margin(&p);
            if !pd_stable {
                assert!(m.is_err(), "P = {P}, D = {D}: {m:?}");
                continue;
            }
            let den = s * pp + g * a * d;
            if den <= 0.0 {
                assert!(m.is_err(), "P = {P}, D = {D}: stable at every τ, {m:?}");
                continue;
            }
            let want = (1.0 + a * d) * (s * d + a * pp) / den;
            let got = m.unwrap();
            assert!(
                (got - want).abs() <= 1e-10 * want,
                "P = {P}, D = {D}: {got} vs Routh–Hurwitz {want}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 15, "{compared}");
}

/// The gamma skater's characteristic polynomial (λ² − g)(1 + λτ/n)ⁿ + (s + aλ)(p + dλ)
/// (ascending), built here from the definition.
fn gamma_poly(p: &Params, n: u32, tau: f64) -> Poly {
    let (g, s, a, pp, d) = plant(p);
    let lag = Poly::new(vec![1.0, tau / n as f64]).unwrap();
    let mut k = Poly::new(vec![1.0]).unwrap();
    for _ in 0..n {
        k = k.mul(&lag);
    }
    let plant_part = Poly::new(vec![-g, 0.0, 1.0]).unwrap().mul(&k);
    let law = Poly::new(vec![s, a])
        .unwrap()
        .mul(&Poly::new(vec![pp, d]).unwrap());
    let c: Vec<f64> = (0..=plant_part.degree().max(2))
        .map(|i| plant_part.coeff(i) + law.coeff(i))
        .collect();
    Poly::new(c).unwrap()
}

/// Gamma orders 2 and 4 (and 1 again): the smallest τ at which Routh–Hurwitz on the exact
/// polynomial fails, scanned in steps of 2 ms from 0 and bisected 60 times — no crossing
/// equation involved — against the margin, to 1e-9.
#[test]
fn gamma_margin_is_where_routh_hurwitz_first_fails() {
    let mut compared = 0;
    for n in [1u32, 2, 4] {
        for (P, D) in GAINS {
            let p = gains(&gamma(&e1(), n), P, D);
            let Ok(m) = delay_margin(&p) else { continue };
            let stable = |t: f64| gamma_poly(&p, n, t).routh_hurwitz().unwrap().stable;
            let mut t = 0.002;
            while stable(t) {
                t += 0.002;
                assert!(t < 5.0, "n = {n}, P = {P}, D = {D}: stable up to 5 s");
            }
            let (mut lo, mut hi) = (t - 0.002, t);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if stable(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            assert!(
                (m - lo).abs() <= 1e-9 * m,
                "n = {n}, P = {P}, D = {D}: {m} vs Routh–Hurwitz {lo}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 15, "{compared}");
}

/// For gamma kernels of order 1, 3, 8 and windows of w/τ = 0.34, 1, 2: the argument-principle
/// count (on D itself) is 0 at ¼, ½, ¾ of the margin and just before it, ≥ 2 (a pair) just
/// after — with the kernel's shape kept along the way.
#[test]
fn kernel_margins_are_where_the_root_count_leaves_zero() {
    let mut checked = 0;
    let kernels: Vec<Params> = vec![
        gamma(&e1(), 1),
        gamma(&e1(), 3),
        gamma(&e1(), 8),
        window(&e1(), 0.1 / 0.294),
        window(&e1(), 1.0),
        window(&e1(), 2.0),
    ];
    for k in &kernels {
        for (P, D) in GAINS {
            let p = gains(k, P, D);
            let Ok(m) = delay_margin(&p) else { continue };
            for f in [0.25, 0.5, 0.75, 1.0 - 1e-4] {
                assert_eq!(
                    unstable(&at_mean(&p, f * m)),
                    0,
                    "{:?} {:?}, P = {P}, D = {D}: {f}·{m}",
                    p.kernel,
                    p.kernel_order.or(p.window)
                );
            }
            let after = unstable(&at_mean(&p, (1.0 + 1e-4) * m));
            assert!(after >= 2, "P = {P}, D = {D}: {after} roots after {m}");
            checked += 1;
        }
    }
    assert!(checked >= 30, "{checked}");
}

/// The default scan (96 samples) against 32 times as many, over a 15 × 15 lattice of the
/// design's box of gains (p̃ ∈ [1.01, 5.01], q ∈ [−6, 6] ∩ |d̃| < 1) at Table 3.2 and E.1, for
/// gamma orders 2 and 16 and windows of w/τ = 0.34 and 2: the same margin to 1e-10 (the
/// refinement's last bits), or absent both.
#[test]
fn kernel_margin_scan_agrees_with_a_32_times_finer_scan() {
    let mut compared = 0;
    for base in [cases::get("table-3.2").unwrap().params, e1()] {
        let g = Groups::new(&base);
        let s = g.stiffness();
        let (p_unit, d_unit) = (
            base.s_t * g.alpha_g * g.alpha_g / s,
            base.s_t * g.alpha_g / s,
        );
        let r = s / (g.alpha_g * g.alpha_V * g.theta_a);
        let ql = (r.abs() * (1.0 - 1e-9)).min(6.0);
        for k in [
            gamma(&base, 2),
            gamma(&base, 16),
            window(&base, 0.34),
            window(&base, 2.0),
        ] {
            for i in 0..15 {
                for j in 0..15 {
                    let pt = 1.01 + 4.0 * i as f64 / 14.0;
                    let q = -ql + 2.0 * ql * j as f64 / 14.0;
                    let p = gains(&k, pt * p_unit, q * d_unit);
                    match (delay_margin(&p), delay_margin_sampled(&p, 32 * 96)) {
                        (Ok(a), Ok(b)) => {
                            assert!((a - b).abs() <= 1e-10 * b, "p̃ = {pt}, q = {q}: {a} vs {b}");
                            compared += 1;
                        }
                        (Err(_), Err(_)) => {}
                        (a, b) => panic!("p̃ = {pt}, q = {q}: {a:?} vs {b:?}"),
                    }
                }
            }
        }
    }
    println!("{compared} margins compared");
    assert!(compared >= 600, "{compared}");
}

/// Gamma order n → ∞ tends to the fixed delay: (1 + λτ/n)^{−n} = e^{−λτ}(1 + λ²τ²/(2n) +
/// O(n⁻²)), so the margin's distance from the fixed delay's (the D-subdivision of (3.4.8),
/// `linear::delay_margin`) falls like 1/n: at n = 1, 4, 16, 64 the distances fall and the
/// observed rate log₄(e_n/e_4n) tends to 1 (within 0.1 at the last step; at E.1's gains
/// 0.60, 0.87, 0.97, at P = 70, D = 12 from above, 1.53, 1.27, 1.09).
#[test]
fn gamma_margin_converges_to_the_fixed_delay_at_rate_one() {
    for (P, D) in [(50.0, 20.0), (70.0, 12.0)] {
        let fixed = wobble::linear::delay_margin(&gains(&e1(), P, D)).unwrap();
        let e: Vec<f64> = [1, 4, 16, 64]
            .iter()
            .map(|&n| delay_margin(&gains(&gamma(&e1(), n), P, D)).unwrap() - fixed)
            .collect();
        let rates: Vec<f64> = e
            .windows(2)
            .map(|w| (w[0] / w[1]).ln() / 4f64.ln())
            .collect();
        println!("P = {P}, D = {D}: fixed {fixed}, e_n {e:?}, rates {rates:?}");
        assert!(e.iter().all(|x| *x > 0.0), "{e:?}");
        assert!((rates[2] - 1.0).abs() < 0.1, "{rates:?}");
        // the pre-asymptotic rates move towards 1 at every step
        assert!(
            rates
                .windows(2)
                .all(|w| (w[1] - 1.0).abs() < (w[0] - 1.0).abs()),
            "{rates:?}"
        );
    }
}

/// The window of w = ρτ tends to the fixed delay as ρ → 0: K = e^{−λτ} sinh(λρτ/2)/(λρτ/2)
/// = e^{−λτ}(1 + (λρτ)²/24 + O(ρ⁴)), so the distance falls like ρ²: at ρ = 0.8, 0.4, 0.2,
/// 0.1 the observed rate log₂(e_ρ/e_{ρ/2}) tends to 2 (within 0.1 at the last step).
#[test]
fn window_margin_converges_to_the_fixed_delay_at_rate_two() {
    for (P, D) in [(50.0, 20.0), (70.0, 12.0)] {
        let fixed = wobble::linear::delay_margin(&gains(&e1(), P, D)).unwrap();
        let e: Vec<f64> = [0.8, 0.4, 0.2, 0.1]
            .iter()
            .map(|&rho| delay_margin(&gains(&window(&e1(), rho), P, D)).unwrap() - fixed)
            .collect();
        let rates: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        println!("P = {P}, D = {D}: fixed {fixed}, e_ρ {e:?}, rates {rates:?}");
        assert!(e.iter().all(|x| *x > 0.0), "{e:?}");
        assert!((rates[2] - 2.0).abs() < 0.1, "{rates:?}");
    }
}

/// The design through the same search with a gamma kernel: its best margin falls towards
/// the fixed-delay design's as n grows (n = 1, 4, 16, 64; the distance at 64 below a third
/// of that at 16, the rate-1 convergence of the margin), the gains' own margin is the
/// reported one, (3.4.28) is not reported, and no gain pair of a brute-force 61 × 61
/// lattice over the same box beats it by more than 0.1 %.
#[test]
fn design_with_a_gamma_kernel_approaches_the_fixed_delay_design() {
    let base = e1();
    let fixed = design_at(&base, &crate::common::quick_search()).unwrap();
    let mut last = f64::INFINITY;
    let mut dist = Vec::new();
    for n in [1, 4, 16, 64] {
        let p = gamma(&base, n);
        let d = design_at(&p, &crate::common::quick_search()).unwrap();
        assert!(d.tau_max.is_nan(), "{d:?}");
        assert!(
            d.delay_margin < last && d.delay_margin > fixed.delay_margin,
            "n = {n}: {d:?}"
        );
        last = d.delay_margin;
        dist.push(d.delay_margin - fixed.delay_margin);
        let own = delay_margin(&gains(&p, d.P, d.D)).unwrap();
        assert!(
            (own - d.delay_margin).abs() <= 1e-12 * own,
            "{own} vs {d:?}"
        );
        if n == 4 {
            let o = crate::common::quick_search();
            let g = Groups::new(&p);
            let (p_unit, d_unit) = (d.P_c, p.s_t * g.alpha_g / g.stiffness());
            let ql = (d.r.abs() * (1.0 - 1e-9)).min(6.0);
            let m = 61;
            let mut brute: f64 = 0.0;
            for i in 0..m {
                for j in 0..m {
                    let pt = 1.0 + o.static_margin + 4.0 * i as f64 / (m - 1) as f64;
                    let q = -ql + 2.0 * ql * j as f64 / (m - 1) as f64;
                    let x = gains(&p, pt * p_unit, q * d_unit);
                    brute = brute.max(delay_margin(&x).unwrap_or(0.0));
                }
            }
            assert!(
                brute <= d.delay_margin * (1.0 + 1e-3),
                "brute {brute} vs {}",
                d.delay_margin
            );
        }
    }
    println!(
        "best margin − fixed design's {}: {dist:?}",
        fixed.delay_margin
    );
    assert!(dist[3] < dist[2] / 3.0, "{dist:?}");
}

/// The stable gain area with a kernel (gains whose margin exceeds the rider's mean τ)
/// against a brute-force count: every cell centre of a 24 × 24 lattice over the design's
/// box, then of a 32 × 32 lattice over the bounding box of the stable cells found (one
/// coarse cell wider each side), is stable when the PD skater is and the
/// argument-principle count is 0 at 12 mean delays from τ/12 to τ (the kernel's shape
/// kept); the fine box grows until no stable cell touches an open side. The verdict `margin > τ` must be the brute one at every cell whose margin is not
/// within 1 % of τ (no stability regained after a loss hides there), and the fine
/// lattice's area must be the design's to 3 % (0.1 % found), for gamma order 2 and the window of
/// w = 0.1 s at E.1's τ = 0.294 s.
#[test]
fn kernel_design_area_against_a_brute_force_count() {
    let base = e1();
    for k in [gamma(&base, 2), window(&base, 0.1 / 0.294)] {
        let d = design_at(&k, &SearchOptions::default()).unwrap();
        assert!(d.delay_margin > k.tau && d.region_area > 0.0, "{d:?}");
        let g = Groups::new(&k);
        let s = g.stiffness();
        let (p_unit, d_unit) = (k.s_t * g.alpha_g * g.alpha_g / s, k.s_t * g.alpha_g / s);
        let r = s / (g.alpha_g * g.alpha_V * g.theta_a);
        let ql = (r.abs() * 0.999).min(6.0) * d_unit;
        let brute_ok = |P: f64, D: f64| {
            let q = gains(&k, P, D);
            let mut pd = q;
            pd.kernel = Kernel::Fixed;
            pd.kernel_order = None;
            pd.window = None;
            pd.tau = 0.0;
            let ok = wobble::linear::stability(wobble::ModelKind::Pd, &pd)
                .is_ok_and(|s| s.verdict == wobble::linear::Verdict::AsymptoticallyStable)
                && (1..=12).all(|t| unstable(&at_mean(&q, k.tau * t as f64 / 12.0)) == 0);
            let m = delay_margin(&q).unwrap_or(0.0);
            if (m - k.tau).abs() > 0.01 * k.tau {
                assert_eq!(ok, m > k.tau, "P = {P}, D = {D}: margin {m}");
            }
            ok
        };
        // (count, bounding box of the stable cells, cell area) over [p0, p1] × [d0, d1]
        let pass = |p0: f64, p1: f64, d0: f64, d1: f64, n: usize| {
            let (hp, hd) = ((p1 - p0) / n as f64, (d1 - d0) / n as f64);
            let (mut c, mut bb) = (
                0usize,
                (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ),
            );
            for j in 0..n {
                for i in 0..n {
                    let (P, D) = (p0 + (i as f64 + 0.5) * hp, d0 + (j as f64 + 0.5) * hd);
                    if brute_ok(P, D) {
                        c += 1;
                        bb = (bb.0.min(P), bb.1.max(P), bb.2.min(D), bb.3.max(D));
                    }
                }
            }
            (c, bb, hp, hd)
        };
        let (c0, bb, hp, hd) = pass(p_unit, 4.0 * p_unit, -ql, ql, 24);
        assert!(c0 > 0 && bb.1 < 4.0 * p_unit - hp && bb.2 > -ql + hd && bb.3 < ql - hd);
        let (mut p0, mut p1) = ((bb.0 - hp).max(p_unit), bb.1 + hp);
        let (mut d0, mut d1) = ((bb.2 - hd).max(-ql), (bb.3 + hd).min(ql));
        // the fine lattice, its box grown until no stable cell touches an open side
        let (c, hp, hd) = loop {
            let (c, bb2, hp, hd) = pass(p0, p1, d0, d1, 32);
            let grow = [
                bb2.0 < p0 + hp && p0 > p_unit,
                bb2.1 > p1 - hp,
                bb2.2 < d0 + hd && d0 > -ql,
                bb2.3 > d1 - hd && d1 < ql,
            ];
            if !grow.contains(&true) {
                break (c, hp, hd);
            }
            let (wp, wd) = (p1 - p0, d1 - d0);
            if grow[0] {
                p0 = (p0 - 0.5 * wp).max(p_unit);
            }
            if grow[1] {
                p1 += 0.5 * wp;
            }
            if grow[2] {
                d0 = (d0 - 0.5 * wd).max(-ql);
            }
            if grow[3] {
                d1 = (d1 + 0.5 * wd).min(ql);
            }
        };
        let brute = c as f64 * hp * hd;
        println!(
            "{:?}: design area {}, brute {brute}",
            k.kernel, d.region_area
        );
        assert!(
            (brute - d.region_area).abs() <= 0.03 * d.region_area,
            "brute {brute} vs design {}",
            d.region_area
        );
    }
}

/// The highest-speed chart with a gamma kernel of order 4: the board and speed enter the
/// dimensionless kernel skater only through r (the kernel (1 + λ̃τ̃/n)^{−n} keeps the
/// scaling of (3.4.14)), so the r-scaling fast path applies; the direct scan of 12 speeds
/// with the full search at each must give every board's highest speed to within one speed
/// step below it.
#[test]
fn kernel_chart_r_scaling_agrees_with_the_speed_scan() {
    let mut base = gamma(&cases::get("table-3.2").unwrap().params, 4);
    base.tau = 0.42;
    let o = {
        let mut c = ChartOptions::new(
            base,
            SweepAxis::new("a", 0.02, 0.06, 2).unwrap(),
            SweepAxis::new("s_t", 60.0, 200.0, 2).unwrap(),
            0.5,
            8.0,
        )
        .unwrap();
        c.search = crate::common::quick_search();
        c.r_scan = 41;
        c.speed_points = 12;
        c
    };
    let fast = highest_speed_chart(&o).unwrap();
    assert_eq!(fast.method, ChartMethod::RScaling);
    let mut s = o.clone();
    s.force_scan = true;
    let scan = highest_speed_chart(&s).unwrap();
    assert_eq!(scan.method, ChartMethod::SpeedScan);
    let step = (o.speed_max - o.speed_min) / (o.speed_points - 1) as f64;
    println!("fast {:?}, scan {:?}", fast.speed, scan.speed);
    let mut finite = 0;
    for (a, b) in fast.speed.iter().zip(&scan.speed) {
        match (a.is_nan(), b.is_nan()) {
            (true, true) => {}
            (false, false) => {
                assert!(
                    *b <= a + 1e-9 && *b >= a - step - 1e-9,
                    "fast {a} vs scan {b}"
                );
                finite += 1;
            }
            // the scan's first speed misses while the fast path keeps it a little above
            // the lowest speed, or the reverse within one step
            _ => panic!("fast {a} vs scan {b}"),
        }
    }
    assert!(finite >= 2, "{:?}", fast.speed);
}
