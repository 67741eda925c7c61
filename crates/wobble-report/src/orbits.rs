//! The outputs of a periodic-orbit continuation: `branch.csv`, `hopf.csv`, `profiles.csv`, the bifurcation diagram and the orbit profiles.

use crate::output::{csv_bytes, for_display, prepare_dir, write_file};
use anyhow::{Context, Result};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use wobble::orbits::{
    solve_orbit, Continuation, ContinuationParameter, Criticality, Floquet, Orbit, OrbitBranch,
    OrbitOptions,
};
use wobble_plot::{
    save, Color, Dash, Figure, Format, LegendPos, Line, Marker, Panel, RefLine, Scatter,
};

/// `supercritical`, `subcritical` or `undetermined`.
pub fn criticality_name(c: Criticality) -> &'static str {
    match c {
        Criticality::Supercritical => "supercritical",
        Criticality::Subcritical => "subcritical",
        Criticality::Undetermined => "undetermined",
    }
}

/// One branch of periodic orbits as JSON: Hopf point, verdict, extent, events, stop.
pub fn branch_json(b: &OrbitBranch) -> Value {
    let stable: Vec<bool> = b.points.iter().filter_map(|p| p.stable()).collect();
    let amp = b.points.iter().map(|p| p.amplitude()).fold(0.0, f64::max);
    json!({
        "hopf": b.hopf,
        "criticality": criticality_name(b.verdict.criticality),
        "verdict": b.verdict,
        "points": b.points.len(),
        "stable_points": stable.iter().filter(|s| **s).count(),
        "max_amplitude": amp,
        "range_of_parameter": b.points.first().map(|_| [
            b.points.iter().map(|p| p.value).fold(f64::INFINITY, f64::min),
            b.points.iter().map(|p| p.value).fold(f64::NEG_INFINITY, f64::max),
        ]),
        "max_trivial_multiplier_error": b.points.iter()
            .filter_map(|p| p.floquet.as_ref().map(|f| f.trivial_error))
            .fold(0.0, f64::max),
        "max_collocation_residual": b.points.iter().map(|p| p.orbit.residual).fold(0.0, f64::max),
        "events": b.events.iter().map(|e| json!({
            "kind": e.kind,
            "description": e.kind.label(),
            "value": e.value,
            "amplitude": e.amplitude,
            "becomes_stable": e.becomes_stable,
        })).collect::<Vec<_>>(),
        "stop": b.stop,
        "stop_message": b.stop.to_string(),
    })
}

/// Runs of equal stability, for solid/dashed drawing.
fn runs(b: &OrbitBranch) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    // the branch starts on the Hopf point, at zero amplitude; between it and the first
    // orbit the drawing follows the square-root law A ∝ √|Δparam| (tests/all/orbits.rs)
    let mut prev = (b.hopf.value, 0.0);
    if let Some(p1) = b.points.first() {
        let s = p1.stable().unwrap_or(false);
        let pts: Vec<(f64, f64)> = (0..=12)
            .map(|i| {
                let f = (i as f64 / 12.0).powi(2);
                (
                    b.hopf.value + f * (p1.value - b.hopf.value),
                    p1.amplitude() * f.sqrt(),
                )
            })
            .collect();
        prev = *pts.last().unwrap_or(&prev);
        out.push((s, pts));
    }
    for p in b.points.iter().skip(1) {
        let s = p.stable().unwrap_or(false);
        let xy = (p.value, p.amplitude());
        match out.last_mut() {
            Some((st, pts)) if *st == s => pts.push(xy),
            _ => out.push((s, vec![prev, xy])),
        }
        prev = xy;
    }
    out
}

