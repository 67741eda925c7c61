//! Output folders under faults (issue 12): a `simulate` killed (SIGKILL, SIGINT) at points
//! drawn with a fixed seed or while it writes keeps the previous outputs intact, and the
//! next run leaves no temporary behind; a run into a folder that a live run holds is
//! refused, naming it; a user's file in an output folder is never deleted. (`reproduce`
//! under kills: `cli_reproduce.rs`.)
#![cfg(unix)]

use crate::common::faults;
use faults::{assert_consistent, killed_run_keeps_folder_whole, snapshot, temporaries, At};
use std::process::Command;

fn wobble(args: &[&str], cwd: &std::path::Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The runs killed: V = 3 (not the first run's V = 2, so a finished run would show) with
/// 300 000 samples, about 2 s in the debug build, most of it writing the CSV and figures.
const KILLED: [&str; 8] = [
    "simulate",
    "--t-end",
    "20",
    "--set",
    "V=3",
    "--samples",
    "300000",
    "--out",
];

#[test]
fn killed_simulate_keeps_the_previous_outputs_and_leaves_nothing_after_the_next_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sim");
    let d = dir.to_str().unwrap();
    let (code, _, err) = wobble(&["simulate", "--t-end", "20", "--out", d], tmp.path());
    assert_eq!(code, 0, "{err}");
    let mut before = snapshot(&dir);
    assert!(before.contains_key("trajectory.csv") && before.contains_key("run.json"));
    let mut args = KILLED.to_vec();
    args.push(d);
    // at random points (fixed seed), then while the trajectory or the figures are written
    let mut points: Vec<(At, &str)> = faults::delays(12, 4, 0.0, 1.5)
        .into_iter()
        .zip(["KILL", "INT", "KILL", "INT"])
        .map(|(t, s)| (At::Delay(t), s))
        .collect();
    points.push((At::Writing(".wobble-writing"), "KILL"));
    points.push((At::Writing("simulation.svg"), "INT"));
    points.push((At::Writing("torque.svg"), "KILL"));
    for (at, signal) in points {
        before = killed_run_keeps_folder_whole(&args, tmp.path(), &dir, &before, at, signal);
    }
    // the next run removes every stale temporary of the killed runs
    assert!(!temporaries(&dir).is_empty());
    let (code, _, err) = wobble(&["simulate", "--t-end", "5", "--out", d], tmp.path());
    assert_eq!(code, 0, "{err}");
    assert_eq!(temporaries(&dir), Vec::<String>::new());
    assert_consistent(&dir);
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "{left:?}");
}

