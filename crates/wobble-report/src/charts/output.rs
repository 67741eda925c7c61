//! Writing charts: figures, sweep grids (CSV + JSON metadata), tables and comparisons.
//! Every file is written to a temporary file in the same folder and renamed into place,
//! so a reader never sees a half-written file and a failure leaves none behind.
//!
//! Grids are CSV, encoded in parallel in batches of rows (memory stays bounded): one line per point,
//! `x,y,verdict,abscissa,unstable`, x fastest. A 1000 × 1000 grid is ≈ 50 MB and takes
//! well under a second to write; CSV is read by every tool (numpy, pandas, gnuplot, a
//! spreadsheet) without a schema, which a binary format would need. Floats are written
//! in Rust's shortest round-trip form, so the bytes are the same for the same grid.

use super::common::{axis_label, ChartOutput, NamedGrid, Table};
use crate::columnar::{table_columns, write_parquet, Column, TableFormat};
use crate::output::{
    csv_num as fmt, json_num as num, prepare_dir, save_figure, write_json, write_with,
};
use anyhow::Result;
use serde_json::{json, Value};
use std::io::Write;
use std::path::{Path, PathBuf};
use wobble::sweep::{SweepGrid, VERSION};

/// The CSV of a grid: header `X,Y,verdict,abscissa,unstable` with the parameter keys as
/// `X`, `Y`; one line per point, x fastest.
///
/// Encoded in parallel, [`ROWS_PER_BATCH`] grid rows at a time ([`wobble::executor::map`],
/// one row per task, the rows put back in order, so the bytes do not depend on the number
/// of threads), each batch then written while memory stays bounded. The x values are
/// formatted once per column and the y value once per row; only the abscissa and the
/// count are formatted per point, straight into the batch's buffer.
pub fn write_grid_csv(w: &mut impl Write, g: &SweepGrid) -> std::io::Result<()> {
    writeln!(
        w,
        "{},{},verdict,abscissa,unstable",
        g.spec.x.key, g.spec.y.key
    )?;
    let xs: Vec<String> = g.spec.x.values().into_iter().map(fmt).collect();
    let ny = g.ny();
    for first in (0..ny).step_by(ROWS_PER_BATCH) {
        let rows = ROWS_PER_BATCH.min(ny - first);
        let encoded = wobble::executor::map(rows, &|k| encode_grid_row(g, &xs, first + k));
        for row in encoded {
            w.write_all(&row?)?;
        }
    }
    Ok(())
}

/// Grid rows encoded together by [`write_grid_csv`] (1000 × 64 points ≈ 5 MB of CSV).
pub const ROWS_PER_BATCH: usize = 64;

/// The CSV lines of grid row `j`, with the x values `xs` already formatted.
fn encode_grid_row(g: &SweepGrid, xs: &[String], j: usize) -> std::io::Result<Vec<u8>> {
    let y = fmt(g.spec.y.value(j));
    let mut out = Vec::with_capacity(xs.len() * (y.len() + 48));
    for (i, x) in xs.iter().enumerate() {
        let c = g.cell(i, j);
        out.extend_from_slice(x.as_bytes());
        out.push(b',');
        out.extend_from_slice(y.as_bytes());
        out.push(b',');
        out.extend_from_slice(c.verdict_name().as_bytes());
        out.push(b',');
        // csv_num without the String: shortest round trip, empty for NaN
        if !c.abscissa.is_nan() {
            write!(out, "{}", c.abscissa)?;
        }
        out.push(b',');
        if let Some(n) = c.unstable {
            write!(out, "{n}")?;
        }
        out.push(b'\n');
    }
    Ok(out)
}

