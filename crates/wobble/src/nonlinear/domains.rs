//! The plane of energy ratios (ζ_g, ζ_V) of Fig 2.7: its boundaries (2.2.28), (2.2.30),
//! (2.2.31), the domains I–V of Table 2.2, and domain maps for any θ_h.
//!
//! In energy-ratio form (2.2.24)–(2.2.25) the equilibria solve
//! S(φ) = ζ_g sin φ + ζ_V q(φ), q = ½ θ_h sin 2φ (θ_h sin²φ − 1), so the structure of the
//! phase space depends on (ζ_g, ζ_V, θ_h) and the spring law only. The thesis fixes θ_h = 4
//! (the Table 2.1 value is 4.23728); [`classify_domain`] is that case, [`zeta_structure`]
//! and [`domain_map`] work for any θ_h by counting equilibria directly.

use super::equilibria::count_roots;
use super::roots::brent;
use super::{check, Balance, NonlinearError};
use crate::params::SpringLaw;
use serde::Serialize;
use std::f64::consts::FRAC_PI_3;

/// sinh(π/2): the boundary (2.2.31) ζ_g = sinh(π/2), where an equilibrium reaches the edge
/// φ = ±π/2 of the investigated domain (for any θ_h, since q(π/2) = 0). For the linear
/// spring law the edge is ζ_g = π/2.
pub const EDGE_ZETA_G: f64 = 2.301_298_902_307_294_7;

/// The ζ_V of the tangency curve's end on the stability line, for θ_h = 4: 1/54, from
/// ζ_V → 1/(3 θ_h (θ_h + ½)) as φ → 0 in (2.2.30b).
pub const TANGENCY_START_ZETA_V: f64 = 1.0 / 54.0;

/// A domain of Fig 2.7 / Table 2.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, PartialOrd, Ord)]
pub enum Domain {
    /// Stable origin, 1 equilibrium.
    I,
    /// Unstable origin, 3 equilibria.
    II,
    /// Unstable origin, 1 equilibrium.
    III,
    /// Stable origin, 3 equilibria.
    IV,
    /// Stable origin, 5 equilibria.
    V,
}

impl Domain {
    /// All domains, in order.
    pub const ALL: [Domain; 5] = [Domain::I, Domain::II, Domain::III, Domain::IV, Domain::V];

    /// Whether the straight motion φ = 0 is stable (Table 2.2, second row; Lyapunov-stable
    /// centre for a = 0).
    pub fn origin_stable(self) -> bool {
        matches!(self, Domain::I | Domain::IV | Domain::V)
    }

    /// Number of equilibria in φ ∈ [−π/2, π/2] (Table 2.2, third row).
    pub fn equilibria(self) -> usize {
        match self {
            Domain::I | Domain::III => 1,
            Domain::II | Domain::IV => 3,
            Domain::V => 5,
        }
    }

    /// The domain with this structure, if it is one of Table 2.2.
    pub fn from_structure(origin_stable: bool, equilibria: usize) -> Option<Domain> {
        Domain::ALL
            .into_iter()
            .find(|d| d.origin_stable() == origin_stable && d.equilibria() == equilibria)
    }

    /// Roman numeral.
    pub fn name(self) -> &'static str {
        match self {
            Domain::I => "I",
            Domain::II => "II",
            Domain::III => "III",
            Domain::IV => "IV",
            Domain::V => "V",
        }
    }
}

/// The stability line (2.2.28) ζ_g − θ_h ζ_V = 1 (ζ_g − 4ζ_V = 1 for θ_h = 4), solved for
/// ζ_V: the origin is stable above it (ζ_V > this value).
pub fn stability_line_zeta_v(zeta_g: f64, theta_h: f64) -> f64 {
    (zeta_g - 1.0) / theta_h
}

