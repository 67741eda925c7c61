//! The PD skater through a distributed reflex delay ([`crate::controller`]): a gamma
//! kernel of mean τ and order n, or a uniform window of width w centred on τ.
//!
//! # The characteristic function
//! In the plant/controller form of issue 27 the linearised skater is
//! D(λ) = λ² − α_g² + (s + aλ) C(λ), s = α_st² + α_V² θ_h, a = α_V θ_a, with the law's
//! transfer function C = (p + dλ) K(λ) ([`crate::controller::ControlLaw::transfer`]):
//! K = (1 + λτ/n)^{−n} (gamma) or e^{−λτ} sinh(λw/2)/(λw/2) (window). With K = e^{−λτ} it is
//! (3.4.8). Both kernels make the equation retarded (the module docs of
//! [`crate::controller`]): there is no neutral chain, and the report's chain is that of the
//! constant difference operator 1 (ratio 0).
//!
//! # Roots and count
//! Two independent computations, as for (3.4.8):
//! - the roots: starting values from D multiplied through to a quasi-polynomial — the
//!   polynomial (λ² − g)(1 + λτ/n)ⁿ + (s + aλ)(p + dλ) of degree n + 2 for the gamma kernel
//!   ([`wobble_spectrum::SkaterPlant::pd_gamma`], its roots by the companion matrix), the
//!   retarded λw·D for the window ([`wobble_spectrum::SkaterPlant::pd_window`], its roots by
//!   the collocated generator, with the spurious root λ = 0 of the multiplier dropped) —
//!   each refined by Newton's method on D itself (C from the law, unexpanded);
//! - the unstable count: the argument principle along the imaginary axis on D itself
//!   ([`wobble_spectrum::count_unstable_analytic`]), on the half-disc of radius Ω where
//!   the bound of [`root_radius`] proves that no root lies beyond.
//!
//! The verdict comes from the count and the roots' type, as for (3.4.8).

use super::{critical::Absent, Stability, StabilityError};
use super::{delayed_report, two_delays::skater_plant, Characteristic, CriticalValue};
use crate::controller::{ControlLaw, Delay};
use crate::params::Params;
use num_complex::Complex64;
use wobble_spectrum::{
    count_unstable_analytic, NeutralChain, Pseudospectral, PseudospectralOptions, RootCount,
    SkaterPlant,
};

/// D(λ), D′(λ) and the size of its terms (|λ|² + α_g² + |s + aλ||C|) for the plant and
/// the law.
pub fn characteristic(
    plant: &SkaterPlant,
    law: &ControlLaw,
    lambda: Complex64,
) -> (Complex64, Complex64, f64) {
    let (c, dc) = law.transfer(lambda);
    let q = plant.s + plant.a * lambda;
    let d = lambda * lambda - plant.g + q * c;
    let dd = 2.0 * lambda + plant.a * c + q * dc;
    (
        d,
        dd,
        lambda.norm_sqr() + plant.g.abs() + q.norm() * c.norm(),
    )
}

/// A radius Ω beyond which D has no root with Re λ ≥ 0 and |D/λ² − 1| ≤ 1/2 there: for
/// Re λ ≥ 0 the kernel obeys |K(λ)| ≤ κ(|λ|), κ(r) = min(1, (n/(rτ))ⁿ) for the gamma kernel
/// (|1 + λτ/n| ≥ max(1, |λ|τ/n)) and min(1, 2/(rw)) for the window (|e^{−λθ}| ≤ 1), so
/// |D/λ² − 1| ≤ B(r) = (α_g² + (|s| + |a|r)(|p| + |d|r)κ(r))/r², a product of positive
/// decreasing functions of r plus α_g²/r², hence decreasing, → 0 as r → ∞. Ω is the first
/// power of 2 with B(Ω) ≤ 1/2. `None` for a law without a kernel factor that decays.
pub fn root_radius(plant: &SkaterPlant, law: &ControlLaw) -> Option<f64> {
    let kappa = |r: f64| match law.delay {
        Delay::Gamma { tau, order } => (order as f64 / (r * tau)).powi(order as i32).min(1.0),
        Delay::Window { width, .. } => (2.0 / (r * width)).min(1.0),
        _ => f64::NAN,
    };
    let bound = |r: f64| {
        (plant.g.abs()
            + (plant.s.abs() + plant.a.abs() * r) * (law.p.abs() + law.d.abs() * r) * kappa(r))
            / (r * r)
    };
    let mut r = 1.0;
    for _ in 0..400 {
        let b = bound(r);
        if b.is_nan() {
            return None;
        }
        if b <= 0.5 {
            return Some(r);
        }
        r *= 2.0;
    }
    None
}