fn bifurcation_figure(
    c: &Continuation,
    param: ContinuationParameter,
    base_value: f64,
    title: &str,
) -> Figure {
    let mut panel = Panel::new()
        .title("branches of periodic orbits")
        .x_label(format!("{} [{}]", param.key(), param.unit()))
        .y_label("amplitude max |φ| [rad]")
        .legend(LegendPos::Outside);
    // the equilibrium φ = 0, stable solid / unstable dashed, from the scan's roots
    let mut eq_runs: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for (v, z) in &c.scan.samples {
        let Some(z) = z else { continue };
        let s = z.re < 0.0;
        match eq_runs.last_mut() {
            Some((st, pts)) if *st == s => pts.push((*v, 0.0)),
            _ => {
                let start = eq_runs.last().and_then(|(_, p)| p.last().copied());
                let mut pts: Vec<(f64, f64)> = start.into_iter().collect();
                pts.push((*v, 0.0));
                eq_runs.push((s, pts));
            }
        }
    }
    let (mut eq_s, mut eq_u, mut br_s, mut br_u) = (false, false, false, false);
    for (s, pts) in eq_runs {
        let mut l = Line::from_points(&pts).color(Color::BLACK).width(2.5);
        if s {
            if !eq_s {
                l = l.label("equilibrium, stable");
                eq_s = true;
            }
        } else {
            l = l.dash(Dash::Dashed);
            if !eq_u {
                l = l.label("equilibrium, unstable");
                eq_u = true;
            }
        }
        panel = panel.line(l);
    }
    for b in &c.branches {
        for (s, pts) in runs(b) {
            let mut l = Line::from_points(&pts).color(Color::BLUE).width(3.0);
            if s {
                if !br_s {
                    l = l.label("orbit, stable");
                    br_s = true;
                }
            } else {
                l = l.color(Color::VERMILLION).dash(Dash::Dashed);
                if !br_u {
                    l = l.label("orbit, unstable");
                    br_u = true;
                }
            }
            panel = panel.line(l);
        }
    }
    let ev: Vec<(f64, f64)> = c
        .branches
        .iter()
        .flat_map(|b| b.events.iter().map(|e| (e.value, e.amplitude)))
        .collect();
    if !ev.is_empty() {
        panel = panel.scatter(
            Scatter::new(ev)
                .marker(Marker::OpenSquare)
                .size(14.0)
                .color(Color::BLACK)
                .label("fold / multiplier on the unit circle"),
        );
    }
    // static losses of stability (a real root crosses 0, the saddle-node line P = P_SN of
    // (3.4.11)), located between scan samples by linear interpolation of Re λ
    let sn: Vec<(f64, f64)> = c
        .scan
        .samples
        .windows(2)
        .filter_map(|w| {
            let ((va, Some(za)), (vb, Some(zb))) = (w[0], w[1]) else {
                return None;
            };
            let real = |im: f64| im.abs() < 1e-8;
            ((za.re < 0.0) != (zb.re < 0.0) && (real(za.im) || real(zb.im)))
                .then(|| (va + (vb - va) * za.re / (za.re - zb.re), 0.0))
        })
        .collect();
    if !sn.is_empty() {
        panel = panel.scatter(
            Scatter::new(sn)
                .marker(Marker::Triangle)
                .size(14.0)
                .color(Color::ORANGE)
                .label("static loss (real root, P = P_{SN})"),
        );
    }
    let hopf: Vec<(f64, f64)> = c.branches.iter().map(|b| (b.hopf.value, 0.0)).collect();
    if !hopf.is_empty() {
        panel = panel.scatter(
            Scatter::new(hopf)
                .marker(Marker::Diamond)
                .size(14.0)
                .color(Color::GREEN)
                .label("Hopf point"),
        );
    }
    panel = panel.ref_line(
        RefLine::vertical(base_value)
            .color(Color::GREY)
            .dash(Dash::Dotted)
            .label(format!("{} = {} (given)", param.key(), base_value)),
    );
    for (a, b) in &c.scan.neutral_unstable {
        panel = panel.ref_line(
            RefLine::vertical(*a)
                .color(Color::PURPLE)
                .dash(Dash::DashDot)
                .label(format!("|d̃| ≥ 1 from {a:.4} to {b:.4}")),
        );
    }
    Figure::single(panel).title(title).size(1500, 750)
}

