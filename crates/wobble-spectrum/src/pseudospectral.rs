//! Rightmost characteristic roots by Chebyshev collocation of the infinitesimal generator.

use crate::chain::NeutralChain;
use crate::dense::EigenWorkspace;
use crate::error::{Result, SpectrumError};
use crate::multi::MultiQuasiPolynomial;
use crate::neutral::NeutralDde;
use crate::quasi::QuasiPolynomial;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Settings of [`Pseudospectral`].
#[derive(derive_setters::Setters, Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PseudospectralOptions {
    /// Number `N` of Chebyshev intervals (`N + 1` nodes on `[−τ, 0]`); `N ≥ 2`.
    pub nodes: usize,
    /// Acceptance threshold of Newton refinement: `|D(λ)| ≤ newton_tol · scale(λ)`.
    pub newton_tol: f64,
    /// Newton iterations per candidate.
    pub max_newton_iter: usize,
}

impl Default for PseudospectralOptions {
    fn default() -> Self {
        Self {
            nodes: 24,
            newton_tol: 1e-12,
            max_newton_iter: 40,
        }
    }
}

/// A refined characteristic root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The root `λ`.
    pub value: Complex64,
    /// `|D(λ)| / scale(λ)` at the returned value.
    pub residual: f64,
}

/// Output of [`Pseudospectral::spectrum`].
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Newton-refined, de-duplicated roots (conjugates included), by real part descending.
    pub roots: Vec<Root>,
    /// The raw eigenvalues of the discretised generator, by real part descending.
    pub eigenvalues: Vec<Complex64>,
    /// The neutral chain (essential spectrum) of the equation.
    pub chain: NeutralChain,
}

impl Spectrum {
    /// The refined root of largest real part (upper half-plane member of a pair).
    pub fn rightmost(&self) -> Option<Root> {
        self.roots.iter().find(|r| r.value.im >= 0.0).copied()
    }
}

/// Chebyshev collocation (pseudospectral) discretisation of the infinitesimal generator
/// of `x′ = A x + B x(t−τ) + C x′(t−τ)`, with reusable workspace.
///
/// # Method
/// The state `u ∈ C([−τ, 0]; ℝⁿ)` is represented by its values `U_j` at the Chebyshev
/// points `θ_j = τ(cos(jπ/N) − 1)/2`, `j = 0…N` (`θ₀ = 0`, `θ_N = −τ`). The generator is
/// `u ↦ u′` on the domain `u′(0) = A u(0) + B u(−τ) + C u′(−τ)`. Rows `j = 1…N` collocate
/// `λ U_j = Σ_k D_{jk} U_k` (`D` the Chebyshev differentiation matrix scaled by `2/τ`);
/// the boundary row is `λ(U₀ − C U_N) = A U₀ + B U_N`, a generalised problem
/// `M v = λ L v`. `L` is block unit upper triangular (identity blocks, `−C` in block
/// `(0, N)`), so `det L = 1` and `L⁻¹` just adds `C ×` row `N` to row 0: the standard
/// matrix has boundary row `A U₀ + B U_N + C Σ_k D_{Nk} U_k`. Its `n(N+1)` eigenvalues
/// (faer, after balancing) are candidates; each is Newton-refined on the exact
/// characteristic function with the analytic derivative — `det Δ` via Jacobi's formula
/// `(det Δ)′/det Δ = tr(Δ⁻¹Δ′)`, or `D′` for a [`QuasiPolynomial`] — and kept only if
/// `|D(λ)| ≤ newton_tol · scale(λ)`. Kept roots are de-duplicated and sorted.
///
/// At `τ = 0` the equation is the ODE `x′ = (I − C)⁻¹(A + B) x` and its eigenvalues are
/// used directly.
///
/// ## Requirements
/// `N ≥ 2`. The rightmost eigenvalues converge spectrally in `N` for retarded equations;
/// for neutral ones convergence is slower near the chain, which is why every candidate is
/// refined. Roots with `|Im λ| ≳ N/τ` are not resolved.
///
/// ## Reference
/// D. Breda, S. Maset, R. Vermiglio, *Pseudospectral differencing methods for
/// characteristic roots of delay differential equations*, SIAM J. Sci. Comput. 27 (2005)
/// 482–495; *Stability of Linear Delay Differential Equations*, Springer 2015, ch. 5
/// (neutral case); L. N. Trefethen, *Spectral Methods in MATLAB*, SIAM 2000, ch. 6 (`cheb`).
#[derive(Debug)]
pub struct Pseudospectral {
    opts: PseudospectralOptions,
    dim: usize,
    cheb: Vec<f64>,
    mat: Vec<f64>,
    eig: Vec<Complex64>,
    ws: Option<EigenWorkspace>,
}

