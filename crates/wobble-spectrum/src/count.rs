//! Counting roots of `D(λ) = P(λ) + Q(λ)e^{−λτ}` in the open right half-plane without any
//! eigenvalue solver: the argument principle along the imaginary axis.

use crate::error::{Result, SpectrumError};
use crate::poly::{horner, quadratic_roots, Poly};
use crate::quasi::QuasiPolynomial;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Relative size `|D(iω)| / scale(iω)` below which a point of the imaginary axis is
/// reported as a root (marginal case).
pub const MARGINAL_TOL: f64 = 1e-10;

/// Outcome of a root count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootCount {
    /// No root on the imaginary axis; this many roots (with multiplicity) have `Re λ > 0`.
    Exact(usize),
    /// A root lies on the imaginary axis (to within [`MARGINAL_TOL`]) at `λ = ±iω`,
    /// `ω ≥ 0`; the count is not defined.
    Marginal {
        /// The frequency of the axis root (0 for `λ = 0`).
        omega: f64,
    },
}

impl RootCount {
    /// The number of unstable roots, or `None` in the marginal case.
    pub fn unstable(self) -> Option<usize> {
        match self {
            RootCount::Exact(n) => Some(n),
            RootCount::Marginal { .. } => None,
        }
    }
}

/// Up to `SMALL` items on the stack, more on the heap.
#[derive(Debug, Clone)]
pub(crate) struct SmallBuf<T: Copy + Default> {
    small: [T; 4],
    len: usize,
    heap: Vec<T>,
}

impl<T: Copy + Default> SmallBuf<T> {
    fn new() -> Self {
        Self {
            small: [T::default(); 4],
            len: 0,
            heap: Vec::new(),
        }
    }
    fn push(&mut self, v: T) {
        if self.heap.is_empty() && self.len < 4 {
            self.small[self.len] = v;
            self.len += 1;
        } else {
            if self.heap.is_empty() {
                self.heap.extend_from_slice(&self.small[..self.len]);
            }
            self.heap.push(v);
        }
    }
    pub(crate) fn as_slice(&self) -> &[T] {
        if self.heap.is_empty() {
            &self.small[..self.len]
        } else {
            &self.heap
        }
    }
    fn as_mut_slice(&mut self) -> &mut [T] {
        if self.heap.is_empty() {
            &mut self.small[..self.len]
        } else {
            &mut self.heap
        }
    }
}

/// Roots of the (trimmed) ascending coefficients `c`.
fn roots_of(c: &[f64]) -> Result<SmallBuf<Complex64>> {
    let mut out = SmallBuf::new();
    match c.len() {
        0 | 1 => {}
        2 => out.push(Complex64::new(-c[0] / c[1], 0.0)),
        3 => {
            let (a, b) = quadratic_roots(c[2], c[1], c[0]);
            out.push(a);
            out.push(b);
        }
        _ => {
            for r in Poly::new(c.to_vec())?.roots()? {
                out.push(r);
            }
        }
    }
    Ok(out)
}

/// Ascending coefficients (in `s = ω²`) of `W(s) = |P(iω)|² − |Q(iω)|²`.
fn crossing_polynomial(p: &[f64], q: &[f64], out: &mut [f64]) {
    // P(λ)P(−λ) = Σ_k e_k λ^{2k}; λ^{2k} = (iω)^{2k} = (−s)^k.
    for v in out.iter_mut() {
        *v = 0.0;
    }
    for (sign, c) in [(1.0, p), (-1.0, q)] {
        for (i, &a) in c.iter().enumerate() {
            for (j, &b) in c.iter().enumerate() {
                if (i + j) % 2 == 0 {
                    let k = (i + j) / 2;
                    let alt = if j % 2 == 0 { 1.0 } else { -1.0 };
                    let altk = if k % 2 == 0 { 1.0 } else { -1.0 };
                    out[k] += sign * a * b * alt * altk;
                }
            }
        }
    }
}

