#!/usr/bin/env bash
# The Python venv the package's tests run in, created if missing and brought up to date
# (idempotent): maturin, numpy, pytest, pandas, pyarrow, tqdm, the notebook tools
# (nbclient, ipykernel, matplotlib) and dask[distributed] + dask-jobqueue. Called by
# run-tests.sh; scripts/test-all.sh starts it in the background while the Rust tests
# compile, so that the downloads overlap the build.
#
# Environment: CARGO_TARGET_DIR (default: the workspace's target/), WOBBLE_PY_VENV (default
# $CARGO_TARGET_DIR/py-venv), PYTHON (default python3); WOBBLE_PY_VENV_READY=1 skips the
# check (test-all.sh sets it once this has run).
set -euo pipefail
[ "${WOBBLE_PY_VENV_READY:-0}" = 1 ] && exit 0

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
venv="${WOBBLE_PY_VENV:-$CARGO_TARGET_DIR/py-venv}"
python="${PYTHON:-python3}"

echo "== python venv ($venv)"
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
py="$venv/bin/python"
"$py" --version
"$py" -m pip install -q --disable-pip-version-check \
    "maturin>=1.7,<2" numpy pytest pandas pyarrow tqdm nbclient nbformat ipykernel matplotlib \
    "dask[distributed]" dask-jobqueue

