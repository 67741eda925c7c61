//! `wobble ensemble`: the skater under a random disturbance torque — the fall probability
//! within T with its Wilson 95 % interval, the survival curve and the stationary variances
//! of φ and σ over N runs; with `--x` and `--y`, the fall-probability map over two
//! parameters instead. Writes `ensemble.csv/.json/.svg/.png` (or `fallmap.*`) with `--out`;
//! `--json` prints the JSON on stdout.

use crate::input::ParamArgs;
use anyhow::{bail, Context, Result};
use serde_json::{json, Value};
use std::path::PathBuf;
use std::time::Instant;
use wobble::noise::{
    ensemble, fall_map, linear_variance, Disturbance, Ensemble, EnsembleOptions, FallMap,
    FallMapOptions, DEFAULT_MAX_STEPS, DEFAULT_STEP,
};
use wobble::sweep::SweepAxis;
use wobble::ModelKind;
use wobble_ode::Scheme;
use wobble_plot::{Color, Colormap, Contour, Dash, Figure, Grid, Heatmap, LegendPos, Line, Panel};
use wobble_report::charts::axis_label;
use wobble_report::output::{csv_bytes, write_csv_figure_json};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// Intensity q of the disturbance on σ′ [rad s^-3/2]: σ′ = f(…) + q ξ(t).
    #[arg(long, value_name = "Q", allow_hyphen_values = true)]
    pub noise: f64,
    /// Correlation time of an Ornstein–Uhlenbeck disturbance [s] (0: white noise).
    #[arg(
        long,
        value_name = "T",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub noise_tau: f64,
    /// Number of runs N, each from the parameters' initial conditions (σ(0) = 0.1 rad/s by
    /// default; --set sigma=0 starts upright at rest) and the straight-line history.
    #[arg(long, default_value_t = 1000)]
    pub runs: usize,
    /// Horizon T [s]: the probability of a fall (|φ| = π/2) within T.
    #[arg(long, default_value_t = 60.0, allow_hyphen_values = true)]
    pub t_end: f64,
    /// Seed of the random streams (run r uses stream r of ChaCha8 seeded with it).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Requested step [s]; the delayed skater uses τ/⌈τ/dt⌉ so that the lag is a grid point.
    #[arg(long, default_value_t = DEFAULT_STEP, allow_hyphen_values = true)]
    pub dt: f64,
    /// Integrator: heun (strong order 1, weak order 2) or euler (Euler–Maruyama, 1 and 1).
    #[arg(long, default_value = "heun", value_parser = ["heun", "euler"])]
    pub scheme: String,
    /// Map mode, horizontal axis: KEY:MIN:MAX:POINTS, e.g. V:1:4:16 (needs --y).
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub x: Option<String>,
    /// Map mode, vertical axis: KEY:MIN:MAX:POINTS, e.g. tau:0.1:0.6:11 (needs --x).
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub y: Option<String>,
    /// Worker threads (default: all cores). The results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Refuse work of more than this many integration steps (runs × t_end/dt × points).
    #[arg(long, default_value_t = DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the results as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The ensemble specification from the arguments (everything checked before any work).
pub fn spec_from(a: &Args) -> Result<(EnsembleOptions, crate::input::Resolved)> {
    let r = a.input.resolve()?;
    r.reject_delay_without_model()?;
    let mut spec = EnsembleOptions::new(
        r.model,
        r.params,
        Disturbance {
            q: a.noise,
            tau_noise: a.noise_tau,
        },
    );
    spec.runs = a.runs;
    spec.t_end = a.t_end;
    spec.seed = a.seed;
    spec.h = a.dt;
    spec.scheme = if a.scheme == "euler" {
        Scheme::EulerMaruyama
    } else {
        Scheme::Heun
    };
    spec.threads = a.threads;
    spec.max_steps = a.max_steps;
    spec.validate()?;
    Ok((spec, r))
}