/// The unstable count of D (module docs): the argument principle on D itself.
pub fn count(plant: &SkaterPlant, law: &ControlLaw) -> Result<RootCount, StabilityError> {
    let omega = root_radius(plant, law).ok_or_else(|| {
        StabilityError::Spectrum(wobble_spectrum::SpectrumError::InvalidInput {
            field: "kernel".into(),
            value: f64::NAN,
            allowed: "a gamma kernel or a window (a kernel that decays along the axis)".into(),
        })
    })?;
    Ok(count_unstable_analytic(
        |l| characteristic(plant, law, l),
        2,
        omega,
    )?)
}

/// Newton's method on D from `z`: the root, if it converges (step below 1e-14 (1 + |λ|)
/// within 60 steps and |D| within 1e-8 of the size of its terms).
fn newton(plant: &SkaterPlant, law: &ControlLaw, mut z: Complex64) -> Option<Complex64> {
    for _ in 0..60 {
        let (d, dd, _) = characteristic(plant, law, z);
        if dd.norm() == 0.0 || !d.re.is_finite() || !d.im.is_finite() {
            return None;
        }
        let step = d / dd;
        z -= step;
        if step.norm() <= 1e-14 * (1.0 + z.norm()) {
            break;
        }
    }
    let (d, _, scale) = characteristic(plant, law, z);
    (d.norm() <= 1e-8 * scale && z.re.is_finite() && z.im.is_finite()).then_some(z)
}

/// The characteristic roots of D (module docs), refined on D, distinct, rightmost first.
pub fn roots(plant: &SkaterPlant, law: &ControlLaw) -> Result<Vec<Complex64>, StabilityError> {
    let guesses: Vec<Complex64> = match law.delay {
        Delay::Gamma { tau, order } => {
            let m = plant.pd_gamma(law.p, law.d, tau, order)?;
            m.terms()[0].poly.roots()?
        }
        Delay::Window { tau, width } => {
            let m = plant.pd_window(law.p, law.d, tau, width)?;
            let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
            let d0 = characteristic(plant, law, Complex64::new(0.0, 0.0));
            let genuine_zero = d0.0.norm() <= 1e-10 * d0.2;
            ps.spectrum_multi(&m)?
                .roots
                .iter()
                .map(|r| r.value)
                // the multiplier's spurious root λ = 0 (SkaterPlant::pd_window)
                .filter(|z| genuine_zero || z.norm() > 1e-6)
                .collect()
        }
        _ => Vec::new(),
    };
    let mut out: Vec<Complex64> = Vec::new();
    for g in guesses {
        let Some(z) = newton(plant, law, g) else {
            continue;
        };
        // real roots exactly real, conjugates both listed
        let z = if z.im.abs() <= 1e-12 * (1.0 + z.norm()) {
            Complex64::new(z.re, 0.0)
        } else {
            z
        };
        for w in [z, z.conj()] {
            if !out
                .iter()
                .any(|v| (v - w).norm() <= 1e-8 * (1.0 + w.norm()))
            {
                out.push(w);
            }
        }
    }
    super::sort_roots(&mut out);
    Ok(out)
}

/// The linear stability of the skater with a distributed delay (validated `p`, kernel
/// gamma or window): the roots and the count of the module docs, the verdict as for
/// (3.4.8), the closed forms of §3.4 absent (they solve the one-delay (3.4.8)), the static
/// ones (from D(0) = s p − α_g², as C(0) = p for every kernel of unit mass) kept, and the
/// delay margin the kernel's own ([`delay_margin`]).
pub(crate) fn stability(
    p: &Params,
    critical: Vec<CriticalValue>,
) -> Result<Stability, StabilityError> {
    let law = p.control_law()?;
    let (plant, _, _) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    let (kernel, order, width) = match law.delay {
        Delay::Gamma { order, .. } => ("gamma", Some(order), None),
        Delay::Window { width, .. } => ("window", None, Some(width)),
        _ => unreachable!("a distributed delay"),
    };
    let characteristic = Characteristic::Distributed {
        g: plant.g,
        s: plant.s,
        a: plant.a,
        p: law.p,
        d: law.d,
        kernel,
        tau: p.tau,
        order,
        width,
    };
    let roots = roots(&plant, &law)?;
    let count = count(&plant, &law)?;
    let critical = critical
        .into_iter()
        .map(|c| match c.key {
            "delay_margin" => kernel_delay_margin(p, c),
            _ => fixed_delay_only(c),
        })
        .collect();
    let real_root_forced = plant.s * law.p - plant.g < 0.0;
    let mut s = delayed_report(
        roots,
        None,
        count,
        real_root_forced,
        characteristic,
        NeutralChain::scalar(0.0, p.tau),
        critical,
    );
    s.notes.push(format!(
        "{}: the equation is retarded (the kernel decays along the imaginary axis), so it \
         has no neutral chain and no essential instability",
        law.describe()
    ));
    Ok(s)
}

