//! `wobble basin`: the safe-perturbation map — over a grid of two parameters, the largest
//! push σ(0) (or φ(0)) the skater survives for a horizon, with the linear stability boundary
//! drawn over it. Writes `basin.csv`, `basin.json` and the figure `basin.svg`/`basin.png`.

use crate::charts::axis_label;
use crate::input::ParamArgs;
use crate::output::write_csv_figure_json;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;
use wobble::basin::{
    basin_map, BasinMap, BasinSpec, Perturbation, PushOptions, PushStatus, DEFAULT_MAX_POINTS,
};
use wobble::sweep::SweepAxis;
use wobble_ode::Method;
use wobble_plot::{
    Color, Colormap, Contour, Dash, Figure, Grid, Heatmap, LegendPos, Marker, Panel, Region,
    Scatter,
};

#[derive(Debug, clap::Args)]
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
    /// Early stop of a survived run once max(|φ|, |σ|/α_g) stays below CAPTURE · φ* for a
    /// 2 s chunk (φ*: smallest nontrivial equilibrium tilt); 0 runs every survivor to the
    /// horizon.
    #[arg(long, default_value_t = 1e-2, allow_hyphen_values = true)]
    pub capture: f64,
    /// Worker threads (default: all cores). The map does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Refuse grids with more points than this.
    #[arg(long, default_value_t = DEFAULT_MAX_POINTS)]
    pub max_points: usize,
    /// Output folder (created if missing) for basin.csv, basin.json and the figure.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The map's specification from the arguments (everything checked before any work).
