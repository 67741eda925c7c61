//! Linearisation about straight-line motion: the closed-form Jacobians of the thesis and a
//! general numerical `linearise` for any model, which checks them.

use crate::error::ModelError;
use crate::groups::Groups;
use crate::model::{EquationsOfMotion, Lag, ModelKind};
use crate::params::Params;

/// A dense row-major square matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    /// Dimension.
    pub n: usize,
    /// Entries, row-major.
    pub a: Vec<f64>,
}

impl Matrix {
    /// The zero matrix.
    pub fn zeros(n: usize) -> Self {
        Matrix {
            n,
            a: vec![0.0; n * n],
        }
    }
    /// From rows.
    pub fn from_rows<const N: usize>(rows: [[f64; N]; N]) -> Self {
        Matrix {
            n: N,
            a: rows.iter().flatten().copied().collect(),
        }
    }
    /// Entry (i, j).
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }
    /// Largest absolute entry of self − other.
    pub fn max_diff(&self, other: &Matrix) -> f64 {
        self.a
            .iter()
            .zip(&other.a)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }
    /// Largest absolute entry.
    pub fn max_abs(&self) -> f64 {
        self.a.iter().map(|x| x.abs()).fold(0.0, f64::max)
    }
}

/// J of the self-balancing board (2.1.41), state (ρ̃, σ, φ) about (α_V, 0, 0).
pub fn jacobian_self_balancing(p: &Params) -> Matrix {
    let g = Groups::new(p);
    let k = g.alpha_g.powi(2) - g.alpha_st.powi(2) - g.alpha_V.powi(2) * g.theta_h;
    Matrix::from_rows([
        [0.0, 0.0, 0.0],
        [0.0, -g.alpha_V * g.theta_a, k],
        [0.0, 1.0, 0.0],
    ])
}

/// J of the constant-speed board (2.2.19), state (σ, φ).
pub fn jacobian_constant_speed(p: &Params) -> Matrix {
    let g = Groups::new(p);
    let k = g.alpha_g.powi(2) - g.alpha_st.powi(2) - g.alpha_V.powi(2) * g.theta_h;
    // the rigid connection on damped trucks transmits c_t φ̇ more: α_st² ε σ = c_t σ/(m h²)
    let damping = p.c_t / (p.m * p.h * p.h);
    Matrix::from_rows([[-g.alpha_V * g.theta_a - damping, k], [1.0, 0.0]])
}

/// J of the PD skater on damped trucks (c_t > 0), state (σ, φ, β): β̇ = (p φ + d σ − β)/ε,
/// σ̇ = α_g² φ − α_V² θ_h β − α_st² (p φ + d σ) − α_V θ_a β̇ (the linearised (3.1.18a) with
/// ν = β̇, ε = c_t/s_t); `None` when s_t = 0 or c_t = 0 (then [`jacobian_pd`]).
pub fn jacobian_pd_damped(p: &Params) -> Option<Matrix> {
    let l = linearisation_delayed_pd_damped(p)?;
    let n = 3;
    let mut j = Matrix::zeros(n);
    for t in 0..n * n {
        j.a[t] = l.j.a[t] + l.t0.a[t];
    }
    Some(j)
}

/// J, T₀, T₁ (= 0) of the delayed skater on damped trucks (c_t > 0), state (σ, φ, β): a
/// *retarded* DDE x′ = J x + T₀ x(t − τ), with m_c = p φ(t − τ) + d σ(t − τ) and
/// β̇ = (m_c − β)/ε, σ̇ = α_g² φ − α_V² θ_h β − α_st² m_c − α_V θ_a β̇ (the linearised
/// (3.1.18a), ε = c_t/s_t). `None` when s_t = 0 or c_t = 0 (then
/// [`linearisation_delayed_pd`]).
pub fn linearisation_delayed_pd_damped(p: &Params) -> Option<DelayedLinearisation> {
    let g = Groups::new(p);
    let (pp, d) = (g.p?, g.d?);
    if p.c_t <= 0.0 {
        return None;
    }
    let eps = p.c_t / p.s_t;
    let avta = g.alpha_V * g.theta_a;
    let w = g.alpha_st.powi(2) + avta / eps; // ∂σ̇/∂m_c through α_st² m_c and α_V θ_a β̇
    let avth = g.alpha_V.powi(2) * g.theta_h;
    Some(DelayedLinearisation {
        j: Matrix::from_rows([
            [0.0, g.alpha_g.powi(2), -avth + avta / eps],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0 / eps],
        ]),
        t0: Matrix::from_rows([
            [-w * d, -w * pp, 0.0],
            [0.0, 0.0, 0.0],
            [d / eps, pp / eps, 0.0],
        ]),
        t1: Matrix::zeros(3),
        tau: p.tau,
    })
}

