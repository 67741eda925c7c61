"""wobble.distributed on a LocalCluster of worker processes (issue 14): the distributed
result equals the local call byte for byte (1 and 2 workers, tiles of 1 and 7 rows); a
killed worker costs only its tiles; a driver killed half-way with a checkpoint restarts
without recomputing the finished tiles, and a changed spec in the folder is refused; a
tile that raises is the local call's exception; the CLI writes the map; the Slurm example
of docs/distributed.md generates the job script it shows.

The expected numbers are always those of the local call (wobble.sweep, wobble.basin, …)
in this process: the claim under test is equality, not a value.
"""

import os
import pathlib
import re
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import wobble

distributed = pytest.importorskip("dask.distributed")
import wobble.distributed as wd  # noqa: E402
from dask.distributed import Client, LocalCluster, get_task_stream  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[3]

# A 30 × 30 safe-push map of E.1 over V × τ with a 5 s horizon: 1220 simulations, about
# 0.5 s on one core in the dev build; linearly unstable, bracketed and above-cap points.
BASIN = dict(x=("V", 0.5, 8.0, 30), y=("tau", 0.02, 0.34, 30), horizon=5.0)
BASIN_P = wobble.Params(case="E.1")
# The 200 × 200 delayed-pd chart of P × D at V = 3 (0.1 s locally).
SWEEP = dict(x=("P", 0.0, 100.0, 200), y=("D", 0.0, 40.0, 200))
SWEEP_P = wobble.Params(V=3.0)

GRID_FIELDS = ["verdict", "abscissa", "unstable"]
BASIN_FIELDS = ["safe_push", "fall_push", "fall_time", "status", "verdict", "abscissa", "d_tilde",
                "neutral_unstable", "survivor_above", "simulations", "failures"]


def same_bytes(a, b, fields):
    for k in fields:
        x, y = getattr(a, k), getattr(b, k)
        assert x.dtype == y.dtype and x.shape == y.shape, k
        assert x.tobytes() == y.tobytes(), f"{k} differs"


def cluster(n):
    return LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                        dashboard_address=None, host="127.0.0.1")


@pytest.fixture(scope="module")
def clients():
    """Clients of a 1-worker and a 2-worker LocalCluster (worker processes)."""
    with cluster(1) as c1, cluster(2) as c2, Client(c1) as k1, Client(c2) as k2:
        yield {1: k1, 2: k2}


@pytest.fixture(scope="module")
def local_sweep():
    return wobble.sweep(SWEEP_P, **SWEEP)


@pytest.fixture(scope="module")
def local_basin():
    return wobble.basin(BASIN_P, **BASIN)


@pytest.mark.parametrize("workers", [1, 2])
@pytest.mark.parametrize("tile", [1, 7])
def test_sweep_200x200_equals_the_local_call(clients, local_sweep, workers, tile):
    g = wd.sweep(clients[workers], SWEEP_P, **SWEEP, tile=tile)
    assert isinstance(g, wobble.Grid)
    same_bytes(g, local_sweep, GRID_FIELDS)
    np.testing.assert_array_equal(g.x, local_sweep.x)
    np.testing.assert_array_equal(g.y, local_sweep.y)


@pytest.mark.parametrize("workers", [1, 2])
@pytest.mark.parametrize("tile", [1, 7])
def test_basin_30x30_equals_the_local_call(clients, local_basin, workers, tile):
    b = wd.basin(clients[workers], BASIN_P, **BASIN, tile=tile)
    assert isinstance(b, wobble.Basin)
    same_bytes(b, local_basin, BASIN_FIELDS)
    assert b.warnings == local_basin.warnings
    # the map is not trivial: some points stable, some not, some bracketed
    assert set(np.unique(local_basin.status)) == {0, 1, 2}


def test_automatic_tiles_equal_the_local_call(clients, local_sweep, local_basin):
    seen = []
    b = wd.basin(clients[2], BASIN_P, **BASIN, progress=lambda d, n: seen.append((d, n)))
    same_bytes(b, local_basin, BASIN_FIELDS)
    # the bar counted every tile: done grows to the planned total
    assert seen[-1][0] == seen[-1][1] > 1
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    same_bytes(wd.sweep(clients[2], SWEEP_P, **SWEEP), local_sweep, GRID_FIELDS)


