//! `wobble stability`: the verdict on straight-line motion, the rightmost characteristic
//! roots, the Hurwitz determinants and every critical value.

use crate::input::ParamArgs;
use anyhow::Result;
use wobble::linear::{self, Characteristic};
use wobble_report::stability::to_json;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let r = args.input.resolve()?;
    let s = linear::stability(r.model, &r.params)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&to_json(&s, r.case.as_ref()))?
        );
        return Ok(());
    }
    match &r.case {
        Some(c) => println!("case {} — {} ({})", c.name, c.caption, r.model),
        None => println!("model {}", r.model),
    }
    println!("verdict: {}", s.verdict.name());
    if let Some(c) = &r.case {
        if let Some(st) = c.stated {
            let agree = linear::agrees(st, s.verdict);
            let mark = match agree {
                Some(true) => "agrees",
                Some(false) => "DISAGREES",
                None => "no linear claim",
            };
            println!("thesis:  {} ({mark})", st.label());
        }
        if let Some(n) = c.note {
            println!("note:    {n}");
        }
    }
    match s.unstable_root_count {
        Some(n) => println!("roots with Re λ > 0: {n}"),
        None => println!("roots with Re λ > 0: undefined (a root lies on the imaginary axis)"),
    }
    match &s.characteristic {
        Characteristic::Polynomial { coefficients } => {
            let terms: Vec<String> = coefficients
                .iter()
                .enumerate()
                .rev()
                .map(|(k, c)| format!("{c:+.6} λ^{k}"))
                .collect();
            println!("characteristic polynomial: {}", terms.join(" "));
        }
        Characteristic::QuasiPolynomial { c, b, k, g, tau } => {
            println!(
                "characteristic function (3.4.8): (1 {c:+.6} e^(−λτ)) λ² {b:+.6} e^(−λτ) λ {k:+.6} e^(−λτ) {:+.6}, τ = {tau} s",
                -g
            );
        }
    }
    if let Some(ch) = &s.chain {
        println!(
            "neutral chain: |d̃| = {:.6}, asymptote ln|d̃|/τ = {:.6} 1/s{}",
            ch.ratio,
            ch.asymptote,
            if ch.difference_operator_stable {
                ""
            } else {
                "  (difference operator UNSTABLE)"
            }
        );
    }
    println!("rightmost roots:");
    for z in &s.rightmost_roots {
        println!("  {:>14.8} {:+14.8} i", z.re, z.im);
    }
    if let Some(h) = &s.hurwitz {
        let hs: Vec<String> = h
            .iter()
            .enumerate()
            .map(|(i, x)| format!("H{} = {x:.6}", i + 1))
            .collect();
        println!("Hurwitz determinants: {}", hs.join(", "));
    }
    println!("critical values:");
    for c in &s.critical {
        let dist = c
            .distance
            .map(|(p, d)| format!("   ({p} − this = {d:+.6})"))
            .unwrap_or_default();
        match &c.value {
            Ok(v) => println!("  {:<16} = {v:>14.6}  {}{dist}", c.key, c.meaning),
            Err(why) => println!("  {:<16}   absent: {why}", c.key),
        }
    }
    Ok(())
}