/// J of the PD skater (3.3.10), state (σ, φ); `None` when 1 + α_V θ_a d = 0 (the implicit
/// equation is singular at the origin) or s_t = 0.
pub fn jacobian_pd(p: &Params) -> Option<Matrix> {
    let g = Groups::new(p);
    let (pp, d) = (g.p?, g.d?);
    let den = 1.0 + g.alpha_V * g.theta_a * d;
    if den == 0.0 {
        return None;
    }
    let s = g.stiffness();
    Some(Matrix::from_rows([
        [
            -(g.alpha_V * g.theta_a * pp + s * d) / den,
            (g.alpha_g.powi(2) - s * pp) / den,
        ],
        [1.0, 0.0],
    ]))
}

/// The delayed PD skater's linearisation x′ = J x + T₀ x(t−τ) + T₁ x′(t−τ) (3.4.4)–(3.4.6),
/// state (σ, φ).
#[derive(Debug, Clone, PartialEq)]
pub struct DelayedLinearisation {
    /// J of (3.4.5).
    pub j: Matrix,
    /// T₀ of (3.4.5).
    pub t0: Matrix,
    /// T₁ of (3.4.6).
    pub t1: Matrix,
    /// τ \[s\].
    pub tau: f64,
}

/// J, T₀, T₁ of (3.4.5)–(3.4.6); `None` when s_t = 0.
pub fn linearisation_delayed_pd(p: &Params) -> Option<DelayedLinearisation> {
    let g = Groups::new(p);
    let (pp, d) = (g.p?, g.d?);
    let s = g.stiffness();
    let avta = g.alpha_V * g.theta_a;
    Some(DelayedLinearisation {
        j: Matrix::from_rows([[0.0, g.alpha_g.powi(2)], [1.0, 0.0]]),
        t0: Matrix::from_rows([[-avta * pp - s * d, -s * pp], [0.0, 0.0]]),
        t1: Matrix::from_rows([[-avta * d, 0.0], [0.0, 0.0]]),
        tau: p.tau,
    })
}

/// The state components that take part in the linear stability of straight-line motion:
/// (ρ̃, σ, φ) for the self-balancing board, (σ, φ) otherwise; X, Y, ψ are cyclic.
pub fn reduced_indices(kind: ModelKind) -> &'static [usize] {
    match kind {
        ModelKind::SelfBalancing => &[0, 1, 2],
        _ => &[0, 1],
    }
}

/// The straight-line motion (2.1.39)/(2.2.10)/(3.3.8) as a full state.
pub fn straight_line_state(kind: ModelKind, p: &Params) -> Vec<f64> {
    match kind {
        ModelKind::SelfBalancing => vec![p.V / p.h, 0.0, 0.0, 0.0, 0.0, 0.0],
        _ => vec![0.0; 5],
    }
}

/// Numerical linearisation of any model about straight-line motion by central differences
/// (step 1e-6 relative; error O(1e-10) for these smooth right-hand sides), on the reduced
/// state. For a delayed model it returns (∂f/∂x, ∂f/∂x(t−τ), ∂f/∂x′(t−τ)); for the others
/// the last two are zero.
pub fn linearise<M: EquationsOfMotion>(
    model: &M,
    p: &Params,
) -> Result<(Matrix, Matrix, Matrix), ModelError> {
    let kind = model.kind();
    // on damped trucks the board tilt β (the last state) joins (σ, φ)
    let mut idx = reduced_indices(kind).to_vec();
    let mut x0 = straight_line_state(kind, p);
    if model.dim() > x0.len() {
        idx.push(x0.len());
        x0.resize(model.dim(), 0.0);
    }
    let n = idx.len();
    let dim = x0.len();
    let zero = vec![0.0; dim];
    let mut lag_x = zero.clone();
    let mut lag_dx = zero.clone();
    // the delayed model's history of straight motion: same state, zero derivative (σ, φ part)
    lag_x.copy_from_slice(&x0);
    lag_dx.copy_from_slice(&zero);
    let eval = |x: &[f64], lx: &[f64], ldx: &[f64]| -> Result<Vec<f64>, ModelError> {
        let mut out = vec![0.0; dim];
        model.rhs(0.0, x, Some(Lag { x: lx, dx: ldx }), &mut out)?;
        Ok(out)
    };
    let mut mats = [Matrix::zeros(n), Matrix::zeros(n), Matrix::zeros(n)];
    for (which, mat) in mats.iter_mut().enumerate() {
        if which > 0 && !kind.is_delayed() {
            continue;
        }
        for (c, &j) in idx.iter().enumerate() {
            let h = 1e-6 * (1.0 + x0[j].abs());
            let mut plus = [x0.clone(), lag_x.clone(), lag_dx.clone()];
            let mut minus = [x0.clone(), lag_x.clone(), lag_dx.clone()];
            plus[which][j] += h;
            minus[which][j] -= h;
            let fp = eval(&plus[0], &plus[1], &plus[2])?;
            let fm = eval(&minus[0], &minus[1], &minus[2])?;
            for (r, &i) in idx.iter().enumerate() {
                mat.a[r * n + c] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
    }
    let [a, b, c] = mats;
    Ok((a, b, c))
}