/// Positive real roots `s > 0` of the ascending coefficients `w`, as `ω = √s`, sorted.
fn positive_frequencies(w: &[f64]) -> Result<SmallBuf<f64>> {
    let mut len = w.len();
    while len > 0 && w[len - 1] == 0.0 {
        len -= 1;
    }
    let w = &w[..len];
    let mut out = SmallBuf::new();
    match w.len() {
        0 | 1 => {}
        2 => {
            let s = -w[0] / w[1];
            if s > 0.0 {
                out.push(s.sqrt());
            }
        }
        3 => {
            let (a, b, c) = (w[2], w[1], w[0]);
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                let (r1, r2) = quadratic_roots(a, b, c);
                for r in [r1.re, r2.re] {
                    if r > 0.0 {
                        out.push(r.sqrt());
                    }
                }
            } else if -disc <= 1e-12 * (b * b + (4.0 * a * c).abs()) {
                // Tangency blurred by rounding: keep the double root, it may be an axis root.
                let r = -b / (2.0 * a);
                if r > 0.0 {
                    out.push(r.sqrt());
                }
            }
        }
        _ => {
            for r in Poly::new(w.to_vec())?.roots()? {
                if r.re > 0.0 && r.im.abs() <= 1e-7 * r.norm() {
                    out.push(r.re.sqrt());
                }
            }
        }
    }
    out.as_mut_slice().sort_by(|a, b| a.total_cmp(b));
    Ok(out)
}

/// Continuous-in-ω argument of `iω − z`: branch `(−π/2, π/2)` for `Re z < 0`,
/// `(π/2, 3π/2)` for `Re z > 0`; both tend to `π/2` as `ω → ∞`.
#[inline]
pub(crate) fn arg_c(omega: f64, z: Complex64) -> f64 {
    let a = (omega - z.im).atan2(-z.re);
    if z.re > 0.0 && a < 0.0 {
        a + 2.0 * PI
    } else {
        a
    }
}

struct Ctx {
    tau: f64,
    zp: SmallBuf<Complex64>,
    zq: SmallBuf<Complex64>,
}

/// `P(iω)`, `Q(iω)` and `e^{−iωτ}` at one end point of the intervals of [`count_detail`],
/// computed once and shared by the marginal test and both branches (the same expressions
/// as [`QuasiPolynomial::eval`], so the same numbers).
#[derive(Clone, Copy, Default)]
struct AxisPoint {
    omega: f64,
    pv: Complex64,
    qv: Complex64,
    e: Complex64,
}

impl AxisPoint {
    fn new(p: &[f64], q: &[f64], tau: f64, omega: f64) -> Self {
        let iw = Complex64::new(0.0, omega);
        AxisPoint {
            omega,
            pv: horner(p, iw),
            qv: horner(q, iw),
            e: Complex64::from_polar(1.0, -omega * tau),
        }
    }
}

impl Ctx {
    /// Branch of arg D(iω) valid where |P(iω)| ≥ |Q(iω)|.
    fn branch_p(&self, a: &AxisPoint) -> f64 {
        let f = (Complex64::new(1.0, 0.0) + a.qv / a.pv * a.e).arg();
        self.zp
            .as_slice()
            .iter()
            .map(|&z| arg_c(a.omega, z))
            .sum::<f64>()
            + f
    }
    /// Branch of arg D(iω) (up to a constant) valid where |Q(iω)| ≥ |P(iω)|.
    fn branch_q(&self, a: &AxisPoint) -> f64 {
        let e = Complex64::from_polar(1.0, a.omega * self.tau);
        let f = (Complex64::new(1.0, 0.0) + a.pv / a.qv * e).arg();
        self.zq
            .as_slice()
            .iter()
            .map(|&z| arg_c(a.omega, z))
            .sum::<f64>()
            - a.omega * self.tau
            + f
    }
}

