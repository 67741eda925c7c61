//! `wobble reproduce` at reduced resolution: the report is complete, its agreement marks
//! are the expected ones, runs killed part way leave it whole (and the next run removes
//! their temporaries), and bad output paths or a user's own file lose nothing.

use std::process::Command;

use crate::common::faults;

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

#[test]
fn reproduce_quick_report_and_agreement_marks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let (code, stdout, err) = wobble(
        &["reproduce", "--quick", "--out", out.to_str().unwrap()],
        dir.path(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("agree"), "{stdout}");
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let items = s["items"].as_array().unwrap();
    let get = |id: &str| {
        items
            .iter()
            .find(|i| i["id"] == id)
            .unwrap_or_else(|| panic!("no item {id}"))
    };
    // the printed numbers
    for id in ["theta_h", "tau_c", "s_t_tilde_c_max", "pitchfork_V"] {
        assert_eq!(get(id)["agree"], true, "{id}: {}", get(id));
    }
    assert!((get("tau_c")["ours"].as_f64().unwrap() - 0.588715).abs() < 1e-6);
    assert_eq!(get("E.2_simulated_outcome_pointwise")["agree"], true);
    // the disagreements are exactly the explained ones: D.1 (both), E.2 (linear, and the
    // outcome of the physical solution), and
    // Fig. 3.8's cells where (3.4.28) fails for 0 < r < 1 though stable gains exist
    let mut disagree: Vec<&str> = items
        .iter()
        .filter(|i| i["agree"] == false)
        .map(|i| {
            if i["id"].as_str().unwrap().starts_with("fig3.8") {
                assert!(
                    i["quantity"].as_str().unwrap().contains("(3.4.28) fails"),
                    "{i}"
                );
                "fig3.8 (3.4.28)"
            } else {
                i["id"].as_str().unwrap()
            }
        })
        .collect();
    disagree.sort();
    assert_eq!(
        disagree,
        [
            "D.1_linear_verdict",
            "D.1_simulated_outcome",
            "E.2_linear_verdict",
            // Hale's solution (the damped board's limit) decays; the thesis's figure is the
            // pointwise one, which falls (E.2_simulated_outcome_pointwise agrees)
            "E.2_simulated_outcome",
            "fig3.8 (3.4.28)"
        ]
    );
    // Table 2.2 by direct equilibrium counting: all five domains agree
    let t22: Vec<_> = items
        .iter()
        .filter(|i| i["id"].as_str().unwrap().starts_with("table_2_2"))
        .collect();
    assert_eq!(t22.len(), 15);
    assert!(t22.iter().all(|i| i["agree"] == true));
    for f in ["2.6", "2.7", "2.8", "B.1", "B.2"] {
        assert!(
            out.join(format!("portraits/fig{f}/fig{f}.png")).exists(),
            "fig{f}"
        );
    }
    // every chart of the thesis is there
    for f in [
        "2.4", "3.3", "3.4", "3.5", "3.6", "3.7", "3.8", "3.9", "3.10", "3.11",
    ] {
        assert!(
            out.join(format!("charts/fig{f}/fig{f}.png")).exists(),
            "fig{f}"
        );
    }
    for i in items.iter().filter(|i| i["agree"] == false) {
        assert!(
            i["why"].as_str().is_some_and(|w| w.len() > 20),
            "unexplained: {i}"
        );
    }
    // every case figure and its data exist, and the page links them
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    for c in ["A.1", "C.4", "D.5", "E.4"] {
        assert!(out.join(format!("cases/{c}/simulation.png")).exists());
        assert!(out.join(format!("cases/{c}/trajectory.parquet")).exists());
        assert!(html.contains(&format!("cases/{c}/simulation.png")));
    }
    // a user's own file in the report is never deleted: the run is refused at once
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let (code, _, err) = wobble(
        &["reproduce", "--quick", "--out", out.to_str().unwrap()],
        dir.path(),
    );
    assert_eq!(code, 2);
    assert!(err.contains("did not write (1 entry: notes.txt)"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_file(out.join("notes.txt")).unwrap();
    // runs killed part way (issue 12) leave the report whole
    killed_runs_keep_the_report(&out, dir.path());
    // a second run replaces the report in place, and removes the killed runs' temporaries
    let (code, _, err) = wobble(
        &["reproduce", "--quick", "--out", out.to_str().unwrap()],
        dir.path(),
    );
    assert_eq!(code, 0, "{err}");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "temporary folders left: {leftovers:?}");
}

/// `reproduce --quick` (≈ 3 s in the debug build) killed with SIGKILL and SIGINT at
/// delays drawn with a fixed seed and while it writes its stability charts: the report is
/// the previous one byte for byte, or a complete new one if a run got past its commit (the
/// new folder swapped in) before the signal.
fn killed_runs_keep_the_report(out: &std::path::Path, cwd: &std::path::Path) {
    let mut before = faults::snapshot(out);
    let args = ["reproduce", "--quick", "--out", out.to_str().unwrap()];
    let d = faults::delays(7, 2, 0.3, 6.0);
    for (at, signal) in [
        (faults::At::Delay(d[0]), "KILL"),
        (faults::At::Delay(d[1]), "INT"),
        (faults::At::Writing("charts"), "KILL"),
    ] {
        before = faults::killed_run_keeps_folder_whole(&args, cwd, out, &before, at, signal);
    }
    // the killed runs left their temporaries (the run killed while writing surely did)
    assert!(!faults::temporaries(out).is_empty());
}

#[test]
fn reproduce_refuses_bad_output_paths_and_loses_nothing() {
    let dir = tempfile::tempdir().unwrap();
    // a file
    let file = dir.path().join("notes.txt");
    std::fs::write(&file, "keep me").unwrap();
    let (code, _, err) = wobble(
        &["reproduce", "--quick", "--out", file.to_str().unwrap()],
        dir.path(),
    );
    assert_ne!(code, 0);
    assert!(err.contains("is a file"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    // a folder with other things in it
    let other = dir.path().join("thesis-work");
    std::fs::create_dir(&other).unwrap();
    std::fs::write(other.join("draft.tex"), "keep").unwrap();
    let (code, _, err) = wobble(
        &["reproduce", "--quick", "--out", other.to_str().unwrap()],
        dir.path(),
    );
    assert_ne!(code, 0);
    assert!(
        err.contains("not a wobble output folder") && err.contains("draft.tex"),
        "{err}"
    );
    assert!(other.join("draft.tex").exists());
    // inside a source tree
    let src = dir.path().join("proj");
    std::fs::create_dir_all(src.join("crates/x")).unwrap();
    std::fs::write(src.join("Cargo.toml"), "[workspace]\n").unwrap();
    let (code, _, err) = wobble(
        &[
            "reproduce",
            "--quick",
            "--out",
            src.join("crates/x/report").to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_ne!(code, 0);
    assert!(err.contains("inside the source tree"), "{err}");
    // unwritable parent (skip when running as root, where permissions do not bind)
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    if std::fs::write(ro.join("probe"), "x").is_err() {
        let (code, _, err) = wobble(
            &[
                "reproduce",
                "--quick",
                "--out",
                ro.join("r").to_str().unwrap(),
            ],
            dir.path(),
        );
        assert_ne!(code, 0);
        assert!(err.contains("writable") || err.contains("cannot"), "{err}");
    }
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
}
