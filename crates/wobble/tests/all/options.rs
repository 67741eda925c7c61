//! The option declarations (`wobble::options`): every default lies in its own declared
//! range and survives the text round trip every face uses, the checks name the option and
//! what is allowed, and an analysis's `validate` refuses exactly what its declarations
//! refuse.
//!
//! Expected values: the option structs' own `Default`s (the declarations read them, so
//! this checks the reading, not a second copy of the numbers) and the ranges documented
//! on the structs' fields.

use wobble::basin::{Perturbation, PushOptions};
use wobble::options::{
    apply, apply_given, check_all, declaration, to_json, Decl, Declared, Face, Kind, Value,
};
use wobble::simulate::SimOptions;

fn defaults_are_valid_and_round_trip<T: Declared>() {
    let o = T::default();
    check_all(&o).unwrap_or_else(|e| panic!("{}: default refused: {e}", T::ANALYSIS));
    let mut keys = std::collections::HashSet::new();
    for d in T::declarations() {
        assert!(
            keys.insert(d.key),
            "{}: key {} declared twice",
            T::ANALYSIS,
            d.key
        );
        assert!(
            !d.doc.is_empty() && !d.doc.ends_with('.'),
            "{}: doc of {}",
            T::ANALYSIS,
            d.key
        );
        let v = d.default_value();
        // the text a face prints (CLI --help, /api/meta) parses back to the same value
        if v != Value::Unset && d.kind != Kind::Flag {
            assert_eq!(
                d.parse(&v.to_string()).unwrap(),
                v,
                "{}.{}",
                T::ANALYSIS,
                d.key
            );
        }
        // setting the default changes nothing
        let mut o2 = T::default();
        (d.set)(&mut o2, &v);
        assert_eq!((d.get)(&o2), v, "{}.{}", T::ANALYSIS, d.key);
        if let Some(flag) = d.requires {
            let f = declaration::<T>(flag).expect("a required flag is declared");
            assert_eq!(
                f.kind,
                Kind::Flag,
                "{}.{} requires a flag",
                T::ANALYSIS,
                d.key
            );
        }
    }
}

/// Runs `$f::<T>()` for every declared option struct, and checks that these are all the
/// analyses `wobble::options::all_json()` (what the faces read) lists.
macro_rules! for_every_declared {
    ($f:ident) => {{
        let names = [
            $f::<PushOptions>(),
            $f::<SimOptions>(),
            $f::<wobble::simulate::TrajectoryOptions>(),
            $f::<wobble::noise::EnsembleOptions>(),
            $f::<wobble::amplitude::SteadyOptions>(),
            $f::<wobble::amplitude::SweepPoints>(),
            $f::<wobble::orbits::ContinuationOptions>(),
            $f::<wobble::orbits::HopfOptions>(),
            $f::<wobble::sweep::ChartSettings>(),
            $f::<wobble::nonlinear::PortraitOptions>(),
            $f::<wobble::design::DesignSettings>(),
        ];
        let listed = wobble::options::all_json();
        let listed = listed.as_object().unwrap();
        assert_eq!(
            names.len(),
            listed.len(),
            "every declared analysis is tried"
        );
        for n in names {
            assert!(listed.contains_key(n), "{n}");
        }
    }};
}

fn defaults_checked<T: Declared>() -> &'static str {
    defaults_are_valid_and_round_trip::<T>();
    T::SET
}

#[test]
fn every_declared_default_is_valid_and_round_trips() {
    for_every_declared!(defaults_checked);
}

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
}

/// A value inside the declared range of `d`, drawn at random (log-uniform over a wide
/// range when an end is open-ended), or `None` for a flag.
fn inside<T: Declared>(d: &Decl<T>, rng: &mut Rng) -> Value {
    match d.kind {
        Kind::Real { min, max, .. } => {
            let (lo, hi) = (min.max(-1e6), max.min(1e6));
            let u = rng.unit().clamp(1e-9, 1.0 - 1e-9);
            Value::Real(lo + u * (hi - lo))
        }
        Kind::Count { min, max } => {
            let hi = max.min(min.saturating_add(1000));
            Value::Count(min + rng.next() % (hi - min + 1))
        }
        Kind::Choice(names) => Value::Choice(names[(rng.next() % names.len() as u64) as usize]),
        Kind::Flag => Value::Flag(rng.next().is_multiple_of(2)),
        Kind::Range { lo, hi, max_points } => {
            let (lo, hi) = (lo.max(-1e3), hi.min(1e3));
            let a = lo + rng.unit() * (hi - lo) * 0.5;
            let b = a + (hi - a) * (0.01 + 0.99 * rng.unit());
            let points = 2 + rng.next() % (max_points - 1).min(100);
            Value::Range {
                min: a,
                max: b,
                points,
            }
        }
    }
}

