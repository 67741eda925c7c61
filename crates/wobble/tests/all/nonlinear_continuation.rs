//! Bifurcation diagrams by pseudo-arclength continuation: pitchforks at the critical speed
//! and stiffness (2.1.47), (2.2.28), folds on the tangency curve (2.2.30), edge exits at
//! (2.2.31), and typed stops.

use crate::common;

use common::{random_params, rng};
use wobble::model::ConstantSpeed;
use wobble::nonlinear::*;
use wobble::Params;

fn params_theta4(zeta_g: f64) -> Params {
    let mut p = Params {
        a: 0.0,
        ..Params::default()
    };
    p.l = p.h * p.tan_kappa() / 4.0;
    p.s_t = p.m * p.g * p.h / zeta_g;
    p
}

/// The parameters with λ substituted.
fn with_lambda(p: &Params, par: ContinuationParameter, lambda: f64) -> Params {
    let mut q = *p;
    match par {
        ContinuationParameter::V => q.V = lambda,
        ContinuationParameter::SpringStiffness => q.s_t = lambda,
        ContinuationParameter::ZetaV => q.V = (lambda * p.s_t / p.m).sqrt(),
        other => panic!("{other} is not a parameter of equilibrium branches"),
    }
    q
}

/// Every point of every branch is an equilibrium of the model at its λ.
fn check_on_branches(p: &Params, d: &BifurcationDiagram) {
    for b in &d.branches {
        assert!(!b.points.is_empty());
        for pt in &b.points {
            assert!(pt.phi.is_finite() && pt.lambda.is_finite());
            assert!(pt.phi.abs() <= std::f64::consts::FRAC_PI_2 + 1e-12);
            let q = with_lambda(p, d.parameter, pt.lambda);
            let m = ConstantSpeed::new(&q);
            let scale = Balance::from_params(&q).unwrap().scale();
            assert!(
                m.sigma_dot(pt.phi, 0.0).abs() < 1e-9 * scale,
                "off the branch: {pt:?} residual {}",
                m.sigma_dot(pt.phi, 0.0)
            );
        }
    }
}

#[test]
fn pitchfork_in_v_is_the_critical_speed() {
    // (2.1.47b): V_c = sqrt(g − s_t/(m h)) sqrt(l / tan κ), defaults s_t = 100 N m
    let p = Params::default();
    let d = bifurcation_diagram(
        &p,
        ContinuationParameter::V,
        (0.0, 8.0),
        &Default::default(),
    )
    .unwrap();
    let vc = (p.g - p.s_t / (p.m * p.h)).sqrt() * (p.l / p.tan_kappa()).sqrt();
    assert_eq!(d.pitchforks.len(), 1, "{:?}", d.pitchforks);
    assert!(
        (d.pitchforks[0].lambda - vc).abs() < 1e-12 * vc,
        "{} {vc}",
        d.pitchforks[0].lambda
    );
    check_on_branches(&p, &d);
    // the trivial branch changes from saddle to stable focus at V_c (a = 0.05 > 0)
    let tr = &d.branches[0];
    assert_eq!(tr.kind, BranchKind::Trivial);
    for pt in &tr.points {
        if pt.lambda < vc - 1e-9 {
            assert_eq!(pt.kind, EquilibriumType::Saddle);
        } else if pt.lambda > vc + 1e-9 {
            assert!(pt.stability.is_stable(), "{pt:?}");
        }
    }
    // one non-trivial branch through the pitchfork, both halves, subcritical (it exists for
    // V > V_c where the straight motion is stable), made of saddles
    let nt: Vec<_> = d
        .branches
        .iter()
        .filter(|b| b.kind == BranchKind::NonTrivial)
        .collect();
    assert_eq!(nt.len(), 1);
    assert_eq!(
        d.pitchforks[0].direction,
        Some(PitchforkDirection::Increasing)
    );
    assert_eq!(d.pitchforks[0].subcritical, Some(true));
    assert!(nt[0]
        .points
        .iter()
        .filter(|q| q.phi.abs() > 1e-3)
        .all(|q| q.kind == EquilibriumType::Saddle));
    assert!(matches!(nt[0].start, StopReason::ParameterBound { lambda, .. } if lambda == 8.0));
}

