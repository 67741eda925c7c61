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

#[test]
fn every_declared_default_is_valid_and_round_trips() {
    defaults_are_valid_and_round_trip::<PushOptions>();
    defaults_are_valid_and_round_trip::<SimOptions>();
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
