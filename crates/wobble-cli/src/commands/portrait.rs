//! `wobble portrait`: the nonlinear figures of the thesis by name (`wobble portrait fig2.8
//! --out DIR`: Figs 2.6, 2.7, 2.8, B.1, B.2), or a phase portrait of the constant-speed
//! model at any parameters (`wobble portrait --case C --set a=0 --out DIR`). Writes SVG,
//! PNG and the CSV data behind each figure, every file atomically.

use crate::declared::Opts;
use crate::input::ParamArgs;
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use wobble::nonlinear::PortraitOptions;
use wobble::ModelKind;
use wobble_report::portraits::{self, PortraitOutput, FIGURES};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    /// A figure of the thesis: fig2.6, fig2.7, fig2.8, figB.1, figB.2 (see --list). Omit it
    /// for a phase portrait at the parameters of --case/--params/--set.
    pub name: Option<String>,
    #[command(flatten)]
    pub input: ParamArgs,
    /// Output folder, replaced as a whole by this run's files (default: the figure's name,
    /// e.g. fig2.8/, or portrait/). A folder holding files wobble did not write is refused.
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub out: Option<PathBuf>,
    /// The portrait's options, declared once in the library
    /// (`wobble::nonlinear::PortraitOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub opts: Opts<PortraitOptions>,
    /// List the figures and exit.
    #[arg(long)]
    pub list: bool,
}

fn print_summary(out: &PortraitOutput, dir: &std::path::Path) -> Result<()> {
    outln!("{}: {}", out.name, out.caption);
    for f in out.all_files() {
        outln!("  wrote {}", dir.join(f).display());
    }
    if !out.compared.is_empty() {
        outln!("  compared (ours vs thesis):");
        for c in &out.compared {
            outln!(
                "    {}: {}: {} vs {} ({})",
                c.id,
                c.quantity,
                c.ours,
                c.thesis,
                if c.agree { "agrees" } else { "DISAGREES" }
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
    let given = a.input.case.is_some()
        || a.input.params_file.is_some()
        || !a.input.set.is_empty()
        || a.input.model.is_some();
    let mut resolved = None;
    let (dir, out) = match &a.name {
        Some(name) => {
            let name = portraits::figure_name(name)?;
            if given {
                bail!(
                    "the figure {name} uses its own representative parameters (see its caption); --case/--params/--set/--model apply only to a portrait without a figure name"
                );
            }
            let dir = crate::input::begin_out(a.out.as_deref().unwrap_or(name.as_ref()))?;
            let out = portraits::build_with(name, a.opts.resolve()?.resolution, dir.path())?;
            (dir, out)
        }
        None => {
            let r = resolved.insert(a.input.resolve()?);
            if a.input.model.is_some() {
                wobble::capability::require(
                    wobble::capability::Analysis::Portrait,
                    r.model,
                    &r.params,
                )?;
            }
            if let Some(c) = r
                .case
                .as_ref()
                .filter(|c| c.model != ModelKind::ConstantSpeed)
            {
                errln!(
                    "note: case {} is a {} case; the phase portrait is of the constant-speed model (2.2.9) at its parameters (P, D and τ do not enter)",
                    c.name, c.model
                );
            }
            let dir = crate::input::begin_out(a.out.as_deref().unwrap_or(Path::new("portrait")))?;
            let out = portraits::custom(&r.params, a.opts.resolve()?.resolution, dir.path())?;
            (dir, out)
        }
    };
    crate::input::write_run(dir.path(), "portrait", resolved.as_ref(), &a)?;
    let shown = dir.given().to_path_buf();
    crate::input::commit(dir, &[])?;
    print_summary(&out, &shown)
}
