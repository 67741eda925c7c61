//! The outputs of a disturbed ensemble (`ensemble.csv/.json`, the survival figure) and of
//! a fall-probability map (`fallmap.csv/.json`, the heatmap), from [`wobble::noise`].

use crate::charts::axis_label;
use crate::output::csv_bytes;
use anyhow::Result;
use serde_json::{json, Value};
use wobble::noise::{linear_variance, Ensemble, EnsembleOptions, FallMap};
use wobble::ModelKind;
use wobble_plot::{Color, Colormap, Contour, Dash, Figure, Grid, Heatmap, LegendPos, Line, Panel};

/// ensemble.json: the ensemble with its settings, the linear-response prediction for the
/// delayed skater with the parameters' law ([`linear_variance`]: D of (3.4.8), the
/// two-delay or the window's D; none with a user law or the gamma kernel) and notes (no timings, so the same seed gives the same
/// bytes); `case` is the thesis case the parameters came from, if any.
pub fn json(spec: &EnsembleOptions, e: &Ensemble, case: Option<&str>) -> Value {
    let lin = (spec.model == ModelKind::DelayedPd && spec.law.is_none())
        .then(|| linear_variance(&spec.params, spec.disturbance))
        .flatten();
    json!({
        "command": "ensemble",
        "wobble_version": wobble::sweep::VERSION,
        "model": spec.model.name(),
        "case": case,
        "params": spec.params,
        "noise": {"q": spec.disturbance.q, "tau_noise": spec.disturbance.tau_noise,
                  "kind": if spec.disturbance.is_coloured() { "ornstein-uhlenbeck" } else { "white" }},
        "runs": e.runs,
        "t_end": spec.t_end,
        "dt": e.h,
        "dt_requested": spec.h,
        "scheme": spec.scheme.name(),
        "seed": spec.seed,
        "falls": e.falls,
        "failures": e.failures,
        "fall_probability": e.fall_probability,
        "fall_probability_undefined": e.undefined(),
        "survival": e.survival,
        "stationary": e.stationary,
        "linear_prediction": lin,
        "fall_times": e.fall_times,
        "steps": e.steps,
        "notes": {
            "fall_probability": "falls within t_end / (runs − failures), Wilson 95 % score interval",
            "stationary": "time averages over [t_end/2, t_end] of the surviving runs, across runs; se by the delta method",
            "linear_prediction": "q²/2π ∫|1/D(iω)|² S(ω) dω with D the law's characteristic function ((3.4.8); the two-delay one with separate delays, the window's with the window; none for the gamma kernel): the small-noise limit",
        },
    })
}

/// ensemble.csv: the survival curve, columns t \[s\] and S.
pub fn survival_csv(e: &Ensemble) -> Result<Vec<u8>> {
    csv_bytes(&["t", "S"], &[&e.survival.t, &e.survival.s])
}

/// The survival curve S(t) (fraction of runs not fallen by t) with the fall probability
/// and its Wilson interval in the title.
pub fn survival_figure(spec: &EnsembleOptions, e: &Ensemble) -> Figure {
    let p = &e.fall_probability;
    // A figure title (it wraps when long, e.g. with τ_n; issue 20's frame check).
    // numbers as messages print them (q = 1e300 had 301 digits in the title)
    let num = wobble::fmt::num;
    let title = format!(
        "{} runs, q = {} rad s^-3/2{}: P(fall within {} s) = {}",
        e.runs,
        num(spec.disturbance.q),
        if spec.disturbance.is_coloured() {
            format!(", τ_n = {} s", num(spec.disturbance.tau_noise))
        } else {
            String::new()
        },
        num(spec.t_end),
        if e.undefined().is_some() {
            "undefined (every run failed)".to_string()
        } else {
            format!("{:.3} [{:.3}, {:.3}]", p.estimate, p.ci_low, p.ci_high)
        }
    );
    let panel = Panel::new()
        .x_label("t (s)")
        .y_label("survival S(t)")
        .x_range(0.0, spec.t_end)
        .y_range(0.0, 1.02)
        .legend(LegendPos::BottomLeft)
        .line(
            Line::new(e.survival.t.clone(), e.survival.s.clone())
                .color(Color::BLUE)
                .label("fraction not fallen"),
        );
    Figure::single(panel).size(1100, 700).title(title)
}

