//! `wobble chart`: every stability chart of the thesis by name (`wobble chart fig3.11`),
//! or any two-parameter sweep (`wobble chart --model pd --x a:-0.39:0.39:400 --y D:-100:100:400`).
//! Writes the figure (SVG + PNG), the grids (CSV + JSON metadata), the curve tables and a
//! summary with the numbers to compare with the thesis, every file atomically.

use crate::declared::Opts;
use crate::input::ParamArgs;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use wobble::sweep::{ChartSettings, SweepAxis, SweepOptions, DEFAULT_MAX_BYTES};
use wobble_report::charts::{self, ChartOutput, FIGURES};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    /// A figure of the thesis: fig2.4, fig3.3, …, fig3.11 (see --list). Omit it and give
    /// --x and --y for a sweep of your own.
    pub name: Option<String>,
    #[command(flatten)]
    pub input: ParamArgs,
    /// Horizontal axis of a custom sweep: KEY:MIN:MAX:POINTS, e.g. P:0:800:1000.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub x: Option<String>,
    /// Vertical axis of a custom sweep: KEY:MIN:MAX:POINTS, e.g. D:-100:300:800.
    #[arg(long, value_name = "KEY:MIN:MAX:POINTS", allow_hyphen_values = true)]
    pub y: Option<String>,
    /// Output folder, replaced as a whole by this run's files (default: the chart's name,
    /// e.g. fig3.11/ or sweep_delayed-pd_P_D/). A folder holding files wobble did not
    /// write is refused.
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub out: Option<PathBuf>,
    /// The chart's options, declared once in the library (`wobble::sweep::ChartSettings`).
    #[command(flatten)]
    #[serde(flatten)]
    pub opts: Opts<ChartSettings>,
    /// Format of the grids (NAME.csv or NAME.parquet; tables under 10000 rows stay CSV): csv (default; any tool) or parquet (typed columns,
    /// compressed; pandas.read_parquet, polars, xarray via pandas).
    #[arg(long, default_value = "csv", value_parser = ["csv", "parquet"])]
    pub format: String,
    /// Refuse a custom sweep whose results would need more memory than this (e.g. 4G, 512M;
    /// default: half the available memory, at most 2G).
    #[arg(long, value_name = "SIZE", value_parser = crate::input::parse_size)]
    pub max_memory: Option<u64>,
    /// List the figures and exit.
    #[arg(long)]
    pub list: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

struct Bar {
    bar: ProgressBar,
    stage: Mutex<String>,
}

impl Bar {
    fn new(quiet: bool) -> Self {
        let bar = if quiet || !std::io::stderr().is_terminal() {
            ProgressBar::hidden()
        } else {
            let b = ProgressBar::new(1);
            b.set_style(
                ProgressStyle::with_template("{msg:28} [{bar:40}] {pos}/{len} points, eta {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            b
        };
        Self {
            bar,
            stage: Mutex::new(String::new()),
        }
    }
    fn update(&self, stage: &str, done: usize, total: usize) {
        let mut s = self.stage.lock().unwrap_or_else(|p| p.into_inner());
        if *s != stage {
            *s = stage.to_string();
            self.bar.set_message(stage.to_string());
            self.bar.set_length(total as u64);
            self.bar.set_position(0);
        }
        if done as u64 > self.bar.position() {
            self.bar.set_position(done as u64);
        }
    }
}

fn print_summary(out: &ChartOutput, files: &[PathBuf]) -> Result<()> {
    outln!("{}: {}", out.name, out.caption);
    for n in out.notes() {
        outln!("  note: {n}");
    }
    for f in files {
        outln!("  wrote {}", f.display());
    }
    if !out.compared.is_empty() {
        outln!("  compared (ours vs reference):");
        for c in &out.compared {
            outln!(
                "    {}: {:.6} vs {:.6} ({})",
                c.quantity,
                c.ours,
                c.thesis,
                c.source
            );
        }
    }
    Ok(())
}

pub fn run(a: Args) -> Result<()> {
    if a.list {
        for (name, what) in FIGURES {
            outln!("{name:8} {what}");
        }
        return Ok(());
    }
    let format = crate::input::table_format(&a.format)?;
    let settings = a.opts.resolve()?;
    let bar = Bar::new(a.quiet);
    let progress = |stage: &str, done: usize, total: usize| bar.update(stage, done, total);
    let mut resolved = None;
    let mut resolution_used = None;
    let (dir, out) = match (&a.name, &a.x, &a.y) {
        (Some(name), None, None) => {
            if a.input.case.is_some()
                || a.input.params_file.is_some()
                || !a.input.set.is_empty()
                || a.input.model.is_some()
            {
                bail!(
                    "the figures of the thesis use the thesis's parameters; --case/--params/--set/--model \
                     apply only to a custom sweep with --x and --y"
                );
            }
            let Some((name, _)) = FIGURES.iter().find(|f| f.0.eq_ignore_ascii_case(name)) else {
                bail!(
                    "unknown figure `{name}`; the figures are: {}",
                    FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
                );
            };
            let used = charts::resolution_used(name, settings.resolution)?;
            if used != settings.resolution {
                eprintln!(
                    "warning: --resolution {}: {name} draws {used} points per axis (its range); \
                     run.json records resolution_used = {used}",
                    settings.resolution
                );
            }
            resolution_used = Some(used);
            let out = crate::input::begin_out(a.out.as_deref().unwrap_or(name.as_ref()))?;
            (out, charts::build(name, used, &progress)?)
        }
        (Some(_), _, _) => bail!("give either a figure name or --x and --y, not both"),
        (None, Some(x), Some(y)) => {
            let r = resolved.insert(a.input.resolve()?);
            let spec = SweepOptions::new(
                r.model,
                r.params,
                SweepAxis::parse(x).context("--x")?,
                SweepAxis::parse(y).context("--y")?,
            )?
            .max_bytes(match a.max_memory {
                Some(m) => usize::try_from(m).unwrap_or(usize::MAX),
                None => crate::input::memory_limit(DEFAULT_MAX_BYTES),
            })
            .abscissa(settings.abscissa);
            let default = PathBuf::from(charts::sweep_name(&spec));
            let out = crate::input::begin_out(a.out.as_deref().unwrap_or(&default))?;
            (out, charts::sweep_chart(spec, &progress)?)
        }
        (None, _, _) => bail!(
            "give a figure name ({}) or both --x and --y (KEY:MIN:MAX:POINTS)",
            FIGURES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
        ),
    };
    bar.bar.finish_and_clear();
    let files = charts::write_as(&out, dir.path(), format)?;
    let mut args = serde_json::to_value(&a)?;
    if let (Some(used), Some(obj)) = (resolution_used, args.as_object_mut()) {
        obj.insert("resolution_used".into(), used.into());
    }
    crate::input::write_run(dir.path(), "chart", resolved.as_ref(), &args)?;
    let files = crate::input::commit(dir, &files)?;
    print_summary(&out, &files)
}
