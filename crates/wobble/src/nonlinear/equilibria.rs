//! Every equilibrium of the constant-speed model (2.2.9) and of the totally self-balancing
//! model (2.1.38) in φ ∈ [−π/2, π/2], with its Jacobian, eigenvalues and type.
//!
//! # Method
//! Equilibria have σ = 0 (2.2.22)/(2.1.48) and F(φ) = 0, with F the static balance
//! (2.2.23) = (2.1.51) ([`Balance`]); the roots are enumerated by a tabulated-grid scan that
//! splits every cell at the extrema of F, so that no pair of roots is lost near a tangency
//! (2.2.29) (see the private `roots` module). F is odd, so only (0, π/2] is scanned and the
//! roots are mirrored.
//!
//! The constant-speed Jacobian of (σ̇, φ̇) is J = [[−α_V θ_a cos²φ, F′(φ)], [1, 0]]: (2.2.19)
//! at φ = 0, and its eigenvalues solve λ² + α_V θ_a cos²φ λ − F′(φ) = 0. With a = 0
//! (α_V θ_a = 0) the system is Hamiltonian (c₂ of (2.2.18)): F′ < 0 is a centre, F′ > 0 a
//! saddle. Otherwise F′ < 0 is a focus or node, stable iff α_V θ_a > 0 (2.2.21a), (2.1.45a).
//!
//! ## Reference
//! Thesis §2.2.4–2.2.5, §2.1.5–2.1.6; Appendix B (foci for a ≠ 0).

use super::roots::{positive_roots, Root};
use super::{Balance, NonlinearError};
use crate::groups::Groups;
use crate::params::Params;
use num_complex::Complex64;
use serde::Serialize;

/// The type of an equilibrium, from its Jacobian.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EquilibriumType {
    /// Purely imaginary pair (a = 0, F′ < 0): a centre of the Hamiltonian system.
    Centre,
    /// Real eigenvalues of opposite signs (F′ > 0).
    Saddle,
    /// Complex pair with negative real part (a V > 0).
    StableFocus,
    /// Complex pair with positive real part (a V < 0).
    UnstableFocus,
    /// Two negative real eigenvalues.
    StableNode,
    /// Two positive real eigenvalues.
    UnstableNode,
    /// A zero eigenvalue from F′ = 0: a tangency (2.2.29) or a pitchfork (2.2.28).
    Degenerate,
    /// The self-balancing model's mass matrix B(φ) of (2.1.37b) vanishes there.
    Singular,
}

impl EquilibriumType {
    /// The name used in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            EquilibriumType::Centre => "centre",
            EquilibriumType::Saddle => "saddle",
            EquilibriumType::StableFocus => "stable-focus",
            EquilibriumType::UnstableFocus => "unstable-focus",
            EquilibriumType::StableNode => "stable-node",
            EquilibriumType::UnstableNode => "unstable-node",
            EquilibriumType::Degenerate => "degenerate",
            EquilibriumType::Singular => "singular",
        }
    }
}

/// Stability of an equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stability {
    /// Every eigenvalue in the open left half-plane.
    Asymptotic,
    /// Stable but not asymptotically: a centre of the Hamiltonian system (a = 0), or, in
    /// the self-balancing model, an equilibrium on the curve of equilibria with the other
    /// two eigenvalues in the left half-plane (the speed ρ̃ is only neutrally stable).
    Lyapunov,
    /// An eigenvalue in the open right half-plane.
    Unstable,
    /// Not decided by the linearisation (zero eigenvalue from F′ = 0, or singular).
    Undetermined,
}

impl Stability {
    /// Whether the equilibrium is stable (asymptotically or in Lyapunov's sense).
    pub fn is_stable(self) -> bool {
        matches!(self, Stability::Asymptotic | Stability::Lyapunov)
    }
}

/// One equilibrium of the constant-speed model (2.2.9): σ = 0, φ = `phi`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstantSpeedEquilibrium {
    /// Tilt φ* \[rad\], in [−π/2, π/2].
    pub phi: f64,
    /// 1, or 2 for a tangency (two equilibria merged, (2.2.29)); 3 for the origin exactly at
    /// a pitchfork.
    pub multiplicity: u8,
    /// Type from the Jacobian.
    #[serde(rename = "type")]
    pub kind: EquilibriumType,
    /// Stability.
    pub stability: Stability,
    /// Jacobian of (σ̇, φ̇) with respect to (σ, φ), row-major.
    pub jacobian: [[f64; 2]; 2],
    /// Its two eigenvalues, ordered by decreasing real part (then imaginary part).
    #[serde(serialize_with = "ser_complex")]
    pub eigenvalues: Vec<Complex64>,
}

