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

"$here/setup.sh"
cd "$here"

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
