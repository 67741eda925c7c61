//! Which solution of the neutral delayed skater physics picks after a push (issue 19).
//!
//! The delayed skater (3.4.3) has a massless board: its tilt β = S⁻¹(m_c) follows the delayed
//! torque m_c = p φ(t−τ) + d σ(t−τ) instantly, so the push σ(0) = 0.1 of App. E (history:
//! straight running, σ = φ = 0 on [−τ, 0)) makes β jump at t = τ and ν = β̇ an impulse.
//! Two solutions are in use (wobble_ode::SolutionConcept): the pointwise one (σ continuous,
//! the thesis's and NDSolve's) and Hale's (𝒟 = σ + α_V θ_a cos φ sin β continuous, σ jumps).
//!
//! # The regularised board, derived here by hand
//!
//! Give the trucks a small damper c_t. The virtual power (3.1.10) gets the damper's term,
//! δP = (m g h sin φ − M_c) δφ̇ + (M_c − s_t sinh β − c_t β̇) δβ̇; the board is still massless
//! (the energy of acceleration (3.1.6) does not contain ν̇), so the coefficient of δβ̇ is 0:
//!
//! ```text
//! c_t β̇ = M_c − s_t S(β)   ⇒   β̇ = (s_t / c_t) (m_c(t) − S(β)),   m_c = p φ(t−τ) + d σ(t−τ),
//! ```
//!
//! and the skater's equation is (3.1.18a) with this β and ν = β̇ (the pseudo force Γ of
//! (3.1.13) is unchanged):
//!
//! ```text
//! σ̇ = F₀ + F₁ β̇,  F₀ = −α_V² θ_h cos φ sin β + ½ α_V² θ_h² sin 2φ sin² β + α_g² sin φ − α_st² m_c,
//!                 F₁ = −α_V θ_a cos φ cos β,        φ̇ = σ.
//! ```
//!
//! State (σ, φ, β): a *retarded* DDE (no σ̇(t−τ)), with no ambiguity. The board starts in
//! balance with the history's torque, S(β(0)) = m_c(0) = 0, so the push is the only jump.
//! As c_t → 0, β has a boundary layer of width ~c_t/s_t after each jump of m_c, across which
//! ∫F₁ β̇ dt = −α_V θ_a cos φ Δ(sin β): exactly Hale's jump. The test measures it.

use wobble::groups::Groups;
use wobble::simulate::{SimOptions, SimProblem};
use wobble::{cases, ModelKind, Params};
use wobble_ode::{solve_neutral, Method, NeutralDdeSystem, Options, RhsError, SolutionConcept};

/// The delayed skater with a truck damper c_t [N m s] (sinh spring), state (σ, φ, β).
struct Damped {
    av: f64,
    th: f64,
    ta: f64,
    ag2: f64,
    ast2: f64,
    p: f64,
    d: f64,
    tau: f64,
    /// s_t / c_t [1/s].
    rate: f64,
}

impl Damped {
    fn new(q: &Params, c_t: f64) -> Self {
        let g = Groups::new(q);
        Damped {
            av: g.alpha_V,
            th: g.theta_h,
            ta: g.theta_a,
            ag2: g.alpha_g * g.alpha_g,
            ast2: g.alpha_st * g.alpha_st,
            p: q.P / q.s_t,
            d: q.D / q.s_t,
            tau: q.tau,
            rate: q.s_t / c_t,
        }
    }
}

