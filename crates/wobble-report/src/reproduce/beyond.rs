//! Beyond the thesis: the nonlinear speed wobble of the delayed skater — periodic orbits
//! born at the Hopf points, their stability, and (from the basin module) safe pushes.

use super::report::{fmt_num, Section};
use super::Ctx;
use crate::orbits::{orbit_at, write_outputs};
use crate::output::relative;
use anyhow::Result;
use wobble::cases;
use wobble::orbits::{continue_orbits, ContinuationOptions, ContinuationParameter, Criticality};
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
    let params = [
        (ContinuationParameter::P, 50.0, 66.0),
        (ContinuationParameter::V, 1.5, 2.6),
    ];
    // the brute-force check (E.4 simulated until it settles) and the two continuations are
    // independent, each a chain of steps: run side by side, not one after the other
    let (sim, continued) = wobble::executor::join(
        || {
            simulate(
                e4.model,
                &e4.params,
                &SimOptions::default().t_end(60.0).rtol(1e-10).atol(1e-12),
                HistoryKind::StraightLine,
            )
        },
        || {
            wobble::executor::map(params.len(), &|k| {
                let (param, from, to) = params[k];
                continue_orbits(&e4.params, param, from, to, &opts)
            })
        },
    );
    let sim = sim?;
    let sim_amp = match sim.outcome() {
        Outcome::LimitCycle { amplitude } => Some(amplitude),
        _ => None,
    };
    let mut out = Vec::new();
    for ((param, _, _), c) in params.into_iter().zip(continued) {
        let c = c?;
        let base = param.value(&e4.params);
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
        out.push(Section {
            id: format!("Beyond: orbits in {key}"),
            title: format!("the speed wobble of case E.4 as a branch of periodic orbits in {key}"),
            text,
            figures: relative(&files, ctx.dir, "png"),
            data: relative(&files, ctx.dir, "csv"),
            ..Default::default()
        });
    }
    Ok(out)
}

/// Safe-perturbation map over speed and reflex time, and the wobble amplitude of E.4
/// against V in forward and backward sweeps (brute-force simulation); the two are
/// independent, so they run side by side.
pub fn basins(ctx: &Ctx) -> Result<Vec<Section>> {
    let (push, amplitude) = wobble::executor::join(|| safe_push(ctx), || wobble_amplitude(ctx));
    Ok(vec![push?, amplitude?])
}

/// Safe-perturbation map over speed and reflex time (gains of case E.1).
fn safe_push(ctx: &Ctx) -> Result<Section> {
    use crate::basin;
    use wobble::basin::{basin_map, BasinOptions};
    use wobble::sweep::SweepAxis;
    let quiet = |_: usize, _: usize| {};
    // safe push over (V, τ), case E.1's gains
    let e1 = cases::get("E.1")?;
    let (nx, ny) = if ctx.quick { (16, 12) } else { (80, 64) };
    let mut spec = BasinOptions::new(
        e1.model,
        e1.params,
        SweepAxis::new("V", 0.5, 8.0, nx)?,
        SweepAxis::new("tau", 0.02, 0.34, ny)?,
    )?;
    spec.push.max_push = Some(6.0);
    let t0 = std::time::Instant::now();
    let map = basin_map(&spec, &quiet)?;
    let meta = basin::metadata(&map, Some(e1.name), t0.elapsed().as_secs_f64());
    let dir = ctx.sub("beyond/basin_v_tau")?;
    let files = basin::write_outputs_as(
        &map,
        &dir,
        "safe push σ(0) over speed and reflex time (gains of case E.1)",
        meta,
        super::DATA_FORMAT,
    )?;
    Ok(Section {
        id: "Beyond: safe push".into(),
        title: "the largest push σ(0) a rider survives for 20 s, over speed V and reflex time τ".into(),
        text: vec![format!(
            "{nx} × {ny} points, each a scan and bisection of simulations of the neutral DDE (3.4.3) to 20 s; grey where straight running is linearly unstable, the black line where the spectral abscissa of (3.4.8) vanishes. The safe push shrinks with τ; at a fixed τ it grows with V from the saddle-node edge and drops to zero at the Hopf edge — the speed wobble (docs/speed-wobble.md)."
        )],
        figures: relative(&files, ctx.dir, "png"),
        data: relative(&files, ctx.dir, super::DATA_FORMAT.ext()),
        ..Default::default()
    })
}

/// The wobble amplitude of E.4 against V, forward and backward.
fn wobble_amplitude(ctx: &Ctx) -> Result<Section> {
    use crate::amplitude;
    use wobble::amplitude::{amplitude_sweep, AmplitudeOptions};
    use wobble::sweep::SweepAxis;
    let quiet = |_: usize, _: usize| {};
    let e4 = cases::get("E.4")?;
    let n = if ctx.quick { 12 } else { 40 };
    let aspec = AmplitudeOptions::new(e4.model, e4.params, SweepAxis::new("V", 1.5, 3.0, n)?)?;
    let t0 = std::time::Instant::now();
    let sweep = amplitude_sweep(&aspec, &quiet)?;
    let meta = amplitude::metadata(&sweep, Some(e4.name), t0.elapsed().as_secs_f64());
    let dir = ctx.sub("beyond/amplitude_v")?;
    let files = amplitude::write_outputs(
        &sweep,
        &dir,
        "wobble amplitude of case E.4 against V (forward and backward)",
        meta,
    )?;
    Ok(Section {
        id: "Beyond: wobble amplitude".into(),
        title: "the steady oscillation of φ against V by simulation, forward and backward sweeps".into(),
        text: vec!["Each run continues from the previous run's final state (its last τ seconds as history), so hysteresis would show as a gap between the sweeps. The onset at the Hopf speed is soft (amplitude ∝ √distance, as the orbit continuation finds), the end is hard: a little beyond, the wobble becomes a fall.".into()],
        figures: relative(&files, ctx.dir, "png"),
        data: relative(&files, ctx.dir, "csv"),
        ..Default::default()
    })
}
