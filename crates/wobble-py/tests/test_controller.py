"""A user control law (issue 27): wobble.Controller with terms or a callable, in stability
and simulate, against the built-in PD law and the library's numbers; bad input refused."""

import numpy as np
import pytest

import wobble


@pytest.fixture(scope="module")
def e1():
    p = wobble.Params(case="E.1")
    return p


def pd_terms(p, tp, td):
    return wobble.Controller(terms=[(p.P, "phi", tp), (p.D, "sigma", td)])


def test_terms_pd_is_the_builtin_law_bit_for_bit(e1):
    # the same products as (3.4.1) (p = P/s_t by the same division): the runs agree exactly
    ref = wobble.simulate(e1, t_end=5.0)
    sim = wobble.simulate(e1, t_end=5.0, controller=pd_terms(e1, e1.tau, e1.tau))
    np.testing.assert_array_equal(sim.t, ref.t)
    np.testing.assert_array_equal(sim.y, ref.y)
    a = wobble.stability(e1)
    b = wobble.stability(e1, controller=pd_terms(e1, e1.tau, e1.tau))
    assert a.verdict == b.verdict and a.unstable_root_count == b.unstable_root_count
    # another root method for one delay ((3.4.8) vs the several-delays collocation)
    np.testing.assert_allclose(b.rightmost_roots[:4], a.rightmost_roots[:4], rtol=1e-9, atol=1e-9)


def test_terms_with_two_delays_are_tau_p_tau_d(e1):
    # the same quasi-polynomial as the parameters' separate delays: the same report
    two = e1.replace(tau_P=0.1, tau_D=0.294)
    a = wobble.stability(two)
    b = wobble.stability(e1, controller=pd_terms(e1, 0.1, 0.294))
    np.testing.assert_array_equal(a.rightmost_roots, b.rightmost_roots)
    assert a.unstable_root_count == b.unstable_root_count == 0


def test_callable_law_equals_the_terms_law(e1):
    # M_c = P φ(t − τ_P) + D σ(t − τ_D) written in Python: its rate is a central difference
    # (exact for a linear law but for rounding, ~1e-10 relative), so the runs agree to the
    # integration tolerance, not bit for bit
    P, D = e1.P, e1.D

    def law(t, phi, sigma):
        return P * phi[0] + D * sigma[1]

    c = wobble.Controller(law=law, lags=[0.1, 0.294])
    assert c.lags == [0.1, 0.294]
    ref = wobble.simulate(e1, t_end=4.0, controller=pd_terms(e1, 0.1, 0.294), rtol=1e-10, atol=1e-12)
    sim = wobble.simulate(e1, t_end=4.0, controller=c, rtol=1e-10, atol=1e-12)
    a, b = ref.sample(401), sim.sample(401)
    np.testing.assert_allclose(b["phi"], a["phi"], atol=1e-8)
    np.testing.assert_allclose(b["M_c"], a["M_c"], atol=1e-6)


def test_callable_exceptions_propagate(e1):
    class Boom(Exception):
        pass

    def law(t, phi, sigma):
        if t > 0.5:
            raise Boom("at %.3f" % t)
        return 0.0

    with pytest.raises(Boom):
        wobble.simulate(e1, t_end=2.0, controller=wobble.Controller(law=law, lags=[0.2]))

    def nan_law(t, phi, sigma):
        return float("nan") if t > 0.5 else 0.0

    with pytest.raises(wobble.ParamError, match=r"M_c must be a finite number"):
        wobble.simulate(e1, t_end=2.0, controller=wobble.Controller(law=nan_law, lags=[0.2]))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(terms=[]), r"^controller = 0: at least one term"),
        (dict(terms=[(1.0, "psi", 0.1)]), r"^controller term 0 signal = \"psi\""),
        (dict(terms=[(1.0, "phi", -0.1)]), r"^controller term 0 delay = -0.1"),
        (dict(terms=[(float("inf"), "phi", 0.1)]), r"^controller term 0 gain = inf"),
        (dict(terms=[(1.0, "sigma_dot", 0.1)]), r"acceleration feedback makes the skater"),
        (dict(terms=[(1.0, "phi")]), r"^controller term 0 = \(1.0, 'phi'\)"),
        (dict(law=lambda t, f, s: 0.0), r"^lags: a callable law needs its lags"),
        (dict(law=lambda t, f, s: 0.0, lags=[0.2, 0.1]), r"^lags\[1\] = 0.1"),
        (dict(), r"^controller: give terms"),
    ],
)
def test_bad_controllers_are_refused_in_one_line(kwargs, match):
    with pytest.raises(wobble.ParamError, match=match) as e:
        wobble.Controller(**kwargs)
    assert "\n" not in str(e.value)


def test_callable_stability_is_its_linearisation(e1):
    # a callable linear in φ, σ linearises to its gains bit for bit (central differences of
    # step 2^-20, a power of two): the same report as the terms law of those gains
    P, D = e1.P, e1.D
    c = wobble.Controller(law=lambda t, phi, sigma: P * phi[0] + D * sigma[1], lags=[0.1, 0.294])
    a = wobble.stability(e1, controller=pd_terms(e1, 0.1, 0.294))
    b = wobble.stability(e1, controller=c)
    np.testing.assert_array_equal(a.rightmost_roots, b.rightmost_roots)
    assert a.unstable_root_count == b.unstable_root_count == 0


# a small map of E.1 to a 2 s horizon, to the horizon (capture = 0: what a user law does)
SMALL = dict(horizon=2.0, capture=0.0, coarse=4, refine=3)
AXES = (("V", 1.8, 2.6, 3), ("h", 1.6, 1.8, 2))


