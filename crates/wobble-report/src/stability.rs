//! Linear stability as JSON: verdict, rightmost roots, critical values.
//!
//! The document is built once, in the library (`wobble::report_json`), so that the CLI,
//! `wobble explore` and the Python package print the same numbers under the same keys.

use serde_json::Value;
use wobble::linear::Stability;

/// The JSON document of a stability report, as `wobble stability --json` prints it.
pub fn to_json(s: &Stability, case: Option<&wobble::cases::Case>) -> Value {
    wobble::report_json::stability_json(s, case)
}

/// [`to_json`] with the reason the case's stated outcome is not compared, if it is not.
pub fn to_json_compared(
    s: &Stability,
    case: Option<&wobble::cases::Case>,
    not_compared: Option<&str>,
) -> Value {
    wobble::report_json::stability_json_compared(s, case, not_compared)
}