/// fallmap.csv: one row per map point (x fastest): indices, axis values, the fall
/// probability with its interval, falls, failures, median fall time, var φ and the
/// linear spectral abscissa.
pub fn map_csv(map: &FallMap) -> Result<Vec<u8>> {
    let s = &map.spec;
    let col = |f: &dyn Fn(&wobble::noise::FallCell) -> f64| -> Vec<f64> {
        map.cells.iter().map(f).collect()
    };
    let cols = [
        col(&|c| c.i as f64),
        col(&|c| c.j as f64),
        col(&|c| c.x),
        col(&|c| c.y),
        col(&|c| c.fall_probability.estimate),
        col(&|c| c.fall_probability.ci_low),
        col(&|c| c.fall_probability.ci_high),
        col(&|c| c.falls as f64),
        col(&|c| c.failures as f64),
        col(&|c| c.median_fall_time.unwrap_or(f64::NAN)),
        col(&|c| c.var_phi.unwrap_or(f64::NAN)),
        col(&|c| c.abscissa),
    ];
    let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
    csv_bytes(
        &[
            "i",
            "j",
            &s.x.key,
            &s.y.key,
            "fall_probability",
            "ci_low",
            "ci_high",
            "falls",
            "failures",
            "median_fall_time",
            "var_phi",
            "abscissa",
        ],
        &refs,
    )
}

/// The fall-probability heatmap with the P = 0.5 contour and the linear stability
/// boundary (spectral abscissa 0) dashed over it.
pub fn map_figure(map: &FallMap) -> Result<Figure> {
    let s = &map.spec;
    let (nx, ny) = (s.x.points, s.y.points);
    let e = &s.ensemble;
    let mut panel = Panel::new()
        .title(format!(
            "P(fall within {} s), q = {} rad s^-3/2, {} runs per point",
            e.t_end, e.disturbance.q, e.runs
        ))
        .x_label(axis_label(&s.x.key))
        .y_label(axis_label(&s.y.key))
        .x_range(s.x.min, s.x.max)
        .y_range(s.y.min, s.y.max)
        .legend(LegendPos::TopRight);
    if nx >= 2 && ny >= 2 {
        let v: Vec<f64> = map
            .cells
            .iter()
            .map(|c| c.fall_probability.estimate)
            .collect();
        let g = Grid::new((s.x.min, s.x.max), (s.y.min, s.y.max), nx, ny, v)?;
        let ab: Vec<f64> = map.cells.iter().map(|c| c.abscissa).collect();
        let ag = Grid::new((s.x.min, s.x.max), (s.y.min, s.y.max), nx, ny, ab)?;
        panel = panel
            .heatmap(
                Heatmap::new(g.clone())
                    .colormap(Colormap::Viridis)
                    .limits(0.0, 1.0)
                    .colorbar("fall probability"),
            )
            .contour(
                Contour::new(g, vec![0.5])
                    .color(Color::BLACK)
                    .width(2.0)
                    .label("P = 0.5"),
            )
            .contour(
                Contour::new(ag, vec![0.0])
                    .color(Color::VERMILLION)
                    .dash(Dash::Dashed)
                    .width(2.0)
                    .label("linear stability boundary"),
            );
    }
    Ok(Figure::single(panel).size(1100, 780))
}

/// fallmap.json: the map's settings and its cells; `case` as in [`json()`].
pub fn map_json(map: &FallMap, case: Option<&str>) -> Value {
    let s = &map.spec;
    json!({
        "command": "ensemble",
        "mode": "map",
        "wobble_version": wobble::sweep::VERSION,
        "model": s.ensemble.model.name(),
        "case": case,
        "base_params": s.ensemble.params,
        "noise": {"q": s.ensemble.disturbance.q, "tau_noise": s.ensemble.disturbance.tau_noise},
        "runs": s.ensemble.runs,
        "t_end": s.ensemble.t_end,
        "dt_requested": s.ensemble.h,
        "scheme": s.ensemble.scheme.name(),
        "seed": s.ensemble.seed,
        "x": s.x,
        "y": s.y,
        "points": map.cells.len(),
        "random_streams": "common random numbers: every point uses the streams (seed, run index)",
        "cells": map.cells,
    })
}