def test_sweep_with_the_abscissa_equals_the_local_call(clients, local_sweep):
    """``abscissa=True`` as in the local call: the same bytes, the abscissa computed; the
    verdicts and counts those of the default sweep (without it)."""
    axes = dict(x=("P", 0.0, 100.0, 40), y=("D", 0.0, 40.0, 30))
    local = wobble.sweep(SWEEP_P, **axes, abscissa=True)
    g = wd.sweep(clients[2], SWEEP_P, **axes, abscissa=True, tile=4)
    same_bytes(g, local, GRID_FIELDS)
    assert g.abscissa_computed and "abscissa" in g.computed
    assert not local_sweep.abscissa_computed and "abscissa" not in local_sweep.computed
    plain = wd.sweep(clients[2], SWEEP_P, **axes, tile=4)
    same_bytes(plain, wobble.sweep(SWEEP_P, **axes), GRID_FIELDS)
    same_bytes(plain, g, ["verdict", "unstable"])
    # verdict code 4: essentially unstable, where the abscissa ln|d̃|/τ is free
    decided, free = g.verdict != 5, g.verdict == 4
    assert np.isfinite(g.abscissa[decided]).all() and np.isnan(plain.abscissa[~free]).all()


def test_ensemble_fall_map_and_amplitude_equal_the_local_calls(clients):
    c = clients[2]
    p = wobble.Params(case="E.1", sigma=0.0)
    kw = dict(noise=0.1, runs=60, t_end=8.0, seed=5)
    e0 = wobble.ensemble(p, **kw)
    e1 = wd.ensemble(c, p, **kw, tile=7)
    assert e1.to_dict() == e0.to_dict()
    assert e1.fall_times.tobytes() == e0.fall_times.tobytes()
    assert e1.survival.tobytes() == e0.survival.tobytes()
    assert 0 < e0.falls < 60, "the case should have falls and survivors"

    fk = dict(noise=0.3, x=("V", 1.5, 3.0, 3), y=("tau", 0.25, 0.35, 2), runs=8, t_end=5.0)
    f0 = wobble.fall_map(p, **fk)
    f1 = wd.fall_map(c, p, **fk, tile=1)
    for k in ["fall_probability", "ci_low", "ci_high", "falls", "median_fall_time", "var_phi",
              "abscissa", "steps"]:
        assert getattr(f1, k).tobytes() == getattr(f0, k).tobytes(), k

    # separate delays and the window kernel (issue 27): the tiles are the local runs too
    for law in ({"tau_P": 0.1, "tau_D": 0.25}, {"kernel": "window", "window": 0.2}):
        q = wobble.Params(case="E.1", sigma=0.0, **law)
        assert wd.ensemble(c, q, **kw, tile=7).to_dict() == wobble.ensemble(q, **kw).to_dict()
        g0 = wobble.fall_map(q, **fk)
        g1 = wd.fall_map(c, q, **fk, tile=1)
        for k in ["fall_probability", "falls", "var_phi", "abscissa", "steps"]:
            assert getattr(g1, k).tobytes() == getattr(g0, k).tobytes(), (law, k)

    ak = dict(vary="D", start=19.0, stop=21.0, points=3, window=5.0, min_time=10.0, max_time=20.0)
    a0 = wobble.amplitude(wobble.Params(case="E.4"), **ak)
    a1 = wd.amplitude(c, wobble.Params(case="E.4"), **ak)
    assert a1.to_dict() == a0.to_dict()
    assert a0.forward["state"][1] == "oscillating"
    # the controller forms of two lags (issue 27): separate delays, the window kernel; a basin
    # map with the window
    for sets in ({"tau_P": 0.2, "tau_D": 0.294}, {"kernel": "window", "window": 0.1}):
        p2 = wobble.Params(case="E.4", **sets)
        a0 = wobble.amplitude(p2, **ak)
        a1 = wd.amplitude(c, p2, **ak)
        assert a1.to_dict() == a0.to_dict(), sets
        assert "oscillating" in list(a0.forward["state"]), sets
    pw = wobble.Params(case="E.1", kernel="window", window=0.1)
    bk = dict(x=("V", 1.95, 2.05, 2), y=("P", 48, 52, 2), horizon=5.0)
    b0 = wobble.basin(pw, **bk)
    b1 = wd.basin(c, pw, **bk, tile=1)
    same_bytes(b1, b0, BASIN_FIELDS)
    assert "bracketed" in [b0.status_names[int(k)] for k in b0.status.ravel()]
    assert np.isnan(b0.d_tilde).all(), "a retarded equation has no d̃"