/// The JSON metadata of a grid.
pub fn grid_metadata(g: &SweepGrid, csv_name: &str, caption: &str) -> Value {
    let axis = |a: &wobble::sweep::SweepAxis| {
        json!({"key": a.key, "label": axis_label(&a.key), "min": num(a.min), "max": num(a.max),
               "points": a.points, "step": num(a.step())})
    };
    let counts: serde_json::Map<String, Value> = g
        .verdict_counts()
        .into_iter()
        .map(|(k, n)| (k.to_string(), n.into()))
        .collect();
    let method = if g.spec.model == wobble::ModelKind::DelayedPd && !g.spec.abscissa {
        "quasi-polynomial (3.4.8): unstable roots by the argument principle (count_unstable); \
         statically against dynamically unstable from D(0) and a certified search of D on the \
         real half-line with count_right_of (classify_quasi_count; the rightmost root where \
         that is not conclusive); abscissa not computed (wobble chart --abscissa) except \
         |d̃| ≥ 1: essentially unstable with abscissa ln|d̃|/τ; τ = 0 as the PD model"
    } else if g.spec.model == wobble::ModelKind::DelayedPd {
        "quasi-polynomial (3.4.8): unstable roots by the argument principle (count_unstable), \
         spectral abscissa by the certified rightmost root (rightmost_root, warm-started along \
         each row); |d̃| ≥ 1 essentially unstable with abscissa ln|d̃|/τ; τ = 0 as the PD model"
    } else {
        "roots of the characteristic polynomial det(λI − J) of the model's Jacobian"
    };
    json!({
        "wobble_version": VERSION,
        "caption": caption,
        "csv": csv_name,
        "model": g.spec.model.name(),
        "x": axis(&g.spec.x),
        "y": axis(&g.spec.y),
        "points": g.cells.len(),
        "order": "row-major: x varies fastest; line 2 + j·nx + i holds node (i, j)",
        "columns": {
            g.spec.x.key.clone(): "x value",
            g.spec.y.key.clone(): "y value",
            "verdict": "asymptotically-stable | marginally-stable | statically-unstable | dynamically-unstable | essentially-unstable | undecided",
            "abscissa": if g.spec.computes_abscissa() {
                "spectral abscissa sup Re λ [1/s] (empty when undecided)"
            } else {
                "spectral abscissa sup Re λ [1/s], not computed: empty except for essentially unstable points (ln|d̃|/τ)"
            },
            "unstable": "number of roots with Re λ > 0 (empty: a root on the imaginary axis, infinitely many, or undecided)"
        },
        "parameters": serde_json::to_value(g.spec.base).unwrap_or(Value::Null),
        "swept": [g.spec.x.key, g.spec.y.key],
        "computed": if g.spec.computes_abscissa() {
            json!([g.spec.x.key, g.spec.y.key, "verdict", "abscissa", "unstable"])
        } else {
            json!([g.spec.x.key, g.spec.y.key, "verdict", "unstable"])
        },
        "verdict_counts": counts,
        "method": method,
    })
}