#[test]
fn both_pitchforks_at_plus_minus_v_c_even_when_close() {
    // F′(0) depends on V², so a window across V = 0 has pitchforks at ±V_c (2.1.47b); with
    // s_t just below m g h, V_c ≈ 5e-5 m/s, far below the scan spacing of the window
    for s_t in [100.0, 75.0 * 9.81 * 0.85 - 1e-6] {
        let p = Params {
            s_t,
            ..Params::default()
        };
        let vc = (p.g - p.s_t / (p.m * p.h)).sqrt() * (p.l / p.tan_kappa()).sqrt();
        let d = bifurcation_diagram(
            &p,
            ContinuationParameter::V,
            (-10.0, 10.0),
            &Default::default(),
        )
        .unwrap();
        let l: Vec<f64> = d.pitchforks.iter().map(|p| p.lambda).collect();
        assert_eq!(l.len(), 2, "{l:?}");
        assert!(
            (l[0] + vc).abs() < 1e-9 * vc.max(1.0) && (l[1] - vc).abs() < 1e-9 * vc.max(1.0),
            "{l:?} {vc}"
        );
    }
}

#[test]
fn pitchfork_in_s_t_is_the_critical_stiffness_and_edge_exit_is_2_2_31() {
    // (2.1.47a): s_t,c = m g h − m V² (h/l) tan κ, at V = 1 m/s
    let p = Params {
        V: 1.0,
        ..Params::default()
    };
    let d = bifurcation_diagram(
        &p,
        ContinuationParameter::SpringStiffness,
        (0.0, 1000.0),
        &Default::default(),
    )
    .unwrap();
    let stc = p.m * p.g * p.h - p.m * p.V * p.V * p.h / p.l * p.tan_kappa();
    assert_eq!(d.pitchforks.len(), 1);
    assert!((d.pitchforks[0].lambda - stc).abs() < 1e-10 * stc);
    check_on_branches(&p, &d);
    // a branch reaches φ = ±π/2 where ζ_g = m g h/s_t = sinh(π/2) (2.2.31)
    let s_edge = p.m * p.g * p.h / EDGE_ZETA_G;
    let exits: Vec<_> = d
        .branches
        .iter()
        .flat_map(|b| [b.start, b.end])
        .filter_map(|s| match s {
            StopReason::LeftDomain { lambda, phi } => Some((lambda, phi)),
            _ => None,
        })
        .collect();
    assert!(
        !exits.is_empty(),
        "{:?}",
        d.branches
            .iter()
            .map(|b| (b.start, b.end))
            .collect::<Vec<_>>()
    );
    for (l, phi) in exits {
        assert!((l - s_edge).abs() < 1e-8 * s_edge, "{l} vs {s_edge}");
        assert_eq!(phi.abs(), std::f64::consts::FRAC_PI_2);
    }
}

#[test]
fn folds_in_zeta_v_lie_on_the_tangency_curve() {
    // θ_h = 4, ζ_g = 1.09: raising ζ_V crosses (2.2.28) at ζ_V = (ζ_g − 1)/4 = 0.0225
    // (pitchfork) and the tangency curve (2.2.30) twice (folds).
    let p = params_theta4(1.09);
    let d = bifurcation_diagram(
        &p,
        ContinuationParameter::ZetaV,
        (0.0, 0.1),
        &Default::default(),
    )
    .unwrap();
    check_on_branches(&p, &d);
    assert_eq!(d.pitchforks.len(), 1);
    assert!((d.pitchforks[0].lambda - 0.0225).abs() < 1e-13);
    assert_eq!(d.pitchforks[0].subcritical, Some(true)); // ζ_V = 0.0225 > 1/54
    assert_eq!(d.folds.len(), 4, "{:?}", d.folds);
    for f in &d.folds {
        assert!(f.residual < 1e-12);
        // (2.2.30) as printed, at the fold's tilt, gives back (ζ_g, ζ_V) = (1.09, λ)
        let (zg, zv) = tangency_point_thesis(f.phi.abs()).unwrap();
        assert!((zg - 1.09).abs() < 1e-10, "{f:?}: ζ_g {zg}");
        assert!((zv - f.lambda).abs() < 1e-10, "{f:?}: ζ_V {zv}");
    }
    let lams: Vec<f64> = d.folds.iter().map(|f| f.lambda).collect();
    assert!(
        (lams[0] - 0.024358).abs() < 1e-5 && (lams[2] - 0.040981).abs() < 1e-5,
        "{lams:?}"
    );
    // across a fold the pair is one centre (a = 0) and one saddle
    for b in d
        .branches
        .iter()
        .filter(|b| b.kind == BranchKind::NonTrivial)
    {
        let kinds: std::collections::HashSet<_> = b.points.iter().map(|q| q.kind).collect();
        assert!(
            kinds.contains(&EquilibriumType::Centre) && kinds.contains(&EquilibriumType::Saddle)
        );
    }
    // the equilibrium count at any λ equals the number of branch crossings
    for lambda in [0.01, 0.023, 0.03, 0.05, 0.09] {
        let zs = zeta_structure(1.09, lambda, 4.0, wobble::SpringLaw::Sinh).unwrap();
        let mut crossings = 1; // trivial branch
        for b in d
            .branches
            .iter()
            .filter(|b| b.kind == BranchKind::NonTrivial)
        {
            crossings += b
                .points
                .windows(2)
                .filter(|w| (w[0].lambda - lambda) * (w[1].lambda - lambda) < 0.0)
                .count();
        }
        assert_eq!(crossings, zs.equilibria, "ζ_V = {lambda}");
    }
}