fn profile_line(o: &Orbit, color: Color, width: f64, label: String, stable: Option<bool>) -> Line {
    let s = o.sample(400);
    let mut l = Line::new(
        s.iter().map(|q| q.0).collect::<Vec<_>>(),
        s.iter().map(|q| q.1).collect::<Vec<_>>(),
    )
    .color(color)
    .width(width)
    .label(label);
    if stable == Some(false) {
        l = l.dash(Dash::Dashed);
    }
    l
}

fn profile_figure(
    c: &Continuation,
    param: ContinuationParameter,
    base_value: f64,
    at_base: Option<&(Orbit, Option<Floquet>)>,
    title: &str,
) -> Option<Figure> {
    let pts: Vec<_> = c.branches.iter().flat_map(|b| b.points.iter()).collect();
    if pts.is_empty() {
        return None;
    }
    let mut panel = Panel::new()
        .title("orbit profiles φ(t) over one period (dashed: unstable)")
        .x_label("t [s]")
        .y_label("φ [rad]")
        .legend(LegendPos::Outside)
        .ref_line(RefLine::horizontal(0.0).color(Color::GREY));
    // up to four orbits spread over the amplitudes of the branch
    let a_max = pts.iter().map(|p| p.amplitude()).fold(0.0, f64::max);
    let a_base = at_base.map(|(o, _)| o.amplitude);
    let mut chosen: Vec<usize> = Vec::new();
    for frac in [0.25, 0.5, 0.75, 1.0] {
        let target = frac * a_max;
        let i = (0..pts.len())
            .min_by(|&i, &j| {
                (pts[i].amplitude() - target)
                    .abs()
                    .partial_cmp(&(pts[j].amplitude() - target).abs())
                    .unwrap()
            })
            .unwrap_or(0);
        let clash = a_base.is_some_and(|a| (pts[i].amplitude() - a).abs() < 0.1 * a_max);
        if !chosen.contains(&i) && !clash {
            chosen.push(i);
        }
    }
    let colors = [Color::SKY_BLUE, Color::ORANGE, Color::GREEN, Color::PURPLE];
    for (j, &i) in chosen.iter().enumerate() {
        let p = pts[i];
        let label = format!("{} = {:.3}, T = {:.3} s", param.key(), p.value, p.period());
        panel = panel.line(profile_line(
            &p.orbit,
            colors[j % 4],
            2.0,
            label,
            p.stable(),
        ));
    }
    if let Some((o, f)) = at_base {
        let label = format!(
            "{} = {} (given), T = {:.3} s",
            param.key(),
            base_value,
            o.period
        );
        panel = panel.line(profile_line(
            o,
            Color::BLUE,
            3.5,
            label,
            f.as_ref().map(|f| f.stable),
        ));
    }
    Some(Figure::single(panel).title(title).size(1500, 700))
}