/// The columns of a grid's CSV, typed (x, y, abscissa `f64`; verdict a dictionary string;
/// unstable a nullable `i32`), same names and order, x fastest.
pub fn grid_columns(g: &SweepGrid) -> Vec<Column> {
    let (nx, ny) = (g.spec.x.points, g.ny());
    let xs = g.spec.x.values();
    let n = nx * ny;
    let (mut x, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let (mut verdict, mut abscissa, mut unstable) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for j in 0..ny {
        let yj = g.spec.y.value(j);
        for (i, xi) in xs.iter().enumerate() {
            let c = g.cell(i, j);
            x.push(*xi);
            y.push(yj);
            verdict.push(c.verdict_name().to_string());
            abscissa.push(c.abscissa);
            unstable.push(c.unstable.map(|k| i32::try_from(k).unwrap_or(i32::MAX)));
        }
    }
    vec![
        Column::f64(g.spec.x.key.as_str(), x),
        Column::f64(g.spec.y.key.as_str(), y),
        Column::str("verdict", verdict),
        Column::f64("abscissa", abscissa),
        Column::i32("unstable", unstable),
    ]
}

/// Write one grid as `DIR/STEM.csv` and `DIR/STEM.json`.
pub fn write_grid(dir: &Path, ng: &NamedGrid) -> Result<Vec<PathBuf>> {
    write_grid_as(dir, ng, TableFormat::Csv)
}

/// Write one grid as `DIR/STEM.csv` or `DIR/STEM.parquet`, and `DIR/STEM.json`.
pub fn write_grid_as(dir: &Path, ng: &NamedGrid, format: TableFormat) -> Result<Vec<PathBuf>> {
    let data = dir.join(format!("{}.{}", ng.name, format.ext()));
    match format {
        TableFormat::Csv => write_with(&data, |w| write_grid_csv(w, &ng.grid))?,
        TableFormat::Parquet => write_parquet(&data, &grid_columns(&ng.grid))?,
    }
    let name = format!("{}.{}", ng.name, format.ext());
    let mut meta = grid_metadata(&ng.grid, &name, &ng.caption);
    if format == TableFormat::Parquet {
        if let Some(m) = meta.as_object_mut() {
            m.remove("csv");
            m.insert("parquet".into(), name.into());
            m.insert(
                "order".into(),
                "row-major: x varies fastest; row j·nx + i holds node (i, j)".into(),
            );
        }
    }
    let js = dir.join(format!("{}.json", ng.name));
    write_json(&js, &meta)?;
    Ok(vec![data, js])
}

/// Tables with at least this many rows follow `--format parquet`; shorter ones (curve
/// points, a few crossings) stay CSV.
pub const PARQUET_TABLE_ROWS: usize = 10_000;

fn write_table(dir: &Path, t: &Table, format: TableFormat) -> Result<PathBuf> {
    if format == TableFormat::Parquet && t.rows.len() >= PARQUET_TABLE_ROWS {
        let path = dir.join(format!("{}.parquet", t.name));
        write_parquet(&path, &table_columns(t))?;
        return Ok(path);
    }
    let path = dir.join(format!("{}.csv", t.name));
    write_with(&path, |w| {
        writeln!(w, "{}", t.header.join(","))?;
        for row in &t.rows {
            let cells: Vec<String> = row.iter().map(|x| x.csv()).collect();
            writeln!(w, "{}", cells.join(","))?;
        }
        Ok(())
    })?;
    Ok(path)
}

/// Write everything of a chart into `dir`: `NAME.svg`, `NAME.png`, the grids, the tables
/// and `NAME.json` (caption, files, comparisons). Returns the files written.
pub fn write(out: &ChartOutput, dir: &Path) -> Result<Vec<PathBuf>> {
    write_as(out, dir, TableFormat::Csv)
}

/// [`write()`] with the grids (and tables of at least `PARQUET_TABLE_ROWS` rows) as CSV or
/// Parquet.
pub fn write_as(out: &ChartOutput, dir: &Path, format: TableFormat) -> Result<Vec<PathBuf>> {
    prepare_dir(dir)?;
    let mut files = Vec::new();
    for g in &out.grids {
        files.extend(write_grid_as(dir, g, format)?);
    }
    for t in &out.tables {
        files.push(write_table(dir, t, format)?);
    }
    files.extend(save_figure(&out.figure, dir, &out.name)?);
    let compared: Vec<Value> = out
        .compared
        .iter()
        .map(|c| {
            json!({"quantity": c.quantity, "ours": c.ours.json(), "reference": c.thesis.json(),
                   "source": c.source, "relative_difference": num(c.signed_rel_diff())})
        })
        .collect();
    let summary = dir.join(format!("{}.json", out.name));
    let names: Vec<String> = files
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    let mut doc = json!({
        "figure": out.name,
        "caption": out.caption,
        "wobble_version": VERSION,
        "files": names,
        "compared": compared,
    });
    // what the verdicts mean beyond the linear analysis (torque limits), when anything
    let notes = out.notes();
    if !notes.is_empty() {
        doc["notes"] = json!(notes);
    }
    write_json(&summary, &doc)?;
    files.push(summary);
    Ok(files)
}
