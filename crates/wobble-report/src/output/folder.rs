//! Output folders replaced as a set: a run writes every file into a temporary sibling
//! folder, which is swapped in whole when the run finishes (issue 12).
//!
//! The rules, shared by every command that writes a folder (`--out DIR`):
//!
//! - **One folder, one run.** `DIR` ends up holding exactly the files of the last run that
//!   finished (its outputs and `run.json`), or — if the run fails,
//!   is killed or interrupted — exactly what it held before. Two runs never mix their files.
//! - **Files wobble did not write are never deleted.** `run.json` lists what wobble wrote
//!   into `DIR` (its [`MANIFEST`] key, `files`); a `DIR` that holds anything else (a user's notes, a folder that was never
//!   an output folder such as `$HOME` or `/proc`) is refused, naming the files, before any
//!   work starts, and checked again just before the swap. Move them away or choose
//!   another `--out`; there is no override.
//! - **One run at a time per folder.** The temporary folder `.DIR.tmp-PID` is locked
//!   (`flock`) while its run lives; a second run into the same `DIR` is refused, naming the
//!   process that holds it. The lock dies with its process, so a temporary whose lock is
//!   free is stale (its run was killed) and the next run into `DIR` removes it.
//! - **No swap that could hurt.** `/`, the current folder (or a folder holding it), a
//!   mount point, a source tree and its `crates`/`src`/`target`… folders are refused.
//!
//! - **Interrupted runs clean up.** Every uncommitted temporary of the process is listed
//!   ([`abandon_temporaries`]), so a handler of SIGINT/SIGTERM (the CLI's) removes it
//!   before the process ends; only a run killed outright (SIGKILL) leaves its temporary,
//!   for the next run to remove.
//!
//! On Linux the swap is one `renameat2(RENAME_EXCHANGE)`; elsewhere (or on a file system
//! without it) `DIR` is first renamed to `.DIR.old-PID`, and a run killed between the two
//! renames leaves the old folder there, which the next run puts back.

use crate::output::RUN_FILE;
use anyhow::{bail, Context, Result};
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// The temporaries of this process's uncommitted output folders. Held across a swap, so
/// that [`abandon_temporaries`] never removes a folder while it is being swapped in.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// A path as a message shows it: control characters escaped, a long one shortened in
/// the middle ([`wobble::fmt::echo_path`]), so a refusal stays one readable line.
fn shown_path(p: &impl AsRef<Path>) -> String {
    wobble::fmt::echo_path(&p.as_ref().display().to_string())
}

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|p| p.into_inner())
}

/// Remove the temporary folder of every output folder of this process not yet committed,
/// for a signal handler that is about to end the process (SIGINT, SIGTERM). Returns the
/// lock on the list: while the caller holds it no run can swap its folder in, so hold it
/// until the process ends. A commit already swapping finishes first (its folder is then
/// whole, the new one).
pub fn abandon_temporaries() -> MutexGuard<'static, Vec<PathBuf>> {
    let mut list = live();
    for tmp in list.drain(..) {
        // the run's other threads may still be writing into it: a removal that meets a file
        // created meanwhile fails (the folder is not empty), so try again for a while
        for _ in 0..200 {
            match std::fs::remove_dir_all(&tmp) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    std::thread::sleep(std::time::Duration::from_millis(1))
                }
                _ => break,
            }
        }
        if tmp.is_dir() {
            // still there (written to all along): marked as ours, so that the next run,
            // which removes a stale temporary only when it knows it as wobble's, does so
            let _ = std::fs::write(tmp.join(WRITING), b"an interrupted wobble run left this\n");
        }
    }
    list
}

/// The key of `run.json` (see [`crate::output::write_run_json`]) that lists what wobble
/// wrote into the folder: the relative path of every file and folder but `run.json`.
pub const MANIFEST: &str = "files";

/// The marker in a temporary folder while its run writes (removed just before the swap).
const WRITING: &str = ".wobble-writing";

