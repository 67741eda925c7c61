#!/usr/bin/env bash
# Browser test of the `wobble reproduce` report (issue 20): installs what it needs like
# run.sh (Debian's chromium, playwright-core from package-lock.json), builds the CLI,
# writes the report to a temporary folder, checks it with .ci/check-report.py (links,
# page weight) and drives it in headless chromium (report.mjs). Screenshots go to e2e/out/.
#
#   crates/wobble-explore/e2e/report.sh            # full report
#   crates/wobble-explore/e2e/report.sh --quick    # `wobble reproduce --quick`
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"

need_apt=()
command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
command -v node >/dev/null 2>&1 || need_apt+=(nodejs)
command -v npm >/dev/null 2>&1 || need_apt+=(npm)
if [ ${#need_apt[@]} -gt 0 ]; then
    if [ "$(id -u)" -ne 0 ]; then
        echo "report-e2e: need ${need_apt[*]} (apt-get install as root)" >&2
        exit 2
    fi
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${need_apt[@]}"
fi

cd "$here"
if [ ! -f node_modules/playwright-core/package.json ] \
    || ! grep -q '"version": "1.66.0"' node_modules/playwright-core/package.json; then
    npm ci --no-audit --no-fund
fi

# WOBBLE_BIN set (scripts/test-all.sh: the binary its Rust tests built): that one; else build it
bin="${WOBBLE_BIN:-}"
if [ -z "$bin" ]; then
    (cd "$root" && cargo build -p wobble-cli --quiet)
    bin="${CARGO_TARGET_DIR:-$root/target}/debug/wobble"
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
quick=()
[ "${1:-}" = "--quick" ] && quick=(--quick)
"$bin" reproduce "${quick[@]}" --out "$tmp/report"
python3 "$root/.ci/check-report.py" "$tmp/report"
node report.mjs "$tmp/report"
