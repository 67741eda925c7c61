//! The JSON documents shared by the command line, the web API and the Python package,
//! built in one place (`wobble::report_json`) so that `wobble stability --json` and
//! `GET /api/stability` (and `wobble simulate --json` and the summary of
//! `GET /api/simulate`) cannot drift apart.

pub use wobble::report_json::{num, simulation_summary, stability_json, stability_json_compared};
