//! Unit tests of the sweep.

use super::*;
use wobble_spectrum::count_unstable;

/// Stability by the argument principle of `count_unstable` (the method
/// [`dimensionless_stable`] replaces): exactly zero roots in the closed right half-plane.
fn counted_stable(pt: f64, dt: f64, r: f64, tt: f64) -> bool {
    if dt.abs() >= 1.0 {
        return false;
    }
    let (c, b, k, g) = dimensionless_coefficients(pt, dt, r);
    match QuasiPolynomial::second_order(c, b, k, g, tt) {
        Ok(d) => matches!(count_unstable(&d), Ok(RootCount::Exact(0))),
        Err(_) => false,
    }
}

/// The closed form against the root count at 40 000 points spread over the strip
/// (p̃ up to 20, either side of the SN line) and the (r, τ̃) range of Fig. 3.8 and beyond.
#[test]
fn closed_form_stability_matches_the_root_count() {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut stable, mut unstable) = (0, 0);
    for _ in 0..40_000 {
        let r = -5.0 + 10.0 * uniform();
        let tt = 0.01 + 3.0 * uniform();
        let pt = 0.5 + 19.5 * uniform().powi(2);
        let dt = -1.0 + 2.0 * uniform();
        let counted = counted_stable(pt, dt, r, tt);
        assert_eq!(
            dimensionless_stable(pt, dt, r, tt),
            counted,
            "p̃ = {pt}, d̃ = {dt}, r = {r}, τ̃ = {tt}"
        );
        if counted {
            stable += 1;
        } else {
            unstable += 1;
        }
    }
    // both answers are well represented
    assert!(
        stable > 1000 && unstable > 1000,
        "{stable} stable, {unstable} not"
    );
}

/// On the (r, τ̃) grid of Fig. 3.8 in `wobble reproduce` (150 × 100 cells, 24 × 24
/// candidates), the closed form finds the same first stable candidate as root counting,
/// cell by cell (so the figure and its numbers are unchanged).
#[test]
fn closed_form_stability_finds_the_same_stable_gains_on_fig3_8() {
    let (nr, nt) = (150usize, 100usize);
    let lin = |a: f64, b: f64, k: usize, n: usize| a + (b - a) * k as f64 / (n - 1) as f64;
    let mut found = 0;
    for j in 0..nt {
        for i in 0..nr {
            let (r, tt) = (lin(-4.0, 4.0, i, nr), lin(0.02, 2.6, j, nt));
            let counted = first_stable_sample(r, tt, 24, &|pt, dt| counted_stable(pt, dt, r, tt));
            assert_eq!(stable_gains_exist(r, tt, 24), counted, "r = {r}, τ̃ = {tt}");
            found += counted.is_some() as usize;
        }
    }
    assert!(found > 1000 && found < 14_000, "{found}");
}
