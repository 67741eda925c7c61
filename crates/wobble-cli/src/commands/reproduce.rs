//! `wobble reproduce`: the report of every table and figure of the thesis, built by
//! [`wobble_report::reproduce`]; this command only shows progress and prints the verdict.

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    /// The report folder, replaced as a whole when the report is done (a folder holding
    /// files wobble did not write is refused).
    #[arg(long, default_value = "report", value_name = "DIR")]
    #[serde(serialize_with = "crate::input::path_text")]
    pub out: PathBuf,
    /// Reduced resolution (coarser charts, fewer samples): for tests and quick looks.
    #[arg(long)]
    pub quick: bool,
    /// Print each job's wall-clock time to stderr (the jobs run in parallel).
    #[arg(long)]
    pub timings: bool,
}

pub fn run(args: Args) -> Result<()> {
    let started = std::time::Instant::now();
    let bar = ProgressBar::new(wobble_report::reproduce::job_count() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let written = wobble_report::reproduce::write(&args.out, args.quick, &|what| {
        bar.set_message(what.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    if args.timings {
        for (what, secs) in &written.job_seconds {
            errln!("{secs:8.3} s  {what}");
        }
    }
    let agree = written.summary["agree"].as_u64().unwrap_or(0);
    let disagree = written.summary["disagree"].as_u64().unwrap_or(0);
    outln!(
        "wrote {} in {:.1} s: {agree} quantities agree with the thesis, {disagree} disagree (each explained)",
        written.dir.join("index.html").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
