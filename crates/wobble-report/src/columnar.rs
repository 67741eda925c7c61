//! Columnar tables: the Parquet twin of the CSV files (grids, trajectories, basin maps),
//! which pandas (`pd.read_parquet`), polars and xarray (through pandas) open natively.
//!
//! A table is a list of typed [`Column`]s with the same names as the CSV header. Numbers
//! are `DOUBLE` (a CSV's empty field, NaN, is a null), counts `INT32` (nullable), names
//! such as verdicts and status UTF-8 strings with dictionary encoding. Pages are Zstandard
//! compressed; high-cardinality numbers use the byte-stream-split encoding. Written through parquet's low-level column writer (no Arrow), atomically
//! like every output: a temporary file in the same folder, renamed into place.

use crate::output::write_with;
use anyhow::{bail, Context, Result};
use parquet::basic::{
    Compression, Encoding, LogicalType, Repetition, Type as PhysicalType, ZstdLevel,
};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int32Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::{ColumnPath, Type};
use std::path::Path;
use std::sync::Arc;

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Numbers; NaN is written as a null (as the CSV writes an empty field).
    F64(Vec<f64>),
    /// Integers; `None` is a null (an empty CSV field).
    I32(Vec<Option<i32>>),
    /// Names (verdicts, status), dictionary-encoded.
    Str(Vec<String>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::I32(v) => v.len(),
            Values::Str(v) => v.len(),
        }
    }
}

/// One named column of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The column's name, as in the CSV header.
    pub name: String,
    /// Its values.
    pub values: Values,
}

impl Column {
    /// A column of numbers.
    pub fn f64(name: impl Into<String>, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            values: Values::F64(values),
        }
    }
    /// A column of (nullable) integers.
    pub fn i32(name: impl Into<String>, values: Vec<Option<i32>>) -> Self {
        Self {
            name: name.into(),
            values: Values::I32(values),
        }
    }
    /// A column of names.
    pub fn str(name: impl Into<String>, values: Vec<String>) -> Self {
        Self {
            name: name.into(),
            values: Values::Str(values),
        }
    }
}

/// The output format of grids and trajectories (`--format csv|parquet`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TableFormat {
    /// Comma-separated text (the default): readable by every tool without a schema.
    #[default]
    Csv,
    /// Apache Parquet: typed columns, compressed, ≈ 5–10× smaller than CSV.
    Parquet,
}

impl TableFormat {
    /// Parse `csv` or `parquet`; anything else is a one-line error.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "csv" => Ok(Self::Csv),
            "parquet" => Ok(Self::Parquet),
            other => bail!("--format {other}: unknown format; allowed: csv, parquet"),
        }
    }
    /// The file extension (`csv` or `parquet`).
    pub fn ext(self) -> &'static str {
        match self {
            Self::Csv => "csv",
            Self::Parquet => "parquet",
        }
    }
}

/// The Zstandard level of every page (speed against size: 3 is zstd's default).
const ZSTD_LEVEL: i32 = 3;

/// Whether a column has at most 1/8 as many distinct values (bit patterns) as rows (then
/// a dictionary). Counted in one pass, stopping as soon as the count passes the limit (it
/// only grows): the answer of sorting and counting every value, without the sort.
fn few_distinct(v: &[f64]) -> bool {
    let mut seen = std::collections::HashSet::new();
    for x in v {
        if seen.insert(x.to_bits()) && seen.len() * 8 > v.len() {
            return false;
        }
    }
    true
}

