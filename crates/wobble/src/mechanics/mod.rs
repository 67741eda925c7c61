//! First-principles equations of motion: the Appell–Gibbs equations evaluated numerically
//! from the kinematics alone, independent of every closed form in [`crate::model`].
//!
//! # Method
//! For coordinates q (X, Y, ψ, φ, and β for the controlled board) and pseudo-velocities π:
//! 1. the generalised velocities q̇ = G(q) π + g₀(q) are found by solving the linear system
//!    of the constraints A(q) q̇ + A₀ = 0 ((2.1.21), (2.2.2), (3.1.1)) stacked on the
//!    definitions of the pseudo-velocities B(q) q̇ = π ((2.1.23), (2.2.5), (3.1.4));
//! 2. the velocity of C is the exact directional derivative of its position
//!    r_C(q) = (X, Y, 0) + r_SC (2.1.10), v_C = (∂r_C/∂q) q̇, by a dual number;
//! 3. the acceleration is affine in π̇: a_C = a₀ + M π̇ with M = (∂v_C/∂q̇) G, and a₀ the
//!    time derivative of v_C along the motion at π̇ = 0, by nested dual numbers;
//! 4. the pseudo-forces Π are the coefficients of δπ in the virtual power of the active
//!    forces: gravity on C, the spring torque on the board, the control torque between
//!    skater and board ((2.1.29), (3.1.7)), with δv_C = M δπ and δω from (2.1.8), (3.1.8);
//! 5. Appell–Gibbs: ∂𝒜/∂π̇ = Π with 𝒜 = ½ m a_C·a_C, i.e. m Mᵀ(a₀ + M π̇) = Π, solved for π̇.
//!
//! Nothing here uses the printed equations of motion, so agreement with [`crate::model`]
//! to rounding error confirms (or refutes) each closed form.
//!
//! ## Reference
//! F. Gantmacher, *Lectures in Analytical Mechanics*, Mir, 1975 (Appell–Gibbs equations);
//! the thesis, §2.1.2–2.1.4, §2.2.2, §3.1.

mod dual;

pub use dual::{solve, Dual, Scalar};

use crate::params::{Params, SpringLaw};

/// Which board: decides the coordinates, constraints and pseudo-velocities.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// §2.1: q = (X, Y, ψ, φ), constraints (2.1.21), π = (ρ, σ) (2.1.23).
    SelfBalancing,
    /// §2.2: q = (X, Y, ψ, φ), constraints (2.2.2) with A₀ = (0, 0, −V), π = (σ).
    ConstantSpeed,
    /// §3.1: q = (X, Y, ψ, φ, β), constraints (3.1.1) in β, π = (σ, ν) (3.1.4).
    Controlled,
}

impl Variant {
    fn n(self) -> usize {
        match self {
            Variant::Controlled => 5,
            _ => 4,
        }
    }
    fn k(self) -> usize {
        match self {
            Variant::SelfBalancing => 2,
            _ => 3,
        }
    }
}

/// Dimensional parameters used by the derivation.
#[derive(Debug, Clone, Copy)]
struct Phys {
    h: f64,
    m: f64,
    g: f64,
    l: f64,
    a: f64,
    tk: f64,
    s_t: f64,
    c_t: f64,
    v: f64,
    spring: SpringLaw,
}

impl Phys {
    fn new(p: &Params) -> Self {
        Phys {
            h: p.h,
            m: p.m,
            g: p.g,
            l: p.l,
            a: p.a,
            tk: p.tan_kappa(),
            s_t: p.s_t,
            c_t: p.c_t,
            v: p.V,
            spring: p.spring,
        }
    }
}

fn spring_torque<S: Scalar>(law: SpringLaw, x: S) -> S {
    match law {
        SpringLaw::Sinh => x.sinh(),
        SpringLaw::Linear => x,
    }
}

/// Constraint rows A (k×n, row-major) and A₀ of (2.1.21)/(2.2.2)/(3.1.1).
/// The truck constraints depend on the board tilt: φ in §2, β in §3 (q[4]).
fn constraints<S: Scalar>(var: Variant, ph: &Phys, q: &[S], a: &mut [S], a0: &mut [S]) {
    let n = var.n();
    let psi = q[2];
    let tilt = if var == Variant::Controlled {
        q[4]
    } else {
        q[3]
    };
    let (sp, cp) = (psi.sin(), psi.cos());
    let st = tilt.sin() * S::cst(ph.tk);
    for x in a.iter_mut() {
        *x = S::cst(0.0);
    }
    // front truck (2.1.18)
    a[0] = -sp + cp * st;
    a[1] = cp + sp * st;
    a[2] = S::cst(ph.l - ph.a);
    // rear truck (2.1.19)
    a[n] = sp + cp * st;
    a[n + 1] = -cp + sp * st;
    a[n + 2] = S::cst(ph.l + ph.a);
    a0[0] = S::cst(0.0);
    a0[1] = S::cst(0.0);
    if var.k() == 3 {
        // constant speed (2.2.1): Ẋ cos ψ + Ẏ sin ψ = V
        a[2 * n] = cp;
        a[2 * n + 1] = sp;
        a0[2] = S::cst(-ph.v);
    }
}

