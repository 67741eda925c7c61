//! `AtomicDir` (issue 12): a folder replaced as a set, the files it wrote listed in
//! `run.json`, other files refused, and the leftovers of killed runs cleaned up by the next
//! run — including a run killed between the two renames of the fallback swap.

use serde_json::Value;
use std::path::Path;
use wobble_report::output::{write_run_json, AtomicDir, MANIFEST};

/// One run into `dir`: the files `names` (with `contents`), run.json, commit.
fn run(dir: &Path, names: &[&str], contents: &str) {
    let out = AtomicDir::begin(dir).unwrap();
    for n in names {
        let p = out.path().join(n);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, contents).unwrap();
    }
    write_run_json(out.path(), "test", None, serde_json::json!({})).unwrap();
    out.commit().unwrap();
}

fn listed(dir: &Path) -> Vec<String> {
    let v: Value = serde_json::from_slice(&std::fs::read(dir.join("run.json")).unwrap()).unwrap();
    v[MANIFEST]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_run_replaces_the_folder_whole_and_lists_its_files() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    run(&dir, &["a.csv", "sub/b.svg"], "1");
    assert_eq!(listed(&dir), ["a.csv", "sub", "sub/b.svg"]);
    // the second run's set replaces the first's: a.csv, which it does not write, goes
    run(&dir, &["c.csv"], "2");
    assert_eq!(names(&dir), ["c.csv", "run.json"]);
    assert_eq!(listed(&dir), ["c.csv"]);
    assert_eq!(names(tmp.path()), ["out"]);
}

#[test]
fn an_uncommitted_run_leaves_the_folder_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    run(&dir, &["a.csv"], "old");
    {
        let out = AtomicDir::begin(&dir).unwrap();
        std::fs::write(out.path().join("a.csv"), "new").unwrap();
        // dropped: the run failed
    }
    assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
    assert_eq!(names(tmp.path()), ["out"]);
}

#[test]
fn files_it_did_not_write_are_refused_at_begin_and_at_commit() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    run(&dir, &["a.csv"], "1");
    std::fs::write(dir.join("mine.txt"), "x").unwrap();
    let e = AtomicDir::begin(&dir).err().unwrap().to_string();
    assert!(e.contains("did not write (1 entry: mine.txt)"), "{e}");
    std::fs::remove_file(dir.join("mine.txt")).unwrap();
    // a file that appears while the run writes: the new outputs are discarded at commit
    let out = AtomicDir::begin(&dir).unwrap();
    std::fs::write(out.path().join("a.csv"), "2").unwrap();
    std::fs::write(dir.join("mine.txt"), "x").unwrap();
    let e = format!("{:#}", out.commit().err().unwrap());
    assert!(e.contains("changed while wobble was writing"), "{e}");
    assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "1");
    assert!(dir.join("mine.txt").exists());
    assert_eq!(names(tmp.path()), ["out"]);
}

#[test]
fn leftovers_of_killed_runs_are_cleaned_or_put_back() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    run(&dir, &["a.csv"], "old");
    // a run killed while writing: its temporary (marker inside, lock free) is removed
    let stale = tmp.path().join(".out.tmp-4000000001");
    std::fs::create_dir(&stale).unwrap();
    std::fs::write(stale.join(".wobble-writing"), "").unwrap();
    std::fs::write(stale.join("big.csv"), "x").unwrap();
    // a folder of that name that wobble did not make is left alone
    let foreign = tmp.path().join(".out.tmp-4000000002");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("keep.txt"), "x").unwrap();
    // a run killed between the renames of the fallback swap: the old folder is aside and
    // `out` is missing
    std::fs::rename(&dir, tmp.path().join(".out.old-4000000003")).unwrap();
    let out = AtomicDir::begin(&dir).unwrap();
    assert!(!stale.exists());
    assert!(foreign.join("keep.txt").exists());
    // the old outputs are back in place before the new run swaps
    assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
    drop(out);
    assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
    assert_eq!(names(tmp.path()), [".out.tmp-4000000002", "out"]);
}

#[test]
fn paths_that_must_not_be_swapped_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("f");
    std::fs::write(&file, "x").unwrap();
    for (path, want) in [
        (file.clone(), "is a file"),
        (file.join("sub"), "is a file, not a folder"),
        ("/".into(), "root of the file system"),
        ("/proc".into(), "mount point"),
    ] {
        let e = AtomicDir::begin(&path).err().unwrap().to_string();
        assert!(e.contains(want), "{}: {e}", path.display());
    }
    // a folder that never was an output folder
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("thesis.tex"), "x").unwrap();
    let e = AtomicDir::begin(&mine).err().unwrap().to_string();
    assert!(
        e.contains("not a wobble output folder (1 entry: thesis.tex)"),
        "{e}"
    );
    // an older wobble's report (its marker, no list of files)
    std::fs::remove_file(mine.join("thesis.tex")).unwrap();
    std::fs::write(mine.join(".wobble-report"), "x").unwrap();
    let e = AtomicDir::begin(&mine).err().unwrap().to_string();
    assert!(e.contains("older wobble"), "{e}");
}
