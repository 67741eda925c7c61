#!/usr/bin/env bash
# Build the Python package `wobble` from this checkout and run its pytest suite.
#
# Creates (or reuses) the venv (setup-venv.sh: maturin, numpy, pytest, pandas, pyarrow,
# the notebook tools, dask), builds the package, builds the `wobble` CLI the tests compare
# against, and runs pytest. Idempotent: run it again and it reuses the venv and cargo's
# build cache.
#
#   crates/wobble-py/run-tests.sh            # wheel in cargo's dev profile (what `cargo
#                                            # test` already built: fast)
#   WOBBLE_PY_PIP=1 crates/wobble-py/run-tests.sh
#                                            # `pip install ./crates/wobble-py`, the path a
#                                            # user takes (release build: slow)
#
# Environment: CARGO_TARGET_DIR (default: the workspace's target/), WOBBLE_PY_VENV (default
# $CARGO_TARGET_DIR/py-venv), PYTHON (default python3), WOBBLE_BIN (the `wobble` binary to
# compare with; default: build it). Extra arguments go to pytest.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
venv="${WOBBLE_PY_VENV:-$CARGO_TARGET_DIR/py-venv}"

"$here/setup-venv.sh"
py="$venv/bin/python"

echo "== build and install the package"
if [ "${WOBBLE_PY_PIP:-0}" = 1 ]; then
    "$py" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps "$here"
else
    dist="$CARGO_TARGET_DIR/py-wheels"
    rm -rf "$dist"
    (cd "$here" && "$venv/bin/maturin" build --profile dev --interpreter "$py" --out "$dist" --quiet)
    "$py" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps "$dist"/wobble-*.whl
fi
"$py" -c 'import wobble; print("wobble", wobble.__version__, "from", wobble.__file__)'

echo "== the CLI the tests compare with"
# WOBBLE_BIN set (scripts/test-all.sh: the binary its Rust tests built and ran): that one;
# else build it (cargo's dev profile, like the wheel)
if [ -z "${WOBBLE_BIN:-}" ]; then
    cargo build -q -p wobble-cli
    export WOBBLE_BIN="$CARGO_TARGET_DIR/debug/wobble"
fi
"$WOBBLE_BIN" --version

echo "== pytest"
# a kernel for the notebook test, inside the venv
"$py" -m ipykernel install --sys-prefix --name python3 >/dev/null
cd "$here"
exec "$py" -m pytest -q -p no:cacheprovider tests "$@"
