//! The skater's own controller (issue 27): a distributed reflex delay (gamma kernel,
//! uniform window) and torque limits (saturation, dead zone), each against an independent
//! derivation — the ODE with one extra state written out here, the fixed delay's roots as
//! the kernel narrows, the simulated growth or decay either side of the linear critical
//! delay, the unlimited run — and every bad input refused in one line.

use num_complex::Complex64;
use wobble::capability::{require, Analysis};
use wobble::controller::{ControlLaw, Delay, Kernel, Limits, Saturation};
use wobble::linear::{stability, Characteristic, Verdict};
use wobble::simulate::{Ending, SimProblem};
use wobble::{cases, Groups, ModelKind, Params};
use wobble_ode::{solve_ode, Method, OdeSystem, Options, RhsError};

const DPD: ModelKind = ModelKind::DelayedPd;

fn e1() -> Params {
    cases::get("E.1").unwrap().params
}

fn gamma(p: &Params, n: u32) -> Params {
    let mut q = *p;
    q.apply_override("kernel=gamma").unwrap();
    q.set("kernel_order", n as f64).unwrap();
    q.validate().unwrap();
    q
}

fn window(p: &Params, w: f64) -> Params {
    let mut q = *p;
    q.apply_override("kernel=window").unwrap();
    q.set("window", w).unwrap();
    q.validate().unwrap();
    q
}

/// The rightmost root of the report.
fn rightmost(p: &Params) -> Complex64 {
    stability(DPD, p).unwrap().rightmost_roots[0]
}

/// The skater with a gamma kernel of order 1 written out from the thesis: the controlled
/// board (3.1.18) with the torque m through the first-order lag τ ṁ = u − m,
/// u = p φ + d σ, the sinh spring β = asinh(m) (3.1.16), ν = β̇ = ṁ/√(1 + m²) (3.1.17),
/// σ̇ = F₀ + F₁ ν with F₀ = −α_V² θ_h cos φ sin β + ½ α_V² θ_h² sin 2φ sin² β + α_g² sin φ −
/// α_st² m, F₁ = −α_V θ_a cos φ cos β (3.1.18a), and the planar kinematics (3.1.18c–e).
struct FirstOrderLag {
    av: f64,
    th: f64,
    ta: f64,
    ag2: f64,
    ast2: f64,
    v: f64,
    p: f64,
    d: f64,
    tau: f64,
}

impl FirstOrderLag {
    fn new(q: &Params) -> Self {
        let g = Groups::new(q);
        FirstOrderLag {
            av: g.alpha_V,
            th: g.theta_h,
            ta: g.theta_a,
            ag2: g.alpha_g * g.alpha_g,
            ast2: g.alpha_st * g.alpha_st,
            v: q.V,
            p: q.P / q.s_t,
            d: q.D / q.s_t,
            tau: q.tau,
        }
    }
}

impl OdeSystem for FirstOrderLag {
    fn dim(&self) -> usize {
        6
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        let (sigma, phi, psi, m) = (x[0], x[1], x[4], x[5]);
        let dm = (self.p * phi + self.d * sigma - m) / self.tau;
        let beta = m.asinh();
        let nu = dm / (1.0 + m * m).sqrt();
        let (sb, cb) = beta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let f0 = -self.av * self.av * self.th * cp * sb
            + 0.5 * self.av * self.av * self.th * self.th * (2.0 * phi).sin() * sb * sb
            + self.ag2 * sp
            - self.ast2 * m;
        let f1 = -self.av * self.ta * cp * cb;
        dx[0] = f0 + f1 * nu;
        dx[1] = sigma;
        let (sps, cps) = psi.sin_cos();
        dx[2] = self.v * (cps + self.ta * sb * sps);
        dx[3] = self.v * (sps - self.ta * sb * cps);
        dx[4] = -self.av * self.th * sb;
        dx[5] = dm;
        Ok(())
    }
}

