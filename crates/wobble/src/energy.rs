//! Energies and the conserved quantity of §2.2.3, per unit m h² (units 1/s²).

use crate::groups::Groups;
use crate::params::Params;

/// Total energy E_t = E_k + E_g + E_st (2.2.13)–(2.2.17) of the board moving at relative
/// longitudinal speed `rho` = ρ̃ [1/s] (α_V in the constant-speed model), per unit m h².
///
/// With the errata: the constant term of E_k (2.2.14) is ½ρ̃² (the print has α_V²), and
/// (2.2.17) has ½σ² (the print has ½ sin² φ). For the self-balancing board (§2.1) this is
/// exactly conserved; the relative energy error (A.0.1) is
/// (E_t(t) − E_t(0))/E_t(0). In the constant-speed model it is not conserved: the
/// constraint force that holds the speed does work.
///
/// E_k = ½|v_C|²/h² = ½ρ̃²((1 − θ_h sin²φ)² + θ_a² sin²φ) + ½ρ̃θ_a σ sin 2φ + ½σ²,
/// E_g = α_g²(cos φ − 1), E_st = α_st² cosh φ (or α_st²(1 + φ²/2) for the linear spring).
pub fn total_energy(params: &Params, rho: f64, sigma: f64, phi: f64) -> f64 {
    let g = Groups::new(params);
    let s = phi.sin();
    let s2 = s * s;
    let ek = 0.5 * rho * rho * ((1.0 - g.theta_h * s2).powi(2) + g.theta_a * g.theta_a * s2)
        + 0.5 * rho * g.theta_a * sigma * (2.0 * phi).sin()
        + 0.5 * sigma * sigma;
    let eg = g.alpha_g * g.alpha_g * (phi.cos() - 1.0);
    let est = g.alpha_st * g.alpha_st * params.spring.potential(phi);
    ek + eg + est
}

/// The conserved quantity c₂ of the constant-speed board when a = 0 (2.2.18):
/// c₂ = ½σ² + α_g² cos φ + α_st² cosh φ − ¼ α_V² θ_h² sin⁴φ + ½ α_V² θ_h sin²φ.
///
/// Along any solution dc₂/dt = −α_V θ_a cos²φ σ² (see [`conserved_c2_rate`]), so it is
/// conserved exactly when α_V θ_a = 0.
pub fn conserved_c2(params: &Params, sigma: f64, phi: f64) -> f64 {
    let g = Groups::new(params);
    let s2 = phi.sin().powi(2);
    let av2 = g.alpha_V * g.alpha_V;
    0.5 * sigma * sigma
        + g.alpha_g * g.alpha_g * phi.cos()
        + g.alpha_st * g.alpha_st * params.spring.potential(phi)
        - 0.25 * av2 * g.theta_h * g.theta_h * s2 * s2
        + 0.5 * av2 * g.theta_h * s2
}

/// dc₂/dt = −α_V θ_a cos²φ σ² along solutions of (2.2.9).
pub fn conserved_c2_rate(params: &Params, sigma: f64, phi: f64) -> f64 {
    let g = Groups::new(params);
    -g.alpha_V * g.theta_a * phi.cos().powi(2) * sigma * sigma
}
