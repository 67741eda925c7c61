//! The outputs of an amplitude sweep: `amplitude.csv`, the forward/backward figure and the JSON metadata.

use crate::charts::axis_label;
use crate::columnar::write_csv_figure_json;
use crate::output::csv_num;
use anyhow::Result;
use serde_json::json;
use std::path::{Path, PathBuf};
use wobble::amplitude::{AmplitudePoint, AmplitudeSweep, CrossingKind, Steady, SweepDirection};
use wobble_plot::{Color, Dash, Figure, LegendPos, Line, Marker, Panel, RefLine, Scatter};

/// amplitude.csv: one row per run, forward first (increasing), then backward (in the
/// order run, decreasing).
pub fn csv(s: &AmplitudeSweep) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "direction",
        "index",
        s.spec.axis.key.as_str(),
        "state",
        "amplitude",
        "previous_window",
        "period",
        "fall_time",
        "time",
        "continued",
        "kicked",
        "verdict",
        "d_tilde",
        "neutral_unstable",
    ])?;
    let num = csv_num;
    for (dir, pts) in [
        (SweepDirection::Forward, &s.forward),
        (SweepDirection::Backward, &s.backward),
    ] {
        for p in pts.iter() {
            let fall = match p.steady {
                Steady::Fell { t } => t,
                _ => f64::NAN,
            };
            w.write_record([
                dir.name().to_string(),
                p.index.to_string(),
                num(p.value),
                p.steady.name().to_string(),
                num(p.steady.amplitude()),
                num(p.previous),
                num(p.period),
                num(fall),
                num(p.time),
                (p.continued as u8).to_string(),
                (p.kicked as u8).to_string(),
                p.verdict.map_or("undecided", |v| v.name()).to_string(),
                num(p.d_tilde),
                ((p.d_tilde.abs() >= 1.0) as u8).to_string(),
            ])?;
        }
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
}

/// A linear crossing (saddle-node, Hopf) in words.
pub fn crossing_text(k: &CrossingKind) -> String {
    match k {
        CrossingKind::SaddleNode => "saddle-node".into(),
        CrossingKind::Hopf { omega } if omega.is_finite() => {
            format!("Hopf (2π/ω = {:.2} s)", 2.0 * std::f64::consts::PI / omega)
        }
        CrossingKind::Hopf { .. } => "Hopf".into(),
        CrossingKind::Neutral => "|d̃| = 1".into(),
        other => format!("{other:?}"),
    }
}

