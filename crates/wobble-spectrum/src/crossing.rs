//! Stability crossing curves of `a_0(λ) + a_1(λ)e^{−λτ_1} + a_2(λ)e^{−λτ_2}` in the
//! `(τ_1, τ_2)` plane, in closed form (Gu, Niculescu & Chen 2005).

use crate::count::arg_c;
use crate::error::{invalid, Result};
use crate::multi::{MultiQuasiPolynomial, SkaterPlant};
use crate::poly::{horner, Poly};
use num_complex::Complex64;
use std::collections::HashMap;
use std::f64::consts::PI;

/// The two-delay characteristic function `a_0(λ) + a_1(λ)e^{−λτ_1} + a_2(λ)e^{−λτ_2}` with
/// the delays left free, for its stability crossing curves: the `(τ_1, τ_2)` at which a
/// root sits at `λ = iω` (the delay-plane chart).
///
/// # Method
/// At `λ = iω` (`ω > 0`) divide by `a_0(iω)`: `1 + A_1 e^{−iωτ_1} + A_2 e^{−iωτ_2} = 0`,
/// `A_k = a_k(iω)/a_0(iω)`. The three complex numbers `1`, `A_1e^{−iωτ_1}`, `A_2e^{−iωτ_2}`
/// sum to zero, so their moduli `|a_0|, |a_1|, |a_2|` (at `iω`) must form a triangle:
///
/// `|a_0| ≤ |a_1| + |a_2|`, `|a_1| ≤ |a_0| + |a_2|`, `|a_2| ≤ |a_0| + |a_1|`.
///
/// The frequencies where this holds are the crossing set `Ω`
/// ([`TwoDelayCrossing::crossing_set`]). For `ω ∈ Ω` the interior angles opposite `|a_2|`
/// and `|a_1|`, by the law of cosines,
///
/// `θ_1 = arccos((|a_0|² + |a_1|² − |a_2|²)/(2|a_0||a_1|))`,
/// `θ_2 = arccos((|a_0|² + |a_2|² − |a_1|²)/(2|a_0||a_2|))`,
///
/// fix the two ways to close the triangle, `arg(A_1e^{−iωτ_1}) = π ∓ θ_1` together with
/// `arg(A_2e^{−iωτ_2}) = π ± θ_2`, so
///
/// `τ_1 = (∠a_1(iω) − ∠a_0(iω) − π ± θ_1 + 2πu)/ω`,
/// `τ_2 = (∠a_2(iω) − ∠a_0(iω) − π ∓ θ_2 + 2πv)/ω`,  `u, v ∈ ℤ`
///
/// (branch `+1` takes the upper signs). The phases `∠a_k(iω)` are taken continuous in `ω`
/// (`arg lead + Σ arg(iω − z)` over the roots `z` of `a_k`), so each `(branch, u, v)` is a
/// smooth curve wherever the phases are; `Ω`'s endpoints (degenerate triangles, `θ ∈ {0, π}`)
/// are where the two branches meet.
///
/// ## Reference
/// K. Gu, S.-I. Niculescu, J. Chen, *On stability crossing curves for general systems
/// with two delays*, J. Math. Anal. Appl. 311 (2005) 231–253 (the crossing set from the
/// triangle inequalities of the gains, and the two families of delays per frequency; the
/// derivation above is written out here, not copied).
#[derive(Debug, Clone, PartialEq)]
pub struct TwoDelayCrossing {
    a: [Poly; 3],
    roots: [Vec<Complex64>; 3],
}

/// One point of a crossing curve: at these delays `D(iω) = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossingPoint {
    /// The crossing frequency `ω > 0`.
    pub omega: f64,
    /// `τ_1` (the delay of `a_1`).
    pub tau1: f64,
    /// `τ_2` (the delay of `a_2`).
    pub tau2: f64,
}

/// A crossing curve: consecutive samples of one `(branch, u, v)` family inside the box.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossingCurve {
    /// `+1` or `−1`: the sign in front of `θ_1` in `τ_1` (see [`TwoDelayCrossing`]).
    pub branch: i8,
    /// The `2π` shifts `(u, v)` of `τ_1` and `τ_2`.
    pub shift: (i64, i64),
    /// The points, in the order of the given frequencies.
    pub points: Vec<CrossingPoint>,
}

