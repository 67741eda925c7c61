//! The skater's own controller through the public API (issue 27, docs/controllers-distributed.md):
//! the delayed PD law seen through a gamma kernel and a uniform window, its transfer
//! function C(λ), the critical mean delay of each against the fixed delay, and a run with a
//! torque limit; then user laws through the `Controller` trait: a three-term linear law
//! and a nonlinear one (PD with a cubic stiffening).
//!
//! `cargo run --release -p wobble --example own_controller`

use num_complex::Complex64;
use std::sync::Arc;
use wobble::controller::{
    Controller, Kernel, LawError, Saturation, Sensed, Signal, Term, TermsLaw,
};
use wobble::linear::law::stability_with;
use wobble::linear::stability;
use wobble::simulate::{Ending, SimProblem};
use wobble::{cases, ModelKind, Params};

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The smallest mean delay τ in [lo, hi] at which a root of `at(τ)` enters the right
/// half-plane (bisection on the unstable count to 1e-7 s; `at(lo)` stable), or `None` when
/// `at(hi)` is still stable.
fn critical_delay(at: impl Fn(f64) -> Params, mut lo: f64, mut hi: f64) -> Result<Option<f64>> {
    let unstable = |tau: f64| -> Result<bool> {
        Ok(stability(ModelKind::DelayedPd, &at(tau))?.unstable_root_count != Some(0))
    };
    assert!(!unstable(lo)?, "unstable at τ = {lo}");
    if !unstable(hi)? {
        return Ok(None);
    }
    while hi - lo > 1e-7 {
        let mid = 0.5 * (lo + hi);
        if unstable(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(0.5 * (lo + hi)))
}

pub fn main() -> Result<()> {
    let e1 = cases::get("E.1")?.params;
    let with = |kernel: Kernel, tau: f64| -> Params {
        let mut p = e1;
        p.tau = tau;
        p.kernel = kernel;
        match kernel {
            Kernel::Gamma => p.kernel_order = Some(3.0),
            Kernel::Window => p.window = Some(0.2),
            _ => {}
        }
        p
    };
    for kernel in [Kernel::Fixed, Kernel::Gamma, Kernel::Window] {
        let p = with(kernel, e1.tau);
        p.validate()?;
        let law = p.control_law()?;
        let s = stability(ModelKind::DelayedPd, &p)?;
        let (c, _) = law.transfer(num_complex::Complex64::new(0.0, 5.0));
        println!(
            "{}: {} at τ = {} s, rightmost root {:.5}, |C(5i)| = {:.5}",
            law.describe(),
            s.verdict.name(),
            e1.tau,
            s.rightmost_roots[0],
            c.norm(),
        );
    }
    // the critical mean delay of Table E.1's skater through each kernel
    println!("critical mean delay τ_c (E.1: V = 2 m/s, P = 50 N m, D = 20 N m s):");
    let mut rows: Vec<(String, Params)> = [1.0, 2.0, 5.0, 20.0]
        .iter()
        .map(|&n| {
            let mut p = e1;
            p.kernel = Kernel::Gamma;
            p.kernel_order = Some(n);
            (format!("gamma n = {n}"), p)
        })
        .collect();
    rows.push(("fixed (gamma n = ∞)".into(), e1));
    for w in [0.1, 0.2, 0.3] {
        let mut p = e1;
        p.kernel = Kernel::Window;
        p.window = Some(w);
        rows.push((format!("window w = {w} s"), p));
    }
    for (name, base) in rows {
        let at = |tau: f64| Params { tau, ..base };
        let lo = base.window.map_or(0.05, |w| 0.5 * w + 1e-3);
        match critical_delay(at, lo, 5.0)? {
            Some(t) => println!("  {name:<22} τ_c = {t:.5} s"),
            None => println!("  {name:<22} stable for every τ ≤ 5 s"),
        }
    }
    // a push the skater survives, and the same push with a torque limit of 8 N m
    let mut p = e1;
    // half the largest push σ(0) the unlimited skater survives (the basin's bisection)
    let safe = wobble::basin::safe_push(ModelKind::DelayedPd, &e1, &Default::default())?;
    p.initial.sigma = 0.5 * safe.safe;
    for m_max in [None, Some(8.0)] {
        p.M_max = m_max;
        p.saturation = Saturation::Smooth;
        if m_max.is_none() {
            p.saturation = Saturation::Hard;
        }
        let sim = SimProblem::new(ModelKind::DelayedPd, &p)
            .t_end(20.0)
            .solve()?;
        let peak = sim
            .sample(2001)?
            .m_c
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        println!(
            "σ(0) = {:.4} rad/s (safe push {:.4}), M_max = {}: {} (peak |M_c| = {peak:.2} N m)",
            p.initial.sigma,
            safe.safe,
            m_max.map_or("none".to_string(), |m| format!("{m} N m (smooth)")),
            match sim.ending {
                Ending::Fell { t } => format!("falls at t = {t:.3} s"),
                e => e.name().to_string(),
            }
        );
    }
    user_laws(&e1)
}

/// A law of your own: PD through one delay with a cubic stiffening k φ(t − τ)³ — a
/// nonlinear torque the trait's `torque` gives, its linear part C(λ) = (p + dλ) e^{−λτ}
/// (the cubic has none) the one the linear analysis sees.
#[derive(Debug)]
struct Stiffening {
    p: f64,
    d: f64,
    k: f64,
    tau: f64,
}

impl Controller for Stiffening {
    fn describe(&self) -> String {
        format!("PD with a cubic stiffening k = {}", self.k)
    }
    fn transfer(&self, l: Complex64) -> (Complex64, Complex64) {
        let e = (-l * self.tau).exp();
        let g = self.p + self.d * l;
        (g * e, self.d * e - self.tau * g * e)
    }
    fn quasi_polynomial(&self) -> Option<Vec<(Vec<f64>, f64)>> {
        Some(vec![(vec![self.p, self.d], self.tau)])
    }
    fn lags(&self) -> Vec<f64> {
        vec![self.tau]
    }
    fn torque(&self, _t: f64, at: &[Sensed]) -> std::result::Result<f64, LawError> {
        let s = at[0];
        Ok(self.p * s.phi + self.d * s.sigma + self.k * s.phi.powi(3))
    }
    // the rate is left to the trait's default: a central difference along the lagged motion
}

/// The user laws of issue 27: a three-term linear law (a slower second position loop on
/// top of separate delays) through stability and simulate, and the stiffening law above.
fn user_laws(e1: &Params) -> Result<()> {
    println!("user laws (E.1's plant, P = 50 N m, D = 20 N m s):");
    for slow in [0.0, 40.0, 100.0] {
        let law = TermsLaw::from_torque_gains(
            &[
                Term {
                    gain: e1.P,
                    signal: Signal::Phi,
                    delay: 0.12,
                },
                Term {
                    gain: e1.D,
                    signal: Signal::Sigma,
                    delay: 0.25,
                },
                Term {
                    gain: slow,
                    signal: Signal::Phi,
                    delay: 0.6,
                },
            ],
            e1.s_t,
        )?;
        let s = stability_with(e1, &law)?;
        let mut p = *e1;
        p.initial.sigma = 0.01;
        let sim = SimProblem::new(ModelKind::DelayedPd, &p)
            .t_end(10.0)
            .controller(Arc::new(law.clone()))
            .solve()?;
        println!(
            "  {}: {}, rightmost root {:.4}, unstable roots {:?}; simulated: {}",
            law.describe(),
            s.verdict.name(),
            s.rightmost_roots[0],
            s.unstable_root_count,
            sim.outcome().label()
        );
    }
    let mut p = *e1;
    p.initial.sigma = 0.5;
    for k in [0.0, 20.0] {
        let law = Stiffening {
            p: e1.P / e1.s_t,
            d: e1.D / e1.s_t,
            k,
            tau: e1.tau,
        };
        let sim = SimProblem::new(ModelKind::DelayedPd, &p)
            .t_end(10.0)
            .controller(Arc::new(law))
            .solve()?;
        println!(
            "  PD + cubic k = {k}: σ(0) = 0.5 rad/s, max |φ| = {:.4} rad, {}",
            sim.max_abs_phi(),
            sim.outcome().label()
        );
    }
    Ok(())
}