/// Amplitude against the parameter: forward filled, backward open; falls as crosses on a
/// line above the largest amplitude; the linear crossings as vertical lines.
pub fn figure(s: &AmplitudeSweep, title: &str) -> Figure {
    let key = &s.spec.axis.key;
    let all = s.forward.iter().chain(s.backward.iter());
    let top = all
        .clone()
        .map(|p| p.steady.amplitude())
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    let top = if top > 0.0 { top } else { 0.1 };
    let fall_y = 1.12 * top;
    let mut panel = Panel::new()
        .title(title)
        .x_label(axis_label(key))
        .y_label("amplitude max |φ| (rad)")
        .x_range(s.spec.axis.min, s.spec.axis.max)
        .y_range(0.0, 1.2 * top)
        .legend(LegendPos::Outside);
    let series = |pts: &[AmplitudePoint], fell: bool| -> (Vec<f64>, Vec<f64>) {
        let mut v: Vec<&AmplitudePoint> = pts
            .iter()
            .filter(|p| matches!(p.steady, Steady::Fell { .. } | Steady::Failed { .. }) == fell)
            .collect();
        v.sort_by(|a, b| a.value.total_cmp(&b.value));
        let x = v.iter().map(|p| p.value).collect();
        let y = v
            .iter()
            .map(|p| if fell { fall_y } else { p.steady.amplitude() })
            .collect();
        (x, y)
    };
    let (fx, fy) = series(&s.forward, false);
    let (bx, by) = series(&s.backward, false);
    panel = panel
        .line(
            Line::new(fx.clone(), fy.clone())
                .color(Color::BLUE)
                .width(1.5),
        )
        .line(
            Line::new(bx.clone(), by.clone())
                .color(Color::VERMILLION)
                .width(1.5)
                .dash(Dash::Dashed),
        )
        .scatter(
            Scatter::xy(&bx, &by)
                .marker(Marker::OpenCircle)
                .size(7.0)
                .color(Color::VERMILLION)
                .label("backward (decreasing)"),
        )
        .scatter(
            Scatter::xy(&fx, &fy)
                .marker(Marker::FilledCircle)
                .size(3.5)
                .color(Color::BLUE)
                .label("forward (increasing)"),
        );
    let (ffx, ffy) = series(&s.forward, true);
    let (bfx, bfy) = series(&s.backward, true);
    if !ffx.is_empty() || !bfx.is_empty() {
        panel = panel
            .scatter(
                Scatter::xy(&bfx, &bfy)
                    .marker(Marker::OpenSquare)
                    .size(7.0)
                    .color(Color::VERMILLION)
                    .label("fell, backward (drawn on top)"),
            )
            .scatter(
                Scatter::xy(&ffx, &ffy)
                    .marker(Marker::Cross)
                    .size(5.0)
                    .color(Color::BLUE)
                    .label("fell, forward (drawn on top)"),
            );
    }
    let transient: Vec<(f64, f64)> = s
        .forward
        .iter()
        .chain(s.backward.iter())
        .filter(|p| matches!(p.steady, Steady::Transient { .. }))
        .map(|p| (p.value, p.steady.amplitude()))
        .collect();
    if !transient.is_empty() {
        panel = panel.scatter(
            Scatter::new(transient)
                .marker(Marker::Triangle)
                .size(6.0)
                .color(Color::GREEN)
                .label("not settled by max-time"),
        );
    }
    for c in &s.crossings {
        let color = match c.kind {
            CrossingKind::SaddleNode => Color::BLACK,
            CrossingKind::Hopf { .. } => Color::PURPLE,
            CrossingKind::Neutral => Color::ORANGE,
            _ => Color::GREY,
        };
        panel = panel.ref_line(
            RefLine::vertical(c.value)
                .color(color)
                .dash(Dash::DashDot)
                .width(1.5)
                .label(format!(
                    "linear {}: {key} = {:.3}",
                    crossing_text(&c.kind),
                    c.value
                )),
        );
    }
    Figure::single(panel).size(1450, 650)
}

/// The metadata of a sweep.
pub fn metadata(s: &AmplitudeSweep, case: Option<&str>, seconds: f64) -> serde_json::Value {
    let hyst: Vec<serde_json::Value> = s
        .hysteresis()
        .iter()
        .map(|(v, f, b)| {
            json!({
                "value": v,
                "forward": f.name(),
                "forward_amplitude": f.amplitude(),
                "backward": b.name(),
                "backward_amplitude": b.amplitude(),
            })
        })
        .collect();
    json!({
        "command": "amplitude",
        "wobble_version": wobble::sweep::VERSION,
        "model": s.spec.model.name(),
        "case": case,
        "base_params": s.spec.base,
        "axis": s.spec.axis,
        "settle": s.spec.settle,
        "history": "each run continues from the previous run's final state, with the previous run's last τ seconds (dense output; the longest lag's with several, max(τ_P, τ_D) or τ + w/2) as its history; the first run and the run after a fall start from the base initial conditions with the straight-line history of Appendix E",
        "linear_crossings": s.crossings,
        "forward_backward_differ": hyst,
        "elapsed_seconds": seconds,
        "warnings": s.warnings,
    })
}

/// Write the outputs; returns the files.
pub fn write_outputs(
    s: &AmplitudeSweep,
    dir: &Path,
    title: &str,
    meta: serde_json::Value,
) -> Result<Vec<PathBuf>> {
    write_csv_figure_json(dir, "amplitude", &csv(s)?, &figure(s, title), meta)
}