/// The tangency curve (2.2.30a,b) as printed, θ_h = 4, sinh spring: (ζ_g, ζ_V) at which
/// f = sinh and g of (2.2.26) touch at φ. `None` where the denominator 6 + 12 cos 2φ or
/// sin φ vanishes (φ = 0, ±π/3) or the result is not finite.
pub fn tangency_point_thesis(phi: f64) -> Option<(f64, f64)> {
    let (s, c) = phi.sin_cos();
    let den = 6.0 + 12.0 * (2.0 * phi).cos();
    if s == 0.0 || den.abs() < 1e-300 {
        return None;
    }
    let zg = (phi.cosh() * ((4.0 * phi).sin() - (2.0 * phi).sin())
        + 2.0 * ((2.0 * phi).cos() - 2.0 * (4.0 * phi).cos()) * phi.sinh())
        / (s.powi(3) * den);
    let zv = (phi.cosh() - c / s * phi.sinh()) / (2.0 * s * s * den);
    (zg.is_finite() && zv.is_finite()).then_some((zg, zv))
}

/// The tangency curve for any θ_h and spring law: the (ζ_g, ζ_V) at which (2.2.24)
/// (generalised) has a double root at φ.
///
/// # Method
/// With G = F/sin φ = ζ_g − R(φ) + ζ_V θ_h p(φ), R = S/sin φ, p = cos φ (θ_h sin²φ − 1), the
/// tangency F = F′ = 0 (2.2.29) is G = G′ = 0 for φ ≠ 0, linear in (ζ_g, ζ_V):
/// ζ_V = R′/(θ_h p′), ζ_g = R − R′ p/p′, with p′ = sin φ (1 + 2θ_h − 3θ_h sin²φ).
/// This form has no cancellation as φ → 0, where it tends to
/// (1 + 1/(3(θ_h + ½)), 1/(3θ_h(θ_h + ½))) on the stability line for the sinh law.
/// `None` at the pole p′ = 0 (φ = π/3 for θ_h = 4).
///
/// ## Reference
/// Derived here independently of (2.2.30); the tests compare the two.
pub fn tangency_point(phi: f64, theta_h: f64, spring: SpringLaw) -> Option<(f64, f64)> {
    let bal = Balance {
        k_g: 0.0,
        k_v: 0.0,
        k_s: 1.0,
        theta_h,
        spring,
    };
    let phi = phi.abs();
    let p = phi.cos() * (theta_h * phi.sin().powi(2) - 1.0);
    // R′ and p′ both vanish at 0; use their ratio from the reduced function's series there
    let (r, dr) = {
        let (g, dg, _) = bal.reduced(phi);
        (-g, -dg)
    };
    let (dp_over_phi, dr_over_phi) = if phi < 1e-8 {
        (
            1.0 + 2.0 * theta_h,
            match spring {
                SpringLaw::Sinh => 2.0 / 3.0,
                SpringLaw::Linear => 1.0 / 3.0,
            },
        )
    } else {
        let s2 = phi.sin().powi(2);
        (
            phi.sin() / phi * (1.0 + 2.0 * theta_h - 3.0 * theta_h * s2),
            dr / phi,
        )
    };
    if dp_over_phi.abs() < 1e-14 {
        return None;
    }
    let zv = dr_over_phi / (theta_h * dp_over_phi);
    let zg = r - dr_over_phi * p / dp_over_phi;
    (zg.is_finite() && zv.is_finite()).then_some((zg, zv))
}

