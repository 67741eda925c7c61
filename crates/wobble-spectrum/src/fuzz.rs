//! Robustness harness: arbitrary bytes as a quasi-polynomial `P(λ) + Q(λ)e^{−λτ}`
//! through every spectrum routine. The body of the cargo-fuzz target `spectrum`
//! (`fuzz/`) and of the corpus replay test (`tests/all/fuzz_corpus.rs`): whatever the
//! coefficients, each routine returns `Ok` or a [`crate::SpectrumError`] — it never
//! panics and never loops (libFuzzer's `-timeout` bounds each input) — and what it returns
//! is finite where it claims a root.

use crate::{
    count_unstable, crossing_frequencies, rightmost_root, Complex64, Poly, Pseudospectral,
    PseudospectralOptions, QuasiPolynomial,
};

/// Reads the input front to back; missing bytes read as zero.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        let (b, rest) = self.0.split_first().map_or((0, &[][..]), |(b, r)| (*b, r));
        self.0 = rest;
        b
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.byte(), self.byte()])
    }
    fn raw_f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.byte();
        }
        f64::from_le_bytes(b)
    }
    /// A coefficient: in `mode` 0–2 a moderate number (`i16 / 2^shift`, the range of the
    /// thesis's coefficients and beyond), in mode 3 any bit pattern (huge, tiny,
    /// subnormal, infinite, NaN).
    fn coeff(&mut self, mode: u8) -> f64 {
        match mode {
            3 => self.raw_f64(),
            _ => {
                let v = self.u16() as i16 as f64;
                let shift = self.byte() % 24;
                v / f64::from(1u32 << shift) * if mode == 2 { 1e6 } else { 1.0 }
            }
        }
    }
}

/// The fuzz target `spectrum`: decode `data` as degrees, coefficients and a delay, then
/// run the certified rightmost root, the argument-principle count, the crossing
/// frequencies, the polynomial roots and Routh–Hurwitz and (for low degrees) the
/// pseudospectral spectrum.
pub fn quasi_polynomial(data: &[u8]) {
    let mut b = Bytes(data);
    let head = b.byte();
    let mode = head & 3;
    let deg_p = 1 + ((head >> 2) % 4) as usize; // 1..=4
    let deg_q = ((head >> 4) as usize) % (deg_p + 1); // 0..=deg P
    let p: Vec<f64> = (0..=deg_p).map(|_| b.coeff(mode)).collect();
    let q: Vec<f64> = (0..=deg_q).map(|_| b.coeff(mode)).collect();
    let tau = match mode {
        3 => b.raw_f64(),
        _ => f64::from(b.u16()) / 65535.0 * 4.0,
    };
    let (Ok(pp), Ok(qq)) = (Poly::new(p), Poly::new(q)) else {
        return;
    };
    let _ = pp.roots();
    let _ = pp.routh_hurwitz();
    let _ = pp.hurwitz_determinants();
    let Ok(d) = QuasiPolynomial::new(pp, qq, tau) else {
        return;
    };
    let finite = |z: Complex64| z.re.is_finite() && z.im.is_finite();
    let _ = count_unstable(&d);
    let _ = crossing_frequencies(&d);
    if let Ok(r) = rightmost_root(&d, None) {
        if let Some(root) = r.root {
            assert!(
                finite(root.value),
                "rightmost root {:?} of {d:?}",
                root.value
            );
        }
    }
    if d.p().degree() <= 2 {
        let opts = PseudospectralOptions {
            nodes: 8,
            ..PseudospectralOptions::default()
        };
        if let Ok(mut ps) = Pseudospectral::new(opts) {
            if let Ok(s) = ps.spectrum_quasi(&d) {
                if let Some(r) = s.rightmost() {
                    assert!(
                        finite(r.value),
                        "pseudospectral root {:?} of {d:?}",
                        r.value
                    );
                }
            }
        }
    }
}