/// Random values of every option of `T`: inside its declared range each is accepted by
/// `check`, set by `apply`, read back by `get` and survives the text round trip; past an
/// end (by a random factor) or not finite it is refused by `parse` and `check` with one
/// line that names the analysis, the key and what is allowed.
fn random_values<T: Declared>() -> &'static str {
    let mut rng = Rng::new(0x5eed ^ T::ANALYSIS.len() as u64);
    for d in T::declarations() {
        for _ in 0..25 {
            let v = inside(d, &mut rng);
            d.check(&v)
                .unwrap_or_else(|e| panic!("{}.{}: {v} inside: {e}", T::ANALYSIS, d.key));
            let mut o = T::default();
            apply(&mut o, d.key, &v).unwrap();
            assert_eq!((d.get)(&o), v, "{}.{}", T::ANALYSIS, d.key);
            if d.kind != Kind::Flag {
                let back = d.parse(&v.to_string()).unwrap();
                assert_eq!(back.to_string(), v.to_string(), "{}.{}", T::ANALYSIS, d.key);
            }
            let outside: Vec<String> = match d.kind {
                Kind::Real { min, max, .. } => {
                    let f = 1.0 + 1e3 * rng.unit();
                    let mut o = vec!["nan".to_string(), "inf".into(), "x".into()];
                    if min.is_finite() {
                        o.push((min - min.abs().max(1.0) * f).to_string());
                    }
                    if max.is_finite() {
                        o.push((max + max.abs().max(1.0) * f).to_string());
                    }
                    o
                }
                Kind::Count { min, max } => {
                    let mut o = vec!["-1".to_string(), "2.5".into()];
                    if min > 0 {
                        o.push((rng.next() % min).to_string());
                    }
                    if max < u64::MAX {
                        o.push(max.saturating_add(1 + rng.next() % 1000).to_string());
                    }
                    o
                }
                Kind::Choice(_) => vec![format!("no-such-{}", rng.next() % 100)],
                Kind::Flag => vec!["maybe".into()],
                Kind::Range { .. } => vec!["2:1:5".into(), "1:2:1".into(), "1:2".into()],
            };
            for text in outside {
                let e = d
                    .parse(&text)
                    .expect_err(&format!("{}.{} = {text}", T::ANALYSIS, d.key));
                let m = e.to_string();
                assert_eq!(m.lines().count(), 1, "{m}");
                assert!(
                    m.starts_with(&format!("{}: {} = ", T::ANALYSIS, d.key)),
                    "{m}"
                );
                assert_eq!(e.allowed, d.allowed(), "{m}");
            }
        }
    }
    T::SET
}

#[test]
fn random_option_values_are_taken_inside_the_range_and_refused_outside() {
    for_every_declared!(random_values);
}

/// The declarations read the structs' defaults (PushOptions' and SimOptions' field docs).
#[test]
fn declared_defaults_are_the_structs_defaults() {
    let get = |key: &str| declaration::<PushOptions>(key).unwrap().default_value();
    assert_eq!(get("horizon"), Value::Real(20.0));
    assert_eq!(get("coarse"), Value::Count(4));
    assert_eq!(get("refine"), Value::Count(8));
    assert_eq!(get("rtol"), Value::Real(1e-5));
    assert_eq!(get("atol"), Value::Real(1e-9));
    assert_eq!(get("method"), Value::Choice("dopri5"));
    assert_eq!(get("capture"), Value::Real(0.1));
    assert_eq!(get("solution"), Value::Choice("hale"));
    assert_eq!(get("max_push"), Value::Unset);
    assert_eq!(get("exhaustive"), Value::Flag(false));
    let sim = |key: &str| declaration::<SimOptions>(key).unwrap().default_value();
    assert_eq!(sim("method"), Value::Choice("auto"));
    assert_eq!(sim("t_end"), Value::Real(20.0));
    assert_eq!(sim("stop_at_fall"), Value::Flag(true));
    assert_eq!(sim("until_settled"), Value::Flag(false));
}

