#!/usr/bin/env bash
# What the browser tests need, installed if missing (idempotent): Debian's chromium, node
# and npm (apt-get, as root), and npm's playwright-core at the version package-lock.json
# pins. Called by run.sh and report.sh; scripts/test-all.sh starts it in the background
# while the Rust tests compile, so that the downloads overlap the build.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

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
