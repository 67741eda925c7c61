//! Data for phase portraits (Figs 2.6, 2.8, B.1, B.2): the graphical solution f, g of
//! (2.2.26)–(2.2.27), level curves of c₂ (2.2.18), and starting points of separatrices.
//! No plotting here: the figures are drawn elsewhere from these numbers.

use super::equilibria::{ConstantSpeedEquilibrium, EquilibriumType};
use super::{check, Balance, NonlinearError};
use crate::energy::conserved_c2;
use crate::params::{Params, SpringLaw};
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// The two curves of the graphical solution of (2.2.24), Fig 2.6.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraphicalSolution {
    /// φ samples in [−π/2, π/2].
    pub phi: Vec<f64>,
    /// f(φ) = S(φ) (sinh φ, (2.2.27)).
    pub f: Vec<f64>,
    /// g(φ) = ζ_g sin φ + ζ_V q(φ) (2.2.26); for θ_h = 4, ζ_g sin φ + 2ζ_V(sin 2φ − sin 4φ).
    pub g: Vec<f64>,
    /// The crossings φ* (the equilibria), ascending.
    pub crossings: Vec<f64>,
}

/// f and g of (2.2.26)–(2.2.27) on `n` points of [−π/2, π/2], for any θ_h and spring law,
/// with their crossings (the equilibria).
pub fn graphical_solution(
    zeta_g: f64,
    zeta_v: f64,
    theta_h: f64,
    spring: SpringLaw,
    n: usize,
) -> Result<GraphicalSolution, NonlinearError> {
    let bal = Balance::from_zeta(zeta_g, zeta_v, theta_h, spring)?;
    check(
        "n",
        n as f64,
        |v| (2.0..=1e7).contains(&v),
        "between 2 and 10⁷ samples",
    )?;
    let phi: Vec<f64> = (0..n)
        .map(|i| -FRAC_PI_2 + std::f64::consts::PI * i as f64 / (n - 1) as f64)
        .collect();
    let f: Vec<f64> = phi.iter().map(|&p| spring.torque(p)).collect();
    let g: Vec<f64> = phi
        .iter()
        .map(|&p| zeta_g * p.sin() + zeta_v * super::balance::q_term(theta_h, p))
        .collect();
    let mut buf = Vec::new();
    let crossings = super::equilibria::all_roots(&bal, &mut buf)
        .into_iter()
        .map(|r| r.0)
        .collect();
    Ok(GraphicalSolution {
        phi,
        f,
        g,
        crossings,
    })
}

/// Values of c₂(σ, φ) of (2.2.18) on a grid, for contouring (Fig 2.8; conserved when a = 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct C2Grid {
    /// φ at the columns.
    pub phi: Vec<f64>,
    /// σ at the rows.
    pub sigma: Vec<f64>,
    /// Row-major: `values[j * phi.len() + i]` = c₂(`sigma[j]`, `phi[i]`).
    pub values: Vec<f64>,
    /// c₂ at each saddle: the levels of the separatrices.
    pub saddle_levels: Vec<f64>,
}

/// c₂ of (2.2.18) ([`conserved_c2`]) on an `n_phi × n_sigma` grid over `phi` × `sigma`,
/// with the levels through the saddles.
pub fn c2_grid(
    params: &Params,
    phi: (f64, f64),
    sigma: (f64, f64),
    n_phi: usize,
    n_sigma: usize,
) -> Result<C2Grid, NonlinearError> {
    params.validate()?;
    params.undamped_only("the c₂ grids")?;
    for (f, (lo, hi)) in [("phi", phi), ("sigma", sigma)] {
        super::finite(&format!("{f} lower bound"), lo)?;
        check(
            &format!("{f} upper bound"),
            hi,
            |v| v > lo,
            &format!("must exceed the lower bound {lo}"),
        )?;
    }
    for (f, n) in [("n_phi", n_phi), ("n_sigma", n_sigma)] {
        check(
            f,
            n as f64,
            |v| (2.0..=1e4).contains(&v),
            "between 2 and 10⁴ points",
        )?;
    }
    let lin = |(lo, hi): (f64, f64), n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    };
    let ps = lin(phi, n_phi);
    let ss = lin(sigma, n_sigma);
    let mut values = Vec::with_capacity(n_phi * n_sigma);
    for &s in &ss {
        for &p in &ps {
            values.push(conserved_c2(params, s, p));
        }
    }
    let saddle_levels = super::constant_speed_equilibria(params)?
        .iter()
        .filter(|e| e.kind == EquilibriumType::Saddle)
        .map(|e| conserved_c2(params, 0.0, e.phi))
        .collect();
    Ok(C2Grid {
        phi: ps,
        sigma: ss,
        values,
        saddle_levels,
    })
}

/// A starting point of a separatrix: a saddle displaced by `eps` along an eigenvector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeparatrixSeed {
    /// The saddle's tilt φ*.
    pub saddle_phi: f64,
    /// Start state (σ, φ).
    pub start: [f64; 2],
    /// Unit eigenvector (σ, φ) along which it starts.
    pub direction: [f64; 2],
    /// The eigenvalue: > 0 on the unstable manifold (integrate forward in time), < 0 on the
    /// stable manifold (integrate backward).
    pub eigenvalue: f64,
}

/// Four separatrix seeds per saddle (both signs along the unstable and the stable
/// eigenvector), displaced by `eps` from the saddle.
pub fn separatrix_seeds(
    equilibria: &[ConstantSpeedEquilibrium],
    eps: f64,
) -> Result<Vec<SeparatrixSeed>, NonlinearError> {
    check(
        "eps",
        eps,
        |v| v > 0.0 && v < 1.0,
        "the displacement must lie in (0, 1)",
    )?;
    let mut out = Vec::new();
    for e in equilibria
        .iter()
        .filter(|e| e.kind == EquilibriumType::Saddle)
    {
        for (lambda, v) in e.real_eigenvectors() {
            for sgn in [1.0, -1.0] {
                out.push(SeparatrixSeed {
                    saddle_phi: e.phi,
                    start: [sgn * eps * v[0], e.phi + sgn * eps * v[1]],
                    direction: [sgn * v[0], sgn * v[1]],
                    eigenvalue: lambda,
                });
            }
        }
    }
    Ok(out)
}

/// Default nodes per axis of a portrait's grids (the domain map of Fig 2.7, the c₂ grid).
pub const DEFAULT_PORTRAIT_RESOLUTION: usize = 300;

/// The options of `wobble portrait`, declared once ([`crate::options`]); the figure and the
/// parameters are the portrait asked for.
#[derive(derive_setters::Setters, Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PortraitOptions {
    /// Nodes per axis of the domain map (Fig 2.7) and of the c₂ grid (phase portraits),
    /// 20..=2000. Default [`DEFAULT_PORTRAIT_RESOLUTION`].
    pub resolution: usize,
}

impl Default for PortraitOptions {
    fn default() -> Self {
        PortraitOptions {
            resolution: DEFAULT_PORTRAIT_RESOLUTION,
        }
    }
}

impl crate::options::Declared for PortraitOptions {
    const ANALYSIS: &'static str = "portrait";

    fn declarations() -> &'static [crate::options::Decl<Self>] {
        &PORTRAIT_OPTIONS
    }
}

static PORTRAIT_OPTIONS: [crate::options::Decl<PortraitOptions>; 1] = {
    use crate::options::count_option;
    [count_option!(
        "resolution",
        resolution as usize,
        20,
        2000,
        "",
        "Nodes per axis of the domain map (Fig 2.7) and of the c₂ grid (phase portraits)"
    )]
};
