//! Every integration test of `wobble-cli` in one test binary, so the crate and its dependencies
//! are linked once rather than once per file. Each `tests/all/<name>.rs` is a module
//! (a file that was `tests/<name>.rs`); a new test file is `tests/all/<name>.rs` plus a
//! `mod <name>;` line below. One module alone: `cargo test -p wobble-cli --test all -- <name>::`
//! (or `cargo nextest run -p wobble-cli -E 'test(/^<name>::/)'`).

mod common;

mod cli_basin;
mod cli_bifurcation;
mod cli_capabilities;
mod cli_chart;
mod cli_columnar;
mod cli_controller;
mod cli_declared;
mod cli_design;
mod cli_docs_numbers;
mod cli_ensemble;
mod cli_equilibria;
mod cli_explore;
mod cli_faults;
mod cli_hardening;
mod cli_hopf;
mod cli_option_values;
mod cli_orbits;
mod cli_params;
mod cli_portrait;
mod cli_reproduce;
mod cli_round3;
mod cli_simulate;
mod cli_stability;
mod cli_terms;
