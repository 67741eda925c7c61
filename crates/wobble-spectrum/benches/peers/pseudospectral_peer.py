#!/usr/bin/env python3
"""Python + numpy (LAPACK) pseudospectral peer for the rightmost root of the thesis's
neutral quasi-polynomial (3.4.8), for comparison with `cargo bench -p wobble-spectrum`.

Same method as `wobble_spectrum::Pseudospectral`: Chebyshev collocation of the generator of
the companion-form neutral system, LAPACK eigenvalues (numpy.linalg.eigvals), then Newton on
the exact D(λ) for the rightmost candidate to |D| <= 1e-12 * scale. Prints time per point.

    python3 -m venv /tmp/peervenv && /tmp/peervenv/bin/pip install numpy scipy
    /tmp/peervenv/bin/python crates/wobble-spectrum/benches/peers/pseudospectral_peer.py
"""
import math
import timeit

import numpy as np

AG2 = 9.81 / 0.85
AST2 = 100.0 / (75.0 * 0.85**2)
TAN63 = math.tan(math.radians(63.0))
TH_H = (0.85 / 0.3937) * TAN63
TH_A = (0.05 / 0.3937) * TAN63
AV = 2.0 / 0.85
P, D, TAU = 0.5, 0.2, 0.294
C = AV * TH_A * D
B = (AST2 + AV**2 * TH_H) * D + AV * TH_A * P
K = (AST2 + AV**2 * TH_H) * P
G = AG2


def cheb(n):
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.hstack([2.0, np.ones(n - 1), 2.0]) * (-1.0) ** np.arange(n + 1)
    X = np.tile(x, (n + 1, 1)).T
    dX = X - X.T
    Dm = np.outer(c, 1.0 / c) / (dX + np.eye(n + 1))
    Dm -= np.diag(Dm.sum(axis=1))
    return Dm


def generator(n):
    # x = (y, y'), y'' = g y - c y''(t-τ) - b y'(t-τ) - k y(t-τ)
    A = np.array([[0.0, 1.0], [G, 0.0]])
    Bm = np.array([[0.0, 0.0], [-K, -B]])
    Cm = np.array([[0.0, 0.0], [0.0, -C]])
    Dm = cheb(n) * (2.0 / TAU)
    m = 2 * (n + 1)
    M = np.kron(Dm, np.eye(2))
    top = np.kron(Dm[n:n + 1, :], Cm)
    top[:, 0:2] += A
    top[:, 2 * n:2 * n + 2] += Bm
    M[0:2, :] = top
    return M


def dfun(l):
    e = np.exp(-l * TAU)
    v = (1 + C * e) * l * l + B * e * l + K * e - G
    dv = 2 * l * (1 + C * e) + B * e - TAU * e * (C * l * l + B * l + K)
    r = abs(l)
    sc = r * r + G + math.exp(-l.real * TAU) * (abs(C) * r * r + abs(B) * r + abs(K))
    return v, dv, sc


def rightmost(n):
    ev = np.linalg.eigvals(generator(n))
    l = complex(ev[np.argmax(ev.real)])
    for _ in range(50):
        v, dv, sc = dfun(l)
        if abs(v) <= 1e-13 * sc:
            break
        l -= v / dv
    v, _, sc = dfun(l)
    assert abs(v) <= 1e-12 * sc
    return l, ev


if __name__ == "__main__":
    ref, _ = rightmost(48)
    print(f"reference rightmost root (N=48 + Newton): {ref.real:.15f} {ref.imag:+.15f}i")
    for n in (6, 8, 12, 16, 20, 24):
        l, ev = rightmost(n)
        raw = ev[np.argmax(ev.real)]
        reps = 2000
        t = min(timeit.repeat(lambda: rightmost(n), number=reps, repeat=3)) / reps
        print(f"N={n:2d}  raw error {abs(raw - ref):.1e}  refined error {abs(l - ref):.1e}  "
              f"{t * 1e6:7.1f} us/point")
