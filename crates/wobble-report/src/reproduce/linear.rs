//! Parameter tables and the closed-form critical values the thesis prints.

use super::report::{fmt_num, fmt_param, Comparison, Section, Table};
use super::Ctx;
use anyhow::Result;
use wobble::cases;
use wobble::linear::critical;
use wobble::{Groups, Params};

pub fn parameter_tables(_ctx: &Ctx) -> Result<Vec<Section>> {
    let p = Params::default();
    let g = Groups::new(&p);
    let t21 = Section {
        id: "Table 2.1".into(),
        title: "parameters of the skater and the board".into(),
        text: vec!["The built-in defaults; θ_h = (h/l) tan κ is printed after (2.2.24).".into()],
        table: Some(Table::text(
            vec![
                "h [m]".into(),
                "m [kg]".into(),
                "g [m/s²]".into(),
                "l [m]".into(),
                "κ [°]".into(),
            ],
            vec![vec![
                fmt_param(p.h),
                fmt_param(p.m),
                fmt_param(p.g),
                fmt_param(p.l),
                fmt_param(p.kappa_deg),
            ]],
        )),
        comparisons: vec![Comparison::number(
            "theta_h",
            "θ_h = (h/l) tan κ (2.1.35)",
            g.theta_h,
            4.23728,
            5e-6,
        )],
        ..Default::default()
    };
    let c = cases::get("table-3.2")?;
    let g = Groups::new(&c.params);
    let t32 = Section {
        id: "Table 3.2".into(),
        title: "parameters for the stability charts".into(),
        text: vec![
            "The transcription's unit row reads s_t [m], a [Nm]; they are s_t [N m] and a [m] (ERRATA.md).".into(),
            format!(
                "With Table 2.1: τ̃ = τ α_g = {}, and at V = {} m/s r = {}, d̃/d = α_V θ_a = {} 1/s.",
                fmt_num(g.tau_tilde),
                c.params.V,
                fmt_num(g.r.unwrap_or(f64::NAN)),
                fmt_num(g.alpha_V * g.theta_a)
            ),
        ],
        table: Some(Table::text(vec!["s_t [N m]".into(), "a [m]".into(), "τ [s]".into()], vec![vec![fmt_param(c.params.s_t), fmt_param(c.params.a), fmt_param(c.params.tau)]])),
        ..Default::default()
    };
    Ok(vec![t21, t32])
}

pub fn critical_numbers(_ctx: &Ctx) -> Result<Vec<Section>> {
    let p = Params::default();
    // (3.4.29)
    let tau = Section {
        id: "Eq. (3.4.29)".into(),
        title: "critical reflex delay".into(),
        text: vec![format!(
            "τ_c = τ̃_c/α_g = 2/α_g: beyond it no gains P, D stabilise the delayed skater; root counting over the p̃–d̃ plane confirms the bound τ̃ < 1/r + √(2 − 1/r²) ≤ 2 (test {}).",
            super::cited::cite("tests/all/linear_stability.rs", "existence_condition_against_root_counting")?
        )],
        comparisons: vec![Comparison::number("tau_c", "τ_c [s] (3.4.29)", critical::tau_c(&p), 0.588715, 1e-6)],
        ..Default::default()
    };
    // (3.4.31): maximise over a ∈ [−l, l]
    let mut q = p;
    let mut best: f64 = 0.0;
    for i in 0..=2000 {
        q.a = -p.l + 2.0 * p.l * i as f64 / 2000.0;
        best = best.max(critical::s_t_tilde_c(&q));
    }
    let stc = Section {
        id: "Eq. (3.4.31)".into(),
        title: "largest critical spring stiffness for r_min > 1".into(),
        text: vec!["s̃_t,c = ¼ m g a (a/l) tan κ, maximised over |a| ≤ l (Fig. 3.9).".into()],
        comparisons: vec![Comparison::number(
            "s_t_tilde_c_max",
            "max s̃_t,c [N m] (3.4.31)",
            best,
            142.125,
            1e-5,
        )],
        ..Default::default()
    };
    // Table 3.1 by sampling the sign rows
    let mut rows_seen = [0usize; 6];
    let mut counts: [std::collections::BTreeSet<usize>; 6] = Default::default();
    let n = 200;
    for i in 0..n {
        for j in 0..n {
            for rr in [0.3, 1.0, 3.0] {
                let pt = -3.0 + 6.0 * (i as f64 + 0.5) / n as f64;
                let dt = -2.0 + 4.0 * (j as f64 + 0.5) / n as f64;
                let o = critical::omega_squared(pt, dt, rr);
                let row = match (o.o2 > 0.0, o.o0 > 0.0, o.o1 > 0.0) {
                    (true, true, true) => 0,
                    (true, true, false) => 1,
                    (true, false, _) => 2,
                    (false, true, _) => 3,
                    (false, false, true) => 4,
                    (false, false, false) => 5,
                };
                rows_seen[row] += 1;
                counts[row].insert(o.positive.len());
            }
        }
    }
    let stated = ["0", "2 (±), ∄", "1 (+)", "1 (−)", "2 (±)", "0"];
    let signs = ["+ + +", "+ + −", "+ − ±", "− + ±", "− − +", "− − −"];
    let mut rows = Vec::new();
    let mut cmps = Vec::new();
    for k in 0..6 {
        let found: Vec<String> = counts[k].iter().map(|c| c.to_string()).collect();
        rows.push(vec![
            signs[k].into(),
            stated[k].into(),
            rows_seen[k].to_string(),
            if found.is_empty() {
                "—".into()
            } else {
                found.join(", ")
            },
        ]);
        let (ok, ours) = match k {
            1 => (rows_seen[1] == 0, format!("{} samples", rows_seen[1])),
            0 | 5 => (counts[k].iter().all(|&c| c == 0), found.join(", ")),
            2 | 3 => (counts[k].iter().all(|&c| c == 1), found.join(", ")),
            _ => (
                counts[k].iter().all(|&c| c == 0 || c == 2),
                found.join(", "),
            ),
        };
        let cmp = Comparison::words(
            &format!("table_3_1_row_{}", k + 1),
            &format!("Table 3.1 row {} (o₂ o₀ o₁ = {})", k + 1, signs[k]),
            &ours,
            stated[k],
            ok,
        );
        cmps.push(match k {
            1 => cmp.because(
                "the thesis marks this sign row as impossible (∄): no sample falls in it, as (3.4.20)–(3.4.22) prove",
            ),
            4 => cmp.because("0 or 2 by the sign of the discriminant o₁² − 4 o₀ o₂, as the thesis's ± says"),
            _ => cmp,
        });
    }
    let t31 = Section {
        id: "Table 3.1".into(),
        title: "number of positive solutions for ω̃²".into(),
        text: vec![format!("Sampled on a {n}×{n} grid of (p̃, d̃) ∈ [−3, 3] × [−2, 2] for r = 0.3, 1, 3: the number of positive roots of (3.4.17) found in each sign row. Row 2 never occurs, as (3.4.20)–(3.4.22) prove; in row 5 the count is 0 or 2 depending on the discriminant.")],
        table: Some(Table::text(vec!["o₂ o₀ o₁".into(), "thesis: solutions".into(), "samples".into(), "ours: solutions".into()], rows)),
        comparisons: cmps,
        ..Default::default()
    };
    Ok(vec![tau, stc, t31])
}