/// The marker of report folders written before manifests existed.
const LEGACY_REPORT_MARKER: &str = ".wobble-report";

/// Folders of a source tree that an output folder must never replace or live in.
const SOURCE_DIRS: [&str; 9] = [
    "crates", "docs", "src", "tests", "benches", "examples", ".git", ".ci", "target",
];

/// How many names a refusal lists.
const LIST: usize = 5;

/// An output folder written whole or not at all: everything goes into a temporary
/// sibling folder, which replaces `DIR` only when [`AtomicDir::commit`] is called. Dropped
/// without commit (an error), the temporary folder is removed and `DIR` is untouched;
/// killed, the temporary is removed by the next run into `DIR`. See the module doc.
pub struct AtomicDir {
    /// The path as the user gave it (for messages and the files printed).
    given: PathBuf,
    /// The absolute path of `DIR`.
    final_path: PathBuf,
    tmp: PathBuf,
    /// Holds the lock on `tmp` while this run lives.
    _lock: Option<File>,
    committed: bool,
}

impl AtomicDir {
    /// Check `path`, remove stale temporaries of killed runs, and open the locked temporary
    /// folder beside it. Refuses (see the module doc) before anything is written.
    pub fn begin(path: &Path) -> Result<Self> {
        let abs = absolute(path)?;
        let shown = shown_path(&path);
        let Some(name) = abs.file_name().map(|n| n.to_string_lossy().into_owned()) else {
            bail!(
                "output folder {shown} is the root of the file system; choose a folder of its own, e.g. --out ./out"
            );
        };
        let parent = abs.parent().map(Path::to_path_buf).unwrap_or_default();
        if std::fs::symlink_metadata(&abs).is_ok_and(|m| m.file_type().is_symlink()) {
            // a link that resolves is followed by `absolute`; this one does not: the swap at
            // the end would fail after all the work
            let to = std::fs::read_link(&abs)
                .map(|t| format!(" (to {})", shown_path(&t)))
                .unwrap_or_default();
            let why = match std::fs::metadata(&abs) {
                #[cfg(unix)]
                Err(e) if e.raw_os_error() == Some(rustix::io::Errno::LOOP.raw_os_error()) => {
                    "loops"
                }
                _ => "points to nothing",
            };
            bail!(
                "output path {shown} is a symbolic link{to} that {why}; remove the link or choose another --out"
            );
        }
        if abs.exists() && !abs.is_dir() {
            bail!("output path {shown} is a file, not a folder");
        }
        check_not_source(path, &abs)?;
        if let Ok(cwd) = std::env::current_dir().and_then(|c| c.canonicalize()) {
            if cwd.starts_with(&abs) {
                bail!(
                    "output folder {shown} is the current folder or holds it; wobble replaces an output folder as a whole, so choose a folder of its own, e.g. --out {}",
                    Path::new(path).join("out").display()
                );
            }
        }
        if abs.is_dir() {
            check_not_mount_point(path, &abs, &parent)?;
            check_only_wobble_files(path, &abs)?;
        }
        if let Some(file) = parent
            .ancestors()
            .find(|a| a.exists())
            .filter(|a| !a.is_dir())
        {
            bail!(
                "cannot create the output folder {shown}: {} is a file, not a folder",
                shown_path(&file)
            );
        }
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("cannot create the output folder {shown}"))?;
        let _guard = ParentLock::take(&parent);
        clean_stale(&parent, &name, &abs)?;
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if tmp.exists() {
            // our own PID's leftover of an earlier process (its lock is free: checked above)
            let _ = std::fs::remove_dir_all(&tmp);
        }
        std::fs::create_dir(&tmp).map_err(|e| create_error(&parent, path, e))?;
        live().push(tmp.clone());
        let lock = lock(&tmp, false).ok().flatten();
        std::fs::write(tmp.join(WRITING), b"a wobble run is writing this folder\n")
            .with_context(|| format!("cannot write into {}", shown_path(&tmp)))?;
        Ok(AtomicDir {
            given: path.to_path_buf(),
            final_path: abs,
            tmp,
            _lock: lock,
            committed: false,
        })
    }

    /// The temporary folder to write into.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// The output folder as the user gave it.
    pub fn given(&self) -> &Path {
        &self.given
    }

    /// Where a file written into [`AtomicDir::path`] will be once committed, under the
    /// path the user gave (paths outside the temporary folder are returned unchanged).
    pub fn final_of(&self, p: &Path) -> PathBuf {
        match p.strip_prefix(&self.tmp) {
            Ok(rel) => self.given.join(rel),
            Err(_) => p.to_path_buf(),
        }
    }

    /// [`AtomicDir::final_of`] of every path.
    pub fn finals(&self, files: &[PathBuf]) -> Vec<PathBuf> {
        files.iter().map(|p| self.final_of(p)).collect()
    }

    /// Write the manifest and swap the finished folder into place (the old one, which
    /// held only wobble's files, is removed). Returns the absolute path of the folder.
    pub fn commit(mut self) -> Result<PathBuf> {
        let _ = std::fs::remove_file(self.tmp.join(WRITING));
        let mut entries = Vec::new();
        walk(&self.tmp, Path::new(""), &mut entries)
            .with_context(|| format!("cannot list {}", shown_path(&self.tmp)))?;
        entries.retain(|e| e != RUN_FILE);
        let run = self.tmp.join(RUN_FILE);
        let mut doc = if run.exists() {
            let b = wobble::file::read_small(&run, wobble::file::MAX_INPUT_FILE)
                .with_context(|| format!("cannot read {}", shown_path(&run)))?;
            serde_json::from_slice(&b)
                .with_context(|| format!("{RUN_FILE} of {}", shown_path(&self.given)))?
        } else {
            serde_json::json!({})
        };
        let Some(obj) = doc.as_object_mut() else {
            bail!(
                "{RUN_FILE} of {} is not a JSON object",
                shown_path(&self.given)
            );
        };
        obj.insert(MANIFEST.into(), serde_json::json!(entries));
        crate::output::write_json(&run, &doc)?;
        let parent = self
            .final_path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let _guard = ParentLock::take(&parent);
        // no signal handler removes the temporary while it is swapped in
        let mut live = live();
        if !live.contains(&self.tmp) {
            bail!(
                "the run was interrupted; {} was left as it was",
                shown_path(&self.given)
            );
        }
        if let Ok(m) = self.final_path.metadata() {
            // the new folder keeps the old one's permissions
            let _ = std::fs::set_permissions(&self.tmp, m.permissions());
        }
        if self.final_path.is_dir() {
            // the folder may have gained files since the run began
            check_only_wobble_files(&self.given, &self.final_path).context(
                "the output folder changed while wobble was writing; the new outputs were discarded",
            )?;
            let old = swap_in(&self.tmp, &self.final_path)?;
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&self.tmp, &self.final_path).with_context(|| {
                format!("cannot move the outputs into {}", shown_path(&self.given))
            })?;
        }
        self.committed = true;
        live.retain(|t| t != &self.tmp);
        Ok(self.final_path.clone())
    }
}