/// The report's `delay_margin` with a kernel: [`delay_margin`], the smallest mean delay at
/// which a root reaches the axis with the kernel's shape kept, against the rider's τ.
fn kernel_delay_margin(p: &Params, c: CriticalValue) -> CriticalValue {
    let value = delay_margin(p);
    CriticalValue {
        key: c.key,
        meaning: "smallest mean delay at which a root crosses the imaginary axis, the \
                  kernel's shape (order n, or w/τ) kept [s]",
        distance: value.as_ref().ok().map(|v| ("tau", p.tau - v)),
        value,
    }
}

/// The critical values that hold with a distributed delay: the static ones (from D(0),
/// which no kernel of unit mass changes: s_t_c, V_c, P_c, p_sn, P_sn) and the group r;
/// every other is a closed form of the one-delay (3.4.8) and is absent, with the reason.
fn fixed_delay_only(mut c: CriticalValue) -> CriticalValue {
    const STATIC: [&str; 6] = ["s_t_c", "V_c", "P_c", "p_sn", "P_sn", "r"];
    if !STATIC.contains(&c.key) {
        c.value = Err(Absent(
            "a closed form of the fixed-delay equation (3.4.8); the reflex delay is distributed here"
                .into(),
        ));
        c.distance = None;
    }
    c
}

/// The largest mean delay \[s\] [`delay_margin`] looks for a crossing up to (a reflex delay
/// of 100 s is no rider's: [`crate::controller::MAX_TERM_DELAY`]).
pub const KERNEL_MARGIN_MAX: f64 = crate::controller::MAX_TERM_DELAY;

/// Samples of the crossing interval (0, ω₊] on which [`delay_margin`] looks for the sign
/// changes it refines (Chebyshev points, dense at both ends; `tests/all/design_distributed.rs`
/// checks the margin against 32 times as many over the design's box of gains).
pub const KERNEL_MARGIN_SAMPLES: usize = 96;