/// `p(iω) p(−iω) = |p(iω)|²` as a polynomial in `s = ω²`.
fn abs2_in_s(p: &Poly) -> Result<Poly> {
    let c = p.coeffs();
    let mut out = vec![0.0; c.len()];
    for (i, &a) in c.iter().enumerate() {
        for (j, &b) in c.iter().enumerate() {
            if (i + j) % 2 == 0 {
                let k = (i + j) / 2;
                let sign = if (j + k) % 2 == 0 { 1.0 } else { -1.0 };
                out[k] += sign * a * b;
            }
        }
    }
    Poly::new(out)
}

fn sub(a: &Poly, b: &Poly) -> Result<Poly> {
    let n = a.coeffs().len().max(b.coeffs().len());
    Poly::new((0..n).map(|k| a.coeff(k) - b.coeff(k)).collect::<Vec<_>>())
}

impl TwoDelayCrossing {
    /// The characteristic function `a_0 + a_1e^{−λτ_1} + a_2e^{−λτ_2}` with free delays.
    ///
    /// ## Requirements
    /// All three polynomials nonzero ([`crate::SpectrumError::InvalidInput`] naming the
    /// zero one otherwise).
    pub fn new(a0: Poly, a1: Poly, a2: Poly) -> Result<Self> {
        for (k, p) in [&a0, &a1, &a2].into_iter().enumerate() {
            if p.is_zero() {
                return Err(invalid(
                    format!("polynomial a_{k}"),
                    0.0,
                    "a nonzero polynomial",
                ));
            }
        }
        let roots = [a0.roots()?, a1.roots()?, a2.roots()?];
        Ok(Self {
            a: [a0, a1, a2],
            roots,
        })
    }

    /// The same, read off a [`MultiQuasiPolynomial`] with exactly two positive delays;
    /// also returns them, `(τ_1, τ_2)` ascending.
    ///
    /// ## Requirements
    /// Exactly two delayed terms ([`crate::SpectrumError::InvalidInput`] otherwise).
    pub fn from_quasi(d: &MultiQuasiPolynomial) -> Result<(Self, (f64, f64))> {
        let t = d.terms();
        if t.len() != 3 {
            return Err(invalid(
                "number of delayed terms",
                (t.len() - 1) as f64,
                "exactly 2 distinct positive delays",
            ));
        }
        let s = Self::new(t[0].poly.clone(), t[1].poly.clone(), t[2].poly.clone())?;
        Ok((s, (t[1].delay, t[2].delay)))
    }

    /// `D(iω)` at the given delays (for checking points of the curves).
    pub fn eval(&self, lambda: Complex64, tau1: f64, tau2: f64) -> Complex64 {
        horner(self.a[0].coeffs(), lambda)
            + horner(self.a[1].coeffs(), lambda) * (-lambda * tau1).exp()
            + horner(self.a[2].coeffs(), lambda) * (-lambda * tau2).exp()
    }

    /// The crossing set `Ω`: the intervals `[ω_lo, ω_hi]` of `ω > 0` on which the triangle
    /// condition holds, ascending (`ω_hi = ∞` for an unbounded last interval).
    ///
    /// # Method
    /// The triangle condition is `|cos θ_1| ≤ 1`, i.e.
    /// `F(ω²) = 4|a_0|²|a_1|² − (|a_0|² + |a_1|² − |a_2|²)² ≥ 0` (Heron: `F` is the product of
    /// the four sums `±|a_0| ± |a_1| ± |a_2|` with at most one minus), a real polynomial in
    /// `s = ω²` because each `|a_k(iω)|²` is. Its positive real roots (closed form up to
    /// degree 2, [`Poly::roots`] above, keeping `|Im s| ≤ 10⁻⁷|s|`) split the half-line; the
    /// sign of `F` at each piece's midpoint (or of its leading coefficient beyond the last
    /// root) decides.
    pub fn crossing_set(&self) -> Result<Vec<(f64, f64)>> {
        let [m0, m1, m2] = [
            abs2_in_s(&self.a[0])?,
            abs2_in_s(&self.a[1])?,
            abs2_in_s(&self.a[2])?,
        ];
        let four = Poly::new([4.0])?;
        let sum = sub(&add(&m0, &m1)?, &m2)?;
        let f = sub(&four.mul(&m0).mul(&m1), &sum.mul(&sum))?;
        if f.is_zero() {
            return Ok(vec![(0.0, f64::INFINITY)]);
        }
        let mut breaks: Vec<f64> = if f.degree() == 0 {
            Vec::new()
        } else {
            f.roots()?
                .into_iter()
                .filter(|r| r.re > 0.0 && r.im.abs() <= 1e-7 * r.norm())
                .map(|r| r.re.sqrt())
                .collect()
        };
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let mut edges = vec![0.0];
        edges.extend(breaks);
        edges.push(f64::INFINITY);
        let mut out: Vec<(f64, f64)> = Vec::new();
        for w in edges.windows(2) {
            let inside = if w[1].is_finite() {
                let mid = 0.5 * (w[0] + w[1]);
                f.eval(mid * mid) >= 0.0
            } else {
                f.leading() > 0.0
            };
            if inside {
                match out.last_mut() {
                    Some(last) if last.1 == w[0] => last.1 = w[1],
                    _ => out.push((w[0], w[1])),
                }
            }
        }
        Ok(out)
    }

