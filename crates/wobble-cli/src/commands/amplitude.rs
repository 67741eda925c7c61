//! `wobble amplitude`: the amplitude of the steady oscillation of φ against one parameter,
//! by simulation, in a forward and a backward sweep (each run continuing from the previous
//! run's state and its last window as history, through every lag of the controller), with the linear saddle-node/Hopf values drawn as
//! vertical lines. Writes `amplitude.csv`, `amplitude.json` and `amplitude.svg`/`.png`.

use crate::declared::Opts;
use crate::input::ParamArgs;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;
use wobble::amplitude::{amplitude_sweep, AmplitudeOptions, SteadyOptions, SweepPoints};
use wobble::sweep::SweepAxis;
use wobble_report::amplitude::{crossing_text, metadata, write_outputs};
use wobble_report::basin::fixed_text;

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// The parameter to vary (V, P, D, tau, a, s_t, …).
    #[arg(long, value_name = "KEY")]
    pub vary: String,
    /// First value.
    #[arg(long, allow_hyphen_values = true)]
    pub from: f64,
    /// Last value.
    #[arg(long, allow_hyphen_values = true)]
    pub to: f64,
    /// The number of values, declared once in the library (`wobble::amplitude::SweepPoints`).
    #[command(flatten)]
    #[serde(flatten)]
    pub points: Opts<SweepPoints>,
    /// The sweep's settling and integration options, declared once in the library
    /// (`wobble::amplitude::SteadyOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub settle: Opts<SteadyOptions>,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::path_text")]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The sweep's specification from the arguments (checked before any work).
pub fn spec_from(a: &Args) -> Result<(AmplitudeOptions, crate::input::Resolved)> {
    let r = a.input.resolve()?;
    let axis = SweepAxis::new(&a.vary, a.from, a.to, a.points.resolve()?.points)
        .context("--vary/--from/--to/--points")?;
    let mut spec = AmplitudeOptions::new(r.model, r.params, axis)?;
    spec.settle = a.settle.resolve()?;
    spec.validate()?;
    Ok((spec, r))
}

pub fn run(a: Args) -> Result<()> {
    let (spec, r) = spec_from(&a)?;
    let out = crate::input::begin_out(&a.out)?;
    let pb = if a.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(2 * spec.axis.points as u64);
        b.set_style(
            ProgressStyle::with_template("amplitude [{bar:40}] {pos}/{len} runs (eta {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        b
    };
    let t0 = Instant::now();
    let s = amplitude_sweep(&spec, &|d, _| pb.set_position(d as u64))?;
    pb.finish_and_clear();
    let secs = t0.elapsed().as_secs_f64();
    for w in &s.warnings {
        errln!("warning: {w}");
    }
    let title = format!(
        "wobble amplitude; {}",
        fixed_text(&spec.base, &[&spec.axis.key])
    );
    let files = write_outputs(
        &s,
        out.path(),
        &title,
        metadata(&s, r.case.as_ref().map(|c| c.name), secs),
    )?;
    crate::input::write_run(out.path(), "amplitude", Some(&r), &a)?;
    let files = crate::input::commit(out, &files)?;
    outln!(
        "{} values of {} from {} to {}, forward and backward, in {:.1} s",
        spec.axis.points,
        spec.axis.key,
        spec.axis.min,
        spec.axis.max,
        secs
    );
    for c in &s.crossings {
        outln!(
            "linear: {} at {} = {:.6} (stable {})",
            crossing_text(&c.kind),
            spec.axis.key,
            c.value,
            if c.stable_above { "above" } else { "below" }
        );
    }
    for (v, f, b) in s.hysteresis() {
        outln!(
            "forward and backward differ at {} = {v:.4}: forward {} {:.4}, backward {} {:.4}",
            spec.axis.key,
            f.name(),
            f.amplitude(),
            b.name(),
            b.amplitude()
        );
    }
    for f in files {
        outln!("wrote {}", f.display());
    }
    Ok(())
}
