//! Random option values on every command (issue 26): for every analysis whose options are
//! declared (`wobble::options::all_json()`, not a list written here) and every option it
//! offers on the command line, values drawn at random outside the declared range, not
//! finite, not a number, or not among the choices, added to a small working instance of
//! the command (the capability matrix's, cli_capabilities.rs): the binary exits 2 with
//! exactly one line on stderr that names the option — never a panic (101), a hang, a
//! partial output, or clap's several-line usage text.
//!
//! Expected values: the declarations' kinds and ranges (min, max, choices, max_points) as
//! the library states them; exit code 2 is the CLI's documented refusal.

use crate::cli_capabilities::instance;
use crate::common::wobble;
use serde_json::Value;
use wobble::capability::{Analysis, Variant};
use wobble::ModelKind;

/// The project's seeded generator (rand_chacha, as the noise ensembles use): the same
/// values every run.
struct Rng(rand_chacha::ChaCha8Rng);
impl Rng {
    fn new(seed: u64) -> Self {
        use rand::SeedableRng;
        Rng(rand_chacha::ChaCha8Rng::seed_from_u64(seed))
    }
    fn next(&mut self) -> u64 {
        rand::RngCore::next_u64(&mut self.0)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        rand::Rng::gen::<f64>(&mut self.0)
    }
    fn pick<'a>(&mut self, from: &[&'a str]) -> &'a str {
        from[(self.next() % from.len() as u64) as usize]
    }
}

/// Values option `d` (its declaration as JSON) must refuse: random ones past each finite
/// end (by a random factor up to 10⁶), and random non-numbers.
fn refused_values(d: &Value, rng: &mut Rng) -> Vec<String> {
    let garbage = [
        "abc", "1e", "--", "0x10", "½", "1,5", "NaN", "-inf", "1e400",
    ];
    let mut v = Vec::new();
    let min = d["min"].as_f64();
    let max = d["max"].as_f64();
    match d["type"].as_str().unwrap() {
        "float" => {
            let mut span = |x: f64| x.abs().max(1.0) * (1.0 + 1e6 * rng.unit());
            if let Some(lo) = min {
                v.push(format!("{}", lo - span(lo)));
            }
            if let Some(hi) = max {
                v.push(format!("{}", hi + span(hi)));
            }
            v.push(rng.pick(&garbage).to_string());
            v.push(rng.pick(&["nan", "inf", "NaN", "-inf"]).to_string());
        }
        "int" => {
            let (lo, hi) = (d["min"].as_u64().unwrap(), d["max"].as_u64().unwrap());
            if lo > 0 {
                v.push((rng.next() % lo).to_string());
            }
            if hi < u64::MAX / 2 {
                v.push((hi + 1 + rng.next() % hi.max(1)).to_string());
            }
            v.push(format!("-{}", 1 + rng.next() % 100));
            v.push(format!("{}.5", rng.next() % 100));
            v.push(rng.pick(&garbage).to_string());
        }
        "str" if d.get("choices").is_some() => {
            v.push(format!("bogus{}", rng.next() % 1000));
            v.push(rng.pick(&garbage).to_string());
        }
        "str" => {
            // a range MIN:MAX:POINTS
            let mp = d["max_points"].as_u64().unwrap();
            v.push(format!("2:1:{}", 2 + rng.next() % 10));
            v.push(format!("1:2:{}", mp + 1 + rng.next() % 100));
            v.push("1:2:1".into());
            v.push(format!("1:{}", rng.pick(&garbage)));
            if let Some(hi) = max {
                v.push(format!("1:{}:3", hi * (2.0 + rng.unit())));
            }
        }
        other => panic!("{}: type {other}", d["key"]),
    }
    v
}

/// `args` without `--flag VALUE` (so that the value tried is the only one given).
fn without(args: &[String], flag: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut skip = false;
    for a in args {
        if skip {
            skip = false;
            continue;
        }
        if a == flag {
            skip = true;
            continue;
        }
        out.push(a.clone());
    }
    out
}

#[test]
fn random_bad_option_values_on_every_command_are_one_line_refusals() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let all = wobble::options::all_json();
    let mut rng = Rng::new(20261223);
    let (mut tried, mut analyses) = (0, 0);
    for (name, decls) in all.as_object().unwrap() {
        // a set is its analysis's (`simulate`) or a second set of it (`simulate.trajectory`)
        let analysis = name.split('.').next().and_then(Analysis::named);
        let analysis = analysis.unwrap_or_else(|| panic!("{name}: no analysis"));
        // the delayed skater runs every analysis that has declared options
        let base = instance(analysis, Variant::undamped(ModelKind::DelayedPd), &out);
        analyses += 1;
        for d in decls.as_array().unwrap() {
            if d["omitted"].get("cli").is_some() || d["type"] == "bool" {
                continue;
            }
            let key = d["key"].as_str().unwrap();
            let flag = format!("--{}", key.replace('_', "-"));
            for value in refused_values(d, &mut rng) {
                let mut args = without(&base, &flag);
                // an option that needs a switch (settle_threshold: until_settled) gets it,
                // so that the value itself is what is refused
                if let Some(needs) = d["requires"].as_str() {
                    args.push(format!("--{}", needs.replace('_', "-")));
                }
                args.push(format!("{flag}={value}"));
                let argv: Vec<&str> = args.iter().map(String::as_str).collect();
                let (code, stdout, err) = wobble(&argv);
                let shown = format!("wobble {}: exit {code}\n{err}", args.join(" "));
                assert_eq!(code, 2, "{shown}\nstdout: {stdout}");
                assert_eq!(err.trim_end().lines().count(), 1, "{shown}");
                assert!(err.starts_with("error: "), "{shown}");
                assert!(
                    err.contains(key) || err.contains(&flag),
                    "the message names the option: {shown}"
                );
                assert!(!out.exists(), "nothing written: {shown}");
                tried += 1;
            }
        }
    }
    assert!(analyses >= 9, "{analyses} analyses with declared options");
    assert!(tried >= 150, "{tried} values tried");
}
