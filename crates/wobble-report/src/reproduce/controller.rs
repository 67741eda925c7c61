//! Beyond the thesis: the skater's own controller (issue 27) — the delay plane (τ_P, τ_D)
//! of Table E.1 with its stability crossing curves, the critical mean delay through a
//! distributed delay against the fixed one, and the safe-push basin with a torque limit
//! against the unlimited one (docs/controllers.md, docs/controllers-distributed.md).
//!
//! Everything is computed here, cheaply (a coarse plane and basin): the section adds a
//! fraction of a second to `wobble reproduce`. Its numbers are not items of
//! `summary.json` (they have no printed counterpart in the thesis, and
//! `.ci/compare-reports.py` counts an added item as a difference).

use super::report::{fmt_sig, Section};
use super::{Ctx, DATA_FORMAT};
use crate::charts;
use crate::compare::{Table, Val};
use crate::output::relative;
use anyhow::{bail, Context, Result};
use wobble::cases;
use wobble::controller::{ControlLaw, Kernel};
use wobble::linear::{distributed, two_delays};
use wobble::sweep::{SweepAxis, SweepOptions};
use wobble::{ModelKind, Params};
use wobble_plot::{Color, Dash, Line, Marker, Panel, Scatter};

/// Points of the delay plane along τ_P and τ_D: full, or `--quick`. A sweep's cost is
/// mostly per row (each row of constant τ_D starts its rightmost root cold, by
/// collocation, ≈ 8 ms a row on this machine; along the row a warm start is ≈ 10 µs), so
/// the map has few rows and many columns; the crossing curves are exact either way.
fn plane_points(quick: bool) -> (usize, usize) {
    if quick {
        (50, 10)
    } else {
        (100, 20)
    }
}

/// The side of the delay plane's box [0, PLANE]² \[s\]: it holds E.1's stable region
/// (τ_P < 0.43 s, τ_D < 0.34 s) with a margin.
const PLANE: f64 = 0.5;

