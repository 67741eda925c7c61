"""Shared fixtures: the `wobble` CLI binary the Python results are compared with.

The binary is $WOBBLE_BIN, else $CARGO_TARGET_DIR/{release,debug}/wobble, else the
workspace's target/{release,debug}/wobble. run-tests.sh builds it and sets WOBBLE_BIN, so
there the comparisons always run; elsewhere they are skipped when no binary exists.
"""

import json
import os
import pathlib
import signal
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _find_cli():
    env = os.environ.get("WOBBLE_BIN")
    if env:
        if not os.access(env, os.X_OK):
            raise RuntimeError(f"WOBBLE_BIN = {env}: not an executable")
        return env
    dirs = []
    if os.environ.get("CARGO_TARGET_DIR"):
        dirs.append(pathlib.Path(os.environ["CARGO_TARGET_DIR"]))
    dirs.append(ROOT / "target")
    for d in dirs:
        for profile in ("release", "debug"):
            p = d / profile / "wobble"
            if p.exists():
                return str(p)
    return None


CLI = _find_cli()


@pytest.fixture(scope="session")
def cli():
    """Run the CLI: cli(args...) -> (status, stdout, stderr)."""
    if CLI is None:
        pytest.skip("no `wobble` binary (set WOBBLE_BIN or build wobble-cli)")

    def run(*args):
        r = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600)
        return r.returncode, r.stdout, r.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Run the CLI with --json and parse its output (status 0 required)."""

    def run(*args):
        code, out, err = cli(*args, "--json")
        assert code == 0, err
        return json.loads(out)

    return run


@pytest.fixture(autouse=True)
def _keep_the_sigint_handler():
    """Put Python's SIGINT handler back after each test: importing dask_jobqueue (the
    Slurm example) replaces it with ``sys.exit`` at import time (dask_jobqueue/runner.py),
    which turned every later Ctrl-C test's KeyboardInterrupt into SystemExit."""
    before = signal.getsignal(signal.SIGINT)
    if before == signal.SIG_IGN:
        # a run started in the background (`nohup … &`) inherits SIGINT ignored, and Python
        # then installs no KeyboardInterrupt handler: the Ctrl-C tests need Python's own
        signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    if signal.getsignal(signal.SIGINT) is not before:
        signal.signal(signal.SIGINT, before)
