"""Every error class: invalid input is ParamError (a ValueError) with the CLI's message;
computations that fail are WobbleError subclasses; nothing panics."""

import os

import pytest

import wobble


def test_hierarchy():
    assert issubclass(wobble.ParamError, ValueError)
    for cls in (wobble.SimulationError, wobble.AnalysisError, wobble.InternalError):
        assert issubclass(cls, wobble.WobbleError)
        assert not issubclass(cls, ValueError)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: wobble.Params(Vv=3), "unknown key `Vv`; did you mean `V`"),
        (lambda: wobble.Params(case="Z.9"), "unknown case `Z.9`"),
        (lambda: wobble.Params(model="scooter"), "unknown model `scooter`"),
        (lambda: wobble.Params(h=float("nan")), "h = NaN: must be a finite number"),
        (lambda: wobble.Params(a=1.0), "a = 1"),
        (lambda: wobble.Params(V="fast"), "V"),
        (lambda: wobble.Params(V=True), "expected a number"),
        (lambda: wobble.Params(spring=1), "spring"),
        (lambda: wobble.Params(spring="cubic"), "spring"),
        (lambda: wobble.Params().get("W"), "unknown key `W`"),
        (lambda: wobble.Params.from_toml("/nonexistent/board.toml"), "cannot read parameter file"),
        (lambda: wobble.stability(wobble.Params(), model="scooter"), "unknown model"),
        (lambda: wobble.simulate(wobble.Params(), t_end=-1.0), "t_end = -1"),
        (lambda: wobble.simulate(wobble.Params(), rtol=0.0), "rtol = 0"),
        (lambda: wobble.simulate(wobble.Params(), method="euler"), "method"),
        (lambda: wobble.simulate(wobble.Params(tau=0.2), model="pd"), "has no delay"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 0, 100, 10), y=("P", 0, 1, 10)), "both axes"),
        (lambda: wobble.sweep(wobble.Params(), x=("Q", 0, 100, 10), y=("D", 0, 1, 10)), "unknown parameter `Q`"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 5, 1, 10), y=("D", 0, 1, 10)), "range of P"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 0, 1), y=("D", 0, 1, 10)), "expected"),
        (lambda: wobble.sweep(wobble.Params(), x="P:0:1", y=("D", 0, 1, 10)), "KEY:MIN:MAX:POINTS"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 0, 1, 2), y=("D", 0, 1, 2), progress=3), "progress"),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), model="constant-speed"), "controlled model"),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), perturb="psi"), "psi"),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), threads=0), "threads = 0"),
        (lambda: wobble.equilibria(wobble.Params(), model="pd"), "self-balancing boards only"),
        (lambda: wobble.orbits(wobble.Params(), vary="h", start=0.5, stop=1.0), "cannot continue in `h`"),
        (lambda: wobble.orbits(wobble.Params(model="pd"), vary="P", start=40, stop=70), "delayed PD skater only"),
        (lambda: wobble.simulate(wobble.Params(case="E.4"), t_end=5).at(7.0), "outside"),
        (lambda: wobble.simulate(wobble.Params(case="E.4"), t_end=5).sample(1), "n = 1"),
    ],
)
def test_param_errors(call, match):
    with pytest.raises(wobble.ParamError, match=match):
        call()


def test_from_toml_refuses_what_is_not_a_small_regular_file(tmp_path):
    # issue 26: a FIFO blocked the open for ever and /dev/zero was read until memory ran
    # out; the CLI's reader (wobble::file::read_small) refuses both at once
    fifo = tmp_path / "board.toml"
    os.mkfifo(fifo)
    with pytest.raises(wobble.ParamError, match=r"not a regular file \(a FIFO\)"):
        wobble.Params.from_toml(fifo)
    with pytest.raises(wobble.ParamError, match=r"not a regular file \(a character device\)"):
        wobble.Params.from_toml("/dev/zero")
    big = tmp_path / "big.toml"
    with open(big, "wb") as f:
        f.truncate((1 << 20) + 1)
    with pytest.raises(wobble.ParamError, match="larger than 1024 KiB"):
        wobble.Params.from_toml(big)


def test_simulation_error():
    # a run that cannot fit the step limit is refused before it starts (issue 12): 20 s
    # of the delayed skater at τ = 0.294 s has a step boundary every τ, ≥ 68 steps
    with pytest.raises(wobble.ParamError, match="t_end = 20"):
        wobble.simulate(wobble.Params(case="E.4"), t_end=20.0, max_steps=10)
    # one within that estimate stops when its steps reach the limit (E.4 needs 289)
    with pytest.raises(wobble.SimulationError, match="integration failed"):
        wobble.simulate(wobble.Params(case="E.4"), t_end=20.0, max_steps=70)
    # also with a user history
    with pytest.raises(wobble.SimulationError, match="integration failed"):
        wobble.simulate(
            wobble.Params(case="E.4"), t_end=20.0, max_steps=70,
            history=lambda t: ([0.0, 0.0, 2.0 * t, 0.0, 0.0], [0.0, 0.0, 2.0, 0.0, 0.0]),
        )


def test_analysis_error():
    # no Hopf point of the delayed skater for P in [40, 41] at case E.4 (it lies at P ≈ 55.67)
    with pytest.raises(wobble.AnalysisError, match="no Hopf point"):
        wobble.orbits(wobble.Params(case="E.4"), vary="P", start=40, stop=41)


def test_errors_are_one_line():
    for call in (lambda: wobble.Params(Vv=3), lambda: wobble.simulate(wobble.Params(), t_end=0)):
        with pytest.raises(wobble.ParamError) as e:
            call()
        assert "\n" not in str(e.value)


def test_a_model_that_cannot_be_built_is_a_simulation_error_for_every_history():
    # the controlled models need s_t > 0 (m_c = M_c/s_t, (3.1.14)); the same class and
    # message whether the library's simulate or the user-history driver builds the model
    p = wobble.Params(case="E.4", s_t=0.0)
    with pytest.raises(wobble.SimulationError, match="s_t = 0") as a:
        wobble.simulate(p)
    with pytest.raises(wobble.SimulationError, match="s_t = 0") as b:
        wobble.simulate(p, history=lambda t: ([0.0] * 5, [0.0] * 5))
    assert str(a.value) == str(b.value)