fn schema(columns: &[Column]) -> Result<Type> {
    let fields = columns
        .iter()
        .map(|c| {
            let b = match &c.values {
                Values::F64(_) => Type::primitive_type_builder(&c.name, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::OPTIONAL),
                Values::I32(_) => Type::primitive_type_builder(&c.name, PhysicalType::INT32)
                    .with_repetition(Repetition::OPTIONAL),
                Values::Str(_) => Type::primitive_type_builder(&c.name, PhysicalType::BYTE_ARRAY)
                    .with_repetition(Repetition::REQUIRED)
                    .with_logical_type(Some(LogicalType::String)),
            };
            Ok(Arc::new(b.build()?))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Type::group_type_builder("schema")
        .with_fields(fields)
        .build()?)
}

/// How many distinct names of a string column share one buffer each (looked up by a scan).
const NAMES_SHARED: usize = 16;

/// The Parquet bytes of a table written into `w` (one row group).
pub fn write_parquet_to<W: std::io::Write + Send>(w: W, columns: &[Column]) -> Result<()> {
    let n = columns.first().map_or(0, |c| c.values.len());
    if let Some(c) = columns.iter().find(|c| c.values.len() != n) {
        bail!(
            "parquet table: column {} has {} values, the first has {n}",
            c.name,
            c.values.len()
        );
    }
    let mut props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::try_new(ZSTD_LEVEL)?))
        .set_created_by(format!("wobble {}", wobble::sweep::VERSION));
    for c in columns {
        // numbers with few distinct values (axes) compress best as a dictionary; the
        // others (abscissae, trajectories) as split bytes, whose exponent and leading
        // mantissa bytes repeat and so compress well.
        if let Values::F64(v) = &c.values {
            if !few_distinct(v) {
                let path = ColumnPath::from(c.name.as_str());
                props = props
                    .set_column_dictionary_enabled(path.clone(), false)
                    .set_column_encoding(path, Encoding::BYTE_STREAM_SPLIT);
            }
        }
    }
    let props = props.build();
    let mut fw = SerializedFileWriter::new(w, Arc::new(schema(columns)?), Arc::new(props))?;
    let mut rg = fw.next_row_group()?;
    for c in columns {
        let mut cw = rg
            .next_column()?
            .context("parquet: fewer column writers than columns")?;
        match &c.values {
            Values::F64(v) => {
                let def: Vec<i16> = v.iter().map(|x| i16::from(!x.is_nan())).collect();
                let vals: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
                cw.typed::<DoubleType>()
                    .write_batch(&vals, Some(&def), None)?;
            }
            Values::I32(v) => {
                let def: Vec<i16> = v.iter().map(|x| i16::from(x.is_some())).collect();
                let vals: Vec<i32> = v.iter().flatten().copied().collect();
                cw.typed::<Int32Type>()
                    .write_batch(&vals, Some(&def), None)?;
            }
            Values::Str(v) => {
                // one buffer per distinct name (a column holds a handful: verdicts,
                // status), shared by its rows, instead of a copy per row; past
                // NAMES_SHARED distinct names each further one is copied
                let mut names: Vec<(&str, ByteArray)> = Vec::new();
                let vals: Vec<ByteArray> = v
                    .iter()
                    .map(|s| match names.iter().find(|(n, _)| *n == s.as_str()) {
                        Some((_, b)) => b.clone(),
                        None => {
                            let b = ByteArray::from(s.as_str());
                            if names.len() < NAMES_SHARED {
                                names.push((s.as_str(), b.clone()));
                            }
                            b
                        }
                    })
                    .collect();
                cw.typed::<ByteArrayType>().write_batch(&vals, None, None)?;
            }
        }
        cw.close()?;
    }
    rg.close()?;
    fw.close()?;
    Ok(())
}

/// Write a table as a Parquet file at `path`, atomically.
pub fn write_parquet(path: &Path, columns: &[Column]) -> Result<()> {
    let mut err = None;
    write_with(path, |w| {
        write_parquet_to(&mut *w, columns).map_err(|e| {
            let msg = format!("{e:#}");
            err = Some(e);
            std::io::Error::other(msg)
        })
    })
    .with_context(|| format!("cannot write {}", path.display()))
    .map_err(|e| err.take().unwrap_or(e))
}

/// Read a Parquet table written by [`write_parquet`] back into columns (nulls as NaN or
/// `None`). For tests and tools; reads every row group.
pub fn read_parquet(path: &Path) -> Result<Vec<Column>> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let reader = SerializedFileReader::new(file)?;
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    let mut cols: Vec<Column> = schema
        .columns()
        .iter()
        .map(|c| {
            let name = c.name().to_string();
            match c.physical_type() {
                PhysicalType::DOUBLE => Ok(Column::f64(name, Vec::new())),
                PhysicalType::INT32 => Ok(Column::i32(name, Vec::new())),
                PhysicalType::BYTE_ARRAY => Ok(Column::str(name, Vec::new())),
                t => bail!("column {name}: type {t} is not one wobble writes"),
            }
        })
        .collect::<Result<_>>()?;
    for row in reader.get_row_iter(None)? {
        let row = row?;
        for ((_, field), col) in row.get_column_iter().zip(cols.iter_mut()) {
            match (&mut col.values, field) {
                (Values::F64(v), Field::Double(x)) => v.push(*x),
                (Values::F64(v), Field::Null) => v.push(f64::NAN),
                (Values::I32(v), Field::Int(x)) => v.push(Some(*x)),
                (Values::I32(v), Field::Null) => v.push(None),
                (Values::Str(v), Field::Str(s)) => v.push(s.clone()),
                (_, f) => bail!("column {}: unexpected value {f}", col.name),
            }
        }
    }
    Ok(cols)
}