    /// The base phases at `ω` for both branches: `[(ψ_1, ψ_2); 2]` (branch `+1` first) with
    /// `τ_k = (ψ_k + 2πu_k)/ω`, or `None` if `ω` is outside the crossing set (or a modulus
    /// vanishes there).
    pub fn phases(&self, omega: f64) -> Option<[(f64, f64); 2]> {
        if !(omega.is_finite() && omega > 0.0) {
            return None;
        }
        let iw = Complex64::new(0.0, omega);
        let r: Vec<f64> = self
            .a
            .iter()
            .map(|p| horner(p.coeffs(), iw).norm())
            .collect();
        let (r0, r1, r2) = (r[0], r[1], r[2]);
        if !(r0 > 0.0 && r1 > 0.0 && r2 > 0.0) {
            return None;
        }
        if r0 > r1 + r2 || r1 > r0 + r2 || r2 > r0 + r1 {
            return None;
        }
        let th1 = ((r0 * r0 + r1 * r1 - r2 * r2) / (2.0 * r0 * r1))
            .clamp(-1.0, 1.0)
            .acos();
        let th2 = ((r0 * r0 + r2 * r2 - r1 * r1) / (2.0 * r0 * r2))
            .clamp(-1.0, 1.0)
            .acos();
        let phase = |k: usize| -> f64 {
            let lead = if self.a[k].leading() < 0.0 { PI } else { 0.0 };
            lead + self.roots[k].iter().map(|&z| arg_c(omega, z)).sum::<f64>()
        };
        let (g1, g2) = (phase(1) - phase(0), phase(2) - phase(0));
        Some([
            (g1 - PI + th1, g2 - PI - th2),
            (g1 - PI - th1, g2 - PI + th2),
        ])
    }

    /// The crossing curves through the box `[0, τ_1,max] × [0, τ_2,max]`, sampled at the given
    /// frequencies (ascending, e.g. a fine grid of each interval of
    /// [`TwoDelayCrossing::crossing_set`]): every `(branch, u, v)` whose point falls in the
    /// box, cut into curves where consecutive frequencies both give points of the family.
    ///
    /// ## Requirements
    /// Frequencies finite and `> 0`, strictly ascending; box sides finite and `≥ 0`
    /// ([`crate::SpectrumError::InvalidInput`] otherwise). Frequencies outside the crossing
    /// set contribute nothing.
    pub fn curves(
        &self,
        omegas: &[f64],
        tau1_max: f64,
        tau2_max: f64,
    ) -> Result<Vec<CrossingCurve>> {
        for (name, v) in [("tau1_max", tau1_max), ("tau2_max", tau2_max)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(name, v, "finite and >= 0"));
            }
        }
        for (i, &w) in omegas.iter().enumerate() {
            if !(w.is_finite() && w > 0.0) {
                return Err(invalid(format!("omega[{i}]"), w, "finite and > 0"));
            }
            if i > 0 && w <= omegas[i - 1] {
                return Err(invalid(
                    format!("omega[{i}]"),
                    w,
                    format!(
                        "> omega[{}] = {} (strictly ascending)",
                        i - 1,
                        wobble_fmt::num(omegas[i - 1])
                    ),
                ));
            }
        }
        let mut curves: Vec<CrossingCurve> = Vec::new();
        // (branch, u, v) -> (curve index, last sample index)
        let mut open: HashMap<(i8, i64, i64), (usize, usize)> = HashMap::new();
        let tp = 2.0 * PI;
        for (i, &w) in omegas.iter().enumerate() {
            let Some(ph) = self.phases(w) else { continue };
            for (b, &(p1, p2)) in [1i8, -1].iter().zip(ph.iter()) {
                let u_lo = (-p1 / tp).ceil() as i64;
                let u_hi = ((tau1_max * w - p1) / tp).floor() as i64;
                let v_lo = (-p2 / tp).ceil() as i64;
                let v_hi = ((tau2_max * w - p2) / tp).floor() as i64;
                for u in u_lo..=u_hi {
                    for v in v_lo..=v_hi {
                        let pt = CrossingPoint {
                            omega: w,
                            tau1: (p1 + tp * u as f64) / w,
                            tau2: (p2 + tp * v as f64) / w,
                        };
                        let key = (*b, u, v);
                        match open.get_mut(&key) {
                            Some((c, last)) if *last + 1 == i => {
                                curves[*c].points.push(pt);
                                *last = i;
                            }
                            _ => {
                                curves.push(CrossingCurve {
                                    branch: *b,
                                    shift: (u, v),
                                    points: vec![pt],
                                });
                                open.insert(key, (curves.len() - 1, i));
                            }
                        }
                    }
                }
            }
        }
        Ok(curves)
    }
}

