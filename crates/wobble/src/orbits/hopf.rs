//! Hopf points: where the rightmost characteristic pair of (3.4.8) crosses the axis — or,
//! for the skater's other linear laws (issue 27), of the law's own characteristic function
//! D(λ) = λ² − α_g² + (s + aλ) C(λ): separate reflex delays τ_P ≠ τ_D
//! ([`crate::linear::two_delays`]) and a distributed delay, a gamma kernel or a uniform
//! window ([`crate::linear::distributed`]).

use super::error::{invalid, OrbitError};
use super::options::*;
use super::orbit::field_of;
use crate::controller::ControlLaw;
use crate::linear::two_delays::{skater_plant, two_delay_quasi_polynomial};
use crate::linear::{delayed_quasi_polynomial, distributed, StabilityError};
use crate::params::Params;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;
use wobble_spectrum::{rightmost_root, MultiQuasiPolynomial, QuasiPolynomial, SkaterPlant};

/// The characteristic function whose rightmost pair a Hopf search tracks: (3.4.8) with one
/// delay τ, the two-delay function with separate delays ([`Params::separate_delays`]), the
/// plant and the law's transfer function with a distributed delay. The one-delay skater
/// keeps (3.4.8)'s own root finder, so its numbers are those it had.
pub(crate) enum CharacteristicFunction {
    /// (3.4.8): P(λ) + Q(λ) e^{−λτ}.
    OneDelay(QuasiPolynomial),
    /// The two-delay function of [`crate::linear::two_delays`].
    TwoDelays(MultiQuasiPolynomial),
    /// λ² − g + (s + aλ)(p + dλ)K(λ) with the gamma or window kernel K
    /// ([`distributed::characteristic`]; roots by [`distributed::roots`]).
    Distributed(SkaterPlant, ControlLaw),
}

impl CharacteristicFunction {
    /// The skater's characteristic function at `p` (validated, undamped for the forms).
    pub(crate) fn of(p: &Params) -> Result<Self, OrbitError> {
        if p.distributed_delay() {
            let law = p.control_law()?;
            let (plant, _, _) =
                skater_plant(p).ok_or(StabilityError::NeedsSpring { s_t: p.s_t })?;
            return Ok(CharacteristicFunction::Distributed(plant, law));
        }
        Ok(match p.separate_delays() {
            None => CharacteristicFunction::OneDelay(delayed_quasi_polynomial(p)?),
            Some(_) => CharacteristicFunction::TwoDelays(two_delay_quasi_polynomial(p)?),
        })
    }

    /// The rightmost root (upper half-plane member of a pair), `None` when every root hugs
    /// the neutral chain; a Newton start `warm` from a neighbouring parameter value (the
    /// distributed delay's roots come from its polynomial or collocation, unwarmed).
    pub(crate) fn rightmost(
        &self,
        warm: Option<Complex64>,
    ) -> Result<Option<Complex64>, OrbitError> {
        let r = match self {
            CharacteristicFunction::OneDelay(q) => rightmost_root(q, warm),
            CharacteristicFunction::TwoDelays(q) => q.rightmost_root(warm),
            CharacteristicFunction::Distributed(plant, law) => {
                let roots = distributed::roots(plant, law)?;
                return Ok(roots
                    .first()
                    .map(|z| if z.im < 0.0 { z.conj() } else { *z }));
            }
        }
        .map_err(StabilityError::Spectrum)?;
        Ok(r.root.map(|r| r.value))
    }

    /// D(λ) and D′(λ).
    fn eval_with_derivative(&self, z: Complex64) -> (Complex64, Complex64) {
        match self {
            CharacteristicFunction::OneDelay(q) => q.eval_with_derivative(z),
            CharacteristicFunction::TwoDelays(q) => q.eval_with_derivative(z),
            CharacteristicFunction::Distributed(plant, law) => {
                let (d, dd, _) = distributed::characteristic(plant, law, z);
                (d, dd)
            }
        }
    }

    /// |D(λ)| and the size of its terms at λ.
    fn residual(&self, z: Complex64) -> (f64, f64) {
        match self {
            CharacteristicFunction::OneDelay(q) => (q.eval(z).norm(), q.scale(z)),
            CharacteristicFunction::TwoDelays(q) => (q.eval(z).norm(), q.scale(z)),
            CharacteristicFunction::Distributed(plant, law) => {
                let (d, _, scale) = distributed::characteristic(plant, law, z);
                (d.norm(), scale)
            }
        }
    }
}

