//! A terms law from the command line and a parameter file (issue 27): `--term
//! GAIN,SIGNAL,DELAY` repeated and `terms = [...]` under `[controller]`, in stability and
//! simulate. Terms that are the PD law with one delay give today's numbers bit for bit
//! (stability: the PD law's own report; simulate: the same products in the same order, the
//! one-delay solver); a law that is not the PD law against the library's `stability_with`;
//! bad terms refused in one line naming the field, exit 2.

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
    assert!(err.contains("controller.terms = \"3 terms\": a terms law in a parameter file is taken by `wobble stability` and `wobble simulate`"), "{err}");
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