/// The delay plane of E.1 over [0, PLANE]² with its crossing curves, and the critical τ_D
/// at a few τ_P (the delay margin along τ_D from τ_D = 0).
fn delay_plane(ctx: &Ctx, e1: &Params) -> Result<Section> {
    let (nx, ny) = plane_points(ctx.quick);
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        *e1,
        SweepAxis::new("tau_P", 0.0, PLANE, nx)?,
        SweepAxis::new("tau_D", 0.0, PLANE, ny)?,
    )?;
    let quiet = |_: &str, _: usize, _: usize| {};
    let mut chart = charts::sweep_chart(spec, &quiet)?;
    // the thesis's one-delay skater on the diagonal, and case E.1 on it
    let panel = std::mem::replace(&mut chart.figure.panels[0], Panel::new());
    chart.figure.panels[0] = panel
        .line(
            Line::new(vec![0.0, PLANE], vec![0.0, PLANE])
                .color(Color::GREY)
                .dash(Dash::Dashed)
                .width(1.5)
                .label("τ_P = τ_D: one delay, (3.4.8)"),
        )
        .scatter(
            Scatter::new(vec![(e1.tau, e1.tau)])
                .marker(Marker::FilledCircle)
                .color(Color::BLACK)
                .label(format!("case E.1, τ = {} s", fmt_sig(e1.tau, 3))),
        );
    let dir = ctx.sub("beyond/delay_plane")?;
    let files = charts::write_as(&chart, &dir, DATA_FORMAT)?;
    // the margins along each delay at E.1 itself (τ_P = τ_D = τ)
    let along = |p: &Params, which: &str| -> Result<f64> {
        let m = two_delays::delay_margins(p);
        let m = m
            .iter()
            .find(|m| m.delay == which)
            .context("a delay margin per delay")?;
        m.margin
            .clone()
            .map_err(|a| anyhow::anyhow!("the margin along {which}: {a}"))
    };
    let (mp, md) = (along(e1, "tau_P")?, along(e1, "tau_D")?);
    let one = wobble::linear::delay_margin(e1)
        .map_err(|a| anyhow::anyhow!("the one-delay margin: {a}"))?;
    // the critical τ_D: the first crossing going up from τ_D = 0 at each τ_P
    let mut table = Table::new(
        "critical_tau_D",
        &["τ_P (s)", "critical τ_D (s)", "crossing ω (rad/s)"],
    );
    let mut crit = Vec::new();
    for tp in [0.0, 0.1, 0.2, e1.tau, 0.36, 0.42] {
        let mut p = *e1;
        p.set("tau_P", tp)?;
        p.set("tau_D", 0.0)?;
        let m = two_delays::delay_margins(&p);
        let Some(m) = m.iter().find(|m| m.delay == "tau_D") else {
            bail!("no margin along tau_D at tau_P = {tp}");
        };
        let (Ok(t), Some(c)) = (m.margin.clone(), m.crossing) else {
            bail!("no crossing along tau_D at tau_P = {tp}");
        };
        // the count either side of the crossing (argument principle) must go 0 → 2
        if c.count_before != Some(0) || c.count_after != Some(2) {
            bail!(
                "the count across the critical tau_D at tau_P = {tp} is {:?} → {:?}, not 0 → 2",
                c.count_before,
                c.count_after
            );
        }
        crit.push((tp, t));
        table.push(vec![Val::Num(tp), Val::Num(t), Val::Num(c.omega)]);
    }
    let at = |tp: f64| {
        crit.iter()
            .find(|(x, _)| *x == tp)
            .map_or(f64::NAN, |c| c.1)
    };
    let (lo, hi) = crit
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c.1), b.max(c.1))
        });
    let text = vec![
        format!(
            "The PD law with separate reflex delays, m_c = P φ(t − τ_P) + D σ(t − τ_D), at Table E.1's gains (V = 2 m/s, P = 50 N m, D = 20 N m s): the unstable root count of D(λ) = λ² − α_g² + (k + a p λ) e^(−λτ_P) + (s d λ + a d λ²) e^(−λτ_D) (s = α_st² + α_V² θ_h, a = α_V θ_a, k = s p, with p = P/s_t, d = D/s_t of (3.3.3); at τ_P = τ_D it is (3.4.8)) by the argument principle on {nx} × {ny} points (τ_P × τ_D) of the delay plane, and over it the stability crossing curves in closed form (λ = iω gives two real equations for the two delays; Gu, Niculescu & Chen, J. Math. Anal. Appl. 311 (2005)), ticked on the side where the crossing pair is unstable. The map is coarse in τ_D (its cost is per row, a cold start of the rightmost root in each), the curves are exact. The diagonal τ_P = τ_D is the thesis's one-delay skater (3.4.8), which loses stability at τ = {} s (D-subdivision of (3.4.8)); the map's boundary lies on the curves (docs/controllers.md)."
            , fmt_sig(one, 5)
        ),
        format!(
            "At E.1 itself (τ_P = τ_D = {} s) the delay margin along τ_P, τ_D held, is {} s, and along τ_D, τ_P held, {} s: the velocity path is the critical one. The critical τ_D (the first crossing going up from τ_D = 0, its count checked 0 → 2 either side) stays within {}–{} s for τ_P up to 0.42 s; a faster position path is harmful ({} s at τ_P = 0.1 s against {} s with equal delays), a slightly slower one helps a little ({} s at τ_P = 0.36 s). The same as docs/controllers.md's table, computed here.",
            fmt_sig(e1.tau, 3),
            fmt_sig(mp, 4),
            fmt_sig(md, 4),
            fmt_sig(lo, 4),
            fmt_sig(hi, 4),
            fmt_sig(at(0.1), 4),
            fmt_sig(at(e1.tau), 4),
            fmt_sig(at(0.36), 4),
        ),
    ];
    let mut data = relative(&files, ctx.dir, DATA_FORMAT.ext());
    data.extend(relative(&files, ctx.dir, "csv"));
    data.dedup();
    let stem = &chart.name;
    Ok(Section {
        id: "Beyond: delay plane".into(),
        title:
            "separate reflex delays τ_P, τ_D: the delay plane of case E.1 and its crossing curves"
                .into(),
        text,
        figures: vec![format!("beyond/delay_plane/{stem}.png")],
        data,
        table: Some(table),
        ..Default::default()
    })
}

/// Whether the skater at `p` has a root with Re λ > 0 (or on the axis): the argument
/// principle on D itself, [`distributed::count`] for a kernel, the stability report's
/// count for the fixed delay.
fn unstable(p: &Params) -> Result<bool> {
    p.validate()?;
    if p.kernel == Kernel::Fixed {
        let s = wobble::linear::local_stability(ModelKind::DelayedPd, p)?;
        return Ok(s.unstable_root_count != Some(0));
    }
    let (plant, _, _) = two_delays::skater_plant(p).context("needs s_t > 0")?;
    let law = ControlLaw::of(p)?;
    Ok(distributed::count(&plant, &law)?.unstable() != Some(0))
}

/// Bisection stops when the bracket is this narrow \[s\].
const TAU_TOL: f64 = 1e-6;

