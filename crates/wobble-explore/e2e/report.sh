#!/usr/bin/env bash
# Browser test of the `wobble reproduce` report (issue 20): installs what it needs like
# run.sh (Debian's chromium, playwright-core from package-lock.json), builds the CLI,
# writes the report to a temporary folder, checks it with .ci/check-report.py (links,
# page weight) and drives it in headless chromium (report.mjs). Screenshots go to e2e/out/.
#
#   crates/wobble-explore/e2e/report.sh            # full report
#   crates/wobble-explore/e2e/report.sh --quick    # `wobble reproduce --quick`
#   crates/wobble-explore/e2e/report.sh --report DIR   # a report already written
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"

"$here/setup.sh"
cd "$here"

# WOBBLE_BIN set (scripts/test-all.sh: the binary its Rust tests built): that one; else build it
bin="${WOBBLE_BIN:-}"
if [ -z "$bin" ]; then
    (cd "$root" && cargo build -p wobble-cli --quiet)
    bin="${CARGO_TARGET_DIR:-$root/target}/debug/wobble"
fi
# --report DIR: a report already written (scripts/test-all.sh writes it while the Python
# tests run); else write it here
if [ "${1:-}" = "--report" ]; then
    report="${2:?report.sh --report DIR}"
    [ -f "$report/index.html" ] || { echo "report-e2e: no report in $report" >&2; exit 2; }
else
    tmp="$(mktemp -d)"
    trap 'rm -rf "$tmp"' EXIT
    quick=()
    [ "${1:-}" = "--quick" ] && quick=(--quick)
    report="$tmp/report"
    "$bin" reproduce "${quick[@]}" --out "$report"
fi
python3 "$root/.ci/check-report.py" "$report"
node report.mjs "$report"