impl Drop for AtomicDir {
    fn drop(&mut self) {
        if !self.committed {
            let mut live = live();
            live.retain(|t| t != &self.tmp);
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

/// Put `new` at `dest` (an existing folder); returns the path now holding the old folder.
fn swap_in(new: &Path, dest: &Path) -> Result<PathBuf> {
    #[cfg(any(target_os = "linux", target_os = "android"))]
    {
        use rustix::fs::{renameat_with, RenameFlags, CWD};
        if renameat_with(CWD, new, CWD, dest, RenameFlags::EXCHANGE).is_ok() {
            return Ok(new.to_path_buf());
        }
    }
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let old = dest.with_file_name(format!(".{name}.old-{}", std::process::id()));
    std::fs::rename(dest, &old)
        .with_context(|| format!("cannot move the old outputs {} aside", shown_path(&dest)))?;
    if let Err(e) = std::fs::rename(new, dest) {
        let _ = std::fs::rename(&old, dest);
        return Err(e)
            .with_context(|| format!("cannot move the outputs into {}", shown_path(&dest)));
    }
    Ok(old)
}

/// Refuse the root of a source tree and its source folders.
fn check_not_source(given: &Path, abs: &Path) -> Result<()> {
    let Some(root) = source_root(abs) else {
        return Ok(());
    };
    let rel = abs.strip_prefix(&root).unwrap_or(abs);
    let first = rel
        .components()
        .next()
        .map(|c| c.as_os_str().to_string_lossy().into_owned());
    match first {
        None => bail!(
            "output path {} is the source tree itself; choose e.g. {}/out",
            shown_path(&given),
            shown_path(&root)
        ),
        Some(f) if SOURCE_DIRS.contains(&f.as_str()) => bail!(
            "output path {} is inside the source tree ({}/{f}); choose e.g. {}/out",
            shown_path(&given),
            shown_path(&root),
            shown_path(&root)
        ),
        _ => Ok(()),
    }
}

/// A mount point (its own file system, like `/proc`) cannot be swapped.
fn check_not_mount_point(given: &Path, abs: &Path, parent: &Path) -> Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(a), Ok(p)) = (abs.metadata(), parent.metadata()) {
            if a.dev() != p.dev() {
                let kind = virtual_fs(abs).map_or(String::new(), |k| format!(", {k}"));
                bail!(
                    "output folder {} is a mount point (a file system of its own{kind}); wobble replaces an output folder as a whole, which cannot be done to a mount point: choose a folder of its own elsewhere",
                    shown_path(&given)
                );
            }
        }
    }
    let _ = (given, abs, parent);
    Ok(())
}