/// A Hopf point: the rightmost characteristic pair ±iω crosses the axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfPoint {
    /// The parameter.
    pub param: ContinuationParameter,
    /// Its value at the crossing.
    pub value: f64,
    /// ω [rad/s] of the crossing pair.
    pub omega: f64,
    /// 2π/ω \[s\]: the period the orbits tend to.
    pub period: f64,
    /// d Re λ / d(parameter): the equilibrium is unstable on the side of its sign.
    pub crossing_speed: f64,
    /// d̃ = α_V θ_a d there.
    pub d_tilde: f64,
}

/// Hopf points in a parameter range and the sub-ranges where the neutral difference
/// operator is unstable (|d̃| ≥ 1), where no orbit (or equilibrium) can be stable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfScan {
    /// The parameter scanned.
    pub param: ContinuationParameter,
    /// Hopf points, in scan order.
    pub points: Vec<HopfPoint>,
    /// Ranges with |d̃| ≥ 1 inside the scan (flagged, skipped).
    pub neutral_unstable: Vec<(f64, f64)>,
    /// (value, rightmost root) at each scan point (`None` where skipped).
    #[serde(skip)]
    pub samples: Vec<(f64, Option<Complex64>)>,
}

/// The neutral coefficient d̃ = α_V θ_a d of (3.4.14); 0 with a distributed delay, whose
/// equation is retarded (no neutral term, [`crate::linear::distributed`]).
pub(super) fn d_tilde_of(p: &Params) -> f64 {
    if p.distributed_delay() {
        return 0.0;
    }
    let g = crate::groups::Groups::new(p);
    g.d_tilde.unwrap_or(f64::NAN)
}

pub(crate) fn newton_root(q: &CharacteristicFunction, mut z: Complex64) -> Option<Complex64> {
    for _ in 0..60 {
        let (v, dv) = q.eval_with_derivative(z);
        if dv.norm() == 0.0 || !v.re.is_finite() {
            return None;
        }
        let dz = v / dv;
        z -= dz;
        if dz.norm() <= 1e-14 * (1.0 + z.norm()) {
            return Some(z);
        }
    }
    let (r, scale) = q.residual(z);
    (r <= 1e-9 * scale).then_some(z)
}

/// Where |d̃| ≥ 1 inside [lo, hi] (d̃ is linear in D and in V, independent of P).
pub(super) fn neutral_ranges(
    base: &Params,
    param: ContinuationParameter,
    lo: f64,
    hi: f64,
) -> Vec<(f64, f64)> {
    let at = |v: f64| d_tilde_of(&param.with(base, v));
    if param == ContinuationParameter::P {
        return if at(lo).abs() >= 1.0 {
            vec![(lo, hi)]
        } else {
            vec![]
        };
    }
    // d̃ = k v: |d̃| ≥ 1 ⇔ |v| ≥ 1/|k|
    let k = at(1.0);
    if !(k.is_finite()) || k == 0.0 {
        return vec![];
    }
    let c = 1.0 / k.abs();
    let mut out = Vec::new();
    if hi >= c {
        out.push((lo.max(c), hi));
    }
    if lo <= -c {
        out.push((lo, hi.min(-c)));
    }
    out.retain(|(a, b)| a <= b);
    out
}

/// The scan of a parameter over [from, to] in `scan` samples: two different finite ends,
/// 3 to 10 000 samples (the Hopf search and the normal forms over a range).
pub(super) fn check_scan(from: f64, to: f64, scan: usize) -> Result<(), OrbitError> {
    if !(from.is_finite() && to.is_finite() && from != to) {
        return Err(invalid(
            "from/to",
            format!("{}..{}", crate::fmt::num(from), crate::fmt::num(to)),
            "two different finite values",
        ));
    }
    if !(3..=10_000).contains(&scan) {
        return Err(invalid("scan", scan, "3..=10000 samples"));
    }
    Ok(())
}

