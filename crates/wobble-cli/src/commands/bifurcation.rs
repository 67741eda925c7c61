//! `wobble bifurcation`: the equilibrium bifurcation diagram φ* against V, s_t or ζ_V of
//! the nearly self-balancing board (2.2.9) (the same equilibria as (2.1.51)), by
//! pseudo-arclength continuation: pitchforks of the straight motion (2.1.47), (2.2.28),
//! folds on the tangency curve (2.2.29)–(2.2.30).
//!
//! Writes `bifurcation.csv` (every branch point), `special_points.csv` (folds and
//! pitchforks) and `bifurcation.svg`/`.png`: stable branches solid, unstable dashed.

use crate::input::ParamArgs;
use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use wobble::fmt::{fixed, num};
use wobble::nonlinear::{
    bifurcation_diagram, ContinuationParameter, EquilibriumContinuationOptions,
};
use wobble_report::bifurcation::{branch_kind_name, stop_words, title, to_json, write_outputs};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// The continuation parameter: V (speed, m/s), s_t (spring stiffness, N m) or zeta_V
    /// (energy ratio m V²/s_t at the parameters' ζ_g = m g h/s_t).
    #[arg(long, value_name = "V|s_t|zeta_V")]
    pub vary: String,
    /// Lower end of the parameter window.
    #[arg(long, allow_hyphen_values = true, value_name = "X")]
    pub from: f64,
    /// Upper end of the parameter window.
    #[arg(long, allow_hyphen_values = true, value_name = "Y")]
    pub to: f64,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::path_text")]
    pub out: PathBuf,
    /// Print the special points and branch summaries as JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The parameter named on the command line.
pub fn parse_parameter(s: &str) -> Result<ContinuationParameter> {
    match ContinuationParameter::parse(s) {
        Some(p) if ContinuationParameter::EQUILIBRIA.contains(&p) => Ok(p),
        _ => bail!(
            "--vary {}: unknown parameter; use {}",
            wobble::fmt::echo(s),
            ContinuationParameter::list(&ContinuationParameter::EQUILIBRIA)
        ),
    }
}

pub fn run(args: Args) -> Result<()> {
    let par = parse_parameter(&args.vary)?;
    if !(args.from.is_finite() && args.to.is_finite()) || args.from >= args.to {
        bail!(
            "--from {} --to {}: the window needs finite bounds with --from < --to",
            num(args.from),
            num(args.to)
        );
    }
    let r = args.input.resolve()?;
    crate::commands::equilibria::equilibrium_model(
        args.input.model.as_deref(),
        r.model,
        r.case.as_ref(),
        wobble::capability::Analysis::Bifurcation,
        "the bifurcation diagram is",
        &r.params,
    )?;
    let p = &r.params;
    let out = crate::input::begin_out(&args.out)?;
    let d = bifurcation_diagram(
        p,
        par,
        (args.from, args.to),
        &EquilibriumContinuationOptions::default(),
    )
    .context("bifurcation diagram")?;
    let case = r.case.as_ref().map(|c| c.name);
    let files = write_outputs(&d, out.path(), &title(par, p, case))?;
    crate::input::write_run(out.path(), "bifurcation", Some(&r), &args)?;
    let files = crate::input::commit(out, &files)?;
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&to_json(&d, case, &files)?)?
        );
        return Ok(());
    }
    let sym = par.symbol();
    outln!(
        "bifurcation diagram of (2.2.9) against {sym} ∈ [{}, {}]",
        num(args.from),
        num(args.to)
    );
    outln!("pitchforks ({}):", d.pitchforks.len());
    for s in &d.pitchforks {
        let sub = match s.subcritical {
            Some(true) => "subcritical",
            Some(false) => "supercritical",
            None => "degenerate",
        };
        outln!(
            "  {sym} = {}  {sub}, residual {:.1e}",
            fixed(s.lambda, 9),
            s.residual
        );
    }
    outln!("folds ({}):", d.folds.len());
    for s in &d.folds {
        outln!(
            "  {sym} = {}  φ* = {:+.6} rad, residual {:.1e}",
            fixed(s.lambda, 9),
            s.phi,
            s.residual
        );
    }
    outln!("branches ({}):", d.branches.len());
    for (i, b) in d.branches.iter().enumerate() {
        outln!(
            "  {i}: {} ({} points); start: {}; end: {}",
            branch_kind_name(b.kind),
            b.points.len(),
            stop_words(&b.start),
            stop_words(&b.end)
        );
    }
    for f in &files {
        outln!("wrote {}", f.display());
    }
    Ok(())
}
