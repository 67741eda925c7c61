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
pub fn run_sim(
    args: &Args,
) -> Result<(
    crate::input::Resolved,
    Simulation,
    SimOptions,
    TrajectoryOptions,
)> {
    let (r, file_terms) = args.input.resolve_with_terms()?;
    let terms = args.law.terms(file_terms)?;
    let law = match &terms {
        None => {
            r.reject_delay_without_model()?;
            None
        }
        Some(t) => Some(terms_law(&r, t, wobble::capability::Analysis::Simulate)?),
    };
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
    let sim = match law {
        None => simulate(r.model, &r.params, &opts, trajectory.history)?,
        // the run simulate() makes, with the terms law as its controller
        Some(l) => wobble::simulate::SimProblem::new(r.model, &r.params)
            .options(opts.clone())
            .history(trajectory.history)
            .controller(std::sync::Arc::new(l))
            .solve()?,
    };
    Ok((r, sim, opts, trajectory))
}

/// The terms law `terms` (gains in N m) at the resolved parameters, for `analysis`: refused
/// in one line where the analysis, the model or the parameters do not take a user law
/// (`wobble::capability::require_user_law`, `wobble::controller::user_law_params`).
pub fn terms_law(
    r: &crate::input::Resolved,
    terms: &[wobble::controller::Term],
    analysis: wobble::capability::Analysis,
) -> Result<wobble::controller::TermsLaw> {
    wobble::capability::require_user_law(analysis, r.model, &r.params)?;
    wobble::controller::user_law_params(&r.params)?;
    Ok(wobble::controller::TermsLaw::from_torque_gains(
        terms,
        r.params.s_t,
    )?)
}

pub fn run(args: Args) -> Result<()> {
    let out = args
        .out
        .as_deref()
        .map(crate::input::begin_out)
        .transpose()?;
    let (r, sim, opts, trajectory) = run_sim(&args)?;
    let settle = opts.settle.unwrap_or_default();
    for w in &sim.warnings {
        errln!("warning: {w}");
    }
    let title = r.title();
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
        outln!(
            "solution: {c} ({} jumps of σ at multiples of τ)",
            sim.solution.jumps().len()
        );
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