def test_a_killed_worker_loses_only_its_tiles(clients, local_basin):
    """SIGKILL one of the two worker processes as the first tile comes back (29 of 30
    still to do): the nanny restarts it, its tiles run again, the map is the local one."""
    c = clients[2]
    pids = c.run(os.getpid)
    victim = sorted(pids.values())[0]
    at_kill = []

    def kill_once(done, total):
        if done >= 1 and not at_kill:
            at_kill.append((done, total))
            os.kill(victim, signal.SIGKILL)

    b = wd.basin(c, BASIN_P, **BASIN, tile=1, retries=2, progress=kill_once)
    assert at_kill and at_kill[0][0] < 30, "the worker died while tiles were still to do"
    same_bytes(b, local_basin, BASIN_FIELDS)
    c.wait_for_workers(2, timeout=60)
    assert victim not in c.run(os.getpid).values(), "the killed worker was replaced"


DRIVER = textwrap.dedent("""
    import os, signal, sys
    import wobble, wobble.distributed as wd
    from dask.distributed import Client
    stop_after = int(sys.argv[3])
    def die(done, total):
        if done >= stop_after:
            os.kill(os.getpid(), signal.SIGKILL)   # the driver dies: no clean-up at all
    with Client(sys.argv[1]) as c:
        wd.basin(c, wobble.Params(case="E.1"), x=("V", 0.5, 8.0, 30), y=("tau", 0.02, 0.34, 30),
                 horizon=5.0, tile=1, checkpoint=sys.argv[2], progress=die)
    sys.exit(3)   # not reached
""")


def _scheduler_tasks(dask_scheduler):
    return len(dask_scheduler.tasks)


def wait_idle(client, timeout=60.0):
    """Until the scheduler holds no task (a dead client's tasks are released when its
    connection closes), so that the task stream records only what comes next."""
    import time

    end = time.monotonic() + timeout
    while client.run_on_scheduler(_scheduler_tasks):
        assert time.monotonic() < end, "the scheduler kept the dead driver's tasks"
        time.sleep(0.05)


