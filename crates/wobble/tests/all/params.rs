//! Parameters: defaults (Table 2.1), sources and precedence, validation, and one test per
//! class of invalid input.

use wobble::{cases, Groups, ModelKind, ParamError, Params, SpringLaw};

#[test]
fn defaults_are_table_2_1() {
    let p = Params::default();
    assert_eq!(
        (p.h, p.m, p.g, p.l, p.kappa_deg),
        (0.85, 75.0, 9.81, 0.3937, 63.0)
    );
    p.validate().unwrap();
}

/// θ_h = 4.23728 for Table 2.1, as printed after (2.2.24).
#[test]
fn theta_h_of_table_2_1() {
    let g = Groups::new(&Params::default());
    assert!((g.theta_h - 4.23728).abs() < 5e-6, "θ_h = {}", g.theta_h);
}

/// Each group against its defining formula, computed independently from the raw symbols.
#[test]
fn groups_follow_their_definitions() {
    let p = cases::get("E.1").unwrap().params;
    let g = Groups::new(&p);
    let tk = (63.0f64).to_radians().tan();
    let (h, m, grav, l): (f64, f64, f64, f64) = (0.85, 75.0, 9.81, 0.3937);
    let (s_t, a, v, pp, dd, tau) = (100.0, 0.05, 2.0, 50.0, 20.0, 0.294);
    let close = |x: f64, y: f64| assert!((x - y).abs() <= 1e-14 * y.abs().max(1.0), "{x} vs {y}");
    close(g.theta_h, h / l * tk);
    close(g.theta_a, a / l * tk);
    close(g.alpha_g, (grav / h).sqrt());
    close(g.alpha_st, (s_t / (m * h * h)).sqrt());
    close(g.alpha_V, v / h);
    close(g.zeta_g.unwrap(), m * grav * h / s_t);
    close(g.zeta_V.unwrap(), m * v * v / s_t);
    close(g.p.unwrap(), pp / s_t);
    close(g.d.unwrap(), dd / s_t);
    let stiff = s_t / (m * h * h) + (v / h) * (v / h) * h / l * tk;
    close(g.p_tilde.unwrap(), pp / s_t * stiff / (grav / h));
    close(g.d_tilde.unwrap(), dd / s_t * (v / h) * a / l * tk);
    close(
        g.r.unwrap(),
        stiff / (grav / h).sqrt() / ((v / h) * a / l * tk),
    );
    close(g.tau_tilde, tau * (grav / h).sqrt());
}

#[test]
fn undefined_groups_are_absent_not_nan() {
    let p = Params {
        s_t: 0.0,
        a: 0.0,
        ..Params::default()
    };
    let g = Groups::new(&p);
    assert!(g.p.is_none() && g.d.is_none() && g.p_tilde.is_none() && g.zeta_g.is_none());
    assert!(g.r.is_none(), "r needs α_V θ_a ≠ 0");
}

#[test]
fn toml_and_overrides_apply_in_order() {
    let mut p = cases::get("E.1").unwrap().params;
    p.apply_toml("V = 3.5\nP = 70\nspring = \"linear\"\n[initial]\nsigma = 0.2\npsi = \"pi/3\"\n")
        .unwrap();
    assert_eq!(
        (p.V, p.P, p.spring, p.initial.sigma),
        (3.5, 70.0, SpringLaw::Linear, 0.2)
    );
    assert!((p.initial.psi - std::f64::consts::FRAC_PI_3).abs() < 1e-15);
    p.apply_override("V=4").unwrap();
    p.apply_override("initial.phi=0.05").unwrap();
    p.apply_override("sigma=-0.1").unwrap();
    assert_eq!((p.V, p.initial.phi, p.initial.sigma), (4.0, 0.05, -0.1));
    assert_eq!(p.tau, 0.294, "untouched keys keep the case's value");
    p.validate().unwrap();
    // round trip through TOML
    let mut q = Params::default();
    q.apply_toml(&p.to_toml()).unwrap();
    assert_eq!(p, q);
}

#[test]
fn bad_input_nan_and_infinite() {
    for v in ["nan", "inf", "-inf"] {
        let mut p = Params::default();
        p.apply_override(&format!("V={v}")).unwrap();
        let e = p.validate().unwrap_err();
        assert!(
            matches!(e, ParamError::NotFinite { ref field, .. } if field == "V"),
            "{e}"
        );
        assert!(e.to_string().contains("finite"));
    }
}

#[test]
fn bad_input_negative_mass() {
    let mut p = Params::default();
    p.apply_override("m=-75").unwrap();
    let e = p.validate().unwrap_err().to_string();
    assert!(e.contains("m = -75") && e.contains("> 0"), "{e}");
}