/// Gamma order 1 is the ODE with one extra state τ ṁ = u − m (written out above): the
/// library's chain of one lag and the hand-written system, both by DOP853 at
/// rtol 1e-13 from the same state, agree at every sample to 1e-12 (each is within its
/// tolerance of the one exact solution; the difference is the two round-offs).
#[test]
fn gamma_order_one_is_the_ode_with_one_extra_state() {
    let mut p = gamma(&e1(), 1);
    p.initial.sigma = 0.2;
    let (rtol, atol) = (1e-13, 1e-15);
    let sim = SimProblem::new(DPD, &p)
        .t_end(6.0)
        .method(Method::Dop853)
        .tolerances(rtol, atol)
        .solve()
        .unwrap();
    assert_eq!(sim.state_names(), ["sigma", "phi", "X", "Y", "psi", "z1"]);
    let ode = FirstOrderLag::new(&p);
    let x0 = [0.2, 0.0, 0.0, 0.0, 0.0, 0.0]; // the straight-line history: the lag at rest
    let sol = solve_ode(
        &ode,
        0.0,
        &x0,
        6.0,
        &Options::new(Method::Dop853, rtol, atol),
        &[],
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=60 {
        let t = 0.1 * k as f64;
        let a = sim.state(t).unwrap();
        let mut b = [0.0; 6];
        sol.eval(t, &mut b).unwrap();
        for i in [0, 1, 4, 5] {
            worst = worst.max((a[i] - b[i]).abs());
        }
    }
    assert!(worst <= 1e-12, "largest difference {worst:e}");
    // the run moved: σ(0) = 0.2 rad/s tilts the skater by about 0.1 rad
    assert!(sim.max_abs_phi() > 0.05);
}

/// Gamma order n → ∞ converges to the fixed delay: (1 + λτ/n)^{−n} = e^{−λτ} e^{λ²τ²/(2n) +
/// O(1/n²)}, so the rightmost root moves by O(1/n). Observed on E.1: the error halves with
/// every doubling of n (rate log₂(e_n/e_2n) within 0.1 of 1 from n = 10 on).
#[test]
fn gamma_kernel_converges_to_the_fixed_delay_at_rate_one_over_n() {
    let p = e1();
    let fixed = rightmost(&p);
    let orders = [5u32, 10, 20, 40, 80];
    let errors: Vec<f64> = orders
        .iter()
        .map(|&n| (rightmost(&gamma(&p, n)) - fixed).norm())
        .collect();
    let rates: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    eprintln!("gamma → fixed: errors {errors:?}, observed rates {rates:?}");
    for r in &rates[1..] {
        assert!((r - 1.0).abs() < 0.1, "rates {rates:?}");
    }
    assert!(errors[4] < 0.02 * fixed.norm(), "{errors:?}");
}

/// The window w → 0 converges to the fixed delay: sinh(z)/z = 1 + z²/6 + …, so the root
/// moves by O(w²). Observed on E.1: rate log₂(e_w/e_{w/2}) within 0.1 of 2.
#[test]
fn window_converges_to_the_fixed_delay_as_it_narrows() {
    let p = e1();
    let fixed = rightmost(&p);
    let widths = [0.16, 0.08, 0.04, 0.02];
    let errors: Vec<f64> = widths
        .iter()
        .map(|&w| (rightmost(&window(&p, w)) - fixed).norm())
        .collect();
    let rates: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    eprintln!("window → fixed: errors {errors:?}, observed rates {rates:?}");
    for r in &rates {
        assert!((r - 2.0).abs() < 0.1, "rates {rates:?}");
    }
}

/// The count and the roots of the distributed report are two computations (argument
/// principle on D, Newton on D from the multiplied-through roots) that agree, and order 1
/// agrees with Routh–Hurwitz on the cubic (λ² − g)(1 + λτ) + (s + aλ)(p + dλ) written here.
#[test]
fn gamma_order_one_agrees_with_routh_hurwitz() {
    for tau in [0.1, 0.3, 0.6, 1.2] {
        let mut p = e1();
        p.tau = tau;
        let q = gamma(&p, 1);
        let s = stability(DPD, &q).unwrap();
        let g = Groups::new(&q);
        let (ga, st, a) = (g.alpha_g * g.alpha_g, g.stiffness(), g.alpha_V * g.theta_a);
        let (pp, d) = (q.P / q.s_t, q.D / q.s_t);
        // ascending: (λ² − g)(1 + τλ) + (s + aλ)(p + dλ)
        let c = [-ga + st * pp, -ga * tau + st * d + a * pp, 1.0 + a * d, tau];
        let poly = wobble_spectrum::Poly::new(c.to_vec()).unwrap();
        let roots = poly.roots().unwrap();
        let unstable = roots.iter().filter(|z| z.re > 0.0).count();
        assert_eq!(s.unstable_root_count, Some(unstable), "τ = {tau}");
        let h = poly.hurwitz_determinants();
        let hurwitz_stable = h.iter().all(|x| *x > 0.0);
        assert_eq!(s.verdict.is_stable(), hurwitz_stable, "τ = {tau}: {h:?}");
        // the report's roots are the cubic's (3 of them, to 1e-10)
        assert_eq!(s.rightmost_roots.len(), 3, "{:?}", s.rightmost_roots);
        for z in &roots {
            assert!(
                s.rightmost_roots
                    .iter()
                    .any(|w| (w - z).norm() <= 1e-10 * (1.0 + z.norm())),
                "τ = {tau}: {z} not in {:?}",
                s.rightmost_roots
            );
        }
    }
}

/// A smooth kernel removes the neutral chain: with |d̃| = |α_V θ_a d| > 1 the fixed delay is
/// essentially unstable (the difference operator 1 + d̃ e^{−λτ}), the gamma kernel and the
/// window give a finite count of roots and a verdict with no essential instability, and
/// the window's multiplier root λ = 0 is not reported.
#[test]
fn a_distributed_delay_has_no_neutral_chain() {
    let mut p = e1();
    let g = Groups::new(&p);
    // d̃ = α_V θ_a D/s_t = 1.5
    p.D = 1.5 * p.s_t / (g.alpha_V * g.theta_a);
    assert_eq!(
        stability(DPD, &p).unwrap().verdict,
        Verdict::EssentiallyUnstable
    );
    for q in [gamma(&p, 4), window(&p, 0.2)] {
        let s = stability(DPD, &q).unwrap();
        assert_ne!(s.verdict, Verdict::EssentiallyUnstable);
        let n = s.unstable_root_count.expect("a finite count");
        let listed = s.rightmost_roots.iter().filter(|z| z.re > 0.0).count();
        assert_eq!(n, listed.min(8), "{:?}", s.rightmost_roots);
        assert!(matches!(
            s.characteristic,
            Characteristic::Distributed { .. }
        ));
        assert!(s.chain.unwrap().difference_operator_stable);
        assert!(s.rightmost_roots.iter().all(|z| z.norm() > 1e-6));
    }
}

/// The critical mean delay of a distributed kernel (linear: the unstable count changes)
/// against simulations either side: σ(0) = 0.01 rad/s decays below τ_c − 0.03 s and grows
/// above τ_c + 0.03 s (the last 4 s against the 4 s after the first 2 s; the growth rates
/// there are a few 0.1 1/s, so a factor of 2 either way over ~15 s).
#[test]
fn distributed_verdicts_agree_with_simulation() {
    for (name, make) in [
        (
            "gamma n = 3",
            Box::new(|p: &Params| gamma(p, 3)) as Box<dyn Fn(&Params) -> Params>,
        ),
        ("window w = 0.15", Box::new(|p: &Params| window(p, 0.15))),
    ] {
        let at = |tau: f64| {
            let mut p = e1();
            p.tau = tau;
            make(&p)
        };
        let unstable = |tau: f64| stability(DPD, &at(tau)).unwrap().unstable_root_count != Some(0);
        let (mut lo, mut hi) = (0.1, 1.0);
        assert!(!unstable(lo) && unstable(hi), "{name}");
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if unstable(mid) {
                hi = mid
            } else {
                lo = mid
            }
        }
        let tau_c = 0.5 * (lo + hi);
        eprintln!("{name}: critical mean delay {tau_c:.6} s");
        for (tau, grows) in [(tau_c - 0.03, false), (tau_c + 0.03, true)] {
            let mut p = at(tau);
            p.initial.sigma = 0.01;
            let sim = SimProblem::new(DPD, &p).t_end(20.0).solve().unwrap();
            if grows && matches!(sim.ending, Ending::Fell { .. }) {
                continue; // grown from |φ| ≈ 0.005 rad to the fall
            }
            assert_eq!(sim.ending, Ending::Completed, "{name} τ = {tau}");
            let s = sim.sample(2001).unwrap();
            let peak = |a: f64, b: f64| {
                s.t.iter()
                    .zip(&s.phi)
                    .filter(|(t, _)| **t >= a && **t <= b)
                    .fold(0.0f64, |m, (_, v)| m.max(v.abs()))
            };
            let (early, late) = (peak(2.0, 6.0), peak(16.0, 20.0));
            if grows {
                assert!(late > 2.0 * early, "{name} τ = {tau}: {early} → {late}");
            } else {
                assert!(late < 0.5 * early, "{name} τ = {tau}: {early} → {late}");
            }
        }
    }
}

