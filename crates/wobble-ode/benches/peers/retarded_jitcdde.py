"""JiTCDDE (Bogacki-Shampine 3(2) with Hermite history, compiled C) on the retarded equation
x'(t) = -2 x(t) + x(t-1), x = 1 on [-1, 0], the same problem as the `retarded_t10_*` cases of
benches/neutral.rs. Exact x(10) from the piecewise recursion x(k+s) = a_k + b_k(s) e^{-2s}
(derived in tests/all/neutral.rs). Prints error at t = 10, and the median wall time of the
integration (compilation excluded). Run: python3 retarded_jitcdde.py (needs jitcdde, gcc)."""
import math
import time
import numpy as np
from jitcdde import jitcdde, y, t as T

LAM, P, Q = -2.0, 0.0, 1.0


def exact(t_end):
    """x(t_end), t_end integer, via the polynomial x exponential recursion."""
    def ev(c, s):
        return sum(ci * s ** i for i, ci in enumerate(c))

    def der(c):
        return [i * ci for i, ci in enumerate(c)][1:] or [0.0]

    a, b, start = [1.0], [0.0], 1.0
    for _ in range(int(t_end)):
        A = [P * u + Q * v for u, v in zip(der(a) + [0.0] * len(a), a)]
        db = der(b) + [0.0] * len(b)
        B = [P * (u + LAM * v) + Q * v for u, v in zip(db, b)]
        alpha, dm, lp = [0.0] * len(A), A, LAM
        while any(dm):
            alpha = [x - d / lp for x, d in zip(alpha, dm + [0.0] * len(alpha))]
            dm, lp = der(dm), lp * LAM
        beta = [0.0] + [v / (i + 1) for i, v in enumerate(B)]
        beta[0] = start - ev(alpha, 0.0)
        start = ev(alpha, 1.0) + ev(beta, 1.0) * math.exp(LAM)
        a, b = alpha, beta
    return start


X10 = exact(10)
dde = jitcdde([LAM * y(0) + Q * y(0, T - 1.0)], verbose=False)
dde.compile_C(verbose=False)
for tol in [1e-6, 1e-8, 1e-10]:
    times, err = [], None
    for _ in range(5):
        dde.purge_past()
        dde.constant_past([1.0], time=0.0)
        dde.set_integration_parameters(atol=tol, rtol=tol, first_step=1e-3, max_step=1.0)
        t0 = time.perf_counter()
        dde.step_on_discontinuities()
        x = dde.integrate(10.0)[0]
        times.append(time.perf_counter() - t0)
        err = abs(x - X10)
    print(f"jitcdde tol {tol:g}: x(10) error {err:.2e} (rel {err / abs(X10):.2e}), "
          f"median {1e3 * np.median(times):.2f} ms")
print(f"exact x(10) = {X10:.16e}")