/// The JSON of an ensemble (no timings, so the same seed gives the same bytes).
pub fn to_json(spec: &EnsembleOptions, e: &Ensemble, r: &crate::input::Resolved) -> Value {
    let lin = (spec.model == ModelKind::DelayedPd)
        .then(|| linear_variance(&spec.params, spec.disturbance))
        .flatten();
    json!({
        "command": "ensemble",
        "wobble_version": wobble::sweep::VERSION,
        "model": spec.model.name(),
        "case": r.case.as_ref().map(|c| c.name),
        "params": spec.params,
        "noise": {"q": spec.disturbance.q, "tau_noise": spec.disturbance.tau_noise,
                  "kind": if spec.disturbance.is_coloured() { "ornstein-uhlenbeck" } else { "white" }},
        "runs": e.runs,
        "t_end": spec.t_end,
        "dt": e.h,
        "dt_requested": spec.h,
        "scheme": spec.scheme.name(),
        "seed": spec.seed,
        "falls": e.falls,
        "failures": e.failures,
        "fall_probability": e.fall_probability,
        "survival": e.survival,
        "stationary": e.stationary,
        "linear_prediction": lin,
        "fall_times": e.fall_times,
        "steps": e.steps,
        "notes": {
            "fall_probability": "falls within t_end / (runs − failures), Wilson 95 % score interval",
            "stationary": "time averages over [t_end/2, t_end] of the surviving runs, across runs; se by the delta method",
            "linear_prediction": "q²/2π ∫|1/D(iω)|² S(ω) dω with D of (3.4.8): the small-noise limit",
        },
    })
}

fn survival_figure(spec: &EnsembleOptions, e: &Ensemble) -> Figure {
    let p = &e.fall_probability;
    let panel = Panel::new()
        .title(format!(
            "{} runs, q = {} rad s^-3/2{}: P(fall within {} s) = {:.3} [{:.3}, {:.3}]",
            e.runs,
            spec.disturbance.q,
            if spec.disturbance.is_coloured() {
                format!(", τ_n = {} s", spec.disturbance.tau_noise)
            } else {
                String::new()
            },
            spec.t_end,
            p.estimate,
            p.ci_low,
            p.ci_high
        ))
        .x_label("t (s)")
        .y_label("survival S(t)")
        .x_range(0.0, spec.t_end)
        .y_range(0.0, 1.02)
        .legend(LegendPos::BottomLeft)
        .line(
            Line::new(e.survival.t.clone(), e.survival.s.clone())
                .color(Color::BLUE)
                .label("fraction not fallen"),
        );
    Figure::single(panel).size(1100, 700)
}

fn map_csv(map: &FallMap) -> Result<Vec<u8>> {
    let s = &map.spec;
    let col = |f: &dyn Fn(&wobble::noise::FallCell) -> f64| -> Vec<f64> {
        map.cells.iter().map(f).collect()
    };
    let cols = [
        col(&|c| c.i as f64),
        col(&|c| c.j as f64),
        col(&|c| c.x),
        col(&|c| c.y),
        col(&|c| c.fall_probability.estimate),
        col(&|c| c.fall_probability.ci_low),
        col(&|c| c.fall_probability.ci_high),
        col(&|c| c.falls as f64),
        col(&|c| c.failures as f64),
        col(&|c| c.median_fall_time.unwrap_or(f64::NAN)),
        col(&|c| c.var_phi.unwrap_or(f64::NAN)),
        col(&|c| c.abscissa),
    ];
    let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
    csv_bytes(
        &[
            "i",
            "j",
            &s.x.key,
            &s.y.key,
            "fall_probability",
            "ci_low",
            "ci_high",
            "falls",
            "failures",
            "median_fall_time",
            "var_phi",
            "abscissa",
        ],
        &refs,
    )
}

fn map_figure(map: &FallMap) -> Result<Figure> {
    let s = &map.spec;
    let (nx, ny) = (s.x.points, s.y.points);
    let e = &s.ensemble;
    let mut panel = Panel::new()
        .title(format!(
            "P(fall within {} s), q = {} rad s^-3/2, {} runs per point",
            e.t_end, e.disturbance.q, e.runs
        ))
        .x_label(axis_label(&s.x.key))
        .y_label(axis_label(&s.y.key))
        .x_range(s.x.min, s.x.max)
        .y_range(s.y.min, s.y.max)
        .legend(LegendPos::TopRight);
    if nx >= 2 && ny >= 2 {
        let v: Vec<f64> = map
            .cells
            .iter()
            .map(|c| c.fall_probability.estimate)
            .collect();
        let g = Grid::new((s.x.min, s.x.max), (s.y.min, s.y.max), nx, ny, v)?;
        let ab: Vec<f64> = map.cells.iter().map(|c| c.abscissa).collect();
        let ag = Grid::new((s.x.min, s.x.max), (s.y.min, s.y.max), nx, ny, ab)?;
        panel = panel
            .heatmap(
                Heatmap::new(g.clone())
                    .colormap(Colormap::Viridis)
                    .limits(0.0, 1.0)
                    .colorbar("fall probability"),
            )
            .contour(
                Contour::new(g, vec![0.5])
                    .color(Color::BLACK)
                    .width(2.0)
                    .label("P = 0.5"),
            )
            .contour(
                Contour::new(ag, vec![0.0])
                    .color(Color::VERMILLION)
                    .dash(Dash::Dashed)
                    .width(2.0)
                    .label("linear stability boundary"),
            );
    }
    Ok(Figure::single(panel).size(1100, 780))
}

