"""Simulation with built-in and user histories, dense output, samples, shapes and dtypes."""

import numpy as np
import pytest

import wobble


@pytest.fixture(scope="module")
def e4():
    return wobble.Params(case="E.4")


def straight_line(p, x0):
    """(E.0.1): σ = φ = 0, X(t) = X(0) + V t, Y, ψ held — the built-in default history."""

    def h(t):
        return [0.0, 0.0, x0[2] + p.V * t, x0[3], x0[4]], [0.0, 0.0, p.V, 0.0, 0.0]

    return h


def test_callable_straight_line_history_reproduces_builtin_run_exactly(e4):
    # the same arithmetic in Python and Rust: the runs must agree to the last bit
    ref = wobble.simulate(e4, t_end=20.0)
    sim = wobble.simulate(e4, t_end=20.0, history=straight_line(e4, ref.y[0]))
    assert sim.history == "callable" and ref.history == "straight-line"
    np.testing.assert_array_equal(sim.t, ref.t)
    np.testing.assert_array_equal(sim.y, ref.y)
    assert sim.stats == ref.stats
    assert sim.outcome == ref.outcome
    a, b = sim.sample(501), ref.sample(501)
    for k in b:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_callable_constant_history_reproduces_builtin_constant(e4):
    ref = wobble.simulate(e4, t_end=10.0, history="constant")
    x0 = ref.y[0].tolist()
    sim = wobble.simulate(e4, t_end=10.0, history=lambda t: (x0, [0.0] * 5))
    np.testing.assert_array_equal(sim.y, ref.y)
    np.testing.assert_array_equal(sim.sample(201)["M_c"], ref.sample(201)["M_c"])


def test_custom_history_agrees_between_dop853_and_dopri5(e4):
    # an independent check of a history no built-in offers: a swaying skater before t = 0
    # (φ = 0.02 sin 3t); two Runge–Kutta pairs of different order at tight tolerances
    # must give the same trajectory
    def sway(t):
        phi, sigma = 0.02 * np.sin(3 * t), 0.06 * np.cos(3 * t)
        return [sigma, phi, e4.V * t, 0.0, 0.0], [-0.18 * np.sin(3 * t), sigma, e4.V, 0.0, 0.0]

    p = e4.replace(sigma=0.06)  # continuous at t = 0: σ(0) = 0.06, φ(0) = 0
    a = wobble.simulate(p, t_end=8.0, rtol=1e-11, atol=1e-13, method="dop853", history=sway)
    b = wobble.simulate(p, t_end=8.0, rtol=1e-11, atol=1e-13, method="dopri5", history=sway)
    ts = np.linspace(0, 8, 81)
    np.testing.assert_allclose(a.at(ts), b.at(ts), atol=1e-8)
    # and it differs from the straight-line start (the history matters)
    c = wobble.simulate(p, t_end=8.0)
    assert np.abs(a.at(ts)[:, 1] - c.at(ts)[:, 1]).max() > 1e-3


def test_continuation_from_a_previous_simulation(e4):
    # 0–10 s, then 10–20 s with the first run as history, against one 0–20 s run: the same
    # trajectory within the integration tolerance
    first = wobble.simulate(e4, t_end=10.0, rtol=1e-11, atol=1e-13)
    second = wobble.simulate(e4, t_end=20.0, rtol=1e-11, atol=1e-13, history=first)
    whole = wobble.simulate(e4, t_end=20.0, rtol=1e-11, atol=1e-13)
    assert second.history == "simulation"
    assert second.t_start == first.t_final == 10.0 and second.t_final == 20.0
    np.testing.assert_array_equal(second.y[0], first.y[-1])
    ts = np.linspace(10, 20, 51)
    np.testing.assert_allclose(second.at(ts), whole.at(ts), atol=1e-7)
    smp = second.sample(11)
    assert smp["t"][0] == 10.0 and smp["t"][-1] == 20.0
    np.testing.assert_allclose(smp["M_c"], whole.sample(21)["M_c"][10:], atol=1e-6)


