//! Domain-agnostic numerics for the stability of linear (neutral) delay equations.
//!
//! * [`Poly`]: real polynomials — Horner evaluation, roots, Hurwitz determinants,
//!   [`Poly::routh_hurwitz`].
//! * [`NeutralDde`]: `x′ = A x + B x(t−τ) + C x′(t−τ)`, its characteristic matrix and
//!   function; [`QuasiPolynomial`]: the scalar form `P(λ) + Q(λ)e^{−λτ}`.
//! * [`Pseudospectral`]: rightmost characteristic roots by Chebyshev collocation of the
//!   infinitesimal generator plus Newton refinement on the exact characteristic function.
//! * [`rightmost_root`]: certified rightmost root of a scalar quasi-polynomial, fast
//!   (count-bracketed Newton, no eigen-solver), with warm starts for sweeps.
//! * [`count_unstable`]: the number of roots in the open right half-plane from the
//!   argument principle on the imaginary axis — independent of every eigen-solver.
//! * [`count_unstable_matrix`]: the same count for a retarded matrix DDE from
//!   `det Δ(iω)` alone (no scalar reduction, no eigen-solver).
//! * [`NeutralChain`]: the essential spectrum of the difference operator.
//! * [`MultiQuasiPolynomial`]: several delays, `D(λ) = Σ_j P_j(λ) e^{−λ h_j}`, with rational
//!   factors (a gamma-kernel distributed delay) represented by multiplying through by their
//!   denominator; [`SkaterPlant`] builds the skater with PD control at separate delays
//!   ([`SkaterPlant::pd_two_delays`]) or through a gamma kernel ([`SkaterPlant::pd_gamma`]).
//!   Its [`DifferenceOperator`] bounds the neutral chain (strong stability `Σ|c_j| < 1`, the
//!   vertical strip, the exact abscissa for one or commensurate delays);
//!   [`MultiQuasiPolynomial::count_right_of`] counts roots by the argument principle on a
//!   half-disc proved to hold every root right of the line;
//!   [`Pseudospectral::spectrum_multi`] collocates the generator over the longest delay with
//!   interpolated lags; [`MultiQuasiPolynomial::rightmost_root`] certifies the rightmost
//!   root by the count (warm-startable for sweeps).
//! * [`TwoDelayCrossing`]: the stability crossing curves `(τ_1(ω), τ_2(ω))` of
//!   `a_0 + a_1e^{−λτ_1} + a_2e^{−λτ_2}` in closed form (Gu–Niculescu–Chen), the delay-plane
//!   chart.
//!
//! No I/O, no printing; every fallible function returns [`SpectrumError`].
//!
//! ```
//! use wobble_spectrum::{count_unstable, rightmost_root, QuasiPolynomial, RootCount};
//! // D(λ) = (1 + c e^{−λτ})λ² + b e^{−λτ}λ + k e^{−λτ} − g   (thesis eq. 3.4.8)
//! let d = QuasiPolynomial::second_order(0.117, 5.354, 12.652, 11.541, 0.294)?;
//! assert_eq!(count_unstable(&d)?, RootCount::Exact(0));
//! let r = rightmost_root(&d, None)?;
//! let root = r.root.expect("a finite rightmost root");
//! assert!(root.value.re < 0.0 && root.residual <= 1e-12);
//! assert!(r.chain.difference_operator_stable); // |c| < 1
//! # Ok::<(), wobble_spectrum::SpectrumError>(())
//! ```
//!
//! Separate position and velocity delays, and the delay plane's crossing curves:
//!
//! ```
//! use wobble_spectrum::{RootCount, SkaterPlant, TwoDelayCrossing};
//! let plant = SkaterPlant { g: 11.541, s: 25.0, a: 0.585 };
//! let d = plant.pd_two_delays(0.5, 0.2, 0.1, 0.294)?; // p, d, τ_P, τ_D
//! let r = d.rightmost_root(None)?;
//! assert!(r.root.expect("a root").residual <= 1e-12);
//! assert!(matches!(r.unstable, RootCount::Exact(_)));
//! let (x, _) = TwoDelayCrossing::from_quasi(&d)?;
//! let set = x.crossing_set()?; // the ω where a root can sit at iω
//! let (lo, hi) = set[0];
//! let omegas: Vec<f64> = (1..100).map(|i| lo + (hi - lo) * i as f64 / 100.0).collect();
//! for curve in x.curves(&omegas, 1.0, 1.0)? {
//!     for p in &curve.points {
//!         let at = plant.pd_two_delays(0.5, 0.2, p.tau1, p.tau2)?;
//!         let l = wobble_spectrum::Complex64::new(0.0, p.omega);
//!         assert!(at.eval(l).norm() <= 1e-10 * at.scale(l));
//!     }
//! }
//! # Ok::<(), wobble_spectrum::SpectrumError>(())
//! ```

#![warn(missing_docs)]

mod analytic_count;
mod chain;
mod count;
mod crossing;
mod dense;
mod error;
pub mod fuzz;
mod matrix_count;
mod multi;
mod multi_count;
mod multi_rightmost;
mod neutral;
mod poly;
mod pseudospectral;
mod quasi;
mod rightmost;

pub use analytic_count::count_unstable_analytic;
pub use chain::{chain_root, NeutralChain};
pub use count::{
    count_right_of, count_unstable, count_unstable_sampled, crossing_frequencies, RootCount,
    MARGINAL_TOL,
};
pub use crossing::{
    Along, CrossingCurve, CrossingPoint, TwoDelayCrossing, LINE_SAMPLES, MAX_LINE_CROSSINGS,
};
pub use error::{Result, SpectrumError};
pub use matrix_count::count_unstable_matrix;
pub use multi::{DelayTerm, DifferenceOperator, MultiQuasiPolynomial, SkaterPlant};
pub use neutral::NeutralDde;
pub use num_complex::Complex64;
pub use poly::{Poly, RouthHurwitz};
pub use pseudospectral::{Pseudospectral, PseudospectralOptions, Root, Spectrum};
pub use quasi::QuasiPolynomial;
pub use rightmost::{rightmost_root, Rightmost};
