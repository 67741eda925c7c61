//! The skater's controller (issue 27: a distributed delay, torque limits) through the
//! binary: the same numbers as the library, the note of the limits, a TOML `[controller]`
//! table, and one-line refusals with exit 2.

use std::process::Command;

fn wobble(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .output()
        .unwrap()
}

/// `--set kernel=gamma --set kernel_order=3 --json` reports the retarded characteristic
/// function and the library's roots (wobble::linear::stability at the same parameters,
/// bit for bit: the same arithmetic); a limit adds its note and leaves the roots alone.
#[test]
fn stability_of_a_distributed_delay_and_of_limits() {
    let out = wobble(&[
        "stability",
        "--case",
        "E.1",
        "--set",
        "kernel=gamma",
        "--set",
        "kernel_order=3",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["characteristic"]["kind"], "distributed");
    assert_eq!(v["characteristic"]["order"], 3);
    assert_eq!(v["unstable_root_count"], 0);
    let mut p = wobble::cases::get("E.1").unwrap().params;
    p.apply_overrides(&["kernel=gamma", "kernel_order=3"])
        .unwrap();
    let s = wobble::linear::stability(wobble::ModelKind::DelayedPd, &p).unwrap();
    let re = v["rightmost_roots"][0]["re"].as_f64().unwrap();
    assert_eq!(re, s.rightmost_roots[0].re);
    assert!(v["notes"][0].as_str().unwrap().contains("gamma kernel"));
    assert!(v["neutral_chain"]["asymptote_absent"]
        .as_str()
        .unwrap()
        .contains("distributed delay"));
    let plain = wobble(&["stability", "--case", "E.1", "--json"]);
    let limited = wobble(&["stability", "--case", "E.1", "--set", "M_max=30", "--json"]);
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_slice(&plain.stdout).unwrap(),
        serde_json::from_slice(&limited.stdout).unwrap(),
    );
    assert_eq!(a["rightmost_roots"], b["rightmost_roots"]);
    assert!(a.get("notes").is_none());
    assert!(b["notes"][0].as_str().unwrap().contains("M_max = 30 N m"));
}

