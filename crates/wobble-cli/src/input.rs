//! Parameter sources shared by every command: `--case`, `--params FILE.toml`, `--set K=V`,
//! `--model M`, applied in that order (each later source overrides the earlier).

use anyhow::{Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use wobble_report::output::AtomicDir;

/// Where the parameters come from.
#[derive(Debug, Clone, Args, serde::Serialize)]
pub struct ParamArgs {
    /// A built-in case: a table of the thesis (A.1–A.4, C.1–C.4, D.1–D.5, E.1–E.4, table-3.2).
    #[arg(long, value_name = "NAME")]
    pub case: Option<String>,
    /// A TOML file with parameters (keys h, m, g, l, kappa_deg, a, s_t, c_t, V, P, D, tau,
    /// tau_P, tau_D, spring; initial conditions under [initial]: rho, sigma, phi, X, Y, psi,
    /// beta). c_t is the truck damping [N m s] (default 0, the thesis); beta = β(0), only
    /// with c_t > 0; tau_P, tau_D are separate position and velocity reflex delays [s]
    /// (default: tau).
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

/// Validated parameters with the model, the case and the keys given: the library's one
/// resolver's result ([`wobble::resolve`]).
pub use wobble::resolve::Resolved;

/// A terms law in place of the parameters' PD law, `--term GAIN,SIGNAL,DELAY` repeated: the
/// library's one declaration (`wobble::controller::TERMS`) gives the flag, its shape and
/// its help.
#[derive(Debug, Clone, Args, serde::Serialize)]
pub struct TermArgs {
    #[arg(
        long = wobble::controller::TERMS.key,
        value_name = wobble::controller::TERMS.value_name,
        help = wobble::controller::TERMS.doc
    )]
    pub term: Vec<String>,
}

impl TermArgs {
    /// The terms law asked for: the `--term`s (they replace a parameter file's), else the
    /// file's terms (`file`); gains in N m per unit of the signal. Each term refused in one
    /// line naming it (`controller term K …`).
    pub fn terms(
        &self,
        file: Option<Vec<wobble::controller::Term>>,
    ) -> Result<Option<Vec<wobble::controller::Term>>> {
        if self.term.is_empty() {
            return Ok(file);
        }
        if self.term.len() > wobble::controller::MAX_TERMS {
            return Err(wobble::ParamError::OutOfRange {
                field: "controller".into(),
                value: self.term.len() as f64,
                allowed: format!("at most {} terms", wobble::controller::MAX_TERMS),
            }
            .into());
        }
        let terms = self
            .term
            .iter()
            .enumerate()
            .map(|(k, t)| wobble::controller::Term::parse(t, k))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Some(terms))
    }

    /// The terms law asked for ([`TermArgs::terms`]) at the resolved parameters `r`, for
    /// `analysis`: `None` without terms; refused in one line where the analysis, the model
    /// or the parameters do not take a user law (`wobble::capability::require_user_law`,
    /// `wobble::controller::user_law_params`). The gains as given (N m per unit of the
    /// signal) and the law (divided by s_t).
    pub fn law(
        &self,
        r: &Resolved,
        file: Option<Vec<wobble::controller::Term>>,
        analysis: wobble::capability::Analysis,
    ) -> Result<Option<(Vec<wobble::controller::Term>, wobble::controller::TermsLaw)>> {
        let Some(terms) = self.terms(file)? else {
            return Ok(None);
        };
        wobble::capability::require_user_law(analysis, r.model, &r.params)?;
        wobble::controller::user_law_params(&r.params)?;
        let law = wobble::controller::TermsLaw::from_torque_gains(&terms, r.params.s_t)?;
        Ok(Some((terms, law)))
    }
}

impl ParamArgs {
    /// Apply the sources in order and validate once.
    pub fn resolve(&self) -> Result<Resolved> {
        let (r, terms) = self.resolve_with_terms()?;
        if terms.is_some() {
            // the library's one refusal of a file's terms where no law is taken
            self.resolve_sources(wobble::resolve::resolve)?;
        }
        Ok(r)
    }

    /// [`ParamArgs::resolve`] and the parameter file's terms law, if it has one
    /// (`wobble::resolve::resolve_with_terms`), for the commands that take a user law.
    pub fn resolve_with_terms(&self) -> Result<(Resolved, Option<Vec<wobble::controller::Term>>)> {
        self.resolve_sources(wobble::resolve::resolve_with_terms)
    }

    /// The sources through the library resolver `how`, its refusals worded for the CLI.
    fn resolve_sources<T>(
        &self,
        how: impl Fn(&wobble::resolve::Sources<'_>) -> Result<T, wobble::resolve::ResolveError>,
    ) -> Result<T> {
        use wobble::resolve::{Given, Source, Sources};
        let text = match &self.params_file {
            Some(path) => Some(
                read_params_file(path)
                    .with_context(|| format!("cannot read parameter file {}", path.display()))?,
            ),
            None => None,
        };
        let mut overrides = Vec::with_capacity(self.set.len());
        for arg in &self.set {
            let Some((key, value)) = arg.split_once('=') else {
                return Err(wobble::ParamError::BadOverride { arg: arg.clone() }.into());
            };
            if key.trim().is_empty() || value.trim().is_empty() {
                return Err(wobble::ParamError::BadOverride { arg: arg.clone() }.into());
            }
            overrides.push((key, Given::Text(value)));
        }
        let sources = Sources {
            case: self.case.as_deref(),
            toml: text.as_deref(),
            overrides,
            model: self.model.as_deref(),
        };
        how(&sources).map_err(|e| match (e.source_kind, &self.params_file) {
            (Source::Toml, Some(path)) => {
                anyhow::Error::new(e.error).context(format!("{}", path.display()))
            }
            _ => e.error.into(),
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