/// Chebyshev differentiation matrix on `cos(jπ/N)`, row-major `(N+1)²`.
fn cheb(n: usize) -> Vec<f64> {
    let m = n + 1;
    let x: Vec<f64> = (0..m).map(|j| (PI * j as f64 / n as f64).cos()).collect();
    let c: Vec<f64> = (0..m)
        .map(|j| {
            let e = if j == 0 || j == n { 2.0 } else { 1.0 };
            if j % 2 == 0 {
                e
            } else {
                -e
            }
        })
        .collect();
    let mut d = vec![0.0; m * m];
    for i in 0..m {
        let mut s = 0.0;
        for j in 0..m {
            if i != j {
                let v = (c[i] / c[j]) / (x[i] - x[j]);
                d[i * m + j] = v;
                s += v;
            }
        }
        d[i * m + i] = -s;
    }
    d
}

impl Pseudospectral {
    /// Prepares a discretisation with `opts.nodes` intervals.
    pub fn new(opts: PseudospectralOptions) -> Result<Self> {
        if opts.nodes < 2 {
            return Err(SpectrumError::TooFewNodes(opts.nodes));
        }
        Ok(Self {
            opts,
            dim: 0,
            cheb: cheb(opts.nodes),
            mat: Vec::new(),
            eig: Vec::new(),
            ws: None,
        })
    }

    /// The options in use.
    pub fn options(&self) -> PseudospectralOptions {
        self.opts
    }

    fn workspace(&mut self, size: usize) -> &mut EigenWorkspace {
        if self.dim != size || self.ws.is_none() {
            self.ws = Some(EigenWorkspace::new(size));
            self.dim = size;
        }
        self.ws.as_mut().expect("workspace just created")
    }

    /// Raw eigenvalues of the discretised generator of `dde` (into `self.eig`).
    fn discretise(&mut self, dde: &NeutralDde) -> Result<()> {
        let n = dde.dim();
        self.eig.clear();
        if dde.tau() == 0.0 {
            let mut m = dde.instantaneous_matrix()?;
            let mut eig = std::mem::take(&mut self.eig);
            let r = self.workspace(n).eigenvalues(&mut m, &mut eig);
            self.eig = eig;
            return r;
        }
        let nn = self.opts.nodes;
        let m = nn + 1;
        let size = n * m;
        let s = 2.0 / dde.tau();
        self.mat.clear();
        self.mat.resize(size * size, 0.0);
        let (a, b, c) = (dde.a(), dde.b(), dde.c());
        // Boundary block row 0.
        for k in 0..m {
            let dnk = s * self.cheb[nn * m + k];
            for r in 0..n {
                for q in 0..n {
                    let mut v = c[r * n + q] * dnk;
                    if k == 0 {
                        v += a[r * n + q];
                    }
                    if k == nn {
                        v += b[r * n + q];
                    }
                    self.mat[r * size + k * n + q] = v;
                }
            }
        }
        for j in 1..m {
            for k in 0..m {
                let djk = s * self.cheb[j * m + k];
                for r in 0..n {
                    self.mat[(j * n + r) * size + k * n + r] = djk;
                }
            }
        }
        let mut mat = std::mem::take(&mut self.mat);
        let mut eig = std::mem::take(&mut self.eig);
        let r = self.workspace(size).eigenvalues(&mut mat, &mut eig);
        self.mat = mat;
        self.eig = eig;
        r
    }