/// A hard torque limit above the run's peak torque is never reached: every torque the
/// run computes equals the unlimited one (the clip is the identity below M_max and the
/// products are those of (3.4.1)), so the two runs are identical bit for bit. A smooth
/// limit 10⁶ times the peak changes the torque by at most (u/M_max)²/3 relative, ≈ 3e-13,
/// but not bit for bit, so the adaptive steps differ: both runs at rtol 1e-12 then agree
/// to the integration error, 1e-10.
#[test]
fn saturation_above_the_peak_torque_changes_nothing() {
    let mut p = e1();
    p.initial.sigma = 0.1;
    let free = SimProblem::new(DPD, &p).t_end(10.0).solve().unwrap();
    let peak = free
        .sample(4001)
        .unwrap()
        .m_c
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert_eq!(free.ending, Ending::Completed);
    assert!(peak > 1.0, "peak torque {peak} N m");
    let mut hard = p;
    hard.M_max = Some(2.0 * peak);
    let limited = SimProblem::new(DPD, &hard).t_end(10.0).solve().unwrap();
    assert_eq!(free.solution.t(), limited.solution.t());
    for i in 0..free.solution.t().len() {
        assert_eq!(
            free.solution.state(i),
            limited.solution.state(i),
            "step {i}"
        );
    }
    let mut smooth = p;
    smooth.M_max = Some(1e6 * peak);
    smooth.saturation = Saturation::Smooth;
    let tight = |q: &Params| {
        SimProblem::new(DPD, q)
            .t_end(10.0)
            .tolerances(1e-12, 1e-14)
            .solve()
            .unwrap()
    };
    let (free, soft) = (tight(&p), tight(&smooth));
    for k in 0..=100 {
        let t = 0.1 * k as f64;
        let (a, b) = (free.state(t).unwrap(), soft.state(t).unwrap());
        assert!(
            (a[1] - b[1]).abs() <= 1e-10,
            "t = {t}: {} vs {}",
            a[1],
            b[1]
        );
    }
}

