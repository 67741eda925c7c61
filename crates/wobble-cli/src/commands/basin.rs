//! `wobble basin`: the safe-perturbation map — over a grid of two parameters, the largest
//! push σ(0) (or φ(0)) the skater survives for a horizon, with the linear stability boundary
//! drawn over it. Writes `basin.csv`, `basin.json` and the figure `basin.svg`/`basin.png`.

use crate::input::ParamArgs;
use crate::input::{table_format, write_run};
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;
use wobble::basin::{basin_map, BasinOptions, Perturbation, PushOptions, DEFAULT_MAX_POINTS};
use wobble::sweep::SweepAxis;
use wobble_ode::Method;
use wobble_report::basin::{fixed_text, metadata, write_outputs_as};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// Horizontal axis: KEY:MIN:MAX:POINTS, e.g. V:0.5:8:200.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub x: String,
    /// Vertical axis: KEY:MIN:MAX:POINTS, e.g. P:40:120:200.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub y: String,
    /// What is pushed: sigma (σ(0), rad/s, with φ(0) = 0) or phi (φ(0), rad, with σ(0) = 0).
    #[arg(long, default_value = "sigma", value_parser = ["sigma", "phi"])]
    pub perturb: String,
    /// A push is survived if the skater does not fall (|φ| = π/2) within this time [s].
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub horizon: f64,
    /// Largest push tried (default 2 rad/s for sigma, 1 rad for phi).
    #[arg(long, allow_hyphen_values = true)]
    pub max_push: Option<f64>,
    /// Coarse pushes scanned upwards before bisecting (max-push · k/coarse).
    #[arg(long, default_value_t = 4)]
    pub coarse: usize,
    /// Bisection steps in the first coarse interval that falls.
    #[arg(long, default_value_t = 8)]
    pub refine: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-9, allow_hyphen_values = true)]
    pub atol: f64,
    /// Runge–Kutta pair: dopri5 (default, fast) or dop853.
    #[arg(long, default_value = "dopri5", value_parser = ["dop853", "dopri5"])]
    pub method: String,
    /// Which solution of the neutral delayed skater a push starts: hale (default) keeps the
    /// difference operator σ + α_V θ_a cos φ sin β continuous, so σ jumps at every kτ — the
    /// limit of a board with a small truck damper c_t → 0 (the physical run); pointwise
    /// keeps σ continuous (what the thesis's App. E figures show; E.2 falls with it). Only
    /// matters for the delayed skater after a push.
    #[arg(long, default_value = "hale", value_parser = ["hale", "pointwise"])]
    pub solution: String,
    /// Early stop of a survived run once max(|φ|, |σ|/α_g) has stayed below CAPTURE · φ*
    /// for τ (φ*: smallest nontrivial equilibrium tilt): the linearised motion governs
    /// there and decays, where the rightmost root λ₁ has |Re λ₁| · horizon ≥ 1 (elsewhere
    /// no early stop); 0 runs every survivor to the horizon.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub capture: f64,
    /// Run the full scan and bisection at every point instead of starting each point's
    /// search from its left neighbour's bracket (the warm start, ≈ 3× fewer simulations;
    /// the same brackets wherever survival is monotone in the push, see docs/performance.md).
    #[arg(long)]
    pub exhaustive: bool,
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

/// The map's specification from the arguments (everything checked before any work).
pub fn spec_from(a: &Args) -> Result<(BasinOptions, crate::input::Resolved)> {
    let r = a.input.resolve()?;
    let x = SweepAxis::parse(&a.x).context("--x")?;
    let y = SweepAxis::parse(&a.y).context("--y")?;
    let mut spec = BasinOptions::new(r.model, r.params, x, y)?;
    spec.push = PushOptions::default()
        .perturbation(Perturbation::parse(&a.perturb)?)
        .horizon(a.horizon)
        .max_push(a.max_push)
        .coarse(a.coarse)
        .refine(a.refine)
        .rtol(a.rtol)
        .atol(a.atol)
        .method(if a.method == "dop853" {
            Method::Dop853
        } else {
            Method::Dopri5
        })
        .capture(a.capture)
        .solution(wobble_ode::SolutionConcept::parse(&a.solution)?)
        .warm_start(!a.exhaustive);
    spec.max_points = a.max_points;
    spec.max_steps = a.max_steps;
    spec.threads = a.threads;
    if a.threads == Some(0) {
        bail!("--threads 0: need at least 1 thread");
    }
    spec.validate()?;
    Ok((spec, r))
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
    let (spec, r) = spec_from(&a)?;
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
    let title = format!(
        "safe push, {} s horizon; {}",
        spec.push.horizon,
        fixed_text(&spec.base, &[&spec.x.key, &spec.y.key])
    );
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