    /// Characteristic roots of `x′ = A x + B x(t−τ) + C x′(t−τ)`, refined on `det Δ(λ)`.
    pub fn spectrum(&mut self, dde: &NeutralDde) -> Result<Spectrum> {
        self.discretise(dde)?;
        let opts = self.opts;
        let roots = refine_all(&self.eig, opts, |l| {
            let (det, step) = dde.newton_step(l);
            (det.norm() / dde.scale(l), step)
        });
        Ok(self.finish(roots, dde.chain()))
    }

    /// Characteristic roots of a scalar quasi-polynomial, via its companion-form system,
    /// refined on `D(λ)` itself.
    pub fn spectrum_quasi(&mut self, d: &QuasiPolynomial) -> Result<Spectrum> {
        let dde = d.to_neutral_dde()?;
        self.discretise(&dde)?;
        let opts = self.opts;
        let roots = refine_all(&self.eig, opts, |l| {
            let (v, dv) = d.eval_with_derivative(l);
            let step = if dv == Complex64::new(0.0, 0.0) {
                None
            } else {
                Some(v / dv)
            };
            (v.norm() / d.scale(l), step)
        });
        Ok(self.finish(roots, d.chain()))
    }

    /// Characteristic roots of a quasi-polynomial with several delays
    /// ([`MultiQuasiPolynomial`]), refined on `D(λ)` itself.
    ///
    /// # Method
    /// The companion form `x = (y, y′, …, y⁽ⁿ⁻¹⁾)` of `Σ_j P_j(d/dt) y(t − h_j) = 0` is
    /// `x′ = A₀x + Σ_j B_j x(t−h_j) + Σ_j C_j x′(t−h_j)` (`B_j`, `C_j` nonzero in the last row
    /// only: `−p_jk/a_0`, and `−p_jn/a_0` in the last column). The state is collocated on the
    /// Chebyshev points of `[−h_m, 0]`, `h_m` the longest delay; the lags that fall between
    /// nodes are interpolated: `u(−h_j) ≈ Σ_k ℓ_k(−h_j) U_k` with the barycentric Lagrange
    /// basis `ℓ_k` of the nodes, and `u′(−h_j) ≈ Σ_k (ℓ(−h_j)ᵀ D)_k U_k`. The boundary block row
    /// of the generator is `A₀U₀ + Σ_j B_j u(−h_j) + Σ_j C_j u′(−h_j)`; the others are the
    /// rows of the differentiation matrix, as for one delay (where `ℓ(−τ)` is the last unit
    /// vector and the two constructions coincide). Each eigenvalue is Newton-refined on
    /// `D` with the analytic `D′` and kept if `|D| ≤ newton_tol · scale`.
    ///
    /// With no positive delay the eigenvalues of the companion matrix are used.
    ///
    /// ## Requirements
    /// As [`Pseudospectral::spectrum`]: roots with `|Im λ| ≳ N/h_m` are not resolved.
    ///
    /// ## Reference
    /// D. Breda, S. Maset, R. Vermiglio, *Stability of Linear Delay Differential Equations*,
    /// Springer 2015 (collocation of the generator with several discrete delays); J.-P. Berrut,
    /// L. N. Trefethen, *Barycentric Lagrange interpolation*, SIAM Rev. 46 (2004) 501–517.
    pub fn spectrum_multi(&mut self, d: &MultiQuasiPolynomial) -> Result<Spectrum> {
        self.discretise_multi(d)?;
        let opts = self.opts;
        let roots = refine_all(&self.eig, opts, |l| {
            let (v, dv) = d.eval_with_derivative(l);
            let step = if dv == Complex64::new(0.0, 0.0) {
                None
            } else {
                Some(v / dv)
            };
            (v.norm() / d.scale(l), step)
        });
        Ok(self.finish(roots, d.chain()))
    }

