//! `wobble reproduce`: every table and figure of the thesis regenerated on the built-in
//! parameters, with our numbers beside the printed ones, into one folder written
//! atomically (`index.html`, `summary.json`, the figures and the CSV behind each).

mod beyond;
mod cases;
mod charts;
mod cited;
mod controller;
mod linear;
mod portraits;
pub mod report;

use crate::output::{prepare_dir, write_file, AtomicDir};
use anyhow::{Context, Result};
use report::{Report, Section};
use std::path::{Path, PathBuf};

/// Settings every section builder gets.
pub struct Ctx<'a> {
    /// The folder being written (temporary until commit).
    pub dir: &'a Path,
    /// Reduced resolution.
    pub quick: bool,
}

impl Ctx<'_> {
    /// A subfolder of the report, created.
    pub fn sub(&self, name: &str) -> Result<PathBuf> {
        let p = self.dir.join(name);
        std::fs::create_dir_all(&p).with_context(|| format!("cannot create {}", p.display()))?;
        Ok(p)
    }
}

/// A unit of work: a group name and a builder of its sections.
type Job = (&'static str, &'static str, fn(&Ctx) -> Result<Vec<Section>>);

fn jobs() -> Vec<Job> {
    vec![
        ("Parameters", "Tables 2.1 and 3.2", linear::parameter_tables),
        (
            "Linear stability",
            "critical values and Table 3.1",
            linear::critical_numbers,
        ),
        (
            "Equilibria and phase portraits",
            "equilibria, domains and phase portraits",
            portraits::all_portraits,
        ),
        (
            "Equilibria and phase portraits",
            "the equilibrium bifurcation diagram",
            portraits::bifurcation,
        ),
        (
            "Stability charts",
            "sweeping the stability charts",
            charts::all_charts,
        ),
        (
            "Simulations (Appendices A, C, D, E)",
            "simulating every case",
            cases::all_cases,
        ),
        (
            "Beyond the thesis: the nonlinear speed wobble",
            "continuing periodic orbits",
            beyond::orbits,
        ),
        (
            "Beyond the thesis: the nonlinear speed wobble",
            "safe pushes and wobble amplitudes",
            beyond::basins,
        ),
        (
            "Beyond the thesis: the skater's own controller",
            "separate delays, a distributed delay and a torque limit",
            controller::own_controller,
        ),
    ]
}

/// Build the report into `dir` (no commit). `tick` is called with the name of each job as
/// it finishes.
///
/// The jobs are independent (each writes its own files and returns its sections), so they
/// run in parallel through [`wobble::executor::map`] (the surveys inside them share the
/// same pool); the sections are put together in job order, so the report and
/// `summary.json` are the same as with the jobs one after another.
pub fn build(dir: &Path, quick: bool, tick: &(dyn Fn(&str) + Sync)) -> Result<Report> {
    Ok(build_timed(dir, quick, tick)?.0)
}

/// [`build`], with each job's wall-clock time \[s\] (by job description, in job order).
fn build_timed(
    dir: &Path,
    quick: bool,
    tick: &(dyn Fn(&str) + Sync),
) -> Result<(Report, Vec<(&'static str, f64)>)> {
    let ctx = Ctx { dir, quick };
    let jobs = jobs();
    let results = wobble::executor::map(jobs.len(), &|k| {
        let (group, what, f) = jobs[k];
        let started = std::time::Instant::now();
        let secs = f(&ctx).with_context(|| format!("{group}: {what}"));
        tick(what);
        (secs, started.elapsed())
    });
    let mut report = Report::default();
    let mut timings = Vec::with_capacity(jobs.len());
    for ((group, what, _), (secs, took)) in jobs.iter().zip(results) {
        timings.push((*what, took.as_secs_f64()));
        let secs = secs?;
        match report.groups.iter_mut().find(|(g, _)| g == group) {
            Some((_, v)) => v.extend(secs),
            None => report.groups.push((group.to_string(), secs)),
        }
    }
    Ok((report, timings))
}

/// The one timestamp of the report (UTC, from the system clock).
fn timestamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let days = secs / 86_400;
    let (h, m, s) = ((secs / 3600) % 24, (secs / 60) % 60, secs % 60);
    // civil date from days since 1970-01-01 (H. Hinnant's algorithm)
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let mo = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(mo <= 2);
    format!("{y:04}-{mo:02}-{d:02} {h:02}:{m:02}:{s:02} UTC")
}

/// The format of the report's data files (chart grids, trajectories, the basin map):
/// Parquet keeps the full-resolution report small (tables of a few rows stay CSV).
pub const DATA_FORMAT: crate::columnar::TableFormat = crate::columnar::TableFormat::Parquet;

/// The documents the report cites, copied into it (`docs/…`) so that every reference
/// can be followed offline.
pub const CITED_DOCS: [(&str, &str); 4] = [
    ("docs/ERRATA.md", include_str!("../../../../docs/ERRATA.md")),
    (
        "docs/speed-wobble.md",
        include_str!("../../../../docs/speed-wobble.md"),
    ),
    (
        "docs/controllers-distributed.md",
        include_str!("../../../../docs/controllers-distributed.md"),
    ),
    (
        "docs/controllers.md",
        include_str!("../../../../docs/controllers.md"),
    ),
];

/// What [`write()`] produced.
#[derive(Debug, Clone)]
pub struct Written {
    /// The report folder, in place.
    pub dir: PathBuf,
    /// The contents of `summary.json`.
    pub summary: serde_json::Value,
    /// Each job's wall-clock time \[s\], in job order.
    pub job_seconds: Vec<(&'static str, f64)>,
}

/// The number of jobs [`write()`] runs (and calls `tick` after).
pub fn job_count() -> usize {
    jobs().len()
}

/// Build the report and move it into `out` whole (see [`AtomicDir`]): every section,
/// `summary.json` and `index.html`. `quick` reduces the resolution; `tick` is called with
/// the name of each job when it has finished.
pub fn write(out: &Path, quick: bool, tick: &(dyn Fn(&str) + Sync)) -> Result<Written> {
    let atomic = AtomicDir::begin(out)?;
    let (report, job_seconds) = build_timed(atomic.path(), quick, tick)?;
    let generated = timestamp();
    let resolution = if quick { "reduced" } else { "full" };
    let summary = report.summary_json(&generated, resolution);
    write_file(
        &atomic.path().join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    write_file(
        &atomic.path().join("index.html"),
        report
            .html_sized(&generated, resolution, &|f| {
                report::png_size(&atomic.path().join(f))
            })
            .as_bytes(),
    )?;
    for (name, text) in CITED_DOCS {
        let path = atomic.path().join(name);
        prepare_dir(path.parent().unwrap_or(atomic.path()))?;
        write_file(&path, text.as_bytes())?;
    }
    crate::output::write_run_json(
        atomic.path(),
        "reproduce",
        None,
        serde_json::json!({"out": out, "quick": quick, "resolution": resolution,
                           "data_format": DATA_FORMAT.ext()}),
    )?;
    let dir = atomic.commit()?;
    Ok(Written {
        dir,
        summary,
        job_seconds,
    })
}
