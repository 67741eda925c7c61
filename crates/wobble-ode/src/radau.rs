//! Radau IIA of order 5 (three stages, stiffly accurate) with its collocation polynomial as
//! dense output and the step-size control of Hairer–Wanner's RADAU5.
//!
//! The simplified Newton iteration solves the full `3n × 3n` system
//! `(I − h A⊗J) ΔZ = −Z + h (A⊗I) F(Z)` with a small LU of our own, not the transformed
//! real + complex `n × n` pair of `radau5.f`: for the systems of this workspace (n ≤ ~10) the
//! `27 n³/3` flops of one factorisation cost about as much as a handful of right-hand sides,
//! and it keeps the code short and free of complex arithmetic.

// Component loops index several parallel arrays; iterators would hide the formulas.
#![allow(clippy::needless_range_loop)]

use crate::solution::{Solution, Stats};
use crate::stepping::{check_finite_dx, flush_each, hinit, negligible, StageRhs, Stepping};
use crate::{Error, Options};

const SQ6: f64 = 2.449_489_742_783_178;
/// Nodes `c_i` of Radau IIA (order 5).
const C: [f64; 3] = [(4.0 - SQ6) / 10.0, (4.0 + SQ6) / 10.0, 1.0];
/// Coefficients `a_ij` (HNW II, Table IV.5.6).
const A: [[f64; 3]; 3] = [
    [
        (88.0 - 7.0 * SQ6) / 360.0,
        (296.0 - 169.0 * SQ6) / 1800.0,
        (-2.0 + 3.0 * SQ6) / 225.0,
    ],
    [
        (296.0 + 169.0 * SQ6) / 1800.0,
        (88.0 + 7.0 * SQ6) / 360.0,
        (-2.0 - 3.0 * SQ6) / 225.0,
    ],
    [(16.0 - SQ6) / 36.0, (16.0 + SQ6) / 36.0, 1.0 / 9.0],
];
/// Error-estimate weights `dd_i` of `radau5.f` (`DD1, DD2, DD3`).
const DD: [f64; 3] = [
    -(13.0 + 7.0 * SQ6) / 3.0,
    (-13.0 + 7.0 * SQ6) / 3.0,
    -1.0 / 3.0,
];
/// Most Newton iterations per step (`NIT` of radau5.f).
const NIT_MAX: usize = 7;
/// Jacobian kept when the Newton contraction rate is below this (`THET`).
const THET: f64 = 0.001;
/// Step-size quotient bounds of radau5.f: `h_new ∈ [h/FACL, h/FACR]`.
const FACL: f64 = 5.0;
const FACR: f64 = 0.125;
/// The step (and its LU) is kept when `h_new / h ∈ [QUOT1, QUOT2]`.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;

/// `γ₀⁻¹ = 1/((6 + 81^{1/3} − 9^{1/3})/30)`, the real eigenvalue of `A⁻¹` (`U1`).
fn u1() -> f64 {
    30.0 / (6.0 + 81f64.cbrt() - 9f64.cbrt())
}

/// In-place LU with partial pivoting of the row-major `n × n` matrix `a`. `false` if
/// (numerically) singular.
fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    for k in 0..n {
        let mut p = k;
        let mut big = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > big {
                big = v;
                p = i;
            }
        }
        piv[k] = p;
        if !(big > 0.0 && big.is_finite()) {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let inv = 1.0 / a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] * inv;
            a[i * n + k] = l;
            if l != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
            }
        }
    }
    true
}

/// Solve `LU x = b` in place after [`lu_factor`].
fn lu_solve(a: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    // The factorisation swapped whole rows, so L is in the final row order: permute b
    // completely first, then substitute.
    for k in 0..n {
        b.swap(k, piv[k]);
    }
    for k in 0..n {
        let bk = b[k];
        if bk != 0.0 {
            for i in k + 1..n {
                b[i] -= a[i * n + k] * bk;
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k * n + j] * b[j];
        }
        b[k] = s / a[k * n + k];
    }
}

