//! The models' trigonometry (issue 28): their sin and cos (`model::sin_cos`) are the `libm`
//! crate's `sincos` (msun's kernels) and the sinh spring's tilt S⁻¹(m) = asinh m is `libm::asinh`, in place
//! of the system's C library. Checked against the system's functions (glibc on this
//! machine, an independent implementation, correctly rounded in practice) to one unit in
//! the last place, the tilt against mpmath's asinh at 50 digits to one, and both against
//! the identities sin² + cos² = 1 and sinh(asinh m) = m.

use wobble::model::sin_cos;
use wobble::params::SpringLaw;

/// The distance of two finite doubles in units in the last place (0: the same bits).
fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    key(a).abs_diff(key(b))
}

fn grid(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| a + (b - a) * k as f64 / (n - 1) as f64)
}

#[test]
fn model_sin_cos_within_one_ulp_of_the_system_library() {
    // |x| ≤ π/4: the kernels alone (every angle of a board that has not fallen); then the
    // range reduction up to |x| = 40 (a heading ψ after many turns)
    let pi4 = std::f64::consts::FRAC_PI_4;
    let mut worst = (0u64, 0.0f64);
    let xs = grid(-pi4, pi4, 200_001).chain(grid(-40.0, 40.0, 200_001));
    let tiny = [0.0, -0.0, 1e-300, -1e-300, 1e-9, -1e-9, 3e-8, pi4, -pi4];
    for x in xs.chain(tiny) {
        let (s, c) = sin_cos(x);
        let (s0, c0) = x.sin_cos();
        let u = ulps(s, s0).max(ulps(c, c0));
        if u > worst.0 {
            worst = (u, x);
        }
        let one = s * s + c * c;
        assert!(
            (one - 1.0).abs() <= 4.0 * f64::EPSILON,
            "sin² + cos² = {one} at {x}"
        );
    }
    assert!(
        worst.0 <= 1,
        "{} ulp from the system's sin/cos at x = {}",
        worst.0,
        worst.1
    );
    // the sign of a zero is kept, as by the system's (ulps() does not tell ±0 apart)
    let (s, c) = sin_cos(-0.0);
    assert_eq!((s.to_bits(), c), ((-0.0f64).to_bits(), 1.0));
    // the non-finite arguments give NaN, as the system's
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "sincos({x}) = ({s}, {c})");
    }
}

#[test]
fn sinh_spring_tilt_within_one_ulp_of_the_exact_asinh() {
    let law = SpringLaw::Sinh;
    let mut worst = (0u64, 0.0f64);
    // the torques of the runs (|m_c| of a few), then 600 decades both ways
    let decades = (0..=6000).map(|k| 10f64.powf(-300.0 + 0.1 * k as f64));
    let ms = grid(-10.0, 10.0, 200_001)
        .chain(decades.clone())
        .chain(decades.map(|m| -m));
    for m in ms {
        let b = law.tilt(m);
        let u = ulps(b, m.asinh());
        if u > worst.0 {
            worst = (u, m);
        }
        if m.abs() <= 10.0 && m != 0.0 {
            // the inverse: sinh(asinh m) = m to a few roundings
            let back = law.torque(b);
            assert!(
                (back - m).abs() <= 4.0 * f64::EPSILON * m.abs(),
                "sinh(asinh {m}) = {back}"
            );
        }
    }
    // std's asinh (Rust's own formula through hypot) and msun's are each within an ulp of
    // the true value, so within two of each other
    assert!(
        worst.0 <= 2,
        "{} ulp from std's asinh at m = {}",
        worst.0,
        worst.1
    );
    // against the correctly rounded value: mpmath's asinh of the double m at 50 digits,
    // rounded to double (mpmath 1.3: `float(mpmath.asinh(mpmath.mpf(m)))`, mp.dps = 50)
    let exact: [(f64, f64); 31] = [
        (-2.7339, -1.73076125215614),
        (-1e+300, -691.4686750787737),
        (-123456.789, -12.41679366776223),
        (-10.0, -2.99822295029797),
        (-2.0, -1.4436354751788103),
        (-1.5, -1.1947632172871092),
        (-0.9, -0.8088669356527824),
        (-0.5, -0.48121182505960347),
        (-0.25, -0.24746646154726346),
        (-0.001, -0.0009999998333334083),
        (-3e-09, -3e-09),
        (1e-200, 1e-200),
        (2.5e-08, 2.4999999999999996e-08),
        (0.0001, 9.999999983333334e-05),
        (0.01, 0.009999833340832888),
        (0.1, 0.09983407889920756),
        (0.3, 0.29567304756342244),
        (0.7, 0.6526665660823557),
        (1.0, 0.881373587019543),
        (1.25, 1.0475930126492587),
        (1.9999, 1.4435907529248122),
        (2.0001, 1.443680195643954),
        (3.0, 1.8184464592320668),
        (7.5, 2.712465305184344),
        (31.4, 4.14020853707161),
        (1000.0, 7.600902709541988),
        (268435459.0, 20.101268247414286),
        (100000000.0, 19.11382792451231),
        (1e+20, 46.74484904044086),
        (1e+154, 355.291251501643),
        (1.7e+308, 710.4199840737882),
    ];
    for (m, b) in exact {
        assert!(
            ulps(law.tilt(m), b) <= 1,
            "asinh({m}) = {} against {b}",
            law.tilt(m)
        );
    }
    assert_eq!(law.tilt(0.0).to_bits(), 0.0f64.to_bits());
    assert_eq!(law.tilt(-0.0).to_bits(), (-0.0f64).to_bits());
    assert!(law.tilt(f64::NAN).is_nan());
    assert_eq!(law.tilt(f64::INFINITY), f64::INFINITY);
    assert_eq!(law.tilt(f64::NEG_INFINITY), f64::NEG_INFINITY);
}
