//! The capability matrix on the command line: every analysis × model variant (model, trucks
//! and controller form) of the library's one declaration (`wobble::capability`:
//! `Analysis::ALL` × `Variant::ALL`, not a list written here) that the command line can give
//! (`capability::offered`: a terms law as `--term` to the analyses that take one, never a
//! callable, a Python object) runs a small instance through the `wobble` binary and either
//! works (exit 0) or is refused with exactly the library's one line (exit 2) — what
//! `capability::support` says for that cell. docs/capabilities.md is the declaration's
//! table, and the declared options' faces agree with it.
//!
//! Expected values: the declaration's verdict per cell and `capability::require_variant`'s
//! message (the CLI must add nothing to it but `error: `).

use crate::common;

use std::path::Path;
use wobble::capability::{offered, require_variant, support, Analysis, ControllerForm, Variant};
use wobble::options::{Declared, Face};
use wobble::ModelKind;

/// A small instance of `analysis` for `variant`: its arguments (model and damping are
/// added by the caller). An analysis added to the declaration without one here fails the
/// test, so no cell of the matrix goes unrun.
pub(crate) fn instance(a: Analysis, v: Variant, out: &Path) -> Vec<String> {
    let out = out.to_str().unwrap();
    let controlled = matches!(v.model, ModelKind::Pd | ModelKind::DelayedPd);
    // a user law replaces P, D and tau: a map with one varies the board (h) instead of tau
    let user_law = v.controller.iter().any(ControllerForm::is_user_law);
    let s: &[&str] = match a {
        Analysis::Stability => &["stability", "--json"],
        Analysis::Simulate => &["simulate", "--t-end", "0.5", "--json"],
        // a chart over two keys the model uses
        Analysis::Chart if controlled => {
            &["chart", "--x", "P:0:100:3", "--y", "D:0:50:3", "--out", out]
        }
        Analysis::Chart => &[
            "chart",
            "--x",
            "V:1:5:3",
            "--y",
            "a:0.1:0.3:3",
            "--out",
            out,
        ],
        Analysis::Equilibria => &["equilibria", "--json"],
        Analysis::Portrait => &["portrait", "--resolution", "20", "--out", out],
        Analysis::Bifurcation => &[
            "bifurcation",
            "--vary",
            "V",
            "--from",
            "1",
            "--to",
            "2",
            "--out",
            out,
            "--json",
        ],
        Analysis::Orbits => &[
            "orbits",
            "--continue",
            "P",
            "--from",
            "45",
            "--to",
            "65",
            "--json",
        ],
        // 45–70 N m holds one Hopf point of E.4 for each law (gamma n = 2: 65.4 N m)
        Analysis::Hopf => &[
            "hopf", "--param", "P", "--from", "45", "--to", "70", "--json",
        ],
        Analysis::Basin if user_law => &[
            "basin",
            "--x",
            "V:1:2:2",
            "--y",
            "h:0.8:0.9:2",
            "--horizon",
            "2",
            "--out",
            out,
            "--quiet",
        ],
        Analysis::Basin => &[
            "basin",
            "--x",
            "V:1:2:2",
            "--y",
            "tau:0.1:0.2:2",
            "--horizon",
            "2",
            "--out",
            out,
            "--quiet",
        ],
        Analysis::Amplitude => &[
            "amplitude",
            "--vary",
            "D",
            "--from",
            "19",
            "--to",
            "21",
            "--points",
            "2",
            "--window",
            "1",
            "--min-time",
            "1",
            "--max-time",
            "2",
            "--out",
            out,
            "--quiet",
        ],
        Analysis::Design => &[
            "design",
            "--speeds",
            "1:2:2",
            "--grid",
            "5",
            "--area-grid",
            "10",
            "--json",
        ],
        Analysis::Ensemble => &[
            "ensemble", "--noise", "0.1", "--runs", "4", "--t-end", "1", "--json",
        ],
        Analysis::FallMap => &[
            "ensemble",
            "--noise",
            "0.1",
            "--runs",
            "2",
            "--t-end",
            "1",
            "--x",
            "V:1:2:2",
            "--y",
            "tau:0.1:0.2:2",
            "--out",
            out,
        ],
        other => panic!("no small instance of {other}: add one to cli_capabilities.rs"),
    };
    s.iter().map(|x| x.to_string()).collect()
}

/// The `--set` values that give a controller form on the command line: a small example of
/// each (E.4 has τ = 0.294 s; the basin and fall-map instances' τ axis starts at 0.1 s, so
/// the window's w = 0.1 s ≤ 2τ everywhere); none for a user law (an argument,
/// [`form_args`]). A form added to the declaration without one here fails the test.
pub(crate) fn form_sets(f: ControllerForm) -> &'static [&'static str] {
    match f {
        ControllerForm::SeparateDelays => &["tau_P=0.1"],
        ControllerForm::Gamma => &["kernel=gamma", "kernel_order=2"],
        ControllerForm::Window => &["kernel=window", "window=0.1"],
        ControllerForm::Limits => &["M_max=30"],
        ControllerForm::Terms => &[],
        other => panic!(
            "no --set example of {}: add one to cli_capabilities.rs",
            other.name()
        ),
    }
}

/// The arguments that give a user-law form at parameters `p`: a terms law as `--term`, the
/// parameters' own PD law written as terms (P φ(t − τ), D σ(t − τ), the gains in N m as
/// P, D), so that the cell runs what the parameters' law runs; none for the other forms.
pub(crate) fn form_args(f: ControllerForm, p: &wobble::Params) -> Vec<String> {
    match f {
        ControllerForm::Terms => vec![
            "--term".into(),
            format!("{},phi,{}", p.P, p.tau),
            "--term".into(),
            format!("{},sigma,{}", p.D, p.tau),
        ],
        _ => Vec::new(),
    }
}