/// The kind of a virtual file system that holds no user files, if `p` is on one.
fn virtual_fs(p: &Path) -> Option<&'static str> {
    #[cfg(any(target_os = "linux", target_os = "android"))]
    {
        let t = rustix::fs::statfs(p).ok()?.f_type as i64;
        return match t {
            0x9fa0 => Some("the kernel's virtual proc file system"),
            0x6265_6572 => Some("the kernel's virtual sysfs"),
            0x1cd1 => Some("the kernel's virtual devpts"),
            0x2756_1373 | 0x6367_7270 => Some("the kernel's virtual cgroup file system"),
            _ => None,
        };
    }
    #[allow(unreachable_code)]
    {
        let _ = p;
        None
    }
}

/// The temporary folder could not be created in `parent`.
fn create_error(parent: &Path, given: &Path, e: std::io::Error) -> anyhow::Error {
    let why = match virtual_fs(parent) {
        Some(k) => format!("{} is on {k}, which cannot hold files", shown_path(&parent)),
        None => match e.kind() {
            std::io::ErrorKind::PermissionDenied => {
                format!("{} is not writable", shown_path(&parent))
            }
            _ => e.to_string(),
        },
    };
    anyhow::anyhow!(
        "cannot create a folder in {} (wobble writes the outputs there first, then swaps them into {}): {why}",
        shown_path(&parent),
        shown_path(&given)
    )
}

