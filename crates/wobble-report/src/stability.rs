//! Linear stability as JSON: verdict, rightmost roots, critical values.

use crate::output::json_num;
use serde_json::{json, Map, Value};
use wobble::linear::{self, Stability};

/// The JSON document of a stability report.
pub fn to_json(s: &Stability, case: Option<&wobble::cases::Case>) -> Value {
    let roots: Vec<Value> = s
        .rightmost_roots
        .iter()
        .map(|z| json!({"re": json_num(z.re), "im": json_num(z.im)}))
        .collect();
    let mut critical = Map::new();
    let mut absent = Map::new();
    let mut distance = Map::new();
    for c in &s.critical {
        match &c.value {
            Ok(v) => {
                critical.insert(c.key.into(), json_num(*v));
            }
            Err(why) => {
                critical.insert(c.key.into(), Value::Null);
                absent.insert(c.key.into(), why.0.clone().into());
            }
        }
        if let Some((param, d)) = c.distance {
            distance.insert(
                c.key.into(),
                json!({"parameter": param, "difference": json_num(d)}),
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
            .map_or(Value::Null, |h| h.iter().map(|x| json_num(*x)).collect()),
    );
    obj.insert(
        "characteristic".into(),
        serde_json::to_value(&s.characteristic).unwrap_or(Value::Null),
    );
    if let Some(ch) = &s.chain {
        obj.insert(
            "neutral_chain".into(),
            json!({"ratio": json_num(ch.ratio), "asymptote": json_num(ch.asymptote),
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