    fn discretise_multi(&mut self, d: &MultiQuasiPolynomial) -> Result<()> {
        let n = d.degree();
        let terms = d.terms();
        let a0 = terms[0].poly.leading();
        let hm = d.max_delay();
        self.eig.clear();
        // last-row coefficient of component q for term j: −p_jq / a_0
        let last = |j: usize, q: usize| -terms[j].poly.coeff(q) / a0;
        if hm == 0.0 {
            let mut m = vec![0.0; n * n];
            for r in 0..n {
                for q in 0..n {
                    m[r * n + q] = if r + 1 < n {
                        if q == r + 1 {
                            1.0
                        } else {
                            0.0
                        }
                    } else {
                        last(0, q)
                    };
                }
            }
            let mut eig = std::mem::take(&mut self.eig);
            let r = self.workspace(n).eigenvalues(&mut m, &mut eig);
            self.eig = eig;
            return r;
        }
        let nn = self.opts.nodes;
        let m = nn + 1;
        let size = n * m;
        let s = 2.0 / hm;
        // barycentric weights of the Chebyshev points of the second kind x_k = cos(kπ/N)
        let x: Vec<f64> = (0..m).map(|k| (PI * k as f64 / nn as f64).cos()).collect();
        let bw: Vec<f64> = (0..m)
            .map(|k| {
                let e = if k == 0 || k == nn { 0.5 } else { 1.0 };
                if k % 2 == 0 {
                    e
                } else {
                    -e
                }
            })
            .collect();
        self.mat.clear();
        self.mat.resize(size * size, 0.0);
        // companion part A₀ on node 0
        for r in 0..n {
            for q in 0..n {
                let v = if r + 1 < n {
                    if q == r + 1 {
                        1.0
                    } else {
                        0.0
                    }
                } else {
                    last(0, q)
                };
                self.mat[r * size + q] += v;
            }
        }
        let mut ell = vec![0.0; m];
        let mut dell = vec![0.0; m];
        for (j, t) in terms.iter().enumerate().skip(1) {
            // θ = −h_j ↦ x = 1 − 2h_j/h_m
            let xj = 1.0 - 2.0 * t.delay / hm;
            match x.iter().position(|&xk| xk == xj) {
                Some(k) => {
                    ell.iter_mut().for_each(|v| *v = 0.0);
                    ell[k] = 1.0;
                }
                None => {
                    let mut den = 0.0;
                    for k in 0..m {
                        ell[k] = bw[k] / (xj - x[k]);
                        den += ell[k];
                    }
                    ell.iter_mut().for_each(|v| *v /= den);
                }
            }
            let neutral = t.poly.degree() == n;
            if neutral {
                for (k, dk) in dell.iter_mut().enumerate() {
                    *dk = s * (0..m).map(|i| ell[i] * self.cheb[i * m + k]).sum::<f64>();
                }
            }
            // only the last component row r = n − 1 of the boundary block
            let r = n - 1;
            for k in 0..m {
                for q in 0..n {
                    let mut v = last(j, q) * ell[k];
                    if neutral && q == n - 1 {
                        v += last(j, n) * dell[k];
                    }
                    self.mat[r * size + k * n + q] += v;
                }
            }
        }
        for j in 1..m {
            for k in 0..m {
                let djk = s * self.cheb[j * m + k];
                for r in 0..n {
                    self.mat[(j * n + r) * size + k * n + r] = djk;
                }
            }
        }
        let mut mat = std::mem::take(&mut self.mat);
        let mut eig = std::mem::take(&mut self.eig);
        let r = self.workspace(size).eigenvalues(&mut mat, &mut eig);
        self.mat = mat;
        self.eig = eig;
        r
    }

