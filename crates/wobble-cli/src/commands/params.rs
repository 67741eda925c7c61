//! `wobble params`: the resolved parameters and every dimensionless group.

use crate::input::ParamArgs;
use anyhow::Result;
use wobble::params::PARAMETERS;
use wobble::Groups;
use wobble_report::output::params_json;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub input: ParamArgs,
    /// Print one flat JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let r = args.input.resolve()?;
    let p = &r.params;
    let groups = Groups::new(p);
    if args.json {
        let obj = params_json(p, r.model, r.case.as_ref().map(|c| c.name));
        outln!("{}", serde_json::to_string_pretty(&obj)?);
        return Ok(());
    }
    if let Some(c) = &r.case {
        outln!("case {}: {} ({})", c.name, c.caption, c.model);
    }
    outln!(
        "model: {}   spring law: {}   delay kernel: {}   saturation: {}",
        r.model,
        p.spring.name(),
        p.kernel.name(),
        p.saturation.name()
    );
    // the key column as wide as the longest key (`kernel_order`)
    let w = PARAMETERS
        .iter()
        .map(|i| i.key.trim_start_matches("initial.").chars().count())
        .max()
        .unwrap_or(10);
    outln!("\nparameters");
    for info in PARAMETERS.iter().filter(|i| !i.key.starts_with("initial.")) {
        let (k, u, what) = (info.key, info.unit, info.description);
        outln!("  {k:<w$} = {:>12} {u:<6} {what}", fmt(p.get(k)));
    }
    outln!("\ninitial conditions");
    for info in &PARAMETERS {
        if let Some(k) = info.key.strip_prefix("initial.") {
            let value = match (k, p.get(k)) {
                // β(0) not given: the damped board starts in balance (c_t > 0 only)
                ("beta", None) => "in balance".to_string(),
                (_, v) => fmt(v),
            };
            outln!("  {k:<w$} = {value:>12} {}", info.unit);
        }
    }
    outln!("\ndimensionless groups");
    let eq = [
        ("theta_h", "(2.1.35)", "1"),
        ("theta_a", "(2.1.35)", "1"),
        ("alpha_g", "(2.1.35)", "1/s"),
        ("alpha_st", "(2.1.35)", "1/s"),
        ("alpha_V", "(2.1.39)", "1/s"),
        ("zeta_g", "(2.2.25)", "1"),
        ("zeta_V", "(2.2.25)", "1"),
        ("p", "(3.3.3)", "1"),
        ("d", "(3.3.3)", "s"),
        ("p_tilde", "(3.4.14)", "1"),
        ("d_tilde", "(3.4.14)", "1"),
        ("r", "(3.4.14)", "1"),
        ("tau_tilde", "(3.4.14)", "1"),
    ];
    for ((k, v), (_, e, u)) in groups.entries().into_iter().zip(eq) {
        outln!("  {k:<w$} = {:>12} {u:<4} {e}", fmt(v));
    }
    Ok(())
}

fn fmt(v: Option<f64>) -> String {
    match v {
        Some(x) => wobble::fmt::fixed(x, 6),
        None => "undefined".into(),
    }
}
