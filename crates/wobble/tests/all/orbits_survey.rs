//! The sub-/supercritical survey along the Hopf curves of Fig 3.11 (Table 3.2: s_t = 100 N m,
//! a = 0.05 m, τ = 0.294 s) at V = 1, 2, 3, 4 m/s: five points on each curve (3.4.24),
//! each continued in P and in D. Slow (about 20 s in release), so ignored by default:
//! `cargo test --release -p wobble --test all -- orbits_survey:: --ignored --nocapture`.

use wobble::linear::critical::hopf_curve;
use wobble::orbits::*;

#[test]
#[ignore]
fn survey_along_fig_3_11() {
    let base0 = wobble::cases::get("table-3.2").unwrap().params;
    let opts = ContinuationOptions::default().max_points(12);
    println!("| V [m/s] | ω̃ | P_H [N m] | D_H [N m s] | in P: κ (ΔP ≈ κA²) | in D: κ (ΔD ≈ κA²) | verdict |");
    println!("|---|---|---|---|---|---|---|");
    let mut all_super = true;
    for v in [1.0, 2.0, 3.0, 4.0] {
        let mut base = base0;
        base.V = v;
        let g = wobble::Groups::new(&base);
        let (r, tt) = (g.r.unwrap(), g.tau_tilde);
        // the arc that bounds the stable D-shaped domain ends where p̃_H returns to 1
        let w_end = (1..20_000)
            .map(|i| i as f64 * 1e-3)
            .find(|&w| hopf_curve(r, tt, w).0 < 1.0)
            .unwrap();
        for frac in [0.15, 0.35, 0.5, 0.65, 0.85] {
            let wt = frac * w_end;
            let (pt, dtl) = hopf_curve(r, tt, wt);
            let mut b = base;
            b.P = pt * g.alpha_g * g.alpha_g / g.stiffness() * base.s_t;
            b.D = dtl / (g.alpha_V * g.theta_a) * base.s_t;
            let mut cells = Vec::new();
            let mut verdicts = Vec::new();
            for param in [ContinuationParameter::P, ContinuationParameter::D] {
                let x = param.value(&b);
                let c = continue_orbits(&b, param, 0.85 * x, 1.15 * x, &opts).unwrap();
                let br = c
                    .branches
                    .iter()
                    .find(|br| (br.hopf.value - x).abs() < 1e-6 * x)
                    .expect("the Hopf point of (3.4.24)");
                cells.push(format!(
                    "{:+.3e} ({}, first orbit {})",
                    br.verdict.kappa.unwrap_or(f64::NAN),
                    if br.verdict.unstable_side > 0.0 {
                        "unstable above"
                    } else {
                        "unstable below"
                    },
                    if br.verdict.first_orbit_stable == Some(true) {
                        "stable"
                    } else {
                        "unstable"
                    }
                ));
                verdicts.push(br.verdict.criticality);
            }
            let agree = verdicts[0] == verdicts[1];
            all_super &= verdicts.iter().all(|c| *c == Criticality::Supercritical);
            println!(
                "| {v} | {wt:.3} | {:.3} | {:.3} | {} | {} | {:?}{} |",
                b.P,
                b.D,
                cells[0],
                cells[1],
                verdicts[0],
                if agree { "" } else { " (P and D disagree)" }
            );
        }
    }
    assert!(all_super);
}
