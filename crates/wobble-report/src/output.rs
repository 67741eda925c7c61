//! Output folders and files: every file is written whole or not at all.

use anyhow::{bail, Context, Result};
use serde_json::Value;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Make sure `dir` is a folder we may write into (create it and its parents if missing).
/// A path that is a file, or a folder that cannot be created or written, is an error. The
/// one output-folder helper of the CLI and the report.
pub fn prepare_dir(dir: &Path) -> Result<PathBuf> {
    if dir.exists() && !dir.is_dir() {
        bail!("output path {} is a file, not a folder", dir.display());
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let probe = dir.join(format!(".wobble-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("the output folder {} is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(dir.to_path_buf())
}

/// Write bytes atomically (temporary file in the same folder, then rename).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    Ok(wobble_plot::write_atomic(path, bytes)?)
}

/// Write `path` atomically, streaming through `fill` (see [`wobble_plot::write_atomic_with`]).
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<()> {
    Ok(wobble_plot::write_atomic_with(path, fill)?)
}

/// Write `value` as pretty JSON with a final newline, atomically.
pub fn write_json(path: &Path, value: &Value) -> Result<()> {
    write_with(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        writeln!(w)
    })
}

/// A number as JSON: non-finite values (which JSON cannot hold) become `null`. The one
/// JSON number helper.
pub fn json_num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// A number as a CSV field: Rust's shortest round-trip form (`0.1`, `1e-7`, `inf`), empty
/// for NaN. The one number format of every CSV wobble writes: reading a field back gives
/// the same `f64`, and the same number always gives the same bytes.
pub fn csv_num(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

/// A CSV table given by columns of numbers (a shorter column leaves its later fields
/// empty), numbers by [`csv_num`].
pub fn csv_bytes(header: &[&str], columns: &[&[f64]]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    let n = columns.iter().map(|c| c.len()).max().unwrap_or(0);
    for i in 0..n {
        let row: Vec<String> = columns
            .iter()
            .map(|c| c.get(i).map_or(String::new(), |v| csv_num(*v)))
            .collect();
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// The resolved parameters as one flat JSON object: `case`, `model`, every parameter key,
/// `spring`, the initial conditions and every dimensionless group — the object
/// `wobble params --json` prints, and the `parameters` of every `run.json`.
pub fn params_json(p: &wobble::Params, model: wobble::ModelKind, case: Option<&str>) -> Value {
    use wobble::params::{INITIAL_KEYS, KEYS};
    let num = |v: Option<f64>| v.map_or(Value::Null, json_num);
    let mut obj = serde_json::Map::new();
    obj.insert("case".into(), case.map_or(Value::Null, Value::from));
    obj.insert("model".into(), model.name().into());
    for k in KEYS {
        obj.insert(k.into(), num(p.get(k)));
    }
    obj.insert("spring".into(), p.spring.name().into());
    for k in INITIAL_KEYS {
        obj.insert(k.into(), num(p.get(k)));
    }
    for (k, v) in wobble::Groups::new(p).entries() {
        obj.insert(k.into(), num(v));
    }
    Value::Object(obj)
}

/// The name of the provenance file every output folder gets.
pub const RUN_FILE: &str = "run.json";

/// Write `DIR/run.json`, atomically: what produced the folder — `command` (the
/// subcommand), `command_line` (the program's arguments, [`std::env::args`]),
/// `wobble_version`, `model` and `parameters` (from [`params_json`], or null when the
/// command uses several parameter sets, e.g. the thesis's figures), and `options` (every
/// resolved option, defaults included). The one provenance helper of every command.
pub fn write_run_json(
    dir: &Path,
    command: &str,
    parameters: Option<Value>,
    options: Value,
) -> Result<PathBuf> {
    let model = parameters
        .as_ref()
        .and_then(|p| p.get("model").cloned())
        .unwrap_or(Value::Null);
    let doc = serde_json::json!({
        "command": command,
        "command_line": std::env::args().collect::<Vec<_>>(),
        "wobble_version": wobble::sweep::VERSION,
        "model": model,
        "parameters": parameters.unwrap_or(Value::Null),
        "options": options,
    });
    let path = dir.join(RUN_FILE);
    write_json(&path, &doc)?;
    Ok(path)
}

/// Width in CSS px at which the report shows a figure: the page's `max-width: 1100px`
/// less its 1 em (16 px) padding on each side (`figure img { max-width: 100% }`).
pub const DISPLAY_WIDTH: f64 = 1068.0;
/// Smallest tick-label size, in CSS px as shown at [`DISPLAY_WIDTH`] (issue 20: ~11 px).
pub const MIN_DISPLAY_FONT: f64 = 11.0;
/// Widest PNG written (issue 20): the page shows at most [`DISPLAY_WIDTH`] px, so 1600 px
/// still serves a 1.5× screen; the SVG keeps the full size for print.
pub const PNG_MAX_WIDTH: u32 = 1600;

/// `fig` as the report shows it: tick labels (and all text, which scales from them) at
/// least [`MIN_DISPLAY_FONT`] px when the figure is scaled to [`DISPLAY_WIDTH`], and the
/// PNG at most [`PNG_MAX_WIDTH`] px wide.
pub fn for_display(fig: &wobble_plot::Figure) -> wobble_plot::Figure {
    let shown = (fig.width as f64).min(DISPLAY_WIDTH);
    let min_fs = MIN_DISPLAY_FONT * fig.width as f64 / shown;
    let mut f = fig.clone();
    f.font_size = f.font_size.max(min_fs);
    f.png_max_width(PNG_MAX_WIDTH)
}

/// Save `fig` as `DIR/STEM.svg` and `DIR/STEM.png` (atomically) as the report shows it
/// ([`for_display`]); returns the two paths.
pub fn save_figure(fig: &wobble_plot::Figure, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
    wobble_plot::save(&for_display(fig), dir.join(stem), wobble_plot::Format::Both)
        .with_context(|| format!("cannot save the figure {stem}"))
}

/// The marker file that identifies a folder written by `wobble reproduce`.
pub const REPORT_MARKER: &str = ".wobble-report";

/// Folders of a source tree that a report must never replace or live in.
const SOURCE_DIRS: [&str; 9] = [
    "crates", "docs", "src", "tests", "benches", "examples", ".git", ".ci", "target",
];

/// A report folder written whole or not at all: everything goes into a temporary sibling
/// folder, which replaces the old one only when [`AtomicDir::commit`] is called. Dropped
/// without commit, the temporary folder is removed and the old report is untouched.
pub struct AtomicDir {
    final_path: PathBuf,
    tmp: PathBuf,
    committed: bool,
}

impl AtomicDir {
    /// Check `path` and open a temporary folder beside it.
    pub fn begin(path: &Path) -> Result<Self> {
        if path.exists() && !path.is_dir() {
            bail!("output path {} is a file, not a folder", path.display());
        }
        if path.is_dir() {
            let mut entries = std::fs::read_dir(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            let non_empty = entries.next().is_some();
            if non_empty && !path.join(REPORT_MARKER).exists() {
                bail!(
                    "refusing to replace {}: it is not empty and not a wobble report (no {REPORT_MARKER} marker); choose another --out",
                    path.display()
                );
            }
        }
        let abs = absolute(path)?;
        if let Some(root) = source_root(&abs) {
            let rel = abs.strip_prefix(&root).unwrap_or(&abs);
            let first = rel
                .components()
                .next()
                .map(|c| c.as_os_str().to_string_lossy().into_owned());
            match first {
                None => bail!(
                    "output path {} is the source tree itself; choose e.g. {}/report",
                    path.display(),
                    root.display()
                ),
                Some(f) if SOURCE_DIRS.contains(&f.as_str()) => bail!(
                    "output path {} is inside the source tree ({}/{f}); choose e.g. {}/report",
                    path.display(),
                    root.display(),
                    root.display()
                ),
                _ => {}
            }
        }
        let parent = abs
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
        let name = abs
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "report".into());
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if tmp.exists() {
            let _ = std::fs::remove_dir_all(&tmp);
        }
        std::fs::create_dir(&tmp)
            .with_context(|| format!("cannot write into {} (is it writable?)", parent.display()))?;
        std::fs::write(tmp.join(REPORT_MARKER), b"written by wobble reproduce\n")?;
        Ok(AtomicDir {
            final_path: abs,
            tmp,
            committed: false,
        })
    }

    /// The temporary folder to write into.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// Move the finished report into place (replacing the old report).
    pub fn commit(mut self) -> Result<PathBuf> {
        let old = self.final_path.with_file_name(format!(
            ".{}.old-{}",
            self.final_path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            std::process::id()
        ));
        let had_old = self.final_path.exists();
        if had_old {
            std::fs::rename(&self.final_path, &old).with_context(|| {
                format!(
                    "cannot move the old report {} aside",
                    self.final_path.display()
                )
            })?;
        }
        if let Err(e) = std::fs::rename(&self.tmp, &self.final_path) {
            if had_old {
                let _ = std::fs::rename(&old, &self.final_path);
            }
            return Err(e).with_context(|| {
                format!("cannot move the report into {}", self.final_path.display())
            });
        }
        if had_old {
            let _ = std::fs::remove_dir_all(&old);
        }
        self.committed = true;
        Ok(self.final_path.clone())
    }
}

impl Drop for AtomicDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

fn absolute(p: &Path) -> Result<PathBuf> {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()?.join(p)
    };
    // canonicalise the deepest existing ancestor, keep the rest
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
    Ok(out)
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

/// Write `STEM.csv`, the figure as `STEM.svg`/`STEM.png` and `STEM.json` (the metadata with
/// the list of files written) into `dir`, each atomically; returns the files.
pub fn write_csv_figure_json(
    dir: &Path,
    stem: &str,
    csv: &[u8],
    fig: &wobble_plot::Figure,
    meta: Value,
) -> Result<Vec<PathBuf>> {
    write_table_figure_json(
        dir,
        stem,
        &crate::columnar::Table::Csv(csv.to_vec()),
        fig,
        meta,
    )
}

/// Write the table as `STEM.csv` or `STEM.parquet`, the figure as `STEM.svg`/`STEM.png`
/// and `STEM.json` (the metadata with the list of files written) into `dir`, each
/// atomically; returns the files.
pub fn write_table_figure_json(
    dir: &Path,
    stem: &str,
    table: &crate::columnar::Table,
    fig: &wobble_plot::Figure,
    mut meta: Value,
) -> Result<Vec<PathBuf>> {
    let dir = prepare_dir(dir)?;
    let mut files = vec![table.write(&dir, stem)?];
    files.extend(save_figure(fig, &dir, stem)?);
    let j = dir.join(format!("{stem}.json"));
    meta["files"] = serde_json::json!(files
        .iter()
        .map(|p| p.file_name().map(|n| n.to_string_lossy().to_string()))
        .collect::<Vec<_>>());
    write_file(&j, serde_json::to_string_pretty(&meta)?.as_bytes())?;
    files.push(j);
    Ok(files)
}

/// The paths of `files` with extension `ext`, relative to `root` (for links in the report).
pub fn relative(files: &[PathBuf], root: &Path, ext: &str) -> Vec<String> {
    files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .map(|p| {
            p.strip_prefix(root)
                .map(|r| r.display().to_string())
                .unwrap_or_default()
        })
        .collect()
}
