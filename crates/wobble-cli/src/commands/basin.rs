//! `wobble basin`: the safe-perturbation map — over a grid of two parameters, the largest
//! push σ(0) (or φ(0)) the skater survives for a horizon, with the linear stability boundary
//! drawn over it. Writes `basin.csv`, `basin.json` and the figure `basin.svg`/`basin.png`.

use crate::declared::Opts;
use crate::input::{table_format, write_run};
use crate::input::{ParamArgs, TermArgs};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;
use wobble::basin::{basin_map, BasinOptions, PushOptions, DEFAULT_MAX_POINTS};
use wobble::sweep::SweepAxis;
use wobble_report::basin::{fixed_text, metadata, write_outputs_as};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// A terms law in place of the parameters' PD law (`wobble::controller::TERMS`): every
    /// push a run with it to the horizon, its own linear verdict (`BasinOptions::law`).
    #[command(flatten)]
    #[serde(flatten)]
    pub law: TermArgs,
    /// Horizontal axis: KEY:MIN:MAX:POINTS, e.g. V:0.5:8:200.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub x: String,
    /// Vertical axis: KEY:MIN:MAX:POINTS, e.g. P:40:120:200.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub y: String,
    /// The search's options, declared once in the library (`wobble::basin::PushOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub push: Opts<PushOptions>,
    /// Worker threads (default: all cores). The map does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Refuse grids with more points than this.
    #[arg(long, default_value_t = DEFAULT_MAX_POINTS)]
    pub max_points: usize,
    /// Refuse maps estimated above this many integration steps (with --capture 0: one run
    /// to the horizon per point, at the least).
    #[arg(long, default_value_t = wobble::basin::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Format of the map (basin.csv or basin.parquet): csv (default; any tool) or parquet (typed columns,
    /// compressed; pandas.read_parquet, polars, xarray via pandas).
    #[arg(long, default_value = "csv", value_parser = ["csv", "parquet"])]
    pub format: String,
    /// Output folder (created if missing) for basin.csv, basin.json and the figure.
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::path_text")]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The map's specification from the arguments (everything checked before any work), and
/// the terms law's gains as given, if it has one.
pub fn spec_from(
    a: &Args,
) -> Result<(
    BasinOptions,
    crate::input::Resolved,
    Option<Vec<wobble::controller::Term>>,
)> {
    let (r, file_terms) = a.input.resolve_with_terms()?;
    let law = a
        .law
        .law(&r, file_terms, wobble::capability::Analysis::Basin)?;
    let x = SweepAxis::parse(&a.x).context("--x")?;
    let y = SweepAxis::parse(&a.y).context("--y")?;
    let mut spec = BasinOptions::new(r.model, r.params, x, y)?;
    let terms = match law {
        Some((terms, l)) => {
            spec = spec.with_law(std::sync::Arc::new(l))?;
            Some(terms)
        }
        None => None,
    };
    spec.push = a.push.resolve()?;
    spec.max_points = a.max_points;
    spec.max_steps = a.max_steps;
    spec.threads = a.threads;
    if a.threads == Some(0) {
        bail!("--threads 0: need at least 1 thread");
    }
    spec.validate()?;
    Ok((spec, r, terms))
}

/// The longest title the map's panel holds on one line (≈ 11 px a character of its
/// 1100 px frame).
const TITLE_CHARS: usize = 90;

/// The title of a map with a terms law: the horizon, the law and the fixed parameters, as
/// much of it as one line holds (the law's terms are in run.json in any case).
fn law_title(horizon: f64, law: &str, fixed: &str) -> String {
    let head = format!("safe push, {horizon} s horizon");
    [
        format!("{head}; {law}; {fixed}"),
        format!("{head}; {law}"),
        format!("{head}; a terms law (its terms in run.json)"),
    ]
    .into_iter()
    .find(|t| t.chars().count() <= TITLE_CHARS && !t.ends_with("; "))
    .unwrap_or(head)
}

fn bar(quiet: bool, n: usize) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(n as u64);
    b.set_style(
        ProgressStyle::with_template(
            "basin [{bar:40}] {pos}/{len} points ({per_sec}, {elapsed} elapsed, eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    b
}

pub fn run(a: Args) -> Result<()> {
    let (spec, r, terms) = spec_from(&a)?;
    let out = crate::input::begin_out(&a.out)?;
    let n = spec.len();
    let pb = bar(a.quiet, n);
    let t0 = Instant::now();
    let map = basin_map(&spec, &|d, _| pb.set_position(d as u64))?;
    pb.finish_and_clear();
    let secs = t0.elapsed().as_secs_f64();
    for w in &map.warnings {
        errln!("warning: {w}");
    }
    let title = match &terms {
        None => format!(
            "safe push, {} s horizon; {}",
            spec.push.horizon,
            fixed_text(&spec.base, &[&spec.x.key, &spec.y.key])
        ),
        // the law that was run, not the parameters' P, D, tau it replaces
        Some(t) => law_title(
            spec.push.horizon,
            &wobble::controller::torque_terms_text(t),
            &fixed_text(&spec.base, &[&spec.x.key, &spec.y.key, "P", "D", "tau"]),
        ),
    };
    let meta = metadata(&map, r.case.as_ref().map(|c| c.name), secs);
    let files = write_outputs_as(&map, out.path(), &title, meta, table_format(&a.format)?)?;
    write_run(out.path(), "basin", Some(&r), &a)?;
    let files = crate::input::commit(out, &files)?;
    let counts = map.status_counts();
    outln!(
        "{} × {} points in {:.1} s: {} simulations; {} linearly unstable, {} bracketed, {} above the cap",
        spec.x.points,
        spec.y.points,
        secs,
        map.simulations(),
        counts[0].1,
        counts[1].1,
        counts[2].1
    );
    for f in files {
        outln!("wrote {}", f.display());
    }
    Ok(())
}