/// The delay margin of the PD skater through a distributed delay (a gamma kernel of order
/// n, or a uniform window): the smallest *mean* delay τ at which a characteristic root
/// reaches the imaginary axis as τ grows from 0 with the kernel's shape kept — the order n
/// of the gamma kernel (its spread τ/√n grows with τ), the ratio ρ = w/τ of the window
/// (the rider's own w/τ) — starting from the undelayed PD skater. What `wobble design`
/// maximises with a kernel (docs/controllers-distributed.md, "Design with a distributed
/// delay"). The kernel's shape is kept because a slower rider stretches the whole
/// distribution of his reflex delays, as the ray τ_P/τ_D of
/// [`super::two_delays::ray_margin`] keeps their ratio.
///
/// Absent, with the reason, when the law has no kernel, on damped trucks, when the PD
/// skater is not stable without delay, when |d̃| = |α_V θ_a d| ≥ 1 (below), and when no root
/// crosses up to [`KERNEL_MARGIN_MAX`].
///
/// # Derivation
/// In the plant/controller form (module docs) D(λ) = λ² − g + (s + aλ)(p + dλ)K(λ), g = α_g²,
/// s = α_st² + α_V²θ_h, a = α_V θ_a; with K = e^{−λτ} it is (3.4.8). A root λ = iω, ω > 0
/// (λ = 0 does not move: K(0) = 1, D(0) = sp − g of (3.4.10), > 0 when the PD skater is
/// stable), is K(iω) = H(ω) with the plant's
///
///   H(ω) = (ω² + g)/((s + iaω)(p + idω)) = |H(ω)| e^{−iψ(ω)},
///   ψ(ω) = atan2(aω, s) + atan2(dω, p)  (continuous in ω > 0),
///   1 − |H|² = Q(ω²)/((s² + a²ω²)(p² + d²ω²)),
///   Q(u) = (d̃² − 1)u² + (s²d² + a²p² − 2g)u + s²p² − g²,
///
/// Q being the crossing polynomial (3.4.16)–(3.4.18) of the fixed delay, in dimensional
/// form. With |d̃| < 1 and sp > g (3.4.11) Q has exactly one positive root u₊ = ω₊², the
/// fixed delay's crossing frequency (3.4.19), and |H(ω)| < 1 exactly for 0 ≤ ω < ω₊. Both
/// kernels have |K(iω)| < 1 for ω > 0, so every crossing has 0 < ω < ω₊.
///
/// **Gamma kernel**, K(iω) = (1 + ix)^{−n}, x = ωτ/n: the modulus (1 + x²)^{−n/2} = |H(ω)|
/// fixes τ in closed form,
///
///   x(ω) = √(|H(ω)|^{−2/n} − 1),  τ(ω) = n x(ω)/ω,
///
/// and the phase −n atan x = −ψ (mod 2π) is then an equation in ω alone,
///
///   h(ω) = n atan x(ω) − ψ(ω) = 2πk,  k ∈ ℤ (0 < n atan x < nπ/2: finitely many k).
///
/// As n → ∞ the root moves to ω₊ and n x → ωτ = ψ(ω₊) + 2πk: the fixed delay's (3.4.23).
///
/// **Uniform window** of width w = ρτ, K(iω) = e^{−iωτ} sinc(ωw/2), sinc z = sin z/z real:
/// with u = ωτ the phase fixes u up to the sign of the sinc, u = ψ(ω) + πk, and the
/// modulus is then an equation in ω alone,
///
///   g_k(ω) = sinc(ρ(ψ(ω) + πk)/2) − (−1)ᵏ |H(ω)| = 0,  τ = (ψ(ω) + πk)/ω > 0;
///
/// as |sinc z| ≤ min(1, 1/|z|), only k with ψ + πk ≤ 2/(ρ |H|) can hold a root.
///
/// Each equation is sampled at [`KERNEL_MARGIN_SAMPLES`] Chebyshev points of (0, ω₊]
/// (h once, g_k for each k from the least with τ > 0, k stopping once (min ψ + πk)/ω₊
/// exceeds the smallest τ found or the sinc bound rules every larger k out); every sign
/// change of h − 2πk or g_k between two samples is refined (Illinois' regula falsi to the
/// last bits of ω) and gives a τ; the margin is the smallest. A branch that touches a
/// level between two samples can be missed; the test against 32 times as many samples
/// found none over the design's box of gains.
///
/// **Why the count starts at 0.** The margin counts crossings from τ = 0+, so it needs the
/// skater with a very short kernel to be the stable PD skater. Its bounded roots tend to
/// the PD skater's (K(λ) → 1 on compact sets); roots of size 1/τ solve, to leading order,
/// λ²(1 + d̃K₁(λτ)) = 0 with K₁ the kernel of unit mean, and |K₁(z)| ≤ 1 for Re z ≥ 0 (a
/// mean of |e^{−zθ}| ≤ 1), so with |d̃| < 1 none lies in the closed right half-plane.
/// With |d̃| ≥ 1 they can (the gamma kernel's solve (1 + z)ⁿ = −d̃, z = λτ/n: at order 3
/// with d̃ > 8 one has Re z > 0), which this derivation does not follow: absent there (the
/// design's box keeps |d̃| < 1 anyway).
pub fn delay_margin(p: &Params) -> super::Critical {
    delay_margin_sampled(p, KERNEL_MARGIN_SAMPLES)
}

