"""Speed of wobble.distributed on a LocalCluster (issue 14 targets).

    python bench/distributed.py [--n 100] [--repeat 2] [--tiles 2000]

Build the wheel in release first (``maturin build --release``): the figures are for the
release build. Everything is measured in one run, alternating the calls, because the
machine is shared (another engineer may be using the CPU): compare figures of one run only.

1. per-tile overhead: a stability sweep of the PD skater (polynomial roots: µs a point)
   cut into ``--tiles`` one-row tiles of 2 points on 2 workers; overhead per tile =
   wall × workers / tiles − the tile's own compute time (measured in the task). Target
   ≤ 5 ms.
2. a 100 × 100 safe-push map of E.1 (V 0.5–8 m/s × τ 0.02–0.34 s, horizon 20 s): the
   local multi-threaded call (all cores) against a 2-worker LocalCluster (processes, one
   thread each, automatic tiles), and a 1-worker one. Target: 2 workers within 1.3× of
   the local call.
3. the scaling model: c = cost per point on one core (the local call on 1 thread), n
   points, W worker threads, k tiles, o the overhead per tile:
       T(W) ≈ n c / W + k o / W + t_last / 2
   (t_last: the duration of the last tiles, which the guided sizes keep small), checked
   against the 1- and 2-worker runs.

Nothing here is asserted; the figures go into the issue's closing note.
"""

import argparse
import os
import time

import numpy as np

import wobble
import wobble.distributed as wd
from dask.distributed import Client, LocalCluster


def timed(f):
    t0 = time.perf_counter()
    r = f()
    return time.perf_counter() - t0, r


def overhead(client, tiles):
    p = wobble.Params(V=3.0, model="pd")
    plan = wobble._wobble.SweepPlan(p, ("P", 0, 100, 2), ("D", 0, 40, tiles))
    # the tile's own compute time, measured where it runs
    compute = []
    for s in range(0, min(tiles, 200)):
        t0 = time.perf_counter()
        plan.tile(s, s + 1, 1)
        compute.append(time.perf_counter() - t0)
    c = float(np.median(compute))
    wd.run_plan(client, plan, tile=1)  # warm the workers (imports, first connection)
    wall, _ = timed(lambda: wd.run_plan(client, plan, tile=1))
    w = len(client.nthreads())
    return wall, c, (wall * w / tiles - c)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--tiles", type=int, default=2000)
    a = ap.parse_args()
    print(f"wobble {wobble.__version__} from {wobble.__file__}; {os.cpu_count()} cores")

    n = a.n
    p = wobble.Params(case="E.1")
    axes = dict(x=("V", 0.5, 8.0, n), y=("tau", 0.02, 0.34, n))
    kw = dict(horizon=20.0)

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, host="127.0.0.1") as c2, Client(c2) as k2:
        print(f"== 1. per-tile overhead, {a.tiles} tiles of 2 points, 2 workers")
        wall, c, o = overhead(k2, a.tiles)
        print(f"  wall {wall:.3f} s = {wall / a.tiles * 1e3:.2f} ms/tile from the driver;"
              f" tile compute {c * 1e6:.1f} µs; overhead per tile per worker {o * 1e3:.2f} ms")

        print(f"== 2. basin {n} × {n}, E.1, V × tau, horizon 20 s")
        t1, ref = timed(lambda: wobble.basin(p, **axes, **kw, threads=1))
        cost = t1 / (n * n)
        print(f"  local, 1 thread:     {t1:8.3f} s  (c = {cost * 1e3:.3f} ms/point,"
              f" {ref.simulations.sum()} simulations)")
        local, dist2, tiles2 = [], [], []
        for r in range(a.repeat):
            t, b = timed(lambda: wobble.basin(p, **axes, **kw))
            local.append(t)
            assert b.safe_push.tobytes() == ref.safe_push.tobytes()
            seen = []
            t, b = timed(lambda: wd.basin(k2, p, **axes, **kw, progress=lambda d, m: seen.append(m)))
            dist2.append(t)
            tiles2.append(seen[-1])
            assert b.safe_push.tobytes() == ref.safe_push.tobytes()
        tl, td2 = min(local), min(dist2)
        print(f"  local, all cores:    {tl:8.3f} s  (runs: {', '.join(f'{x:.2f}' for x in local)})")
        print(f"  2 workers:           {td2:8.3f} s  (runs: {', '.join(f'{x:.2f}' for x in dist2)};"
              f" {tiles2[-1]} tiles)")
        print(f"  2 workers / local:   {td2 / tl:8.3f}")

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None, host="127.0.0.1") as c1, Client(c1) as k1:
        seen = []
        td1, b = timed(lambda: wd.basin(k1, p, **axes, **kw, progress=lambda d, m: seen.append(m)))
        assert b.safe_push.tobytes() == ref.safe_push.tobytes()
        print(f"  1 worker:            {td1:8.3f} s  ({seen[-1]} tiles)")

    print("== 3. scaling model T(W) = n c / W + k o / W + t_last / 2")
    for w, k, t in ((1, seen[-1], td1), (2, tiles2[-1], td2)):
        tail = min(wd.TILE_SECONDS, n * cost) / 2
        model = n * n * cost / w + k * max(o, 0) / w + tail
        print(f"  W = {w}: predicted {model:7.3f} s, measured {t:7.3f} s ({t / model:.3f}×)")
    print("  expected on W threads: "
          + ", ".join(f"W={w}: {n * n * cost / w + tail:.2f} s" for w in (4, 16, 64, 256)))


if __name__ == "__main__":
    main()
