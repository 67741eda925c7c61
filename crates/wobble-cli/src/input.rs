//! Parameter sources shared by every command: `--case`, `--params FILE.toml`, `--set K=V`,
//! `--model M`, applied in that order (each later source overrides the earlier).

use anyhow::{Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use wobble::cases::{self, Case};
use wobble::{ModelKind, Params};
use wobble_report::output::AtomicDir;

/// Where the parameters come from.
#[derive(Debug, Clone, Args, serde::Serialize)]
pub struct ParamArgs {
    /// A built-in case: a table of the thesis (A.1–A.4, C.1–C.4, D.1–D.5, E.1–E.4, table-3.2).
    #[arg(long, value_name = "NAME")]
    pub case: Option<String>,
    /// A TOML file with parameters (keys h, m, g, l, kappa_deg, a, s_t, c_t, V, P, D, tau,
    /// spring; initial conditions under [initial]: rho, sigma, phi, X, Y, psi, beta). c_t
    /// is the truck damping [N m s] (default 0, the thesis); beta = β(0), only with c_t > 0.
    #[arg(long = "params", value_name = "FILE")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub params_file: Option<PathBuf>,
    /// Override one parameter, e.g. --set V=3.5 --set initial.sigma=0.2 (repeatable); the
    /// thesis's symbols work too (--set τ=0.3, κ, σ, φ, ψ, ρ).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// The model: self-balancing, constant-speed, rigid, pd, delayed-pd (default: the
    /// case's model, else delayed-pd).
    #[arg(long, value_name = "MODEL")]
    pub model: Option<String>,
}

/// A path in `run.json`, as text: lossily where it is not UTF-8 (serde refuses such a
/// `PathBuf`, which failed a run with a non-UTF-8 `--out` after all its work).
pub fn path_text<S: serde::Serializer>(p: &Path, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&p.to_string_lossy())
}

/// [`path_text`] of an optional path.
pub fn opt_path_text<S: serde::Serializer>(p: &Option<PathBuf>, s: S) -> Result<S::Ok, S::Error> {
    match p {
        Some(p) => s.serialize_some(&*p.to_string_lossy()),
        None => s.serialize_none(),
    }
}

/// Validated parameters with the model and the case they came from.
#[derive(Debug, Clone)]
pub struct Resolved {
    pub params: Params,
    pub model: ModelKind,
    pub case: Option<Case>,
    /// The keys the user gave explicitly (in the file or with --set).
    pub explicit: Vec<String>,
}

impl Resolved {
    /// The parameters that differ from the case's ([`Case::changes`]).
    pub fn changes(&self, with_initial: bool) -> Vec<String> {
        self.case
            .as_ref()
            .map_or_else(Vec::new, |c| c.changes(&self.params, with_initial))
    }

    /// Why the case's stated outcome does not apply here, if it does not
    /// ([`Case::mismatch`]).
    pub fn case_mismatch(&self, with_initial: bool) -> Option<String> {
        self.case
            .as_ref()?
            .mismatch(self.model, &self.params, with_initial)
    }

    /// A title for figures and text: the case and its caption (which states the thesis's
    /// outcome) only when the run is the case's own; a modified case names its changes
    /// and the model instead.
    pub fn title(&self) -> String {
        match &self.case {
            Some(c) if self.case_mismatch(true).is_none() => {
                format!("Case {}: {}", c.name, c.caption)
            }
            Some(c) => {
                let ch = self.changes(true);
                if ch.is_empty() {
                    format!("Case {} parameters, {} model", c.name, self.model)
                } else {
                    format!(
                        "Case {} modified ({}), {} model",
                        c.name,
                        ch.join(", "),
                        self.model
                    )
                }
            }
            None => format!("{} model", self.model),
        }
    }

    /// A delay given explicitly to a model without one is an error, not silently ignored.
    pub fn reject_delay_without_model(&self) -> Result<()> {
        if !self.model.is_delayed()
            && self.params.tau != 0.0
            && self.explicit.iter().any(|k| k == "tau")
        {
            anyhow::bail!(
                "tau = {}: the model `{}` has no delay; use --model delayed-pd, or leave tau out",
                wobble::fmt::num(self.params.tau),
                self.model
            );
        }
        Ok(())
    }
}

