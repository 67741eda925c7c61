//! Issue 12, input and results: every row of the adversarial table that is not about
//! output folders, through the binary. Each bad input gets one clear line on stderr (the
//! field, the value, what is allowed) and exit status 2 before any work starts — no hang,
//! no runaway memory, no NaN or ±∞ printed as a result. One test per class of cause.

use crate::common;
use common::wobble;

/// The one line of an error: exit 2, `error: ` once, no newline inside, short.
fn one_line_error(args: &[&str]) -> String {
    let (code, out, err) = wobble(args);
    assert_eq!(
        code, 2,
        "{args:?}: exit {code}\nstdout: {out}\nstderr: {err}"
    );
    let line = err.trim_end();
    assert!(
        line.starts_with("error: ") && !line.contains('\n'),
        "{args:?}: not one line: {err}"
    );
    assert_eq!(line.matches("error:").count(), 1, "{line}");
    assert!(
        line.len() < 600,
        "{args:?}: {} characters: {line}",
        line.len()
    );
    line.to_string()
}

/// No run of 20 digits (a 1e308 printed positionally) in any line.
fn no_long_numbers(text: &str) {
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        assert!(run < 20, "a 20-digit number in: {text}");
    }
}

/// D = 1e308 hung in the eigenvalue balancing of the spectrum; magnitudes the analysis
/// cannot represent (h, m, g, τ = 1e308, κ or V = 1e-320) printed NaN or a message
/// naming no field. Each is now refused naming the field, once, in short notation.
#[test]
fn extreme_parameters_are_refused_naming_the_field() {
    for (set, field) in [
        ("D=1e308", "D"),
        ("D=1.7e308", "D"),
        ("h=1e308", "h"),
        ("m=1e308", "m"),
        ("tau=1e308", "tau"),
        ("kappa_deg=1e-320", "kappa_deg"),
        ("V=1e-320", "V"),
        ("s_t=1e-320", "s_t"),
    ] {
        let e = one_line_error(&["stability", "--set", set]);
        let value = set.split_once('=').unwrap().1;
        let head = format!("error: {field} = {value}: ");
        assert!(e.starts_with(&head), "{e}");
        assert_eq!(e.matches(&format!("{field} = ")).count(), 1, "{e}");
        assert!(
            e.contains("1e-12") && (e.contains("1e9") || e.contains("κ < 90")),
            "the range: {e}"
        );
        no_long_numbers(&e);
    }
}

