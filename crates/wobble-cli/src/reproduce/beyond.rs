//! Beyond the thesis: the nonlinear speed wobble of the delayed skater — periodic orbits
//! born at the Hopf points, their stability, and (from the basin module) safe pushes.

use super::report::{fmt_num, Section};
use super::Ctx;
use crate::commands::orbits::{orbit_at, write_outputs};
use anyhow::Result;
use wobble::cases;
use wobble::orbits::{continue_orbits, ContinuationOptions, ContinuationParam, Criticality};
use wobble::simulate::{simulate, HistoryKind, Outcome, SimOptions};

fn criticality(c: Criticality) -> &'static str {
    match c {
        Criticality::Supercritical => "supercritical",
        Criticality::Subcritical => "subcritical",
        Criticality::Undetermined => "undetermined",
    }
}

/// E.4's limit cycle continued in P and in V from the Hopf points.
pub fn orbits(ctx: &Ctx) -> Result<Vec<Section>> {
    let e4 = cases::get("E.4")?;
    let opts = ContinuationOptions::default();
    // the brute-force check: E.4 simulated until it settles
    let sim = simulate(
        e4.model,
        &e4.params,
        &SimOptions {
            t_end: 60.0,
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        },
        HistoryKind::StraightLine,
    )?;
    let sim_amp = match sim.outcome() {
        Outcome::LimitCycle { amplitude } => Some(amplitude),
        _ => None,
    };
    let mut out = Vec::new();
    for (param, from, to) in [
        (ContinuationParam::P, 50.0, 66.0),
        (ContinuationParam::V, 1.5, 2.6),
    ] {
        let c = continue_orbits(&e4.params, param, from, to, &opts)?;
        let base = param.get(&e4.params);
        let at = orbit_at(&c, &e4.params, base, &opts.orbit);
        let key = param.key();
        let dir = ctx.sub(&format!("beyond/orbits_{key}"))?;
        let title = format!("Case E.4: periodic orbits continued in {key}");
        let files = write_outputs(&c, param, base, at.as_ref(), &dir, &title)?;
        let mut text = Vec::new();
        for b in &c.branches {
            let stable = b
                .points
                .iter()
                .filter(|p| p.floquet.as_ref().is_some_and(|f| f.stable))
                .count();
            let amax = b
                .points
                .iter()
                .map(|p| p.orbit.amplitude)
                .fold(0.0, f64::max);
            text.push(format!(
                "Hopf point at {key} = {} (ω = {} rad/s, period 2π/ω = {} s): {} — {} orbits, {stable} of them stable, amplitude up to {} rad; the branch ends because {}.",
                fmt_num(b.hopf.value),
                fmt_num(b.hopf.omega),
                fmt_num(b.hopf.period),
                criticality(b.verdict.criticality),
                b.points.len(),
                fmt_num(amax),
                b.stop
            ));
        }
        if let Some((o, _)) = &at {
            text.push(format!(
                "At the case's own {key} = {}: the periodic orbit has amplitude {} rad and period {} s (collocation residual {:.1e}){}.",
                fmt_num(base),
                fmt_num(o.amplitude),
                fmt_num(o.period),
                o.residual,
                match sim_amp {
                    Some(a) => format!("; the brute-force simulation of case E.4 settles on amplitude {} rad", fmt_num(a)),
                    None => String::new(),
                }
            ));
        }
        let rel = |p: &std::path::Path| {
            p.strip_prefix(ctx.dir)
                .map(|r| r.display().to_string())
                .unwrap_or_default()
        };
        out.push(Section {
            id: format!("Beyond: orbits in {key}"),
            title: format!("the speed wobble of case E.4 as a branch of periodic orbits in {key}"),
            text,
            figures: files
                .iter()
                .filter(|p| p.extension().is_some_and(|e| e == "png"))
                .map(|p| rel(p))
                .collect(),
            data: files
                .iter()
                .filter(|p| p.extension().is_some_and(|e| e == "csv"))
                .map(|p| rel(p))
                .collect(),
            ..Default::default()
        });
    }
    Ok(out)
}