/// One of the two delays of a [`TwoDelayCrossing`], for a walk along a line of the plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Along {
    /// `τ_1` moves, `τ_2` is held.
    Tau1,
    /// `τ_2` moves, `τ_1` is held.
    Tau2,
}

/// The most crossing frequencies [`TwoDelayCrossing::crossings_on_line`] bisects on one line
/// (the levels `2πm` its phase equation passes); beyond, the line is refused naming the count.
pub const MAX_LINE_CROSSINGS: usize = 4096;

/// Samples of each interval of the crossing set searched by
/// [`TwoDelayCrossing::crossings_on_line`] for the frequencies of a line (Chebyshev
/// points, dense at the interval's ends where the curves turn).
pub const LINE_SAMPLES: usize = 1024;

impl TwoDelayCrossing {
    /// The point of the curve `(branch, (u, v))` at `ω`, or `None` where `ω` is outside the
    /// crossing set ([`TwoDelayCrossing::phases`]) or `branch` is not `±1`.
    pub fn point(&self, branch: i8, shift: (i64, i64), omega: f64) -> Option<CrossingPoint> {
        let ph = self.phases(omega)?;
        let (p1, p2) = match branch {
            1 => ph[0],
            -1 => ph[1],
            _ => return None,
        };
        let tp = 2.0 * PI;
        Some(CrossingPoint {
            omega,
            tau1: (p1 + tp * shift.0 as f64) / omega,
            tau2: (p2 + tp * shift.1 as f64) / omega,
        })
    }

    /// The crossing direction at a point of a curve: `(Re dλ/dτ_1, Re dλ/dτ_2)` of the root
    /// `λ = iω` (its conjugate moves alike). A positive entry: the pair moves into the right
    /// half-plane as that delay grows, so the number of roots with `Re λ > 0` rises by 2
    /// across the curve in that direction; negative, it falls by 2.
    ///
    /// # Method
    /// Implicit differentiation of `D(λ; τ_1, τ_2) = 0`: `∂D/∂τ_k = −λ a_k(λ) e^{−λτ_k}`,
    /// `∂D/∂λ = a_0′ + (a_1′ − τ_1 a_1)e^{−λτ_1} + (a_2′ − τ_2 a_2)e^{−λτ_2}`, so
    /// `dλ/dτ_k = λ a_k(λ) e^{−λτ_k} / ∂D/∂λ`. `NaN` at a multiple root (`∂D/∂λ = 0`).
    pub fn direction(&self, pt: &CrossingPoint) -> (f64, f64) {
        let l = Complex64::new(0.0, pt.omega);
        let ev = |k: usize| self.a[k].eval_with_derivative(l);
        let ((_, d0), (v1, d1), (v2, d2)) = (ev(0), ev(1), ev(2));
        let (e1, e2) = ((-l * pt.tau1).exp(), (-l * pt.tau2).exp());
        let dl = d0 + (d1 - pt.tau1 * v1) * e1 + (d2 - pt.tau2 * v2) * e2;
        if dl.norm() == 0.0 {
            return (f64::NAN, f64::NAN);
        }
        ((l * v1 * e1 / dl).re, (l * v2 * e2 / dl).re)
    }