/// A small torque limit makes a push fall that the unlimited skater survives, and the safe
/// push (the basin's bisection) shrinks with it.
#[test]
fn a_small_torque_limit_makes_a_survivable_push_fall() {
    use wobble::basin::{safe_push, PushOptions};
    let opts = PushOptions::default();
    let unlimited = safe_push(DPD, &e1(), &opts).unwrap();
    let mut p = e1();
    // half the unlimited skater's safe push (the basin's bisection of σ(0))
    p.initial.sigma = 0.5 * unlimited.safe;
    let free = SimProblem::new(DPD, &p).t_end(20.0).solve().unwrap();
    assert_eq!(free.ending, Ending::Completed);
    let peak = free
        .sample(4001)
        .unwrap()
        .m_c
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for saturation in [Saturation::Hard, Saturation::Smooth] {
        let mut q = p;
        q.M_max = Some(0.3 * peak);
        q.saturation = saturation;
        let sim = SimProblem::new(DPD, &q).t_end(20.0).solve().unwrap();
        assert!(
            matches!(sim.ending, Ending::Fell { .. }),
            "{saturation}: {:?}",
            sim.ending
        );
        let m = sim.sample(2001).unwrap().m_c;
        let top = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(top <= 0.3 * peak * (1.0 + 1e-12), "{top} > M_max");
    }
    let free = unlimited;
    let mut q = e1();
    q.M_max = Some(0.3 * peak);
    let limited = safe_push(DPD, &q, &opts).unwrap();
    eprintln!(
        "safe push: unlimited {free:?}, M_max = {} N m: {limited:?}",
        0.3 * peak
    );
    assert!(limited.safe < free.safe, "{limited:?} vs {free:?}");
}