#[test]
fn a_folder_held_by_a_live_run_is_refused_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sim");
    let d = dir.to_str().unwrap();
    let mut args = KILLED.to_vec();
    args.push(d);
    let mut child = faults::spawn(&args, tmp.path());
    let pid = child.id().to_string();
    // stop it while it holds the folder: the refusal does not depend on timing
    let held = faults::temporary_of(&dir, child.id());
    let t0 = std::time::Instant::now();
    while !held.exists() {
        assert!(t0.elapsed().as_secs() < 120, "no temporary folder appeared");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    assert!(Command::new("kill")
        .args(["-STOP", &pid])
        .status()
        .unwrap()
        .success());
    let (code, _, err) = wobble(&["simulate", "--t-end", "1", "--out", d], tmp.path());
    assert_eq!(code, 2);
    assert!(
        err.contains(&format!("another wobble run (process {pid}) is writing")),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    // once it is dead its temporary is stale: the next run removes it and writes
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(held.exists());
    let (code, _, err) = wobble(&["simulate", "--t-end", "1", "--out", d], tmp.path());
    assert_eq!(code, 0, "{err}");
    assert_eq!(temporaries(&dir), Vec::<String>::new());
    assert_consistent(&dir);
}

#[test]
fn files_wobble_did_not_write_are_never_deleted() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sim");
    let d = dir.to_str().unwrap();
    assert_eq!(
        wobble(&["simulate", "--t-end", "1", "--out", d], tmp.path()).0,
        0
    );
    // a run replaces a folder holding only its own files …
    assert_eq!(
        wobble(&["simulate", "--t-end", "2", "--out", d], tmp.path()).0,
        0
    );
    assert_consistent(&dir);
    // … but not one holding the user's
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::create_dir(dir.join("drafts")).unwrap();
    let before = snapshot(&dir);
    for args in [
        vec!["simulate", "--t-end", "1", "--out", d],
        vec!["chart", "fig2.4", "--resolution", "10", "--out", d],
        vec![
            "bifurcation",
            "--vary",
            "V",
            "--from",
            "0.5",
            "--to",
            "3",
            "--out",
            d,
        ],
    ] {
        let (code, _, err) = wobble(&args, tmp.path());
        assert_eq!(code, 2, "{args:?}");
        assert!(
            err.contains("holds files wobble did not write (2 entries: drafts, notes.txt)"),
            "{err}"
        );
        assert_eq!(snapshot(&dir), before);
    }
    // a folder that never was an output folder, nor an old wobble's, is refused likewise
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("thesis.tex"), "x").unwrap();
    let (code, _, err) = wobble(&["simulate", "--out", mine.to_str().unwrap()], tmp.path());
    assert_eq!(code, 2);
    assert!(
        err.contains("not a wobble output folder (1 entry: thesis.tex)"),
        "{err}"
    );
    // and folders that must not be swapped at all
    let cases: [(&str, &str); 3] = [
        ("/", "is the root of the file system"),
        (".", "is the current folder or holds it"),
        ("/proc", "is a mount point"),
    ];
    for (out, want) in cases {
        let (code, _, err) = wobble(&["simulate", "--t-end", "1", "--out", out], tmp.path());
        assert_eq!(code, 2, "{out}");
        assert!(err.contains(want), "{out}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    // in a source tree, for every command that writes a folder (as reproduce always did)
    let src = tmp.path().join("proj");
    std::fs::create_dir_all(src.join("crates")).unwrap();
    std::fs::write(src.join("Cargo.toml"), "[workspace]\n").unwrap();
    let inside = src.join("crates/out");
    let root = src.to_str().unwrap();
    for args in [
        vec!["simulate", "--out", inside.to_str().unwrap()],
        vec!["chart", "fig2.4", "--out", root],
        vec!["basin", "--x", "V:1:2:2", "--y", "P:40:50:2", "--out", root],
    ] {
        let (code, _, err) = wobble(&args, tmp.path());
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains("source tree"), "{args:?}: {err}");
    }
    assert!(!inside.exists());
}

/// SIGINT or SIGTERM during a run left its temporary `.D.tmp-PID` (up to 11 MB) until the
/// next run into D: the CLI's handler now removes it and ends the process by the same
/// signal. The signal comes once the temporary exists, long before each run (seconds of
/// work) could end, so the run is interrupted, never finished: its status says so.
#[test]
fn interrupted_runs_remove_their_temporary_before_they_end() {
    use std::os::unix::process::ExitStatusExt;
    let tmp = tempfile::tempdir().unwrap();
    let runs: [(&[&str], &str); 4] = [
        (
            &[
                "chart",
                "--x",
                "P:0:800:300",
                "--y",
                "D:-100:300:300",
                "--quiet",
                "--out",
            ],
            "INT",
        ),
        (
            &[
                "basin",
                "--x",
                "V:1:4:40",
                "--y",
                "P:40:120:40",
                "--quiet",
                "--out",
            ],
            "TERM",
        ),
        (
            &[
                "ensemble", "--noise", "0.1", "--runs", "20000", "--t-end", "30", "--out",
            ],
            "INT",
        ),
        (&["reproduce", "--quick", "--out"], "TERM"),
    ];
    for (i, (args, signal)) in runs.into_iter().enumerate() {
        let dir = tmp.path().join(format!("d{i}"));
        let mut a = args.to_vec();
        a.push(dir.to_str().unwrap());
        let status = faults::kill_at(
            faults::spawn(&a, tmp.path()),
            &dir,
            At::Writing(".wobble-writing"),
            signal,
        );
        let want = if signal == "INT" { 2 } else { 15 };
        assert_eq!(status.signal(), Some(want), "{a:?}: {status}");
        assert_eq!(temporaries(&dir), Vec::<String>::new(), "{a:?}");
        assert!(!dir.exists(), "{a:?}");
    }
}