/// Refuse a folder holding anything that its manifest does not list.
fn check_only_wobble_files(given: &Path, abs: &Path) -> Result<()> {
    let read = |e| {
        anyhow::Error::new(e).context(format!(
            "cannot read the output folder {}",
            shown_path(&given)
        ))
    };
    let run = abs.join(RUN_FILE);
    let manifest = match std::fs::symlink_metadata(&run) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(read(e)),
        // a FIFO, a device or a huge file is refused at once, never read
        Ok(_) => Some(listed_files(
            &wobble::file::read_small(&run, wobble::file::MAX_INPUT_FILE).map_err(|e| {
                anyhow::Error::new(e).context(format!(
                    "refusing to replace {}: its {RUN_FILE} cannot be read",
                    shown_path(&given)
                ))
            })?,
        )),
    };
    let Some(known) = manifest.flatten() else {
        // not a wobble output folder: only an empty one may be replaced (its top level is
        // listed, never walked: it may be a home folder)
        let mut names: Vec<String> = std::fs::read_dir(abs)
            .map_err(read)?
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect();
        if names.is_empty() {
            return Ok(());
        }
        names.sort();
        if names
            .iter()
            .any(|n| n == LEGACY_REPORT_MARKER || n == RUN_FILE)
        {
            bail!(
                "refusing to replace {}: it was written by an older wobble that kept no list of its files (`{MANIFEST}` in {RUN_FILE}), so your own files there cannot be told from wobble's; delete the folder or choose another --out",
                shown_path(&given)
            );
        }
        bail!(
            "refusing to replace {}: it is not empty and is not a wobble output folder ({}); wobble replaces an output folder as a whole and never deletes files it did not write: choose another --out",
            shown_path(&given),
            listed(&names)
        );
    };
    let mut entries = Vec::new();
    walk(abs, Path::new(""), &mut entries).map_err(read)?;
    let foreign: Vec<String> = entries
        .into_iter()
        .filter(|e| e != RUN_FILE && !known.contains(e))
        .collect();
    if foreign.is_empty() {
        return Ok(());
    }
    bail!(
        "refusing to replace {}: it holds files wobble did not write ({}); wobble replaces an output folder as a whole and never deletes files it did not write: move them away or choose another --out",
        shown_path(&given),
        listed(&foreign)
    )
}

/// The [`MANIFEST`] of a `run.json`'s bytes (None: not JSON, or no list).
fn listed_files(run_json: &[u8]) -> Option<std::collections::HashSet<String>> {
    let v: serde_json::Value = serde_json::from_slice(run_json).ok()?;
    v.get(MANIFEST)?
        .as_array()?
        .iter()
        .map(|e| e.as_str().map(str::to_string))
        .collect()
}

/// "N: a, b, c, …" (at most [`LIST`] names).
fn listed(names: &[String]) -> String {
    let mut shown: Vec<&str> = names.iter().take(LIST).map(String::as_str).collect();
    if names.len() > LIST {
        shown.push("…");
    }
    let what = if names.len() == 1 { "entry" } else { "entries" };
    format!("{} {what}: {}", names.len(), shown.join(", "))
}

/// Every entry under `dir` (files, folders, links; links not followed) as a relative path
/// with `/` separators, depth first.
fn walk(dir: &Path, rel: &Path, out: &mut Vec<String>) -> std::io::Result<()> {
    let mut names: Vec<_> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.file_name()))
        .collect::<std::io::Result<_>>()?;
    names.sort();
    for n in names {
        let r = rel.join(&n);
        out.push(r.to_string_lossy().replace('\\', "/"));
        let p = dir.join(&n);
        if std::fs::symlink_metadata(&p)?.is_dir() {
            walk(&p, &r, out)?;
        }
    }
    Ok(())
}

/// Remove the temporaries of `.NAME.tmp-*` / `.NAME.old-*` whose run is dead (lock free),
/// putting an old folder back if its run died between the two renames of a swap. A
/// temporary whose lock is held is another live run: refused, naming it.
fn clean_stale(parent: &Path, name: &str, abs: &Path) -> Result<()> {
    let Ok(rd) = std::fs::read_dir(parent) else {
        return Ok(());
    };
    let (tmp_prefix, old_prefix) = (format!(".{name}.tmp-"), format!(".{name}.old-"));
    let mut olds = Vec::new();
    for e in rd.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        let (is_old, pid) = if let Some(p) = n.strip_prefix(&tmp_prefix) {
            (false, p.to_string())
        } else if let Some(p) = n.strip_prefix(&old_prefix) {
            (true, p.to_string())
        } else {
            continue;
        };
        if pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        let p = e.path();
        if !std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_dir()) {
            continue;
        }
        match lock(&p, true) {
            Ok(None) if !is_old => bail!(
                "another wobble run (process {pid}) is writing {}; wait for it to finish, or choose another --out",
                shown_path(&abs)
            ),
            _ => {}
        }
        if is_old {
            olds.push(p);
        } else if is_ours(&p) {
            std::fs::remove_dir_all(&p).with_context(|| {
                format!(
                    "cannot remove the stale temporary folder {} of a killed run",
                    shown_path(&p)
                )
            })?;
        }
    }
    for old in olds {
        if !abs.exists() {
            // killed between the two renames of a swap: the old outputs go back
            std::fs::rename(&old, abs).with_context(|| {
                format!(
                    "cannot put {} back to {}",
                    shown_path(&old),
                    shown_path(&abs)
                )
            })?;
        } else if is_ours(&old) {
            std::fs::remove_dir_all(&old).with_context(|| {
                format!(
                    "cannot remove the stale folder {} of a killed run",
                    shown_path(&old)
                )
            })?;
        }
    }
    Ok(())
}