fn map_json(map: &FallMap, r: &crate::input::Resolved) -> Value {
    let s = &map.spec;
    json!({
        "command": "ensemble",
        "mode": "map",
        "wobble_version": wobble::sweep::VERSION,
        "model": s.ensemble.model.name(),
        "case": r.case.as_ref().map(|c| c.name),
        "base_params": s.ensemble.params,
        "noise": {"q": s.ensemble.disturbance.q, "tau_noise": s.ensemble.disturbance.tau_noise},
        "runs": s.ensemble.runs,
        "t_end": s.ensemble.t_end,
        "dt_requested": s.ensemble.h,
        "scheme": s.ensemble.scheme.name(),
        "seed": s.ensemble.seed,
        "x": s.x,
        "y": s.y,
        "points": map.cells.len(),
        "random_streams": "common random numbers: every point uses the streams (seed, run index)",
        "cells": map.cells,
    })
}

pub fn run(a: Args) -> Result<()> {
    let (spec, r) = spec_from(&a)?;
    let t0 = Instant::now();
    match (&a.x, &a.y) {
        (None, None) => {
            let e = ensemble(&spec)?;
            let secs = t0.elapsed().as_secs_f64();
            let j = to_json(&spec, &e, &r);
            if let Some(dir) = &a.out {
                let csv = csv_bytes(&["t", "S"], &[&e.survival.t, &e.survival.s])?;
                let files = write_csv_figure_json(
                    dir,
                    "ensemble",
                    &csv,
                    &survival_figure(&spec, &e),
                    j.clone(),
                )?;
                if !a.json {
                    for f in files {
                        println!("wrote {}", f.display());
                    }
                }
            }
            if a.json {
                println!("{}", serde_json::to_string_pretty(&j)?);
                return Ok(());
            }
            let p = e.fall_probability;
            println!(
                "{} runs of {} s ({} model, q = {}, dt = {:.6} s, {}) in {:.1} s",
                e.runs,
                spec.t_end,
                spec.model,
                spec.disturbance.q,
                e.h,
                spec.scheme.name(),
                secs
            );
            println!(
                "fall probability within {} s: {:.4}  (95 % Wilson interval {:.4} – {:.4}; {} falls{})",
                spec.t_end,
                p.estimate,
                p.ci_low,
                p.ci_high,
                e.falls,
                if e.failures > 0 {
                    format!(", {} runs failed and are excluded", e.failures)
                } else {
                    String::new()
                }
            );
            let st = e.stationary;
            let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.4e}"));
            println!(
                "stationary (t ≥ T/2, {} survivors): var φ = {} ± {} rad², var σ = {} ± {} rad²/s²",
                st.runs,
                f(st.var_phi),
                f(st.se_var_phi),
                f(st.var_sigma),
                f(st.se_var_sigma)
            );
            if let Some(l) = j["linear_prediction"].as_object() {
                println!(
                    "linear response (3.4.8):        var φ = {} rad², var σ = {} rad²/s²",
                    f(l["var_phi"].as_f64()),
                    f(l["var_sigma"].as_f64())
                );
            }
            Ok(())
        }
        (Some(x), Some(y)) => {
            let spec = FallMapOptions {
                ensemble: spec,
                x: SweepAxis::parse(x).context("--x")?,
                y: SweepAxis::parse(y).context("--y")?,
            };
            spec.validate()?;
            let Some(dir) = &a.out else {
                if !a.json {
                    bail!("--x/--y (map mode) needs --out DIR or --json");
                }
                let map = fall_map(&spec, &|_, _| {})?;
                println!("{}", serde_json::to_string_pretty(&map_json(&map, &r))?);
                return Ok(());
            };
            let map = fall_map(&spec, &|_, _| {})?;
            let secs = t0.elapsed().as_secs_f64();
            let j = map_json(&map, &r);
            let files = write_csv_figure_json(
                dir,
                "fallmap",
                &map_csv(&map)?,
                &map_figure(&map)?,
                j.clone(),
            )?;
            if a.json {
                println!("{}", serde_json::to_string_pretty(&j)?);
            } else {
                println!(
                    "{} × {} points × {} runs in {:.1} s",
                    spec.x.points, spec.y.points, spec.ensemble.runs, secs
                );
                for f in files {
                    println!("wrote {}", f.display());
                }
            }
            Ok(())
        }
        _ => bail!("--x and --y go together (map mode); give both or neither"),
    }
}
