//! `--format parquet` and `run.json` through the binary. The Parquet files are read back
//! with parquet's own reader and compared field by field with the CSV of the same run
//! (the independent text path): every number bit-equal, every empty field a null, every
//! name equal.

use crate::common;
use common::wobble;
use serde_json::Value;
use std::path::Path;
use wobble_report::columnar::{read_parquet, Values};

/// The CSV at `path` as (header, rows of fields).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// Assert the Parquet file holds exactly the CSV's table.
fn assert_same_table(csv_path: &Path, parquet_path: &Path) {
    let (header, rows) = read_csv(csv_path);
    let cols = read_parquet(parquet_path).unwrap();
    let names: Vec<&str> = cols.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, header, "{}", parquet_path.display());
    assert!(!rows.is_empty());
    for (k, col) in cols.iter().enumerate() {
        let n = match &col.values {
            Values::F64(v) => v.len(),
            Values::I32(v) => v.len(),
            Values::Str(v) => v.len(),
        };
        assert_eq!(n, rows.len(), "column {}", col.name);
        for (i, row) in rows.iter().enumerate() {
            let field = row[k].as_str();
            match &col.values {
                Values::F64(v) => {
                    if field.is_empty() {
                        assert!(
                            v[i].is_nan(),
                            "{} row {i}: {} for an empty field",
                            col.name,
                            v[i]
                        );
                    } else {
                        let x: f64 = field.parse().unwrap();
                        assert_eq!(v[i].to_bits(), x.to_bits(), "{} row {i}", col.name);
                    }
                }
                Values::I32(v) => {
                    let want = (!field.is_empty()).then(|| field.parse::<i32>().unwrap());
                    assert_eq!(v[i], want, "{} row {i}", col.name);
                }
                Values::Str(v) => assert_eq!(v[i], field, "{} row {i}", col.name),
            }
        }
    }
}

fn run_ok(args: &[&str]) -> String {
    let (code, out, err) = wobble(args);
    assert_eq!(code, 0, "wobble {args:?}: {err}");
    out
}

fn json_file(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn chart_grid_parquet_equals_csv() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("csv"), dir.path().join("pq"));
    // the delayed skater: verdicts of several kinds, abscissae, counts with empty fields
    let sweep = [
        "chart",
        "--case",
        "E.1",
        "--x",
        "P:0:120:17",
        "--y",
        "D:-10:40:11",
        "--quiet",
    ];
    let mut args_a = sweep.to_vec();
    args_a.extend(["--out", a.to_str().unwrap()]);
    run_ok(&args_a);
    let mut args_b = sweep.to_vec();
    args_b.extend(["--format", "parquet", "--out", b.to_str().unwrap()]);
    run_ok(&args_b);
    let csvs: Vec<_> = std::fs::read_dir(&a)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            let stem = p.file_stem()?.to_str()?.to_string();
            (p.extension()? == "csv" && b.join(format!("{stem}.parquet")).exists()).then_some(stem)
        })
        .collect();
    assert!(!csvs.is_empty(), "no grid written as parquet");
    for stem in csvs {
        assert_same_table(
            &a.join(format!("{stem}.csv")),
            &b.join(format!("{stem}.parquet")),
        );
        let meta = json_file(&b.join(format!("{stem}.json")));
        assert_eq!(meta["parquet"], format!("{stem}.parquet"));
    }
}

#[test]
fn trajectory_and_basin_parquet_equal_csv() {
    let dir = tempfile::tempdir().unwrap();
    let d = |s: &str| dir.path().join(s);
    for (fmt, out) in [("csv", d("sc")), ("parquet", d("sp"))] {
        run_ok(&[
            "simulate",
            "--case",
            "E.1",
            "--t-end",
            "3",
            "--samples",
            "301",
            "--format",
            fmt,
            "--out",
            out.to_str().unwrap(),
        ]);
    }
    assert_same_table(&d("sc/trajectory.csv"), &d("sp/trajectory.parquet"));
    assert!(!d("sp/trajectory.csv").exists());
    for (fmt, out) in [("csv", d("bc")), ("parquet", d("bp"))] {
        run_ok(&[
            "basin",
            "--case",
            "E.1",
            "--x",
            "V:1.6:2.3:3",
            "--y",
            "P:44:60:2",
            "--horizon",
            "4",
            "--threads",
            "2",
            "--quiet",
            "--format",
            fmt,
            "--out",
            out.to_str().unwrap(),
        ]);
    }
    assert_same_table(&d("bc/basin.csv"), &d("bp/basin.parquet"));
    let meta = json_file(&d("bp/basin.json"));
    assert!(meta["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f == "basin.parquet"));
}

#[test]
fn bad_format_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = wobble(&[
        "simulate",
        "--format",
        "xlsx",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("xlsx") && err.contains("parquet"), "{err}");
}

/// run.json of simulate and of a custom chart: every key, the command line, the options,
/// and the parameters equal to `wobble params --json` of the same input.
#[test]
fn run_json_says_what_produced_the_folder() {
    let dir = tempfile::tempdir().unwrap();
    let input = [
        "--case",
        "E.1",
        "--set",
        "V=3.5",
        "--set",
        "initial.sigma=0.05",
    ];
    let params: Value = {
        let mut a = vec!["params", "--json"];
        a.extend(input);
        serde_json::from_str(&run_ok(&a)).unwrap()
    };
    let sim_dir = dir.path().join("sim");
    let mut sim = vec!["simulate"];
    sim.extend(input);
    sim.extend([
        "--t-end",
        "2",
        "--rtol",
        "1e-9",
        "--out",
        sim_dir.to_str().unwrap(),
    ]);
    run_ok(&sim);
    let chart_dir = dir.path().join("chart");
    let mut chart = vec!["chart"];
    chart.extend(input);
    chart.extend([
        "--x",
        "P:0:100:6",
        "--y",
        "D:0:40:5",
        "--quiet",
        "--format",
        "parquet",
        "--out",
        chart_dir.to_str().unwrap(),
    ]);
    run_ok(&chart);
    for (dir, command, args) in [(&sim_dir, "simulate", &sim), (&chart_dir, "chart", &chart)] {
        let run = json_file(&dir.join("run.json"));
        for key in [
            "command",
            "command_line",
            "wobble_version",
            "model",
            "parameters",
            "options",
        ] {
            assert!(run.get(key).is_some(), "{command}: no {key} in {run}");
        }
        assert_eq!(run["command"], command);
        assert_eq!(run["wobble_version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(run["parameters"], params, "{command}");
        assert_eq!(run["model"], params["model"]);
        let line: Vec<&str> = run["command_line"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(&line[1..], &args[..], "{command}");
        assert_eq!(run["options"]["input"]["set"][0], "V=3.5");
    }
    let sim_run = json_file(&sim_dir.join("run.json"));
    assert_eq!(sim_run["options"]["rtol"], 1e-9);
    // a default, resolved: `auto` (DOP853 unless the model is stiff, damped trucks)
    assert_eq!(sim_run["options"]["method"], "auto");
    assert_eq!(sim_run["options"]["format"], "csv");
    let chart_run = json_file(&chart_dir.join("run.json"));
    assert_eq!(chart_run["options"]["format"], "parquet");
    assert_eq!(chart_run["options"]["x"], "P:0:100:6");
}
