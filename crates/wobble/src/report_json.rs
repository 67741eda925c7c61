//! JSON documents of analysis results, shared by the `wobble` binary (`--json`) and the
//! Python package (`to_dict()`), so both print the same numbers under the same keys.

use crate::cases::Case;
use crate::linear::{self, Stability};
use crate::simulate::{Ending, Simulation};
use serde_json::{json, Map, Value};

/// A finite number, or `null` for NaN and ±∞ (JSON has no such numbers).
pub fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// The JSON document of a stability report, as printed by `wobble stability --json`.
pub fn stability_json(s: &Stability, case: Option<&Case>) -> Value {
    stability_json_compared(s, case, None)
}

/// [`stability_json`], where the case's stated outcome does not apply when `not_compared`
/// says why (another model, changed parameters): then `thesis.agree` is null and
/// `thesis.not_compared` holds the reason.
pub fn stability_json_compared(
    s: &Stability,
    case: Option<&Case>,
    not_compared: Option<&str>,
) -> Value {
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
        let mut c = json!({"ratio": num(ch.ratio), "asymptote": num(ch.asymptote),
                   "difference_operator_stable": ch.difference_operator_stable});
        let tau = s.characteristic.tau();
        let why = match s.characteristic.retarded_because() {
            Some(why) => Some(why.to_string()),
            None => linear::chain_asymptote_absent(ch, tau),
        };
        if let Some(why) = why {
            c["asymptote_absent"] = why.into();
        }
        obj.insert("neutral_chain".into(), c);
    }
    if !s.notes.is_empty() {
        obj.insert("notes".into(), s.notes.clone().into());
    }
    obj.insert("critical".into(), critical.into());
    if !s.delay_margins.is_empty() {
        obj.insert("delay_margins".into(), delay_margins_json(&s.delay_margins));
    }
    obj.insert("critical_absent".into(), absent.into());
    obj.insert("distance_to_critical".into(), distance.into());
    if let Some(c) = case {
        let stated = c.stated.map(|x| x.label());
        let agree = match not_compared {
            Some(_) => None,
            None => c.stated.and_then(|st| linear::agrees(st, s.verdict)),
        };
        let mut t = json!({"case": c.name, "stated": stated, "agree": agree, "note": c.note});
        if let Some(why) = not_compared {
            t["not_compared"] = why.into();
        }
        obj.insert("thesis".into(), t);
    }
    Value::Object(obj)
}

/// The delay margins of a stability report by the delay that grows: `{"tau_P": {...},
/// "tau_D": {...}}`, each with the delay held, the margin (null when absent, with
/// `absent` saying why) and the crossing that ends it (τ, ω, Re dλ/dτ, the counts at
/// τ ± ε).
fn delay_margins_json(m: &[linear::two_delays::DelayMargin]) -> Value {
    let mut out = Map::new();
    for d in m {
        let mut e = Map::new();
        e.insert("held".into(), d.held.into());
        e.insert("held_value".into(), num(d.held_value));
        match &d.margin {
            Ok(v) => {
                e.insert("margin".into(), num(*v));
            }
            Err(why) => {
                e.insert("margin".into(), Value::Null);
                e.insert("absent".into(), why.0.clone().into());
            }
        }
        if let Some(c) = &d.crossing {
            let count = |n: Option<usize>| n.map_or(Value::Null, |n| n.into());
            e.insert(
                "crossing".into(),
                json!({"tau": num(c.tau), "omega": num(c.omega), "re_dlambda_dtau": num(c.re_dlambda),
                       "step": num(c.step), "count_before": count(c.count_before),
                       "count_after": count(c.count_after)}),
            );
        }
        out.insert(d.delay.into(), e.into());
    }
    out.into()
}

/// The name of an equilibrium's stability in `wobble equilibria --json` and the Python
/// package (the serde names are shorter).
pub fn equilibrium_stability_name(s: crate::nonlinear::Stability) -> &'static str {
    use crate::nonlinear::Stability;
    match s {
        Stability::Asymptotic => "asymptotically-stable",
        Stability::Lyapunov => "lyapunov-stable",
        Stability::Unstable => "unstable",
        Stability::Undetermined => "undetermined",
    }
}

/// The JSON summary of a simulation run: how it ended, the final state, max |φ|, the
/// energy errors (A.0.1)/(2.2.18) where the model has them, the integrator's counts and
/// the warnings.
pub fn simulation_summary(sim: &Simulation) -> Value {
    let st = sim.stats();
    let (ending, t_end_reason) = match sim.ending {
        Ending::Completed => ("completed", None),
        Ending::Fell { t } => ("fell", Some(t)),
        Ending::Singular { t } => ("singular", Some(t)),
        Ending::Event { t, .. } => ("event", Some(t)),
        Ending::Settled { t } => ("settled", Some(t)),
    };
    let names = sim.state_names();
    let fin: Map<String, Value> = names
        .iter()
        .zip(sim.solution.x_final())
        .map(|(n, v)| (n.to_string(), json!(v)))
        .collect();
    json!({
        "model": sim.kind.name(),
        // the solution concept of a neutral run (SimOptions::solution), null for an ODE
        "solution": sim.solution_concept().map(|c| c.name()),
        "jumps": sim.solution.jumps().len(),
        "t_final": sim.t_final(),
        "ending": ending,
        "fell": matches!(sim.ending, Ending::Fell { .. }),
        "fall_time": sim.fell_at(),
        "singular_time": if let Ending::Singular { t } = sim.ending { Some(t) } else { None },
        "end_time_of_event": t_end_reason,
        "final_state": fin,
        "max_abs_phi": sim.max_abs_phi(),
        "max_abs_energy_error": sim.max_energy_error(),
        "max_abs_c2_error": sim.max_c2_error(),
        "accepted_steps": st.accepted,
        "rejected_steps": st.rejected,
        "rhs_evaluations": st.rhs_evals,
        "warnings": sim.warnings,
    })
}
