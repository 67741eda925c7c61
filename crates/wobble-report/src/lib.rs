//! Figures, files and the report of wobble: everything between a result of the `wobble`
//! library and what a reader sees.
//!
//! Each module turns one kind of result into its outputs — a [`wobble_plot::Figure`],
//! CSV tables, JSON metadata — and writes them whole or not at all ([`output`]):
//!
//! | module | from | to |
//! |---|---|---|
//! | [`charts`] | stability sweeps and closed forms | Figs 2.4, 3.3–3.11, any two-parameter chart |
//! | [`portraits`] | equilibria, domains, phase trajectories | Figs 2.6–2.8, B.1, B.2 |
//! | [`simulation`] | a [`wobble::simulate::Simulation`] | the 2 × 2 panels of Appendices A, C, D, E |
//! | [`basin`], [`amplitude`] | safe-push maps, amplitude sweeps | heatmap, forward/backward figure |
//! | [`ensemble`] | disturbed ensembles, fall-probability maps | survival curve, heatmap |
//! | [`orbits`], [`bifurcation`] | periodic-orbit and equilibrium continuation | bifurcation diagrams, profiles |
//! | [`equilibria`], [`stability`] | equilibria, linear stability | rows and JSON |
//! | [`reproduce`] | all of the above on the thesis's parameters | `index.html` + `summary.json` |
//!
//! The builders return data (figures, tables, [`compare::Comparison`]s) and are unit tested
//! on what they draw and compare; the `wobble` binary only parses, calls and prints.
#![warn(missing_docs)]

pub mod amplitude;
pub mod basin;
pub mod bifurcation;
pub mod charts;
pub mod columnar;
pub mod compare;
pub mod design;
pub mod ensemble;
pub mod equilibria;
pub mod hopf;
pub mod orbits;
pub mod output;
pub mod portraits;
pub mod reproduce;
pub mod simulation;
pub mod stability;