/// The `[controller]` table of `--params FILE` is the same as `--set`.
#[test]
fn a_controller_table_is_the_same_as_set() {
    let dir = std::env::temp_dir().join(format!("wobble-cli-controller-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("p.toml");
    std::fs::write(&file, "[controller]\nkernel = \"window\"\nwindow = 0.2\n").unwrap();
    let a = wobble(&[
        "stability",
        "--case",
        "E.1",
        "--params",
        file.to_str().unwrap(),
        "--json",
    ]);
    let b = wobble(&[
        "stability",
        "--case",
        "E.1",
        "--set",
        "kernel=window",
        "--set",
        "window=0.2",
        "--json",
    ]);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Refusals: one line on stderr, exit 2, naming the field or the analysis.
#[test]
fn bad_controller_input_exits_2_with_one_line() {
    for (args, want) in [
        (
            &[
                "stability",
                "--set",
                "kernel=gamma",
                "--set",
                "kernel_order=0",
            ][..],
            "kernel_order = 0: ",
        ),
        (&["stability", "--set", "M_max=-1"][..], "M_max = -1: "),
        (&["stability", "--set", "phi_0=2"][..], "phi_0 = 2: "),
        (
            &["stability", "--set", "kernel=lognormal"][..],
            "kernel: expected",
        ),
        (
            &[
                "orbits",
                "--case",
                "E.4",
                "--set",
                "kernel=window",
                "--set",
                "window=0.1",
                "--continue",
                "P",
                "--from",
                "60",
                "--to",
                "61",
            ][..],
            "orbits: model delayed-pd with a window kernel: derived for the fixed delay τ",
        ),
        (
            &[
                "hopf", "--case", "E.4", "--param", "P", "--from", "45", "--to", "65", "--set",
                "M_max=30",
            ][..],
            "hopf: model delayed-pd with torque limits: it linearises or expands the unlimited law",
        ),
    ] {
        let out = wobble(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        let line = err.trim_end();
        assert!(!line.contains('\n'), "{args:?}: {err}");
        assert!(
            line.starts_with(&format!("error: {want}")),
            "{args:?}: {err}"
        );
    }
}

/// `wobble chart` with torque limits (issue 27): the chart is the linear analysis, which a
/// limit leaves unchanged inside it (both saturations have slope 1 at M_c = 0, so the
/// linearisation of (3.4.1) is the unlimited law's), so the grid is the unlimited chart's
/// byte for byte; the output says so — the stability report's note, printed and in the
/// chart's JSON (`wobble::sweep::SweepOptions::notes`); without a limit no note.
#[test]
fn the_chart_takes_limits_with_the_stability_reports_note() {
    let dir = tempfile::tempdir().unwrap();
    let chart = |name: &str, sets: &[&str]| {
        let out = dir.path().join(name);
        let mut args = vec![
            "chart",
            "--case",
            "E.1",
            "--x",
            "P:0:100:6",
            "--y",
            "D:0:50:5",
            "--quiet",
            "--out",
        ];
        args.push(out.to_str().unwrap());
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = wobble(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (out, String::from_utf8_lossy(&o.stdout).into_owned())
    };
    let (plain, plain_text) = chart("plain", &[]);
    let (limited, text) = chart("limited", &["M_max=3", "saturation=smooth"]);
    let grid = "sweep_delayed-pd_P_D_grid.csv";
    assert_eq!(
        std::fs::read(plain.join(grid)).unwrap(),
        std::fs::read(limited.join(grid)).unwrap()
    );
    let mut p = wobble::cases::get("E.1").unwrap().params;
    p.apply_overrides(&["M_max=3", "saturation=smooth"])
        .unwrap();
    let want = wobble::linear::stability(wobble::ModelKind::DelayedPd, &p)
        .unwrap()
        .notes
        .into_iter()
        .find(|n| n.starts_with("limits are nonlinear only"))
        .unwrap();
    assert!(want.contains("M_max = 3 N m (smooth"), "{want}");
    assert!(text.contains(&format!("  note: {want}")), "{text}");
    assert!(!plain_text.contains("note:"), "{plain_text}");
    let json = |dir: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(
            &std::fs::read_to_string(dir.join("sweep_delayed-pd_P_D.json")).unwrap(),
        )
        .unwrap()
    };
    assert_eq!(json(&limited)["notes"], serde_json::json!([want]));
    assert!(json(&plain).get("notes").is_none());
    // the figure says it in one line above its panel (SweepOptions::limits_label)
    let svg = |dir: &std::path::Path| {
        std::fs::read_to_string(dir.join("sweep_delayed-pd_P_D.svg")).unwrap()
    };
    assert!(svg(&limited).contains("= 3 N m (smooth): not in this linear chart"));
    assert!(!svg(&plain).contains("not in this linear chart"));
    // a chart over the limit itself: legal, constant along it, and said so
    let out = dir.path().join("mmax");
    let o = wobble(&[
        "chart",
        "--case",
        "E.1",
        "--x",
        "P:40:60:6",
        "--y",
        "M_max:1:10:4",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("M_max = 1–10 N m along the y axis"), "{text}");
    let csv = std::fs::read_to_string(out.join("sweep_delayed-pd_P_M_max_grid.csv")).unwrap();
    assert!(
        csv.starts_with("P,M_max,verdict,abscissa,unstable\n"),
        "{csv}"
    );
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 24);
    // row-major, P fastest: every M_max has the first M_max's verdicts and counts along P
    for (k, r) in rows.iter().enumerate() {
        let first = &rows[k % 6];
        assert_eq!((r[0], r[2], r[4]), (first[0], first[2], first[4]), "{r:?}");
    }
    assert!(
        rows.iter().any(|r| r[2] == "asymptotically-stable"),
        "{csv}"
    );
}

/// `wobble amplitude` with separate delays and with the window kernel, and `wobble basin`
/// with the window kernel (issue 27: the analyses made of simulations take the controller
/// `simulate` takes): the CSV the binary writes is, byte for byte, the one the library's
/// sweep and map give at the same parameters and declared defaults
/// (`wobble_report::amplitude::csv`, `wobble_report::basin::csv`) — the same numbers, and
/// numbers there are: an oscillating state with a finite amplitude, a bracketed push.
#[test]
fn amplitude_and_basin_take_two_lags_with_the_librarys_numbers() {
    use wobble::amplitude::{amplitude_sweep, AmplitudeOptions, Steady};
    use wobble::basin::{basin_map, BasinOptions, PushStatus};
    use wobble::sweep::SweepAxis;
    let dir = tempfile::tempdir().unwrap();
    let e4 = wobble::cases::get("E.4").unwrap().params;
    for (k, sets) in [
        &["tau_P=0.2", "tau_D=0.294"][..],
        &["kernel=window", "window=0.1"][..],
    ]
    .into_iter()
    .enumerate()
    {
        let out = dir.path().join(format!("a{k}"));
        let mut args = vec![
            "amplitude",
            "--case",
            "E.4",
            "--vary",
            "D",
            "--from",
            "19",
            "--to",
            "21",
            "--points",
            "2",
            "--max-time",
            "60",
            "--quiet",
            "--out",
        ];
        args.push(out.to_str().unwrap());
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = wobble(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut p = e4;
        for s in sets {
            p.apply_override(s).unwrap();
        }
        let mut spec = AmplitudeOptions::new(
            wobble::ModelKind::DelayedPd,
            p,
            SweepAxis::new("D", 19.0, 21.0, 2).unwrap(),
        )
        .unwrap();
        spec.settle.max_time = 60.0;
        let s = amplitude_sweep(&spec, &|_, _| {}).unwrap();
        assert!(
            s.forward
                .iter()
                .any(|p| matches!(p.steady, Steady::Oscillating { amplitude } if amplitude > 0.05)),
            "{sets:?}: {:?}",
            s.forward
        );
        let csv = std::fs::read(out.join("amplitude.csv")).unwrap();
        assert_eq!(
            String::from_utf8(csv).unwrap(),
            String::from_utf8(wobble_report::amplitude::csv(&s).unwrap()).unwrap(),
            "{sets:?}"
        );
    }
    let out = dir.path().join("b");
    let o = wobble(&[
        "basin",
        "--case",
        "E.1",
        "--x",
        "V:1.95:2.05:2",
        "--y",
        "P:48:52:2",
        "--horizon",
        "5",
        "--set",
        "kernel=window",
        "--set",
        "window=0.1",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut p = wobble::cases::get("E.1").unwrap().params;
    p.apply_override("kernel=window").unwrap();
    p.apply_override("window=0.1").unwrap();
    let axis = |s: &str| SweepAxis::parse(s).unwrap();
    let mut spec = BasinOptions::new(
        wobble::ModelKind::DelayedPd,
        p,
        axis("V:1.95:2.05:2"),
        axis("P:48:52:2"),
    )
    .unwrap();
    spec.push.horizon = 5.0;
    let m = basin_map(&spec, &|_, _| {}).unwrap();
    assert!(m
        .cells
        .iter()
        .any(|c| c.push.status == PushStatus::Bracketed));
    let csv = std::fs::read(out.join("basin.csv")).unwrap();
    assert_eq!(
        String::from_utf8(csv).unwrap(),
        String::from_utf8(wobble_report::basin::csv(&m).unwrap()).unwrap()
    );
}