pub fn spec_from(a: &Args) -> Result<(BasinSpec, crate::input::Resolved)> {
    let r = a.input.resolve()?;
    let x = SweepAxis::parse(&a.x).context("--x")?;
    let y = SweepAxis::parse(&a.y).context("--y")?;
    let mut spec = BasinSpec::new(r.model, r.params, x, y)?;
    spec.push = PushOptions {
        perturbation: Perturbation::parse(&a.perturb)?,
        horizon: a.horizon,
        max_push: a.max_push,
        coarse: a.coarse,
        refine: a.refine,
        rtol: a.rtol,
        atol: a.atol,
        method: if a.method == "dop853" {
            Method::Dop853
        } else {
            Method::Dopri5
        },
        capture: a.capture,
        ..PushOptions::default()
    };
    spec.max_points = a.max_points;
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

/// basin.csv: one row per grid point.
pub fn csv(map: &BasinMap) -> Result<Vec<u8>> {
    let s = &map.spec;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "i",
        "j",
        s.x.key.as_str(),
        s.y.key.as_str(),
        "safe_push",
        "fall_push",
        "fall_time",
        "status",
        "verdict",
        "abscissa",
        "d_tilde",
        "neutral_unstable",
        "survivor_above",
        "simulations",
        "failures",
    ])?;
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v:.9e}")
        } else {
            String::new()
        }
    };
    for j in 0..s.y.points {
        for i in 0..s.x.points {
            let c = map.cell(i, j);
            w.write_record([
                i.to_string(),
                j.to_string(),
                num(s.x.value(i)),
                num(s.y.value(j)),
                num(c.push.safe),
                num(c.push.fall),
                num(c.push.fall_time),
                c.push.status.name().to_string(),
                c.verdict.map_or("undecided", |v| v.name()).to_string(),
                num(c.abscissa),
                num(c.d_tilde),
                (c.neutral_unstable as u8).to_string(),
                c.push.survivor_above.map_or(String::new(), num),
                c.push.simulations.to_string(),
                c.push.failures.to_string(),
            ])?;
        }
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// The heatmap of the safe push with the linear stability boundary (spectral abscissa = 0)
/// and, where it enters the ranges, |d̃| = 1.
pub fn figure(map: &BasinMap, title: &str) -> Result<Figure> {
    let s = &map.spec;
    let (nx, ny) = (s.x.points, s.y.points);
    let (xr, yr) = ((s.x.min, s.x.max), (s.y.min, s.y.max));
    let cap = s.push.cap();
    let safe: Vec<f64> = map
        .cells
        .iter()
        .map(|c| match c.push.status {
            PushStatus::LinearlyUnstable => f64::NAN,
            _ => c.push.safe,
        })
        .collect();
    let unstable: Vec<bool> = map
        .cells
        .iter()
        .map(|c| c.push.status == PushStatus::LinearlyUnstable)
        .collect();
    let hi = safe
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    let hi = if hi > 0.0 { hi } else { cap };
    let capped = map
        .cells
        .iter()
        .any(|c| c.push.status == PushStatus::AboveCap);
    let unit = match s.push.perturbation {
        Perturbation::Sigma => "rad/s",
        Perturbation::Phi => "rad",
    };
    let sym = match s.push.perturbation {
        Perturbation::Sigma => "σ(0)",
        Perturbation::Phi => "φ(0)",
    };
    let mut panel = Panel::new()
        .title(title)
        .x_label(axis_label(&s.x.key))
        .y_label(axis_label(&s.y.key))
        .x_range(xr.0, xr.1)
        .y_range(yr.0, yr.1)
        .legend(LegendPos::TopRight);
    if nx >= 2 && ny >= 2 {
        if unstable.iter().any(|b| *b) {
            // grey underneath everything: the unstable cells are NaN in the heatmap, so no
            // anti-aliased seam between a grey and a coloured cell can show white
            let all = Grid::new(xr, yr, nx, ny, vec![true; nx * ny])?;
            panel = panel.region(Region::from_bool(
                &all,
                Color::hex(0xD9D9D9),
                Some("straight motion unstable (push 0)"),
            ));
        }
        let g = Grid::new(xr, yr, nx, ny, safe)?;
        panel = panel.heatmap(
            Heatmap::new(g)
                .colormap(Colormap::Viridis)
                .limits(0.0, hi)
                .colorbar(if capped {
                    format!("safe push {sym} ({unit}), top: ≥ cap")
                } else {
                    format!("safe push {sym} ({unit})")
                }),
        );
        let ab: Vec<f64> = map.cells.iter().map(|c| c.abscissa).collect();
        let ag = Grid::new(xr, yr, nx, ny, ab)?;
        panel = panel.contour(
            Contour::new(ag, vec![0.0])
                .color(Color::BLACK)
                .width(2.0)
                .label("linear stability boundary"),
        );
        let dt: Vec<f64> = map.cells.iter().map(|c| c.d_tilde.abs()).collect();
        if dt.iter().any(|v| *v >= 1.0) {
            let dg = Grid::new(xr, yr, nx, ny, dt)?;
            panel = panel.contour(
                Contour::new(dg, vec![1.0])
                    .color(Color::VERMILLION)
                    .dash(Dash::Dashed)
                    .width(2.0)
                    .label("|d̃| = 1"),
            );
        }
    }
    let nonmono: Vec<(f64, f64)> = (0..map.cells.len())
        .filter(|&k| map.cells[k].push.survivor_above.is_some())
        .map(|k| (s.x.value(k % nx), s.y.value(k / nx)))
        .collect();
    if !nonmono.is_empty() {
        panel = panel.scatter(
            Scatter::new(nonmono)
                .marker(Marker::Cross)
                .size(5.0)
                .color(Color::VERMILLION)
                .label("non-monotone (a larger push survived)"),
        );
    }
    Ok(Figure::single(panel).size(1100, 780))
}

/// `P = 50 N m, D = 20 N m s, τ = 0.294 s, V = 2 m/s` without the keys in `skip`.
pub fn fixed_text(p: &wobble::Params, skip: &[&str]) -> String {
    [
        ("V", p.V, "V = {} m/s"),
        ("P", p.P, "P = {} N m"),
        ("D", p.D, "D = {} N m s"),
        ("tau", p.tau, "τ = {} s"),
    ]
    .iter()
    .filter(|(k, _, _)| !skip.contains(k))
    .map(|(_, v, f)| f.replace("{}", &format!("{}", (v * 1e6).round() / 1e6)))
    .collect::<Vec<_>>()
    .join(", ")
}

/// Write the three outputs; returns the files.
pub fn write_outputs(
    map: &BasinMap,
    dir: &Path,
    title: &str,
    meta: serde_json::Value,
) -> Result<Vec<PathBuf>> {
    write_csv_figure_json(dir, "basin", &csv(map)?, &figure(map, title)?, meta)
}

/// The metadata of a map.
pub fn metadata(map: &BasinMap, r: &crate::input::Resolved, seconds: f64) -> serde_json::Value {
    let s = &map.spec;
    let counts: serde_json::Map<String, serde_json::Value> = map
        .status_counts()
        .iter()
        .map(|(st, n)| (st.name().to_string(), json!(n)))
        .collect();
    let finite = |v: f64| if v.is_finite() { Some(v) } else { None };
    let dt: Vec<f64> = map.cells.iter().map(|c| c.d_tilde).collect();
    let dmin = dt.iter().copied().fold(f64::INFINITY, f64::min);
    let dmax = dt.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let best = map
        .cells
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.push.safe.total_cmp(&b.1.push.safe))
        .map(|(k, c)| {
            json!({
                s.x.key.clone(): s.x.value(k % s.x.points),
                s.y.key.clone(): s.y.value(k / s.x.points),
                "safe_push": c.push.safe,
            })
        });
    json!({
        "command": "basin",
        "wobble_version": wobble::sweep::VERSION,
        "model": s.model.name(),
        "case": r.case.as_ref().map(|c| c.name),
        "base_params": s.base,
        "x": s.x,
        "y": s.y,
        "push": s.push,
        "cap": s.push.cap(),
        "bracket_width": s.push.cap() / s.push.coarse as f64 / 2f64.powi(s.push.refine as i32),
        "points": map.cells.len(),
        "status_counts": counts,
        "non_monotone_points": map.cells.iter().filter(|c| c.push.survivor_above.is_some()).count(),
        "neutral_unstable_points": map.cells.iter().filter(|c| c.neutral_unstable).count(),
        "d_tilde_range": [finite(dmin), finite(dmax)],
        "simulations": map.simulations(),
        "largest_safe_push": best,
        "elapsed_seconds": seconds,
        "threads": s.threads,
        "warnings": map.warnings,
        "columns": {
            "safe_push": "largest push survived with every scanned push below it (0: straight motion linearly unstable; the cap when status is above-cap)",
            "fall_push": "smallest push that fell (upper end of the bisection bracket)",
            "fall_time": "time of the fall of fall_push [s]",
            "survivor_above": "a coarse push above the first fall that was survived (non-monotone), if any",
            "neutral_unstable": "1 where |d̃| ≥ 1 (unstable difference operator)",
        },
    })
}

pub fn run(a: Args) -> Result<()> {
    let (spec, r) = spec_from(&a)?;
    let n = spec.len();
    let pb = bar(a.quiet, n);
    let t0 = Instant::now();
    let map = basin_map(&spec, &|d, _| pb.set_position(d as u64))?;
    pb.finish_and_clear();
    let secs = t0.elapsed().as_secs_f64();
    for w in &map.warnings {
        eprintln!("warning: {w}");
    }
    let title = format!(
        "safe push, {} s horizon; {}",
        spec.push.horizon,
        fixed_text(&spec.base, &[&spec.x.key, &spec.y.key])
    );
    let meta = metadata(&map, &r, secs);
    let files = write_outputs(&map, &a.out, &title, meta)?;
    let counts = map.status_counts();
    println!(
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
        println!("wrote {}", f.display());
    }
    Ok(())
}