impl NeutralDdeSystem for Damped {
    fn dim(&self) -> usize {
        3
    }
    fn delay(&self) -> f64 {
        self.tau
    }
    fn rhs(
        &self,
        _t: f64,
        x: &[f64],
        xl: &[f64],
        _dxl: &[f64],
        dx: &mut [f64],
    ) -> Result<(), RhsError> {
        let (sigma, phi, beta) = (x[0], x[1], x[2]);
        let m_c = self.p * xl[1] + self.d * xl[0];
        let nu = self.rate * (m_c - beta.sinh());
        let (sb, cb) = beta.sin_cos();
        let (s, c) = phi.sin_cos();
        let av2 = self.av * self.av;
        let f0 = -av2 * self.th * c * sb
            + 0.5 * av2 * self.th * self.th * (2.0 * phi).sin() * sb * sb
            + self.ag2 * s
            - self.ast2 * m_c;
        let f1 = -self.av * self.ta * c * cb;
        dx[0] = f0 + f1 * nu;
        dx[1] = sigma;
        dx[2] = nu;
        Ok(())
    }
}

const TIMES: [f64; 3] = [1.0, 3.0, 6.0];
const C_T: [f64; 4] = [0.3, 0.1, 0.03, 0.01];

/// φ at [`TIMES`] of the damped board.
fn damped_phi(q: &Params, c_t: f64) -> Vec<f64> {
    let sys = Damped::new(q, c_t);
    let zero = |_t: f64, x: &mut [f64], dx: &mut [f64]| {
        x.fill(0.0);
        dx.fill(0.0);
    };
    // β(0) = S⁻¹(m_c(0)) = 0: in balance with the history's torque.
    let x0 = [q.initial.sigma, q.initial.phi, 0.0];
    let mut opts = Options::new(Method::Dop853, 1e-10, 1e-12);
    opts.max_steps = 2_000_000;
    // The board mode λ ≈ −s_t/c_t is stiff for an explicit method: bound the step inside
    // DOP853's stability region (|hλ| ≲ 6) so that no trial step overflows sinh β. (On
    // [0, τ] β ≡ 0 and the controller would otherwise grow the step to τ.)
    opts.h_max = 3.0 / sys.rate;
    let t_end = TIMES[TIMES.len() - 1];
    let sol = solve_neutral(&sys, &zero, 0.0, &x0, t_end, &opts, &[]).unwrap();
    TIMES
        .iter()
        .map(|&t| {
            let mut x = [0.0; 3];
            sol.eval(t, &mut x).unwrap();
            x[1]
        })
        .collect()
}

