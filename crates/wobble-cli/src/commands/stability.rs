//! `wobble stability`: the verdict on straight-line motion, the rightmost characteristic
//! roots, the Hurwitz determinants and every critical value.

use crate::input::{ParamArgs, TermArgs};
use anyhow::Result;
use wobble::fmt::{fixed, num};
use wobble::linear::{self, Characteristic};
use wobble_report::stability::to_json_compared;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// A terms law in place of the parameters' PD law (`wobble::controller::TERMS`).
    #[command(flatten)]
    pub law: TermArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// A signed coefficient for a printed equation: `+12.652229`, `-1.2e10`.
fn signed(x: f64) -> String {
    signed_to(x, 6)
}

/// [`signed`] with `decimals` decimals.
fn signed_to(x: f64, decimals: usize) -> String {
    let s = fixed(x, decimals);
    if s.starts_with('-') {
        s
    } else {
        format!("+{s}")
    }
}

pub fn run(args: Args) -> Result<()> {
    let (r, file_terms) = args.input.resolve_with_terms()?;
    let law = args
        .law
        .law(&r, file_terms, wobble::capability::Analysis::Stability)?;
    let (s, mismatch) = match law {
        // the thesis's verdict of a case is compared only with the case's own model and
        // parameters (initial conditions do not enter the linear analysis)
        None => (
            linear::stability(r.model, &r.params)?,
            r.case_mismatch(false),
        ),
        Some((t, _)) => (
            linear::law::stability_of_terms(&r.params, &t)?,
            r.case
                .as_ref()
                .map(|_| "a user control law, not the case's".to_string()),
        ),
    };
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&to_json_compared(
                &s,
                r.case.as_ref(),
                mismatch.as_deref()
            ))?
        );
        return Ok(());
    }
    match &r.case {
        Some(c) => outln!("case {} — {} ({})", c.name, c.caption, r.model),
        None => outln!("model {}", r.model),
    }
    outln!("verdict: {}", s.verdict.name());
    for n in &s.notes {
        outln!("note:    {n}");
    }
    if let Some(c) = &r.case {
        if let Some(st) = c.stated {
            match &mismatch {
                Some(why) => outln!("thesis:  {} (not compared: {why})", st.label()),
                None => {
                    let mark = match linear::agrees(st, s.verdict) {
                        Some(true) => "agrees",
                        Some(false) => "DISAGREES",
                        None => "no linear claim",
                    };
                    outln!("thesis:  {} ({mark})", st.label());
                }
            }
        }
        if let Some(n) = c.note {
            outln!("note:    {n}");
        }
    }
    match s.unstable_root_count {
        Some(n) => outln!("roots with Re λ > 0: {n}"),
        None => outln!("roots with Re λ > 0: undefined (a root lies on the imaginary axis)"),
    }
    match &s.characteristic {
        Characteristic::Polynomial { coefficients } => {
            let terms: Vec<String> = coefficients
                .iter()
                .enumerate()
                .rev()
                .map(|(k, c)| format!("{} λ^{k}", signed(*c)))
                .collect();
            outln!("characteristic polynomial: {}", terms.join(" "));
        }
        Characteristic::QuasiPolynomial { c, b, k, g, tau } => {
            outln!(
                "characteristic function (3.4.8): (1 {} e^(−λτ)) λ² {} e^(−λτ) λ {} e^(−λτ) {}, τ = {} s",
                signed(*c),
                signed(*b),
                signed(*k),
                signed(-g),
                num(*tau)
            );
        }
        Characteristic::Retarded { p, q, tau } => {
            let poly = |c: &[f64]| {
                c.iter()
                    .enumerate()
                    .rev()
                    .map(|(k, c)| format!("{} λ^{k}", signed(*c)))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            outln!(
                "characteristic function (damped trucks, retarded): {} + ({}) e^(−λτ), τ = {} s",
                poly(p),
                poly(q),
                num(*tau)
            );
        }
        Characteristic::TwoDelays {
            g,
            s,
            a,
            p,
            d,
            tau_p,
            tau_d,
        } => {
            outln!(
                "characteristic function (separate delays): λ² {} + ({} {} λ) e^(−λτ_P) + ({} λ {} λ²) e^(−λτ_D), τ_P = {} s, τ_D = {} s",
                signed(-g),
                fixed(s * p, 6),
                signed(a * p),
                fixed(s * d, 6),
                signed(a * d),
                num(*tau_p),
                num(*tau_d)
            );
        }
        Characteristic::Distributed {
            g,
            s,
            a,
            p,
            d,
            kernel,
            tau,
            order,
            width,
        } => {
            let k = match (order, width) {
                (Some(n), _) => format!("(1 + λτ/{n})^(−{n})"),
                (_, Some(w)) => format!("e^(−λτ) sinh(λw/2)/(λw/2), w = {} s", num(*w)),
                _ => kernel.to_string(),
            };
            outln!(
                "characteristic function ({kernel} kernel, retarded): λ² {} + ({} {} λ)({} {} λ) K(λ), K = {k}, τ = {} s",
                signed(-g),
                fixed(*s, 6),
                signed(*a),
                fixed(*p, 6),
                signed(*d),
                num(*tau)
            );
        }
        other => outln!("characteristic equation: {other:?}"),
    }
    if matches!(s.characteristic, Characteristic::Retarded { .. }) {
        outln!("neutral chain: none (damped trucks: the equation is retarded)");
    } else if matches!(s.characteristic, Characteristic::Distributed { .. }) {
        outln!("neutral chain: none (a distributed delay: the equation is retarded)");
    } else if let Some(ch) = &s.chain {
        let tau = s.characteristic.tau();
        let asymptote = match linear::chain_asymptote_absent(ch, tau) {
            Some(why) => format!("asymptote ln|d̃|/τ: {why}"),
            None => format!("asymptote ln|d̃|/τ = {} 1/s", fixed(ch.asymptote, 6)),
        };
        outln!(
            "neutral chain: |d̃| = {}, {asymptote}{}",
            fixed(ch.ratio, 6),
            if ch.difference_operator_stable {
                ""
            } else {
                "  (difference operator UNSTABLE)"
            }
        );
    }
    outln!("rightmost roots:");
    for z in &s.rightmost_roots {
        outln!("  {:>14} {:>14} i", fixed(z.re, 8), signed_to(z.im, 8));
    }
    if let Some(h) = &s.hurwitz {
        let hs: Vec<String> = h
            .iter()
            .enumerate()
            .map(|(i, x)| format!("H{} = {}", i + 1, fixed(*x, 6)))
            .collect();
        outln!("Hurwitz determinants: {}", hs.join(", "));
    }
    outln!("critical values:");
    for c in &s.critical {
        let dist = c
            .distance
            .map(|(p, d)| format!("   ({p} − this = {})", signed(d)))
            .unwrap_or_default();
        match &c.value {
            Ok(v) => outln!(
                "  {:<16} = {:>14}  {}{dist}",
                c.key,
                fixed(*v, 6),
                c.meaning
            ),
            Err(why) => outln!("  {:<16}   absent: {why}", c.key),
        }
    }
    if !s.delay_margins.is_empty() {
        outln!("delay margin along each reflex delay (crossing curves; counts at τ ± ε):");
    }
    for m in &s.delay_margins {
        let held = format!("{} = {} s held", m.held, num(m.held_value));
        match (&m.margin, &m.crossing) {
            (Ok(v), Some(c)) => {
                let count = |n: Option<usize>| n.map_or("undefined".to_string(), |n| n.to_string());
                outln!(
                    "  {:<6} + {} s ({held}): a root reaches iω, ω = {} rad/s, at {} = {} s, {} (Re dλ/d{} = {}); unstable roots {} → {} (ε = {} s)",
                    m.delay,
                    fixed(*v, 6),
                    fixed(c.omega, 6),
                    m.delay,
                    fixed(c.tau, 6),
                    if c.re_dlambda > 0.0 { "destabilising" } else { "stabilising" },
                    m.delay,
                    num(c.re_dlambda),
                    count(c.count_before),
                    count(c.count_after),
                    num(c.step)
                );
            }
            (Err(why), _) => outln!("  {:<6}   absent ({held}): {why}", m.delay),
            (Ok(v), None) => outln!("  {:<6} + {} s ({held})", m.delay, fixed(*v, 6)),
        }
    }
    Ok(())
}
