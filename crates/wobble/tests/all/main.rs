//! Every integration test of `wobble` in one test binary, so the crate and its dependencies
//! are linked once rather than once per file. Each `tests/all/<name>.rs` is a module
//! (a file that was `tests/<name>.rs`); a new test file is `tests/all/<name>.rs` plus a
//! `mod <name>;` line below. One module alone: `cargo test -p wobble --test all -- <name>::`
//! (or `cargo nextest run -p wobble -E 'test(/^<name>::/)'`).

mod common;

mod amplitude_controllers;
mod basin;
mod basin_amplitude;
mod basin_separate;
mod basin_warm;
mod chart_numerics;
mod controller;
mod damped_trucks;
mod design;
mod design_distributed;
mod design_separate;
mod energy;
mod entry_points_proptest;
mod equations_of_motion;
mod examples;
mod executor;
mod file;
mod fuzz_corpus;
mod hopf_laws;
mod limits_in_surveys;
mod linear_stability;
mod noise;
mod noise_two_lags;
mod nonlinear_bendixson;
mod nonlinear_continuation;
mod nonlinear_domains;
mod nonlinear_equilibria;
mod normal_form;
mod options;
mod orbits;
mod orbits_separate;
mod orbits_survey;
mod params;
mod separate_delays;
mod simulation;
mod simulation_problem;
mod solution_concept;
mod step_counts;
mod sweep;
mod sweep_verdict_only;
mod tiles;
mod trig;
mod user_law;
mod user_law_surveys;