#[test]
fn bad_input_kappa_90_degrees() {
    let mut p = Params::default();
    p.apply_override("kappa_deg=90").unwrap();
    let e = p.validate().unwrap_err().to_string();
    assert!(
        e.contains("kappa_deg = 90") && e.contains("0 < κ < 90"),
        "{e}"
    );
}

#[test]
fn bad_input_zero_length_and_impossible_geometry() {
    let mut p = Params::default();
    p.apply_override("l=0").unwrap();
    assert!(p.validate().unwrap_err().to_string().contains("l = 0"));
    let mut p = Params::default();
    p.apply_override("a=0.5").unwrap();
    let e = p.validate().unwrap_err().to_string();
    assert!(e.contains("between the trucks"), "{e}");
    let mut p = Params::default();
    p.apply_override("tau=-0.1").unwrap();
    assert!(p.validate().unwrap_err().to_string().contains("tau = -0.1"));
}

#[test]
fn bad_input_toml_syntax_error_names_the_line() {
    let mut p = Params::default();
    let e = p.apply_toml("h = 0.85\nm = = 75\n").unwrap_err();
    assert!(matches!(e, ParamError::Syntax { line: 2, .. }), "{e}");
    assert!(!e.to_string().contains('\n'), "one line: {e}");
}

#[test]
fn bad_input_unknown_key_suggests_the_nearest() {
    let mut p = Params::default();
    let e = p.apply_toml("h = 0.85\nkapa_deg = 60\n").unwrap_err();
    let s = e.to_string();
    assert!(
        s.contains("kapa_deg") && s.contains("kappa_deg") && s.contains("line 2"),
        "{s}"
    );
    let e = p
        .apply_toml("[initial]\nsgma = 0.1\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("initial.sigma") && e.contains("line 2"), "{e}");
    let e = p.apply_override("v=3").unwrap_err().to_string();
    assert!(e.contains("did you mean `V`"), "{e}");
}

#[test]
fn bad_input_wrong_type() {
    let mut p = Params::default();
    let e = p
        .apply_toml("h = 0.85\nV = \"fast\"\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("V: expected a number") && e.contains("line 2"),
        "{e}"
    );
    let e = p.apply_toml("m = true\n").unwrap_err().to_string();
    assert!(e.contains("m: expected a number, found boolean"), "{e}");
    let e = p.apply_override("P=abc").unwrap_err().to_string();
    assert!(e.contains("P: expected a number"), "{e}");
    assert!(matches!(
        p.apply_override("P"),
        Err(ParamError::BadOverride { .. })
    ));
}

#[test]
fn bad_input_unknown_case_lists_the_valid_ones() {
    let e = cases::get("F.1").unwrap_err().to_string();
    assert!(
        e.contains("F.1") && e.contains("A.1") && e.contains("E.4") && e.contains("table-3.2"),
        "{e}"
    );
    let e = ModelKind::parse("pid").unwrap_err().to_string();
    assert!(e.contains("delayed-pd"), "{e}");
}

/// Every preset validates, builds its model, and matches its table.
#[test]
fn every_case_is_valid_and_builds() {
    let all = cases::all();
    let names: Vec<_> = all.iter().map(|c| c.name).collect();
    for n in [
        "A.1",
        "A.2",
        "A.3",
        "A.4",
        "C.1",
        "C.2",
        "C.3",
        "C.4",
        "D.1",
        "D.2",
        "D.3",
        "D.4",
        "D.5",
        "E.1",
        "E.2",
        "E.3",
        "E.4",
        "table-3.2",
    ] {
        assert!(names.contains(&n), "missing case {n}");
    }
    for c in &all {
        c.params.validate().unwrap();
        c.model.build(&c.params).unwrap();
    }
    let e3 = cases::get("e.3").unwrap().params;
    assert_eq!(
        (e3.P, e3.D, e3.tau, e3.s_t, e3.a, e3.V),
        (600.0, 220.0, 0.294, 100.0, 0.05, 0.105)
    );
    let d2 = cases::get("D.2").unwrap().params;
    assert_eq!(
        (d2.P, d2.D, d2.s_t, d2.a, d2.V),
        (200.0, -300.0, 50.0, 0.1, 0.5)
    );
    let a4 = cases::get("A.4").unwrap().params;
    assert_eq!((a4.rho0(), a4.initial.sigma), (0.5, 0.0));
    assert!((a4.initial.psi - std::f64::consts::PI / 3.0).abs() < 1e-15);
}

/// Issue 12: every number is 0 or of a magnitude in [1e-12, 1e9] (h = 1e308 overflowed the
/// characteristic coefficients, V = 1e-320 gave NaN critical values); the error names the
/// field, the value in short notation and the range.
#[test]
fn magnitudes_the_analysis_cannot_represent_are_refused() {
    for (key, v) in [
        ("h", 1e308),
        ("D", 1e308),
        ("V", 1e-320),
        ("initial.sigma", 2e9),
    ] {
        let mut p = Params::default();
        p.set(key, v).unwrap();
        let e = p.validate().unwrap_err();
        assert!(
            matches!(e, ParamError::OutOfRange { ref field, .. } if field == key),
            "{key}: {e}"
        );
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("{key} = {}", wobble::fmt::num(v))),
            "{msg}"
        );
        assert!(msg.contains("1e-12") && msg.contains("1e9"), "{msg}");
    }
    // κ has its own range, 1e-12 ≤ κ < 90°
    let p = Params {
        kappa_deg: 1e-320,
        ..Params::default()
    };
    let e = p.validate().unwrap_err().to_string();
    assert!(
        e.starts_with("kappa_deg = 1e-320") && e.contains("κ ≥ 1e-12"),
        "{e}"
    );
    // the ends of the range and 0 (where allowed) are valid
    for (key, v) in [
        ("m", 1e9),
        ("g", 1e-12),
        ("a", 0.0),
        ("V", -1e9),
        ("P", 0.0),
    ] {
        let mut p = Params::default();
        p.set(key, v).unwrap();
        p.validate().unwrap_or_else(|e| panic!("{key} = {v}: {e}"));
    }
}

