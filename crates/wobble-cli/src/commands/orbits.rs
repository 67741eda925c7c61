//! `wobble orbits`: periodic orbits of the delayed skater continued in P, D or V from the
//! Hopf points in a range — the branch as CSV, a bifurcation diagram and orbit profiles.

use crate::declared::Opts;
use crate::input::ParamArgs;
use anyhow::Result;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use wobble::fmt::{fixed, num};
use wobble::orbits::{continue_orbits, ContinuationOptions};
use wobble_report::orbits::{branch_json, criticality_name, orbit_at, write_outputs};

#[derive(Debug, clap::Args, serde::Serialize)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// The parameter to continue in: P [N m], D [N m s] or V [m/s].
    #[arg(long = "continue", value_name = "P|D|V")]
    pub param: String,
    /// One end of the range (searched for Hopf points; branches stay inside).
    #[arg(long, allow_hyphen_values = true)]
    pub from: f64,
    /// The other end of the range.
    #[arg(long, allow_hyphen_values = true)]
    pub to: f64,
    /// The continuation's options, declared once in the library
    /// (`wobble::orbits::ContinuationOptions`).
    #[command(flatten)]
    #[serde(flatten)]
    pub opts: Opts<ContinuationOptions>,
    /// Refuse matrices needing more memory than this (e.g. 4G, 512M; default: half the
    /// available memory, at most 2G).
    #[arg(long, value_name = "SIZE", value_parser = crate::input::parse_size)]
    pub max_memory: Option<u64>,
    /// Write branch.csv, hopf.csv, profiles.csv and the figures (SVG and PNG) here.
    #[arg(long, value_name = "DIR")]
    #[serde(serialize_with = "crate::input::opt_path_text")]
    pub out: Option<PathBuf>,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let r = args.input.resolve()?;
    wobble::capability::require(wobble::capability::Analysis::Orbits, r.model, &r.params)?;
    let param = wobble::orbits::orbit_parameter(&args.param)?;
    let mut opts = args.opts.resolve()?;
    opts.max_memory = crate::input::max_memory(args.max_memory);
    // every setting checked before the output folder is opened and any work starts
    opts.validate()?;
    let out = args
        .out
        .as_deref()
        .map(crate::input::begin_out)
        .transpose()?;
    let t0 = Instant::now();
    let c = continue_orbits(&r.params, param, args.from, args.to, &opts)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let base_value = param.value(&r.params);
    let who = match &r.case {
        Some(c) => format!("Case {}", c.name),
        None => "Delayed PD skater".to_string(),
    };
    let title = format!("{who}: periodic orbits continued in {}", param.key());
    // the orbit at the given parameter value itself, when a branch passes it
    let at_base = orbit_at(&c, &r.params, base_value, &opts.orbit);
    let written = match out {
        Some(out) => {
            let files = write_outputs(&c, param, base_value, at_base.as_ref(), out.path(), &title)?;
            crate::input::write_run(out.path(), "orbits", Some(&r), &args)?;
            crate::input::commit(out, &files)?
        }
        None => Vec::new(),
    };
    let n_orbits: usize = c.branches.iter().map(|b| b.points.len()).sum();
    if args.json {
        let v = json!({
            "parameter": param.key(),
            "from": args.from,
            "to": args.to,
            "hopf_points": c.scan.points,
            "neutral_unstable_ranges": c.scan.neutral_unstable,
            "branches": c.branches.iter().map(branch_json).collect::<Vec<_>>(),
            "orbits": n_orbits,
            "orbit_at_given_value": at_base.as_ref().map(|(o, f)| json!({
                "value": base_value,
                "amplitude": o.amplitude,
                "period": o.period,
                "residual": o.residual,
                "floquet": f,
            })),
            "seconds": elapsed,
            "files": written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    outln!("{title}");
    for (a, b) in &c.scan.neutral_unstable {
        outln!(
            "warning: |d̃| ≥ 1 for {} in [{}, {}]: the neutral difference operator is \
             unstable there; skipped",
            param.key(),
            fixed(*a, 6),
            fixed(*b, 6)
        );
    }
    for (i, b) in c.branches.iter().enumerate() {
        outln!(
            "branch {i}: Hopf point at {} = {} {} (ω = {:.6} rad/s, 2π/ω = {:.6} s, \
             dRe λ/d{} = {:+.4e}): {}",
            param.key(),
            fixed(b.hopf.value, 6),
            param.unit(),
            b.hopf.omega,
            b.hopf.period,
            param.key(),
            b.hopf.crossing_speed,
            criticality_name(b.verdict.criticality),
        );
        if let (Some(f), Some(l)) = (b.points.first(), b.points.last()) {
            outln!(
                "  {} orbits, {} from {} to {}, amplitude up to {:.6} rad, period {:.4}–{:.4} s, \
                 {} stable",
                b.points.len(),
                param.key(),
                fixed(f.value, 6),
                fixed(l.value, 6),
                b.points.iter().map(|p| p.amplitude()).fold(0.0, f64::max),
                f.period(),
                l.period(),
                b.points.iter().filter(|p| p.stable() == Some(true)).count()
            );
        }
        for e in &b.events {
            outln!(
                "  at {} ≈ {:.5} (amplitude {:.4} rad): {}; the orbits {} beyond",
                param.key(),
                e.value,
                e.amplitude,
                e.kind.label(),
                if e.becomes_stable {
                    "gain stability"
                } else {
                    "lose stability"
                }
            );
        }
        outln!("  stop: {}", b.stop);
    }
    if let Some((o, f)) = &at_base {
        out!(
            "orbit at the given {} = {}: amplitude {:.6} rad, period {:.6} s",
            param.key(),
            num(base_value),
            o.amplitude,
            o.period
        );
        match f {
            Some(f) => outln!(
                ", {} (largest non-trivial |μ| = {:.4}, trivial μ off 1 by {:.1e})",
                if f.stable { "stable" } else { "unstable" },
                f.max_nontrivial,
                f.trivial_error
            ),
            None => outln!(),
        }
    }
    outln!("{n_orbits} orbits in {elapsed:.2} s");
    for f in &written {
        outln!("wrote {}", f.display());
    }
    Ok(())
}
