//! `wobble simulate`: integrate a model from its initial conditions and write the
//! trajectory and the thesis's panels.

use crate::declared::Opts;
use crate::input::{ParamArgs, TermArgs};
use anyhow::{bail, Result};
use serde_json::json;
use std::path::PathBuf;
use wobble::fmt::{fixed, num};
use wobble::simulate::{simulate, Ending, SimOptions, Simulation, TrajectoryOptions};
use wobble_report::simulation::{summary, write_outputs_as};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// A terms law in place of the parameters' PD law (`wobble::controller::TERMS`).
    #[command(flatten)]
    #[serde(flatten)]
    pub law: TermArgs,
    /// The run's options, declared once in the library (`wobble::simulate::SimOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub sim: Opts<SimOptions>,
    /// The history and the samples, declared once in the library
    /// (`wobble::simulate::TrajectoryOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub trajectory: Opts<TrajectoryOptions>,
    /// Format of the trajectory (trajectory.csv or trajectory.parquet): csv (default; any tool) or parquet (typed columns,
    /// compressed; pandas.read_parquet, polars, xarray via pandas).
    #[arg(long, default_value = "csv", value_parser = ["csv", "parquet"])]
    pub format: String,
    /// Write trajectory.csv and the figures (SVG and PNG) into this folder, replaced as a
    /// whole (a folder holding files wobble did not write is refused).
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub out: Option<PathBuf>,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Memory of one stored step of a run, rounded up: 2e6 steps of the delayed skater took
/// 755 MB, of the PD skater 880 MB (issue 12).
const BYTES_PER_STEP: usize = 450;

/// Run a simulation with the CLI's settings.
pub fn run_sim(args: &Args) -> Result<Run> {
    let (r, file_terms) = args.input.resolve_with_terms()?;
    let law = args
        .law
        .law(&r, file_terms, wobble::capability::Analysis::Simulate)?;
    if law.is_none() {
        r.reject_delay_without_model()?;
    }
    let trajectory = args.trajectory.resolve()?;
    if args.trajectory.is_given("history") && !r.model.effective(&r.params).is_delayed() {
        let which = if r.model.is_delayed() {
            format!("the {} model at τ = 0", r.model)
        } else {
            format!("the {} model", r.model)
        };
        bail!(
            "--history {}: {which} has no delay, so there is no history on [−τ, 0] to \
             choose; leave --history out, or use --model delayed-pd with τ > 0",
            trajectory.history.name()
        );
    }
    let opts = args.sim.resolve()?;
    let memory = crate::input::memory_limit(usize::MAX);
    if opts.max_stored_steps.saturating_mul(BYTES_PER_STEP) > memory {
        bail!(
            "--max-steps {}: must be between 1 and {} (about {BYTES_PER_STEP} bytes a stored \
             step, at most half the available memory)",
            opts.max_stored_steps,
            memory / BYTES_PER_STEP
        );
    }
    // what was run: the case's caption only with the case's own law
    let title = match &law {
        None => r.title(),
        Some((terms, _)) => r.title_with_law(&wobble::controller::torque_terms_text(terms)),
    };
    let sim = match law {
        None => simulate(r.model, &r.params, &opts, trajectory.history)?,
        // the run simulate() makes, with the terms law as its controller
        Some((_, l)) => wobble::simulate::SimProblem::new(r.model, &r.params)
            .options(opts.clone())
            .history(trajectory.history)
            .controller(std::sync::Arc::new(l))
            .solve()?,
    };
    Ok(Run {
        r,
        sim,
        opts,
        trajectory,
        title,
    })
}

/// A run of `wobble simulate` with what it was made of.
pub struct Run {
    /// The parameters.
    pub r: crate::input::Resolved,
    /// The simulation.
    pub sim: Simulation,
    /// Its options.
    pub opts: SimOptions,
    /// The history and samples.
    pub trajectory: TrajectoryOptions,
    /// What was run, for the figure and the text ([`crate::input::Resolved::title`], or
    /// `title_with_law` with a terms law).
    pub title: String,
}

pub fn run(args: Args) -> Result<()> {
    let out = args
        .out
        .as_deref()
        .map(crate::input::begin_out)
        .transpose()?;
    let Run {
        r,
        sim,
        opts,
        trajectory,
        title,
    } = run_sim(&args)?;
    let settle = opts.settle.unwrap_or_default();
    for w in &sim.warnings {
        errln!("warning: {w}");
    }
    let written = match out {
        Some(out) => {
            let format = crate::input::table_format(&args.format)?;
            let files = write_outputs_as(&sim, trajectory.samples, out.path(), &title, format)?;
            crate::input::write_run(out.path(), "simulate", Some(&r), &args)?;
            crate::input::commit(out, &files)?
        }
        None => Vec::new(),
    };
    let sum = summary(&sim);
    if args.json {
        let mut v = sum;
        v["files"] = json!(written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>());
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    outln!("{title}");
    match sim.ending {
        Ending::Completed => outln!("ran to t = {} s", num(sim.t_final())),
        Ending::Fell { t } => outln!("FELL at t = {} s (|φ| = π/2)", fixed(t, 6)),
        Ending::Singular { t } => outln!(
            "stopped at t = {} s: the PD skater's implicit equation (3.3.5a) is singular there (B(φ, σ) = 0 of (3.3.6))",
            fixed(t, 6)
        ),
        Ending::Event { index, t } => outln!("stopped at t = {} s by event {index}", fixed(t, 6)),
        Ending::Settled { t } => outln!(
            "settled: stopped at t = {} s (|φ|, |σ| ≤ {} over the last {} s)",
            fixed(t, 6),
            num(settle.threshold),
            num(settle.window)
        ),
        other => outln!("stopped at t = {} s: {other:?}", fixed(sim.t_final(), 6)),
    }
    if let Some(c) = sim.solution_concept() {
        // the jumps' own times: at multiples of τ, of τ_D with separate delays, of a terms
        // law's σ delay — whichever lag is neutral
        let jumps = sim.solution.jumps();
        let at = match jumps {
            [] => String::new(),
            [a] => format!(", at t = {} s", num(a.t)),
            [a, b] => format!(", at t = {} and {} s", num(a.t), num(b.t)),
            [a, b, ..] => format!(", at t = {}, {}, … s", num(a.t), num(b.t)),
        };
        outln!("solution: {c} ({} jumps of σ{at})", jumps.len());
    }
    outln!("max |φ| = {:.6e} rad", sim.max_abs_phi());
    if let Some(e) = sim.max_energy_error() {
        outln!("max |energy error (A.0.1)| = {e:.3e}");
    }
    let st = sim.stats();
    outln!(
        "steps: {} accepted, {} rejected; {} right-hand-side evaluations",
        st.accepted,
        st.rejected,
        st.rhs_evals
    );
    for f in &written {
        outln!("wrote {}", f.display());
    }
    Ok(())
}