/// The smallest mean delay τ in [lo, hi] at which `base` with that τ is not stable, by
/// bisection on the unstable count to [`TAU_TOL`] (`lo` stable, `hi` not, checked).
fn critical_mean_delay(base: &Params, mut lo: f64, mut hi: f64) -> Result<f64> {
    let at = |tau: f64| Params { tau, ..*base };
    if unstable(&at(lo))? || !unstable(&at(hi))? {
        bail!("the critical mean delay is not bracketed by [{lo}, {hi}] s");
    }
    while hi - lo > TAU_TOL {
        let mid = 0.5 * (lo + hi);
        if unstable(&at(mid))? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The critical mean delay of E.1 through gamma kernels of a few orders and uniform
/// windows, against the fixed delay (found both ways: bisection on the count, and the
/// D-subdivision delay margin of (3.4.8)).
fn distributed_delay(e1: &Params) -> Result<Section> {
    let mut table = Table::new(
        "critical_mean_delay",
        &[
            "reflex delay",
            "critical mean delay τ_c (s)",
            "against the fixed delay",
        ],
    );
    // the fixed delay: the D-subdivision margin of (3.4.8), checked by the count either side
    let fixed = wobble::linear::delay_margin(e1)
        .map_err(|a| anyhow::anyhow!("the one-delay margin: {a}"))?;
    let at = |tau: f64| Params { tau, ..*e1 };
    if unstable(&at(fixed - TAU_TOL))? || !unstable(&at(fixed + TAU_TOL))? {
        bail!("the count does not change across the D-subdivision margin {fixed} s of (3.4.8)");
    }
    let mut rows: Vec<(String, Params)> = Vec::new();
    for n in [1.0, 2.0, 5.0, 20.0] {
        let mut p = *e1;
        p.kernel = Kernel::Gamma;
        p.kernel_order = Some(n);
        rows.push((format!("gamma kernel, order n = {n}"), p));
    }
    let mut window = *e1;
    window.kernel = Kernel::Window;
    window.window = Some(0.3);
    rows.push(("uniform window, w = 0.3 s".into(), window));
    let mut found = Vec::new();
    // every kernel's τ_c lies between the fixed delay's and that of gamma order 1 (0.43 s,
    // the widest spread): the bracket [0.3, 0.45] s is checked by the bisection
    for (name, p) in rows {
        let t = critical_mean_delay(&p, 0.3, 0.45)?;
        table.push(vec![
            Val::Text(name.clone()),
            Val::Num(t),
            Val::Text(format!("{:+.1} %", 100.0 * (t / fixed - 1.0))),
        ]);
        found.push(t);
    }
    table.push(vec![
        Val::Text("fixed delay (gamma n → ∞)".into()),
        Val::Num(fixed),
        Val::Text("—".into()),
    ]);
    let all_longer = found.iter().all(|t| *t > fixed);
    let text = vec![
        format!(
            "The PD law through a distributed delay of mean τ, C(λ) = (p + dλ) K(λ): a gamma kernel K = (1 + λτ/n)^(−n) (spread τ/√n) or a uniform window of width w centred on τ, K = e^(−λτ) sinh(λw/2)/(λw/2). Either kernel makes the skater's equation retarded, not neutral: the neutral chain of (3.4.8) disappears (docs/controllers-distributed.md). The critical mean delay τ_c is the smallest τ at which a root reaches the right half-plane, by bisection to 10⁻⁶ s on the argument-principle count of D itself, at Table E.1's gains."
        ),
        format!(
            "The fixed delay's τ_c is the D-subdivision delay margin of (3.4.8), {} s, confirmed by the count 0 below and 2 above it (±{:.0e} s). {} the fixed delay is the most dangerous of the same mean, the gamma kernel the least and the more so the wider its spread (order 1 by {:+.0} %); the symmetric window keeps the phase lag ωτ and only lowers the gain, so it helps little. This is the first-order rule of Bernard & Crauste and Kiss & Krauskopf, which for second-order equations like the skater's is no theorem: here it holds.",
            fmt_sig(fixed, 6),
            TAU_TOL,
            if all_longer { "Every kernel tried tolerates a longer mean delay:" } else { "Not every kernel tolerates a longer mean delay (see the table):" },
            100.0 * (found[0] / fixed - 1.0),
        ),
    ];
    Ok(Section {
        id: "Beyond: distributed delay".into(),
        title: "a reflex delay spread over a gamma kernel or a window against the fixed delay of the same mean".into(),
        text,
        table: Some(table),
        ..Default::default()
    })
}

/// The torque limit M_max of the limited safe-push basin.
const M_MAX: f64 = 3.0;

/// The safe-push basin of E.1 over (V, P) without a torque limit and with |M_c| ≤ M_MAX.
fn torque_limit(ctx: &Ctx, e1: &Params) -> Result<Section> {
    use wobble::basin::{basin_map, BasinOptions};
    let (nx, ny) = if ctx.quick { (4, 3) } else { (5, 4) };
    let quiet = |_: usize, _: usize| {};
    let mut files = Vec::new();
    let mut stats = Vec::new();
    for (limit, stem) in [(None, "unlimited"), (Some(M_MAX), "mmax3")] {
        let mut base = *e1;
        base.M_max = limit;
        let spec = BasinOptions::new(
            ModelKind::DelayedPd,
            base,
            // the box of E.1's stable band (docs/figures/basin_v_p_e1_unlimited.png)
            SweepAxis::new("V", 1.9, 2.14, nx)?,
            SweepAxis::new("P", 46.0, 58.0, ny)?,
        )?;
        let t0 = std::time::Instant::now();
        let map = basin_map(&spec, &quiet)?;
        let meta = crate::basin::metadata(&map, Some("E.1"), t0.elapsed().as_secs_f64());
        let dir = ctx.sub(&format!("beyond/basin_v_p_{stem}"))?;
        let title = match limit {
            None => "safe push σ(0) of case E.1 over V and P, no torque limit".to_string(),
            Some(m) => {
                format!("safe push σ(0) of case E.1 over V and P, torque limit M_max = {m} N m")
            }
        };
        files.extend(crate::basin::write_outputs_as(
            &map,
            &dir,
            &title,
            meta,
            DATA_FORMAT,
        )?);
        let safe: Vec<f64> = map
            .cells
            .iter()
            .map(|c| c.push.safe)
            .filter(|s| *s > 0.0)
            .collect();
        let largest = safe.iter().copied().fold(0.0, f64::max);
        let mut sorted = safe.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
        stats.push((safe.len(), median, largest));
    }
    let ((n0, med0, max0), (n1, med1, max1)) = (stats[0], stats[1]);
    let text = vec![
        format!(
            "A rider's ankles and hips give a bounded torque: |M_c| ≤ M_max clips the PD law (3.4.1). The linear analysis of straight running is unchanged inside the limit (the clip has slope 1 at 0), so the stable region — the lines — is the same in both maps; the safe push σ(0) (the largest push survived for 20 s, scan and bisection of simulations of (3.4.3)) is not. On a coarse {nx} × {ny} grid of V and P at τ = {} s: without a limit the {n0} stable points survive pushes of median {} rad/s, largest {} rad/s; with M_max = {M_MAX} N m ({n1} stable points) median {} rad/s, largest {} rad/s — the push the rider can absorb is set by the torque he can give, not by his gains.",
            fmt_sig(e1.tau, 3),
            fmt_sig(med0, 3),
            fmt_sig(max0, 3),
            fmt_sig(med1, 3),
            fmt_sig(max1, 3),
        ),
        "For a plant with an exponentially unstable mode, a bounded input can return the state only from a bounded region (the null-controllable region of Hu & Lin), which shrinks with the bound; the skateboard follows. docs/controllers.md has the finer maps and the fall probability over V and M_max under a random torque.".into(),
    ];
    Ok(Section {
        id: "Beyond: torque limit".into(),
        title: format!(
            "the safe-push basin of case E.1 with a torque limit M_max = {M_MAX} N m against the unlimited one"
        ),
        text,
        figures: relative(&files, ctx.dir, "png"),
        data: relative(&files, ctx.dir, DATA_FORMAT.ext()),
        ..Default::default()
    })
}

/// The sections of "Beyond the thesis: the skater's own controller".
pub fn own_controller(ctx: &Ctx) -> Result<Vec<Section>> {
    let e1 = cases::get("E.1")?.params;
    Ok(vec![
        delay_plane(ctx, &e1)?,
        distributed_delay(&e1)?,
        torque_limit(ctx, &e1)?,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn num(v: &Val) -> f64 {
        match v {
            Val::Num(x) => *x,
            Val::Text(t) => panic!("a number, not {t}"),
        }
    }

    /// The section's numbers against independent derivations:
    /// - the critical τ_D at τ_P = 0 and 0.36 s (from the crossing curves) against a
    ///   bisection on the two-delay argument-principle count, which knows no curve;
    ///   every row against docs/controllers.md's table (4 digits);
    /// - the gamma kernel of order 1 against the closed form of its cubic: with K =
    ///   1/(1 + λτ), D·(1 + λτ) = τλ³ + (1 + ad)λ² + (sd + ap − gτ)λ + (sp − g), and
    ///   Routh–Hurwitz (a₂a₁ > a₃a₀) gives τ_c = (1 + ad)(sd + ap)/(adg + sp); the orders
    ///   1 < 2 < 5 < 20 decrease towards the fixed delay's τ_c, which is the D-subdivision
    ///   margin 0.333176 s of (3.4.8) (docs/controllers-distributed.md);
    /// - the torque limit: the largest safe push without a limit above 0.2 rad/s and with
    ///   M_max = 3 N m below 0.1 rad/s (docs/controllers.md's finer 31 × 26 maps: 0.357 and
    ///   0.088 rad/s).
    #[test]
    fn the_controller_sections_agree_with_independent_derivations() {
        let dir = tempfile::tempdir().unwrap();
        let ctx = Ctx {
            dir: dir.path(),
            quick: true,
        };
        let secs = own_controller(&ctx).unwrap();
        assert_eq!(secs.len(), 3);
        let e1 = cases::get("E.1").unwrap().params;
        // the delay plane
        let plane = secs[0].table.as_ref().unwrap();
        let docs = [
            (0.0, 0.3303),
            (0.1, 0.2966),
            (0.2, 0.3018),
            (0.294, 0.3241),
            (0.36, 0.3362),
            (0.42, 0.2729),
        ];
        assert_eq!(plane.rows.len(), docs.len());
        for (row, (tp, td)) in plane.rows.iter().zip(docs) {
            assert_eq!(num(&row[0]), tp);
            assert!((num(&row[1]) - td).abs() < 6e-5, "{tp}: {}", num(&row[1]));
        }
        let count_stable = |tp: f64, td: f64| {
            let mut q = e1;
            q.set("tau_P", tp).unwrap();
            q.set("tau_D", td).unwrap();
            two_delays::two_delay_quasi_polynomial(&q)
                .unwrap()
                .count_unstable()
                .unwrap()
                .unstable()
                == Some(0)
        };
        for (k, tp) in [(0, 0.0), (4, 0.36)] {
            let (mut lo, mut hi) = (0.0, 0.6);
            assert!(count_stable(tp, lo) && !count_stable(tp, hi));
            while hi - lo > 1e-8 {
                let mid = 0.5 * (lo + hi);
                if count_stable(tp, mid) {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let curve = num(&plane.rows[k][1]);
            assert!((curve - lo).abs() < 1e-6, "τ_P = {tp}: {curve} vs {lo}");
        }
        assert!(dir
            .path()
            .join(&secs[0].figures[0])
            .metadata()
            .is_ok_and(|m| m.len() > 10_000));
        // the distributed delay
        let t = secs[1].table.as_ref().unwrap();
        let tc: Vec<f64> = t.rows.iter().map(|r| num(&r[1])).collect();
        let (plant, p, d) = two_delays::skater_plant(&e1).unwrap();
        let (g, s, a) = (plant.g, plant.s, plant.a);
        let cubic = (1.0 + a * d) * (s * d + a * p) / (a * d * g + s * p);
        // the bisection's bracket is TAU_TOL = 1e-6 s wide, its midpoint within 5e-7 s
        assert!((tc[0] - cubic).abs() < 5.1e-7, "{} vs {cubic}", tc[0]);
        let fixed = *tc.last().unwrap();
        assert!((fixed - 0.333176).abs() < 1e-6);
        assert!(tc[..4].windows(2).all(|w| w[0] > w[1]) && tc[3] > fixed);
        // the window of 0.3 s: 0.34514 s (the example own_controller, a bisection to 1e-7 s
        // on the stability report's count, docs/controllers-distributed.md)
        assert!((tc[4] - 0.34514).abs() < 6e-6, "{}", tc[4]);
        // gamma orders 1, 2, 5, 20: 0.42711, 0.39828, 0.36739, 0.34298 s (the same example)
        for (t, want) in tc.iter().zip([0.42711, 0.39828, 0.36739, 0.34298]) {
            assert!((t - want).abs() < 6e-6, "{t} vs {want}");
        }
        // the torque limit
        let largest = |stem: &str| {
            let j: serde_json::Value = serde_json::from_slice(
                &std::fs::read(
                    dir.path()
                        .join(format!("beyond/basin_v_p_{stem}/basin.json")),
                )
                .unwrap(),
            )
            .unwrap();
            j["largest_safe_push"]["safe_push"].as_f64().unwrap()
        };
        let (free, limited) = (largest("unlimited"), largest("mmax3"));
        assert!(
            free > 0.2 && limited > 0.0 && limited < 0.1,
            "{free} {limited}"
        );
        assert_eq!(secs[2].figures.len(), 2);
    }
}