/// Number of roots of `D(λ) = P(λ) + Q(λ)e^{−λτ}` with `Re λ > 0`.
///
/// # Method
/// Argument principle on the boundary of a large right half-disc. Because `|q_n/p_n| < 1`,
/// the arc contributes exactly what is needed to anchor the argument at `ω → ∞`, which gives
/// `π · N = φ(0)`, where `φ` is the continuous argument of `D(iω)/p_n` on `[0, ∞)` fixed by
/// `φ(ω) − Σ_j arg(iω − z_j) − Arg(1 + Q/P·e^{−iωτ}) → 0` (`z_j` the roots of `P`).
///
/// `φ` is tracked in closed form, not by sampling: the half-line splits at the crossing
/// frequencies, the positive zeros of `W(ω²) = |P(iω)|² − |Q(iω)|²` (a polynomial of degree
/// `deg P` in `ω²`; for the second-order skateboard form a quadratic, cf. thesis
/// (3.4.16)–(3.4.19)). Where `|P| > |Q|`, `arg D = Σ arg(iω − z_j^P) + Arg(1 + (Q/P)e^{−iωτ})`
/// with the second term a principal value (its argument stays in the right half-plane);
/// where `|Q| > |P|`, `arg D = Σ arg(iω − z_j^Q) − ωτ + Arg(1 + (P/Q)e^{iωτ})`. Summing the
/// changes interval by interval from `∞` down to `0` gives `φ(0)`. This is equivalent to
/// Stépán's formula (which reads the same changes off the zeros of `Re D(iω)` and the signs
/// of `Im D(iω)` there), but needs only the roots of `P`, `Q` and `W`: closed forms up to
/// degree 2, companion eigenvalues above.
///
/// Roots on the axis are where `|P| = |Q|` and the phases match, so the crossing
/// frequencies and `ω = 0` are checked: `|D(iω)| ≤` [`MARGINAL_TOL`]`·scale` reports
/// [`RootCount::Marginal`].
///
/// ## Requirements
/// The difference operator must be stable, `|q_n/p_n| < 1` when `deg Q = deg P`
/// ([`SpectrumError::UnstableDifferenceOperator`] otherwise: the count is then infinite or
/// undefined). Any `τ ≥ 0`.
///
/// ## Reference
/// G. Stépán, *Retarded Dynamical Systems: Stability and Characteristic Functions*,
/// Longman 1989, ch. 2 (the root-counting theorem for retarded and neutral
/// quasi-polynomials); K. Walton, J. E. Marshall, *Direct method for TDS stability
/// analysis*, IEE Proc. D 134 (1987) (crossing frequencies from `|P| = |Q|`).
pub fn count_unstable(d: &QuasiPolynomial) -> Result<RootCount> {
    Ok(count_detail(d)?.0)
}

/// Number of roots of `D` with `Re λ > σ` ([`count_unstable`] of `μ ↦ D(σ + μ)`).
///
/// ## Requirements
/// As [`count_unstable`], and `σ > ln|q_n/p_n|/τ` (right of the neutral chain), otherwise
/// the shifted difference operator is not stable and an error is returned.
pub fn count_right_of(d: &QuasiPolynomial, sigma: f64) -> Result<RootCount> {
    Ok(count_detail(&d.shifted(sigma)?)?.0)
}

/// The crossing frequencies `ω > 0` at which `|P(iω)| = |Q(iω)|`, ascending: the only
/// frequencies at which a root can sit on the imaginary axis.
///
/// # Method
/// `W(ω²) = P(iω)P(−iω) − Q(iω)Q(−iω)` is a real polynomial in `s = ω²` of degree
/// `deg P`; its positive real roots are returned as `√s`. Degree ≤ 2 (the skateboard form:
/// the quadratic of thesis (3.4.16)–(3.4.19)) in closed form, higher degrees through
/// [`Poly::roots`] keeping roots with `|Im s| ≤ 10⁻⁷|s|`.
///
/// ## Requirements
/// None beyond a valid [`QuasiPolynomial`].
///
/// ## Reference
/// K. Walton, J. E. Marshall, *Direct method for TDS stability analysis*, IEE Proc. D 134
/// (1987) 101–107; thesis §3.4.2.
pub fn crossing_frequencies(d: &QuasiPolynomial) -> Result<Vec<f64>> {
    let p = d.p().coeffs();
    let q = d.q().coeffs();
    let mut w = vec![0.0; p.len().max(q.len())];
    crossing_polynomial(p, q, &mut w);
    Ok(positive_frequencies(&w)?.as_slice().to_vec())
}