impl ParamArgs {
    /// Apply the sources in order and validate once.
    pub fn resolve(&self) -> Result<Resolved> {
        let case = match &self.case {
            Some(name) => Some(cases::get(name)?),
            None => None,
        };
        let mut params = case.as_ref().map(|c| c.params).unwrap_or_default();
        let mut explicit = Vec::new();
        if let Some(path) = &self.params_file {
            let text = read_params_file(path)
                .with_context(|| format!("cannot read parameter file {}", path.display()))?;
            explicit.extend(
                params
                    .apply_toml(&text)
                    .with_context(|| format!("{}", path.display()))?,
            );
        }
        explicit.extend(params.apply_overrides(&self.set)?);
        params.validate()?;
        let model = match &self.model {
            Some(m) => ModelKind::parse(m)?,
            None => case.as_ref().map_or(ModelKind::DelayedPd, |c| c.model),
        };
        Ok(Resolved {
            params,
            model,
            case,
            explicit,
        })
    }
}

/// Half the available memory (from /proc/meminfo), at most `cap` (and `cap` where the
/// figure is unknown).
pub fn memory_limit(cap: usize) -> usize {
    let avail = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
        s.lines()
            .find(|l| l.starts_with("MemAvailable:"))
            .and_then(|l| l.split_whitespace().nth(1)?.parse::<usize>().ok())
            .map(|kib| kib.saturating_mul(1024) / 2)
    });
    avail.map_or(cap, |a| a.min(cap))
}

/// A memory size for `--max-memory`: bytes, or a number with a binary suffix K, M, G or T
/// (KiB … TiB; `4G` is 4 GiB).
pub fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let t = t
        .strip_suffix("iB")
        .or_else(|| t.strip_suffix('B'))
        .unwrap_or(t);
    let (num, unit) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => (&t[..i], c.to_ascii_uppercase()),
        _ => (t, ' '),
    };
    let scale = match unit {
        ' ' => 1.0,
        'K' => 1024.0,
        'M' => 1024.0 * 1024.0,
        'G' => 1024.0 * 1024.0 * 1024.0,
        'T' => 1024.0 * 1024.0 * 1024.0 * 1024.0,
        _ => f64::NAN,
    };
    match num.trim().parse::<f64>() {
        Ok(v) if (v * scale).is_finite() && v * scale >= 1.0 && v * scale < 1.8e19 => {
            Ok((v * scale) as u64)
        }
        _ => Err(format!(
            "`{}`: a memory size, e.g. 4G, 512M or a number of bytes (at least 1 byte, below 16 EiB)",
            wobble::fmt::echo(s)
        )),
    }
}

/// The memory limit of a run: `--max-memory` as given, else half the available memory, at
/// most [`wobble::executor::DEFAULT_MAX_MEMORY`].
pub fn max_memory(given: Option<u64>) -> u64 {
    given.unwrap_or_else(|| memory_limit(wobble::executor::DEFAULT_MAX_MEMORY as usize) as u64)
}

/// The text of a parameter file: a regular file of at most
/// [`wobble::file::MAX_INPUT_FILE`] bytes ([`wobble::file::read_small_text`], the reader
/// every face shares: a FIFO or `/dev/zero` is refused at once, never read).
pub fn read_params_file(path: &Path) -> Result<String> {
    Ok(wobble::file::read_small_text(
        path,
        wobble::file::MAX_INPUT_FILE,
    )?)
}

/// Write `DIR/run.json` (see [`wobble_report::output::write_run_json`]): the command, its
/// resolved parameters (as `wobble params --json`, when there is one parameter set) and
/// every option of `args`, defaults included.
pub fn write_run(
    dir: &Path,
    command: &str,
    r: Option<&Resolved>,
    args: &impl serde::Serialize,
) -> Result<PathBuf> {
    let params = r.map(|r| {
        wobble_report::output::params_json(&r.params, r.model, r.case.as_ref().map(|c| c.name))
    });
    wobble_report::output::write_run_json(dir, command, params, serde_json::to_value(args)?)
}

/// Open the output folder `dir` of a run: its files go into a locked temporary sibling
/// folder, swapped in whole by [`commit`] (see [`wobble_report::output::AtomicDir`]).
pub fn begin_out(dir: &Path) -> Result<AtomicDir> {
    AtomicDir::begin(dir)
}

/// Swap the finished folder in; returns `files` (written into the temporary folder) at
/// their final paths, as the user named the folder.
pub fn commit(out: AtomicDir, files: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let shown = out.finals(files);
    out.commit()?;
    Ok(shown)
}

/// The `--format` of grids and trajectories.
pub fn table_format(s: &str) -> Result<wobble_report::columnar::TableFormat> {
    wobble_report::columnar::TableFormat::parse(s)
}