/// Rows B of the pseudo-velocity definitions π = B q̇.
fn pseudo_rows<S: Scalar>(var: Variant, q: &[S], b: &mut [S]) {
    let n = var.n();
    for x in b.iter_mut() {
        *x = S::cst(0.0);
    }
    match var {
        Variant::SelfBalancing => {
            // ρ = Ẋ cos ψ + Ẏ sin ψ, σ = φ̇ (2.1.23)
            b[0] = q[2].cos();
            b[1] = q[2].sin();
            b[n + 3] = S::cst(1.0);
        }
        Variant::ConstantSpeed => b[3] = S::cst(1.0),
        Variant::Controlled => {
            // σ = φ̇, ν = β̇ (3.1.4)
            b[3] = S::cst(1.0);
            b[n + 4] = S::cst(1.0);
        }
    }
}

/// q̇ from q and π: solve [A; B] q̇ = [−A₀; π].
fn qdot<S: Scalar>(var: Variant, ph: &Phys, q: &[S], pi: &[S]) -> Vec<S> {
    let (n, k) = (var.n(), var.k());
    let mut m = vec![S::cst(0.0); n * n];
    let mut a0 = vec![S::cst(0.0); k];
    constraints(var, ph, q, &mut m[..k * n], &mut a0);
    pseudo_rows(var, q, &mut m[k * n..]);
    let mut rhs: Vec<S> = a0.iter().map(|&x| -x).chain(pi.iter().copied()).collect();
    solve(n, &mut m, &mut rhs).expect("the constraint system is regular for |a| ≤ l");
    rhs
}

/// Position of C: r_C = (X, Y, 0) + r_SC with r_SC of (2.1.10).
fn position_c<S: Scalar>(ph: &Phys, q: &[S]) -> [S; 3] {
    let (psi, phi) = (q[2], q[3]);
    let h = S::cst(ph.h);
    [
        q[0] + h * phi.sin() * psi.sin(),
        q[1] - h * phi.sin() * psi.cos(),
        h * phi.cos(),
    ]
}

/// v_C = (∂r_C/∂q) q̇, exactly, by a dual number.
fn velocity_c<S: Scalar>(ph: &Phys, q: &[S], qd: &[S]) -> [S; 3] {
    let qe: Vec<Dual<S>> = q.iter().zip(qd).map(|(&x, &e)| Dual::new(x, e)).collect();
    position_c(ph, &qe).map(|c| c.e)
}

/// Angular velocity (2.1.8) of a body tilted by `rate` about the board axis and yawing at ψ̇.
fn angular<S: Scalar>(psi: S, rate: S, psi_dot: S) -> [S; 3] {
    [rate * psi.cos(), rate * psi.sin(), psi_dot]
}

fn dot<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The pieces of the Appell–Gibbs equations at (q, π).
#[derive(Debug, Clone)]
pub struct AppellGibbs {
    /// q̇ at (q, π).
    pub qdot: Vec<f64>,
    /// v_C.
    pub v_c: [f64; 3],
    /// a₀: a_C at π̇ = 0.
    pub a0: [f64; 3],
    /// Columns of M = ∂a_C/∂π̇, one per pseudo-velocity.
    pub m_cols: Vec<[f64; 3]>,
    /// Pseudo-forces Π, one per pseudo-velocity (2.1.29)/(3.1.7).
    pub pi_forces: Vec<f64>,
}

