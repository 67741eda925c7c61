//! A terms law from the command line and a parameter file (issue 27): `--term
//! GAIN,SIGNAL,DELAY` repeated and `terms = [...]` under `[controller]`, in stability,
//! simulate, basin and ensemble (`wobble::capability::user_law_entries`). Terms that are
//! the PD law with one delay give today's numbers bit for bit (stability: the PD law's own
//! report; simulate: the same products in the same order, the one-delay solver; basin and
//! ensemble: the library's claims of `tests/all/user_law_surveys.rs`); a law that is not
//! the PD law against the library's `stability_with`, and a map and an ensemble with a law
//! against the library's own with that law; the figure's title names the law run; bad
//! terms refused in one line naming the field, exit 2.

use std::process::Command;

fn wobble(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .output()
        .unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = wobble(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Every number of a JSON document, in order (text and flags left out).
fn numbers(v: &serde_json::Value, out: &mut Vec<f64>) {
    match v {
        serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
        serde_json::Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        serde_json::Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

const PD: [&str; 4] = ["--term", "50,phi,0.294", "--term", "20,sigma,0.294"];

/// Table E.1's law as terms: stability's JSON has every number of `--case E.1`'s, bit for
/// bit (rightmost roots, count, critical values, delay margins), and a note naming the
/// law; simulate's JSON summary is the built-in run's, bit for bit.
#[test]
fn pd_terms_are_todays_numbers_bit_for_bit() {
    let a = json(&["stability", "--case", "E.1", "--json"]);
    let mut args = vec!["stability", "--case", "E.1", "--json"];
    args.extend(PD);
    let b = json(&args);
    let (mut na, mut nb) = (Vec::new(), Vec::new());
    numbers(&a["rightmost_roots"], &mut na);
    numbers(&b["rightmost_roots"], &mut nb);
    numbers(&a["critical"], &mut na);
    numbers(&b["critical"], &mut nb);
    numbers(&a["delay_margins"], &mut na);
    numbers(&b["delay_margins"], &mut nb);
    assert!(na.len() > 10);
    assert_eq!(na, nb);
    assert_eq!(a["unstable_root_count"], b["unstable_root_count"]);
    assert_eq!(a["verdict"], b["verdict"]);
    assert!(b["notes"][0]
        .as_str()
        .unwrap()
        .contains("the PD law (3.4.1) with P = 50 N m/rad"));
    let a = json(&["simulate", "--case", "E.1", "--t-end", "5", "--json"]);
    let mut args = vec!["simulate", "--case", "E.1", "--t-end", "5", "--json"];
    args.extend(PD);
    let b = json(&args);
    let (mut na, mut nb) = (Vec::new(), Vec::new());
    numbers(&a, &mut na);
    numbers(&b, &mut nb);
    assert!(na.len() > 5);
    assert_eq!(na, nb);
}

/// A parameter file's `terms` are `--term`'s: a law of three terms (not the PD law) gives
/// the library's `stability_with` roots and count bit for bit from both.
#[test]
fn file_terms_equal_flag_terms_and_the_library() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("law.toml");
    std::fs::write(
        &file,
        "V = 2.0\n[controller]\nterms = [\n  { gain = 50, signal = \"phi\", delay = 0.1 },\n  \
         { gain = 20.0, signal = \"sigma\", delay = 0.294 },\n  { gain = 5, signal = \"phi\", \
         delay = 0.6 },\n]\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let a = json(&["stability", "--case", "E.1", "--params", f, "--json"]);
    let b = json(&[
        "stability",
        "--case",
        "E.1",
        "--set",
        "V=2.0",
        "--term",
        "50,phi,0.1",
        "--term",
        "20,sigma,0.294",
        "--term",
        "5,phi,0.6",
        "--json",
    ]);
    assert_eq!(a["rightmost_roots"], b["rightmost_roots"]);
    let mut p = wobble::cases::get("E.1").unwrap().params;
    p.V = 2.0;
    use wobble::controller::{Signal, Term, TermsLaw};
    let t = |gain, signal, delay| Term {
        gain,
        signal,
        delay,
    };
    let law = TermsLaw::from_torque_gains(
        &[
            t(50.0, Signal::Phi, 0.1),
            t(20.0, Signal::Sigma, 0.294),
            t(5.0, Signal::Phi, 0.6),
        ],
        p.s_t,
    )
    .unwrap();
    let s = wobble::linear::law::stability_with(&p, &law).unwrap();
    // the JSON's shortest round-trip digits read back by serde_json, whose default float
    // parser is within an ulp (not correctly rounded): 2 ulps of the library's root
    let (re, want) = (
        a["rightmost_roots"][0]["re"].as_f64().unwrap(),
        s.rightmost_roots[0].re,
    );
    assert!(
        (re - want).abs() <= 2.0 * f64::EPSILON * want.abs(),
        "{re} vs {want}"
    );
    assert_eq!(
        a["unstable_root_count"].as_u64(),
        s.unstable_root_count.map(|n| n as u64)
    );
    // a command that takes no user law refuses the file's terms in one line
    let out = wobble(&[
        "chart",
        "--params",
        f,
        "--x",
        "P:0:100:3",
        "--y",
        "D:0:40:3",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("controller.terms = \"3 terms\": a terms law in a parameter file is taken by `wobble stability`, `wobble simulate`, `wobble basin`, `wobble ensemble` (as their --term)"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// Bad terms are refused in one line naming the field, exit 2.
#[test]
fn bad_terms_are_refused_in_one_line() {
    let too_many: Vec<String> = (0..33).map(|_| "1,phi,0.1".to_string()).collect();
    let mut many = vec!["stability".to_string()];
    for t in &too_many {
        many.push("--term".into());
        many.push(t.clone());
    }
    let many: Vec<&str> = many.iter().map(String::as_str).collect();
    let cases: [(&[&str], &str); 7] = [
        (
            &["stability", "--term", "50,psi,0.1"],
            "controller term 0 signal = \"psi\"",
        ),
        (
            &[
                "stability",
                "--term",
                "50,phi,0.1",
                "--term",
                "20,sigma,-0.2",
            ],
            "controller term 1 delay = -0.2",
        ),
        (
            &["simulate", "--term", "50,phi,inf"],
            "controller term 0 delay = inf",
        ),
        (
            &["stability", "--term", "50,phi"],
            "controller term 0 = \"50,phi\"",
        ),
        (
            &["stability", "--term", "x,phi,0.1"],
            "controller term 0 gain = \"x\": a number",
        ),
        (&many, "controller = 33: at most 32 terms"),
        (
            &["stability", "--model", "pd", "--term", "50,phi,0.1"],
            "stability: model pd with a terms law: ",
        ),
    ];
    for (args, want) in cases {
        let out = wobble(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    std::fs::write(
        &file,
        "[controller]\nterms = [{ gain = 1, signal = \"phi\", lag = 0.1 }]\n",
    )
    .unwrap();
    let out = wobble(&["stability", "--params", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("controller.terms[0].lag"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// The rows of a CSV as maps column → text.
fn csv_rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

/// A CSV number: shortest round trip, empty for NaN.
fn csv_num(s: &str) -> f64 {
    if s.is_empty() {
        f64::NAN
    } else {
        s.parse().unwrap()
    }
}

/// `wobble basin --term …` is the library's map with that terms law
/// (`BasinOptions::with_law`): every cell's safe push, fall push and status exactly as
/// `basin_map` gives them (the CSV's shortest round-trip numbers read back). And the terms
/// that are E.1's PD law give the built-in map's brackets and statuses exactly (the
/// library's claim, `user_law_surveys.rs`: the same runs), through the command line.
#[test]
fn basin_with_terms_is_the_librarys_map_with_the_law() {
    use wobble::basin::{basin_map, BasinOptions};
    use wobble::controller::{Signal, Term, TermsLaw};
    use wobble::sweep::SweepAxis;
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, terms: &[&str]| {
        let out = dir.path().join(name);
        let mut args = vec![
            "basin",
            "--case",
            "E.1",
            "--x",
            "V:1.9:2.1:3",
            "--y",
            "h:0.8:0.9:2",
            "--horizon",
            "5",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(terms);
        let o = wobble(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        csv_rows(&std::fs::read_to_string(out.join("basin.csv")).unwrap())
    };
    let with_terms = run("terms", &PD);
    let built_in = run("pd", &[]);
    let p = wobble::cases::get("E.1").unwrap().params;
    let t = |gain, signal| Term {
        gain,
        signal,
        delay: 0.294,
    };
    let law = TermsLaw::from_torque_gains(&[t(50.0, Signal::Phi), t(20.0, Signal::Sigma)], p.s_t)
        .unwrap();
    let mut spec = BasinOptions::new(
        wobble::ModelKind::DelayedPd,
        p,
        SweepAxis::parse("V:1.9:2.1:3").unwrap(),
        SweepAxis::parse("h:0.8:0.9:2").unwrap(),
    )
    .unwrap();
    spec.push.horizon = 5.0;
    let spec = spec.with_law(std::sync::Arc::new(law)).unwrap();
    let map = basin_map(&spec, &|_, _| {}).unwrap();
    assert_eq!(with_terms.len(), 6);
    let mut bracketed = 0;
    for (row, pd) in with_terms.iter().zip(&built_in) {
        let (i, j): (usize, usize) = (row["i"].parse().unwrap(), row["j"].parse().unwrap());
        let c = map.cell(i, j);
        let (safe, fall) = (csv_num(&row["safe_push"]), csv_num(&row["fall_push"]));
        assert_eq!(safe.to_bits(), c.push.safe.to_bits(), "({i}, {j})");
        assert!(
            fall.to_bits() == c.push.fall.to_bits() || (fall.is_nan() && c.push.fall.is_nan()),
            "({i}, {j}): {fall} vs {}",
            c.push.fall
        );
        assert_eq!(row["status"], pd["status"], "({i}, {j})");
        assert_eq!(row["safe_push"], pd["safe_push"], "({i}, {j})");
        assert_eq!(row["fall_push"], pd["fall_push"], "({i}, {j})");
        bracketed += usize::from(row["status"] == "bracketed");
    }
    // the comparison is of searched pushes, not only of unstable cells
    assert!(bracketed >= 2, "{with_terms:?}");
}

/// `wobble ensemble --term …` is the library's ensemble with that law
/// (`EnsembleOptions::law`): the falls and the stationary variances exactly; with E.1's PD
/// law as terms the built-in ensemble's falls exactly and its variances to 1e-9 (the
/// library's claim: the drift's cancelling term is rounded in another order); no
/// linear-response prediction (derived for the parameters' PD law of (3.4.8)). A fall map
/// refuses a terms law in the library's one line.
#[test]
fn ensemble_with_terms_is_the_librarys_ensemble_with_the_law() {
    use wobble::controller::{Signal, Term, TermsLaw};
    use wobble::noise::{ensemble, Disturbance, EnsembleOptions};
    let base = [
        "ensemble", "--case", "E.1", "--noise", "0.05", "--runs", "8", "--t-end", "5", "--json",
    ];
    let mut args = base.to_vec();
    args.extend(PD);
    let a = json(&args);
    let b = json(&base);
    let p = wobble::cases::get("E.1").unwrap().params;
    let t = |gain, signal| Term {
        gain,
        signal,
        delay: 0.294,
    };
    let law = TermsLaw::from_torque_gains(&[t(50.0, Signal::Phi), t(20.0, Signal::Sigma)], p.s_t)
        .unwrap();
    let mut spec = EnsembleOptions::new(wobble::ModelKind::DelayedPd, p, Disturbance::white(0.05));
    spec.runs = 8;
    spec.t_end = 5.0;
    let shared: wobble::controller::SharedController = std::sync::Arc::new(law);
    spec.law = Some(shared.into());
    let e = ensemble(&spec).unwrap();
    assert_eq!(a["falls"].as_u64(), Some(e.falls as u64));
    let var = |v: &serde_json::Value, k: &str| v["stationary"][k].as_f64().unwrap();
    // the JSON's shortest round-trip digits read back by serde_json, whose default float
    // parser is within an ulp (not correctly rounded): 2 ulps of the library's value
    for (k, want) in [
        ("var_phi", e.stationary.var_phi.unwrap()),
        ("var_sigma", e.stationary.var_sigma.unwrap()),
    ] {
        let got = var(&a, k);
        assert!(
            (got - want).abs() <= 2.0 * f64::EPSILON * want.abs(),
            "{k}: {got} vs {want}"
        );
    }
    assert_eq!(a["falls"], b["falls"]);
    for k in ["var_phi", "var_sigma"] {
        let (x, y) = (var(&a, k), var(&b, k));
        assert!((x - y).abs() <= 1e-9 * y.abs(), "{k}: {x} vs {y}");
    }
    assert!(
        a["linear_prediction"].is_null(),
        "{}",
        a["linear_prediction"]
    );
    assert!(b["linear_prediction"].is_object());
    let mut args = vec![
        "ensemble",
        "--case",
        "E.1",
        "--noise",
        "0.05",
        "--runs",
        "2",
        "--t-end",
        "1",
        "--x",
        "V:1:2:2",
        "--y",
        "h:0.8:0.9:2",
        "--json",
    ];
    args.extend(PD);
    let out = wobble(&args);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let p = wobble::cases::get("E.1").unwrap().params;
    let want = wobble::capability::require_user_law(
        wobble::capability::Analysis::FallMap,
        wobble::ModelKind::DelayedPd,
        &p,
    )
    .unwrap_err()
    .to_string();
    assert_eq!(err.trim(), format!("error: {want}"));
}

/// A map with a terms law cannot vary what the law replaces: `--y tau:…` is refused in one
/// line naming the axis.
#[test]
fn basin_with_terms_refuses_an_axis_over_the_laws_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let mut args = vec![
        "basin",
        "--case",
        "E.1",
        "--x",
        "V:1.9:2.1:3",
        "--y",
        "tau:0.1:0.2:2",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(PD);
    let o = wobble(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("y = tau: a map with a user control law cannot vary P, D or tau"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// The figure of a run with a terms law says what was run — the case's parameters, the
/// model and the law M_c = … — not the case's caption, whose outcome belongs to the case's
/// own law; the text output's first line is the same title.
#[test]
fn simulate_with_terms_titles_the_law_it_ran() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let mut args = vec![
        "simulate",
        "--case",
        "E.1",
        "--t-end",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--term",
        "50,phi,0.1",
        "--term",
        "20,sigma,0.294",
    ];
    let o = wobble(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let want = "Case E.1 parameters, delayed-pd model, M_c = 50 φ(t − 0.1 s) + 20 σ(t − 0.294 s)";
    assert_eq!(text.lines().next(), Some(want), "{text}");
    let svg = std::fs::read_to_string(out.join("simulation.svg")).unwrap();
    assert!(svg.contains("50 φ(t − 0.1 s)"), "the law in the title");
    // the case's own title is "Case E.1: <caption>" (Resolved::title)
    assert!(
        !svg.contains("Case E.1:"),
        "the case's caption is not what was run"
    );
    // without terms, the case's own run keeps its caption
    args.truncate(7);
    let o = wobble(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(out.join("simulation.svg")).unwrap();
    assert!(svg.contains("Case E.1:"), "the case's title");
    assert!(!svg.contains("φ(t − 0.1 s)"));
}
