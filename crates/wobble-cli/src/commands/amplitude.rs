//! `wobble amplitude`: the amplitude of the steady oscillation of φ against one parameter,
//! by simulation, in a forward and a backward sweep (each run continuing from the previous
//! run's state and last τ seconds), with the linear saddle-node/Hopf values drawn as
//! vertical lines. Writes `amplitude.csv`, `amplitude.json` and `amplitude.svg`/`.png`.

use crate::input::ParamArgs;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;
use wobble::amplitude::{amplitude_sweep, AmplitudeOptions, SteadyOptions};
use wobble::sweep::SweepAxis;
use wobble_ode::Method;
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
    /// Number of values.
    #[arg(long, default_value_t = 60)]
    pub points: usize,
    /// Measuring window [s]: the amplitude is max |φ| over one window.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub window: f64,
    /// Shortest integration per value [s].
    #[arg(long, default_value_t = 40.0, allow_hyphen_values = true)]
    pub min_time: f64,
    /// Longest integration per value [s].
    #[arg(long, default_value_t = 300.0, allow_hyphen_values = true)]
    pub max_time: f64,
    /// Relative change between two windows below which the oscillation is steady.
    #[arg(long, default_value_t = 0.01, allow_hyphen_values = true)]
    pub rel_change: f64,
    /// Amplitude below which the motion has decayed to straight running [rad].
    #[arg(long, default_value_t = 1e-4, allow_hyphen_values = true)]
    pub decay_level: f64,
    /// Kick added to σ [rad/s] when the carried motion has decayed.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub kick: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-8, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10, allow_hyphen_values = true)]
    pub atol: f64,
    /// Integrator: dop853 (default), dopri5, radau5 (implicit: damped trucks at small c_t
    /// are stiff) or auto (radau5 when the model is stiff, else dop853).
    #[arg(long, default_value = "dop853", value_parser = ["dop853", "dopri5", "radau5", "auto"])]
    pub method: String,
    /// Which solution of the neutral delayed skater a kick starts: hale (default) keeps the
    /// difference operator σ + α_V θ_a cos φ sin β continuous, so σ jumps at every kτ — the
    /// limit of a board with a small truck damper c_t → 0; pointwise keeps σ continuous (the
    /// thesis's App. E runs).
    #[arg(long, default_value = "hale", value_parser = ["hale", "pointwise"])]
    pub solution: String,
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
    let axis =
        SweepAxis::new(&a.vary, a.from, a.to, a.points).context("--vary/--from/--to/--points")?;
    let mut spec = AmplitudeOptions::new(r.model, r.params, axis)?;
    spec.settle = SteadyOptions::default()
        .window(a.window)
        .min_time(a.min_time)
        .max_time(a.max_time)
        .rel_change(a.rel_change)
        .decay_level(a.decay_level)
        .kick(a.kick)
        .rtol(a.rtol)
        .atol(a.atol)
        .method(Method::parse(&a.method)?)
        .solution(wobble_ode::SolutionConcept::parse(&a.solution)?);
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