def test_a_killed_driver_restarts_from_its_checkpoint(clients, local_basin, tmp_path):
    c = clients[2]
    ck = tmp_path / "ckpt"
    r = subprocess.run([sys.executable, "-c", DRIVER, c.scheduler.address, str(ck), "10"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == -signal.SIGKILL, r.stderr
    tiles = sorted(ck.glob("tile-*.npz"))
    # tiles are written before the progress callback counts them: exactly 10, whole
    assert len(tiles) == 10
    assert (ck / "manifest.json").exists()
    assert not list(ck.glob(".tmp-*")), "no half-written file"
    stamps = {t.name: t.stat().st_mtime_ns for t in tiles}
    rows_done = {int(re.match(r"tile-(\d+)-", t.name).group(1)) for t in tiles}
    wait_idle(c)

    with get_task_stream(c) as ts:
        b = wd.basin(c, BASIN_P, **BASIN, tile=1, checkpoint=str(ck))
    same_bytes(b, local_basin, BASIN_FIELDS)
    ran = [t for t in ts.data if str(t["key"]).startswith("wobble-basin-")]
    starts = {int(str(t["key"]).split("-")[2]) for t in ran}
    assert len(ran) == 20, "only the 20 unfinished tiles ran"
    assert not starts & rows_done, "no finished tile was recomputed"
    assert {t.name: t.stat().st_mtime_ns for t in sorted(ck.glob("tile-*.npz")) if t.name in stamps} == stamps
    assert len(list(ck.glob("tile-*.npz"))) == 30

    # everything finished: a third run computes nothing
    with get_task_stream(c) as ts:
        b = wd.basin(c, BASIN_P, **BASIN, checkpoint=str(ck))
    assert not [t for t in ts.data if str(t["key"]).startswith("wobble-basin-")]
    same_bytes(b, local_basin, BASIN_FIELDS)

    # another spec in the same folder is refused, naming what differs
    with pytest.raises(wd.CheckpointError, match=r"push\.horizon \(5\.0 → 6\.0\)"):
        wd.basin(c, BASIN_P, **{**BASIN, "horizon": 6.0}, checkpoint=str(ck))
    with pytest.raises(wd.CheckpointError, match="different spec"):
        wd.sweep(c, SWEEP_P, **SWEEP, checkpoint=str(ck))
    # a sweep's checkpoint says whether its tiles hold the abscissa
    assert wobble._wobble.SweepPlan(SWEEP_P, **SWEEP).spec()["abscissa"] is False
    assert wobble._wobble.SweepPlan(SWEEP_P, **SWEEP, options={"abscissa": True}).spec()["abscissa"] is True
    assert isinstance(wd.CheckpointError("x"), wobble.ParamError)


def test_a_tile_that_raises_is_the_local_exception(clients):
    """s_t from −50 to 50 N m: the controlled models need s_t > 0; the sweep's first bad
    point (row-major) is in row 0, found by a tile on a worker."""
    axes = dict(x=("P", 0.0, 100.0, 9), y=("s_t", -50.0, 50.0, 9))
    with pytest.raises(wobble.ParamError) as local:
        wobble.sweep(SWEEP_P, **axes)
    for tile in (1, 4):
        with pytest.raises(wobble.ParamError) as dist:
            wd.sweep(clients[2], SWEEP_P, **axes, tile=tile)
        assert type(dist.value) is type(local.value)
        assert str(dist.value) == str(local.value)
    assert "grid point (i = 0, j = 0)" in str(local.value) and "s_t" in str(local.value)
    # a basin over an invalid region: the same error before any tile runs
    bad = dict(x=("V", 0.5, 8.0, 4), y=("m", -10.0, 10.0, 4))
    with pytest.raises(wobble.ParamError) as local:
        wobble.basin(BASIN_P, **bad)
    with pytest.raises(wobble.ParamError) as dist:
        wd.basin(clients[2], BASIN_P, **bad)
    assert str(dist.value) == str(local.value)
    with pytest.raises(wobble.ParamError, match="tile = 0"):
        wd.sweep(clients[2], SWEEP_P, **SWEEP, tile=0)


def test_cli_writes_the_map_of_the_local_call(clients, local_basin, tmp_path, cli):
    out = tmp_path / "out"
    r = subprocess.run(
        [sys.executable, "-m", "wobble.distributed", "basin", "--scheduler",
         clients[2].scheduler.address, "--case", "E.1", "--x", "V:0.5:8:30", "--y",
         "tau:0.02:0.34:30", "--horizon", "5", "--tile", "3", "--out", str(out), "--quiet"],
        capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    rows = (out / "basin.csv").read_text().splitlines()
    assert len(rows) == 901
    # the CSV of `wobble basin` with the same arguments: same columns, same numbers
    code, _, err = cli("basin", "--case", "E.1", "--x", "V:0.5:8:30", "--y", "tau:0.02:0.34:30",
                       "--horizon", "5", "--out", str(tmp_path / "cli"), "--quiet")
    assert code == 0, err
    theirs = (tmp_path / "cli" / "basin.csv").read_text().splitlines()
    assert rows[0] == theirs[0]
    for a, b in zip(rows[1:], theirs[1:]):
        for u, v in zip(a.split(","), b.split(",")):
            try:
                assert float(u) == float(v), (a, b)
            except ValueError:
                assert u == v, (a, b)
    import json
    run = json.loads((out / "run.json").read_text())
    assert run["spec"]["analysis"] == "basin" and run["warnings"] == local_basin.warnings
    bad = subprocess.run([sys.executable, "-m", "wobble.distributed", "basin", "--x", "V:0.5:8:3",
                          "--y", "V:1:2:3", "--out", str(tmp_path / "no")],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stderr.startswith("error: both axes sweep `V`")
    assert not (tmp_path / "no").exists()


def _doc_block(marker):
    text = (ROOT / "docs" / "distributed.md").read_text()
    for block in re.findall(r"```python\n(.*?)```", text, re.S):
        if marker in block:
            return block
    raise AssertionError(f"no python block with {marker!r} in docs/distributed.md")


def test_the_slurm_example_generates_its_job_script():
    """docs/distributed.md's SLURMCluster example, run as written (no Slurm needed: the
    job script is generated, never submitted); the script it prints is checked against
    the one the page shows."""
    pytest.importorskip("dask_jobqueue")
    import dask

    code = _doc_block("SLURMCluster(")
    ns = {}
    # the scheduler of the example listens on loopback here (the page leaves it default)
    with dask.config.set({"jobqueue.slurm.scheduler-options": {"host": "127.0.0.1",
                                                               "dashboard_address": None}}):
        exec(compile(code, "docs/distributed.md", "exec"), ns)
        cluster = ns["cluster"]
        try:
            script = cluster.job_script()
        finally:
            cluster.close()
    shown = re.search(r"```bash\n(#!/usr/bin/env bash\n.*?)```",
                      (ROOT / "docs" / "distributed.md").read_text(), re.S).group(1)
    for line in shown.splitlines():
        if line.startswith("#SBATCH") or line.startswith("source ") or line.startswith("module "):
            assert line in script.splitlines(), line
    assert "#SBATCH --cpus-per-task=32" in script
    assert "#SBATCH -t 04:00:00" in script
    worker = [ln for ln in script.splitlines() if "distributed.cli.dask_worker" in ln]
    assert len(worker) == 1
    assert "--nthreads 8" in worker[0] and "--nworkers 4" in worker[0] and "--nanny" in worker[0]
