//! Fault injection for the CLI tests (issue 12): spawn `wobble`, kill it (SIGKILL or
//! SIGINT) after a delay drawn with a fixed seed or when its temporary folder appears, and
//! check the output folder is whole: the previous outputs byte for byte, or — if the run
//! finished before the signal — a complete new set.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Every file under `dir` (relative path → length and FNV-1a hash of its bytes).
pub fn snapshot(dir: &Path) -> BTreeMap<String, (u64, u64)> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<String, (u64, u64)>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let b = std::fs::read(&p).unwrap();
                let h = b.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| {
                    (h ^ x as u64).wrapping_mul(0x100_0000_01b3)
                });
                let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
                out.insert(rel, (b.len() as u64, h));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// The temporaries of the output folder `dir` in its parent (`.NAME.tmp-PID`, `.NAME.old-PID`).
pub fn temporaries(dir: &Path) -> Vec<String> {
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    let (t, o) = (format!(".{name}.tmp-"), format!(".{name}.old-"));
    std::fs::read_dir(dir.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&t) || n.starts_with(&o))
        .collect()
}

/// The temporary folder of the run `pid` writing `dir`.
pub fn temporary_of(dir: &Path, pid: u32) -> PathBuf {
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    dir.with_file_name(format!(".{name}.tmp-{pid}"))
}

/// A folder written by wobble is consistent: `run.json` lists exactly what is there.
pub fn assert_consistent(dir: &Path) {
    let run: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("run.json")).unwrap()).unwrap();
    let mut listed: Vec<String> = run["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    listed.push("run.json".into());
    listed.sort();
    let mut present: Vec<String> = Vec::new();
    fn walk(root: &Path, d: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            out.push(p.strip_prefix(root).unwrap().to_string_lossy().into_owned());
            if p.is_dir() {
                walk(root, &p, out);
            }
        }
    }
    walk(dir, dir, &mut present);
    present.sort();
    assert_eq!(
        present,
        listed,
        "{} is not what its run.json lists",
        dir.display()
    );
}

/// Spawn `wobble ARGS` in `cwd`, output discarded.
pub fn spawn(args: &[&str], cwd: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .current_dir(cwd)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn wobble")
}

/// When to kill a run.
#[derive(Debug, Clone, Copy)]
pub enum At {
    /// After this delay.
    Delay(Duration),
    /// As soon as its temporary folder holds this entry (a file or folder it writes).
    Writing(&'static str),
}

/// Send `signal` (`KILL` or `INT`) to `child` at `at`; returns how it ended.
pub fn kill_at(mut child: Child, dir: &Path, at: At, signal: &str) -> ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status; // finished before the signal
        }
        let due = match at {
            At::Delay(d) => start.elapsed() >= d,
            At::Writing(entry) => temporary_of(dir, child.id()).join(entry).exists(),
        };
        if due {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "{at:?} never came"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let ok = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    child.wait().unwrap()
}

/// Delays in [lo, hi) seconds from a fixed seed (splitmix64): the same points every run.
pub fn delays(seed: u64, n: usize, lo: f64, hi: f64) -> Vec<Duration> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            let u = (z >> 11) as f64 / (1u64 << 53) as f64;
            Duration::from_secs_f64(lo + (hi - lo) * u)
        })
        .collect()
}

/// Kill a run of `args` (writing `dir`) at `at` with `signal`; then `dir` must hold the
/// previous outputs `before` byte for byte, or a complete new set if the run finished
/// first. Returns the folder's snapshot after.
pub fn killed_run_keeps_folder_whole(
    args: &[&str],
    cwd: &Path,
    dir: &Path,
    before: &BTreeMap<String, (u64, u64)>,
    at: At,
    signal: &str,
) -> BTreeMap<String, (u64, u64)> {
    let status = kill_at(spawn(args, cwd), dir, at, signal);
    let after = snapshot(dir);
    if &after != before && !status.success() {
        // killed after its commit (the new folder swapped in, the process not yet exited):
        // then the folder is a complete new set, the same files as the previous complete
        // one (checked below against its run.json as well)
        assert!(
            before.is_empty() || after.keys().eq(before.keys()),
            "killed ({signal} at {at:?}, {status}) and {} changed to another set of files",
            dir.display()
        );
    }
    assert_consistent(dir);
    after
}
