//! The PD skater with separate reflex delays (issue 27): m_c = p φ(t − τ_P) + d σ(t − τ_D).
//!
//! # The characteristic function
//! The linearised delayed skater (3.4.5)–(3.4.8) is the board and rider (the plant) fed
//! by the controller's transfer function C(λ) = m̂_c/φ̂:
//! D(λ) = λ² − α_g² + (α_st² + α_V² θ_h + α_V θ_a λ) C(λ). With one delay,
//! C = (p + dλ) e^{−λτ}, and the coefficients of (3.4.8) ([`super::delayed_coefficients`])
//! split by the gain they carry: c = α_V θ_a d and the s d part of b = s d + α_V θ_a p
//! come with d (the signal σ = φ̇, i.e. λ φ̂), k = s p and the α_V θ_a p part of b with p
//! (s = α_st² + α_V² θ_h, [`crate::Groups::stiffness`]). Delaying each gain's signal by
//! its own lag, C = p e^{−λτ_P} + d λ e^{−λτ_D}, gives
//!
//! D(λ) = λ² − α_g² + (k + α_V θ_a p λ) e^{−λτ_P} + (s d λ + c λ²) e^{−λτ_D},
//!
//! neutral at τ_D only (the λ² e^{−λτ_D} term, the difference operator 1 + c e^{−λτ_D},
//! so the neutral chain is that of (3.4.8) with τ_D), and equal to (3.4.8) at
//! τ_P = τ_D = τ. [`wobble_spectrum::SkaterPlant::pd_two_delays`] builds exactly these terms.

use super::{
    critical::Absent, delayed_report, essentially_unstable, finite_roots, Characteristic,
    CriticalValue, Stability, StabilityError,
};
use crate::error::ParamError;
use crate::groups::Groups;
use crate::params::Params;
use wobble_spectrum::{MultiQuasiPolynomial, Pseudospectral, PseudospectralOptions, SkaterPlant};

/// The plant of the linearised skater and the dimensionless gains (p, d) = (P, D)/s_t
/// (3.3.3): g = α_g², s = α_st² + α_V² θ_h, a = α_V θ_a, the same products as
/// [`super::delayed_coefficients`] (so that τ_P = τ_D reproduces (3.4.8)'s coefficients
/// to the last bit: k = s p, b = s d + a p, c = a d). `None` when s_t = 0.
pub fn skater_plant(p: &Params) -> Option<(SkaterPlant, f64, f64)> {
    let g = Groups::new(p);
    let (pp, d) = (g.p?, g.d?);
    let plant = SkaterPlant {
        g: g.alpha_g * g.alpha_g,
        s: g.stiffness(),
        a: g.alpha_V * g.theta_a,
    };
    Some((plant, pp, d))
}

/// The refusal of damped trucks with separate delays: the two-delay function above is
/// derived for the undamped board (c_t = 0) only.
fn undamped(p: &Params) -> Result<(), StabilityError> {
    if p.c_t == 0.0 {
        return Ok(());
    }
    Err(StabilityError::Param(ParamError::OutOfRange {
        field: "c_t".into(),
        value: p.c_t,
        allowed: "separate reflex delays (tau_P, tau_D ≠ tau) are derived for the undamped \
                  board only: c_t must be 0 with them"
            .into(),
    }))
}

/// The characteristic function of the PD skater with separate delays at `p`
/// (module docs): τ_P = [`Params::tau_p`], τ_D = [`Params::tau_d`]. Undamped board only.
pub fn two_delay_quasi_polynomial(p: &Params) -> Result<MultiQuasiPolynomial, StabilityError> {
    undamped(p)?;
    let (plant, pp, d) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    Ok(plant.pd_two_delays(pp, d, p.tau_p(), p.tau_d())?)
}

/// The linear stability of the PD skater with separate delays (validated `p`, τ_P or
/// τ_D ≠ τ): the same report as for one delay. The roots: the collocated generator
/// ([`Pseudospectral::spectrum_multi`], Newton-refined on D) with the certified rightmost
/// root ([`MultiQuasiPolynomial::rightmost_root`]) leading; the unstable count
/// independent of both ([`MultiQuasiPolynomial::count_unstable`], the argument principle);
/// the verdict from the count and the roots' type, as for (3.4.8). The closed forms of
/// §3.4 (and the delay margin) solve the one-delay (3.4.8) and are absent here, with the
/// reason; the static ones (D(0) = k − g) do not depend on the delays and stay.
pub(crate) fn stability(
    p: &Params,
    critical: Vec<CriticalValue>,
) -> Result<Stability, StabilityError> {
    let d = two_delay_quasi_polynomial(p)?;
    let (plant, pp, dd) = skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
    let characteristic = Characteristic::TwoDelays {
        g: plant.g,
        s: plant.s,
        a: plant.a,
        p: pp,
        d: dd,
        tau_p: p.tau_p(),
        tau_d: p.tau_d(),
    };
    let critical = critical.into_iter().map(one_delay_only).collect();
    let chain = d.chain();
    let mut ps = Pseudospectral::new(PseudospectralOptions::default())?;
    let spectrum = ps.spectrum_multi(&d);
    let roots = finite_roots(&spectrum);
    if !chain.difference_operator_stable {
        return Ok(essentially_unstable(roots, characteristic, chain, critical));
    }
    spectrum?;
    let best = d.rightmost_root(None).ok().and_then(|b| b.root);
    let count = d.count_unstable()?;
    // D(0) = s p − g < 0 forces a real positive root
    let real_root_forced = plant.s * pp - plant.g < 0.0;
    Ok(delayed_report(
        roots,
        best.map(|r| r.value),
        count,
        real_root_forced,
        characteristic,
        chain,
        critical,
    ))
}

/// The critical values that hold with separate delays: the static ones (from D(0), which
/// no delay enters: s_t_c, V_c, P_c, p_sn, P_sn) and the group r; every other is a closed
/// form (or the D-subdivision) of the one-delay (3.4.8) and is absent, with the reason.
fn one_delay_only(mut c: CriticalValue) -> CriticalValue {
    const STATIC: [&str; 6] = ["s_t_c", "V_c", "P_c", "p_sn", "P_sn", "r"];
    if !STATIC.contains(&c.key) {
        c.value = Err(Absent(
            "a closed form of the one-delay equation (3.4.8); the reflex delays tau_P, tau_D are separate here".into(),
        ));
        c.distance = None;
    }
    c
}