/// A temporary that wobble made: it holds the writing marker, a manifest, or nothing.
fn is_ours(p: &Path) -> bool {
    p.join(WRITING).exists()
        || p.join(RUN_FILE).exists()
        || p.join(LEGACY_REPORT_MARKER).exists()
        || std::fs::read_dir(p).is_ok_and(|mut d| d.next().is_none())
}

/// Lock the folder `dir` exclusively: `Ok(Some(file))` holds the lock until dropped;
/// `Ok(None)` when `try_only` and another process holds it. No locking where the platform
/// has none (`Ok(None)` with `try_only` false is never returned there: the lock is absent).
fn lock(dir: &Path, try_only: bool) -> std::io::Result<Option<File>> {
    let f = File::open(dir)?;
    #[cfg(unix)]
    {
        use rustix::fs::{flock, FlockOperation};
        let op = if try_only {
            FlockOperation::NonBlockingLockExclusive
        } else {
            FlockOperation::LockExclusive
        };
        match flock(&f, op) {
            Ok(()) => Ok(Some(f)),
            Err(e) if e == rustix::io::Errno::WOULDBLOCK => Ok(None),
            Err(e) => Err(e.into()),
        }
    }
    #[cfg(not(unix))]
    {
        let _ = try_only;
        Ok(Some(f))
    }
}

/// A short lock on the parent folder: the scan for stale temporaries, the creation of
/// ours and the swap are one step among wobble processes (none sees another's temporary
/// before it is locked). Best effort: a parent that cannot be opened is not locked.
struct ParentLock(#[allow(dead_code)] Option<File>);

impl ParentLock {
    fn take(parent: &Path) -> Self {
        ParentLock(lock(parent, false).ok().flatten())
    }
}

fn absolute(p: &Path) -> Result<PathBuf> {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()?.join(p)
    };
    // canonicalise the deepest existing ancestor, keep the rest (`..` and `.` resolved)
    let mut existing = abs.clone();
    let mut tail = Vec::new();
    while !existing.exists() {
        match (existing.file_name(), existing.parent()) {
            (Some(n), Some(parent)) => {
                tail.push(n.to_os_string());
                existing = parent.to_path_buf();
            }
            _ => break,
        }
    }
    let mut out = existing.canonicalize().unwrap_or(existing);
    for n in tail.into_iter().rev() {
        out.push(n);
    }
    // a path ending in `..` or `.` (e.g. `out/..`) names its folder
    Ok(out.canonicalize().unwrap_or(out))
}

/// The root of the source tree containing `p`: the nearest ancestor with a workspace
/// Cargo.toml or a .git folder.
fn source_root(p: &Path) -> Option<PathBuf> {
    let mut cur = Some(p);
    while let Some(d) = cur {
        if d.join(".git").exists()
            || std::fs::read_to_string(d.join("Cargo.toml"))
                .is_ok_and(|s| s.contains("[workspace]"))
        {
            return Some(d.to_path_buf());
        }
        cur = d.parent();
    }
    None
}
