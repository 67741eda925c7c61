//! `wobble reproduce`: every table and figure of the thesis regenerated on the built-in
//! parameters, with our numbers beside the printed ones, into one folder written
//! atomically (`index.html`, `summary.json`, the figures and the CSV behind each).

mod beyond;
mod cases;
mod charts;
mod linear;
mod portraits;
pub mod report;

use crate::output::AtomicDir;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use report::{Report, Section};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// The report folder (replaced atomically; an existing folder must be an earlier report).
    #[arg(long, default_value = "report", value_name = "DIR")]
    pub out: PathBuf,
    /// Reduced resolution (coarser charts, fewer samples): for tests and quick looks.
    #[arg(long)]
    pub quick: bool,
}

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
    ]
}

/// Build the report into `dir` (no commit). `tick` is called after each job.
pub fn build(dir: &Path, quick: bool, tick: &dyn Fn(&str)) -> Result<Report> {
    let ctx = Ctx { dir, quick };
    let mut report = Report::default();
    for (group, what, f) in jobs() {
        tick(what);
        let secs = f(&ctx).with_context(|| format!("{group}: {what}"))?;
        match report.groups.iter_mut().find(|(g, _)| g == group) {
            Some((_, v)) => v.extend(secs),
            None => report.groups.push((group.to_string(), secs)),
        }
    }
    Ok(report)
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

pub fn run(args: Args) -> Result<()> {
    let started = std::time::Instant::now();
    let atomic = AtomicDir::begin(&args.out)?;
    let n = jobs().len() as u64;
    let bar = ProgressBar::new(n);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let tick = |what: &str| {
        bar.set_message(what.to_string());
        bar.inc(0);
    };
    let report = build(atomic.path(), args.quick, &|w| {
        tick(w);
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let generated = timestamp();
    let resolution = if args.quick { "reduced" } else { "full" };
    let summary = report.summary_json(&generated, resolution);
    crate::output::write_file(
        &atomic.path().join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    crate::output::write_file(
        &atomic.path().join("index.html"),
        report.html(&generated, resolution).as_bytes(),
    )?;
    let out = atomic.commit()?;
    let agree = summary["agree"].as_u64().unwrap_or(0);
    let disagree = summary["disagree"].as_u64().unwrap_or(0);
    println!(
        "wrote {} in {:.1} s: {agree} quantities agree with the thesis, {disagree} disagree (each explained)",
        out.join("index.html").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