    /// The crossing points on the line where one delay is held at `fixed` and the other,
    /// `along`, runs over `(from, to]`: where a root sits on the imaginary axis (`ω > 0`;
    /// `λ = 0` does not move with the delays, `D(0) = a_0(0) + a_1(0) + a_2(0)`), ascending
    /// in the moving delay.
    ///
    /// # Method
    /// On the line the held delay fixes the frequencies: with `τ_2 = T` held, a point of
    /// branch `b` has `ωT = ψ_2^b(ω) + 2πv` ([`TwoDelayCrossing::phases`]), a scalar equation
    /// in `ω` for each `v`. Each interval of the crossing set is sampled at
    /// [`LINE_SAMPLES`] Chebyshev points; every level `2πv` that `ωT − ψ_2^b(ω)` passes
    /// between two samples is bisected to the last bit of `ω`, and there
    /// `τ_1 = (ψ_1^b(ω) + 2πu)/ω` for every `u` that puts it in `(from, to]`. Likewise with
    /// the roles swapped. A frequency where the line only touches a curve between two
    /// samples (a double solution) can be missed; such a point does not change the count.
    ///
    /// ## Requirements
    /// `fixed`, `from` finite and `≥ 0`, `to ≥ from` (finite, or `∞` for
    /// [`TwoDelayCrossing::first_crossing`] only); a bounded crossing set (it is whenever
    /// the difference operator is stable); at most [`MAX_LINE_CROSSINGS`] frequencies on
    /// the line ([`crate::SpectrumError::InvalidInput`] otherwise).
    pub fn crossings_on_line(
        &self,
        along: Along,
        fixed: f64,
        from: f64,
        to: f64,
    ) -> Result<Vec<CrossingPoint>> {
        if !(to.is_finite() && to >= from) {
            return Err(invalid("to", to, "finite and >= from"));
        }
        let mut out = Vec::new();
        for (w, moving) in self.line_frequencies(along, fixed, from)? {
            let tp = 2.0 * PI;
            let mut u = ((from * w - moving) / tp).floor() as i64;
            loop {
                let t = (moving + tp * u as f64) / w;
                if t > to {
                    break;
                }
                if t > from {
                    out.push(self.on_line(along, fixed, w, t));
                }
                u += 1;
            }
        }
        out.sort_by(|x, y| self.moving(along, x).total_cmp(&self.moving(along, y)));
        Ok(out)
    }

    /// The first crossing point on the line of [`TwoDelayCrossing::crossings_on_line`]
    /// beyond `from`: the smallest moving delay `> from` at which a root reaches the
    /// imaginary axis, or `None` if the line meets no curve (then no root ever crosses
    /// along it).
    pub fn first_crossing(
        &self,
        along: Along,
        fixed: f64,
        from: f64,
    ) -> Result<Option<CrossingPoint>> {
        let tp = 2.0 * PI;
        let mut best: Option<CrossingPoint> = None;
        for (w, moving) in self.line_frequencies(along, fixed, from)? {
            // the smallest τ = (moving + 2πu)/ω > from
            let mut u = ((from * w - moving) / tp).floor() as i64;
            let mut t = (moving + tp * u as f64) / w;
            while t <= from {
                u += 1;
                t = (moving + tp * u as f64) / w;
            }
            if best.is_none_or(|p| t < self.moving(along, &p)) {
                best = Some(self.on_line(along, fixed, w, t));
            }
        }
        Ok(best)
    }

    fn moving(&self, along: Along, p: &CrossingPoint) -> f64 {
        match along {
            Along::Tau1 => p.tau1,
            Along::Tau2 => p.tau2,
        }
    }

    fn on_line(&self, along: Along, fixed: f64, omega: f64, t: f64) -> CrossingPoint {
        match along {
            Along::Tau1 => CrossingPoint {
                omega,
                tau1: t,
                tau2: fixed,
            },
            Along::Tau2 => CrossingPoint {
                omega,
                tau1: fixed,
                tau2: t,
            },
        }
    }