def test_shapes_and_dtypes(e4):
    sim = wobble.simulate(e4, t_end=5.0)
    n = len(sim.t)
    assert sim.state_names == ["sigma", "phi", "X", "Y", "psi"]
    assert sim.t.dtype == np.float64 and sim.t.shape == (n,)
    assert sim.y.dtype == np.float64 and sim.y.shape == (n, 5)
    assert sim.at(1.0).shape == (5,)
    assert sim.at(np.float64(1.0)).shape == (5,)
    assert sim.at([0.5, 1.0, 2.0]).shape == (3, 5)
    assert sim.at(np.linspace(0, 5, 7)).shape == (7, 5)
    assert sim.at(2.0, derivative=True).shape == (5,)
    # the dense output passes through the steps
    k = n // 2
    np.testing.assert_allclose(sim.at(sim.t[k]), sim.y[k], rtol=0, atol=1e-14)
    # φ′ = σ (the first state is the derivative of the second), to the dense output's accuracy
    assert sim.at(2.0, derivative=True)[1] == pytest.approx(sim.at(2.0)[0], rel=1e-6)
    smp = sim.sample(11)
    assert list(smp) == ["t", "phi", "sigma", "psi", "X", "Y", "beta", "M_c"]
    assert all(v.shape == (11,) and v.dtype == np.float64 for v in smp.values())
    sb = wobble.simulate(wobble.Params(case="A.1"), t_end=2.0)
    assert sb.state_names[0] == "rho_tilde" and sb.y.shape[1] == 6
    assert list(sb.sample(5))[-2:] == ["rho", "energy_error"]


def test_outcome_and_ending():
    fell = wobble.simulate(wobble.Params(case="E.1", V=3.0), t_end=20.0)
    assert fell.ending == "fell" and 0 < fell.fall_time < 20
    assert fell.t_final == fell.fall_time
    assert "falls" in fell.outcome
    ok = wobble.simulate(wobble.Params(case="E.1"), t_end=20.0)
    assert ok.ending == "completed" and ok.fall_time is None


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    sim = wobble.simulate(wobble.Params(case="E.4"), t_end=2.0)
    df = sim.to_pandas(101)
    assert isinstance(df, pd.DataFrame) and df.index.name == "t"
    assert list(df.columns) == ["phi", "sigma", "psi", "X", "Y", "beta", "M_c"]
    assert len(df) == 101
    steps = sim.to_pandas(None)
    assert list(steps.columns) == sim.state_names and len(steps) == len(sim.t)


def test_history_errors(e4):
    def boom(t):
        raise RuntimeError("no history here")

    with pytest.raises(RuntimeError, match="no history here"):
        wobble.simulate(e4, history=boom)
    with pytest.raises(wobble.ParamError, match="must return"):
        wobble.simulate(e4, history=lambda t: ([0.0] * 4, [0.0] * 5))
    with pytest.raises(wobble.ParamError, match="must return"):
        wobble.simulate(e4, history=lambda t: "nope")
    with pytest.raises(wobble.ParamError, match="finite"):
        wobble.simulate(e4, history=lambda t: ([float("nan")] * 5, [0.0] * 5))
    with pytest.raises(wobble.ParamError, match="history"):
        wobble.simulate(e4, history="sideways")
    with pytest.raises(wobble.ParamError, match="history"):
        wobble.simulate(e4, history=42)
    with pytest.raises(wobble.ParamError, match="delayed skater"):
        wobble.simulate(e4, model="pd", history=lambda t: ([0.0] * 5, [0.0] * 5))
    short = wobble.simulate(e4, t_end=0.1)
    with pytest.raises(wobble.ParamError, match="covers"):
        wobble.simulate(e4, t_end=5.0, history=short)
    prev = wobble.simulate(e4, t_end=2.0)
    with pytest.raises(wobble.ParamError, match="t_end"):
        wobble.simulate(e4, t_end=1.0, history=prev)


def test_until_settled_matches_the_cli(cli_json):
    # E.1 decays; asked for 20 000 s it stops once |φ|, |σ| ≤ 1e-6 for 10 s (issue 18),
    # at the time `wobble simulate --until-settled` reports: the same run, bit for bit
    p = wobble.Params(case="E.1")
    sim = wobble.simulate(p, t_end=20000.0, until_settled=True)
    assert sim.ending == "settled"
    assert 10.0 < sim.t_final < 200.0
    quiet = np.all(np.abs(sim.y[:, :2]) <= 1e-6, axis=1)
    assert quiet[-1] and not quiet.all()
    v = cli_json("simulate", "--case", "E.1", "--t-end", "20000", "--until-settled")
    assert v["ending"] == "settled"
    assert v["t_final"] == sim.t_final
    with pytest.raises(wobble.ParamError, match="settle_window"):
        wobble.simulate(p, until_settled=True, settle_window=-1.0)