impl ConstantSpeedEquilibrium {
    /// Unit eigenvectors (σ, φ) of the real eigenvalues, as `(eigenvalue, vector)`; for a
    /// saddle the first is the unstable direction, the second the stable one. The
    /// eigenvector of λ is ∝ (λ, 1) (second row of J).
    pub fn real_eigenvectors(&self) -> Vec<(f64, [f64; 2])> {
        self.eigenvalues
            .iter()
            .filter(|l| l.im == 0.0)
            .map(|l| {
                let n = (l.re * l.re + 1.0).sqrt();
                (l.re, [l.re / n, 1.0 / n])
            })
            .collect()
    }
}

/// One equilibrium of the totally self-balancing model (2.1.38a–c): σ = 0, ρ̃ = α_V, φ.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelfBalancingEquilibrium {
    /// Tilt φ* \[rad\].
    pub phi: f64,
    /// ρ̃ = α_V = V/h [1/s] (2.1.39).
    pub rho_tilde: f64,
    /// As [`ConstantSpeedEquilibrium::multiplicity`].
    pub multiplicity: u8,
    /// Type, from the two eigenvalues transverse to the curve of equilibria.
    #[serde(rename = "type")]
    pub kind: EquilibriumType,
    /// Stability (never [`Stability::Asymptotic`]: one eigenvalue is always zero).
    pub stability: Stability,
    /// Jacobian of (ρ̃̇, σ̇, φ̇) with respect to (ρ̃, σ, φ), row-major; (2.1.41) at φ = 0.
    /// All zero when [`EquilibriumType::Singular`].
    pub jacobian: [[f64; 3]; 3],
    /// Three eigenvalues: first the structural zero, then the transverse pair (ordered by
    /// decreasing real part); empty when singular.
    #[serde(serialize_with = "ser_complex")]
    pub eigenvalues: Vec<Complex64>,
    /// Unit null vector of the Jacobian (ρ̃, σ, φ): the tangent of the curve of equilibria
    /// C(φ, 0, ρ̃) = 0 of (2.1.37c). Every ρ̃ has its equilibria, so the zero eigenvalue is
    /// exact (det J = 0 identically); at φ = 0 this is (1, 0, 0).
    pub neutral_direction: [f64; 3],
}

