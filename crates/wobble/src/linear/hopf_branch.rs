//! The Hopf (D-) curve (3.4.24) of the delayed skater sampled branch by branch, in the
//! dimensionless p̃–d̃ plane and in the P–D plane: the curves the stability charts
//! (Figs 3.7, 3.10, 3.11) overlay on the root-counting sweeps.

use super::critical::hopf_curve;
use crate::groups::Groups;
use crate::params::Params;
use crate::sweep::gains_to_dimensional;

/// Branch `k` of the Hopf curve (3.4.24): the points (p̃_H, d̃_H) for ω̃τ̃ ∈ [kπ, (k+1)π],
/// at `samples + 1` equally spaced frequencies (ω̃ kept ≥ 10⁻⁶, where (3.4.24) is
/// singular).
pub fn hopf_branch(r: f64, tau_tilde: f64, k: usize, samples: usize) -> Vec<(f64, f64)> {
    let (w0, w1) = (
        k as f64 * std::f64::consts::PI / tau_tilde,
        (k + 1) as f64 * std::f64::consts::PI / tau_tilde,
    );
    (0..=samples)
        .map(|s| {
            let t = s as f64 / samples as f64;
            let w = (w0 + t * (w1 - w0)).max(1e-6);
            hopf_curve(r, tau_tilde, w)
        })
        .collect()
}

/// [`hopf_branch`] at the r and τ̃ of `p`, mapped to the P–D plane of `p`.
pub fn hopf_branch_dimensional(p: &Params, k: usize, samples: usize) -> Vec<(f64, f64)> {
    let g = Groups::new(p);
    let r = g.r.unwrap_or(f64::NAN);
    hopf_branch(r, g.tau_tilde, k, samples)
        .into_iter()
        .map(|(pt, dt)| gains_to_dimensional(p, pt, dt))
        .collect()
}

/// The P at which branch 0 of the Hopf curve (in the P–D plane of `p`, 20 000 samples)
/// crosses the line D = `d`, the rightmost crossing by linear interpolation between
/// samples; NaN if it does not cross.
pub fn hopf_p_at_d(p: &Params, d: f64) -> f64 {
    let pts = hopf_branch_dimensional(p, 0, 20_000);
    let mut best = f64::NAN;
    for w in pts.windows(2) {
        let ((p0, d0), (p1, d1)) = (w[0], w[1]);
        if (d0 - d) * (d1 - d) <= 0.0 && d0 != d1 {
            let x = p0 + (d - d0) / (d1 - d0) * (p1 - p0);
            if best.is_nan() || x > best {
                best = x;
            }
        }
    }
    best
}

/// The curved side of the D-shaped stable domain: the part of Hopf branch 0 (4000
/// samples) right of the saddle-node line p̃ = 1 (3.4.11), from its start (3.4.25) on.
#[derive(Debug, Clone, PartialEq)]
pub struct DShape {
    /// The points (p̃, d̃) of the curve.
    pub curve: Vec<(f64, f64)>,
    /// The p̃ extent: from the SN line 1 to the largest p̃ of the curve.
    pub p_range: (f64, f64),
    /// The d̃ extent of the curve.
    pub d_range: (f64, f64),
}

/// The [`DShape`] at `r` and `tau_tilde`.
pub fn d_shape(r: f64, tau_tilde: f64) -> DShape {
    let curve: Vec<(f64, f64)> = hopf_branch(r, tau_tilde, 0, 4000)
        .into_iter()
        .take_while(|(p, _)| *p >= 1.0 - 1e-9)
        .collect();
    let px = curve.iter().map(|p| p.0).fold(1.0, f64::max);
    let dmin = curve.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let dmax = curve.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    DShape {
        curve,
        p_range: (1.0, px),
        d_range: (dmin, dmax),
    }
}