/// Columns of numbers named by `header` (a shorter column is padded with nulls, as
/// [`crate::output::csv_bytes`] leaves its later fields empty).
pub fn f64_columns(header: &[&str], columns: &[&[f64]]) -> Vec<Column> {
    let n = columns.iter().map(|c| c.len()).max().unwrap_or(0);
    header
        .iter()
        .zip(columns)
        .map(|(h, c)| {
            let mut v = c.to_vec();
            v.resize(n, f64::NAN);
            Column::f64(*h, v)
        })
        .collect()
}

/// A table ready to write in one of the two formats.
#[derive(Debug, Clone)]
pub enum Table {
    /// CSV bytes.
    Csv(Vec<u8>),
    /// Typed columns, written as Parquet.
    Parquet(Vec<Column>),
}

impl Table {
    /// Write `DIR/STEM.csv` or `DIR/STEM.parquet` atomically; returns the path.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<std::path::PathBuf> {
        match self {
            Table::Csv(bytes) => {
                let p = dir.join(format!("{stem}.csv"));
                crate::output::write_file(&p, bytes)?;
                Ok(p)
            }
            Table::Parquet(cols) => {
                let p = dir.join(format!("{stem}.parquet"));
                write_parquet(&p, cols)?;
                Ok(p)
            }
        }
    }
}

/// The columns of a [`crate::compare::Table`]: a column whose cells are all numbers is
/// `f64`, any other the cells' CSV text (so the values are the CSV's, field by field).
pub fn table_columns(t: &crate::compare::Table) -> Vec<Column> {
    t.header
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let cells = || t.rows.iter().map(move |r| r.get(k));
            if cells().all(|c| c.and_then(|v| v.num()).is_some()) {
                Column::f64(
                    name.as_str(),
                    cells()
                        .map(|c| c.and_then(|v| v.num()).unwrap_or(f64::NAN))
                        .collect(),
                )
            } else {
                Column::str(
                    name.as_str(),
                    cells()
                        .map(|c| c.map_or(String::new(), |v| v.csv()))
                        .collect(),
                )
            }
        })
        .collect()
}

/// Write `STEM.csv`, the figure as `STEM.svg`/`STEM.png` and `STEM.json` (the metadata with
/// the list of files written) into `dir`, each atomically; returns the files.
pub fn write_csv_figure_json(
    dir: &Path,
    stem: &str,
    csv: &[u8],
    fig: &wobble_plot::Figure,
    meta: serde_json::Value,
) -> Result<Vec<std::path::PathBuf>> {
    write_table_figure_json(dir, stem, &Table::Csv(csv.to_vec()), fig, meta)
}