pub(crate) fn count_detail(d: &QuasiPolynomial) -> Result<(RootCount, SmallBuf<f64>)> {
    let p = d.p().coeffs();
    let q = d.q().coeffs();
    let tau = d.tau();
    let n = p.len() - 1;
    let ratio = d.neutral_ratio().abs();
    if ratio >= 1.0 {
        return Err(SpectrumError::UnstableDifferenceOperator { ratio });
    }
    // W(s), degree ≤ n.
    let mut wbuf = [0.0f64; 8];
    let mut wheap;
    let w: &mut [f64] = if n < 8 {
        &mut wbuf[..=n]
    } else {
        wheap = vec![0.0; n + 1];
        &mut wheap
    };
    crossing_polynomial(p, q, w);
    let freqs = positive_frequencies(w)?;

    // the end points of the intervals: ω = 0 and the crossing frequencies, each evaluated
    // once (index 0 is ω = 0, index k + 1 the k-th frequency)
    let mut pts: SmallBuf<AxisPoint> = SmallBuf::new();
    pts.push(AxisPoint::new(p, q, tau, 0.0));
    for &om in freqs.as_slice() {
        pts.push(AxisPoint::new(p, q, tau, om));
    }
    let pts = pts.as_slice();
    // |D(iω)| ≤ MARGINAL_TOL · scale: a root on the axis (D = P + Q e^{−iωτ} as D.eval)
    let marginal_at = |a: &AxisPoint| -> bool {
        (a.pv + a.qv * a.e).norm() <= MARGINAL_TOL * d.scale(Complex64::new(0.0, a.omega))
    };
    for a in pts {
        if marginal_at(a) {
            return Ok((RootCount::Marginal { omega: a.omega }, freqs));
        }
    }
    let ctx = Ctx {
        tau,
        zp: roots_of(p)?,
        zq: roots_of(q)?,
    };
    // A root of P on the axis inside a |P| ≥ |Q| interval means D ≈ 0 there too.
    for &z in ctx.zp.as_slice() {
        if z.re.abs() <= 1e-9 * (1.0 + z.norm())
            && z.im >= 0.0
            && marginal_at(&AxisPoint::new(p, q, tau, z.im))
        {
            return Ok((RootCount::Marginal { omega: z.im }, freqs));
        }
    }
    // the change of the argument interval by interval, from the top frequency down to 0;
    // each branch at each end point evaluated at most once
    let f = freqs.as_slice();
    let mut bp: SmallBuf<Option<f64>> = SmallBuf::new();
    let mut bq: SmallBuf<Option<f64>> = SmallBuf::new();
    for _ in pts {
        bp.push(None);
        bq.push(None);
    }
    let (bp, bq) = (bp.as_mut_slice(), bq.as_mut_slice());
    let mut branch = |use_p: bool, i: usize| -> f64 {
        let slot = if use_p { &mut bp[i] } else { &mut bq[i] };
        *slot.get_or_insert_with(|| {
            if use_p {
                ctx.branch_p(&pts[i])
            } else {
                ctx.branch_q(&pts[i])
            }
        })
    };
    let mut phi = branch(true, f.len());
    for k in (0..f.len()).rev() {
        let lower = if k == 0 { 0.0 } else { f[k - 1] };
        let mid = 0.5 * (lower + f[k]);
        let s = mid * mid;
        let wmid = w.iter().rev().fold(0.0, |acc, &a| acc * s + a);
        let use_p = wmid >= 0.0;
        // points k (lower) and k + 1 (upper)
        phi += branch(use_p, k) - branch(use_p, k + 1);
    }
    let winding = phi / PI;
    let nr = winding.round();
    if (winding - nr).abs() > 1e-3 || nr < -0.5 {
        return Err(SpectrumError::CountFailed { winding });
    }
    Ok((RootCount::Exact(nr as usize), freqs))
}

