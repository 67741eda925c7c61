//! Output folders and files: every file is written whole or not at all.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// Make sure `dir` is a folder we may write into (create it if missing). A path that is a
/// file is an error.
pub fn prepare_dir(dir: &Path) -> Result<PathBuf> {
    if dir.exists() && !dir.is_dir() {
        bail!("output path {} is a file, not a folder", dir.display());
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output folder {}", dir.display()))?;
    let probe = dir.join(".wobble-write-test");
    std::fs::write(&probe, b"")
        .with_context(|| format!("output folder {} is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(dir.to_path_buf())
}

/// Write bytes atomically (temporary file in the same folder, then rename).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    wobble_plot::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// A CSV table: header and rows of numbers (NaN is written as an empty field).
pub fn csv_bytes(header: &[&str], columns: &[&[f64]]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    let n = columns.iter().map(|c| c.len()).max().unwrap_or(0);
    for i in 0..n {
        let row: Vec<String> = columns
            .iter()
            .map(|c| match c.get(i) {
                Some(v) if v.is_finite() => format!("{v:.12e}"),
                _ => String::new(),
            })
            .collect();
        w.write_record(&row)?;
    }
    Ok(w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))?)
}