/// The command line's arguments and the parameters for variant `v` of E.4: the model, c_t = 1
/// on damped trucks, each controller form's `--set` values or arguments.
pub(crate) fn variant_args(v: Variant) -> (Vec<String>, wobble::Params) {
    let mut args: Vec<String> = ["--case", "E.4", "--model", v.model.name()]
        .map(String::from)
        .to_vec();
    let mut p = wobble::cases::get("E.4").unwrap().params;
    let mut sets: Vec<&str> = Vec::new();
    if v.damped {
        sets.push("c_t=1");
    }
    for f in v.controller.iter() {
        sets.extend(form_sets(f));
    }
    for kv in sets {
        args.extend(["--set".to_string(), kv.to_string()]);
        p.apply_override(kv).unwrap();
    }
    p.validate().unwrap();
    for f in v.controller.iter() {
        args.extend(form_args(f, &p));
    }
    (args, p)
}

/// The variant the parameters `p` of `model` give, with the user-law forms of `v` (an
/// argument, not a parameter) added: `v` itself when the arguments give what it names.
fn variant_given(model: ModelKind, p: &wobble::Params, v: Variant) -> Variant {
    v.controller
        .iter()
        .filter(|f| f.is_user_law())
        .fold(Variant::of(model, p), Variant::with)
}

#[test]
fn every_analysis_and_variant_works_or_is_refused_in_the_librarys_words() {
    let dir = tempfile::tempdir().unwrap();
    let (mut cells, mut not_offered) = (0, 0);
    for a in Analysis::ALL {
        assert!(
            a.on(Face::Cli).is_ok(),
            "{a}: every analysis is on the command line"
        );
        for v in Variant::ALL {
            if offered(a, v, Face::Cli).is_err() {
                // a callable law (a Python object), or a user law given to an analysis that
                // takes none: no argument of the command line carries it there
                assert!(
                    v.controller.iter().any(|f| f.is_user_law()),
                    "{a} × {}",
                    v.label()
                );
                not_offered += 1;
                continue;
            }
            let out = dir.path().join(format!("{a}-{}", cells));
            let mut args = instance(a, v, &out);
            let (vargs, p) = variant_args(v);
            // the parameters and arguments give this variant: the declaration reads them back
            assert_eq!(variant_given(v.model, &p, v), v, "{}", v.label());
            args.extend(vargs);
            let argv: Vec<&str> = args.iter().map(String::as_str).collect();
            let (code, _, err) = common::wobble(&argv);
            match support(a, v) {
                Ok(()) => assert_eq!(code, 0, "{a} × {}: {err}", v.label()),
                Err(_) => {
                    let expected = require_variant(a, v).unwrap_err().to_string();
                    assert_eq!(code, 2, "{a} × {}: {err}", v.label());
                    let last = err.trim_end().lines().last().unwrap_or("");
                    assert_eq!(last, format!("error: {expected}"), "{a} × {}", v.label());
                }
            }
            cells += 1;
        }
    }
    assert_eq!(
        cells + not_offered,
        Analysis::ALL.len() * Variant::ALL.len()
    );
    // the count the closing note reports
    println!("capability matrix, cli face: {cells} cells run, {not_offered} not offered");
}

#[test]
fn docs_capabilities_md_is_the_declarations_table() {
    let (code, out, err) = common::wobble(&["capabilities", "--markdown"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, wobble::capability::markdown());
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/capabilities.md");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(
        text == out,
        "docs/capabilities.md is out of date: regenerate it with \
         `wobble capabilities --markdown > docs/capabilities.md`"
    );
}

/// Every declared analysis is one of the capability table's, and its options are offered
/// exactly on the faces that offer the analysis (an option may be left out of more).
#[test]
fn declared_options_follow_the_capability_tables_faces() {
    fn check<T: Declared>() -> usize {
        let a = Analysis::named(T::ANALYSIS).expect("a declared analysis is in the table");
        for f in Face::ALL {
            let offered = T::declarations().iter().any(|d| d.offered_on(f));
            if a.on(f).is_err() {
                assert!(
                    !offered,
                    "{a}: an option offered on {} without the analysis",
                    f.name()
                );
            } else {
                assert!(offered, "{a} is on {} but none of its options", f.name());
            }
        }
        T::declarations().len()
    }
    let n = check::<wobble::basin::PushOptions>()
        + check::<wobble::simulate::SimOptions>()
        + check::<wobble::simulate::TrajectoryOptions>()
        + check::<wobble::amplitude::SteadyOptions>()
        + check::<wobble::amplitude::SweepPoints>()
        + check::<wobble::noise::EnsembleOptions>()
        + check::<wobble::sweep::ChartSettings>()
        + check::<wobble::orbits::ContinuationOptions>()
        + check::<wobble::orbits::HopfOptions>()
        + check::<wobble::design::DesignSettings>()
        + check::<wobble::nonlinear::PortraitOptions>();
    // ensemble, chart and orbits each declare max_memory (Python only: the CLI reads sizes)
    assert_eq!(n, 12 + 10 + 2 + 10 + 1 + 8 + 3 + 8 + 2 + 5 + 1);
    // every declared analysis was checked: the library's list of declarations
    let declared = wobble::options::all_json();
    assert_eq!(declared.as_object().unwrap().len(), 11, "{declared}");
}