/// The physical part (ζ_g ≥ 0, ζ_V ≥ 0) of the tangency curve, sampled at `n` values of φ
/// in (0, π/2); each inner vector is one connected piece, as `(φ, ζ_g, ζ_V)`.
pub fn tangency_curve(theta_h: f64, spring: SpringLaw, n: usize) -> Vec<Vec<[f64; 3]>> {
    let mut pieces: Vec<Vec<[f64; 3]>> = Vec::new();
    let mut cur: Vec<[f64; 3]> = Vec::new();
    let n = n.max(2);
    for i in 0..n {
        let phi = std::f64::consts::FRAC_PI_2 * (i as f64 + 0.5) / n as f64;
        match tangency_point(phi, theta_h, spring) {
            Some((zg, zv)) if zg >= 0.0 && zv >= 0.0 => cur.push([phi, zg, zv]),
            _ => {
                if !cur.is_empty() {
                    pieces.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        pieces.push(cur);
    }
    pieces
}

/// ζ_g on the tangency curve at a given ζ_V ≥ 1/54, θ_h = 4, sinh spring.
///
/// # Method
/// ζ_V(φ) of the tangency curve rises monotonically from 1/54 at φ → 0 to +∞ at φ → π/3
/// (checked in the tests), so φ is found by Brent's method and ζ_g follows.
pub fn tangency_zeta_g(zeta_v: f64) -> Option<f64> {
    if !(zeta_v.is_finite() && zeta_v >= TANGENCY_START_ZETA_V) {
        return None;
    }
    let zv = |phi: f64| {
        tangency_point(phi, 4.0, SpringLaw::Sinh)
            .map(|p| p.1)
            .unwrap_or(f64::INFINITY)
    };
    let (a, b) = (1e-12, FRAC_PI_3 - 1e-13);
    let (fa, fb) = (zv(a) - zeta_v, zv(b) - zeta_v);
    if fa >= 0.0 {
        return tangency_point(a, 4.0, SpringLaw::Sinh).map(|p| p.0);
    }
    if fb <= 0.0 {
        return tangency_point(b, 4.0, SpringLaw::Sinh).map(|p| p.0);
    }
    let phi = brent(|p| zv(p) - zeta_v, a, b, fa, fb);
    tangency_point(phi, 4.0, SpringLaw::Sinh).map(|p| p.0)
}

/// The domain of Fig 2.7 / Table 2.2 for θ_h = 4 and the sinh spring (2.2.24), from the
/// boundaries alone.
///
/// # Method
/// - origin stable iff ζ_g − 4ζ_V < 1 (2.2.28);
/// - unstable origin: II if ζ_g ≤ sinh(π/2), else III (2.2.31);
/// - stable origin and ζ_g > sinh(π/2): IV;
/// - stable origin and ζ_g ≤ sinh(π/2): V beyond the tangency curve (2.2.30)
///   (ζ_V ≥ 1/54 and ζ_g > ζ_g,tangency(ζ_V)), otherwise I.
///
/// Points on a boundary go to the side written above. Requires ζ_g ≥ 0, ζ_V ≥ 0
/// (they are m g h/s_t and m V²/s_t). The tests compare this with direct equilibrium
/// counting ([`zeta_structure`]) on a dense grid.
///
/// ## Reference
/// Thesis §2.2.5, Fig 2.7, Table 2.2.
pub fn classify_domain(zeta_g: f64, zeta_v: f64) -> Result<Domain, NonlinearError> {
    check(
        "zeta_g",
        zeta_g,
        |v| v >= 0.0,
        "ζ_g = m g h/s_t must be ≥ 0",
    )?;
    check("zeta_V", zeta_v, |v| v >= 0.0, "ζ_V = m V²/s_t must be ≥ 0")?;
    let stable = zeta_g - 4.0 * zeta_v < 1.0;
    let inside = zeta_g <= EDGE_ZETA_G;
    Ok(match (stable, inside) {
        (false, true) => Domain::II,
        (false, false) => Domain::III,
        (true, false) => Domain::IV,
        (true, true) => match tangency_zeta_g(zeta_v) {
            Some(zt) if zeta_g > zt => Domain::V,
            _ => Domain::I,
        },
    })
}

/// Stability of the straight motion from the sign of F′(0) = ζ_g − θ_h ζ_V − 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OriginStability {
    /// F′(0) < 0: centre (a = 0) / stable focus (a V > 0).
    Stable,
    /// F′(0) > 0: saddle.
    Unstable,
    /// F′(0) = 0 within rounding: on the stability line (2.2.28).
    Degenerate,
}

/// The phase-space structure at one (ζ_g, ζ_V, θ_h), by direct counting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Structure {
    /// Stability of the origin.
    pub origin: OriginStability,
    /// Number of equilibria in [−π/2, π/2] (a tangency pair counted once).
    pub equilibria: usize,
    /// The Table 2.2 domain with this structure, if any.
    pub domain: Option<Domain>,
}

/// The structure of the phase space at (ζ_g, ζ_V) for any θ_h and spring law, by counting
/// the equilibria of (2.2.24) (generalised to θ_h) with the robust root scan.
pub fn zeta_structure(
    zeta_g: f64,
    zeta_v: f64,
    theta_h: f64,
    spring: SpringLaw,
) -> Result<Structure, NonlinearError> {
    let bal = Balance::from_zeta(zeta_g, zeta_v, theta_h, spring)?;
    let mut buf = Vec::new();
    Ok(structure_of(&bal, &mut buf))
}

fn structure_of(bal: &Balance, buf: &mut Vec<super::roots::Root>) -> Structure {
    let n = count_roots(bal, buf);
    let s0 = bal.slope_at_origin();
    let origin = if s0.abs() <= 256.0 * f64::EPSILON * bal.scale() {
        OriginStability::Degenerate
    } else if s0 < 0.0 {
        OriginStability::Stable
    } else {
        OriginStability::Unstable
    };
    let domain = match origin {
        OriginStability::Stable => Domain::from_structure(true, n),
        OriginStability::Unstable => Domain::from_structure(false, n),
        OriginStability::Degenerate => None,
    };
    Structure {
        origin,
        equilibria: n,
        domain,
    }
}

/// A grid of [`Structure`]s over the (ζ_g, ζ_V) plane.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DomainMap {
    /// θ_h used.
    pub theta_h: f64,
    /// Spring law used.
    pub spring: SpringLaw,
    /// ζ_g at the grid columns (ascending, end points included).
    pub zeta_g: Vec<f64>,
    /// ζ_V at the grid rows (ascending, end points included).
    pub zeta_v: Vec<f64>,
    /// Row-major: `cells[j * zeta_g.len() + i]` is at (`zeta_g[i]`, `zeta_v[j]`).
    pub cells: Vec<Structure>,
}