/// Monomial coefficients `ℓ_i(θ) = Σ_{k=1..3} L[i][k−1] θ^k` of the collocation basis with
/// `ℓ_i(0) = 0`, `ℓ_i(c_j) = δ_ij`, so that `u(θ) = x_n + Σ_i z_i ℓ_i(θ)`.
fn collocation_basis() -> [[f64; 3]; 3] {
    // Vandermonde V[j][k] = c_j^{k+1}; column i of V⁻¹ holds the coefficients of ℓ_i.
    let mut v = [0.0; 9];
    for j in 0..3 {
        for k in 0..3 {
            v[j * 3 + k] = C[j].powi(k as i32 + 1);
        }
    }
    let mut piv = [0; 3];
    let ok = lu_factor(&mut v, 3, &mut piv);
    debug_assert!(ok);
    let mut l = [[0.0; 3]; 3];
    for (i, li) in l.iter_mut().enumerate() {
        let mut e = [0.0; 3];
        e[i] = 1.0;
        lu_solve(&v, 3, &piv, &mut e);
        *li = e;
    }
    l
}

/// Why the simplified Newton iteration gave up.
enum NewtonFail {
    /// Contraction too slow or divergent: retry with `h · factor`.
    Shrink(f64),
}

pub(crate) struct Radau {
    dim: usize,
    fixed: bool,
    /// Radau5's transformed tolerances `rtol' = 0.1 rtol^{2/3}`, `atol' = rtol' atol / rtol`.
    rtol: Vec<f64>,
    atol: Vec<f64>,
    negligible: Vec<f64>,
    fnewt: f64,
    safety: f64,
    basis: [[f64; 3]; 3],
    u1: f64,
    /// `f(t_n, x_n)`.
    k0: Vec<f64>,
    /// `f(t_{n+1}, x_{n+1})`, computed in `finish`.
    k_new: Vec<f64>,
    z: Vec<f64>,
    fz: Vec<f64>,
    g: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    ynew: Vec<f64>,
    dense: Vec<f64>,
    /// Dense output of the last accepted step and its `h` (Newton starting values).
    prev_dense: Vec<f64>,
    h_prev: Option<f64>,
    jac: Vec<f64>,
    have_jac: bool,
    /// The Jacobian was evaluated at the current step's start (`CALJAC`).
    jac_current: bool,
    want_jac: bool,
    m3: Vec<f64>,
    piv3: Vec<usize>,
    e1: Vec<f64>,
    piv1: Vec<usize>,
    /// Step size of the factorisations in `m3`, `e1` (None: must factor).
    h_lu: Option<f64>,
    faccon: f64,
    theta: f64,
    newt: usize,
    first: bool,
    last_rejected: bool,
    newton_failed: Option<f64>,
    /// The non-finite `f` a Newton iterate of the current step met (the step is rejected).
    non_finite: Option<Error>,
    hacc: f64,
    erracc: f64,
    nfev: usize,
    njac: usize,
    nlu: usize,
}

impl Radau {
    pub fn new(dim: usize, rtol: &[f64], atol: &[f64], opts: &Options) -> Self {
        let rt: Vec<f64> = rtol.iter().map(|&r| 0.1 * r.powf(2.0 / 3.0)).collect();
        let at: Vec<f64> = atol
            .iter()
            .zip(rtol.iter().zip(&rt))
            .map(|(&a, (&r, &rp))| rp * (a / r))
            .collect();
        // radau5.f: FNEWT = max(10 uround / rtol', min(0.03, rtol'^{1/2})) (rtol' scalar).
        let rmin = rt.iter().cloned().fold(f64::INFINITY, f64::min);
        let fnewt = (10.0 * f64::EPSILON / rmin).max(0.03_f64.min(rmin.sqrt()));
        let n = dim;
        Self {
            dim,
            fixed: opts.fixed_step.is_some(),
            rtol: rt,
            atol: at,
            negligible: atol.iter().map(|&a| negligible(a)).collect(),
            fnewt,
            safety: opts.safety,
            basis: collocation_basis(),
            u1: u1(),
            k0: vec![0.0; n],
            k_new: vec![0.0; n],
            z: vec![0.0; 3 * n],
            fz: vec![0.0; 3 * n],
            g: vec![0.0; 3 * n],
            tmp: vec![0.0; n],
            tmp2: vec![0.0; n],
            ynew: vec![0.0; n],
            dense: vec![0.0; 4 * n],
            prev_dense: vec![0.0; 4 * n],
            h_prev: None,
            jac: vec![0.0; n * n],
            have_jac: false,
            jac_current: false,
            want_jac: true,
            m3: vec![0.0; 9 * n * n],
            piv3: vec![0; 3 * n],
            e1: vec![0.0; n * n],
            piv1: vec![0; n],
            h_lu: None,
            faccon: 1.0,
            theta: THET,
            newt: 0,
            first: true,
            last_rejected: false,
            newton_failed: None,
            non_finite: None,
            hacc: 0.0,
            erracc: 1e-2,
            nfev: 0,
            njac: 0,
            nlu: 0,
        }
    }

