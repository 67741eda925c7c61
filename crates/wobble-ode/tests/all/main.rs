//! Every integration test of `wobble-ode` in one test binary, so the crate and its dependencies
//! are linked once rather than once per file. Each `tests/all/<name>.rs` is a module
//! (a file that was `tests/<name>.rs`); a new test file is `tests/all/<name>.rs` plus a
//! `mod <name>;` line below. One module alone: `cargo test -p wobble-ode --test all -- <name>::`
//! (or `cargo nextest run -p wobble-ode -E 'test(/^<name>::/)'`).

mod common;

mod append;
mod errors;
mod events;
mod multi_delay;
mod negligible;
mod neutral;
mod non_finite;
mod ode_convergence;
mod retarded;
mod sde;
mod stiff;
mod tableau;
