//! The Bendixson function of the constant-speed model, (2.2.32)–(2.2.33).

use super::NonlinearError;
use crate::groups::Groups;
use crate::model::ConstantSpeed;
use crate::params::Params;

/// B(φ, σ) = ∂σ̇/∂σ + ∂φ̇/∂φ = −α_V θ_a cos²φ of (2.2.33), for the constant-speed model
/// (2.2.9a–b) [1/s].
///
/// It does not depend on σ and has the sign of −α_V θ_a everywhere (the ERRATA: ≤ 0 for
/// α_V θ_a > 0, not "positive or zero" as the text says), vanishing only on the lines
/// φ = ±π/2; by Bendixson's criterion (2.2.32) there is no limit cycle in the strip
/// |φ| < π/2 unless a V = 0, when the system is Hamiltonian.
///
/// # Method
/// σ̇ of (2.2.9a) is affine in σ with slope −α_V θ_a cos²φ; φ̇ = σ does not depend on φ.
///
/// ## Reference
/// Thesis §2.2.6; ERRATA.md, entry (2.2.33).
pub fn bendixson(params: &Params, phi: f64, sigma: f64) -> Result<f64, NonlinearError> {
    params.validate()?;
    params.undamped_only("the Bendixson criterion values")?;
    super::finite("phi", phi)?;
    super::finite("sigma", sigma)?;
    let g = Groups::new(params);
    Ok(-g.alpha_V * g.theta_a * phi.cos().powi(2))
}

/// B(φ, σ) by central differences of the model's right-hand side
/// [`ConstantSpeed::sigma_dot`] (step `h` in σ; ∂φ̇/∂φ = 0 exactly since φ̇ = σ): an
/// independent check of [`bendixson`].
pub fn bendixson_numerical(
    params: &Params,
    phi: f64,
    sigma: f64,
    h: f64,
) -> Result<f64, NonlinearError> {
    params.validate()?;
    params.undamped_only("the Bendixson criterion values")?;
    super::finite("phi", phi)?;
    super::finite("sigma", sigma)?;
    super::check("h", h, |v| v > 0.0, "the difference step must be > 0")?;
    let m = ConstantSpeed::new(params);
    use crate::model::EquationsOfMotion;
    let rhs = |s: f64, p: f64| {
        let x = [s, p, 0.0, 0.0, 0.0];
        let mut dx = [0.0; 5];
        // the constant-speed right-hand side never fails
        let _ = m.rhs(0.0, &x, None, &mut dx);
        (dx[0], dx[1])
    };
    let dsig = (rhs(sigma + h, phi).0 - rhs(sigma - h, phi).0) / (2.0 * h);
    let dphi = (rhs(sigma, phi + h).1 - rhs(sigma, phi - h).1) / (2.0 * h);
    Ok(dsig + dphi)
}
