#!/usr/bin/env bash
# Which dependencies `cargo test`/`nextest` (dev-dependencies on) resolve with other features
# than the wheel (maturin -p wobble-py) or `cargo doc` of scripts/test-all.sh: each such crate,
# and everything above it, is compiled twice on a clean machine. Empty output: none. The
# fix is a feature in a normal dependency (crates/wobble-py/Cargo.toml has the list, and
# its reason). Reads cargo's resolution only (cargo tree); builds nothing.
#
#   scripts/feature-drift.sh
set -euo pipefail
cd "$(dirname "$0")/.."
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
tree() { cargo tree -f '{p}|{f}' --prefix none "$@" | sed 's/ (\*)//' | sort -u; }
tree --workspace -e normal,build,dev >"$tmp/test"
tree -e normal,build -p wobble-py --features pyo3/extension-module >"$tmp/wheel"
tree -e normal,build --workspace --exclude wobble-cli >"$tmp/doc"
status=0
for build in wheel doc; do
    # a crate in both resolutions with other features (pyo3's extension-module is the wheel's own)
    join -t'|' "$tmp/$build" "$tmp/test" | awk -F'|' -v b="$build" \
        '$2 != $3 && $1 !~ /^pyo3/ { print b ": " $1 " [" $2 "], test build [" $3 "]"; s = 1 } END { exit s }' \
        || status=1
done
exit $status