/// The dead zone: inside |φ| < φ₀ the tilt does not enter the torque; outside it enters as
/// φ − φ₀ sign φ (continuous). Checked on the law directly and on a run: a run with a
/// dead zone wider than its largest tilt feels only the velocity feedback d σ.
#[test]
fn the_dead_zone_removes_the_tilt_inside_it() {
    let law = ControlLaw {
        p: 0.5,
        d: 0.2,
        delay: Delay::Fixed { tau: 0.3 },
        limits: Limits {
            m_max: None,
            saturation: Saturation::Hard,
            phi_0: Some(0.05),
        },
    };
    assert_eq!(law.input(0.04, 1.0), 0.2);
    assert_eq!(law.input(-0.04, 0.0), 0.0);
    assert!((law.input(0.08, 0.0) - 0.5 * 0.03).abs() < 1e-16);
    assert!((law.input(-0.08, 0.0) + 0.5 * 0.03).abs() < 1e-16);
    // on a run: P's contribution absent while |φ| < φ₀, so the torque is D σ(t − τ)
    let mut p = e1();
    p.initial.sigma = 0.02;
    p.phi_0 = Some(0.5);
    let sim = SimProblem::new(DPD, &p).t_end(1.0).solve().unwrap();
    let s = sim.sample(101).unwrap();
    assert!(s.phi.iter().all(|v| v.abs() < 0.5));
    for (k, &t) in s.t.iter().enumerate() {
        if t > p.tau + 1e-9 {
            let lag = sim.state(t - p.tau).unwrap();
            let want = p.D * lag[0];
            assert!(
                (s.m_c[k] - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "t = {t}"
            );
        }
    }
}

/// The limits leave the linear analysis alone and say so; a distributed delay is named.
#[test]
fn stability_says_what_the_limits_do() {
    let plain = stability(DPD, &e1()).unwrap();
    assert!(plain.notes.is_empty());
    let mut p = e1();
    p.M_max = Some(30.0);
    p.phi_0 = Some(0.01);
    let s = stability(DPD, &p).unwrap();
    assert_eq!(s.verdict, plain.verdict);
    assert_eq!(s.rightmost_roots, plain.rightmost_roots);
    assert_eq!(s.notes.len(), 1);
    assert!(s.notes[0].contains("M_max = 30 N m") && s.notes[0].contains("φ₀ = 0.01 rad"));
    let g = stability(DPD, &gamma(&e1(), 3)).unwrap();
    assert!(g.notes[0].starts_with("PD through a gamma kernel of mean τ = 0.294 s and order 3"));
}

/// The transfer function of the one definition is (3.4.8)'s: with one delay,
/// λ² − g + (s + aλ)C(λ) equals the thesis's quasi-polynomial at any λ; C′ matches a
/// central difference for every kernel.
#[test]
fn the_law_gives_the_thesis_characteristic_function() {
    let p = e1();
    let law = p.control_law().unwrap();
    let q = wobble::linear::delayed_quasi_polynomial(&p).unwrap();
    let g = Groups::new(&p);
    let (ga, s, a) = (g.alpha_g * g.alpha_g, g.stiffness(), g.alpha_V * g.theta_a);
    for l in [
        Complex64::new(0.3, 2.0),
        Complex64::new(-1.0, 7.5),
        Complex64::new(0.0, 0.4),
    ] {
        let (c, _) = law.transfer(l);
        let d = l * l - ga + (s + a * l) * c;
        let want = q.eval(l);
        assert!(
            (d - want).norm() <= 1e-13 * (1.0 + want.norm()),
            "{l}: {d} vs {want}"
        );
    }
    for q in [p, gamma(&p, 3), window(&p, 0.1), window(&p, 2.0 * p.tau)] {
        let law = q.control_law().unwrap();
        for l in [Complex64::new(0.3, 2.0), Complex64::new(1e-5, 1e-5)] {
            let h = 1e-6;
            let num = (law.transfer(l + h).0 - law.transfer(l - h).0) / (2.0 * h);
            let (_, dc) = law.transfer(l);
            assert!(
                (num - dc).norm() <= 1e-7 * (1.0 + dc.norm()),
                "{:?} {l}",
                law.delay
            );
        }
    }
}

/// The window at w = 2τ starts at the present: one lag (τ + w/2 = 2τ) in the simulation,
/// which runs and decays for E.1, as its linear verdict says.
#[test]
fn the_widest_window_runs() {
    let p = window(&e1(), 2.0 * 0.294);
    let s = stability(DPD, &p).unwrap();
    let mut q = p;
    q.initial.sigma = 0.01;
    let sim = SimProblem::new(DPD, &q).t_end(15.0).solve().unwrap();
    assert_eq!(sim.ending, Ending::Completed);
    let x = sim.sample(1501).unwrap();
    let early = x.phi[100..400].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let late = x.phi[1200..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert_eq!(
        s.verdict.is_stable(),
        late < early,
        "{early} → {late}: {:?}",
        s.verdict
    );
}

/// Each bad controller input is one line naming the field, the value and what is allowed.
#[test]
fn bad_controller_input_is_refused_in_one_line() {
    let cases: &[(&[&str], &str)] = &[
        (&["kernel=gamma", "kernel_order=0"], "kernel_order = 0: "),
        (
            &["kernel=gamma", "kernel_order=2.5"],
            "kernel_order = 2.5: ",
        ),
        (
            &["kernel=gamma", "kernel_order=101"],
            "kernel_order = 101: ",
        ),
        (
            &["kernel=gamma", "kernel_order=nan"],
            "kernel_order = NaN: must be a finite",
        ),
        (
            &["kernel=gamma"],
            "kernel = \"gamma\": this kernel needs kernel_order",
        ),
        (
            &["kernel_order=3"],
            "kernel_order = 3: kernel_order belongs to kernel = \"gamma\"",
        ),
        (&["kernel=window", "window=0"], "window = 0: "),
        (&["kernel=window", "window=-0.1"], "window = -0.1: "),
        (
            &["kernel=window", "window=0.6"],
            "window = 0.6: the window's width",
        ),
        (
            &["kernel=window", "window=inf"],
            "window = inf: must be a finite",
        ),
        (
            &["kernel=window", "kernel_order=2", "window=0.1"],
            "kernel_order = 2: ",
        ),
        (
            &["kernel=gamma", "kernel_order=2", "tau=0"],
            "tau = 0: a distributed delay",
        ),
        (
            &["kernel=gamma", "kernel_order=2", "tau_P=0.1"],
            "tau_P = 0.1: ",
        ),
        (&["M_max=0"], "M_max = 0: the torque limit"),
        (&["M_max=-5"], "M_max = -5: "),
        (&["M_max=nan"], "M_max = NaN: must be a finite"),
        (&["phi_0=-0.1"], "phi_0 = -0.1: the dead zone"),
        (&["phi_0=pi/2"], "phi_0 = 1.5707963267948966: "),
        (
            &["saturation=smooth"],
            "saturation = \"smooth\": a saturation shapes a torque limit",
        ),
    ];
    for (sets, want) in cases {
        let mut p = e1();
        let e = p
            .apply_overrides(sets)
            .and_then(|_| p.validate())
            .expect_err(&format!("{sets:?} accepted"));
        let msg = e.to_string();
        assert!(msg.starts_with(want), "{sets:?}: {msg}");
        assert!(!msg.contains('\n'), "{msg}");
    }
    let mut p = e1();
    let e = p
        .apply_override("kernel=lognormal")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "kernel: expected \"fixed\" or \"gamma\" or \"window\", found \"lognormal\""
    );
    let e = p.apply_override("saturation=soft").unwrap_err().to_string();
    assert_eq!(
        e,
        "saturation: expected \"hard\" or \"smooth\", found \"soft\""
    );
}

/// The controller in a TOML file: the `[controller]` table, read back by `to_toml`; a
/// controller key at the top level is misplaced, an unknown one named with its line.
#[test]
fn the_controller_table_of_a_parameter_file() {
    let mut p = e1();
    let set = p
        .apply_toml(
            "tau = 0.3\n[controller]\nkernel = \"gamma\"\nkernel_order = 4\nM_max = 40\n\
             saturation = \"smooth\"\nphi_0 = 0.01\n",
        )
        .unwrap();
    // in the file's table order (TOML tables are read sorted by key)
    assert_eq!(
        set,
        [
            "M_max",
            "kernel",
            "kernel_order",
            "phi_0",
            "saturation",
            "tau"
        ]
    );
    p.validate().unwrap();
    assert_eq!(p.kernel, Kernel::Gamma);
    assert_eq!(p.kernel_order, Some(4.0));
    assert_eq!(p.saturation, Saturation::Smooth);
    let text = p.to_toml();
    assert!(
        text.contains("[controller]\nkernel = \"gamma\"\nkernel_order = 4.0\n"),
        "{text}"
    );
    let mut back = Params::default();
    back.apply_toml(&text).unwrap();
    assert_eq!(back, p);
    // nothing set: the file is as before, no [controller] table
    assert!(!e1().to_toml().contains("controller"));
    let e = Params::default()
        .apply_toml("M_max = 3\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("`M_max` (line 1): the controller's keys belong to the table [controller]"),
        "{e}"
    );
    let e = Params::default()
        .apply_toml("[controller]\nkernel_ordr = 3\n")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "unknown key `controller.kernel_ordr` (line 2); did you mean `controller.kernel_order`?"
    );
    let e = Params::default()
        .apply_toml("[controller]\nkernel = 3\n")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "kernel: expected a name in quotes, found integer (line 2)"
    );
}

