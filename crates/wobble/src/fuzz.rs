//! Robustness harnesses: arbitrary bytes through the input readers — the TOML parameter
//! file, `--set KEY=VALUE` values and sweep axes `KEY:MIN:MAX:POINTS`. Each is the body
//! of a cargo-fuzz target (`fuzz/`) and of the corpus replay test
//! (`tests/all/fuzz_corpus.rs`): whatever the input, the reader returns `Ok` or a typed
//! error with a message — it never panics and never loops (libFuzzer's `-timeout` bounds
//! each input) — and what it accepts is usable: parameters that validate are finite and
//! survive a round trip through [`Params::to_toml`]; an accepted axis has finite values
//! from `min` to `max`.

use crate::params::Params;
use crate::sweep::SweepAxis;
use crate::Groups;

/// Accepted, validated parameters are finite, their dimensionless groups computable, and
/// [`Params::to_toml`] reads back to the same parameters.
fn check_accepted(p: &Params) {
    for k in crate::params::KEYS {
        let v = p.get(k).expect("known key");
        assert!(v.is_finite(), "{k} = {v} validated");
    }
    let _ = Groups::new(p).entries();
    let text = p.to_toml();
    let mut back = Params::default();
    back.apply_toml(&text)
        .unwrap_or_else(|e| panic!("to_toml does not read back: {e}\n{text}"));
    assert_eq!(&back, p, "to_toml round trip\n{text}");
}

/// The fuzz target `params_toml`: `data` as a parameter file (`--params FILE`).
pub fn params_toml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return; // the CLI refuses a file that is not UTF-8 before parsing
    };
    let mut p = Params::default();
    match p.apply_toml(text) {
        Ok(_) => match p.validate() {
            Ok(()) => check_accepted(&p),
            Err(e) => assert!(!e.to_string().is_empty()),
        },
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// The fuzz target `set_values`: each line of `data` one `--set KEY=VALUE`, applied as
/// the CLI and the Python keywords do ([`Params::apply_overrides`]: in order, a parameter
/// named twice refused), then validated. A refusal is one line ([`crate::fmt::echo`]
/// escapes control characters).
pub fn set_values(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let lines: Vec<&str> = text.lines().collect();
    let mut p = Params::default();
    if let Err(e) = p.apply_overrides(&lines) {
        let msg = e.to_string();
        assert!(!msg.is_empty() && !msg.contains('\n'), "{msg:?}");
        return;
    }
    match p.validate() {
        Ok(()) => check_accepted(&p),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// The fuzz target `sweep_axis`: `data` as `--x KEY:MIN:MAX:POINTS`. An accepted axis
/// (at most 10⁷ points are walked) has finite values, `min` first and `max` last, none
/// outside `[min, max]`, and a finite step.
pub fn sweep_axis(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let a = match SweepAxis::parse(&text) {
        Ok(a) => a,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    assert!(a.min.is_finite() && a.max.is_finite() && a.min < a.max && a.points >= 1);
    assert!(
        a.step().is_finite() && a.step() >= 0.0,
        "{a:?}: step {}",
        a.step()
    );
    assert_eq!(a.value(0), a.min);
    let n = a.points.min(10_000_000);
    // the ends and a spread of interior indices (all of them for small axes)
    let stride = (n / 1000).max(1);
    for i in (0..n).step_by(stride).chain([n - 1]) {
        let v = a.value(i);
        assert!(
            v.is_finite() && v >= a.min && v <= a.max,
            "{a:?}: value({i}) = {v}"
        );
    }
    if a.points > 1 {
        assert_eq!(a.value(a.points - 1), a.max);
    }
}