/// Evaluate the Appell–Gibbs pieces at coordinates `q` and pseudo-velocities `pi`, with a
/// control torque `m_c_torque` \[N m\] acting between skater and board (controlled board only).
pub fn appell_gibbs(
    var: Variant,
    params: &Params,
    q: &[f64],
    pi: &[f64],
    m_c_torque: f64,
) -> AppellGibbs {
    let ph = Phys::new(params);
    let qd = qdot(var, &ph, q, pi);
    let v_c = velocity_c(&ph, q, &qd);
    // a₀ = d/dt v_C(q(t), q̇(q(t), π)) at fixed π: outer dual along q̇.
    let q1: Vec<Dual<f64>> = q.iter().zip(&qd).map(|(&x, &e)| Dual::new(x, e)).collect();
    let pi1: Vec<Dual<f64>> = pi.iter().map(|&x| Dual::cst(x)).collect();
    let qd1 = qdot(var, &ph, &q1, &pi1);
    let a0 = velocity_c(&ph, &q1, &qd1).map(|c| c.e);
    // columns of G: q̇(e_j) − q̇(0)
    let zero = vec![0.0; pi.len()];
    let g0 = qdot(var, &ph, q, &zero);
    let mut m_cols = Vec::new();
    let mut pi_forces = Vec::new();
    for j in 0..pi.len() {
        let mut e = zero.clone();
        e[j] = 1.0;
        let gj: Vec<f64> = qdot(var, &ph, q, &e)
            .iter()
            .zip(&g0)
            .map(|(a, b)| a - b)
            .collect();
        let col = velocity_c(&ph, q, &gj);
        // virtual power of the active forces for δπ = e_j
        let gravity = [0.0, 0.0, -ph.m * ph.g];
        let psi = q[2];
        let omega_s = angular(psi, gj[3], gj[2]);
        let mut power = dot(&gravity, &col);
        match var {
            Variant::Controlled => {
                let beta = q[4];
                let omega_b = angular(psi, gj[4], gj[2]);
                let mc = [-m_c_torque * psi.cos(), -m_c_torque * psi.sin(), 0.0];
                // the suspension: spring s_t S(β) and, in parallel, the truck damper
                // c_t β̇ (β̇ = q̇[4] of the actual motion) between board and ground
                let sp = ph.s_t * spring_torque(ph.spring, beta) + ph.c_t * qd[4];
                let mst = [-sp * psi.cos(), -sp * psi.sin(), 0.0];
                power += dot(&mc, &omega_s) - dot(&mc, &omega_b) + dot(&mst, &omega_b);
            }
            _ => {
                let sp = ph.s_t * spring_torque(ph.spring, q[3]);
                let mst = [-sp * psi.cos(), -sp * psi.sin(), 0.0];
                power += dot(&mst, &omega_s);
            }
        }
        m_cols.push(col);
        pi_forces.push(power);
    }
    AppellGibbs {
        qdot: qd,
        v_c,
        a0,
        m_cols,
        pi_forces,
    }
}

/// Solve m Mᵀ(a₀ + M π̇) = Π for π̇ over the listed pseudo-velocities.
fn solve_appell(ag: &AppellGibbs, m: f64, which: &[usize]) -> Vec<f64> {
    let k = which.len();
    let mut mat = vec![0.0; k * k];
    let mut rhs = vec![0.0; k];
    for (r, &i) in which.iter().enumerate() {
        for (c, &j) in which.iter().enumerate() {
            mat[r * k + c] = m * dot(&ag.m_cols[i], &ag.m_cols[j]);
        }
        rhs[r] = ag.pi_forces[i] - m * dot(&ag.m_cols[i], &ag.a0);
    }
    solve(k, &mut mat, &mut rhs).expect("positive definite Appell matrix");
    rhs
}

/// First-principles right-hand side of the self-balancing board, state
/// (ρ̃, σ, φ, X, Y, ψ) as in [`crate::model::SelfBalancing`].
pub fn self_balancing_rhs(params: &Params, x: &[f64]) -> [f64; 6] {
    let q = [x[3], x[4], x[5], x[2]];
    let pi = [x[0] * params.h, x[1]];
    let ag = appell_gibbs(Variant::SelfBalancing, params, &q, &pi, 0.0);
    let acc = solve_appell(&ag, params.m, &[0, 1]);
    [
        acc[0] / params.h,
        acc[1],
        ag.qdot[3],
        ag.qdot[0],
        ag.qdot[1],
        ag.qdot[2],
    ]
}

/// First-principles right-hand side of the constant-speed board, state (σ, φ, X, Y, ψ).
pub fn constant_speed_rhs(params: &Params, x: &[f64]) -> [f64; 5] {
    let q = [x[2], x[3], x[4], x[1]];
    let ag = appell_gibbs(Variant::ConstantSpeed, params, &q, &[x[0]], 0.0);
    let acc = solve_appell(&ag, params.m, &[0]);
    [acc[0], ag.qdot[3], ag.qdot[0], ag.qdot[1], ag.qdot[2]]
}