/// [`delay_margin`] with `samples` Chebyshev samples of (0, ω₊] instead of
/// [`KERNEL_MARGIN_SAMPLES`] (at least 8): what the test of the default against a finer
/// scan calls.
pub fn delay_margin_sampled(p: &Params, samples: usize) -> super::Critical {
    use super::critical::Absent;
    if p.c_t > 0.0 {
        return Err(Absent(
            "a distributed delay is derived for the undamped board only (c_t = 0)".into(),
        ));
    }
    let law = p.control_law().map_err(|e| Absent(e.to_string()))?;
    let (plant, pp, d) = skater_plant(p).ok_or_else(|| Absent("needs s_t > 0".into()))?;
    let kernel = match law.delay {
        Delay::Gamma { order, .. } => Shape::Gamma(order as f64),
        Delay::Window { tau, width } if tau > 0.0 => Shape::Window(width / tau),
        _ => {
            return Err(Absent(
                "not a distributed delay (the fixed delay's margin is linear::delay_margin)".into(),
            ))
        }
    };
    let dt = plant.a * d;
    if dt.abs() >= 1.0 {
        return Err(Absent(format!(
            "|d̃| = {} ≥ 1: the kernel's delay margin is derived for |d̃| < 1 (the roots a \
             short kernel sends to infinity are then stable)",
            crate::fmt::num(dt.abs())
        )));
    }
    super::pd_stable_without_delay(p)?;
    let c = Crossing::new(&plant, pp, d).ok_or_else(|| {
        Absent("the crossing polynomial Q of (3.4.17) has no positive root".into())
    })?;
    let best = match kernel {
        Shape::Gamma(n) => c.gamma_margin(n, samples.max(8)),
        Shape::Window(rho) => c.window_margin(rho, samples.max(8)),
    };
    if best.is_finite() && best <= KERNEL_MARGIN_MAX {
        Ok(best)
    } else {
        Err(Absent(format!(
            "no root crosses the imaginary axis up to a mean delay of {} s ({})",
            crate::fmt::num(KERNEL_MARGIN_MAX),
            law.describe()
        )))
    }
}

/// The kernel's shape, kept as the mean delay grows: the gamma order n, the window's w/τ.
#[derive(Debug, Clone, Copy)]
enum Shape {
    Gamma(f64),
    Window(f64),
}

/// The plant's crossing data of [`delay_margin`]'s derivation at gains (p, d).
struct Crossing {
    g: f64,
    s: f64,
    a: f64,
    p: f64,
    d: f64,
    /// Q(u) = q2 (u − u₊)(u − u₋).
    q2: f64,
    u_plus: f64,
    u_minus: f64,
}

/// The plant's values at one frequency ω ∈ (0, ω₊]: ψ(ω), ln|H|² and |H|.
#[derive(Debug, Clone, Copy)]
struct AtOmega {
    omega: f64,
    psi: f64,
    ln_h2: f64,
    h: f64,
}

impl Crossing {
    fn new(plant: &SkaterPlant, p: f64, d: f64) -> Option<Crossing> {
        let (g, s, a) = (plant.g, plant.s, plant.a);
        let q2 = a * a * d * d - 1.0;
        let q1 = s * s * d * d + a * a * p * p - 2.0 * g;
        let q0 = s * s * p * p - g * g;
        if !(q2 < 0.0 && q0 > 0.0) {
            return None;
        }
        // the roots of q2 u² + q1 u + q0 without cancellation; q0/q2 < 0: one of each sign
        let disc = q1 * q1 - 4.0 * q2 * q0;
        let sgn = if q1 >= 0.0 { 1.0 } else { -1.0 };
        let t = -0.5 * (q1 + sgn * disc.sqrt());
        let (r1, r2) = (t / q2, q0 / t);
        let (u_plus, u_minus) = if r1 > 0.0 { (r1, r2) } else { (r2, r1) };
        (u_plus > 0.0 && u_plus.is_finite()).then_some(Crossing {
            g,
            s,
            a,
            p,
            d,
            q2,
            u_plus,
            u_minus,
        })
    }

    fn omega_plus(&self) -> f64 {
        self.u_plus.sqrt()
    }

    fn at(&self, omega: f64) -> AtOmega {
        let u = omega * omega;
        let den = (self.s * self.s + self.a * self.a * u) * (self.p * self.p + self.d * self.d * u);
        // 1 − |H|² = Q(u)/den, factored so that it is exact near u₊
        let one_minus = (self.q2 * (u - self.u_plus) * (u - self.u_minus) / den).clamp(0.0, 1.0);
        let ln_h2 = (-one_minus).ln_1p();
        AtOmega {
            omega,
            psi: (self.a * omega).atan2(self.s) + (self.d * omega).atan2(self.p),
            ln_h2,
            h: (1.0 - one_minus).sqrt(),
        }
    }

    /// The samples of (0, ω₊]: Chebyshev points ω₊(1 − cos(πj/m))/2, j = 1..m, after
    /// ω₊·10⁻⁹ (standing in for ω → 0+, where τ → ∞).
    fn samples(&self, m: usize) -> Vec<AtOmega> {
        let w = self.omega_plus();
        std::iter::once(1e-9 * w)
            .chain((1..=m).map(|j| {
                if j == m {
                    w
                } else {
                    0.5 * w * (1.0 - (std::f64::consts::PI * j as f64 / m as f64).cos())
                }
            }))
            .map(|o| self.at(o))
            .collect()
    }