def pd_callable(p, calls=None):
    P, D = p.P, p.D

    def law(t, phi, sigma):
        if calls is not None:
            calls[0] += 1
        return P * phi[0] + D * sigma[0]

    return wobble.Controller(law=law, lags=[p.tau])


def test_callable_basin_is_the_builtin_basin(e1):
    # the callable P φ(t − τ) + D σ(t − τ): its linearisation is (P, D) exactly, so the
    # verdicts are the built-in ones and the abscissae agree to 1e-9 (the several-delays
    # collocation against (3.4.8)'s root finder); its pushes differ from the built-in runs
    # by its rate's central difference (~1e-10 relative), far below the pushes' lattice
    # spacing, so the brackets are the built-in ones exactly and the fall times to 1e-6;
    # the terms law simulates bit for bit, so its brackets and fall times are exact
    ref = wobble.basin(e1, *AXES, **SMALL)
    assert np.isfinite(ref.fall_push).any()
    for c in (pd_callable(e1), pd_terms(e1, e1.tau, e1.tau)):
        m = wobble.basin(e1, *AXES, controller=c, **SMALL)
        np.testing.assert_array_equal(m.status, ref.status)
        np.testing.assert_array_equal(m.safe_push, ref.safe_push)
        np.testing.assert_array_equal(m.fall_push, ref.fall_push)
        np.testing.assert_array_equal(m.verdict, ref.verdict)
        np.testing.assert_array_equal(m.d_tilde, ref.d_tilde)
        np.testing.assert_allclose(m.abscissa, ref.abscissa, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(m.fall_time, ref.fall_time, rtol=0, atol=1e-6)


def test_callable_ensemble_is_the_builtin_ensemble(e1):
    # the same falls exactly, fall times and variances to 1e-9 (the drift's cancelling
    # term is rounded differently, and the callable's rate is a central difference)
    kw = dict(runs=24, t_end=4.0, threads=1)
    ref = wobble.ensemble(e1, 0.2, **kw)
    assert 0 < ref.falls < ref.runs
    e = wobble.ensemble(e1, 0.2, controller=pd_callable(e1), **kw)
    assert (e.falls, e.failures) == (ref.falls, ref.failures)
    np.testing.assert_allclose(e.fall_times, ref.fall_times, rtol=1e-9)
    np.testing.assert_allclose(
        e.stationary["var_phi"], ref.stationary["var_phi"], rtol=1e-9
    )


def test_callable_surveys_refuse_in_one_line(e1):
    c = pd_callable(e1)
    with pytest.raises(wobble.ParamError, match=r"^threads = 2: a Python callable law runs on one thread") as e:
        wobble.basin(e1, *AXES, controller=c, threads=2, **SMALL)
    assert "\n" not in str(e.value)
    with pytest.raises(wobble.ParamError, match=r"^x = P: a map with a user control law cannot vary P"):
        wobble.basin(e1, ("P", 40, 60, 2), AXES[1], controller=c, **SMALL)
    two = wobble.Controller(law=lambda t, f, s: 0.0, lags=[0.1, 0.2])
    with pytest.raises(wobble.ParamError, match=r"the noisy runs take a user law of one lag"):
        wobble.ensemble(e1, 0.1, controller=two, runs=2)
    biased = wobble.Controller(law=lambda t, f, s: 1.0 + e1.P * f[0], lags=[0.2])
    with pytest.raises(wobble.ParamError, match=r"a torque of 0 at straight running"):
        wobble.basin(e1, *AXES, controller=biased, **SMALL)
    with pytest.raises(wobble.ParamError, match=r"a torque of 0 at straight running"):
        wobble.stability(e1, controller=biased)


def test_callable_basin_raises_the_callables_exception(e1):
    class Boom(Exception):
        pass

    def law(t, phi, sigma):
        if t > 0.5:
            raise Boom("at %.3f" % t)
        return e1.P * phi[0] + e1.D * sigma[0]

    with pytest.raises(Boom):
        wobble.basin(e1, *AXES, controller=wobble.Controller(law=law, lags=[e1.tau]), **SMALL)


def test_analyses_that_do_not_take_a_law_refuse(e1):
    with pytest.raises(wobble.ParamError, match=r"^simulate: model pd with a terms law: .* use model delayed-pd$"):
        wobble.simulate(e1, model="pd", controller=pd_terms(e1, 0.1, 0.2))
    with pytest.raises(wobble.ParamError, match=r"^tau_P = 0.1: a user control law replaces"):
        wobble.simulate(e1.replace(tau_P=0.1), controller=pd_terms(e1, 0.1, 0.2))


def test_a_chart_with_limits_is_the_unlimited_chart_with_the_reports_note(e1):
    # the chart is the linear analysis, which a torque limit leaves unchanged inside it
    # (slope 1 at M_c = 0): the same cells, bit for bit, and the stability report's note
    # (wobble::sweep::SweepOptions::notes; the CLI and the explorer say the same)
    x, y = ("P", 40, 70, 7), ("D", 10, 30, 5)
    plain = wobble.sweep(e1, x, y)
    lim = e1.replace(M_max=3.0, saturation="smooth")
    g = wobble.sweep(lim, x, y)
    np.testing.assert_array_equal(g.verdict, plain.verdict)
    np.testing.assert_array_equal(g.unstable, plain.unstable)
    assert plain.notes == []
    note = wobble.stability(lim).to_dict()["notes"]
    assert g.notes == note and note[0].startswith("limits are nonlinear only: the torque limit M_max = 3 N m")