/// The thesis's symbols (from `PARAMETERS`) are keys, in `--set` and in TOML; a name that
/// is close to none is not given a far-fetched suggestion (`foo` suggested `initial.rho`,
/// `τ` suggested `h`).
#[test]
fn thesis_symbols_are_keys_and_suggestions_are_close() {
    let mut p = Params::default();
    p.apply_override("τ=0.3").unwrap();
    p.apply_override("κ=60").unwrap();
    p.apply_override("σ(0)=0.2").unwrap();
    p.apply_override("ψ=pi/2").unwrap();
    assert_eq!((p.tau, p.kappa_deg, p.initial.sigma), (0.3, 60.0, 0.2));
    assert!((p.initial.psi - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let mut q = Params::default();
    let set = q
        .apply_toml("\"τ\" = 0.25\n[initial]\n\"φ\" = 0.1\n")
        .unwrap();
    assert_eq!((q.tau, q.initial.phi), (0.25, 0.1));
    assert_eq!(
        set,
        ["initial.phi", "tau"],
        "the keys set, canonical (in the TOML table's order)"
    );
    let suggestion = |k: &str| match Params::default().apply_override(&format!("{k}=1")) {
        Err(ParamError::UnknownKey { suggestion, .. }) => suggestion,
        other => panic!("{k}: {other:?}"),
    };
    assert_eq!(suggestion("foo"), None);
    assert_eq!(suggestion("θ"), None);
    assert_eq!(suggestion("x"), Some("initial.X".into()));
    assert_eq!(suggestion("tua"), Some("tau".into()));
    assert_eq!(suggestion("Vv"), Some("V".into()));
    assert_eq!(suggestion("sigam"), Some("initial.sigma".into()));
    assert_eq!(suggestion("kapa_deg"), Some("kappa_deg".into()));
}

/// A 100 MB value is not echoed whole: the message keeps 60 characters and the length.
#[test]
fn long_values_are_echoed_truncated() {
    let e = Params::default()
        .apply_toml(&format!("h = \"{}\"\n", "x".repeat(100_000)))
        .unwrap_err()
        .to_string();
    assert!(e.len() < 200 && e.contains("characters)"), "{}", e.len());
}

// --- issue 26 (Hardening II): silently accepted input and messages, in the library ---

/// One parameter under two names in one TOML file (`tau` and `"τ"`, `sigma` and `σ`
/// under [initial]) was resolved by the table's sorted key order; refused, both names
/// and lines in the file's order.
#[test]
fn a_parameter_twice_in_one_file_is_refused() {
    for (text, want) in [
        (
            "tau = 0.2\n\"τ\" = 0.3\n",
            "`tau` (line 1) and `τ` (line 2) both set tau: give it once",
        ),
        (
            "\"τ\" = 0.3\nV = 2\ntau = 0.2\n",
            "`τ` (line 1) and `tau` (line 3) both set tau: give it once",
        ),
        (
            "[initial]\nsigma = 0.2\n\"σ(0)\" = 0.3\n",
            "`sigma` (line 2) and `σ(0)` (line 3) both set initial.sigma: give it once",
        ),
    ] {
        let e = Params::default().apply_toml(text).unwrap_err();
        assert!(matches!(e, ParamError::Repeated { .. }), "{e:?}");
        assert_eq!(e.to_string(), want, "{text}");
    }
}

/// `--set`s are one source: a parameter given twice (under one name or two) is refused;
/// `check_distinct` is that rule for the Python keywords.
#[test]
fn a_parameter_twice_among_overrides_is_refused() {
    let mut p = Params::default();
    let e = p
        .apply_overrides(&["sigma=0.1", "V=3", "initial.sigma=0.2"])
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "`sigma` and `initial.sigma` both set initial.sigma: give it once"
    );
    assert_eq!(p, Params::default(), "nothing applied before the refusal");
    let e = p
        .apply_overrides(&["spring=linear", "spring=sinh"])
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "`spring` and `spring` both set spring: give it once"
    );
    let set = p
        .apply_overrides(&["τ=0.3", "sigma=0.2", "spring=linear"])
        .unwrap();
    assert_eq!(set, ["tau", "initial.sigma", "spring"]);
    assert_eq!((p.tau, p.initial.sigma), (0.3, 0.2));
    // an unknown key is the override's own error, not a repeat
    let e = p.apply_overrides(&["Vv=1", "Vv=2"]).unwrap_err();
    assert!(e.to_string().starts_with("unknown key `Vv`"), "{e}");
}