/// Locate the Hopf points for `param` in [from, to] with `scan` samples (≥ 3).
pub fn hopf_points(
    base: &Params,
    param: ContinuationParameter,
    from: f64,
    to: f64,
    scan: usize,
) -> Result<HopfScan, OrbitError> {
    check_scan(from, to, scan)?;
    check_orbit_parameter(param)?;
    // the far end is a parameter value too: checked like one (|x| ≤ 1e9, P, D, V in range)
    field_of(&with_parameter(param, base, to)?)?;
    field_of(&with_parameter(param, base, from)?)?;
    let (lo, hi) = (from.min(to), from.max(to));
    let neutral = neutral_ranges(base, param, lo, hi);
    let in_neutral = |v: f64| neutral.iter().any(|(a, b)| v >= *a && v <= *b);
    let quasi = |v: f64| CharacteristicFunction::of(&with_parameter(param, base, v)?);
    let mut samples = Vec::with_capacity(scan);
    let mut warm = None;
    for i in 0..scan {
        let v = from + (to - from) * i as f64 / (scan - 1) as f64;
        if in_neutral(v) {
            samples.push((v, None));
            continue;
        }
        let z = quasi(v)?.rightmost(warm)?;
        warm = z;
        samples.push((v, z));
    }
    let mut points = Vec::new();
    // consecutive samples with a root (a sample exactly on a crossing may have none),
    // never across a range with |d̃| ≥ 1
    let usable: Vec<(f64, Complex64)> = samples
        .iter()
        .filter_map(|(v, z)| z.map(|z| (*v, z)))
        .collect();
    for w in usable.windows(2) {
        let ((va, za), (vb, zb)) = (w[0], w[1]);
        if neutral
            .iter()
            .any(|(a, b)| *b >= va.min(vb) && *a <= va.max(vb))
        {
            continue;
        }
        let complex = za.im.abs() > 1e-8 && zb.im.abs() > 1e-8;
        // zero counts as positive, so a crossing on a sample lies in exactly one window
        let pos = |x: f64| x >= 0.0;
        let near0 = |z: Complex64| z.re.abs() <= 1e-12 * (1.0 + z.norm());
        if !(complex && (pos(za.re) != pos(zb.re) || near0(za) || near0(zb))) {
            continue;
        }
        // track the crossing root inside the window and bracket Re λ = 0: secant steps
        // kept 5 % inside the bracket, so the bracket shrinks every step
        let track = |v: f64, z0: Complex64| -> Result<Option<Complex64>, OrbitError> {
            Ok(newton_root(&quasi(v)?, z0))
        };
        let (Some(fa), Some(fb)) = (track(va, za)?, track(vb, zb)?) else {
            continue;
        };
        let (mut a, mut b, mut ga, mut gb) = (va, vb, fa.re, fb.re);
        let (mut za_t, mut zb_t) = (fa, fb);
        // a crossing on a sample: take the sample itself
        let on_sample = if near0(fa) {
            Some(va)
        } else if near0(fb) {
            Some(vb)
        } else {
            None
        };
        if on_sample.is_none() && pos(ga) == pos(gb) {
            continue;
        }
        if let Some(v) = on_sample {
            (a, b) = (v, v);
            let z = if v == va { fa } else { fb };
            (ga, gb, za_t, zb_t) = (z.re, z.re, z, z);
        }
        for _ in 0..200 {
            let wdt = b - a;
            if wdt.abs() <= 1e-13 * (1.0 + a.abs()) {
                break;
            }
            let sec = (a * gb - b * ga) / (gb - ga);
            let (lo_c, hi_c) = (a + 0.05 * wdt, b - 0.05 * wdt);
            let inside = sec.is_finite() && sec >= lo_c.min(hi_c) && sec <= lo_c.max(hi_c);
            let c = if inside { sec } else { 0.5 * (a + b) };
            let warm = if (c - a).abs() < (c - b).abs() {
                za_t
            } else {
                zb_t
            };
            let Some(z) = track(c, warm)? else { break };
            if z.re == 0.0 {
                a = c;
                b = c;
                ga = 0.0;
                gb = 0.0;
                za_t = z;
                zb_t = z;
                break;
            }
            if pos(z.re) == pos(ga) {
                a = c;
                ga = z.re;
                za_t = z;
            } else {
                b = c;
                gb = z.re;
                zb_t = z;
            }
        }
        let zc = if ga.abs() < gb.abs() { za_t } else { zb_t };
        let v = if ga.abs() < gb.abs() { a } else { b };
        let Some(z) = track(v, zc)? else { continue };
        let h = 1e-6 * v.abs().max(1e-3);
        let (Some(zp), Some(zm)) = (track(v + h, z)?, track(v - h, z)?) else {
            continue;
        };
        let omega = z.im.abs();
        let dup = points
            .last()
            .is_some_and(|h: &HopfPoint| (h.value - v).abs() <= 1e-9 * (1.0 + v.abs()));
        if dup {
            continue;
        }
        points.push(HopfPoint {
            param,
            value: v,
            omega,
            period: 2.0 * PI / omega,
            crossing_speed: (zp.re - zm.re) / (2.0 * h),
            d_tilde: d_tilde_of(&with_parameter(param, base, v)?),
        });
    }
    Ok(HopfScan {
        param,
        points,
        neutral_unstable: neutral,
        samples,
    })
}
