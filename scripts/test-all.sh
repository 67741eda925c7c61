#!/usr/bin/env bash
# Every test of wobble — Rust, Python and browser — in one command:
#
#   scripts/test-all.sh
#
# On a fresh machine it installs what the non-Rust tests need and is safe to run again:
# a Python venv with maturin, numpy, pytest and the notebook tools
# (crates/wobble-py/setup-venv.sh), and Debian's chromium with npm's playwright-core for the
# browser tests (crates/wobble-explore/e2e/setup.sh; apt-get needs root), both downloaded
# in the background while the Rust tests compile. .ci/run calls exactly this script.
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

# What the Python and browser tests need is downloaded while the Rust tests compile: the
# venv's packages from PyPI (crates/wobble-py/setup-venv.sh) and, on a fresh machine,
# Debian's chromium and npm's playwright-core (crates/wobble-explore/e2e/setup.sh). Each
# runs in the background with its output kept; its step waits for it and prints it.
setup_logs="$(mktemp -d)"
# on the way out (a failed step too): stop what still runs in the background, then clean up
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$setup_logs"' EXIT
crates/wobble-py/setup-venv.sh >"$setup_logs/venv" 2>&1 &
venv_setup=$!
crates/wobble-explore/e2e/setup.sh >"$setup_logs/browser" 2>&1 &
browser_setup=$!
# await NAME PID: wait for a background job, print its output, stop if it failed
await() {
    local status=0
    wait "$2" || status=$?
    cat "$setup_logs/$1"
    if [ "$status" -ne 0 ]; then
        echo "test-all: $1 (in the background) failed (exit $status)" >&2
        exit "$status"
    fi
}

step "format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings

step "API docs of the library crates build without a warning (broken links, private items)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --exclude wobble-cli --no-deps --lib --quiet

step "Rust tests: unit and integration (the examples run in crates/wobble/tests/all/examples.rs)"
if cargo nextest --version >/dev/null 2>&1; then
    # each test in its own process; the examples are compiled by clippy and run by a test.
    # --tests: the targets whose manifest says test = true (libraries, integration tests),
    # so not wobble-py's extension module (test = false: `--lib` built it for nothing, the
    # wheel cannot reuse it) nor the CLI's binary as a unit test (it has none)
    cargo nextest run --workspace --tests
else
    echo "(cargo-nextest not installed: cargo test)"
    cargo test --workspace --tests
fi

# the binary the Rust tests just built and ran, for the Python and browser tests
target_dir="$(cd "${CARGO_TARGET_DIR:-target}" && pwd)"
export WOBBLE_BIN="$target_dir/debug/wobble"
"$WOBBLE_BIN" --version

# the report the browser test reads (`reproduce --quick`), written in the background while
# the doctests and the Python tests run
"$WOBBLE_BIN" reproduce --quick --out "$setup_logs/report" >"$setup_logs/reproduce" 2>&1 &
reproduce_run=$!

step "Rust doctests"
cargo test --workspace --doc

step "Python package (crates/wobble-py): build with maturin, pytest"
await venv "$venv_setup"
WOBBLE_PY_VENV_READY=1 crates/wobble-py/run-tests.sh

step "browser test of wobble explore (installs chromium and playwright-core if missing)"
await browser "$browser_setup"
crates/wobble-explore/e2e/run.sh

# reproduce --quick (written above), .ci/check-report.py (links offline, disagreements
# linked, page weight) and headless chromium (no overflow at 1280/400 px)
step "the report as its reader gets it"
await reproduce "$reproduce_run"
crates/wobble-explore/e2e/report.sh --report "$setup_logs/report"

step "all tests passed"
echo "-- total: $((SECONDS - t0)) s"