/// Write the table as `STEM.csv` or `STEM.parquet`, the figure as `STEM.svg`/`STEM.png`
/// and `STEM.json` (the metadata with the list of files written) into `dir`, each
/// atomically; returns the files.
pub fn write_table_figure_json(
    dir: &Path,
    stem: &str,
    table: &Table,
    fig: &wobble_plot::Figure,
    mut meta: serde_json::Value,
) -> Result<Vec<std::path::PathBuf>> {
    let dir = crate::output::prepare_dir(dir)?;
    let mut files = vec![table.write(&dir, stem)?];
    files.extend(crate::output::save_figure(fig, &dir, stem)?);
    let j = dir.join(format!("{stem}.json"));
    meta["files"] = serde_json::json!(files
        .iter()
        .map(|p| p.file_name().map(|n| n.to_string_lossy().to_string()))
        .collect::<Vec<_>>());
    crate::output::write_file(&j, serde_json::to_string_pretty(&meta)?.as_bytes())?;
    files.push(j);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::{Table as ValTable, Val};

    /// Nulls, integers, names and numbers survive the round trip through parquet's own
    /// reader exactly (bit-equal floats, NaN as null and back).
    #[test]
    fn round_trip_is_exact() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.parquet");
        let x = vec![0.1, f64::NAN, -1e-300, f64::INFINITY, 1.0 / 3.0];
        let cols = vec![
            Column::f64("x", x.clone()),
            Column::i32("n", vec![Some(1), None, Some(-7), Some(0), None]),
            Column::str(
                "verdict",
                ["a", "b", "a", "", "c"].map(String::from).to_vec(),
            ),
        ];
        write_parquet(&path, &cols).unwrap();
        let back = read_parquet(&path).unwrap();
        assert_eq!(back.len(), 3);
        let Values::F64(bx) = &back[0].values else {
            panic!("x is not f64")
        };
        for (a, b) in x.iter().zip(bx) {
            assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
        }
        assert_eq!(back[1], cols[1]);
        assert_eq!(back[2], cols[2]);
        // columns of different lengths are an error, and no file is left behind
        let bad = dir.path().join("bad.parquet");
        let err = write_parquet(
            &bad,
            &[Column::f64("a", vec![1.0]), Column::f64("b", vec![])],
        );
        assert!(err
            .unwrap_err()
            .to_string()
            .contains("column b has 0 values"));
        assert!(!bad.exists());
    }

    /// The one-pass count with its early stop gives the answer of the definition (sort the
    /// bit patterns, count the distinct ones, compare 8 × that with the rows) on columns
    /// on either side of the limit and exactly at it, with NaN, −0 and +0 (distinct bit
    /// patterns) among the values.
    #[test]
    fn few_distinct_is_the_sorted_count() {
        let by_sorting = |v: &[f64]| {
            let mut bits: Vec<u64> = v.iter().map(|x| x.to_bits()).collect();
            bits.sort_unstable();
            bits.dedup();
            bits.len() * 8 <= v.len()
        };
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(), vec![f64::NAN; 9], vec![0.0, -0.0]];
        for distinct in [1usize, 7, 8, 9, 40] {
            for n in [64usize, 65, 71, 72, 320] {
                // an axis: `distinct` values repeated over n rows
                columns.push((0..n).map(|k| (k % distinct) as f64 * 0.1).collect());
                // the same with a NaN and a −0 in it
                let mut v: Vec<f64> = (0..n).map(|k| (k % distinct) as f64).collect();
                v[0] = f64::NAN;
                v[n / 2] = -0.0;
                columns.push(v);
            }
        }
        // all distinct (abscissae): the early stop
        columns.push((0..1000).map(|k| 1.0 / (k as f64 + 1.0)).collect());
        let mut both = [0, 0];
        for v in &columns {
            let want = by_sorting(v);
            assert_eq!(few_distinct(v), want, "{} values", v.len());
            both[usize::from(want)] += 1;
        }
        assert!(both[0] > 0 && both[1] > 0, "{both:?}");
    }

    /// A name column with more distinct names than share a buffer (NAMES_SHARED) round-trips
    /// name for name, in order.
    #[test]
    fn many_distinct_names_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("names.parquet");
        let names: Vec<String> = (0..200)
            .map(|k| format!("name-{}", (k * 37) % (3 * NAMES_SHARED)))
            .collect();
        let cols = vec![Column::str("status", names)];
        write_parquet(&path, &cols).unwrap();
        assert_eq!(read_parquet(&path).unwrap(), cols);
    }

    /// A table of numbers and words: numeric columns become f64, mixed ones their CSV text.
    #[test]
    fn table_columns_follow_the_csv() {
        let mut t = ValTable::new("t", &["p", "kind"]);
        t.rows = vec![
            vec![Val::Num(0.5), Val::Text("hopf".into())],
            vec![Val::Num(2.0), Val::Num(3.0)],
        ];
        let c = table_columns(&t);
        assert_eq!(c[0], Column::f64("p", vec![0.5, 2.0]));
        assert_eq!(c[1], Column::str("kind", vec!["hopf".into(), "3".into()]));
    }
}
