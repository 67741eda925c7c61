//! `wobble hopf`: the Hopf normal form of the delayed skater — the first Lyapunov
//! coefficient ℓ₁ at each Hopf point (sub- or supercritical, the amplitude law), from the
//! centre-manifold reduction; with `--rows` a map of sub-/supercritical over a plane.

use crate::declared::Opts;
use crate::input::ParamArgs;
use anyhow::{bail, Result};
use serde_json::json;
use std::path::PathBuf;
use wobble::fmt::{fixed, num};
use wobble::orbits::{
    check_criticality_rows, criticality_map, skater_normal_form_here, skater_normal_forms,
    HopfNormalForm, HopfOptions,
};
use wobble_report::hopf::{normal_form_json, write_map, write_points};
use wobble_report::orbits::criticality_name;

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// The parameter whose crossing is the Hopf point: P [N m], D [N m s] or V [m/s].
    #[arg(long = "param", value_name = "P|D|V")]
    pub param: String,
    /// One end of a range searched for Hopf points. Without --from/--to the given
    /// parameters must be a Hopf point themselves (undamped only: with c_t > 0 give a range).
    #[arg(long, allow_hyphen_values = true, requires = "to")]
    pub from: Option<f64>,
    /// The other end of the range.
    #[arg(long, allow_hyphen_values = true, requires = "from")]
    pub to: Option<f64>,
    /// The scan's and the map's options, declared once in the library
    /// (`wobble::orbits::HopfOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub opts: Opts<HopfOptions>,
    /// Map: the row parameter (any settable key, e.g. tau over --param V, D over --param P);
    /// needs --from/--to, --row-from/--row-to and --out.
    #[arg(long, value_name = "KEY", requires_all = ["row_from", "row_to", "from"])]
    pub rows_of: Option<String>,
    /// Map: first row value.
    #[arg(long, allow_hyphen_values = true, requires = "rows_of")]
    pub row_from: Option<f64>,
    /// Map: last row value.
    #[arg(long, allow_hyphen_values = true, requires = "rows_of")]
    pub row_to: Option<f64>,
    /// Write hopf.csv (or, with --rows-of, criticality.csv and criticality.svg/.png) here.
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

fn print_point(h: &HopfNormalForm) -> Result<()> {
    let k = h.param.key();
    outln!(
        "Hopf point at {k} = {} {} (ω = {:.6} rad/s, 2π/ω = {:.6} s, dRe λ/d{k} = {:+.4e}, d̃ = {:.4})",
        fixed(h.value, 6),
        h.param.unit(),
        h.omega,
        h.period,
        h.crossing_speed,
        h.d_tilde
    );
    outln!(
        "  first Lyapunov coefficient ℓ₁ = {:+.6e} (c₁ = {:+.6e} {:+.6e}i, φ normalised to q = 1): {}",
        h.lyapunov_coefficient,
        h.c1.0,
        h.c1.1,
        criticality_name(h.criticality)
    );
    let side = if h.kappa > 0.0 { "above" } else { "below" };
    outln!(
        "  amplitude law: max|φ| ≈ √(({k} − {})/({:+.6e})) rad, orbits {side} the Hopf value, {}",
        num(h.value),
        h.kappa,
        match h.criticality {
            wobble::orbits::Criticality::Supercritical =>
                "stable, where the straight run is unstable (soft loss of stability)",
            wobble::orbits::Criticality::Subcritical =>
                "unstable, where the straight run is stable (hard loss of stability)",
            _ => "undetermined",
        }
    );
    Ok(())
}

pub fn run(args: Args) -> Result<()> {
    let r = args.input.resolve()?;
    wobble::capability::require(wobble::capability::Analysis::Hopf, r.model, &r.params)?;
    let param = wobble::orbits::orbit_parameter(&args.param)?;
    let opts = args.opts.resolve()?;
    if let Some(row_key) = &args.rows_of {
        let (Some(from), Some(to), Some(rf), Some(rt)) =
            (args.from, args.to, args.row_from, args.row_to)
        else {
            bail!("--rows-of needs --from, --to, --row-from and --row-to");
        };
        let Some(out_dir) = args.out.as_deref() else {
            bail!("--rows-of writes a map: give --out DIR");
        };
        check_criticality_rows(&r.params, param, row_key, rf, rt, opts.rows)?;
        let out = crate::input::begin_out(out_dir)?;
        let m = criticality_map(
            &r.params, param, from, to, row_key, rf, rt, opts.rows, opts.scan,
        )?;
        let given = (
            param.value(&r.params),
            r.params.get(row_key).unwrap_or(f64::NAN),
        );
        let title = format!(
            "Sub-/supercritical Hopf points of the delayed PD skater over ({}, {row_key})",
            param.key()
        );
        let files = write_map(&m, given, out.path(), &title)?;
        crate::input::write_run(out.path(), "hopf", Some(&r), &args)?;
        let written = crate::input::commit(out, &files)?;
        let n_sup = m
            .points()
            .filter(|p| p.2.criticality == wobble::orbits::Criticality::Supercritical)
            .count();
        let n_sub = m
            .points()
            .filter(|p| p.2.criticality == wobble::orbits::Criticality::Subcritical)
            .count();
        let failed = m.rows.iter().filter(|r| r.error.is_some()).count();
        if args.json {
            let v = json!({
                "parameter": param.key(),
                "rows_of": row_key,
                "supercritical_points": n_sup,
                "subcritical_points": n_sub,
                "rows_failed": m.rows.iter().filter_map(|r| r.error.as_ref().map(|e| json!({"row": r.row, "error": e}))).collect::<Vec<_>>(),
                "files": written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            });
            outln!("{}", serde_json::to_string_pretty(&v)?);
        } else {
            outln!("{title}");
            outln!(
                "{} rows: {n_sup} supercritical and {n_sub} subcritical Hopf points{}",
                m.rows.len(),
                if failed > 0 {
                    format!(", {failed} rows could not be scanned (see criticality.csv gaps)")
                } else {
                    String::new()
                }
            );
            for f in &written {
                outln!("wrote {}", f.display());
            }
        }
        return Ok(());
    }
    let points = match (args.from, args.to) {
        (Some(from), Some(to)) => skater_normal_forms(&r.params, param, from, to, opts.scan)?,
        _ => vec![skater_normal_form_here(&r.params, param)?],
    };
    let written = match args.out.as_deref() {
        Some(d) => {
            let out = crate::input::begin_out(d)?;
            let files = write_points(&points, out.path())?;
            crate::input::write_run(out.path(), "hopf", Some(&r), &args)?;
            crate::input::commit(out, &files)?
        }
        None => Vec::new(),
    };
    if args.json {
        let v = json!({
            "parameter": param.key(),
            "hopf_points": points.iter().map(normal_form_json).collect::<Vec<_>>(),
            "files": written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    for h in &points {
        print_point(h)?;
    }
    for f in &written {
        outln!("wrote {}", f.display());
    }
    Ok(())
}
