//! `wobble equilibria`: every equilibrium of the constant-speed model (2.2.9) or of the
//! totally self-balancing model (2.1.38) in φ ∈ [−π/2, π/2], with its type and eigenvalues,
//! and the domain of Table 2.2 / Fig 2.7 that the energy ratios (2.2.25) fall in.
//!
//! Table 2.2 is derived for the simplification θ_h = 4 of (2.2.24) and the sinh spring;
//! for any other θ_h or spring law the domain printed is the one of that simplification at
//! the same (ζ_g, ζ_V), and the structure at the actual θ_h (origin stability and number of
//! equilibria, counted directly) is printed beside it.

use crate::input::ParamArgs;
use anyhow::Result;
use wobble::fmt::{fixed, num};
use wobble::{Groups, ModelKind, SpringLaw};
use wobble_report::equilibria::{
    domain_info, rows, stability_name, structure_words, table_words, to_json,
};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The model whose equilibria are wanted (by `equilibria`, `bifurcation`, `portrait`:
/// `analysis`; `what`: the result and its verb, "the equilibria are"): `--model` if given
/// (a variant the analysis does not take is refused by [`wobble::capability::require`]),
/// else self-balancing for a self-balancing case, else constant-speed — and when that is
/// not the case's own model, a note on stderr says so instead of switching silently.
pub fn equilibrium_model(
    explicit: Option<&str>,
    resolved: ModelKind,
    case: Option<&wobble::cases::Case>,
    analysis: wobble::capability::Analysis,
    what: &str,
    p: &wobble::Params,
) -> Result<ModelKind> {
    let model = match explicit {
        Some(_) => {
            wobble::capability::require(analysis, resolved, p)?;
            resolved
        }
        None => {
            if resolved == ModelKind::SelfBalancing {
                ModelKind::SelfBalancing
            } else {
                ModelKind::ConstantSpeed
            }
        }
    };
    if let Some(c) = case {
        if explicit.is_none() && c.model != model {
            errln!(
                "note: case {} is a {} case; {what} of the {model} model at its parameters \
                 (P, D and τ do not enter)",
                c.name,
                c.model
            );
        }
    }
    Ok(model)
}

pub fn run(args: Args) -> Result<()> {
    let r = args.input.resolve()?;
    let model = equilibrium_model(
        args.input.model.as_deref(),
        r.model,
        r.case.as_ref(),
        wobble::capability::Analysis::Equilibria,
        "the equilibria are",
        &r.params,
    )?;
    let p = &r.params;
    let rows = rows(model, p)?;
    let dom = domain_info(p);
    let case = r.case.as_ref().map(|c| c.name);
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&to_json(model, p, &rows, &dom, case))?
        );
        return Ok(());
    }
    let g = Groups::new(p);
    match case {
        Some(c) => outln!("case {c}, {model} model"),
        None => outln!("{model} model"),
    }
    outln!(
        "θ_h = {}, a = {} m, V = {} m/s, s_t = {} N m, spring {}",
        fixed(g.theta_h, 6),
        num(p.a),
        num(p.V),
        num(p.s_t),
        p.spring.name()
    );
    outln!("equilibria in φ ∈ [−π/2, π/2] ({}):", rows.len());
    for e in &rows {
        let eig: Vec<String> = e
            .eigenvalues
            .iter()
            .map(|&(re, im)| {
                let signed = |x: f64| {
                    let s = fixed(x, 6);
                    if s.starts_with('-') {
                        s
                    } else {
                        format!("+{s}")
                    }
                };
                if im == 0.0 {
                    signed(re)
                } else {
                    format!("{}{}i", signed(re), signed(im))
                }
            })
            .collect();
        let mult = if e.multiplicity > 1 {
            format!(" (multiplicity {})", e.multiplicity)
        } else {
            String::new()
        };
        outln!(
            "  φ* = {:+.6} rad ({:+8.3}°)  {:<15} {:<22} λ = {}{mult}",
            e.phi,
            e.phi.to_degrees(),
            e.kind.name(),
            stability_name(e.stability),
            eig.join(", ")
        );
    }
    match &dom {
        Ok(d) => {
            outln!(
                "energy ratios (2.2.25): ζ_g = m g h/s_t = {}, ζ_V = m V²/s_t = {}",
                fixed(d.zeta_g, 6),
                fixed(d.zeta_v, 6)
            );
            if d.is_simplified_case() {
                outln!("Table 2.2: {}", table_words(d.table_domain));
            } else {
                outln!(
                    "Table 2.2 (for the θ_h = 4 simplification of (2.2.24), sinh spring): {}",
                    table_words(d.table_domain)
                );
                outln!(
                    "at the actual θ_h = {:.6}{}: {}",
                    d.theta_h,
                    if d.spring == SpringLaw::Linear {
                        ", linear spring"
                    } else {
                        ""
                    },
                    structure_words(&d.structure)
                );
            }
        }
        Err(why) => outln!("domain: none ({why})"),
    }
    Ok(())
}
