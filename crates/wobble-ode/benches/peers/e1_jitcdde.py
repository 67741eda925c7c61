"""Side by side: JiTCDDE and wobble on the delayed PD skater E.1 (issue 28 item 1).

The neutral equation (3.4.3) of case E.1 from the smooth history phi(t) = 0.05 sin 3t,
sigma(t) = 0.15 cos 3t, X = V t, Y = psi = 0 on [-tau, 0] to t = 20 s. wobble's runs
(DOP853 at rtol 1e-3 ... 1e-10, atol = rtol/100, in process, best of N) come from
`cargo run --release -p wobble --example e1_peer N`, which also prints the model's
coefficients and the reference state at 20 s (DOP853 at rtol 1e-13); JiTCDDE (Bogacki-
Shampine 3(2) with Hermite history, compiled C, its neutral term through `dy`) runs the
same equations at rtol 1e-6 ... 1e-10 (atol = rtol/100), best of N wall times of
`integrate` after the history is set (compilation excluded). The error is |X(20) - X_ref|.

Run from the repository root (needs jitcdde, sympy, numpy, gcc; see README.md):
    /tmp/peers-venv/bin/python crates/wobble-ode/benches/peers/e1_jitcdde.py [N]
"""
import json
import math
import subprocess
import sys
import time

import numpy as np
import symengine as se
from jitcdde import dy, jitcdde, t as T, y

N = int(sys.argv[1]) if len(sys.argv) > 1 else 200
out = subprocess.run(
    ["cargo", "run", "--quiet", "--release", "-p", "wobble", "--example", "e1_peer", str(N)],
    check=True, capture_output=True, text=True,
).stdout
W = json.loads(out)
m = W["model"]
ag2, ast2, av, th, ta, V = (m["alpha_g"] ** 2, m["alpha_st"] ** 2, m["alpha_V"], m["theta_h"],
                            m["theta_a"], m["V"])
tau, p, d = m["tau"], m["p"], m["d"]
xref = W["reference_x20"]

# state (sigma, phi, X, Y, psi); the delayed PD torque m_c = p phi(t-tau) + d sigma(t-tau),
# its rate p sigma(t-tau) + d sigma'(t-tau) (the neutral term), the sinh spring beta = asinh(m_c)
sig, phi, psi = y(0), y(1), y(4)
mc = p * y(1, T - tau) + d * y(0, T - tau)
dmc = p * y(0, T - tau) + d * dy(0, T - tau)
beta = se.asinh(mc)
sb, cb = se.sin(beta), se.cos(beta)
s, c = se.sin(phi), se.cos(phi)
f0 = -av * av * th * c * sb + av * av * th * th * s * c * sb * sb + ag2 * s - ast2 * mc
f1 = -av * ta * c * cb
f = [
    f0 + f1 * dmc / se.sqrt(1 + mc * mc),
    sig,
    V * (se.cos(psi) + ta * sb * se.sin(psi)),
    V * (se.sin(psi) - ta * sb * se.cos(psi)),
    -av * th * sb,
]
dde = jitcdde(f, verbose=False)
dde.compile_C(verbose=False)


def history():
    # Hermite anchors of the exact history: 60 points on [-tau, 0]
    dde.purge_past()
    for tk in np.linspace(-tau, 0.0, 60):
        s3, c3 = math.sin(3 * tk), math.cos(3 * tk)
        dde.add_past_point(tk, [0.15 * c3, 0.05 * s3, V * tk, 0.0, 0.0],
                           [-0.45 * s3, 0.15 * c3, V, 0.0, 0.0])


rows = []
for k in range(6, 11):
    rtol = 10.0 ** -k
    best, err = math.inf, None
    for _ in range(max(5, N // 20)):
        history()
        dde.set_integration_parameters(rtol=rtol, atol=rtol * 1e-2, first_step=1e-3,
                                       max_step=tau)
        t0 = time.perf_counter()
        dde.step_on_discontinuities()
        x = dde.integrate(20.0)
        best = min(best, time.perf_counter() - t0)
        err = abs(x[2] - xref[2])
    rows.append({"rtol": rtol, "dX": err, "best_s": best})

print(f"E.1, smooth history, to t = 20 s; reference X(20) = {xref[2]:.15f} "
      f"(rtol 1e-12 and 1e-13 agree to {W['reference_spread_dX']:.1e}); best of {N} (wobble), "
      f"{max(5, N // 20)} (JiTCDDE)")
print("| solver | rtol | steps | abs(dX) at 20 s | time [ms] | µs per step |")
print("|---|---|---|---|---|---|")
for r in W["wobble"]:
    print(f"| wobble DOP853 | {r['rtol']:.0e} | {r['steps']} | {r['dX']:.1e} | "
          f"{1e3 * r['best_s']:.3f} | {r['us_per_step']:.2f} |")
for r in rows:
    print(f"| JiTCDDE | {r['rtol']:.0e} | | {r['dX']:.1e} | {1e3 * r['best_s']:.2f} | |")
# at equal accuracy: the cheapest wobble run at least as accurate as each JiTCDDE run
for r in rows:
    ok = [w for w in W["wobble"] if w["dX"] <= r["dX"]]
    if ok:
        w = min(ok, key=lambda w: w["best_s"])
        print(f"JiTCDDE rtol {r['rtol']:.0e} (|dX| {r['dX']:.1e}, {1e3 * r['best_s']:.2f} ms) "
              f"against wobble rtol {w['rtol']:.0e} (|dX| {w['dX']:.1e}, "
              f"{1e3 * w['best_s']:.3f} ms): {r['best_s'] / w['best_s']:.0f}x")