/// Number of roots with `Re λ > 0` by certified sampling of the argument along the axis:
/// a second, root-free implementation of the same argument principle.
///
/// # Method
/// With `R` the bound beyond which `(|p_n| − |q_n|)ωⁿ > Σ_{j<n}(|p_j| + |q_j|)ω^j`, for every
/// `ω ≥ Ω = 1.01 R` both `P(iω)/(p_n(iω)ⁿ)` and `1 + (Q/P)e^{−iωτ}` stay in the open right
/// half-plane, so the anchored argument is
/// `φ(Ω) = nπ/2 + Arg(P(iΩ)/(p_n(iΩ)ⁿ)) + Arg(1 + (Q/P)(iΩ)e^{−iΩτ})` (principal values).
/// From `Ω` down to `0`, `φ` is unwrapped in steps `h = |D(iω)|/(2L(ω))`, where
/// `L(ω) = Σ j(|p_j| + |q_j|)ω^{j−1} + τ Σ|q_j|ω^j` bounds `|d D(iω)/dω|` on `[0, ω]`: within a
/// step `D` moves by less than half its modulus, so the argument changes by less than `π/6`
/// and the principal difference is the true change. Then `N = φ(0)/π`. No polynomial roots,
/// no eigenvalues; cost grows like `Ωτ|c|/(1 − |c|)` steps.
///
/// ## Requirements
/// As [`count_unstable`]. A point where `|D(iω)| ≤` [`MARGINAL_TOL`]`·scale`, or where the
/// certified step falls below `10⁻¹³ Ω`, stops the walk with [`RootCount::Marginal`]; more
/// than 10⁷ steps gives [`SpectrumError::CountFailed`].
///
/// ## Reference
/// G. Stépán, *Retarded Dynamical Systems*, Longman 1989, ch. 2; P. Henrici, *Applied and
/// Computational Complex Analysis*, vol. 1, Wiley 1974, §4.6 (certified argument tracking).
pub fn count_unstable_sampled(d: &QuasiPolynomial) -> Result<RootCount> {
    let p = d.p().coeffs();
    let q = d.q().coeffs();
    let tau = d.tau();
    let n = p.len() - 1;
    let ratio = d.neutral_ratio().abs();
    if ratio >= 1.0 {
        return Err(SpectrumError::UnstableDifferenceOperator { ratio });
    }
    let pn = p[n];
    let omega_max = 1.01 * modulus_bound(d) + f64::MIN_POSITIVE;
    let at = |w: f64| {
        let iw = Complex64::new(0.0, w);
        (
            horner(p, iw),
            horner(q, iw),
            Complex64::from_polar(1.0, -w * tau),
        )
    };
    let lipschitz = |w: f64| -> f64 {
        let mut s = 0.0;
        for (j, &a) in p.iter().enumerate().skip(1) {
            s += j as f64 * a.abs() * w.powi(j as i32 - 1);
        }
        for (j, &a) in q.iter().enumerate() {
            if j > 0 {
                s += j as f64 * a.abs() * w.powi(j as i32 - 1);
            }
            s += tau * a.abs() * w.powi(j as i32);
        }
        s
    };
    let zero = Complex64::new(0.0, 0.0);
    if d.eval(zero).norm() <= MARGINAL_TOL * d.scale(zero) {
        return Ok(RootCount::Marginal { omega: 0.0 });
    }
    let (pv, qv, e) = at(omega_max);
    let iwn = Complex64::new(0.0, omega_max).powu(n as u32);
    let mut phi = n as f64 * PI / 2.0
        + (pv / (iwn * pn)).arg()
        + (Complex64::new(1.0, 0.0) + qv / pv * e).arg();
    let mut w = omega_max;
    let mut dv = pv + qv * e;
    let mut steps = 0usize;
    while w > 0.0 {
        let l = Complex64::new(0.0, w);
        if dv.norm() <= MARGINAL_TOL * d.scale(l) {
            return Ok(RootCount::Marginal { omega: w });
        }
        let lw = lipschitz(w);
        let h = if lw > 0.0 { 0.5 * dv.norm() / lw } else { w };
        if h < 1e-13 * omega_max {
            // A root within ~h of the axis: steps would stall (Zeno), call it marginal.
            return Ok(RootCount::Marginal { omega: w });
        }
        let next = (w - h).max(0.0);
        let (pv, qv, e) = at(next);
        let dn = pv + qv * e;
        phi += (dn / dv).arg();
        dv = dn;
        w = next;
        steps += 1;
        if steps > 10_000_000 {
            return Err(SpectrumError::CountFailed { winding: phi / PI });
        }
    }
    if dv.norm() <= MARGINAL_TOL * d.scale(Complex64::new(0.0, 0.0)) {
        return Ok(RootCount::Marginal { omega: 0.0 });
    }
    let winding = phi / PI;
    let nr = winding.round();
    if (winding - nr).abs() > 1e-6 || nr < -0.5 {
        return Err(SpectrumError::CountFailed { winding });
    }
    Ok(RootCount::Exact(nr as usize))
}

/// Fujiwara-type bound `R = 2 max_j ((|p_j| + |q_j|)/(|p_n| − |q_n|))^{1/(n−j)}`: for
/// `|λ| ≥ R` with `Re λ ≥ 0`, `|P(λ)| > |Q(λ)e^{−λτ}|`, so every root with `Re λ ≥ 0` has
/// `|λ| < R` and `|P(iω)| > |Q(iω)|` for `ω ≥ R`.
pub(crate) fn modulus_bound(d: &QuasiPolynomial) -> f64 {
    let p = d.p();
    let q = d.q();
    let n = p.degree();
    let lead = p.leading().abs() - q.coeff(n).abs();
    let r = (0..n)
        .map(|j| ((p.coeff(j).abs() + q.coeff(j).abs()) / lead).powf(1.0 / (n - j) as f64))
        .fold(0.0, f64::max);
    2.0 * r
}
