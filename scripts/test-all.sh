#!/usr/bin/env bash
# Every test of wobble — Rust, Python and browser — in one command:
#
#   scripts/test-all.sh
#
# On a fresh machine it installs what the non-Rust tests need and is safe to run again:
# a Python venv with maturin, numpy, pytest and the notebook tools (crates/wobble-py/run-tests.sh),
# and Debian's chromium with npm's playwright-core for the browser tests
# (crates/wobble-explore/e2e/run.sh; apt-get needs root). .ci/run calls exactly this script.
set -euo pipefail
cd "$(dirname "$0")/.."

export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

echo "== format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings

echo "== API docs of the library crates build without a warning (broken links, private items)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --exclude wobble-cli --no-deps --lib --quiet

echo "== Rust tests (unit, integration, doctests; the examples run in crates/wobble/tests/examples.rs)"
cargo test --workspace

echo "== Python package (crates/wobble-py): build with maturin, pytest"
crates/wobble-py/run-tests.sh

echo "== browser test of wobble explore (installs chromium and playwright-core if missing)"
crates/wobble-explore/e2e/run.sh

echo "== the report as its reader gets it: reproduce --quick, .ci/check-report.py (links offline,"
echo "   disagreements linked, page weight) and headless chromium (no overflow at 1280/400 px)"
crates/wobble-explore/e2e/report.sh --quick

echo "== all tests passed"