#[test]
fn parse_and_check_refuse_with_the_field_and_the_range() {
    let h: &Decl<PushOptions> = declaration("horizon").unwrap();
    for bad in ["0", "-1", "1e6", "nan", "inf", "x"] {
        let e = h.parse(bad).unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("basin: horizon = "), "{msg}");
        assert!(msg.contains("0 < horizon ≤ 100000 s"), "{msg}");
    }
    assert_eq!(h.parse(" 7.5 ").unwrap(), Value::Real(7.5));
    let m: &Decl<PushOptions> = declaration("method").unwrap();
    assert!(m
        .parse("euler")
        .unwrap_err()
        .to_string()
        .contains("one of dopri5, dop853"));
    let c: &Decl<PushOptions> = declaration("coarse").unwrap();
    assert!(c.parse("0").is_err() && c.parse("1.5").is_err() && c.parse("-2").is_err());
    // an option that may be unset takes `auto`
    let cap: &Decl<PushOptions> = declaration("max_push").unwrap();
    assert_eq!(cap.parse("auto").unwrap(), Value::Unset);
    assert!(cap
        .allowed()
        .contains("or unset (2 rad/s for sigma, 1 rad for phi)"));
}

#[test]
fn validate_refuses_what_the_declarations_refuse() {
    // the same option out of range through the struct's setter and through the face path
    for (o, field) in [
        (PushOptions::default().horizon(0.0), "horizon"),
        (PushOptions::default().horizon(f64::NAN), "horizon"),
        (PushOptions::default().coarse(0), "coarse"),
        (PushOptions::default().refine(61), "refine"),
        (PushOptions::default().rtol(1.0), "rtol"),
        (PushOptions::default().atol(-1e-9), "atol"),
        (PushOptions::default().capture(0.5), "capture"),
        (PushOptions::default().max_push(Some(-1.0)), "max_push"),
    ] {
        let e = o.validate().unwrap_err();
        assert!(
            matches!(&e, wobble::basin::BasinError::InvalidOption { field: f, .. } if *f == field),
            "{field}: {e}"
        );
        let d: &Decl<PushOptions> = declaration(field).unwrap();
        assert!(d.check(&(d.get)(&o)).is_err(), "{field}");
    }
    // the rule between options stays the analysis's own: a tilt push below π/2
    let o = PushOptions::default()
        .perturbation(Perturbation::Phi)
        .max_push(Some(2.0));
    assert!(o.validate().unwrap_err().to_string().contains("π/2"));
}

#[test]
fn apply_given_checks_keys_order_and_required_flags() {
    let mut o = PushOptions::default();
    apply(&mut o, "refine", &Value::Count(3)).unwrap();
    assert_eq!(o.refine, 3);
    let e = apply(&mut o, "horizonn", &Value::Real(1.0)).unwrap_err();
    assert!(e.to_string().contains("not an option of basin") && e.to_string().contains("horizon"));
    let e = apply_given(
        &mut PushOptions::default(),
        &[("rtol", Value::Real(1e-6)), ("rtol", Value::Real(1e-7))],
    )
    .unwrap_err();
    assert!(e.to_string().contains("given twice"), "{e}");
    // the flag's negation in the declaration: exhaustive = !warm_start
    let mut o = PushOptions::default();
    apply_given(&mut o, &[("exhaustive", Value::Flag(true))]).unwrap();
    assert!(!o.warm_start);
    // a settling window only with until_settled, whatever the order given
    let mut s = SimOptions::default();
    let e = apply_given(&mut s, &[("settle_window", Value::Real(3.0))]).unwrap_err();
    assert!(e.to_string().contains("only with until_settled on"), "{e}");
    let mut s = SimOptions::default();
    apply_given(
        &mut s,
        &[
            ("settle_window", Value::Real(3.0)),
            ("until_settled", Value::Flag(true)),
        ],
    )
    .unwrap();
    assert_eq!(s.settle.unwrap().window, 3.0);
}

#[test]
fn omissions_are_stated_and_json_lists_them() {
    let h: &Decl<PushOptions> = declaration("history").unwrap();
    assert!(!h.offered_on(Face::Cli) && !h.offered_on(Face::Python));
    assert!(h
        .omitted_on(Face::Python)
        .unwrap()
        .contains("straight running"));
    // the explorer draws no basin maps: every basin option says so
    for d in PushOptions::declarations() {
        assert!(d.omitted_on(Face::Explorer).is_some(), "{}", d.key);
    }
    let j = to_json(&PushOptions::default());
    assert_eq!(j["horizon"], 20.0);
    assert_eq!(j["max_push"], serde_json::Value::Null);
    let all = wobble::options::all_json();
    let basin = all["basin"].as_array().unwrap();
    assert_eq!(basin.len(), PushOptions::declarations().len());
    assert!(basin.iter().all(|d| d["omitted"]["explorer"].is_string()));
}
