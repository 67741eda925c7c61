//! `wobble ensemble`: the skater under a random disturbance torque — the fall probability
//! within T with its Wilson 95 % interval, the survival curve and the stationary variances
//! of φ and σ over N runs; with `--x` and `--y`, the fall-probability map over two
//! parameters instead. Writes `ensemble.csv/.json/.svg/.png` (or `fallmap.*`) with `--out`;
//! `--json` prints the JSON on stdout.

use crate::declared::Opts;
use crate::input::{ParamArgs, TermArgs};
use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use std::time::Instant;
use wobble::noise::{ensemble, fall_map, EnsembleOptions, FallMapOptions};
use wobble::sweep::SweepAxis;
use wobble_report::columnar::write_csv_figure_json;
use wobble_report::ensemble as report;

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// A terms law of one delay in place of the parameters' PD law
    /// (`wobble::controller::TERMS`; `EnsembleOptions::law`; not with --x/--y).
    #[command(flatten)]
    #[serde(flatten)]
    pub law: TermArgs,
    /// Intensity q of the disturbance on σ′ [rad s^-3/2]: σ′ = f(…) + q ξ(t).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub noise: f64,
    /// The runs' options, declared once in the library (`wobble::noise::EnsembleOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub runs: Opts<EnsembleOptions>,
    /// Map mode, horizontal axis: KEY:MIN:MAX:POINTS, e.g. V:1:4:16 (needs --y).
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub x: Option<String>,
    /// Map mode, vertical axis: KEY:MIN:MAX:POINTS, e.g. tau:0.1:0.6:11 (needs --x).
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub y: Option<String>,
    /// Worker threads (default: all cores). The results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Refuse work whose results would need more memory than this (e.g. 4G, 512M; default:
    /// half the available memory, at most 2G).
    #[arg(long, value_name = "SIZE", value_parser = crate::input::parse_size)]
    pub max_memory: Option<u64>,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub out: Option<PathBuf>,
    /// Print the results as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The ensemble specification from the arguments (everything checked before any work).
pub fn spec_from(a: &Args) -> Result<(EnsembleOptions, crate::input::Resolved)> {
    let (r, file_terms) = a.input.resolve_with_terms()?;
    let analysis = if a.x.is_some() || a.y.is_some() {
        wobble::capability::Analysis::FallMap
    } else {
        wobble::capability::Analysis::Ensemble
    };
    let law = a.law.law(&r, file_terms, analysis)?;
    if law.is_none() {
        r.reject_delay_without_model()?;
    }
    wobble::capability::require(analysis, r.model, &r.params)?;
    let mut spec = a.runs.resolve()?;
    spec.model = r.model;
    spec.params = r.params;
    if let Some((_, l)) = law {
        let shared: wobble::controller::SharedController = std::sync::Arc::new(l);
        spec.law = Some(shared.into());
    }
    spec.disturbance.q = a.noise;
    spec.threads = a.threads;
    spec.max_memory = crate::input::max_memory(a.max_memory);
    spec.validate()?;
    Ok((spec, r))
}

pub fn run(a: Args) -> Result<()> {
    let (spec, r) = spec_from(&a)?;
    let out = a.out.as_deref().map(crate::input::begin_out).transpose()?;
    let t0 = Instant::now();
    match (&a.x, &a.y) {
        (None, None) => {
            let e = ensemble(&spec)?;
            let secs = t0.elapsed().as_secs_f64();
            let case = r.case.as_ref().map(|c| c.name);
            let j = report::json(&spec, &e, case);
            if let Some(out) = out {
                let csv = report::survival_csv(&e)?;
                let files = write_csv_figure_json(
                    out.path(),
                    "ensemble",
                    &csv,
                    &report::survival_figure(&spec, &e),
                    j.clone(),
                )?;
                crate::input::write_run(out.path(), "ensemble", Some(&r), &a)?;
                let files = crate::input::commit(out, &files)?;
                if !a.json {
                    for f in files {
                        outln!("wrote {}", f.display());
                    }
                }
            }
            if a.json {
                outln!("{}", serde_json::to_string_pretty(&j)?);
                return Ok(());
            }
            let p = e.fall_probability;
            let num = wobble::fmt::num;
            outln!(
                "{} runs of {} s ({} model, q = {}, dt = {:.6} s, {}) in {:.1} s",
                e.runs,
                num(spec.t_end),
                spec.model,
                num(spec.disturbance.q),
                e.h,
                spec.scheme.name(),
                secs
            );
            match e.undefined() {
                Some(why) => outln!("fall probability within {} s: {why}", num(spec.t_end)),
                None => outln!(
                    "fall probability within {} s: {:.4}  (95 % Wilson interval {:.4} – {:.4}; {} falls{})",
                    num(spec.t_end),
                    p.estimate,
                    p.ci_low,
                    p.ci_high,
                    e.falls,
                    if e.failures > 0 {
                        format!(", {} runs failed and are excluded", e.failures)
                    } else {
                        String::new()
                    }
                ),
            }
            let st = e.stationary;
            let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.4e}"));
            outln!(
                "stationary (t ≥ T/2, {} survivors): var φ = {} ± {} rad², var σ = {} ± {} rad²/s²",
                st.runs,
                f(st.var_phi),
                f(st.se_var_phi),
                f(st.var_sigma),
                f(st.se_var_sigma)
            );
            if let Some(l) = j["linear_prediction"].as_object() {
                outln!(
                    "linear response (3.4.8):        var φ = {} rad², var σ = {} rad²/s²",
                    f(l["var_phi"].as_f64()),
                    f(l["var_sigma"].as_f64())
                );
            }
            Ok(())
        }
        (Some(x), Some(y)) => {
            let spec = FallMapOptions::new(
                spec,
                SweepAxis::parse(x).context("--x")?,
                SweepAxis::parse(y).context("--y")?,
            );
            spec.validate()?;
            let Some(out) = out else {
                if !a.json {
                    bail!("--x/--y (map mode) needs --out DIR or --json");
                }
                let map = fall_map(&spec, &|_, _| {})?;
                outln!(
                    "{}",
                    serde_json::to_string_pretty(&report::map_json(
                        &map,
                        r.case.as_ref().map(|c| c.name)
                    ))?
                );
                return Ok(());
            };
            let map = fall_map(&spec, &|_, _| {})?;
            let secs = t0.elapsed().as_secs_f64();
            let j = report::map_json(&map, r.case.as_ref().map(|c| c.name));
            let files = write_csv_figure_json(
                out.path(),
                "fallmap",
                &report::map_csv(&map)?,
                &report::map_figure(&map)?,
                j.clone(),
            )?;
            crate::input::write_run(out.path(), "ensemble", Some(&r), &a)?;
            let files = crate::input::commit(out, &files)?;
            if a.json {
                outln!("{}", serde_json::to_string_pretty(&j)?);
            } else {
                outln!(
                    "{} × {} points × {} runs in {:.1} s",
                    spec.x.points,
                    spec.y.points,
                    spec.ensemble.runs,
                    secs
                );
                for f in files {
                    outln!("wrote {}", f.display());
                }
            }
            Ok(())
        }
        _ => bail!("--x and --y go together (map mode); give both or neither"),
    }
}
