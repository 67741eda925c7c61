//! Tables and figures A.1–E.4: every case simulated, with the stated outcome beside our
//! linear verdict and our simulated outcome.

use super::report::{fmt_num, fmt_param, fmt_sig, Comparison, Section, Table};
use super::{Ctx, DATA_FORMAT};
use crate::simulation::write_outputs_as;
use anyhow::Result;
use wobble::cases::{self, Case};
use wobble::linear::{self, local_stability};
use wobble::simulate::{simulate, HistoryKind, SimOptions};
use wobble::ModelKind;
use wobble_ode::SolutionConcept;

fn t_end(c: &Case) -> f64 {
    if c.model == ModelKind::DelayedPd {
        40.0
    } else {
        20.0
    }
}

fn param_table(c: &Case) -> Table {
    let p = &c.params;
    let mut header: Vec<String> = Vec::new();
    let mut row: Vec<String> = Vec::new();
    let mut push = |h: &str, v: f64| {
        header.push(h.into());
        row.push(fmt_param(v));
    };
    if matches!(c.model, ModelKind::Pd | ModelKind::DelayedPd) {
        push("P [N m]", p.P);
        push("D [N m s]", p.D);
    }
    if c.model == ModelKind::DelayedPd {
        push("τ [s]", p.tau);
    }
    push("s_t [N m]", p.s_t);
    push("a [m]", p.a);
    if c.model == ModelKind::SelfBalancing {
        push("ρ(0) [m/s]", p.rho0());
    } else {
        push("V [m/s]", p.V);
    }
    push("σ(0) [rad/s]", p.initial.sigma);
    push("φ(0) [rad]", p.initial.phi);
    push("ψ(0) [rad]", p.initial.psi);
    Table::text(header, vec![row])
}

fn case_section(ctx: &Ctx, c: &Case) -> Result<Section> {
    let dir = ctx.sub(&format!("cases/{}", c.name))?;
    let opts = SimOptions::default()
        .t_end(t_end(c))
        .rtol(1e-10)
        .atol(1e-12);
    let sim = simulate(c.model, &c.params, &opts, HistoryKind::StraightLine)?;
    let samples = if ctx.quick { 801 } else { 4001 };
    let title = format!("Case {}: {}", c.name, c.caption);
    write_outputs_as(&sim, samples, &dir, &title, DATA_FORMAT)?;
    let lin = local_stability(c.model, &c.params)?;
    let outcome = sim.outcome();
    let mut cmps = Vec::new();
    let stated = c.stated.map(|s| s.label()).unwrap_or("—");
    if let Some(st) = c.stated {
        if let Some(agree) = linear::agrees(st, lin.verdict) {
            let mut cmp = Comparison::words(
                &format!("{}_linear_verdict", c.name),
                "linear verdict (roots of the characteristic equation)",
                lin.verdict.name(),
                stated,
                agree,
            );
            if !agree {
                if let Some(n) = c.note {
                    cmp = cmp.because(n);
                }
            }
            cmps.push(cmp);
        }
        if let Some(agree) = outcome.matches(st) {
            let mut cmp = Comparison::words(
                &format!("{}_simulated_outcome", c.name),
                &format!(
                    "simulated outcome to t = {} s",
                    fmt_sig(sim.t_final().min(t_end(c)), 4)
                ),
                &outcome.label(),
                stated,
                agree,
            );
            if !agree {
                if let Some(n) = c.note {
                    cmp = cmp.because(n);
                }
            }
            cmps.push(cmp);
        }
        // The delayed skater after a push: the physical run above is Hale's solution; where
        // the thesis's (NDSolve's) pointwise solution ends differently, compare that too,
        // so the report shows both what the figure shows and why it differs (issue 19).
        if sim.solution_concept() == Some(SolutionConcept::Hale) {
            let pw = simulate(
                c.model,
                &c.params,
                &opts.clone().solution(SolutionConcept::Pointwise),
                HistoryKind::StraightLine,
            )?;
            let pw_outcome = pw.outcome();
            if pw_outcome.label() != outcome.label() {
                if let Some(agree) = pw_outcome.matches(st) {
                    cmps.push(Comparison::words(
                        &format!("{}_simulated_outcome_pointwise", c.name),
                        &format!(
                            "simulated outcome of the pointwise solution (σ continuous, as \
                             NDSolve) to t = {} s",
                            fmt_sig(pw.t_final().min(t_end(c)), 4)
                        ),
                        &pw_outcome.label(),
                        stated,
                        agree,
                    ));
                }
            }
        }
    }
    let z = lin.rightmost_roots.first().copied();
    let mut text = vec![format!(
        "Model {}; linear verdict {}; rightmost root {}. Simulated with DOP853 (rtol 1e-10){}: {}.",
        c.model,
        lin.verdict.name(),
        z.map(|z| format!(
            "{} {} {}i",
            fmt_num(z.re),
            if z.im < 0.0 { "−" } else { "+" },
            fmt_num(z.im.abs())
        ))
        .unwrap_or_else(|| "—".into()),
        if c.model == ModelKind::DelayedPd {
            ", history of Appendix E (straight motion before t = 0), Hale's solution of the \
             neutral equation (σ jumps at every kτ; the limit of a damped board, docs/ERRATA.md)"
        } else {
            ""
        },
        outcome.label()
    )];
    if let Some(e) = sim.max_energy_error() {
        text.push(format!(
            "Largest relative energy error (A.0.1): {e:.2e}{}.",
            if c.model == ModelKind::SelfBalancing {
                " (the energy is an exact integral of this model)"
            } else {
                " (not conserved in this model: the speed constraint does work)"
            }
        ));
    }
    if let Some(n) = c.note {
        text.push(format!("Note: {n}."));
    }
    let fig = c.figure.unwrap_or(c.name);
    Ok(Section {
        id: format!("Table & Figure {fig}"),
        title: c.caption.to_string(),
        text,
        figures: vec![format!("cases/{}/simulation.png", c.name)],
        data: vec![format!("cases/{}/trajectory.{}", c.name, DATA_FORMAT.ext())],
        table: Some(param_table(c)),
        comparisons: cmps,
    })
}

pub fn all_cases(ctx: &Ctx) -> Result<Vec<Section>> {
    // the cases are independent simulations: in parallel, sections in case order
    let all = cases::all();
    let shown: Vec<&Case> = all.iter().filter(|c| c.figure.is_some()).collect();
    wobble::executor::map(shown.len(), &|k| case_section(ctx, shown[k]))
        .into_iter()
        .collect()
}