fn ser_complex<S: serde::Serializer>(v: &[Complex64], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(v.len()))?;
    for z in v {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

/// All φ* in [−π/2, π/2] with F(φ*) = 0, ascending, with multiplicities (3 for the
/// origin on a pitchfork, else 1 for φ = 0).
pub(crate) fn all_roots(bal: &Balance, buf: &mut Vec<Root>) -> Vec<(f64, u8)> {
    positive_roots(bal, buf);
    let mut v = Vec::with_capacity(2 * buf.len() + 1);
    for r in buf.iter().rev() {
        v.push((-r.phi, r.multiplicity));
    }
    let origin_deg = bal.slope_at_origin().abs() <= 256.0 * f64::EPSILON * bal.scale();
    v.push((0.0, if origin_deg { 3 } else { 1 }));
    for r in buf.iter() {
        v.push((r.phi, r.multiplicity));
    }
    v
}

/// Number of equilibria in [−π/2, π/2], each merged pair counted once.
pub(crate) fn count_roots(bal: &Balance, buf: &mut Vec<Root>) -> usize {
    positive_roots(bal, buf);
    1 + 2 * buf.len()
}

/// Type and stability of a planar equilibrium from trace and determinant.
///
/// `neutral`: the trace vanishes identically (Hamiltonian); `degenerate`: det = 0.
pub(crate) fn classify_planar(
    trace: f64,
    det: f64,
    neutral: bool,
    degenerate: bool,
) -> (EquilibriumType, Stability, [Complex64; 2]) {
    let tr = if neutral { 0.0 } else { trace };
    let disc = tr * tr - 4.0 * det;
    let eig = if disc >= 0.0 {
        let r = disc.sqrt();
        // stable evaluation of the two real roots
        let qq = -0.5 * (-tr - if tr >= 0.0 { r } else { -r });
        let (a, b) = if qq != 0.0 {
            (qq, det / qq)
        } else {
            (0.0, 0.0)
        };
        let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
        [Complex64::new(hi, 0.0), Complex64::new(lo, 0.0)]
    } else {
        let im = (-disc).sqrt() / 2.0;
        [Complex64::new(tr / 2.0, im), Complex64::new(tr / 2.0, -im)]
    };
    if degenerate {
        let eig = [
            Complex64::new(tr.max(0.0), 0.0),
            Complex64::new(tr.min(0.0), 0.0),
        ];
        let st = if tr > 0.0 {
            Stability::Unstable
        } else {
            Stability::Undetermined
        };
        return (EquilibriumType::Degenerate, st, eig);
    }
    if det < 0.0 {
        return (EquilibriumType::Saddle, Stability::Unstable, eig);
    }
    if tr == 0.0 {
        return (EquilibriumType::Centre, Stability::Lyapunov, eig);
    }
    let stable = tr < 0.0;
    let kind = match (disc < 0.0, stable) {
        (true, true) => EquilibriumType::StableFocus,
        (true, false) => EquilibriumType::UnstableFocus,
        (false, true) => EquilibriumType::StableNode,
        (false, false) => EquilibriumType::UnstableNode,
    };
    let st = if stable {
        Stability::Asymptotic
    } else {
        Stability::Unstable
    };
    (kind, st, eig)
}

/// Classify the constant-speed equilibrium at φ with damping coefficient
/// `av_ta` = α_V θ_a.
pub(crate) fn constant_speed_at(
    bal: &Balance,
    av_ta: f64,
    phi: f64,
    multiplicity: u8,
) -> ConstantSpeedEquilibrium {
    let c2 = phi.cos().powi(2);
    let d = av_ta * c2;
    let dfp = if phi == 0.0 {
        bal.slope_at_origin()
    } else {
        bal.df(phi)
    };
    // cos²(±π/2) is ~1e-33 in floating point: the damping vanishes there
    let neutral = av_ta == 0.0 || c2 < 1e-24;
    let d = if neutral { 0.0 } else { d };
    let degenerate = multiplicity > 1 || dfp.abs() <= 256.0 * f64::EPSILON * bal.scale();
    let dfp_j = if degenerate { 0.0 } else { dfp };
    let (kind, stability, eig) = classify_planar(-d, -dfp_j, neutral, degenerate);
    ConstantSpeedEquilibrium {
        phi,
        multiplicity,
        kind,
        stability,
        jacobian: [[-d, dfp_j], [1.0, 0.0]],
        eigenvalues: eig.to_vec(),
    }
}

/// Every equilibrium of the constant-speed model (2.2.9) in φ ∈ [−π/2, π/2], ascending in φ.
///
/// ```
/// use wobble::nonlinear::constant_speed_equilibria;
/// use wobble::Params;
/// let eq = constant_speed_equilibria(&Params::default())?;
/// // straight-line motion φ* = 0 is always one of them, and they come in ±φ* pairs
/// assert!(eq.iter().any(|e| e.phi == 0.0));
/// assert!(eq.iter().all(|e| eq.iter().any(|f| (f.phi + e.phi).abs() < 1e-12)));
/// # Ok::<(), wobble::nonlinear::NonlinearError>(())
/// ```
///
/// # Method
/// σ* = 0 (2.2.22); φ* are the zeros of (2.2.23) for the parameters' θ_h and spring law
/// (any θ_h, not only the θ_h = 4 of (2.2.24)), found by the scan described in the module
/// documentation; each is classified from J = [[−α_V θ_a cos²φ*, F′(φ*)], [1, 0]].
///
/// ## Reference
/// Thesis (2.2.19), (2.2.22)–(2.2.23); Table 2.2; Appendix B.
pub fn constant_speed_equilibria(
    params: &Params,
) -> Result<Vec<ConstantSpeedEquilibrium>, NonlinearError> {
    let bal = Balance::from_params(params)?;
    let g = Groups::new(params);
    let av_ta = g.alpha_V * g.theta_a;
    let mut buf = Vec::new();
    Ok(all_roots(&bal, &mut buf)
        .into_iter()
        .map(|(phi, m)| constant_speed_at(&bal, av_ta, phi, m))
        .collect())
}

/// Every equilibrium of the totally self-balancing model (2.1.38a–c) with ρ̃ = α_V = V/h,
/// in φ ∈ [−π/2, π/2], ascending in φ.
///
/// # Method
/// σ* = 0 (2.1.48) and C(φ, 0, ρ̃) = 0 of (2.1.37c), which is (2.1.51) = (2.2.23) with
/// α_V = ρ̃ (the erratum of (2.1.49)–(2.1.50)); then A_ρ = −½ θ_a sin 2φ C = 0 too. The
/// Jacobian of (2.1.38a–c) at such a point, with C₀ = C(φ, 0, ρ̃), K = 3θ_h(1 − θ_h sin²φ)
/// − θ_a² sin²φ and ε = ¼ θ_a² sin²2φ / B(φ):
///
/// ```text
/// [ −½θ_a sin2φ ∂ρC₀/B    ½Kρ̃ sin2φ/B                         −½θ_a sin2φ ∂φC₀/B ]
/// [ (1+ε) ∂ρC₀           −θ_a cos²φ ρ̃ − ¼θ_a K ρ̃ sin²2φ/B     (1+ε) ∂φC₀         ]
/// [ 0                     1                                    0                  ]
/// ```
///
/// Columns 1 and 3 are proportional, so one eigenvalue is exactly 0, along the curve of
/// equilibria (every speed has its equilibria); the type and stability come from the other
/// two, the roots of μ² − tr J μ + M₂ = 0 (M₂ the sum of principal 2×2 minors). At φ = 0 this
/// is (2.1.41)–(2.1.43).
///
/// ## Reference
/// Thesis (2.1.37)–(2.1.51) with the errata of ERRATA.md.
pub fn self_balancing_equilibria(
    params: &Params,
) -> Result<Vec<SelfBalancingEquilibrium>, NonlinearError> {
    let bal = Balance::from_params(params)?;
    let g = Groups::new(params);
    let (th, ta, rho) = (g.theta_h, g.theta_a, g.alpha_V);
    let mut buf = Vec::new();
    let mut out = Vec::new();
    for (phi, m) in all_roots(&bal, &mut buf) {
        let (s, c) = phi.sin_cos();
        let s2 = s * s;
        let sin2 = 2.0 * s * c;
        let b = ta * ta * s2 * s2 + (th * s2 - 1.0).powi(2);
        if b.abs() < 1e-12 {
            out.push(SelfBalancingEquilibrium {
                phi,
                rho_tilde: rho,
                multiplicity: m,
                kind: EquilibriumType::Singular,
                stability: Stability::Undetermined,
                jacobian: [[0.0; 3]; 3],
                eigenvalues: Vec::new(),
                neutral_direction: [0.0, 0.0, 0.0],
            });
            continue;
        }
        let degenerate = m > 1;
        let c_phi = if degenerate {
            0.0
        } else if phi == 0.0 {
            bal.slope_at_origin()
        } else {
            bal.df(phi)
        };
        let c_rho = th * sin2 * (th * s2 - 1.0) * rho;
        let k = 3.0 * th * (1.0 - th * s2) - ta * ta * s2;
        let eps = 0.25 * ta * ta * sin2 * sin2 / b;
        let j = [
            [
                -0.5 * ta * sin2 * c_rho / b,
                0.5 * k * rho * sin2 / b,
                -0.5 * ta * sin2 * c_phi / b,
            ],
            [
                (1.0 + eps) * c_rho,
                -ta * c * c * rho - 0.25 * ta * k * rho * sin2 * sin2 / b,
                (1.0 + eps) * c_phi,
            ],
            [0.0, 1.0, 0.0],
        ];
        let tr = j[0][0] + j[1][1];
        let m2 = j[0][0] * j[1][1] - j[0][1] * j[1][0] - j[1][2] * j[2][1];
        let neutral = ta == 0.0 || rho == 0.0 || c * c < 1e-24;
        let scale = bal.scale();
        let deg = degenerate || m2.abs() <= 256.0 * f64::EPSILON * scale;
        let (kind, st, eig) = classify_planar(tr, m2, neutral, deg);
        let stability = match st {
            Stability::Asymptotic | Stability::Lyapunov => Stability::Lyapunov,
            other => other,
        };
        let nd = {
            let (x, z) = (c_phi, -c_rho);
            let n = (x * x + z * z).sqrt();
            if n > 0.0 {
                [x / n, 0.0, z / n]
            } else {
                [1.0, 0.0, 0.0]
            }
        };
        out.push(SelfBalancingEquilibrium {
            phi,
            rho_tilde: rho,
            multiplicity: m,
            kind,
            stability,
            jacobian: j,
            eigenvalues: vec![Complex64::new(0.0, 0.0), eig[0], eig[1]],
            neutral_direction: nd,
        });
    }
    Ok(out)
}