/// The controlled board's Appell–Gibbs equation for σ at coordinates (X, Y, ψ, φ, β),
/// pseudo-velocities (σ, ν) and control torque M_c \[N m\]. Returns
/// (σ̇, Π_ν, |∂a_C/∂ν̇|): the ν equation reads 0·ν̇ = Π_ν, so Π_ν = M_c − s_t S(β) − c_t ν
/// must vanish ((3.1.11), with the truck damper), and ∂a_C/∂ν̇ = 0 because the board is
/// massless.
pub fn controlled_sigma_dot(
    params: &Params,
    q: &[f64; 5],
    sigma: f64,
    nu: f64,
    m_c: f64,
) -> (f64, f64, f64) {
    let ag = appell_gibbs(Variant::Controlled, params, q, &[sigma, nu], m_c);
    let acc = solve_appell(&ag, params.m, &[0]);
    let mnu = ag.m_cols[1];
    (acc[0], ag.pi_forces[1], dot(&mnu, &mnu).sqrt())
}

/// A control law for [`controlled_rhs`], in dimensional torques.
#[derive(Debug, Clone, Copy)]
pub enum Control {
    /// M_c = s_t S(φ): board rigidly fixed to the skater.
    Rigid,
    /// M_c = P φ + D φ̇.
    Pd,
    /// M_c = P φ(t−τ) + D φ̇(t−τ), with (σ, φ, σ̇) at t − τ.
    DelayedPd {
        /// σ(t − τ) [rad/s].
        sigma_lag: f64,
        /// φ(t − τ) \[rad\].
        phi_lag: f64,
        /// σ̇(t − τ) [rad/s²].
        sigma_dot_lag: f64,
    },
    /// A given M_c and Ṁ_c at this instant.
    Prescribed {
        /// M_c \[N m\].
        m_c: f64,
        /// Ṁ_c [N m/s].
        m_c_dot: f64,
    },
}

/// First-principles right-hand side of the controlled board (σ, φ, X, Y, ψ).
///
/// The board tilt β is fixed by the massless board's torque balance M_c = s_t S(β)
/// (the Appell equation of ν), ν = β̇ follows from Ṁ_c; for the PD law Ṁ_c contains σ̇, and
/// since σ̇ is affine in ν the implicit equation is solved exactly from two evaluations.
pub fn controlled_rhs(params: &Params, control: Control, x: &[f64]) -> [f64; 5] {
    let (sigma, phi, psi) = (x[0], x[1], x[4]);
    let (p, d, st) = (params.P, params.D, params.s_t);
    if let (Control::Rigid, true) = (control, params.c_t > 0.0) {
        // rigid connection on damped trucks: β = φ, ν = σ, and M_c is the torque that
        // balances the board, Π_ν(M_c) = 0 (affine in M_c: two evaluations)
        let q = [x[2], x[3], psi, phi, phi];
        let pi_nu = |mc: f64| controlled_sigma_dot(params, &q, sigma, sigma, mc).1;
        let (f0, f1) = (pi_nu(0.0), pi_nu(1.0) - pi_nu(0.0));
        let m_c = -f0 / f1;
        let sd = controlled_sigma_dot(params, &q, sigma, sigma, m_c).0;
        let ag = appell_gibbs(Variant::Controlled, params, &q, &[sigma, sigma], m_c);
        return [sd, ag.qdot[3], ag.qdot[0], ag.qdot[1], ag.qdot[2]];
    }
    let m_c = match control {
        Control::Rigid => st * spring_torque(params.spring, phi),
        Control::Pd => p * phi + d * sigma,
        Control::DelayedPd {
            sigma_lag, phi_lag, ..
        } => p * phi_lag + d * sigma_lag,
        Control::Prescribed { m_c, .. } => m_c,
    };
    // β from the massless board's torque balance M_c = s_t S(β) (the Appell equation of ν)
    let mc = m_c / st;
    let beta = match params.spring {
        SpringLaw::Sinh => mc.asinh(),
        SpringLaw::Linear => mc,
    };
    // dβ/dM_c from S′(β) (implicit function theorem on M_c = s_t S(β))
    let s_prime = match params.spring {
        SpringLaw::Sinh => beta.cosh(),
        SpringLaw::Linear => 1.0,
    };
    let dbeta_dmc = 1.0 / (st * s_prime);
    let q = [x[2], x[3], psi, phi, beta];
    let sig_dot = |nu: f64| controlled_sigma_dot(params, &q, sigma, nu, m_c).0;
    let sd = match control {
        Control::Rigid => {
            let nu = dbeta_dmc
                * st
                * match params.spring {
                    SpringLaw::Sinh => phi.cosh(),
                    SpringLaw::Linear => 1.0,
                }
                * sigma;
            sig_dot(nu)
        }
        Control::Prescribed { m_c_dot, .. } => sig_dot(dbeta_dmc * m_c_dot),
        Control::DelayedPd {
            sigma_lag,
            sigma_dot_lag,
            ..
        } => sig_dot(dbeta_dmc * (p * sigma_lag + d * sigma_dot_lag)),
        Control::Pd => {
            // σ̇ = f0 + f1 ν, ν = dβ/dM_c (P σ + D σ̇)
            let f0 = sig_dot(0.0);
            let f1 = sig_dot(1.0) - f0;
            let k = dbeta_dmc;
            (f0 + f1 * k * p * sigma) / (1.0 - f1 * k * d)
        }
    };
    let ag = appell_gibbs(Variant::Controlled, params, &q, &[sigma, 0.0], m_c);
    [sd, ag.qdot[3], ag.qdot[0], ag.qdot[1], ag.qdot[2]]
}