    /// The frequencies at which the line (held delay `fixed`) meets a crossing curve, with
    /// the moving delay's base phase `ψ` there (`τ = (ψ + 2πu)/ω`).
    fn line_frequencies(&self, along: Along, fixed: f64, from: f64) -> Result<Vec<(f64, f64)>> {
        for (name, v) in [("fixed delay", fixed), ("from", from)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(name, v, "finite and >= 0"));
            }
        }
        let set = self.crossing_set()?;
        if set.last().is_some_and(|i| !i.1.is_finite()) {
            return Err(invalid(
                "crossing set",
                f64::INFINITY,
                "bounded (a stable difference operator)",
            ));
        }
        // (held, moving) phases of branch b at ω
        let split = |ph: (f64, f64)| match along {
            Along::Tau1 => (ph.1, ph.0),
            Along::Tau2 => (ph.0, ph.1),
        };
        let tp = 2.0 * PI;
        let mut out = Vec::new();
        let mut total = 0.0;
        for (lo, hi) in set {
            if hi <= lo {
                continue;
            }
            let n = LINE_SAMPLES;
            let omegas: Vec<f64> = (0..=n)
                .map(|k| {
                    let c = 0.5 * (1.0 - (PI * k as f64 / n as f64).cos());
                    lo + (hi - lo) * c
                })
                .collect();
            for bi in 0..2 {
                // h(ω) = ω T − ψ_held(ω): a crossing where h ∈ 2πℤ
                let h = |w: f64| -> Option<f64> {
                    let ph = self.phases(w)?;
                    Some(w * fixed - split(ph[bi]).0)
                };
                let hs: Vec<Option<f64>> = omegas.iter().map(|&w| h(w)).collect();
                // the levels passed, counted before any is bisected: a line through a plane
                // of very many curves (a huge ω range times the held delay) is refused
                let levels: f64 = hs
                    .windows(2)
                    .filter_map(|p| Some(((p[1]? / tp).floor() - (p[0]? / tp).floor()).abs()))
                    .sum();
                total += levels;
                if total.is_nan() || total > MAX_LINE_CROSSINGS as f64 {
                    return Err(invalid(
                        "crossings on the line",
                        total,
                        format!(
                            "at most {MAX_LINE_CROSSINGS} (the crossing set reaches ω = {} rad/s)",
                            wobble_fmt::num(hi)
                        ),
                    ));
                }
                for (k, pair) in hs.windows(2).enumerate() {
                    let (Some(h0), Some(hw)) = (pair[0], pair[1]) else {
                        continue;
                    };
                    let (w0, w) = (omegas[k], omegas[k + 1]);
                    // the levels 2πm in (h0, hw] (rising) or [hw, h0) (falling): a level
                    // hit at a sample belongs to the pair it ends
                    let rising = h0 < hw;
                    let (mut m, last) = if rising {
                        ((h0 / tp).floor() as i64 + 1, hw)
                    } else {
                        ((hw / tp).ceil() as i64, h0)
                    };
                    while h0 != hw && (m as f64 * tp < last || (rising && m as f64 * tp == last)) {
                        let root = bisect(&h, w0, w, m as f64 * tp, rising);
                        if let Some(ph) = self.phases(root) {
                            out.push((root, split(ph[bi]).1));
                        }
                        m += 1;
                    }
                }
            }
        }
        Ok(out)
    }
}

/// The `ω` in `[a, b]` where `h(ω) = level`, bisected to the last bit (`h(a) < level ≤
/// h(b)` when `rising`, the other way round otherwise).
fn bisect(h: &dyn Fn(f64) -> Option<f64>, mut a: f64, mut b: f64, level: f64, rising: bool) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        match h(m) {
            Some(v) if (v < level) == rising => a = m,
            Some(_) => b = m,
            None => break,
        }
    }
    0.5 * (a + b)
}

fn add(a: &Poly, b: &Poly) -> Result<Poly> {
    let n = a.coeffs().len().max(b.coeffs().len());
    Poly::new((0..n).map(|k| a.coeff(k) + b.coeff(k)).collect::<Vec<_>>())
}

impl SkaterPlant {
    /// The crossing curves of PD control with separate delays
    /// ([`SkaterPlant::pd_two_delays`]) in the `(τ_P, τ_D)` plane: `τ_1 = τ_P` with
    /// `a_1 = s p + a p λ`, `τ_2 = τ_D` with `a_2 = s d λ + a d λ²`, `a_0 = λ² − g` (the
    /// delays in this order whatever their size, unlike [`TwoDelayCrossing::from_quasi`]).
    ///
    /// ## Requirements
    /// Finite coefficients and gains, `p ≠ 0` and `d ≠ 0` (with either gain 0 one delay is
    /// left and there is no plane) ([`crate::SpectrumError::InvalidInput`] otherwise).
    pub fn pd_crossing(&self, p: f64, d: f64) -> Result<TwoDelayCrossing> {
        crate::error::check_finite("skater plant coefficient", &[self.g, self.s, self.a])?;
        crate::error::check_finite("controller gain", &[p, d])?;
        TwoDelayCrossing::new(
            Poly::new([-self.g, 0.0, 1.0])?,
            Poly::new([self.s * p, self.a * p])?,
            Poly::new([0.0, self.s * d, self.a * d])?,
        )
    }
}
