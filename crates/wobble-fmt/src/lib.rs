//! How every message of wobble prints a number (errors, warnings, titles, echoed input):
//! [`num`] (or [`Num`] in a format string) and, for aligned tables, [`fixed`].
//!
//! A message must stay one readable line whatever the value: `1e308` is printed as
//! `1e308`, not as 309 digits, and a computed `0.58871523894312` as `0.5887152`. The
//! digits come from the standard library's shortest round-trip formatting (`{:e}`), so
//! a value typed by a user (`0.294`, `1e-9`, `50`) is echoed exactly as typed; only the
//! choice of form (positional or scientific) and the rounding of long values to seven
//! significant digits (`{:.6e}`) are made here.
//!
//! ```
//! use wobble_fmt::{fixed, num};
//! assert_eq!(num(0.294).to_string(), "0.294");
//! assert_eq!(num(1e308).to_string(), "1e308");
//! assert_eq!(num(-1.4887119157119344e-16).to_string(), "-1.488712e-16");
//! assert_eq!(num(2.0 / 3.0).to_string(), "0.6666667");
//! assert_eq!(num(12_000_000.0).to_string(), "1.2e7");
//! assert_eq!(fixed(12.652229, 6), "12.652229");
//! assert_eq!(fixed(5.8647537e306, 6), "5.864754e306");
//! ```

use std::fmt;

/// Most significant digits a message shows (the precision of `{:.6e}`).
pub const MAX_DIGITS: usize = 7;

/// Positional notation for 10^MIN_EXP ≤ |x| < 10^MAX_EXP, scientific outside.
const MIN_EXP: i32 = -4;
const MAX_EXP: i32 = 7;

/// A number formatted for a message; see the crate documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

/// `x` as a message prints it ([`Num`]).
pub fn num(x: f64) -> Num {
    Num(x)
}

/// The sign, the significant digits (no leading or trailing zeros) and the decimal
/// exponent of the first digit: `x = ±0.d₁d₂… × 10^(exp + 1)`.
fn digits(x: f64, all: bool) -> (bool, String, i32) {
    let mut s = format!("{:e}", x.abs());
    let count = |s: &str| s.split('e').next().unwrap_or("").replace('.', "").len();
    if !all && count(&s) > MAX_DIGITS {
        s = format!("{:.*e}", MAX_DIGITS - 1, x.abs());
    }
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let d: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
    let d = d.trim_end_matches('0').to_string();
    (
        x.is_sign_negative(),
        if d.is_empty() { "0".into() } else { d },
        exp,
    )
}

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_num(f, self.0, false)
    }
}

/// A number as a refusal prints the value it refuses: every digit of its shortest round
/// trip, in [`num`]'s form ([`exact`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact(pub f64);

/// `x` with every digit of its shortest round trip (at most 17), in the form [`num`]
/// chooses: how an error echoes a refused value, so that a value just outside a bound
/// never reads as the bound (`1.0000001e9` is not `1e9`, which [`num`] prints).
///
/// ```
/// assert_eq!(wobble_fmt::exact(1.0000001e9).to_string(), "1.0000001e9");
/// assert_eq!(wobble_fmt::num(1.0000001e9).to_string(), "1e9");
/// assert_eq!(wobble_fmt::exact(1e300).to_string(), "1e300");
/// assert_eq!(wobble_fmt::exact(0.1 + 0.2).to_string(), "0.30000000000000004");
/// ```
pub fn exact(x: f64) -> Exact {
    Exact(x)
}

impl fmt::Display for Exact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_num(f, self.0, true)
    }
}

fn write_num(f: &mut fmt::Formatter<'_>, x: f64, all: bool) -> fmt::Result {
    if x.is_nan() {
        return f.pad("NaN");
    }
    if x.is_infinite() {
        return f.pad(if x > 0.0 { "inf" } else { "-inf" });
    }
    if x == 0.0 {
        return f.pad("0");
    }
    let (neg, d, exp) = digits(x, all);
    let sign = if neg { "-" } else { "" };
    let s = if (MIN_EXP..MAX_EXP).contains(&exp) {
        if exp >= 0 {
            let int_len = exp as usize + 1;
            if d.len() <= int_len {
                format!("{sign}{d}{}", "0".repeat(int_len - d.len()))
            } else {
                format!("{sign}{}.{}", &d[..int_len], &d[int_len..])
            }
        } else {
            format!("{sign}0.{}{d}", "0".repeat((-exp - 1) as usize))
        }
    } else if d.len() == 1 {
        format!("{sign}{d}e{exp}")
    } else {
        format!("{sign}{}.{}e{exp}", &d[..1], &d[1..])
    };
    f.pad(&s)
}

/// `x` with `decimals` decimals (`{:.N}`) where that is short — 10^−4 ≤ |x| < 10^7 or
/// x = 0 — else in scientific notation with seven significant digits, for the aligned
/// columns of a results table; NaN and ±∞ as `NaN`, `inf`, `-inf`.
pub fn fixed(x: f64, decimals: usize) -> String {
    if x == 0.0 || (x.is_finite() && (1e-4..1e7).contains(&x.abs())) {
        format!("{x:.decimals$}")
    } else {
        num(x).to_string()
    }
}