    /// `f(t, tmp)` into `out`; a non-finite value is reported with its component.
    fn eval(
        rhs: &mut dyn StageRhs,
        nfev: &mut usize,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        out: &mut [f64],
    ) -> Result<(), Error> {
        *nfev += 1;
        rhs.eval(hist, interval, t, x, out)?;
        check_finite_dx(t, out)
    }

    /// `∂f/∂x` at `(t, x)`: the system's own if it offers one, else forward differences
    /// with radau5's increments `δ_j = √(ε · max(1e-5, |x_j|))`.
    fn jacobian(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
    ) -> Result<(), Error> {
        let n = self.dim;
        self.njac += 1;
        if rhs.jacobian(hist, interval, t, x, &mut self.jac)? {
            if let Some(p) = self.jac.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFiniteDerivative {
                    t,
                    component: p / n,
                });
            }
            return Ok(());
        }
        self.tmp.copy_from_slice(x);
        for j in 0..n {
            let xj = x[j];
            let delta = (f64::EPSILON * xj.abs().max(1e-5)).sqrt();
            self.tmp[j] = xj + delta;
            let delta = self.tmp[j] - xj; // the increment actually represented
            Self::eval(
                rhs,
                &mut self.nfev,
                hist,
                interval,
                t,
                &self.tmp,
                &mut self.tmp2,
            )?;
            for i in 0..n {
                self.jac[i * n + j] = (self.tmp2[i] - self.k0[i]) / delta;
            }
            self.tmp[j] = xj;
        }
        Ok(())
    }

    /// Factor `I − h A⊗J` and `(u1/h) I − J`. `false` if either is singular.
    fn decompose(&mut self, h: f64) -> bool {
        let n = self.dim;
        let m = 3 * n;
        self.nlu += 1;
        for bi in 0..3 {
            for bj in 0..3 {
                let ha = h * A[bi][bj];
                for i in 0..n {
                    let row = (bi * n + i) * m + bj * n;
                    for j in 0..n {
                        let id = if bi == bj && i == j { 1.0 } else { 0.0 };
                        self.m3[row + j] = id - ha * self.jac[i * n + j];
                    }
                }
            }
        }
        let fac1 = self.u1 / h;
        for i in 0..n {
            for j in 0..n {
                let id = if i == j { fac1 } else { 0.0 };
                self.e1[i * n + j] = id - self.jac[i * n + j];
            }
        }
        let ok = lu_factor(&mut self.m3, m, &mut self.piv3)
            && lu_factor(&mut self.e1, n, &mut self.piv1);
        self.h_lu = ok.then_some(h);
        ok
    }

    fn scaled_rms(&self, v: &[f64], x: &[f64], x2: Option<&[f64]>) -> f64 {
        let n = self.dim;
        let mut s = 0.0;
        for (k, &vk) in v.iter().enumerate() {
            let i = k % n;
            let mag = match x2 {
                Some(y) => x[i].abs().max(y[i].abs()),
                None => x[i].abs(),
            };
            let sc = self.atol[i] + self.rtol[i] * mag;
            if sc > 0.0 {
                s += (vk / sc) * (vk / sc);
            } else if vk != 0.0 {
                return f64::INFINITY;
            }
        }
        (s / v.len() as f64).sqrt()
    }

    /// The simplified Newton iteration for the stage increments `z`.
    fn newton(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<Result<(), NewtonFail>, Error> {
        let n = self.dim;
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = THET;
        let (mut dynold, mut thqold) = (0.0_f64, 0.0_f64);
        let mut newt = 0usize;
        loop {
            if newt >= NIT_MAX {
                return Ok(Err(NewtonFail::Shrink(0.5)));
            }
            for s in 0..3 {
                for i in 0..n {
                    self.tmp[i] = x[i] + self.z[s * n + i];
                }
                let out = &mut self.fz[s * n..(s + 1) * n];
                match Self::eval(
                    rhs,
                    &mut self.nfev,
                    hist,
                    interval,
                    t + C[s] * h,
                    &self.tmp,
                    out,
                ) {
                    Ok(()) => {}
                    // A wild iterate is a failed iteration, not a failed problem: the
                    // step is rejected (and the value kept for the error if h underflows).
                    Err(e @ Error::NonFiniteDerivative { .. }) => {
                        self.non_finite = Some(e);
                        return Ok(Err(NewtonFail::Shrink(0.5)));
                    }
                    Err(e) => return Err(e),
                }
            }
            for s in 0..3 {
                for i in 0..n {
                    let mut acc = 0.0;
                    for r in 0..3 {
                        acc += A[s][r] * self.fz[r * n + i];
                    }
                    self.g[s * n + i] = h * acc - self.z[s * n + i];
                }
            }
            lu_solve(&self.m3, 3 * n, &self.piv3, &mut self.g);
            newt += 1;
            let dyno = self.scaled_rms(&self.g, x, None);
            if !dyno.is_finite() {
                return Ok(Err(NewtonFail::Shrink(0.5)));
            }
            if newt > 1 && newt < NIT_MAX {
                let thq = dyno / dynold;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let left = (NIT_MAX - 1 - newt) as i32;
                    let dyth = self.faccon * dyno * self.theta.powi(left) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        return Ok(Err(NewtonFail::Shrink(
                            0.8 * qnewt.powf(-1.0 / (4.0 + left as f64)),
                        )));
                    }
                } else {
                    return Ok(Err(NewtonFail::Shrink(0.5)));
                }
            }
            dynold = dyno.max(f64::EPSILON);
            for (z, g) in self.z.iter_mut().zip(&self.g) {
                *z += g;
            }
            if self.faccon * dyno <= self.fnewt {
                self.newt = newt;
                return Ok(Ok(()));
            }
        }
    }

    fn fail(&mut self, t: f64, h: f64, factor: f64) -> Result<f64, Error> {
        if self.fixed {
            return Err(self
                .non_finite
                .take()
                .unwrap_or(Error::NewtonFailure { t, h }));
        }
        self.newton_failed = Some(factor);
        Ok(f64::INFINITY)
    }
}

