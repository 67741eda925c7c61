#!/usr/bin/env bash
# Every test of wobble — Rust, Python and browser — in one command:
#
#   scripts/test-all.sh
#
# On a fresh machine it installs what the non-Rust tests need and is safe to run again:
# a Python venv with maturin, numpy, pytest and the notebook tools (crates/wobble-py/run-tests.sh),
# and Debian's chromium with npm's playwright-core for the browser tests
# (crates/wobble-explore/e2e/run.sh; apt-get needs root). .ci/run calls exactly this script.
#
# One build serves every step (docs/performance.md, "Test loop"): cargo's dev profile
# compiles the tests, the `wobble` binary they run (CARGO_BIN_EXE_wobble), the Python wheel
# (maturin --profile dev) and is the binary the Python and browser tests call (WOBBLE_BIN);
# each crate's integration tests are one test binary (tests/all/main.rs). The seconds each
# step took are printed after it.
set -euo pipefail
cd "$(dirname "$0")/.."

export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"

t0=$SECONDS
step_start=$SECONDS
step() {
    if [ -n "${step_name:-}" ]; then
        echo "-- $step_name: $((SECONDS - step_start)) s"
    fi
    step_name="$1"
    step_start=$SECONDS
    echo "== $1"
}

step "format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings

step "API docs of the library crates build without a warning (broken links, private items)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --exclude wobble-cli --no-deps --lib --quiet

step "Rust tests: unit and integration (the examples run in crates/wobble/tests/all/examples.rs)"
if cargo nextest --version >/dev/null 2>&1; then
    # each test in its own process; the examples are compiled by clippy and run by a test
    cargo nextest run --workspace --lib --bins --tests
else
    echo "(cargo-nextest not installed: cargo test)"
    cargo test --workspace --lib --bins --tests
fi

step "Rust doctests"
cargo test --workspace --doc

# the binary the Rust tests just built and ran, for the Python and browser tests
target_dir="$(cd "${CARGO_TARGET_DIR:-target}" && pwd)"
export WOBBLE_BIN="$target_dir/debug/wobble"
"$WOBBLE_BIN" --version

step "Python package (crates/wobble-py): build with maturin, pytest"
crates/wobble-py/run-tests.sh

step "browser test of wobble explore (installs chromium and playwright-core if missing)"
crates/wobble-explore/e2e/run.sh

# reproduce --quick, .ci/check-report.py (links offline, disagreements linked, page weight)
# and headless chromium (no overflow at 1280/400 px)
step "the report as its reader gets it"
crates/wobble-explore/e2e/report.sh --quick

step "all tests passed"
echo "-- total: $((SECONDS - t0)) s"
