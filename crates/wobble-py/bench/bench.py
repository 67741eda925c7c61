"""Speed of the Python package against the CLI and the Rust library (issue 13 targets).

    python bench/bench.py [--cli PATH] [--n 1000]

1. per-call cost of `wobble.stability` at one point (the Rust call alone is measured by
   the criterion bench `cargo bench -p wobble --bench stability`; the overhead is the
   difference), target ≤ 10 µs over the Rust call;
2. a 1000 × 1000 delayed-pd sweep from Python against `wobble chart` with the same axes
   (the CLI also writes its CSV and figure), target within 10 %;
3. a simulation with a Python history callable against the same run with the built-in
   straight-line history (identical trajectories), target within 2×.

Figures are minima over repeats (the machine is shared); nothing here is asserted.
"""

import argparse
import os
import subprocess
import tempfile
import time

import numpy as np

import wobble


def best(f, repeat, number=1):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            f()
        ts.append((time.perf_counter() - t0) / number)
    return min(ts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=os.environ.get("WOBBLE_BIN"))
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()

    print("== 1. stability at one point (per call)")
    for model, number in (("pd", 20000), ("delayed-pd", 300)):
        p = wobble.Params(case="E.1", V=3.0, model=model)
        t = best(lambda: wobble.stability(p), 5, number)
        print(f"  wobble.stability, {model:10s}: {t * 1e6:9.2f} µs/call")
        t = best(lambda: wobble.stability(p).to_dict(), 3, number)
        print(f"  ... with .to_dict(), {model:10s}: {t * 1e6:9.2f} µs/call")
    p = wobble.Params(case="E.1", V=3.0, model="pd")
    t = best(lambda: wobble.Params(case="E.1", V=3.0, model="pd"), 5, 20000)
    print(f"  wobble.Params(case=..., V=...): {t * 1e6:9.2f} µs/call")

    n = a.n
    print(f"== 2. sweep {n} × {n}, delayed-pd, P × D at V = 3")
    p = wobble.Params(V=3.0)
    tp = best(lambda: wobble.sweep(p, x=("P", 0, 100, n), y=("D", 0, 40, n), model="delayed-pd"), a.repeat)
    print(f"  wobble.sweep:  {tp:8.3f} s")
    if a.cli:
        with tempfile.TemporaryDirectory() as d:
            args = [a.cli, "chart", "--model", "delayed-pd", "--x", f"P:0:100:{n}",
                    "--y", f"D:0:40:{n}", "--set", "V=3", "--out", d, "--quiet"]
            tc = best(lambda: subprocess.run(args, check=True, capture_output=True), a.repeat)
        print(f"  wobble chart:  {tc:8.3f} s (with its CSV and figure)")
        print(f"  Python / CLI:  {tp / tc:8.3f}")

    print("== 3. simulation, delayed-pd case E.4, 20 s, rtol 1e-8")
    p = wobble.Params(case="E.4")
    x0 = wobble.simulate(p, t_end=1.0).y[0]
    V = p.V

    def hist(t):
        return [0.0, 0.0, x0[2] + V * t, x0[3], x0[4]], [0.0, 0.0, V, 0.0, 0.0]

    a1 = wobble.simulate(p, t_end=20.0)
    a2 = wobble.simulate(p, t_end=20.0, history=hist)
    assert np.array_equal(a1.y, a2.y)
    tb = best(lambda: wobble.simulate(p, t_end=20.0), 30)
    th = best(lambda: wobble.simulate(p, t_end=20.0, history=hist), 30)
    print(f"  built-in straight-line history: {tb * 1e3:8.3f} ms")
    print(f"  Python callable history:        {th * 1e3:8.3f} ms")
    print(f"  ratio:                          {th / tb:8.3f}")


if __name__ == "__main__":
    main()