/// φ at [`TIMES`] of the massless board (the product's model) under a solution concept.
fn massless_phi(q: &Params, solution: SolutionConcept) -> Vec<f64> {
    let sim = SimProblem::new(ModelKind::DelayedPd, q)
        .options(
            SimOptions::default()
                .t_end(TIMES[TIMES.len() - 1])
                .rtol(1e-11)
                .atol(1e-13)
                .solution(solution),
        )
        .solve()
        .unwrap();
    assert_eq!(sim.solution_concept(), Some(solution));
    TIMES.iter().map(|&t| sim.state(t).unwrap()[1]).collect()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn damped_board_converges_to_hales_solution() {
    // Case E.2 (Table E.1: P = 46 N m, D = 20 N m s, τ = 0.294 s, V = 2 m/s, σ(0) = 0.1).
    let q = cases::get("E.2").unwrap().params;
    let hale = massless_phi(&q, SolutionConcept::Hale);
    let pointwise = massless_phi(&q, SolutionConcept::Pointwise);
    let gap = dist(&hale, &pointwise);
    let mut to_hale = Vec::new();
    let mut to_pointwise = Vec::new();
    for c_t in C_T {
        let phi = damped_phi(&q, c_t);
        to_hale.push(dist(&phi, &hale));
        to_pointwise.push(dist(&phi, &pointwise));
    }
    let orders: Vec<f64> = (1..C_T.len())
        .map(|i| (to_hale[i - 1] / to_hale[i]).ln() / (C_T[i - 1] / C_T[i]).ln())
        .collect();
    println!(
        "E.2, φ at t = {TIMES:?}: Hale {hale:?}, pointwise {pointwise:?} (gap {gap:.3e})\n\
         max |φ_c − φ_Hale| for c_t = {C_T:?}: {to_hale:?} (orders {orders:.3?})\n\
         max |φ_c − φ_pointwise|: {to_pointwise:?}"
    );
    // The two concepts differ by far more than the distances measured below.
    assert!(gap > 1e-3, "gap {gap:e}");
    // The damped runs approach Hale's solution monotonically, at first order in c_t
    // (the boundary layer after each jump has width ~ c_t / s_t): measured 1.006, 1.002, 1.001;
    // distances 2.5e-3, 8.1e-4, 2.4e-4, 8.1e-5 rad against a concept gap of 1.2e-2 rad.
    for w in to_hale.windows(2) {
        assert!(w[1] < w[0], "{to_hale:?}");
    }
    let last = orders[orders.len() - 1];
    assert!((0.9..1.1).contains(&last), "order {last}, all {orders:?}");
    // …and not the pointwise one: at c_t = 0.01 N m s the pointwise solution is ~ the gap
    // away, Hale's a hundred times closer.
    let n = C_T.len() - 1;
    assert!(to_pointwise[n] > 0.5 * gap, "{to_pointwise:?}");
    assert!(to_hale[n] < 0.01 * gap, "{to_hale:?} gap {gap:e}");
}

#[test]
fn concepts_agree_without_a_push() {
    // With a history that matches the initial state (constant history at x0) there is no
    // jump at t = 0, nothing to propagate, and both concepts compute the same run, bit for
    // bit: every result that does not start with a push (the linear analysis does not
    // simulate at all) is the same under both.
    let q = cases::get("E.4").unwrap().params;
    let run = |solution| {
        SimProblem::new(ModelKind::DelayedPd, &q)
            .history(wobble::simulate::History::Constant)
            .options(SimOptions::default().t_end(5.0).solution(solution))
            .solve()
            .unwrap()
    };
    let (a, b) = (run(SolutionConcept::Hale), run(SolutionConcept::Pointwise));
    assert!(a.solution.jumps().is_empty());
    assert_eq!(a.solution.t(), b.solution.t());
    assert_eq!(a.solution.x_final(), b.solution.x_final());
}

/// The product's damped model (truck damping `c_t`, issue 16: β a state, the delayed skater a
/// retarded DDE, Radau5 picked automatically for small c_t) is the same regularisation: it
/// agrees with the hand-derived [`Damped`] board above at every c_t (an independent check of
/// both), and therefore converges to Hale's solution, not the pointwise one.
#[test]
fn the_products_damped_trucks_converge_to_hales_solution_too() {
    let q = cases::get("E.2").unwrap().params;
    let hale = massless_phi(&q, SolutionConcept::Hale);
    let pointwise = massless_phi(&q, SolutionConcept::Pointwise);
    let gap = dist(&hale, &pointwise);
    let mut to_hale = Vec::new();
    for c_t in [0.1, 0.01] {
        let mut p = q;
        p.c_t = c_t;
        let sim = SimProblem::new(ModelKind::DelayedPd, &p)
            .options(
                SimOptions::default()
                    .t_end(TIMES[TIMES.len() - 1])
                    .rtol(1e-10)
                    .atol(1e-12),
            )
            .solve()
            .unwrap();
        let product: Vec<f64> = TIMES.iter().map(|&t| sim.state(t).unwrap()[1]).collect();
        let by_hand = damped_phi(&q, c_t);
        // two derivations, two solvers (Radau5 by Method::Auto vs DOP853 with a bounded step)
        assert!(
            dist(&product, &by_hand) < 1e-5,
            "c_t = {c_t}: product {product:?} vs by hand {by_hand:?}"
        );
        to_hale.push(dist(&product, &hale));
    }
    // first order in c_t: 10× smaller c_t, ~10× closer (measured by hand above: 8.1e-4, 8.1e-5)
    let ratio = to_hale[0] / to_hale[1];
    assert!((7.0..14.0).contains(&ratio), "{to_hale:?}");
    assert!(to_hale[1] < 0.01 * gap, "{to_hale:?} gap {gap:e}");
}
