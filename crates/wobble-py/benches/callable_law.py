"""Cost of a Python callable control law in wobble.simulate (issue 27).

Runs Table E.1's skater for 20 s with the terms law {P φ(t − 0.1), D σ(t − 0.294)} (Rust)
and the same law as a Python callable, and prints the time per right-hand-side evaluation
and per Python call (3 calls per evaluation: the torque and a central difference for its
rate). `python benches/callable_law.py` in the package's venv.
"""

import time

import wobble

p = wobble.Params(case="E.1")
calls = [0]


def law(t, phi, sigma):
    calls[0] += 1
    return p.P * phi[0] + p.D * sigma[1]


def best(f, n=5):
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        r = f()
        out.append(time.perf_counter() - t0)
    return min(out), r


terms = wobble.Controller(terms=[(p.P, "phi", 0.1), (p.D, "sigma", 0.294)])
py = wobble.Controller(law=law, lags=[0.1, 0.294])
t_terms, s_terms = best(lambda: wobble.simulate(p, t_end=20.0, controller=terms))
calls[0] = 0
t_py, s_py = best(lambda: wobble.simulate(p, t_end=20.0, controller=py), n=1)
n_py = calls[0]
ev_terms = s_terms.stats["rhs_evaluations"]
ev_py = s_py.stats["rhs_evaluations"]
print(f"terms law (Rust): {t_terms * 1e3:.2f} ms, {ev_terms} rhs evaluations, "
      f"{t_terms / ev_terms * 1e9:.0f} ns per evaluation")
print(f"Python callable:  {t_py * 1e3:.2f} ms, {ev_py} rhs evaluations, {n_py} calls, "
      f"{t_py / ev_py * 1e6:.2f} us per evaluation, {(t_py - t_terms) / n_py * 1e6:.2f} us per call")
