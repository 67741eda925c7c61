//! Equilibria of the self-balancing boards as rows and JSON: types, eigenvalues and the Table 2.2 domain.

use crate::output::json_num;
use anyhow::Result;
use serde_json::{json, Map, Value};
use wobble::nonlinear::{
    classify_domain, constant_speed_equilibria, self_balancing_equilibria, zeta_structure, Domain,
    EquilibriumType, OriginStability, Stability, Structure,
};
use wobble::{Groups, ModelKind, Params, SpringLaw};

/// One equilibrium, model-independent.
#[derive(Debug, Clone)]
pub struct Row {
    /// The tilt φ* (rad).
    pub phi: f64,
    /// Its type (centre, saddle, focus, …).
    pub kind: EquilibriumType,
    /// Its stability.
    pub stability: Stability,
    /// Multiplicity as a root of the equilibrium equation.
    pub multiplicity: u8,
    /// Eigenvalues of the linearisation as (re, im).
    pub eigenvalues: Vec<(f64, f64)>,
}

/// The equilibria of `model` at `params`, ascending in φ.
pub fn rows(model: ModelKind, params: &Params) -> Result<Vec<Row>> {
    Ok(match model {
        ModelKind::SelfBalancing => self_balancing_equilibria(params)?
            .into_iter()
            .map(|e| Row {
                phi: e.phi,
                kind: e.kind,
                stability: e.stability,
                multiplicity: e.multiplicity,
                eigenvalues: e.eigenvalues.iter().map(|z| (z.re, z.im)).collect(),
            })
            .collect(),
        _ => constant_speed_equilibria(params)?
            .into_iter()
            .map(|e| Row {
                phi: e.phi,
                kind: e.kind,
                stability: e.stability,
                multiplicity: e.multiplicity,
                eigenvalues: e.eigenvalues.iter().map(|z| (z.re, z.im)).collect(),
            })
            .collect(),
    })
}

/// The name of an equilibrium's stability (`asymptotically-stable`, …).
pub fn stability_name(s: Stability) -> &'static str {
    match s {
        Stability::Asymptotic => "asymptotically-stable",
        Stability::Lyapunov => "lyapunov-stable",
        Stability::Unstable => "unstable",
        Stability::Undetermined => "undetermined",
    }
}

fn origin_name(o: OriginStability) -> &'static str {
    match o {
        OriginStability::Stable => "stable",
        OriginStability::Unstable => "unstable",
        OriginStability::Degenerate => "degenerate",
    }
}

/// The phase-space structure of (2.2.24) at the parameters' energy ratios.
#[derive(Debug, Clone)]
pub struct DomainInfo {
    /// ζ_g = m g h/s_t (2.2.25).
    pub zeta_g: f64,
    /// ζ_V = m V²/s_t (2.2.25).
    pub zeta_v: f64,
    /// θ_h = (h/l) tan κ.
    pub theta_h: f64,
    /// The spring law.
    pub spring: SpringLaw,
    /// The Table 2.2 domain of the θ_h = 4 simplification (Fig 2.7 classifier).
    pub table_domain: Domain,
    /// The structure at the actual θ_h and spring law, by direct counting.
    pub structure: Structure,
}

impl DomainInfo {
    /// Whether Table 2.2's θ_h = 4, sinh-spring simplification is exactly our case.
    pub fn is_simplified_case(&self) -> bool {
        (self.theta_h - 4.0).abs() <= 1e-9 && self.spring == SpringLaw::Sinh
    }
}

/// The domain at `params`, or why there is none (s_t = 0: the ratios are undefined).
pub fn domain_info(params: &Params) -> Result<DomainInfo, String> {
    let g = Groups::new(params);
    let (Some(zg), Some(zv)) = (g.zeta_g, g.zeta_V) else {
        return Err(format!(
            "s_t = {}: the energy ratios ζ_g = m g h/s_t and ζ_V = m V²/s_t (2.2.25) need s_t > 0",
            params.s_t
        ));
    };
    if !(zg.is_finite() && zv.is_finite()) {
        return Err(format!(
            "s_t = {}: the energy ratios ζ_g = m g h/s_t and ζ_V = m V²/s_t (2.2.25) need s_t > 0",
            params.s_t
        ));
    }
    let table_domain = classify_domain(zg, zv).map_err(|e| e.to_string())?;
    let structure = zeta_structure(zg, zv, g.theta_h, params.spring).map_err(|e| e.to_string())?;
    Ok(DomainInfo {
        zeta_g: zg,
        zeta_v: zv,
        theta_h: g.theta_h,
        spring: params.spring,
        table_domain,
        structure,
    })
}

