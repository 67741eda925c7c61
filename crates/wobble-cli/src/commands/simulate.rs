//! `wobble simulate`: integrate a model from its initial conditions and write the
//! trajectory and the thesis's panels.

use crate::input::ParamArgs;
use anyhow::{bail, Result};
use serde_json::json;
use std::path::PathBuf;
use wobble::simulate::{simulate, Ending, HistoryKind, SimOptions, Simulation};
use wobble_ode::Method;
use wobble_report::simulation::{summary, write_outputs_as};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// End time [s].
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub t_end: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-8, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10, allow_hyphen_values = true)]
    pub atol: f64,
    /// Runge–Kutta pair: dop853 (8th order, default) or dopri5.
    #[arg(long, default_value = "dop853", value_parser = ["dop853", "dopri5"])]
    pub method: String,
    /// History of the delayed skater on [−τ, 0]: straight-line (Appendix E) or constant.
    #[arg(long, default_value = "straight-line", value_parser = ["straight-line", "constant"])]
    pub history: String,
    /// Keep integrating after a fall (|φ| = π/2); the thesis calls such runs unrealistic.
    #[arg(long)]
    pub no_fall_stop: bool,
    /// Number of uniform samples written to trajectory.csv and drawn.
    #[arg(long, default_value_t = 2001)]
    pub samples: usize,
    /// Format of the trajectory (trajectory.csv or trajectory.parquet): csv (default; any tool) or parquet (typed columns,
    /// compressed; pandas.read_parquet, polars, xarray via pandas).
    #[arg(long, default_value = "csv", value_parser = ["csv", "parquet"])]
    pub format: String,
    /// Write trajectory.csv and the figures (SVG and PNG) into this folder, replaced as a
    /// whole (a folder holding files wobble did not write is refused).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Run a simulation with the CLI's settings.
pub fn run_sim(args: &Args) -> Result<(crate::input::Resolved, Simulation)> {
    let r = args.input.resolve()?;
    r.reject_delay_without_model()?;
    if args.samples < 2 || args.samples > 10_000_000 {
        bail!("--samples {}: must be between 2 and 10000000", args.samples);
    }
    let opts = SimOptions {
        t_end: args.t_end,
        rtol: args.rtol,
        atol: args.atol,
        method: if args.method == "dopri5" {
            Method::Dopri5
        } else {
            Method::Dop853
        },
        stop_at_fall: !args.no_fall_stop,
        ..SimOptions::default()
    };
    let history = if args.history == "constant" {
        HistoryKind::Constant
    } else {
        HistoryKind::StraightLine
    };
    let sim = simulate(r.model, &r.params, &opts, history)?;
    Ok((r, sim))
}

pub fn run(args: Args) -> Result<()> {
    let out = args
        .out
        .as_deref()
        .map(crate::input::begin_out)
        .transpose()?;
    let (r, sim) = run_sim(&args)?;
    for w in &sim.warnings {
        eprintln!("warning: {w}");
    }
    let title = match &r.case {
        Some(c) => format!("Case {}: {}", c.name, c.caption),
        None => format!("{} model", r.model),
    };
    let written = match out {
        Some(out) => {
            let format = crate::input::table_format(&args.format)?;
            let files = write_outputs_as(&sim, args.samples, out.path(), &title, format)?;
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
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("{title}");
    match sim.ending {
        Ending::Completed => println!("ran to t = {} s", sim.t_final()),
        Ending::Fell { t } => println!("FELL at t = {t:.6} s (|φ| = π/2)"),
        Ending::Singular { t } => println!(
            "stopped at t = {t:.6} s: the PD skater's implicit equation (3.3.5a) is singular there (B(φ, σ) = 0 of (3.3.6))"
        ),
        Ending::Event { index, t } => println!("stopped at t = {t:.6} s by event {index}"),
    }
    println!("max |φ| = {:.6e} rad", sim.max_abs_phi());
    if let Some(e) = sim.max_energy_error() {
        println!("max |energy error (A.0.1)| = {e:.3e}");
    }
    let st = sim.stats();
    println!(
        "steps: {} accepted, {} rejected; {} right-hand-side evaluations",
        st.accepted, st.rejected, st.rhs_evals
    );
    for f in &written {
        println!("wrote {}", f.display());
    }
    Ok(())
}
