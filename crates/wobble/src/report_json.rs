//! JSON documents of analysis results, shared by the `wobble` binary (`--json`) and the
//! Python package (`to_dict()`), so both print the same numbers under the same keys.

use crate::cases::Case;
use crate::linear::{self, Stability};
use serde_json::{json, Map, Value};

/// A finite number, or `null` for NaN and ±∞ (JSON has no such numbers).
pub fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// The JSON document of a stability report, as printed by `wobble stability --json`.
pub fn stability_json(s: &Stability, case: Option<&Case>) -> Value {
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
        let stated = c.stated.map(|x| x.words());
        let agree = c.stated.and_then(|st| linear::agrees(st, s.verdict));
        obj.insert(
            "thesis".into(),
            json!({"case": c.name, "stated": stated, "agree": agree, "note": c.note}),
        );
    }
    Value::Object(obj)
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