impl DomainMap {
    /// The cell at column i (ζ_g) and row j (ζ_V).
    pub fn at(&self, i: usize, j: usize) -> &Structure {
        &self.cells[j * self.zeta_g.len() + i]
    }
    /// How many cells fall in each Table 2.2 domain (I..V), and how many in none.
    pub fn histogram(&self) -> ([usize; 5], usize) {
        let mut h = [0usize; 5];
        let mut none = 0;
        for c in &self.cells {
            match c.domain {
                Some(d) => h[d as usize] += 1,
                None => none += 1,
            }
        }
        (h, none)
    }
}

fn grid(field: &str, lo: f64, hi: f64, n: usize) -> Result<Vec<f64>, NonlinearError> {
    check(
        &format!("{field} lower bound"),
        lo,
        |v| v >= 0.0,
        "must be ≥ 0",
    )?;
    check(
        &format!("{field} upper bound"),
        hi,
        |v| v > lo,
        &format!("must exceed the lower bound {lo}"),
    )?;
    if !(2..=100_000).contains(&n) {
        return Err(NonlinearError::OutOfRange {
            field: format!("{field} points"),
            value: n as f64,
            allowed: "between 2 and 100000 grid points".into(),
        });
    }
    Ok((0..n)
        .map(|i| {
            if i == n - 1 {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        })
        .collect())
}

/// The domain map of the (ζ_g, ζ_V) plane: the structure at every node of an
/// `n_g × n_v` grid, for any θ_h (e.g. 4 as in Fig 2.7, or the Table 2.1 value 4.23728).
///
/// # Method
/// [`zeta_structure`] at each node; rows are computed by [`crate::executor::map`] (in
/// parallel when the `parallel` feature is on). Each node is a pure function of its coordinates, so the result
/// is identical whatever the number of threads.
pub fn domain_map(
    zeta_g: (f64, f64),
    zeta_v: (f64, f64),
    n_g: usize,
    n_v: usize,
    theta_h: f64,
    spring: SpringLaw,
) -> Result<DomainMap, NonlinearError> {
    let gs = grid("zeta_g", zeta_g.0, zeta_g.1, n_g)?;
    let vs = grid("zeta_V", zeta_v.0, zeta_v.1, n_v)?;
    Balance::from_zeta(gs[0], vs[0], theta_h, spring)?;
    let row = |zv: f64| -> Vec<Structure> {
        let mut buf = Vec::with_capacity(8);
        gs.iter()
            .map(|&zg| {
                let bal = Balance {
                    k_g: zg,
                    k_v: zv,
                    k_s: 1.0,
                    theta_h,
                    spring,
                };
                structure_of(&bal, &mut buf)
            })
            .collect()
    };
    let rows: Vec<Vec<Structure>> = crate::executor::map(vs.len(), &|j| row(vs[j]));
    Ok(DomainMap {
        theta_h,
        spring,
        zeta_g: gs,
        zeta_v: vs,
        cells: rows.into_iter().flatten().collect(),
    })
}