/// Every analysis that cannot take a distributed delay or limits refuses in one line
/// naming the analysis, the model and what is allowed; those that can, take them.
#[test]
fn analyses_refuse_what_they_cannot_take() {
    let g = gamma(&e1(), 2);
    let mut lim = e1();
    lim.M_max = Some(30.0);
    for a in Analysis::ALL {
        // the gamma kernel: also design (its mean-delay margin), the analyses made of
        // simulations (an ODE) and the Hopf normal form (the kernel's transfer function,
        // tests/all/hopf_laws.rs)
        let takes_kernel = matches!(
            a,
            Analysis::Stability
                | Analysis::Chart
                | Analysis::Simulate
                | Analysis::Hopf
                | Analysis::Design
                | Analysis::Basin
                | Analysis::Amplitude
                | Analysis::Ensemble
                | Analysis::FallMap
        );
        let takes_limits = matches!(
            a,
            Analysis::Stability
                | Analysis::Chart
                | Analysis::Simulate
                | Analysis::Basin
                | Analysis::Amplitude
                | Analysis::Ensemble
                | Analysis::FallMap
        );
        let variant_ok =
            wobble::capability::support(a, wobble::capability::Variant::undamped(DPD)).is_ok();
        if !variant_ok {
            continue;
        }
        match require(a, DPD, &g) {
            Ok(()) => assert!(takes_kernel, "{a}"),
            Err(e) => {
                assert!(!takes_kernel, "{a}");
                let m = e.to_string();
                assert!(
                    m.starts_with(&format!(
                        "{a}: model delayed-pd with a gamma kernel: derived for the fixed delay"
                    )),
                    "{m}"
                );
            }
        }
        match require(a, DPD, &lim) {
            Ok(()) => assert!(takes_limits, "{a}"),
            Err(e) => {
                assert!(!takes_limits, "{a}");
                let m = e.to_string();
                assert!(
                    m.starts_with(&format!("{a}: model delayed-pd with torque limits: ")),
                    "{m}"
                );
            }
        }
    }
    // a model that never reads the controller refuses its keys; damped trucks too
    let mut p = e1();
    p.M_max = Some(30.0);
    let e = ModelKind::Pd.build(&p).unwrap_err().to_string();
    assert!(
        e.starts_with("M_max = 30: the distributed delay and the torque limits belong to"),
        "{e}"
    );
    p.c_t = 1.0;
    let e = DPD.build(&p).unwrap_err().to_string();
    assert!(e.contains("undamped board only"), "{e}");
    // the one-delay closed forms refuse the kernel, naming it
    let e = wobble::linear::delayed_quasi_polynomial(&g)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("kernel_order = 2: "), "{e}");
}

/// Unset, nothing moves: the default parameters have the thesis's law, no note, and a
/// chart point of the gamma skater is its stability report's verdict and count.
#[test]
fn the_chart_of_a_distributed_delay_is_its_stability() {
    let p = gamma(&e1(), 5);
    let (cell, _) = wobble::sweep::evaluate(DPD, &p, None).unwrap();
    let s = stability(DPD, &p).unwrap();
    assert_eq!(cell.verdict, Some(s.verdict));
    assert_eq!(cell.unstable, s.unstable_root_count.map(|n| n as u32));
    assert_eq!(cell.abscissa, s.rightmost_roots[0].re);
    let law = e1().control_law().unwrap();
    assert_eq!(law.delay, Delay::Fixed { tau: 0.294 });
    assert!(!law.limits.any());
}