/// Write `branch.csv`, `hopf.csv`, `profiles.csv`, the bifurcation diagram and the orbit
/// profiles (SVG and PNG) into `dir`; returns the files.
pub fn write_outputs(
    c: &Continuation,
    param: ContinuationParameter,
    base_value: f64,
    at_base: Option<&(Orbit, Option<Floquet>)>,
    dir: &Path,
    title: &str,
) -> Result<Vec<PathBuf>> {
    let dir = prepare_dir(dir)?;
    let mut written = Vec::new();
    let (mut bi, mut val, mut amp, mut per, mut mu, mut st, mut triv, mut res) = (
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
    );
    for (i, b) in c.branches.iter().enumerate() {
        for p in &b.points {
            bi.push(i as f64);
            val.push(p.value);
            amp.push(p.amplitude());
            per.push(p.period());
            mu.push(p.floquet.as_ref().map_or(f64::NAN, |f| f.max_nontrivial));
            st.push(p.stable().map_or(f64::NAN, |s| if s { 1.0 } else { 0.0 }));
            triv.push(p.floquet.as_ref().map_or(f64::NAN, |f| f.trivial_error));
            res.push(p.orbit.residual);
        }
    }
    let key = param.key();
    let csv = dir.join("branch.csv");
    write_file(
        &csv,
        &csv_bytes(
            &[
                "branch",
                key,
                "amplitude",
                "period",
                "max_abs_multiplier",
                "stable",
                "trivial_multiplier_error",
                "residual",
            ],
            &[&bi, &val, &amp, &per, &mu, &st, &triv, &res],
        )?,
    )?;
    written.push(csv);
    let h = &c.branches;
    let col = |f: &dyn Fn(&OrbitBranch) -> f64| h.iter().map(f).collect::<Vec<f64>>();
    let hcsv = dir.join("hopf.csv");
    write_file(
        &hcsv,
        &csv_bytes(
            &[
                "branch",
                key,
                "omega",
                "period",
                "crossing_speed",
                "d_tilde",
                "supercritical",
            ],
            &[
                &(0..h.len()).map(|i| i as f64).collect::<Vec<_>>(),
                &col(&|b| b.hopf.value),
                &col(&|b| b.hopf.omega),
                &col(&|b| b.hopf.period),
                &col(&|b| b.hopf.crossing_speed),
                &col(&|b| b.hopf.d_tilde),
                &col(&|b| match b.verdict.criticality {
                    Criticality::Supercritical => 1.0,
                    Criticality::Subcritical => 0.0,
                    Criticality::Undetermined => f64::NAN,
                }),
            ],
        )?,
    )?;
    written.push(hcsv);
    // the profile of every orbit: t and φ over one period, 101 samples each
    let (mut pb, mut pv, mut pt, mut pp) = (vec![], vec![], vec![], vec![]);
    for (i, b) in c.branches.iter().enumerate() {
        for p in &b.points {
            for (t, phi, _) in p.orbit.sample(101) {
                pb.push(i as f64);
                pv.push(p.value);
                pt.push(t);
                pp.push(phi);
            }
        }
    }
    let pcsv = dir.join("profiles.csv");
    write_file(
        &pcsv,
        &csv_bytes(&["branch", key, "t", "phi"], &[&pb, &pv, &pt, &pp])?,
    )?;
    written.push(pcsv);
    let fig = bifurcation_figure(c, param, base_value, title);
    written
        .extend(save(&for_display(&fig), dir.join("bifurcation"), Format::Both).context("figure")?);
    if let Some(fig) = profile_figure(c, param, base_value, at_base, title) {
        written
            .extend(save(&for_display(&fig), dir.join("profile"), Format::Both).context("figure")?);
    }
    Ok(written)
}

/// Solve for the orbit at `params` itself (fixed parameter) from the branch point nearest
/// to its value, if a branch covers that value.
pub fn orbit_at(
    c: &Continuation,
    params: &wobble::Params,
    value: f64,
    opts: &OrbitOptions,
) -> Option<(Orbit, Option<Floquet>)> {
    let b = c.branches.iter().find(|b| {
        let lo = b
            .points
            .iter()
            .map(|p| p.value)
            .fold(f64::INFINITY, f64::min);
        let hi = b
            .points
            .iter()
            .map(|p| p.value)
            .fold(f64::NEG_INFINITY, f64::max);
        value >= lo.min(b.hopf.value) && value <= hi.max(b.hopf.value)
    })?;
    let near = b.points.iter().min_by(|x, y| {
        (x.value - value)
            .abs()
            .partial_cmp(&(y.value - value).abs())
            .unwrap()
    })?;
    let o = solve_orbit(params, &near.orbit.phi, near.period(), opts).ok()?;
    let f = o.floquet(opts).ok();
    Some((o, f))
}
