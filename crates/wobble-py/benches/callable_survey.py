"""Cost of a Python callable control law in wobble.basin and wobble.ensemble (issue 27).

The same law three ways at the same numbers: the built-in PD law, the terms law
{P φ(t − τ), D σ(t − τ)} (Rust) and that law as a Python callable with lags=[τ]. A basin
map of Table E.1 over V × h (3 × 2 points, a 4 s horizon, capture 0 — what a user law
always runs — coarse 4, refine 4) and an ensemble (40 runs of 6 s, q = 0.2), all on one
thread. Prints the CPU time (user + system of this process, `time.process_time`) and the
wall time of each, the callable's calls and the time per call beyond the terms law's, with
the 1-minute load. `python benches/callable_survey.py` in the package's venv.
"""

import os
import time

import wobble

p = wobble.Params(case="E.1")
calls = [0]


def law(t, phi, sigma):
    calls[0] += 1
    return p.P * phi[0] + p.D * sigma[0]


terms = wobble.Controller(terms=[(p.P, "phi", p.tau), (p.D, "sigma", p.tau)])
py = wobble.Controller(law=law, lags=[p.tau])
AXES = (("V", 1.8, 2.6, 3), ("h", 1.6, 1.8, 2))
SMALL = dict(horizon=4.0, capture=0.0, coarse=4, refine=4, threads=1)
NOISY = dict(runs=40, t_end=6.0, threads=1)


def timed(f):
    c0, w0 = time.process_time(), time.perf_counter()
    r = f()
    return time.process_time() - c0, time.perf_counter() - w0, r


def report(name, runs):
    load = os.getloadavg()[0]
    (cb, wb, _), (ct, wt, _), (cp, wp, n) = runs
    print(f"{name}: built-in {cb:.3f} s CPU ({wb:.3f} s wall), terms {ct:.3f} s "
          f"({wt:.3f}), callable {cp:.3f} s ({wp:.3f}); {n} calls, "
          f"{(cp - ct) / n * 1e6:.2f} us CPU per call beyond the terms law; "
          f"callable/built-in {cp / cb:.1f}x; load {load:.2f}")


def with_calls(f):
    calls[0] = 0
    c, w, _ = timed(f)
    return c, w, calls[0]


report("basin 3x2", [
    timed(lambda: wobble.basin(p, *AXES, **SMALL)),
    timed(lambda: wobble.basin(p, *AXES, controller=terms, **SMALL)),
    with_calls(lambda: wobble.basin(p, *AXES, controller=py, **SMALL)),
])
report("ensemble 40 runs", [
    timed(lambda: wobble.ensemble(p, 0.2, **NOISY)),
    timed(lambda: wobble.ensemble(p, 0.2, controller=terms, **NOISY)),
    with_calls(lambda: wobble.ensemble(p, 0.2, controller=py, **NOISY)),
])