/// At most `max` characters of `s`, with `… (N characters)` in place of the rest: how
/// a message echoes a value given by the user (a file's string, an argument), so that a
/// 100 MB value does not become a 100 MB message.
///
/// ```
/// let long = "x".repeat(1000);
/// let t = wobble_fmt::truncate(&long, 20);
/// assert_eq!(t, format!("{}… (1000 characters)", "x".repeat(20)));
/// assert_eq!(wobble_fmt::truncate("pi/3", 20), "pi/3");
/// // a control character is escaped: the message stays one line
/// assert_eq!(wobble_fmt::truncate("3\nP=4", 20), "3\\nP=4");
/// ```
pub fn truncate(s: &str, max: usize) -> String {
    let n = s.chars().count();
    if n <= max {
        escaped(s.chars())
    } else {
        format!("{}… ({n} characters)", escaped(s.chars().take(max)))
    }
}

/// `s` with every control character escaped as Rust writes it in a string (`\n`, `\t`,
/// `\u{1b}`), nothing shortened: a message that must stay one line whatever it quotes.
///
/// ```
/// assert_eq!(wobble_fmt::one_line("a\nb\tc"), "a\\nb\\tc");
/// ```
pub fn one_line(s: &str) -> String {
    escaped(s.chars())
}

/// The characters with every control character escaped ([`one_line`]): an echoed value
/// never breaks its message over lines.
fn escaped(chars: impl Iterator<Item = char>) -> String {
    let mut out = String::new();
    for c in chars {
        if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// A value that an error holds as text: a number ([`exact`]) if it reads as one (the
/// options' values are formatted by their callers, `1e300.to_string()` is 301 digits),
/// else the text, [`echo`]ed.
///
/// ```
/// assert_eq!(wobble_fmt::value(&1e300.to_string()), "1e300");
/// assert_eq!(wobble_fmt::value(&1.0000001e9.to_string()), "1.0000001e9");
/// assert_eq!(wobble_fmt::value("dopri7"), "dopri7");
/// ```
pub fn value(s: &str) -> String {
    match s.trim().parse::<f64>() {
        Ok(x) if !s.trim().is_empty() => exact(x).to_string(),
        _ => echo(s),
    }
}

/// How many characters of a user's value a message echoes ([`truncate`]).
pub const ECHO_CHARS: usize = 60;

/// [`truncate`] at [`ECHO_CHARS`].
pub fn echo(s: &str) -> String {
    truncate(s, ECHO_CHARS)
}

/// A path a user gave, as a message echoes it: control characters escaped and, above
/// 2 × [`ECHO_CHARS`] characters, its first [`ECHO_CHARS`]/2 and last [`ECHO_CHARS`]
/// characters around an ellipsis (the end of a path names the file, its start the place).
///
/// ```
/// assert_eq!(wobble_fmt::echo_path("out/a\nb"), "out/a\\nb");
/// let long = format!("/tmp/{}/fig", "x".repeat(300));
/// let shown = wobble_fmt::echo_path(&long);
/// assert!(shown.starts_with("/tmp/xxx") && shown.ends_with("xxx/fig (309 characters)"));
/// assert_eq!(shown.chars().count(), 30 + 1 + 60 + " (309 characters)".len());
/// ```
pub fn echo_path(s: &str) -> String {
    let n = s.chars().count();
    if n <= 2 * ECHO_CHARS {
        return escaped(s.chars());
    }
    let head = escaped(s.chars().take(ECHO_CHARS / 2));
    let tail = escaped(s.chars().skip(n - ECHO_CHARS));
    format!("{head}…{tail} ({n} characters)")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every value that the shortest round trip writes in at most seven digits is printed
    /// with those digits, in the form its size calls for.
    #[test]
    fn forms() {
        let cases = [
            (1.0, "1"),
            (-2.5, "-2.5"),
            (50.0, "50"),
            (100.0, "100"),
            (1e-4, "0.0001"),
            (9.99e-5, "9.99e-5"),
            (1234567.0, "1234567"),
            (1e7, "1e7"),
            (-1e-320, "-1e-320"),
            (1.7e308, "1.7e308"),
            (f64::MAX, "1.797693e308"),
            (0.1 + 0.2, "0.3"),
            (1.2857763143, "1.285776"),
            (-0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
            // rounding carries into a new leading digit
            (9.9999999, "10"),
            (9_999_999.6, "1e7"),
        ];
        for (x, want) in cases {
            assert_eq!(num(x).to_string(), want, "{x:e}");
        }
    }

    /// A printed value reads back within the seven digits' rounding (relative 5e-7).
    #[test]
    fn reads_back() {
        let mut x = 1.2345678901234e-300_f64;
        while x < 1e300 {
            for v in [x, -x, x * 0.987654321] {
                let back: f64 = num(v).to_string().parse().unwrap();
                assert!(((back - v) / v).abs() <= 5e-7, "{v:e} -> {back:e}");
            }
            x *= 37.0;
        }
    }

    #[test]
    fn padding_and_fixed() {
        assert_eq!(format!("{:>6}", num(1.5)), "   1.5");
        assert_eq!(fixed(0.0, 3), "0.000");
        assert_eq!(fixed(-2.0, 2), "-2.00");
        assert_eq!(fixed(1e-320, 6), "1e-320");
        assert_eq!(fixed(f64::INFINITY, 6), "inf");
        assert_eq!(fixed(-1.23456789e12, 6), "-1.234568e12");
    }
}