/// A quoted `"initial.sigma" = 0.3` at the top level (one TOML key with a dot) was
/// refused with "did you mean `initial.sigma`?", the name written; a plain initial
/// condition at the top level likewise. Both now say where the key belongs.
#[test]
fn an_initial_condition_in_the_wrong_place_says_where_it_belongs() {
    let e = Params::default()
        .apply_toml("V = 2\n\"initial.sigma\" = 0.3\n")
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "`initial.sigma` (line 2): a quoted key is one name, dot included, not the table \
         [initial]; write initial.sigma = … (unquoted) or sigma = … under [initial]"
    );
    let e = Params::default().apply_toml("\"σ\" = 0.3\n").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("`σ` (line 1): an initial condition belongs to the table [initial]"),
        "{e}"
    );
    // a quoted dotted key inside [initial] is no name either
    let e = Params::default()
        .apply_toml("[initial]\n\"initial.sigma\" = 0.3\n")
        .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("unknown key `initial.initial.sigma`"),
        "{e}"
    );
    // no suggestion repeats the key itself
    for k in wobble::params::Params::settable_keys() {
        assert_ne!(wobble::params::nearest_key(&k), Some(k.clone()), "{k}");
    }
}

/// β(0) with c_t = 0 was accepted and never read: the undamped board has no β state
/// (docs/damping.md). `validate` refuses it; with c_t > 0, a model without the β state
/// (rigid, self-balancing) refuses it in `check_params`.
#[test]
fn beta_is_refused_where_nothing_reads_it() {
    let mut p = Params::default();
    p.apply_override("beta=0.1").unwrap();
    let e = p.validate().unwrap_err().to_string();
    assert!(
        e.starts_with("initial.beta = 0.1: β(0) is a state only on damped trucks (c_t > 0)"),
        "{e}"
    );
    p.c_t = 0.5;
    p.validate().unwrap();
    wobble::ModelKind::DelayedPd.check_params(&p).unwrap();
    wobble::ModelKind::Pd.check_params(&p).unwrap();
    let e = wobble::ModelKind::Rigid
        .check_params(&p)
        .unwrap_err()
        .to_string();
    assert!(e.contains("the rigid model never reads it"), "{e}");
}

/// A refused value is printed with every digit: `V = 1.0000001e9` is outside
/// 1e-12..1e9, and its seven-digit rounding `1e9` read as allowed.
#[test]
fn a_refused_value_is_printed_with_its_digits() {
    let mut p = Params::default();
    p.apply_override("V=1.0000001e9").unwrap();
    let e = p.validate().unwrap_err().to_string();
    assert!(e.starts_with("V = 1.0000001e9: "), "{e}");
    p.V = 1e300;
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("V = 1e300: "));
}

/// A control character in an echoed value (`--set $'V=3\nP=4'`) split the message over
/// lines; every echo escapes them.
#[test]
fn an_echoed_value_stays_on_one_line() {
    let e = Params::default().apply_override("V=3\nP=4").unwrap_err();
    assert_eq!(e.to_string(), "V: expected a number, found `3\\nP=4`");
    let e = Params::default()
        .apply_toml("V = \"\\u001b[2J\\r\"\n")
        .unwrap_err()
        .to_string();
    assert!(!e.contains(['\n', '\r', '\u{1b}']), "{e:?}");
}
