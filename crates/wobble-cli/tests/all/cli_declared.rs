//! The command line made from the library's option declarations (`wobble::options`):
//! `--help` prints every declared option a command offers with the library's default, an
//! option out of its declared range is refused with the declaration's words, run.json
//! records the options by key, and the damped board's safe-push map runs (it panicked).
//!
//! Expected values: the option structs' `Default`s (`PushOptions`, `SimOptions`), read
//! here through the library, against what the binary prints.

use crate::common;
use common::wobble;
use wobble::options::{Declared, Face, Kind, Value};

/// The `--long` flags of `wobble CMD --help` with the `[default: …]` clap printed, if any.
fn help_defaults(cmd: &str) -> Vec<(String, Option<String>)> {
    let (code, out, err) = wobble(&[cmd, "--help"]);
    assert_eq!(code, 0, "{err}");
    let mut v: Vec<(String, Option<String>)> = Vec::new();
    let mut current: Option<usize> = None;
    for line in out.lines() {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix("--") {
            let name = rest.split([' ', '=']).next().unwrap().to_string();
            v.push((name, None));
            current = Some(v.len() - 1);
        } else if t.starts_with('-') && t.contains(", --") {
            let rest = &t[t.find("--").unwrap() + 2..];
            let name = rest.split([' ', '=']).next().unwrap().to_string();
            v.push((name, None));
            current = Some(v.len() - 1);
        }
        if let (Some(i), Some(pos)) = (current, line.find("[default: ")) {
            let d = &line[pos + 10..];
            v[i].1 = Some(d[..d.find(']').unwrap()].to_string());
        }
    }
    v
}

fn check_help<T: Declared>(cmd: &str) -> usize {
    let help = help_defaults(cmd);
    let mut n = 0;
    for d in T::declarations() {
        let negated = d.kind == Kind::Flag && d.default_value() == Value::Flag(true);
        let long = if negated {
            format!("no-{}", d.key.replace('_', "-"))
        } else {
            d.key.replace('_', "-")
        };
        let shown = help.iter().find(|(k, _)| *k == long);
        if !d.offered_on(Face::Cli) {
            assert!(
                shown.is_none(),
                "{cmd} --{long} is declared as left out of the CLI"
            );
            continue;
        }
        let (_, default) = shown.unwrap_or_else(|| panic!("{cmd} --help lacks --{long}"));
        match (d.kind, d.default_value()) {
            (Kind::Flag, _) | (_, Value::Unset) => {
                assert_eq!(default, &None, "{cmd} --{long}")
            }
            (_, v) => {
                let printed = default
                    .as_deref()
                    .unwrap_or_else(|| panic!("{cmd} --{long}: no default shown"));
                // the printed default parses to the declared one
                assert_eq!(d.parse(printed).unwrap(), v, "{cmd} --{long}");
            }
        }
        n += 1;
    }
    n
}

#[test]
fn help_prints_the_declared_options_and_defaults() {
    let n = check_help::<wobble::basin::PushOptions>("basin")
        + check_help::<wobble::simulate::SimOptions>("simulate");
    assert!(n >= 20, "{n} options checked");
}

#[test]
fn options_out_of_range_get_the_declarations_words() {
    let (code, _, err) = wobble(&[
        "basin",
        "--case",
        "E.1",
        "--x",
        "V:1:2:2",
        "--y",
        "P:40:60:2",
        "--horizon",
        "1e6",
        "--out",
        "/nonexistent/x",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("0 < horizon ≤ 100000 s"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    let (code, _, err) = wobble(&["simulate", "--settle-window", "3"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--until-settled"), "{err}");
    // the former spelling of the fall stop is still understood
    let (code, out, err) = wobble(&[
        "simulate",
        "--case",
        "E.3",
        "--t-end",
        "1",
        "--no-fall-stop",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"ending\""), "{out}");
}

/// `wobble basin` on damped trucks (c_t = 1 N m s) is a map, and run.json records the
/// search's options by their declared keys.
#[test]
fn damped_basin_map_runs_and_records_options() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let (code, stdout, err) = wobble(&[
        "basin",
        "--case",
        "E.1",
        "--set",
        "c_t=1",
        "--x",
        "V:0.5:8:3",
        "--y",
        "tau:0.02:0.34:3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("3 × 3 points"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("basin.csv")).unwrap();
    assert_eq!(csv.lines().count(), 10);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let args = &run["options"];
    for d in wobble::basin::PushOptions::declarations() {
        if d.offered_on(Face::Cli) {
            assert_eq!(
                args[d.key],
                d.default_value().to_json(),
                "run.json {}",
                d.key
            );
        }
    }
}
