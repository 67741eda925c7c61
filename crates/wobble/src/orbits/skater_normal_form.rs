//! The delayed skater's Hopf normal form: ℓ₁ at a Hopf point of P, D or V (undamped by the
//! tilt reduction, damped trucks by the full system), over a range and at the given point.

use super::error::{invalid, OrbitError};
use super::hopf::{d_tilde_of, hopf_points, newton_root, CharacteristicFunction, HopfPoint};
use super::normal_form::*;
use super::options::{with_parameter, ContinuationParameter};
use super::orbit::field_of;
use super::Criticality;
use crate::params::Params;
use num_complex::Complex64 as C;
use serde::Serialize;

/// The Hopf normal form of the delayed skater at one Hopf point, with the crossing and
/// the amplitude law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfNormalForm {
    /// The parameter of the crossing.
    pub param: ContinuationParameter,
    /// Its value at the Hopf point.
    pub value: f64,
    /// ω [rad/s].
    pub omega: f64,
    /// 2π/ω \[s\].
    pub period: f64,
    /// d Re λ / d(parameter) of the crossing pair.
    pub crossing_speed: f64,
    /// d̃ = α_V θ_a d there (|d̃| < 1 needed); 0 for the damped (retarded) skater.
    pub d_tilde: f64,
    /// c₁ (Re, Im) with the tilt normalised q = 1.
    pub c1: (f64, f64),
    /// ℓ₁ = Re c₁/ω \[1/rad²\] (q = 1 rad): < 0 supercritical, > 0 subcritical.
    pub lyapunov_coefficient: f64,
    /// From the sign of ℓ₁.
    pub criticality: Criticality,
    /// κ of Δparam ≈ κ A² (A = max |φ|): κ = −Re c₁ / (4 Re λ′) — comparable with
    /// [`super::HopfVerdict::kappa`] from the orbit branch.
    pub kappa: f64,
    /// |Δ(iω)q| relative to the size of Δ's terms.
    pub null_residual: f64,
}

impl HopfNormalForm {
    /// The amplitude law A ≈ 2 √(−Re λ′ Δμ / Re c₁) (max |φ| \[rad\]) of the orbit at
    /// parameter `value`; `None` on the side where no small orbit exists.
    pub fn predicted_amplitude(&self, value: f64) -> Option<f64> {
        let r2 = (value - self.value) / self.kappa;
        (r2 >= 0.0 && r2.is_finite()).then(|| r2.sqrt())
    }
}

/// The skater's Hopf normal form at a located Hopf point.
pub fn skater_normal_form(base: &Params, hopf: &HopfPoint) -> Result<HopfNormalForm, OrbitError> {
    let p = with_parameter(hopf.param, base, hopf.value)?;
    let nf = normal_form(&SkaterTilt::new(&p)?, hopf.omega)?;
    let criticality = if !nf.lyapunov_coefficient.is_finite() || nf.lyapunov_coefficient == 0.0 {
        Criticality::Undetermined
    } else if nf.lyapunov_coefficient < 0.0 {
        Criticality::Supercritical
    } else {
        Criticality::Subcritical
    };
    if !(hopf.crossing_speed.is_finite() && hopf.crossing_speed != 0.0) {
        return Err(invalid(
            "crossing_speed",
            hopf.crossing_speed,
            "a transversal crossing (d Re λ/d parameter ≠ 0)",
        ));
    }
    Ok(HopfNormalForm {
        param: hopf.param,
        value: hopf.value,
        omega: hopf.omega,
        period: hopf.period,
        crossing_speed: hopf.crossing_speed,
        d_tilde: hopf.d_tilde,
        c1: (nf.c1_re, nf.c1_im),
        lyapunov_coefficient: nf.lyapunov_coefficient,
        criticality,
        kappa: -nf.c1_re / (4.0 * hopf.crossing_speed),
        null_residual: nf.null_residual,
    })
}

/// The skater's Hopf normal forms at every Hopf point for `param` in [from, to]
/// ([`hopf_points`] with `scan` samples); on damped trucks (c_t > 0)
/// [`damped_normal_forms`]. Errors if there is none.
pub fn skater_normal_forms(
    base: &Params,
    param: ContinuationParameter,
    from: f64,
    to: f64,
    scan: usize,
) -> Result<Vec<HopfNormalForm>, OrbitError> {
    if base.c_t > 0.0 {
        return damped_normal_forms(base, param, from, to, scan);
    }
    let s = hopf_points(base, param, from, to, scan)?;
    if s.points.is_empty() {
        return Err(OrbitError::NoHopf {
            param: param.key(),
            from,
            to,
            detail: "the rightmost characteristic pair does not cross the imaginary axis \
                     there"
                .into(),
        });
    }
    s.points
        .iter()
        .map(|h| skater_normal_form(base, h))
        .collect()
}

/// The skater's Hopf normal form at `base` itself, which must be a Hopf point in `param`:
/// the rightmost characteristic root there must be a complex pair with
/// |Re λ| ≤ `1e-6`·|λ|. Re λ′ from central differences in `param` on the tracked root.
pub fn skater_normal_form_here(
    base: &Params,
    param: ContinuationParameter,
) -> Result<HopfNormalForm, OrbitError> {
    base.validate()?;
    if base.c_t > 0.0 {
        return Err(invalid(
            "c_t",
            base.c_t,
            "0 for a Hopf point given exactly; on damped trucks give a range (--from/--to) \
             in which the Hopf point is located",
        ));
    }
    field_of(base)?;
    let q = CharacteristicFunction::of(base)?;
    let v = param.value(base);
    let Some(z) = q.rightmost(None)? else {
        return Err(OrbitError::NoHopf {
            param: param.key(),
            from: v,
            to: v,
            detail: "no rightmost characteristic root found".into(),
        });
    };
    let z = newton_root(&q, z).unwrap_or(z);
    if !(z.re.abs() <= 1e-6 * z.norm()) || !(z.im.abs() > 1e-8) {
        return Err(OrbitError::NoHopf {
            param: param.key(),
            from: v,
            to: v,
            detail: format!(
                "not a Hopf point: the rightmost root is λ = {:.6e} {:+.6e}i (a Hopf point \
                 needs Re λ ≈ 0 and Im λ ≠ 0); locate one with a range (--from/--to)",
                z.re, z.im
            ),
        });
    }
    let h = 1e-6 * v.abs().max(1e-3);
    let track = |x: f64| -> Result<Option<C>, OrbitError> {
        Ok(newton_root(
            &CharacteristicFunction::of(&with_parameter(param, base, x)?)?,
            z,
        ))
    };
    let (Some(zp), Some(zm)) = (track(v + h)?, track(v - h)?) else {
        return Err(OrbitError::NoHopf {
            param: param.key(),
            from: v - h,
            to: v + h,
            detail: "the crossing root could not be tracked".into(),
        });
    };
    let hopf = HopfPoint {
        param,
        value: v,
        omega: z.im.abs(),
        period: 2.0 * std::f64::consts::PI / z.im.abs(),
        crossing_speed: (zp.re - zm.re) / (2.0 * h),
        d_tilde: d_tilde_of(base),
    };
    skater_normal_form(base, &hopf)
}
