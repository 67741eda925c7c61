//! Periodic orbits of the delayed PD skater: they solve the neutral DDE, the meshes
//! converge, the trivial Floquet multiplier is 1, the Hopf points lie on (3.4.24), the
//! amplitude grows as √(distance to the Hopf point) with period → 2π/ω, the E.4 limit cycle
//! of the simulation is the continued branch's orbit, and bad input gives typed errors.

use wobble::cases;
use wobble::linear::critical::hopf_curve;
use wobble::orbits::*;
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::{Groups, ModelKind, Params};

fn e4() -> Params {
    cases::get("E.4").unwrap().params
}

fn e4_orbit() -> Orbit {
    orbit_from_simulation(&e4(), 60.0, &OrbitOptions::default()).unwrap()
}

/// max |φ| of a simulation over its last `window` seconds.
fn late_amplitude(p: &Params, t_end: f64, window: f64) -> f64 {
    let sim = simulate(
        ModelKind::DelayedPd,
        p,
        &SimOptions::default().t_end(t_end),
        HistoryKind::StraightLine,
    )
    .unwrap();
    let mut x = [0.0; 5];
    (0..=4000)
        .map(|j| {
            let t = t_end - window + window * j as f64 / 4000.0;
            sim.solution.eval(t, &mut x).unwrap();
            x[1].abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn e4_limit_cycle_of_the_simulation_is_a_stable_periodic_orbit() {
    let o = e4_orbit();
    // the thesis's E.4 run settles on |φ| ≈ 0.165 rad; our simulation over [50, 60] s
    let sim = late_amplitude(&e4(), 60.0, 10.0);
    assert!(
        (o.amplitude - 0.165).abs() < 0.002,
        "amplitude {}",
        o.amplitude
    );
    assert!(
        (o.amplitude - sim).abs() < 5e-4,
        "orbit {} vs simulation {}",
        o.amplitude,
        sim
    );
    assert!(o.residual < 1e-9, "collocation residual {:e}", o.residual);
    assert!(o.tail < 1e-10, "Fourier tail {:e}", o.tail);
    let f = o.floquet(&OrbitOptions::default()).unwrap();
    assert!(f.trivial_error < 1e-6, "trivial multiplier {:?}", f.trivial);
    assert!(
        f.stable && f.max_nontrivial < 0.2,
        "{:?}",
        &f.multipliers[..4]
    );
    assert!(
        (f.neutral_max - 0.1173).abs() < 0.01,
        "neutral coefficient {}",
        f.neutral_max
    );
    println!(
        "E.4: amplitude {:.6} rad (simulation {:.6}), T = {:.6} s, residual {:.1e}, \
         tail {:.1e}, |trivial μ − 1| = {:.1e}, dominant μ = {:?}, neutral max {:.4}",
        o.amplitude, sim, o.period, o.residual, o.tail, f.trivial_error, f.dominant, f.neutral_max
    );
}

#[test]
fn orbit_is_a_solution_of_the_neutral_dde() {
    // integrate (3.4.3) with the general neutral solver from the orbit's own history
    let o = e4_orbit();
    let dev = o.deviation_by_simulation(6).unwrap();
    assert!(
        dev.iter().all(|d| *d < 1e-8),
        "deviation per period {dev:?}"
    );
    println!("E.4 orbit vs neutral-DDE simulation, max |Δφ| per period: {dev:?}");
}

#[test]
fn mesh_refinement_converges() {
    // E.4's cycle is almost a sinusoid; further along the branch, at P = 66.5 N m, the
    // period is 1.8 T_H and the orbit has harmonics that a coarse mesh misses
    let mut p = e4();
    p.P = 66.5;
    // the cycle's basin is thin here: with Hale's solution (the default, issue 19) the push
    // σ(0) = 0.01 falls at t = 9.7 s (it reached the cycle under the pointwise one), 0.02 settles
    p.initial.sigma = 0.02;
    let tight = |n: usize| OrbitOptions::default().nodes(n).newton_tol(1e-14);
    let start = orbit_from_simulation(&p, 100.0, &tight(129)).unwrap();
    assert!(start.period > 3.5, "T = {}", start.period);
    let fine = solve_orbit(&p, &start.phi, start.period, &tight(129)).unwrap();
    let mut errs = Vec::new();
    for n in [15, 21, 33, 45, 65] {
        let o = solve_orbit(&p, &fine.resampled(n), fine.period, &tight(n)).unwrap();
        errs.push((
            (o.amplitude - fine.amplitude).abs(),
            (o.period - fine.period).abs(),
        ));
    }
    // spectral convergence down to the round-off floor of the differentiation matrices
    for w in errs.windows(2) {
        assert!(
            w[1].0 <= w[0].0.max(1e-10) && w[1].1 <= w[0].1.max(1e-9),
            "{errs:?}"
        );
    }
    assert!(
        errs[0].0 > 1e-5,
        "N = 15 should still show an error: {errs:?}"
    );
    assert!(errs[4].0 < 1e-10 && errs[4].1 < 1e-9, "{errs:?}");
    println!("refinement (|ΔA|, |ΔT|) for N = 15, 21, 33, 45, 65: {errs:?}");
    // the monodromy collocation: the trivial multiplier converges to 1 as L grows
    let mut triv = Vec::new();
    let mut lead = Vec::new();
    for l in [10, 20, 40, 80] {
        let f = fine
            .floquet(
                &OrbitOptions::default()
                    .floquet_intervals(l)
                    .floquet_degree(5),
            )
            .unwrap();
        triv.push(f.trivial_error);
        lead.push(f.max_nontrivial);
    }
    for w in triv.windows(2) {
        assert!(w[1] < w[0], "trivial multiplier errors {triv:?}");
    }
    assert!(triv[2] < 1e-6 && triv[3] < 1e-8, "{triv:?}");
    assert!(
        (lead[3] - lead[2]).abs() < (lead[1] - lead[0]).abs() + 1e-9,
        "{lead:?}"
    );
}

#[test]
fn hopf_point_of_e4_lies_on_the_closed_form_curve() {
    let scan = hopf_points(&e4(), ContinuationParameter::P, 45.0, 65.0, 41).unwrap();
    assert_eq!(scan.points.len(), 1, "{:?}", scan.points);
    let h = &scan.points[0];
    // E.1 (P = 50) is stable and E.4 (P = 60) unstable: the crossing lies between
    assert!(h.value > 50.0 && h.value < 60.0, "{h:?}");
    assert!(h.crossing_speed > 0.0);
    let p = wobble::orbits::with_parameter(ContinuationParameter::P, &e4(), h.value).unwrap();
    let g = Groups::new(&p);
    let (pt, dt) = hopf_curve(g.r.unwrap(), g.tau_tilde, h.omega / g.alpha_g);
    assert!(
        (pt - g.p_tilde.unwrap()).abs() < 1e-9,
        "{pt} vs {:?}",
        g.p_tilde
    );
    assert!(
        (dt - g.d_tilde.unwrap()).abs() < 1e-9,
        "{dt} vs {:?}",
        g.d_tilde
    );
    assert!(scan.neutral_unstable.is_empty());
}

#[test]
fn amplitude_grows_as_sqrt_of_the_distance_and_period_tends_to_two_pi_over_omega() {
    let base = e4();
    let h = hopf_points(&base, ContinuationParameter::P, 45.0, 65.0, 41)
        .unwrap()
        .points[0]
        .clone();
    let opts = OrbitOptions::default();
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    let mut dt = Vec::new();
    for a in [0.001, 0.002, 0.004, 0.008, 0.016] {
        let (o, v) = orbit_near_hopf(&base, &h, a, &opts).unwrap();
        assert!(o.residual < 1e-10);
        xs.push((v - h.value).abs().ln());
        ys.push(o.amplitude.ln());
        dt.push((o.period - h.period).abs());
        assert!(
            v > h.value,
            "supercritical: the branch lies on the unstable side"
        );
    }
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let slope = xs
        .iter()
        .zip(&ys)
        .map(|(x, y)| (x - mx) * (y - my))
        .sum::<f64>()
        / xs.iter().map(|x| (x - mx) * (x - mx)).sum::<f64>();
    println!(
        "sqrt law: exponent {slope:.5}; |T − 2π/ω| = {dt:?} (2π/ω = {:.6} s)",
        h.period
    );
    assert!((slope - 0.5).abs() < 0.05, "exponent {slope}");
    assert!(
        (slope - 0.5).abs() < 0.01,
        "exponent {slope} (expected 0.500 this close)"
    );
    // T − 2π/ω = O(A²): shrinks 4× per halving of the amplitude
    assert!(dt[0] < 1e-5, "period offsets {dt:?}");
    for w in dt.windows(2) {
        let r = w[1] / w[0];
        assert!((r - 4.0).abs() < 0.3, "period offsets {dt:?}");
    }
}

#[test]
fn e4_branch_is_supercritical_and_passes_through_the_limit_cycle() {
    let c = continue_orbits(
        &e4(),
        ContinuationParameter::P,
        50.0,
        62.0,
        &ContinuationOptions::default(),
    )
    .unwrap();
    assert_eq!(c.branches.len(), 1);
    let b = &c.branches[0];
    assert_eq!(
        b.verdict.criticality,
        Criticality::Supercritical,
        "{:?}",
        b.verdict
    );
    assert_eq!(b.verdict.first_orbit_stable, Some(true));
    assert!(matches!(b.stop, Stop::LeftRange { .. }), "{}", b.stop);
    assert!(b.points.len() >= 10);
    for p in &b.points {
        let f = p.floquet.as_ref().unwrap();
        assert!(
            f.stable && f.trivial_error < 1e-6,
            "{} {:?}",
            p.value,
            f.trivial
        );
        assert!(p.orbit.residual < 1e-9);
    }
    // the amplitude at P = 60 (interpolated) is that of the fixed-parameter orbit
    let k = b.points.iter().position(|p| p.value > 60.0).unwrap();
    let (p0, p1) = (&b.points[k - 1], &b.points[k]);
    let a60 = p0.amplitude()
        + (p1.amplitude() - p0.amplitude()) * (60.0 - p0.value) / (p1.value - p0.value);
    let o = e4_orbit();
    assert!((a60 - o.amplitude).abs() < 1e-3, "{a60} vs {}", o.amplitude);
}

#[test]
fn stable_orbit_attracts_starts_inside_and_outside() {
    let o = e4_orbit();
    // σ(0) = 0.02 rad/s grows onto the cycle from inside; σ(0) = 0.3 rad/s overshoots to
    // |φ| ≈ 0.28 rad and decays onto it from outside (larger pushes fall)
    for (sigma, phi) in [(0.02, 0.0), (0.3, 0.0)] {
        let mut p = e4();
        p.initial.sigma = sigma;
        p.initial.phi = phi;
        let a = late_amplitude(&p, 60.0, 10.0);
        assert!(
            (a - o.amplitude).abs() < 1e-3,
            "start ({sigma}, {phi}): {a} vs {}",
            o.amplitude
        );
    }
}

#[test]
fn hopf_points_along_fig_3_11_are_supercritical() {
    // a handful of points on the Hopf curves (3.4.24) of Fig 3.11 (Table 3.2), several V
    let base0 = cases::get("table-3.2").unwrap().params;
    let opts = ContinuationOptions::default().max_points(6);
    for (v, wt) in [(1.0, 0.5), (2.0, 0.3), (3.0, 0.8)] {
        let mut b = base0;
        b.V = v;
        let g = Groups::new(&b);
        let (pt, dt) = hopf_curve(g.r.unwrap(), g.tau_tilde, wt);
        b.P = pt * g.alpha_g * g.alpha_g / g.stiffness() * b.s_t;
        b.D = dt / (g.alpha_V * g.theta_a) * b.s_t;
        let c = continue_orbits(&b, ContinuationParameter::P, 0.9 * b.P, 1.1 * b.P, &opts).unwrap();
        let br = c
            .branches
            .iter()
            .find(|br| (br.hopf.value - b.P).abs() < 1e-6 * b.P)
            .unwrap_or_else(|| panic!("V = {v}: no Hopf point at P = {}", b.P));
        assert!((br.hopf.omega / g.alpha_g - wt).abs() < 1e-8);
        assert_eq!(
            br.verdict.criticality,
            Criticality::Supercritical,
            "V = {v}"
        );
        assert_eq!(br.verdict.first_orbit_stable, Some(true), "V = {v}");
    }
}

#[test]
fn continuation_that_loses_its_orbit_says_where() {
    // continued far in P the E.4 branch's period grows (T → 4 T_H near P ≈ 66.96) and
    // the orbit is lost: the stop names the reason and the parameter value
    let c = continue_orbits(
        &e4(),
        ContinuationParameter::P,
        50.0,
        200.0,
        &ContinuationOptions::default().max_points(400),
    )
    .unwrap();
    let b = &c.branches[0];
    let value = match &b.stop {
        Stop::Unresolved { value, .. }
        | Stop::NewtonFailed { value, .. }
        | Stop::PeriodBlowUp { value, .. } => *value,
        s => panic!("unexpected stop {s}"),
    };
    assert!(value > 66.0 && value < 68.0, "{}", b.stop);
    assert!(
        b.stop.to_string().contains(&format!("{value:.6}")),
        "{}",
        b.stop
    );
    let last = b.points.last().unwrap();
    assert!(
        last.period() > 2.0 * b.hopf.period,
        "period {}",
        last.period()
    );
}

#[test]
fn neutral_ranges_are_flagged() {
    // d̃ = α_V θ_a D/s_t reaches 1 at D = s_t/(α_V θ_a) ≈ 170.5 N m s for E.4
    let p = e4();
    let g = Groups::new(&p);
    let d1 = p.s_t / (g.alpha_V * g.theta_a);
    let scan = hopf_points(&p, ContinuationParameter::D, 100.0, 250.0, 31).unwrap();
    assert_eq!(scan.neutral_unstable.len(), 1);
    let (a, b) = scan.neutral_unstable[0];
    assert!(
        (a - d1).abs() < 1e-9 && b == 250.0,
        "{:?} vs {d1}",
        scan.neutral_unstable
    );
    assert!(scan.samples.iter().all(|(v, z)| *v < d1 || z.is_none()));
}

#[test]
fn bad_input_gives_typed_errors() {
    let p = e4();
    let even = OrbitOptions::default().nodes(64);
    match orbit_from_simulation(&p, 60.0, &even) {
        Err(OrbitError::InvalidOption { field, value, .. }) => {
            assert_eq!((field, value.as_str()), ("nodes", "64"))
        }
        r => panic!("{r:?}"),
    }
    match wobble::orbits::orbit_parameter("tau") {
        Err(e @ OrbitError::UnknownParameter { .. }) => {
            assert!(e.to_string().contains("P, D, V"), "{e}")
        }
        r => panic!("{r:?}"),
    }
    assert!(matches!(
        hopf_points(&p, ContinuationParameter::P, 50.0, 50.0, 11),
        Err(OrbitError::InvalidOption { .. })
    ));
    let mut no_delay = p;
    no_delay.tau = 0.0;
    match hopf_points(&no_delay, ContinuationParameter::P, 50.0, 60.0, 11) {
        Err(OrbitError::InvalidOption { field, .. }) => assert_eq!(field, "tau"),
        r => panic!("{r:?}"),
    }
    match continue_orbits(
        &p,
        ContinuationParameter::P,
        50.0,
        54.0,
        &ContinuationOptions::default(),
    ) {
        Err(e @ OrbitError::NoHopf { .. }) => assert!(e.to_string().contains("Re λ"), "{e}"),
        r => panic!("{r:?}"),
    }
    match wobble::orbits::with_parameter(ContinuationParameter::P, &p, f64::NAN) {
        Err(OrbitError::Param { param, .. }) => assert_eq!(param, "P"),
        r => panic!("{r:?}"),
    }
    let zero = vec![0.0; 33];
    assert!(matches!(
        solve_orbit(&p, &zero, 2.0, &OrbitOptions::default()),
        Err(OrbitError::NoOscillation(_))
    ));
    // E.1 is stable: its simulation decays, there is no cycle to start from
    let e1 = cases::get("E.1").unwrap().params;
    assert!(matches!(
        orbit_from_simulation(&e1, 60.0, &OrbitOptions::default()),
        Err(OrbitError::NoOscillation(_))
    ));
    let bad_steps = ContinuationOptions::default()
        .initial_step(0.1)
        .max_step(0.05);
    assert!(matches!(
        continue_orbits(&p, ContinuationParameter::P, 50.0, 62.0, &bad_steps),
        Err(OrbitError::InvalidOption { field: "step", .. })
    ));
}

#[test]
fn e4_branch_in_v_loses_stability_through_a_multiplier_plus_one() {
    // continued in V the E.4 cycle grows until a real multiplier passes +1 at V ≈ 2.105 m/s
    // with no fold: the symmetric orbit loses stability (symmetry-breaking pitchfork)
    let c = continue_orbits(
        &e4(),
        ContinuationParameter::V,
        1.5,
        2.3,
        &ContinuationOptions::default(),
    )
    .unwrap();
    let b = &c.branches[0];
    assert!((b.hopf.value - 1.9171).abs() < 1e-3, "{:?}", b.hopf);
    assert_eq!(b.verdict.criticality, Criticality::Supercritical);
    assert_eq!(b.events.len(), 1, "{:?}", b.events);
    let e = &b.events[0];
    assert_eq!(e.kind, EventKind::MultiplierPlusOne);
    assert!(!e.becomes_stable && (e.value - 2.105).abs() < 0.01, "{e:?}");
    assert!(b
        .points
        .iter()
        .filter(|p| p.value > e.value + 0.01)
        .all(|p| p.stable() == Some(false)));
}

#[test]
fn unstable_orbit_repels_at_the_rate_of_its_multiplier() {
    // beyond V ≈ 2.105 m/s the E.4 cycle is unstable: a simulation started on it leaves it,
    // the deviation growing per period by the dominant multiplier μ
    let c = continue_orbits(
        &e4(),
        ContinuationParameter::V,
        1.5,
        2.25,
        &ContinuationOptions::default(),
    )
    .unwrap();
    let p = c.branches[0]
        .points
        .iter()
        .rev()
        .find(|p| p.value < 2.2)
        .unwrap();
    let f = p.floquet.as_ref().unwrap();
    assert!(
        !f.stable && f.dominant.im == 0.0 && f.dominant.re > 2.0,
        "{:?}",
        f.dominant
    );
    let dev = p.orbit.deviation_by_simulation(10).unwrap();
    let rate = (dev[9] / dev[6]).powf(1.0 / 3.0);
    assert!(
        (rate / f.dominant.re - 1.0).abs() < 0.2,
        "growth {rate} vs μ = {:?}, {dev:?}",
        f.dominant
    );
    assert!(dev[9] > 100.0 * dev[0], "{dev:?}");
    println!(
        "V = {}: μ = {:?}, growth per period {rate}, deviations {dev:?}",
        p.value, f.dominant
    );
}