#[test]
fn stops_are_typed_and_never_hang() {
    let p = Params::default();
    let tiny = EquilibriumContinuationOptions::default().max_points(3);
    let d = bifurcation_diagram(&p, ContinuationParameter::V, (0.0, 8.0), &tiny).unwrap();
    assert!(d
        .branches
        .iter()
        .any(|b| matches!(b.end, StopReason::MaxPoints { points: 3, .. })
            || matches!(b.start, StopReason::MaxPoints { points: 3, .. })));
    // random parameters, every parameter: finishes, finite, on the branches
    let mut r = rng(64);
    for _ in 0..40 {
        let p = random_params(&mut r);
        for (par, range) in [
            (ContinuationParameter::V, (-5.0, 12.0)),
            (ContinuationParameter::SpringStiffness, (0.0, 1500.0)),
            (ContinuationParameter::ZetaV, (0.0, 5.0)),
        ] {
            let d = bifurcation_diagram(&p, par, range, &Default::default()).unwrap();
            check_on_branches(&p, &d);
            for b in &d.branches {
                assert!(
                    !matches!(b.end, StopReason::MaxPoints { .. }),
                    "{par:?} {p:?}"
                );
            }
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = Params::default();
    let s = EquilibriumContinuationOptions::default();
    let e = bifurcation_diagram(&p, ContinuationParameter::V, (3.0, 1.0), &s).unwrap_err();
    assert!(e.to_string().contains("V upper bound = 1"), "{e}");
    assert!(bifurcation_diagram(&p, ContinuationParameter::V, (f64::NAN, 1.0), &s).is_err());
    let e = bifurcation_diagram(&p, ContinuationParameter::SpringStiffness, (-1.0, 1.0), &s)
        .unwrap_err();
    assert!(e.to_string().contains("s_t lower bound = -1"), "{e}");
    let q = Params {
        s_t: 0.0,
        ..Params::default()
    };
    let e = bifurcation_diagram(&q, ContinuationParameter::ZetaV, (0.0, 1.0), &s).unwrap_err();
    assert!(e.to_string().contains("s_t = 0"), "{e}");
    let bad = s.ds_min(0.0);
    assert!(bifurcation_diagram(&p, ContinuationParameter::V, (0.0, 1.0), &bad).is_err());
    let bad = s.seeds(1);
    assert!(bifurcation_diagram(&p, ContinuationParameter::V, (0.0, 1.0), &bad).is_err());
}

/// Issue 12: a window to 1e300 gave 64 one-point branches and a "pitchfork" at V = 1.3266
/// with residual 0.63. Windows beyond ±1e9 are refused; a wide one (to 1e6) reports the one
/// pitchfork at V_c of (2.1.47b) to rounding, and no pitchfork or fold off G = 0.
#[test]
fn windows_that_make_no_sense_are_refused_and_no_point_off_g_is_reported() {
    let p = Params::default();
    let opts = EquilibriumContinuationOptions::default();
    let e = bifurcation_diagram(&p, ContinuationParameter::V, (0.0, 1e300), &opts).unwrap_err();
    assert!(e.to_string().contains("V upper bound = 1e300"), "{e}");
    let d = bifurcation_diagram(&p, ContinuationParameter::V, (0.0, 1e6), &opts).unwrap();
    let vc = wobble::linear::critical::v_c(&p).unwrap();
    assert_eq!(d.pitchforks.len(), 1, "{:?}", d.pitchforks);
    assert!(
        (d.pitchforks[0].lambda - vc).abs() < 1e-9,
        "{} vs {vc}",
        d.pitchforks[0].lambda
    );
    assert!(d.pitchforks[0].residual < 1e-10);
    assert!(d
        .branches
        .iter()
        .all(|b| b.points.len() >= 2 || matches!(b.start, StopReason::SingularStart { .. })));
}