/// A domain of Table 2.2 in words: its numeral, the origin's stability and the count.
pub fn table_words(d: Domain) -> String {
    format!(
        "domain {}: {} origin, {} equilibri{}",
        d.name(),
        if d.origin_stable() {
            "stable"
        } else {
            "unstable"
        },
        d.equilibria(),
        if d.equilibria() == 1 { "um" } else { "a" }
    )
}

/// The phase-space structure at (ζ_g, ζ_V) in words.
pub fn structure_words(s: &Structure) -> String {
    let same = match s.domain {
        Some(d) => format!(" (the structure of domain {})", d.name()),
        None => " (no domain of Table 2.2 has this structure)".into(),
    };
    format!(
        "origin {}, {} equilibri{}{same}",
        origin_name(s.origin),
        s.equilibria,
        if s.equilibria == 1 { "um" } else { "a" }
    )
}

/// The JSON document.
pub fn to_json(
    model: ModelKind,
    params: &Params,
    rows: &[Row],
    dom: &Result<DomainInfo, String>,
    case: Option<&str>,
) -> Value {
    let eqs: Vec<Value> = rows
        .iter()
        .map(|r| {
            json!({
                "phi": json_num(r.phi),
                "phi_deg": json_num(r.phi.to_degrees()),
                "type": r.kind.name(),
                "stability": stability_name(r.stability),
                "multiplicity": r.multiplicity,
                "eigenvalues": r.eigenvalues.iter()
                    .map(|&(re, im)| json!({"re": json_num(re), "im": json_num(im)}))
                    .collect::<Vec<_>>(),
            })
        })
        .collect();
    let mut obj = Map::new();
    obj.insert("model".into(), model.name().into());
    if let Some(c) = case {
        obj.insert("case".into(), c.into());
    }
    obj.insert("count".into(), rows.len().into());
    obj.insert("equilibria".into(), eqs.into());
    let g = Groups::new(params);
    obj.insert("theta_h".into(), json_num(g.theta_h));
    obj.insert("a".into(), json_num(params.a));
    match dom {
        Ok(d) => {
            obj.insert("domain".into(), d.table_domain.name().into());
            obj.insert("zeta_g".into(), json_num(d.zeta_g));
            obj.insert("zeta_V".into(), json_num(d.zeta_v));
            obj.insert(
                "table_2_2".into(),
                json!({
                    "domain": d.table_domain.name(),
                    "origin_stable": d.table_domain.origin_stable(),
                    "equilibria": d.table_domain.equilibria(),
                    "theta_h": 4.0,
                    "spring": "sinh",
                    "exact_for_these_parameters": d.is_simplified_case(),
                    "note": if d.is_simplified_case() {
                        "θ_h = 4 and the sinh spring: Table 2.2 applies exactly".to_string()
                    } else {
                        format!(
                            "Table 2.2 / Fig 2.7 is for the θ_h = 4 simplification of (2.2.24) with the sinh spring; these parameters have θ_h = {:.6}{}: see `structure` for the actual phase space",
                            d.theta_h,
                            if d.spring == SpringLaw::Linear { " and the linear spring" } else { "" }
                        )
                    },
                }),
            );
            obj.insert(
                "structure".into(),
                json!({
                    "theta_h": json_num(d.theta_h),
                    "origin": origin_name(d.structure.origin),
                    "equilibria": d.structure.equilibria,
                    "same_as_domain": d.structure.domain.map(|x| x.name()),
                }),
            );
        }
        Err(why) => {
            obj.insert("domain".into(), Value::Null);
            obj.insert("domain_absent".into(), why.clone().into());
        }
    }
    Value::Object(obj)
}
