"""scipy solve_ivp(DOP853) on the Arenstorf orbit over one period (HNW I, §II.0), the same
problem as benches/ode.rs. Prints position error |x(T) - x(0)|, rhs evaluations and the
median wall time. Run: python3 arenstorf_scipy.py (needs numpy, scipy)."""
import time
import numpy as np
from scipy.integrate import solve_ivp

MU = 0.012277471
T = 17.0652165601579625588917206249
X0 = np.array([0.994, 0.0, 0.0, -2.00158510637908252240537862224])


def f(t, y):
    mup = 1.0 - MU
    d1 = ((y[0] + MU) ** 2 + y[1] ** 2) ** 1.5
    d2 = ((y[0] - mup) ** 2 + y[1] ** 2) ** 1.5
    return [y[2], y[3],
            y[0] + 2 * y[3] - mup * (y[0] + MU) / d1 - MU * (y[0] - mup) / d2,
            y[1] - 2 * y[2] - mup * y[1] / d1 - MU * y[1] / d2]


for method, tol in [("DOP853", 1e-12), ("DOP853", 1e-9), ("RK45", 1e-9)]:
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        sol = solve_ivp(f, (0.0, T), X0, method=method, rtol=tol, atol=tol)
        times.append(time.perf_counter() - t0)
    x = sol.y[:, -1]
    err = np.hypot(x[0] - X0[0], x[1])
    print(f"scipy {method} tol {tol:g}: position error {err:.2e}, nfev {sol.nfev}, "
          f"steps {sol.t.size - 1}, median {1e3 * np.median(times):.2f} ms")
