//! `wobble stability`: the verdict on straight-line motion, the rightmost characteristic
//! roots, the Hurwitz determinants and every critical value.

use crate::input::ParamArgs;
use anyhow::Result;
use serde_json::{json, Map, Value};
use wobble::linear::{self, Characteristic, Stability};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// The JSON document of a stability report.
pub fn to_json(s: &Stability, case: Option<&wobble::cases::Case>) -> Value {
    let roots: Vec<Value> = s
        .rightmost_roots
        .iter()
        .map(|z| json!({"re": num(z.re), "im": num(z.im)}))
        .collect();
    let mut critical = Map::new();
    let mut absent = Map::new();
    let mut distance = Map::new();
    for c in &s.critical {
        match &c.value {
            Ok(v) => {
                critical.insert(c.key.into(), num(*v));
            }
            Err(why) => {
                critical.insert(c.key.into(), Value::Null);
                absent.insert(c.key.into(), why.0.clone().into());
            }
        }
        if let Some((param, d)) = c.distance {
            distance.insert(
                c.key.into(),
                json!({"parameter": param, "difference": num(d)}),
            );
        }
    }
    let mut obj = Map::new();
    obj.insert("model".into(), s.model.name().into());
    obj.insert("verdict".into(), s.verdict.name().into());
    obj.insert("rightmost_roots".into(), roots.into());
    obj.insert(
        "unstable_root_count".into(),
        s.unstable_root_count.map_or(Value::Null, |n| n.into()),
    );
    obj.insert(
        "hurwitz_determinants".into(),
        s.hurwitz
            .as_ref()
            .map_or(Value::Null, |h| h.iter().map(|x| num(*x)).collect()),
    );
    obj.insert(
        "characteristic".into(),
        serde_json::to_value(&s.characteristic).unwrap_or(Value::Null),
    );
    if let Some(ch) = &s.chain {
        obj.insert(
            "neutral_chain".into(),
            json!({"ratio": num(ch.ratio), "asymptote": num(ch.asymptote),
                   "difference_operator_stable": ch.difference_operator_stable}),
        );
    }
    obj.insert("critical".into(), critical.into());
    obj.insert("critical_absent".into(), absent.into());
    obj.insert("distance_to_critical".into(), distance.into());
    if let Some(c) = case {
        let stated = c.stated.map(|x| x.label());
        let agree = c.stated.and_then(|st| linear::agrees(st, s.verdict));
        obj.insert(
            "thesis".into(),
            json!({"case": c.name, "stated": stated, "agree": agree, "note": c.note}),
        );
    }
    Value::Object(obj)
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