impl Stepping for Radau {
    fn eval_k0(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
    ) -> Result<(), Error> {
        Self::eval(rhs, &mut self.nfev, hist, interval, t, x, &mut self.k0)
    }

    fn initial_step(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        t: f64,
        x: &[f64],
        dir: f64,
        h_cap: f64,
    ) -> Result<f64, Error> {
        hinit(
            rhs,
            hist,
            t,
            x,
            &self.k0,
            dir,
            h_cap,
            4,
            &self.rtol,
            &self.atol,
            &mut self.tmp,
            &mut self.tmp2,
            &mut self.nfev,
        )
    }

    fn step(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<f64, Error> {
        let n = self.dim;
        self.newton_failed = None;
        self.non_finite = None;
        if !self.have_jac || self.want_jac {
            self.jacobian(rhs, hist, interval, t, x)?;
            self.have_jac = true;
            self.jac_current = true;
            self.want_jac = false;
            self.h_lu = None;
        }
        if self.h_lu != Some(h) && !self.decompose(h) {
            // Singular iteration matrix: a smaller step makes I − hA⊗J closer to I.
            return self.fail(t, h, 0.5);
        }
        // Starting values: the previous collocation polynomial extrapolated (radau5.f).
        match self.h_prev {
            Some(hp) => {
                for s in 0..3 {
                    let th = 1.0 + C[s] * h / hp;
                    for i in 0..n {
                        let c = &self.prev_dense[i * 4..i * 4 + 4];
                        let u = ((c[3] * th + c[2]) * th + c[1]) * th + c[0];
                        self.z[s * n + i] = u - x[i];
                    }
                }
            }
            None => self.z.fill(0.0),
        }
        match self.newton(rhs, hist, interval, t, x, h)? {
            Ok(()) => {}
            Err(NewtonFail::Shrink(f)) => return self.fail(t, h, f),
        }
        for i in 0..n {
            self.ynew[i] = x[i] + self.z[2 * n + i];
        }
        if let Some(component) = self.ynew.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFiniteState {
                t: t + h,
                component,
            });
        }
        flush_each(&mut self.ynew, &self.negligible);
        // Error estimate of radau5.f (ESTRAD): ((u1/h) I − J)⁻¹ (f0 + Σ dd_i z_i / h).
        let mut f2 = std::mem::take(&mut self.tmp2);
        for i in 0..n {
            f2[i] = (DD[0] * self.z[i] + DD[1] * self.z[n + i] + DD[2] * self.z[2 * n + i]) / h;
            self.tmp[i] = f2[i] + self.k0[i];
        }
        lu_solve(&self.e1, n, &self.piv1, &mut self.tmp);
        let mut err = self.scaled_rms(&self.tmp, x, Some(&self.ynew)).max(1e-10);
        if err >= 1.0 && (self.first || self.last_rejected) {
            // A second, better filtered estimate for stiff components (HNW II, §IV.8).
            let mut cont = std::mem::take(&mut self.g);
            for i in 0..n {
                cont[i] = x[i] + self.tmp[i];
            }
            let mut f1 = vec![0.0; n];
            let ok = match Self::eval(rhs, &mut self.nfev, hist, interval, t, &cont[..n], &mut f1) {
                Ok(()) => true,
                Err(Error::NonFiniteDerivative { .. }) => false,
                Err(e) => return Err(e),
            };
            if ok {
                for i in 0..n {
                    self.tmp[i] = f1[i] + f2[i];
                }
                lu_solve(&self.e1, n, &self.piv1, &mut self.tmp);
                err = self.scaled_rms(&self.tmp, x, Some(&self.ynew)).max(1e-10);
            }
            self.g = cont;
        }
        self.tmp2 = f2;
        Ok(if err.is_nan() { f64::INFINITY } else { err })
    }

    fn finish(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), Error> {
        let n = self.dim;
        for i in 0..n {
            self.dense[i * 4] = x[i];
            for k in 0..3 {
                let mut c = 0.0;
                for s in 0..3 {
                    c += self.z[s * n + i] * self.basis[s][k];
                }
                self.dense[i * 4 + 1 + k] = c;
            }
            for c in &mut self.dense[i * 4..i * 4 + 4] {
                if c.abs() < self.negligible[i] {
                    *c = 0.0;
                }
            }
        }
        Self::eval(
            rhs,
            &mut self.nfev,
            hist,
            interval,
            t + h,
            &self.ynew,
            &mut self.k_new,
        )
    }

    /// Filtered defect of the collocation polynomial `u` (delay equations, whose lags read
    /// `u` between the step ends): `((u1/h) I − J)⁻¹ (u′(θ)/h − f(t + θh, u(θ)))` at θ = 0.4
    /// and 0.85, where the interpolation error `∝ θ(θ − c1)(θ − c2)(θ − 1)` peaks. For a
    /// non-stiff component this is `γ₀h` times the defect, `O(h⁴)` like the error of `u`;
    /// for a stiff one (`|hλ| ≫ 1`) the factor `(u1/h + |λ|)⁻¹` turns `λ × error` back into
    /// the error of `u` itself — the raw defect would be `|λ|` times too large and bring
    /// back the explicit step limit. The embedded estimate alone does not see this error:
    /// for a stiff component it is filtered by the same factor.
    fn defect(
        &mut self,
        rhs: &mut dyn StageRhs,
        hist: &Solution,
        interval: usize,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<Option<f64>, Error> {
        let n = self.dim;
        let mut worst: f64 = 0.0;
        let mut fu = std::mem::take(&mut self.tmp2);
        for th in [0.4, 0.85] {
            for i in 0..n {
                let c = &self.dense[i * 4..i * 4 + 4];
                self.tmp[i] = ((c[3] * th + c[2]) * th + c[1]) * th + c[0];
            }
            let r = Self::eval(
                rhs,
                &mut self.nfev,
                hist,
                interval,
                t + th * h,
                &self.tmp,
                &mut fu,
            );
            if let Err(e) = r {
                self.tmp2 = fu;
                return Err(e);
            }
            let mut d = vec![0.0; n];
            for i in 0..n {
                let c = &self.dense[i * 4..i * 4 + 4];
                let du = (3.0 * c[3] * th + 2.0 * c[2]) * th + c[1];
                d[i] = du / h - fu[i];
            }
            lu_solve(&self.e1, n, &self.piv1, &mut d);
            worst = worst.max(self.scaled_rms(&d, x, Some(&self.ynew)));
        }
        self.tmp2 = fu;
        Ok(Some(if worst.is_nan() { f64::INFINITY } else { worst }))
    }

    fn advance(&mut self, h: f64) {
        std::mem::swap(&mut self.k0, &mut self.k_new);
        self.prev_dense.copy_from_slice(&self.dense);
        self.h_prev = Some(h);
        self.jac_current = false;
    }

    fn ynew(&self) -> &[f64] {
        &self.ynew
    }

    fn dense(&self) -> &[f64] {
        &self.dense
    }

    fn h_after_accept(&mut self, h: f64, err: f64, _opts: &Options) -> f64 {
        let habs = h.abs();
        let cfac = self.safety * (1 + 2 * NIT_MAX) as f64;
        let fac = self.safety.min(cfac / (self.newt + 2 * NIT_MAX) as f64);
        let mut quot = FACR.max(FACL.min(err.powf(0.25) / fac));
        if !self.first {
            // Gustafsson's predictive controller (radau5.f, PRED = 1).
            let facgus = (self.hacc / habs) * (err * err / self.erracc).powf(0.25) / self.safety;
            quot = quot.max(FACR.max(FACL.min(facgus)));
        }
        let mut hnew = habs / quot;
        self.hacc = habs;
        self.erracc = err.max(1e-2);
        self.first = false;
        if self.last_rejected {
            hnew = hnew.min(habs);
        }
        self.last_rejected = false;
        let qt = hnew / habs;
        if self.theta <= THET && (QUOT1..=QUOT2).contains(&qt) {
            hnew = habs; // keep h and its LU
        }
        self.want_jac = self.theta > THET;
        hnew
    }

    fn h_after_reject(&mut self, h: f64, err: f64, _opts: &Options) -> f64 {
        let habs = h.abs();
        self.last_rejected = true;
        // A fresh Jacobian unless the one used was evaluated at this very point.
        self.want_jac = !self.jac_current;
        if let Some(f) = self.newton_failed.take() {
            return habs * f;
        }
        if self.first {
            return habs * 0.1;
        }
        let cfac = self.safety * (1 + 2 * NIT_MAX) as f64;
        let fac = self.safety.min(cfac / (self.newt + 2 * NIT_MAX) as f64);
        let quot = FACR.max(FACL.min(err.powf(0.25) / fac));
        habs / quot
    }

    fn record(&self, stats: &mut Stats) {
        stats.rhs_evals = self.nfev;
        stats.jacobians = self.njac;
        stats.lu_decompositions = self.nlu;
    }

    fn take_non_finite(&mut self) -> Option<Error> {
        self.non_finite.take()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_the_newton_matrix() {
        let (n, h, l) = (1usize, 1.723, -1e4);
        let m = 3 * n;
        let mut a = vec![0.0; 9];
        for bi in 0..3 {
            for bj in 0..3 {
                a[bi * m + bj] = if bi == bj { 1.0 } else { 0.0 } - h * A[bi][bj] * l;
            }
        }
        let orig = a.clone();
        let mut piv = [0; 3];
        assert!(lu_factor(&mut a, 3, &mut piv));
        let b = [1.0, -2.0, 3.0];
        let mut x = b;
        lu_solve(&a, 3, &piv, &mut x);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| orig[i * 3 + j] * x[j]).sum::<f64>() - b[i];
            assert!(
                r.abs() < 1e-9,
                "row {i}: residual {r}, x = {x:?}, piv = {piv:?}"
            );
        }
    }
}