    /// x(ω) of the gamma kernel of order n: √(|H|^{−2/n} − 1).
    fn gamma_x(v: &AtOmega, n: f64) -> f64 {
        (-v.ln_h2 / n).exp_m1().max(0.0).sqrt()
    }

    /// The smallest crossing τ of the gamma kernel of order n (∞: none).
    fn gamma_margin(&self, n: f64, m: usize) -> f64 {
        let two_pi = 2.0 * std::f64::consts::PI;
        let h = |v: &AtOmega| n * Self::gamma_x(v, n).atan() - v.psi;
        let vs = self.samples(m);
        let hs: Vec<f64> = vs.iter().map(h).collect();
        let mut best = f64::INFINITY;
        for j in 1..vs.len() {
            let (h0, h1) = (hs[j - 1], hs[j]);
            let mut k = (h0.min(h1) / two_pi).ceil();
            while two_pi * k <= h0.max(h1) {
                let level = two_pi * k;
                let f = |o: f64| h(&self.at(o)) - level;
                let o = refine(&f, vs[j - 1].omega, vs[j].omega, h0 - level, h1 - level);
                let x = Self::gamma_x(&self.at(o), n);
                let tau = n * x / o;
                if tau > 0.0 && tau < best {
                    best = tau;
                }
                k += 1.0;
            }
        }
        best
    }

    /// The smallest crossing τ of the window of width ρτ (∞: none).
    fn window_margin(&self, rho: f64, m: usize) -> f64 {
        let pi = std::f64::consts::PI;
        let sinc = |z: f64| if z == 0.0 { 1.0 } else { z.sin() / z };
        let vs = self.samples(m);
        let psi_min = vs.iter().map(|v| v.psi).fold(f64::INFINITY, f64::min);
        let psi_max = vs.iter().map(|v| v.psi).fold(f64::NEG_INFINITY, f64::max);
        // |H| ≥ g/|(s + iaω₊)(p + idω₊)| on (0, ω₊]: |sinc z| ≤ 1/|z| rules out u > 2/(ρ·that)
        let u2 = self.u_plus;
        let h_low = self.g
            / ((self.s * self.s + self.a * self.a * u2) * (self.p * self.p + self.d * self.d * u2))
                .sqrt();
        let u_max = 2.0 / (rho * h_low);
        let w_plus = self.omega_plus();
        let mut best = f64::INFINITY;
        // the least k with u = ψ + πk > 0 somewhere
        let mut k = (-psi_max / pi).floor() + 1.0;
        loop {
            let floor_tau = (psi_min + pi * k) / w_plus;
            if floor_tau > best.min(KERNEL_MARGIN_MAX) || psi_min + pi * k > u_max {
                break;
            }
            let sign = if (k as i64).rem_euclid(2) == 0 {
                1.0
            } else {
                -1.0
            };
            let gk = |v: &AtOmega| {
                let u = v.psi + pi * k;
                (u > 0.0).then(|| sinc(0.5 * rho * u) - sign * v.h)
            };
            let gs: Vec<Option<f64>> = vs.iter().map(gk).collect();
            for j in 1..vs.len() {
                let (Some(g0), Some(g1)) = (gs[j - 1], gs[j]) else {
                    continue;
                };
                if g0 == 0.0 || (g0 < 0.0) != (g1 < 0.0) {
                    let f = |o: f64| gk(&self.at(o)).unwrap_or(f64::NAN);
                    let o = refine(&f, vs[j - 1].omega, vs[j].omega, g0, g1);
                    let tau = (self.at(o).psi + pi * k) / o;
                    if tau > 0.0 && tau < best {
                        best = tau;
                    }
                }
            }
            k += 1.0;
        }
        best
    }
}

/// A root of `f` in [a, b] from the values fa, fb of opposite signs (or one of them 0):
/// Illinois' regula falsi, to the last bits of the bracket (at most 200 steps).
fn refine(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut side = 0i8;
    for _ in 0..200 {
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        if (b - a).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
            break;
        }
        let fc = f(c);
        if fc == 0.0 || fc.is_nan() {
            return c;
        }
        if (fc < 0.0) == (fb < 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    let c = (a * fb - b * fa) / (fb - fa);
    if c > a.min(b) && c < a.max(b) {
        c
    } else {
        0.5 * (a + b)
    }
}