    fn finish(&self, roots: Vec<Root>, chain: NeutralChain) -> Spectrum {
        let mut eigenvalues = self.eig.clone();
        eigenvalues.sort_by(|a, b| b.re.total_cmp(&a.re));
        Spectrum {
            roots,
            eigenvalues,
            chain,
        }
    }
}

/// Newton iteration `λ ← λ − step(λ)` until the relative residual is below `tol/10`,
/// the step stalls, or `max_iter`, then one polishing step. Returns the root if its
/// residual is `≤ tol`.
pub(crate) fn newton<F>(l0: Complex64, tol: f64, max_iter: usize, f: &F) -> Option<Root>
where
    F: Fn(Complex64) -> (f64, Option<Complex64>),
{
    let mut l = l0;
    let (mut res, mut step) = f(l);
    for _ in 0..max_iter {
        if res <= 0.1 * tol {
            break;
        }
        let Some(s) = step else { break };
        let next = l - s;
        if !(next.re.is_finite() && next.im.is_finite()) {
            return None;
        }
        l = next;
        (res, step) = f(l);
        if s.norm() <= 4.0 * f64::EPSILON * l.norm() {
            break;
        }
    }
    // One polishing step past the tolerance (quadratic convergence makes it nearly free),
    // kept only if it does not increase the residual.
    if let Some(s) = step.filter(|_| res.is_finite() && res <= tol && res > 0.0) {
        let next = l - s;
        let (r2, _) = f(next);
        if r2 <= res {
            l = next;
            res = r2;
        }
    }
    if res.is_finite() && res <= tol {
        Some(Root {
            value: l,
            residual: res,
        })
    } else {
        None
    }
}

/// A root with a tiny imaginary part that is really real (Newton stopped once the residual
/// was small enough): re-run Newton from its real part, which stays on the real axis, and
/// keep the real root if it lands nearby. Otherwise a simple real root would be reported
/// as a conjugate pair.
pub(crate) fn snap_real<F>(r: Root, tol: f64, max_iter: usize, f: &F) -> Root
where
    F: Fn(Complex64) -> (f64, Option<Complex64>),
{
    let size = 1.0 + r.value.norm();
    if r.value.im == 0.0 || r.value.im.abs() > 1e-6 * size {
        return r;
    }
    match newton(Complex64::new(r.value.re, 0.0), tol, max_iter, f) {
        Some(mut real) if (real.value - r.value).norm() <= 1e-6 * size => {
            real.value.im = 0.0;
            real
        }
        _ => r,
    }
}

fn refine_all<F>(cands: &[Complex64], opts: PseudospectralOptions, f: F) -> Vec<Root>
where
    F: Fn(Complex64) -> (f64, Option<Complex64>),
{
    let mut found: Vec<Root> = Vec::new();
    for &c in cands
        .iter()
        .filter(|c| c.im >= 0.0 && c.re.is_finite() && c.im.is_finite())
    {
        if let Some(mut r) = newton(c, opts.newton_tol, opts.max_newton_iter, &f) {
            r = snap_real(r, opts.newton_tol, opts.max_newton_iter, &f);
            if r.value.im < 0.0 {
                r.value = r.value.conj();
            }
            let dup = found
                .iter()
                .any(|q| (q.value - r.value).norm() <= 1e-8 * (1.0 + r.value.norm()));
            if !dup {
                found.push(r);
            }
        }
    }
    let mut all: Vec<Root> = Vec::with_capacity(2 * found.len());
    for r in found {
        all.push(r);
        if r.value.im != 0.0 {
            all.push(Root {
                value: r.value.conj(),
                residual: r.residual,
            });
        }
    }
    all.sort_by(|a, b| {
        b.value
            .re
            .total_cmp(&a.value.re)
            .then(b.value.im.total_cmp(&a.value.im))
    });
    all
}
