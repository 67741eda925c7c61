"""Speed of wobble.distributed on a LocalCluster (issue 14 targets).

    python bench/bench_distributed.py [--n 100] [--repeat 2] [--tiles 2000]

Build the wheel in release first (``maturin build --release``): the figures are for the
release build. Everything is measured in one run, alternating the calls, because the
machine is shared (another engineer may be using the CPU): compare figures of one run only.

1. per-tile overhead: a stability sweep of the PD skater (polynomial roots: µs a point)
   cut into ``--tiles`` one-row tiles of 2 points on 2 workers: wall time per tile minus
   the tile's own compute time over the workers; beside it Dask's own floor, the same
   number of no-op tasks submitted at once. Target ≤ 5 ms.
2. a 100 × 100 safe-push map of E.1 (V 0.5–8 m/s × τ 0.02–0.34 s, horizon 20 s), in
   rounds, each round: the local call on 1 thread (c = its time / n points), the local
   multi-threaded call (all cores), a 2-worker and a 1-worker LocalCluster (processes,
   one thread each, automatic tiles). Target: 2 workers within 1.3× of the local call.
3. the scaling model, with c of the same round, n points, W worker threads, k tiles and
   o the overhead per tile of 1.:
       T(W) ≈ n c / W + k o / W
   checked against the 1- and 2-worker runs of each round; on a shared machine also with
   the cores the local call got (its speed-up over 1 thread) in place of W.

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


def _noop(i):
    return i


def overhead(client, tiles):
    """(seconds per tile of run_plan, tile compute [s], Dask's no-op seconds per task)."""
    p = wobble.Params(V=3.0, model="pd")
    plan = wobble._wobble.SweepPlan(p, ("P", 0, 100, 2), ("D", 0, 40, tiles))
    compute = []
    for s in range(0, min(tiles, 200)):
        t0 = time.perf_counter()
        plan.tile(s, s + 1, 1)
        compute.append(time.perf_counter() - t0)
    c = float(np.median(compute))
    wd.run_plan(client, plan, tile=1)  # warm the workers (imports, first connection)

    def noop():
        fs = [client.submit(_noop, i, pure=False) for i in range(tiles)]
        client.gather(fs)

    tn, _ = timed(noop)
    wall, _ = timed(lambda: wd.run_plan(client, plan, tile=1))
    return wall / tiles, c, tn / tiles


def cluster(n):
    return LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                        dashboard_address=None, host="127.0.0.1")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--tiles", type=int, default=2000)
    a = ap.parse_args()
    print(f"wobble {wobble.__version__} from {wobble.__file__}; {os.cpu_count()} cores; "
          f"load average {os.getloadavg()[0]:.1f}")

    n = a.n
    p = wobble.Params(case="E.1")
    axes = dict(x=("V", 0.5, 8.0, n), y=("tau", 0.02, 0.34, n), horizon=20.0)

    with cluster(2) as c2, Client(c2) as k2, cluster(1) as c1, Client(c1) as k1:
        print(f"== 1. per-tile overhead, {a.tiles} tiles of 2 points, 2 workers")
        per_tile, c, noop = overhead(k2, a.tiles)
        o = per_tile - c / 2
        print(f"  run_plan: {per_tile * 1e3:.2f} ms/tile (tile compute {c * 1e6:.1f} µs): "
              f"overhead {o * 1e3:.2f} ms/tile; Dask's no-op task here: {noop * 1e3:.2f} ms")

        print(f"== 2. basin {n} × {n}, E.1, V × tau, horizon 20 s "
              f"(load average {os.getloadavg()[0]:.1f})")
        rounds = []
        ref = None
        for r in range(a.repeat):
            t1, b = timed(lambda: wobble.basin(p, **axes, threads=1))
            ref = ref if ref is not None else b
            tl, b = timed(lambda: wobble.basin(p, **axes))
            assert b.safe_push.tobytes() == ref.safe_push.tobytes()
            row = {"1 thread": t1, "local": tl}
            for w, k in ((2, k2), (1, k1)):
                seen = []
                t, b = timed(lambda: wd.basin(k, p, **axes, progress=lambda d, m: seen.append(m)))
                assert b.safe_push.tobytes() == ref.safe_push.tobytes(), "not the local map"
                row[w] = (t, seen[-1])
            rounds.append(row)
            print(f"  round {r + 1}: local 1 thread {t1:.2f} s, local all cores {tl:.2f} s, "
                  f"2 workers {row[2][0]:.2f} s ({row[2][1]} tiles), 1 worker {row[1][0]:.2f} s "
                  f"({row[1][1]} tiles); 2 workers / local = {row[2][0] / tl:.3f}")
        best = min(rounds, key=lambda r: r[2][0] / r["local"])
        print(f"  2 workers / local: best round {best[2][0] / best['local']:.3f}, "
              f"min/min {min(r[2][0] for r in rounds) / min(r['local'] for r in rounds):.3f}")

    print("== 3. scaling model T(W) = n c / W + k o / W (c, k of the same round)")
    for r, row in enumerate(rounds):
        cost = row["1 thread"] / (n * n)
        parts = []
        for w in (1, 2):
            t, k = row[w]
            model = n * n * cost / w + k * max(o, 0.0) / w
            parts.append(f"W = {w}: predicted {model:.2f} s, measured {t:.2f} s ({t / model:.2f}×)")
        # on a shared machine the cores we get are fewer than W: the local call's speed-up
        # s = t(1 thread) / t(all cores) measures them; the model with min(W, s) cores
        s_eff = row["1 thread"] / row["local"]
        t2, k2n = row[2]
        m2 = n * n * cost / min(2, s_eff) + k2n * max(o, 0.0) / 2
        parts.append(f"W = 2 on the {s_eff:.2f} cores the local call got: predicted {m2:.2f} s "
                     f"({t2 / m2:.2f}×)")
        print(f"  round {r + 1} (c = {cost * 1e3:.3f} ms/point): " + "; ".join(parts))
    cost = min(r["1 thread"] for r in rounds) / (n * n)
    print("  expected for this map on W threads (c = best round): "
          + ", ".join(f"W={w}: {n * n * cost / w:.2f} s" for w in (4, 16, 64, 256)))


if __name__ == "__main__":
    main()
