//! Every integration test of `wobble-explore` in one test binary, so the crate and its dependencies
//! are linked once rather than once per file. Each `tests/all/<name>.rs` is a module
//! (a file that was `tests/<name>.rs`); a new test file is `tests/all/<name>.rs` plus a
//! `mod <name>;` line below. One module alone: `cargo test -p wobble-explore --test all -- <name>::`
//! (or `cargo nextest run -p wobble-explore -E 'test(/^<name>::/)'`).

mod api;
mod delay_plane;
mod fuzz_corpus;
mod loopback;