/// a = 0 (and V = 0, D = 0) made d̃ = 0 and printed "asymptote … = -inf"; now the text
/// and the JSON give the reason, and no value of either is NaN or ±∞.
#[test]
fn values_that_do_not_exist_are_absent_with_the_reason() {
    for set in [
        "a=0",
        "V=0",
        "D=0",
        "m=1e9",
        "g=1e9",
        "tau=1e9",
        "kappa_deg=1e-12",
    ] {
        let (code, out, err) = wobble(&["stability", "--set", set]);
        assert_eq!(code, 0, "{set}: {err}");
        for bad in ["NaN", "inf", "-inf"] {
            assert!(
                !out.split_whitespace().any(|w| w == bad),
                "{set}: {bad} printed:\n{out}"
            );
        }
        no_long_numbers(&out);
        let (code, json, err) = wobble(&["stability", "--set", set, "--json"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        // every null critical value has its reason
        for (k, x) in v["critical"].as_object().unwrap() {
            if x.is_null() {
                assert!(
                    v["critical_absent"][k].is_string(),
                    "{set}: {k} null, no reason"
                );
            }
        }
        let chain = &v["neutral_chain"];
        if chain["asymptote"].is_null() {
            assert!(chain["asymptote_absent"].is_string(), "{set}: {chain}");
        }
    }
    let (_, out, _) = wobble(&["stability", "--set", "a=0"]);
    assert!(out.contains("asymptote ln|d̃|/τ: none: d̃ = 0"), "{out}");
    let (_, out, _) = wobble(&["stability", "--set", "tau=0"]);
    assert!(out.contains("asymptote ln|d̃|/τ: none: τ = 0"), "{out}");
}

/// `--t-end 1e12` ran 268 s to 755 MB before the stored-output limit, `tau = 1e-9` 8 s to
/// the step limit: both are refused up front with the estimate and the option that raises
/// the limit. The estimates: (t_end − 0)/τ steps for the delayed skater (a step boundary
/// at every multiple of τ), 20 s / 1e-9 s = 2e10; t_end·|λ|max/7 for an ODE model.
#[test]
fn runs_longer_than_the_step_limit_are_refused_before_they_start() {
    let e = one_line_error(&["simulate", "--t-end", "1e12"]);
    // 1e12 / 0.294 = 3.401361e12
    assert!(
        e.contains("t_end = 1e12") && e.contains("3.401361e12 steps"),
        "{e}"
    );
    assert!(e.contains("--max-steps"), "{e}");
    let e = one_line_error(&["simulate", "--t-end", "1e12", "--model", "pd"]);
    assert!(e.contains("t_end = 1e12") && e.contains("|λ|max"), "{e}");
    let e = one_line_error(&["simulate", "--set", "tau=1e-9"]);
    assert!(e.contains("2e10 steps") && e.contains("τ = 1e-9 s"), "{e}");
    // the surveys made of runs check theirs before the first one (a refused run counted
    // as a fall in the basin map)
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let out = out.to_str().unwrap();
    let e = one_line_error(&[
        "basin",
        "--set",
        "tau=1e-9",
        "--x",
        "V:1:2:2",
        "--y",
        "P:40:60:2",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(
        e.contains("horizon = 20") && e.contains("2e10 steps"),
        "{e}"
    );
    let e = one_line_error(&[
        "amplitude",
        "--set",
        "tau=1e-9",
        "--vary",
        "V",
        "--from",
        "1",
        "--to",
        "2",
        "--points",
        "2",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(
        e.contains("max_time = 300") && e.contains("3e11 steps"),
        "{e}"
    );
    assert!(!std::path::Path::new(out).exists());
    // the limit can be raised, within the memory
    let e = one_line_error(&["simulate", "--max-steps", "100000000000000"]);
    assert!(e.contains("--max-steps 100000000000000"), "{e}");
    let (code, _, err) = wobble(&["simulate", "--t-end", "2", "--max-steps", "1000"]);
    assert_eq!(code, 0, "{err}");
}

/// Bad simulation settings: rtol = 10 was accepted, --history on a model without delay
/// ignored, a start at or beyond the fall |φ| = π/2 run on to |φ| = 11.5 rad.
#[test]
fn settings_that_do_not_apply_are_refused() {
    let e = one_line_error(&["simulate", "--rtol", "10"]);
    assert!(e.contains("rtol = 10") && e.contains("rtol < 1"), "{e}");
    let e = one_line_error(&["simulate", "--atol", "5"]);
    assert!(e.contains("atol = 5"), "{e}");
    let e = one_line_error(&["simulate", "--model", "pd", "--history", "constant"]);
    assert!(
        e.contains("--history constant") && e.contains("no delay"),
        "{e}"
    );
    for phi in ["pi/2", "10", "-2"] {
        let e = one_line_error(&["simulate", "--set", &format!("initial.phi={phi}")]);
        assert!(
            e.contains("initial.phi = ") && e.contains("already fallen"),
            "{e}"
        );
    }
    // a start just inside the fall is a run (it falls)
    let (code, out, err) = wobble(&["simulate", "--set", "initial.phi=1.5", "--t-end", "5"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("FELL"), "{out}");
}

/// `--threads 10000` took over a minute for 9 points: threads are capped at 4 per core,
/// in every survey that takes them and in RAYON_NUM_THREADS.
#[test]
fn thread_counts_are_capped() {
    let base = [
        "basin",
        "--case",
        "E.1",
        "--x",
        "V:1:2:2",
        "--y",
        "tau:0.1:0.2:2",
        "--out",
    ];
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let mut args: Vec<&str> = base.to_vec();
    args.extend([out.to_str().unwrap(), "--threads", "10000"]);
    let e = one_line_error(&args);
    assert!(
        e.contains("threads = 10000") && e.contains("per core"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written for a refused run");
    let e = one_line_error(&[
        "ensemble",
        "--noise",
        "0.1",
        "--runs",
        "2",
        "--t-end",
        "1",
        "--threads",
        "10000",
    ]);
    assert!(e.contains("threads = 10000"), "{e}");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(["params"])
        .env("RAYON_NUM_THREADS", "10000")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("RAYON_NUM_THREADS = 10000"));
}

/// `--params /dev/zero` read 2.1 GB before running out of memory (now refused as not a
/// regular file, before it is read); a TOML file with a huge string value had the whole
/// value echoed in the error.
#[test]
fn input_files_are_read_with_a_limit_and_values_echoed_short() {
    let e = one_line_error(&["params", "--params", "/dev/zero"]);
    assert!(
        e.contains("/dev/zero") && e.contains("not a regular file"),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("big.toml");
    std::fs::write(&f, format!("h = \"{}\"\n", "x".repeat(500_000))).unwrap();
    let e = one_line_error(&["params", "--params", f.to_str().unwrap()]);
    assert!(
        e.contains("h: expected a number") && e.contains("characters)"),
        "{e}"
    );
    let long = format!("V={}", "9".repeat(5000));
    let e = one_line_error(&["params", "--set", &format!("{long}x")]);
    assert!(e.contains("characters)"), "{e}");
}

/// Causes were printed twice ("integration failed: X: X"); numbers in messages as
/// 300-digit decimals. A step-size underflow (t_end = 1e-320 is finite and > 0) now says
/// so once, with h in short notation.
#[test]
fn one_cause_chain_printed_once_in_short_numbers() {
    let e = one_line_error(&["simulate", "--t-end", "1e-320"]);
    assert_eq!(e.matches("step size underflow").count(), 1, "{e}");
    no_long_numbers(&e);
    let (code, out, _) = wobble(&["simulate", "--t-end", "1e-300"]);
    assert_eq!(code, 0);
    assert!(out.contains("ran to t = 1e-300 s"), "{out}");
    for args in [
        &["params", "--set", "V=1e9", "--set", "s_t=1e-12"][..],
        &["equilibria", "--set", "V=1e9"][..],
        &["stability", "--set", "P=1e9"][..],
    ] {
        let (code, out, err) = wobble(args);
        assert_eq!(code, 0, "{args:?}: {err}");
        no_long_numbers(&out);
    }
    let e = one_line_error(&[
        "orbits",
        "--case",
        "E.4",
        "--continue",
        "P",
        "--from",
        "40",
        "--to",
        "1e300",
    ]);
    assert!(
        e.contains("P = 1e300") && e.matches("P = 1e300").count() == 1,
        "{e}"
    );
}

/// Ranges that make no sense: a bifurcation window to 1e300 gave 64 one-point branches
/// and a "pitchfork" at V = 1.3266 with residual 0.63; one point on a chart or amplitude
/// axis painted one value over the whole range or ignored --to.
#[test]
fn ranges_that_make_no_sense_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let out = d("bif");
    let e = one_line_error(&[
        "bifurcation",
        "--vary",
        "V",
        "--from",
        "0",
        "--to",
        "1e300",
        "--out",
        &out,
    ]);
    assert!(
        e.contains("V upper bound = 1e300") && e.contains("±1e9"),
        "{e}"
    );
    let out = d("chart");
    let e = one_line_error(&[
        "chart",
        "--x",
        "P:0:100:1",
        "--y",
        "D:0:40:3",
        "--out",
        &out,
        "--quiet",
    ]);
    assert!(e.contains("1 points") && e.contains("at least 2"), "{e}");
    let out = d("amp");
    let e = one_line_error(&[
        "amplitude",
        "--case",
        "E.4",
        "--vary",
        "V",
        "--from",
        "1.5",
        "--to",
        "3",
        "--points",
        "1",
        "--out",
        &out,
        "--quiet",
    ]);
    // the declared count (wobble::amplitude::SweepPoints) refuses it in its own words
    assert!(
        e.contains("points = 1") && e.contains("2 ≤ points ≤ 100000"),
        "{e}"
    );
    // a wide but sensible window: one pitchfork, at V_c = 1.285776 m/s of (2.1.47b) (the
    // default window's value), with a residual at rounding level
    let out = d("bif2");
    let (code, json, err) = wobble(&[
        "bifurcation",
        "--vary",
        "V",
        "--from",
        "0",
        "--to",
        "1e6",
        "--out",
        &out,
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let pf = v["pitchforks"].as_array().unwrap();
    assert_eq!(pf.len(), 1, "{json}");
    assert!(
        (pf[0]["lambda"].as_f64().unwrap() - 1.285776).abs() < 1e-6,
        "{json}"
    );
    assert!(pf[0]["residual"].as_f64().unwrap() < 1e-10, "{json}");
}

/// A chart over parameters the model does not use (P, D of the self-balancing board, an
/// initial condition) drew a flat chart without a word.
#[test]
fn charts_over_unused_parameters_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let out = out.to_str().unwrap();
    let e = one_line_error(&[
        "chart",
        "--model",
        "self-balancing",
        "--x",
        "P:0:100:3",
        "--y",
        "D:0:40:3",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(
        e.contains("self-balancing model has no P") && e.contains("flat"),
        "{e}"
    );
    let e = one_line_error(&[
        "chart",
        "--x",
        "initial.sigma:0:1:3",
        "--y",
        "D:0:40:3",
        "--out",
        out,
        "--quiet",
    ]);
    assert!(e.contains("initial condition"), "{e}");
}

/// The thesis's verdict of a case is compared only with the case's own model and
/// parameters: `--case A.1 --model delayed-pd` printed "thesis: stable (DISAGREES)";
/// a simulate of E.1 with τ = 0.5, P = 200 was titled "… for the stable case" while it fell.
#[test]
fn a_case_is_compared_and_titled_only_as_itself() {
    let (code, out, err) = wobble(&["stability", "--case", "A.1", "--model", "delayed-pd"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        !out.contains("DISAGREES") && out.contains("not compared"),
        "{out}"
    );
    let (_, json, _) = wobble(&[
        "stability",
        "--case",
        "A.1",
        "--model",
        "delayed-pd",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["thesis"]["agree"].is_null() && v["thesis"]["not_compared"].is_string());
    let (_, json, _) = wobble(&["stability", "--case", "E.1", "--set", "P=200", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(
        v["thesis"]["not_compared"]
            .as_str()
            .unwrap()
            .contains("P = 200"),
        "{v}"
    );
    // the case itself is still compared (E.1: stable, and so is our verdict)
    let (_, json, _) = wobble(&["stability", "--case", "E.1", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["thesis"]["agree"], true, "{v}");
    let (code, out, err) = wobble(&[
        "simulate", "--case", "E.1", "--set", "tau=0.5", "--set", "P=200",
    ]);
    assert_eq!(code, 0, "{err}");
    let title = out.lines().next().unwrap();
    assert!(
        title.contains("modified") && title.contains("P = 200") && title.contains("tau = 0.5"),
        "{title}"
    );
    assert!(!title.contains("stable case"), "{title}");
    let (_, out, _) = wobble(&["simulate", "--case", "E.1", "--t-end", "1"]);
    assert!(
        out.starts_with("Case E.1: delayed PD controlled skateboard for the stable case"),
        "{out}"
    );
}

/// bifurcation, portrait and equilibria do the analysis of the self-balancing boards: an
/// explicit controlled --model is refused by all three, and a delayed case's model
/// is left with a note (it was switched silently).
#[test]
fn the_board_analyses_refuse_or_name_a_model_switch() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let out = out.to_str().unwrap();
    let e = one_line_error(&[
        "bifurcation",
        "--model",
        "delayed-pd",
        "--vary",
        "V",
        "--from",
        "0",
        "--to",
        "4",
        "--out",
        out,
    ]);
    assert!(
        e.contains("bifurcation: model delayed-pd:") && e.contains("constant-speed"),
        "{e}"
    );
    let e = one_line_error(&["equilibria", "--model", "delayed-pd"]);
    assert!(e.contains("equilibria: model delayed-pd:"), "{e}");
    let e = one_line_error(&["portrait", "--model", "delayed-pd", "--out", out]);
    assert!(e.contains("portrait: model delayed-pd:"), "{e}");
    let (code, _, err) = wobble(&["equilibria", "--case", "E.1"]);
    assert_eq!(code, 0);
    assert!(err.contains("note: case E.1 is a delayed-pd case"), "{err}");
    let (code, _, err) = wobble(&[
        "bifurcation",
        "--case",
        "E.1",
        "--vary",
        "V",
        "--from",
        "0",
        "--to",
        "4",
        "--out",
        out,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("note: case E.1 is a delayed-pd case"), "{err}");
}

/// `--set τ=0.3` suggested `h`, `--set foo=1` suggested `initial.rho`: the thesis's
/// symbols are keys, and only close names are suggested.
#[test]
fn thesis_symbols_are_keys_and_suggestions_are_close() {
    let (code, json, err) = wobble(&[
        "params",
        "--set",
        "τ=0.3",
        "--set",
        "κ=60",
        "--set",
        "σ(0)=0.2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(
        (
            v["tau"].as_f64(),
            v["kappa_deg"].as_f64(),
            v["sigma"].as_f64()
        ),
        (Some(0.3), Some(60.0), Some(0.2))
    );
    let e = one_line_error(&["params", "--set", "foo=1"]);
    assert!(
        e.contains("unknown key `foo`") && !e.contains("did you mean"),
        "{e}"
    );
    let e = one_line_error(&["params", "--set", "tua=1"]);
    assert!(e.contains("did you mean `tau`"), "{e}");
    // a delay given by its symbol to a model without one is refused like `tau`
    let e = one_line_error(&["simulate", "--model", "pd", "--set", "τ=0.3"]);
    assert!(e.contains("no delay"), "{e}");
}

/// Issue 26, a stream that cannot be written: `println!` into `> /dev/full` and
/// `eprintln!` into `2>/dev/full` panicked (exit 101). A full stdout is now an error
/// naming stdout (exit 2); a full stderr loses the message, not the exit status 2; a closed
/// pipe ends the process by SIGPIPE, as Unix tools end.
#[cfg(unix)]
#[test]
fn streams_that_cannot_be_written_are_not_panics() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    let full = || Stdio::from(std::fs::File::create("/dev/full").unwrap());
    let o = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(["stability", "--json"])
        .stdout(full())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: cannot write the results to stdout: No space left on device")
            && err.trim_end().lines().count() == 1,
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let o = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(["stability", "--set", "V=abc"])
        .stderr(full())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{:?}", o.status);
    // a pipe whose reading end is closed before wobble writes
    let mut fds = [0; 2];
    // SAFETY: `fds` is a valid array of two descriptors for pipe(2) to fill.
    assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0);
    // SAFETY: fds[0] is ours, closed once; fds[1] is handed to the child (owned by Stdio).
    let write_end = unsafe {
        libc::close(fds[0]);
        <std::os::fd::OwnedFd as std::os::fd::FromRawFd>::from_raw_fd(fds[1])
    };
    let o = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(["params"])
        .stdout(Stdio::from(write_end))
        .output()
        .unwrap();
    assert_eq!(o.status.signal(), Some(libc::SIGPIPE), "{:?}", o.status);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// `--workers 18446744073709551615` asked tokio for a semaphore of that many permits
/// (a panic); workers are threads, capped as `--threads` is (4 per core,
/// `wobble::executor::max_threads`).
#[test]
fn explorer_workers_are_capped_like_threads() {
    let e = one_line_error(&[
        "explore",
        "--port",
        "0",
        "--workers",
        "18446744073709551615",
    ]);
    let max = wobble_max_threads();
    assert!(
        e.contains("--workers 18446744073709551615: at most")
            && e.contains(&format!("at most {max} (4 per core")),
        "{e}"
    );
}

/// 4 per core, as `wobble::executor::max_threads` counts them.
fn wobble_max_threads() -> usize {
    4 * std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// 200 million runs of one step each asked for 22 GB before the first run (and 2e7 runs
/// for more than 850 MB): the results are now estimated first and refused above
/// `--max-memory` (default at most 2 GiB), naming the figure and the option. The
/// estimate: every run's summary as the executor returns it and as collected (≥ 100 bytes
/// a run: 2e8 runs are more than 18 GiB).
#[test]
fn memory_is_estimated_before_the_work() {
    let e = one_line_error(&[
        "ensemble",
        "--noise",
        "0.1",
        "--set",
        "sigma=0",
        "--runs",
        "200000000",
        "--dt",
        "0.3",
        "--t-end",
        "0.3",
        "--json",
    ]);
    assert!(
        e.starts_with("error: runs = 2e8: storing the results of 200000000 runs needs about ")
            && e.contains("GiB, more than the limit of")
            && e.contains("--max-memory"),
        "{e}"
    );
    let gib: f64 = e
        .split("needs about ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert!(gib > 18.0, "{e}");
    // the limit is the option's: a small ensemble refused under a tiny limit, run under
    // a larger one
    let small = [
        "ensemble", "--noise", "0.1", "--runs", "20", "--t-end", "0.5", "--json",
    ];
    let e = one_line_error(&[&small[..], &["--max-memory", "1K"]].concat());
    assert!(e.contains("more than the limit of 1.0 KiB"), "{e}");
    let (code, _, err) = wobble(&[&small[..], &["--max-memory", "64M"]].concat());
    assert_eq!(code, 0, "{err}");
    // (clap's refusal: exit 2 and its usage hint)
    let (code, _, err) = wobble(&[&small[..], &["--max-memory", "lots"]].concat());
    assert_eq!(code, 2);
    assert!(err.contains("`lots`: a memory size, e.g. 4G"), "{err}");
    // a map keeps a row of cells' runs at once
    let e = one_line_error(&[
        "ensemble",
        "--noise",
        "0.1",
        "--runs",
        "2000000",
        "--t-end",
        "0.02",
        "--dt",
        "0.02",
        "--x",
        "V:1:2:100",
        "--y",
        "tau:0.1:0.2:2",
        "--json",
    ]);
    assert!(e.contains("at each of 200 points needs about"), "{e}");
    // orbits: 400 intervals of degree 8 are a 6402 × 6402 Floquet matrix, held four times
    // (4 · 6402² · 8 B = 1.22 GiB); under a 1 GiB limit that is refused at once
    let e = one_line_error(&[
        "orbits",
        "--case",
        "E.4",
        "--continue",
        "P",
        "--from",
        "40",
        "--to",
        "70",
        "--nodes",
        "1025",
        "--intervals",
        "400",
        "--degree",
        "8",
        "--max-memory",
        "1G",
    ]);
    assert!(
        e.contains("a 6402 × 6402 matrix") && e.contains("needs about 1.2 GiB"),
        "{e}"
    );
}

/// Work of days was started without a word: a 2000 × 2000 basin map without early
/// capture to a 4000 s horizon (4e6 points × 4000 s / τ, τ ≤ 0.3 s: over 5e10 steps,
/// above the default limit of 2e10), and orbits with a 6402 × 6402 Floquet matrix at each
/// of up to 200 orbits (⅔ · 6402³ · 200 ≈ 3.5e13 operations). Both are refused with the
/// estimate and the option that raises the limit. The map here is 200 × 200 under a
/// limit lowered to 1e8 (the same check, quick): each point needs at least 4000/0.3 =
/// 13 334 steps (at most 4000/0.25 = 16 000), so the sum passes 1e8 within the first
/// 7 500 of the 40 000 points, by at most one point's steps.
#[test]
fn work_that_would_take_days_is_refused_with_its_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let out = out.to_str().unwrap();
    let map = [
        "basin",
        "--case",
        "E.1",
        "--capture",
        "0",
        "--horizon",
        "4000",
        "--x",
        "V:1.5:2.5:200",
        "--y",
        "tau:0.25:0.3:200",
        "--out",
        out,
        "--quiet",
    ];
    let e = one_line_error(&[&map[..], &["--max-steps", "100000000"]].concat());
    assert!(
        e.contains("points = 200 × 200")
            && e.contains("horizon of 4000 s")
            && e.contains("more than the limit of 1e8")
            && e.contains("--max-steps"),
        "{e}"
    );
    let (steps, first): (f64, usize) = {
        let r = e.split("at least ").nth(1).unwrap();
        let steps = r.split(' ').next().unwrap().parse().unwrap();
        let first = r.split("in the first ").nth(1).unwrap();
        (steps, first.split(' ').next().unwrap().parse().unwrap())
    };
    assert!(steps > 1e8 && steps <= 1e8 + 16_000.0, "{e}");
    assert!(first <= 7_500, "{e}");
    assert!(!std::path::Path::new(out).exists());
    // with early capture a survived run may stop long before the horizon: not counted
    let (code, _, err) = wobble(&[
        "basin",
        "--case",
        "E.1",
        "--horizon",
        "40",
        "--x",
        "V:1.5:2.5:2",
        "--y",
        "tau:0.25:0.3:2",
        "--out",
        out,
        "--quiet",
        "--max-steps",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    let e = one_line_error(&[
        "orbits",
        "--case",
        "E.4",
        "--continue",
        "P",
        "--from",
        "40",
        "--to",
        "70",
        "--nodes",
        "1025",
        "--intervals",
        "400",
        "--degree",
        "8",
        "--max-memory",
        "8G",
    ]);
    assert!(
        e.contains("floquet_intervals = 400")
            // 200 · (⅔ · 6402³ + ⅔ · 1027³) = 3.512974e13
            && e.contains("about 3.512974e13 floating-point operations")
            && e.contains("--max-flops"),
        "{e}"
    );
}

/// `--noise-tau 1e-300` printed "fall probability within 5 s: NaN" and exit 0: the
/// explicit schemes integrate τ_n η′ = −η + q ξ stably only for dt < 2τ_n (Euler and Heun
/// on the decay rate 1/τ_n), so every run blew up and none was left to count. Refused now,
/// with the step.
#[test]
fn a_disturbance_the_step_cannot_resolve_is_refused() {
    let e = one_line_error(&[
        "ensemble",
        "--noise",
        "0.1",
        "--noise-tau",
        "1e-300",
        "--set",
        "sigma=0",
        "--t-end",
        "5",
        "--runs",
        "10",
    ]);
    assert!(
        // the step taken: τ/⌈τ/dt⌉ = 0.294/30 = 0.0098 s (a grid point at the lag)
        e.contains("noise_tau = 1e-300") && e.contains("dt = 0.0098 s") && e.contains("dt < 2τ_n"),
        "{e}"
    );
    // just resolved: it runs and prints a probability
    let (code, out, err) = wobble(&[
        "ensemble",
        "--noise",
        "0.1",
        "--noise-tau",
        "0.006",
        "--set",
        "sigma=0",
        "--t-end",
        "1",
        "--runs",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("fall probability within 1 s: 0.0000"), "{out}");
}

/// A parameter file or an output folder's run.json that is not a small regular file: a
/// FIFO blocked the open for ever, /dev/zero was read to the limit, an 8 GB sparse
/// run.json was read whole. One reader (`wobble::file::read_small`) refuses them all at
/// once, from the file's type and size.
#[cfg(unix)]
#[test]
fn inputs_that_are_not_small_regular_files_are_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("p.toml");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let e = one_line_error(&["params", "--params", fifo.to_str().unwrap()]);
    assert!(e.contains("not a regular file (a FIFO)"), "{e}");
    let e = one_line_error(&["params", "--params", "/dev/zero"]);
    assert!(
        e.contains("/dev/zero") && e.contains("not a regular file (a character device)"),
        "{e}"
    );
    let big = dir.path().join("big.toml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((1 << 20) + 1)
        .unwrap();
    let e = one_line_error(&["params", "--params", big.to_str().unwrap()]);
    assert!(e.contains("1048577 bytes, larger than 1024 KiB"), "{e}");
    // run.json of an output folder: a FIFO, then a sparse 8 GB file
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let run = out.join("run.json");
    let c = std::ffi::CString::new(run.to_str().unwrap()).unwrap();
    // SAFETY: as above.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let args = ["simulate", "--t-end", "1", "--out", out.to_str().unwrap()];
    let e = one_line_error(&args);
    assert!(
        e.contains("its run.json cannot be read: not a regular file (a FIFO)"),
        "{e}"
    );
    std::fs::remove_file(&run).unwrap();
    std::fs::File::create(&run)
        .unwrap()
        .set_len(8 << 30)
        .unwrap();
    let e = one_line_error(&args);
    assert!(e.contains("8589934592 bytes, larger than 1024 KiB"), "{e}");
}

/// Runs that failed after their work: a dangling or looping symbolic link as `--out` was
/// found at the final swap; a non-UTF-8 `--out` failed writing run.json. The links are
/// refused before the work; a non-UTF-8 name is written, and recorded lossily.
#[cfg(unix)]
#[test]
fn output_paths_are_checked_before_the_work() {
    use std::os::unix::ffi::OsStrExt;
    let dir = tempfile::tempdir().unwrap();
    let dangling = dir.path().join("dangling");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
    let e = one_line_error(&[
        "simulate",
        "--t-end",
        "1",
        "--out",
        dangling.to_str().unwrap(),
    ]);
    assert!(
        e.contains("is a symbolic link") && e.contains("points to nothing"),
        "{e}"
    );
    let looping = dir.path().join("loop");
    std::os::unix::fs::symlink(&looping, &looping).unwrap();
    let e = one_line_error(&[
        "simulate",
        "--t-end",
        "1",
        "--out",
        looping.to_str().unwrap(),
    ]);
    assert!(
        e.contains("is a symbolic link") && e.contains("loops"),
        "{e}"
    );
    // non-UTF-8: written, and run.json records the name lossily
    let name = std::ffi::OsStr::from_bytes(b"out-\xff");
    let odd = dir.path().join(name);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(["simulate", "--t-end", "1", "--out"])
        .arg(&odd)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let run: serde_json::Value =
        serde_json::from_slice(&std::fs::read(odd.join("run.json")).unwrap()).unwrap();
    assert!(
        run["options"]["out"]
            .as_str()
            .unwrap()
            .ends_with("out-\u{fffd}"),
        "{run}"
    );
}

/// Runs that failed drawing after their work: numbers of 300 digits in a figure title
/// (`--noise 1e300`), a portrait at V = 1e9 (ζ_V with 18 digits, a title wider than its
/// panel). Titles print numbers as messages do (`wobble::fmt`).
#[test]
fn figure_titles_print_numbers_short() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("e");
    let (code, _, err) = wobble(&[
        "ensemble",
        "--noise",
        "1e300",
        "--runs",
        "3",
        "--t-end",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(out.join("ensemble.svg")).unwrap();
    assert!(svg.contains("q = 1e300 rad"), "the title in short notation");
    let out = dir.path().join("p");
    let (code, _, err) = wobble(&[
        "portrait",
        "--set",
        "V=1e9",
        "--resolution",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // ζ_V = m V²/s_t = 75 · 1e18 / 100 = 7.5e17 (groups.rs; the title printed
    // 750000000000000000.0000)
    let svg = std::fs::read_to_string(out.join("portrait.svg")).unwrap();
    // (the title is drawn in pieces around the subscripts: "= 7.5e17, θ")
    assert!(
        svg.contains("= 7.5e17,") && !svg.contains("750000000"),
        "the title in short notation"
    );
}
