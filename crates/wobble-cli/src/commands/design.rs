//! `wobble design`: where to stand and which board. Over speed, the gains (P, D) that
//! maximise the delay margin of the delayed skater, that margin and the area of the
//! stable P–D region at the rider's τ; with --x and --y, over two board or stance
//! parameters, the highest speed up to which the rider keeps a delay margin of at least
//! --margin % above τ with the best gains, the current board marked.

use crate::declared::Opts;
use crate::input::ParamArgs;
use anyhow::{bail, Context, Result};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use wobble::design::{
    design_over_speed, highest_speed_chart, ChartOptions, DesignOptions, DesignSettings,
    HighestSpeedChart, SpeedDesign,
};
use wobble::fmt::fixed;
use wobble::sweep::SweepAxis;
use wobble_report::design as out;

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// The design's options, declared once in the library (`wobble::design::DesignSettings`).
    #[command(flatten)]
    #[serde(flatten)]
    pub opts: Opts<DesignSettings>,
    /// Horizontal axis of the highest-speed chart: KEY:MIN:MAX:POINTS, KEY one of
    /// kappa_deg, s_t, a, l, c_t, e.g. a:-0.2:0.2:41. Undamped boards (c_t = 0) use the
    /// exact r-scaling shortcut; with damped trucks (a c_t axis or --set c_t=…) each board
    /// scans the --speeds points upwards, so its speed is within one speed step below.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub x: Option<String>,
    /// Vertical axis of the highest-speed chart, e.g. s_t:40:400:41.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub y: Option<String>,
    /// Threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Print JSON (per speed: V, P, D, delay_margin [s], region_area, …) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Output folder for the tables, figures (SVG + PNG) and JSON, replaced as a whole.
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub out: Option<PathBuf>,
    /// Format of the tables: csv (default) or parquet.
    #[arg(long, default_value = "csv", value_parser = ["csv", "parquet"])]
    pub format: String,
}

pub fn run(a: Args) -> Result<()> {
    let r = a.input.resolve()?;
    wobble::capability::require(wobble::capability::Analysis::Design, r.model, &r.params)?;
    let settings = a.opts.resolve()?;
    let fraction = settings.fraction();
    let format = crate::input::table_format(&a.format)?;
    let speeds = settings.speed_axis();
    let mut o = DesignOptions::new(r.params, speeds.clone())?;
    o.search = settings.search();
    o.threads = a.threads;
    o.validate()?;
    let chart_opts = match (&a.x, &a.y) {
        (Some(x), Some(y)) => {
            let mut c = ChartOptions::new(
                r.params,
                SweepAxis::parse(x).context("--x")?,
                SweepAxis::parse(y).context("--y")?,
                speeds.min.max(0.0),
                speeds.max,
            )?;
            c.fraction = fraction;
            c.speed_points = speeds.points;
            c.search = o.search;
            c.threads = a.threads;
            c.validate()?;
            Some(c)
        }
        (None, None) => None,
        _ => bail!("the highest-speed chart needs both --x and --y (KEY:MIN:MAX:POINTS)"),
    };
    let dir = a.out.as_deref().map(crate::input::begin_out).transpose()?;
    let t0 = Instant::now();
    let rows = design_over_speed(&o)?;
    let t_speed = t0.elapsed().as_secs_f64();
    let chart = chart_opts.as_ref().map(highest_speed_chart).transpose()?;
    let secs = t0.elapsed().as_secs_f64();
    // the margin is compared with τ, or with separate delays with τ_D (a τ_D along the ray
    // τ_P/τ_D fixed: wobble::linear::two_delays::ray_margin); with a kernel it is a mean
    // delay, the kernel's shape kept (wobble::linear::distributed::delay_margin)
    let (tau, rider) = match (r.params.distributed_delay(), r.params.separate_delays()) {
        (true, _) => (
            r.params.tau,
            format!(
                "rider's mean delay τ = {} s through {} (margins are mean delays, {} kept)",
                fixed(r.params.tau, 3),
                kernel_phrase(&r.params),
                match r.params.kernel {
                    wobble::controller::Kernel::Window => format!(
                        "w/τ = {}",
                        fixed(r.params.window.unwrap_or(0.0) / r.params.tau, 4)
                    ),
                    _ => "the order".to_string(),
                }
            ),
        ),
        (false, Some((tp, td))) => (
            td,
            format!(
                "rider's τ_P = {} s, τ_D = {} s (margins are τ_D along the ray τ_P/τ_D = {})",
                fixed(tp, 3),
                fixed(td, 3),
                fixed(tp / td, 4)
            ),
        ),
        (false, None) => (
            r.params.tau,
            format!("rider's τ = {} s", fixed(r.params.tau, 3)),
        ),
    };
    let meta = json!({
        "model": "delayed-pd",
        "case": r.case.as_ref().map(|c| c.name),
        "base_params": r.params,
        "search": o.search,
        "margin_percent": settings.margin,
        "elapsed_seconds": secs,
    });
    if a.json {
        let mut j = out::speed_metadata(&rows, meta.clone());
        if let Some(c) = &chart {
            j = out::chart_metadata(c, j);
        }
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        print_text(&rows, &rider, t_speed)?;
        if let Some(c) = &chart {
            print_chart(c, secs - t_speed)?;
        }
    }
    if let Some(dir) = dir {
        let title = format!("wobble design; {}", r.title());
        let fig = out::speed_figure(&rows, tau, fraction, &title);
        let mut files = out::write_speed_outputs(
            &rows,
            dir.path(),
            format,
            &fig,
            out::speed_metadata(&rows, meta.clone()),
        )?;
        if let Some(c) = &chart {
            files.extend(out::write_chart_outputs(
                c,
                dir.path(),
                format,
                &title,
                out::chart_metadata(c, meta),
            )?);
        }
        crate::input::write_run(dir.path(), "design", Some(&r), &a)?;
        let files = crate::input::commit(dir, &files)?;
        if !a.json {
            for f in files {
                outln!("wrote {}", f.display());
            }
        }
    }
    Ok(())
}

