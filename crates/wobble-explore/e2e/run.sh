#!/usr/bin/env bash
# End-to-end browser test of `wobble explore`: installs what it needs (idempotent:
# Debian's chromium, node's playwright-core from package-lock.json), builds the binary
# and drives the page in headless chromium. Screenshots go to e2e/out/.
#
#   crates/wobble-explore/e2e/run.sh            # the browser test
#   crates/wobble-explore/e2e/run.sh --load     # also the load test (50 clients, 20 s)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"

need_apt=()
command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)
command -v node >/dev/null 2>&1 || need_apt+=(nodejs)
command -v npm >/dev/null 2>&1 || need_apt+=(npm)
if [ ${#need_apt[@]} -gt 0 ]; then
    if [ "$(id -u)" -ne 0 ]; then
        echo "e2e: need ${need_apt[*]} (apt-get install as root)" >&2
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
node browser.mjs "$bin"
if [ "${1:-}" = "--load" ]; then
    node load.mjs "$bin" "${LOAD_CLIENTS:-50}" "${LOAD_SECONDS:-20}"
fi