/// First-principles right-hand side of the controlled board on damped trucks (c_t > 0),
/// state (σ, φ, X, Y, ψ, β) as in [`crate::model::Controlled`] then.
///
/// β is a coordinate of its own: the Appell equation of ν, 0·ν̇ = Π_ν with
/// Π_ν = M_c − s_t S(β) − c_t ν (affine in ν, solved from two evaluations), gives ν = β̇;
/// σ̇ follows from the σ equation at that ν. For the delayed law only (σ, φ) at t − τ
/// enter: the equation is retarded. `Control::Rigid` has no β of its own (use
/// [`controlled_rhs`]); here it is treated as `Pd` would be, so do not pass it.
pub fn controlled_damped_rhs(params: &Params, control: Control, x: &[f64]) -> [f64; 6] {
    let (sigma, phi, psi, beta) = (x[0], x[1], x[4], x[5]);
    let (p, d) = (params.P, params.D);
    let m_c = match control {
        Control::Rigid | Control::Pd => p * phi + d * sigma,
        Control::DelayedPd {
            sigma_lag, phi_lag, ..
        } => p * phi_lag + d * sigma_lag,
        Control::Prescribed { m_c, .. } => m_c,
    };
    let q = [x[2], x[3], psi, phi, beta];
    let pi_nu = |nu: f64| controlled_sigma_dot(params, &q, sigma, nu, m_c).1;
    let (f0, f1) = (pi_nu(0.0), pi_nu(1.0) - pi_nu(0.0));
    let nu = -f0 / f1;
    let sd = controlled_sigma_dot(params, &q, sigma, nu, m_c).0;
    let ag = appell_gibbs(Variant::Controlled, params, &q, &[sigma, nu], m_c);
    [
        sd, ag.qdot[3], ag.qdot[0], ag.qdot[1], ag.qdot[2], ag.qdot[4],
    ]
}

/// Kinetic energy ½ m |v_C|² \[J\] of the self-balancing board at state (ρ̃, σ, φ, X, Y, ψ),
/// from the first-principles velocity.
pub fn self_balancing_kinetic_energy(params: &Params, x: &[f64]) -> f64 {
    let q = [x[3], x[4], x[5], x[2]];
    let ag = appell_gibbs(
        Variant::SelfBalancing,
        params,
        &q,
        &[x[0] * params.h, x[1]],
        0.0,
    );
    0.5 * params.m * dot(&ag.v_c, &ag.v_c)
}

/// v_C by the rigid-body formula (2.1.9), v_S + ω × r_SC, for checking the dual-number one.
pub fn velocity_c_rigid_body(params: &Params, q: &[f64; 4], qdot: &[f64; 4]) -> [f64; 3] {
    let (psi, phi) = (q[2], q[3]);
    let h = params.h;
    let r = [
        h * phi.sin() * psi.sin(),
        -h * phi.sin() * psi.cos(),
        h * phi.cos(),
    ];
    let w = angular(psi, qdot[3], qdot[2]);
    [
        qdot[0] + w[1] * r[2] - w[2] * r[1],
        qdot[1] + w[2] * r[0] - w[0] * r[2],
        w[0] * r[1] - w[1] * r[0],
    ]
}

/// v_C from the first-principles derivation (dual-number derivative of r_C).
pub fn velocity_c_dual(params: &Params, q: &[f64; 4], qdot: &[f64; 4]) -> [f64; 3] {
    velocity_c(&Phys::new(params), q, qdot)
}

/// The constraint matrix A(q) and A₀ of a variant, row-major.
pub fn constraint_matrix(var: Variant, params: &Params, q: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (n, k) = (var.n(), var.k());
    let mut a = vec![0.0; k * n];
    let mut a0 = vec![0.0; k];
    constraints(var, &Phys::new(params), q, &mut a, &mut a0);
    (a, a0)
}