/// The rider's kernel in words: "a gamma kernel of order n" or "a uniform window of w s".
fn kernel_phrase(p: &wobble::Params) -> String {
    match p.kernel {
        wobble::controller::Kernel::Window => format!(
            "a uniform window of width {} s",
            wobble::fmt::num(p.window.unwrap_or(0.0))
        ),
        _ => format!(
            "a gamma kernel of order {}",
            wobble::fmt::num(p.kernel_order.unwrap_or(1.0))
        ),
    }
}

fn print_text(rows: &[SpeedDesign], rider: &str, secs: f64) -> Result<()> {
    outln!(
        "best gains for the largest delay margin at {} speeds ({:.2} s); {rider}",
        rows.len(),
        secs,
    );
    outln!(
        "{:>8} {:>10} {:>10} {:>12} {:>8} {:>14} {:>10}",
        "V (m/s)",
        "P (N m)",
        "D (N m s)",
        "margin (s)",
        "margin/τ",
        "area (N²m²s)",
        "(3.4.28)"
    );
    for d in rows {
        outln!(
            "{:>8} {:>10} {:>10} {:>12} {:>8} {:>14} {:>10}",
            fixed(d.V, 3),
            fixed(d.P, 3),
            fixed(d.D, 3),
            fixed(d.delay_margin, 4),
            fixed(d.margin_ratio, 3),
            fixed(d.region_area, 2),
            if d.tau_max.is_finite() {
                fixed(d.tau_max, 4)
            } else {
                "-".into()
            }
        );
    }
    Ok(())
}

fn print_chart(c: &HighestSpeedChart, secs: f64) -> Result<()> {
    let o = &c.options;
    let none = c.speed.iter().filter(|v| v.is_nan()).count();
    let full = c.speed.iter().filter(|v| **v >= o.speed_max).count();
    outln!(
        "highest speed keeping a delay margin ≥ {} s at every speed from {} m/s, over {} × {} ({:.2} s, {}):",
        fixed(c.target_margin, 4),
        o.speed_min,
        o.x.label(),
        o.y.label(),
        secs,
        match c.method {
            wobble::design::ChartMethod::RScaling => "r-scaling, exact".to_string(),
            wobble::design::ChartMethod::SpeedScan => format!(
                "damped trucks: scan of {} speeds, within one step {} m/s below",
                o.speed_points,
                fixed((o.speed_max - o.speed_min) / (o.speed_points - 1) as f64, 3)
            ),
        }
    );
    outln!(
        "  {} of {} boards up to {} m/s (the range's end), {} none",
        full,
        c.speed.len(),
        o.speed_max,
        none
    );
    let (x, y, v) = c.current;
    outln!(
        "  this board ({} = {}, {} = {}): {}",
        o.x.key,
        x,
        o.y.key,
        y,
        if v.is_finite() {
            format!("{} m/s", fixed(v, 3))
        } else {
            "no speed in the range".into()
        }
    );
    Ok(())
}
