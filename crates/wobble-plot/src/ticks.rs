//! Axis ranges, "nice" tick positions and tick-label formatting.

/// Widen a degenerate range `[v, v]` (or a non-finite one) to something drawable.
pub(crate) fn pad_degenerate(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi > lo {
        return (lo, hi);
    }
    let v = 0.5 * (lo + hi);
    let d = if v == 0.0 { 1.0 } else { 0.5 * v.abs() };
    (v - d, v + d)
}

/// A step from {1, 2, 2.5, 5} × 10^k close to `raw`.
fn nice_step(raw: f64) -> f64 {
    let e = raw.log10().floor();
    let base = 10f64.powf(e);
    let m = raw / base;
    // The candidate closest to `m` in ratio (2.5 only when it is clearly best,
    // since it costs an extra decimal in every label).
    let mut best = (f64::INFINITY, 1.0);
    for (n, penalty) in [(1.0, 1.0), (2.0, 1.0), (2.5, 1.3), (5.0, 1.0), (10.0, 1.0)] {
        let r = (m / n).max(n / m) * penalty;
        if r < best.0 {
            best = (r, n);
        }
    }
    best.1 * base
}

/// Linear ticks inside `[lo, hi]`, aiming at about `target` ticks.
/// Returns the tick values and the step.
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let (lo, hi) = pad_degenerate(lo, hi);
    let step = nice_step((hi - lo) / target.max(2) as f64);
    let eps = step * 1e-9;
    let first = (lo / step - 1e-9).ceil();
    let mut v = Vec::new();
    let mut k = first;
    while k * step <= hi + eps && v.len() < 100 {
        let t = k * step;
        // Snap values like 1e-17 to zero.
        v.push(if t.abs() < eps { 0.0 } else { t });
        k += 1.0;
    }
    (v, step)
}

/// Ticks for a log10 axis whose range in exponent space is `[lo, hi]`.
/// Returns (major exponents-or-values, minor, labelled-as-decades).
/// Values are returned in data space (not exponents).
pub(crate) fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>, bool) {
    let (lo, hi) = pad_degenerate(lo, hi);
    let d0 = (lo - 1e-9).ceil() as i64;
    let d1 = (hi + 1e-9).floor() as i64;
    if d1 - d0 >= 1 {
        let span = d1 - d0;
        let stride = (span / 7 + 1).max(1);
        let mut major = Vec::new();
        let mut minor = Vec::new();
        let mut d = d0;
        while d <= d1 {
            if (d - d0) % stride == 0 {
                major.push(10f64.powi(d as i32));
            } else {
                minor.push(10f64.powi(d as i32));
            }
            d += 1;
        }
        if stride == 1 && span <= 12 {
            for e in (lo.floor() as i64)..=(hi.ceil() as i64) {
                for m in 2..10 {
                    let v = m as f64 * 10f64.powi(e as i32);
                    let lv = v.log10();
                    if lv >= lo && lv <= hi {
                        minor.push(v);
                    }
                }
            }
        }
        (major, minor, true)
    } else {
        // Less than about one decade: nice linear values inside the range.
        let (a, b) = (10f64.powf(lo), 10f64.powf(hi));
        let (t, _) = linear_ticks(a, b, 4);
        (t.into_iter().filter(|v| *v > 0.0).collect(), vec![], false)
    }
}

/// Replace ASCII '-' by the typographic minus sign.
fn minus(s: String) -> String {
    s.replace('-', "\u{2212}")
}

/// Format a tick value for a linear axis with tick spacing `step`.
/// Very large or very small magnitudes use `m×10^{e}` markup.
pub(crate) fn format_linear(v: f64, step: f64, max_abs: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if !(1e-3..1e5).contains(&max_abs) {
        return format_sci(v, step);
    }
    let mut dec = (-(step.log10().floor())).max(0.0) as usize;
    // Steps like 0.25 need one more digit.
    let m = step / 10f64.powf(step.log10().floor());
    if (m - 2.5).abs() < 1e-6 {
        dec += 1;
    }
    minus(format!("{:.*}", dec.min(12), v))
}

fn format_sci(v: f64, step: f64) -> String {
    let e = v.abs().log10().floor() as i32;
    let m = v / 10f64.powi(e);
    let sd = (step / 10f64.powi(e)).log10().floor();
    let dec = (-sd).clamp(0.0, 6.0) as usize;
    let ms = format!("{:.*}", dec, m);
    if ms == "1" {
        minus(format!("10^{{{e}}}"))
    } else if ms == "-1" {
        minus(format!("-10^{{{e}}}"))
    } else {
        minus(format!("{ms}×10^{{{e}}}"))
    }
}

/// Format a tick value on a log axis.
pub(crate) fn format_log(v: f64, decades: bool) -> String {
    if decades {
        let e = v.log10().round() as i32;
        match e {
            0 => "1".to_string(),
            1 => "10".to_string(),
            _ => minus(format!("10^{{{e}}}")),
        }
    } else {
        let e = v.log10().floor();
        let step = 10f64.powf(e);
        format_linear(v, step, v.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_cover_range() {
        let (t, s) = linear_ticks(0.0, 20.0, 4);
        assert_eq!(s, 5.0);
        assert_eq!(t, vec![0.0, 5.0, 10.0, 15.0, 20.0]);
        let (t, _) = linear_ticks(-0.013, 0.021, 6);
        assert!(t.iter().all(|v| (-0.013..=0.021).contains(v)));
        assert!(t.len() >= 3);
    }

    #[test]
    fn degenerate() {
        assert_eq!(pad_degenerate(2.0, 2.0), (1.0, 3.0));
        assert_eq!(pad_degenerate(0.0, 0.0), (-1.0, 1.0));
        assert_eq!(pad_degenerate(f64::NAN, 1.0), (0.0, 1.0));
    }

    #[test]
    fn formats() {
        assert_eq!(format_linear(-0.5, 0.5, 1.0), "\u{2212}0.5");
        assert_eq!(format_linear(0.25, 0.25, 1.0), "0.25");
        assert_eq!(format_linear(10.0, 5.0, 20.0), "10");
        assert_eq!(format_log(1e-3, true), "10^{\u{2212}3}");
        assert_eq!(format_linear(2e-5, 1e-5, 3e-5), "2×10^{\u{2212}5}");
    }

    #[test]
    fn log_decades() {
        let (maj, _, dec) = log_ticks(-6.0, 0.0);
        assert!(dec);
        assert_eq!(maj.len(), 7);
    }
}
