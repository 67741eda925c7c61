"""Every error class: invalid input is ParamError (a ValueError) with the CLI's message;
computations that fail are WobbleError subclasses; nothing panics."""

import os

import re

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
        # an alias is the canonical key to the rule (the library's resolver)
        (lambda: wobble.simulate(wobble.Params(**{"τ": 0.2}), model="pd"), "has no delay"),
        (lambda: wobble.simulate(wobble.Params(tau=0.1).replace(**{"τ": 0.2}), model="pd"), "has no delay"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 0, 100, 10), y=("P", 0, 1, 10)), "both axes"),
        (lambda: wobble.sweep(wobble.Params(), x=("Q", 0, 100, 10), y=("D", 0, 1, 10)), "unknown parameter `Q`"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 5, 1, 10), y=("D", 0, 1, 10)), "range of P"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 0, 1), y=("D", 0, 1, 10)), "expected"),
        (lambda: wobble.sweep(wobble.Params(), x="P:0:1", y=("D", 0, 1, 10)), "KEY:MIN:MAX:POINTS"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 0, 1, 2), y=("D", 0, 1, 2), progress=3), "progress"),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), model="constant-speed"), "basin: model constant-speed: a push"),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), perturb="psi"), "psi"),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), threads=0), "threads = 0"),
        (lambda: wobble.equilibria(wobble.Params(), model="pd"), "equilibria: model pd: the equilibria"),
        (lambda: wobble.orbits(wobble.Params(), vary="h", start=0.5, stop=1.0), "cannot continue in `h`"),
        (lambda: wobble.orbits(wobble.Params(model="pd"), vary="P", start=40, stop=70), "orbits: model pd: periodic orbits are computed for the delayed PD skater only"),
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


# --- issue 26 (Hardening II): silently accepted input, messages, unbounded numbers ---


def one_line_param_error(call):
    """The ParamError `call` raises, checked to be one line."""
    with pytest.raises(wobble.ParamError) as e:
        call()
    msg = str(e.value)
    assert "\n" not in msg, msg
    return msg


def test_assigning_a_symbol_is_a_param_error_naming_it_and_replace():
    p = wobble.Params()
    msg = one_line_param_error(lambda: setattr(p, "V", "x"))
    # the symbol, the value as given, what to do instead
    assert msg.startswith("p.V = 'x': Params are immutable"), msg
    assert "p.replace(V='x')" in msg
    msg = one_line_param_error(lambda: setattr(p, "Vv", 3))
    assert "`Vv` is no parameter, did you mean `V`?" in msg, msg
    one_line_param_error(lambda: delattr(p, "V"))
    assert p.V == wobble.Params().V  # unchanged
    # reading a misspelt symbol stays an AttributeError (hasattr relies on it), with a hint
    assert not hasattr(p, "Vv")
    with pytest.raises(AttributeError, match="did you mean `V`"):
        p.Vv


@pytest.mark.parametrize(
    "call,field",
    [
        (lambda: wobble.simulate(wobble.Params(case="E.4"), max_steps=-1), "max_steps = -1"),
        (lambda: wobble.simulate(wobble.Params(case="E.4"), max_steps=2**70), "max_steps = 1180591620717411303424"),
        (lambda: wobble.simulate(wobble.Params(case="E.4"), max_steps=2.5), "max_steps = 2.5"),
        (lambda: wobble.simulate(wobble.Params(case="E.4"), max_steps=True), "max_steps = True"),
        (lambda: wobble.simulate(wobble.Params(case="E.4"), t_end=1).sample(n=-3), "n = -3"),
        (lambda: wobble.sweep(wobble.Params(), x=("P", 0, 1, 3), y=("D", 0, 1, 3), ), None),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), threads=-1), "threads = -1"),
        (lambda: wobble.basin(wobble.Params(), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), coarse="4"), "coarse = '4'"),
        (lambda: wobble.ensemble(wobble.Params(case="E.1"), noise=0.1, runs=-5), "runs = -5"),
        (lambda: wobble.ensemble(wobble.Params(case="E.1"), noise=0.1, seed=-1), "seed = -1"),
        (lambda: wobble.design(wobble.Params(case="E.1"), grid=-1), "grid = -1"),
    ],
)
def test_a_whole_number_argument_out_of_its_type_is_a_param_error_naming_it(call, field):
    # PyO3 alone raises OverflowError("can't convert negative int to unsigned"), naming
    # nothing; src/args.rs reads every whole-number argument with its name
    if field is None:
        call()  # the valid call of the table's pattern runs
        return
    msg = one_line_param_error(call)
    # a declared option (wobble::options) says so in the declaration's words, prefixed
    # by its analysis; the other whole-number arguments in src/args.rs's
    declared = re.match(r"(simulate|basin|ensemble|design): " + re.escape(field) + r": expected a whole number", msg)
    assert declared or msg.startswith(field + ": must be a whole number from 0 to "), msg


def test_an_axis_of_2_63_points_is_a_param_error_naming_the_limit():
    # np.uint64(2**63) fits a usize; the point count of the grid did not (InternalError):
    # an axis has at most wobble::sweep::MAX_AXIS_POINTS = 1000000 points
    import numpy as np

    for n in (np.uint64(2**63), 2**63, 1_000_001):
        msg = one_line_param_error(
            lambda: wobble.sweep(wobble.Params(), x=("P", 0, 1, n), y=("D", 0, 1, 2))
        )
        assert msg == f"x: range of P: {int(n)} points; an axis has at most 1000000", msg
    for bad in (-1, 2**64, 1.5):
        msg = one_line_param_error(
            lambda: wobble.sweep(wobble.Params(), x=("P", 0, 1, bad), y=("D", 0, 1, 2))
        )
        assert msg.startswith("x: POINTS = "), msg


def test_one_parameter_under_two_names_is_refused():
    msg = one_line_param_error(lambda: wobble.Params(sigma=0.1, **{"initial.sigma": 0.2}))
    assert msg == "`sigma` and `initial.sigma` both set initial.sigma: give it once", msg
    msg = one_line_param_error(lambda: wobble.Params(tau=0.1, **{"τ": 0.2}))
    assert "both set tau" in msg
    # one name once is fine, and replace() is a new source
    assert wobble.Params(sigma=0.1).replace(sigma=0.2)["sigma"] == 0.2


def test_beta_without_damped_trucks_is_refused():
    # β(0) is a state only with c_t > 0 (docs/damping.md); with c_t = 0 nothing reads it
    msg = one_line_param_error(lambda: wobble.Params(beta=0.1))
    assert msg.startswith("initial.beta = 0.1: β(0) is a state only on damped trucks"), msg
    assert wobble.Params(beta=0.1, c_t=0.5)["beta"] == 0.1


def test_a_value_just_outside_a_bound_is_printed_with_its_digits():
    # 1.0000001e9 rounds to "1e9" in seven digits, which reads as allowed
    msg = one_line_param_error(lambda: wobble.Params(V=1.0000001e9))
    assert msg.startswith("V = 1.0000001e9: "), msg
    msg = one_line_param_error(lambda: wobble.Params(V=10**400))
    assert msg.startswith("V = 1000000000000"), msg
    assert "at most 1e9" in msg
    assert len(msg) < 200


def test_design_margins_echo_the_value_shortened():
    ok = dict(x="c_t:0:2:3", y="a:0:0.2:3", speeds="0.5:4:3")
    msg = one_line_param_error(lambda: wobble.design_chart(wobble.Params(case="E.1"), margin=1e300, **ok))
    assert msg == "design: margin = 1e300: a finite number with 0 ≤ margin ≤ 1000 %", msg
    msg = one_line_param_error(lambda: wobble.design(wobble.Params(case="E.1"), static_margin=1e300))
    assert msg == "design: static_margin = 1e300: a finite number with 0 < static_margin ≤ 100 %", msg


def test_a_control_character_in_a_value_is_escaped():
    msg = one_line_param_error(lambda: wobble.Params(V="3\nP=4"))
    assert "3\\nP=4" in msg, msg


def test_basin_max_push_is_bounded():
    msg = one_line_param_error(
        lambda: wobble.basin(wobble.Params(case="E.1"), x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), max_push=1e300)
    )
    assert msg.startswith("basin: max_push = 1e300: a finite number with 0 < max_push ≤ 1e9"), msg


def test_random_keywords_give_params_or_one_line_param_error():
    """Property test of the keyword conversion (src/params.rs apply_kwargs, on the
    library's check_distinct/apply_override/set, whose Rust side the `set_values` fuzz
    target covers): random names and values of every Python type give Params or a
    one-line ParamError, never another exception. Seeded: the same 3000 calls each run."""
    import random

    import numpy as np

    rng = random.Random(26)
    names = ["V", "P", "D", "tau", "τ", "sigma", "initial.sigma", "σ", "phi", "psi", "beta",
             "c_t", "s_t", "a", "kappa_deg", "κ", "spring", "h", "Vv", "", "V=3", "x" * 100,
             "initial.", "initial.rho", "ρ", "X", "Y"]
    values = [0, 1, -1, 0.5, -0.3, 1e-13, 1e9, 1.0000001e9, 1e300, -1e300, float("nan"),
              float("inf"), 2**63, 2**64, 10**400, -(10**400), True, None, "1", "pi/3",
              "-pi/2", "2*pi", "sinh", "linear", "fast", "3\nP=4", "", "1e999", [1], (1, 2),
              {}, object(), np.float64(0.2), np.uint64(2**63), np.int8(-3), np.float32(1e38),
              np.array(0.5), np.array([1.0, 2.0]), 1 + 2j]
    outcomes = {"ok": 0, "ParamError": 0}
    for _ in range(3000):
        kw = {rng.choice(names): rng.choice(values) for _ in range(rng.randint(1, 4))}
        try:
            wobble.Params(**kw)
            outcomes["ok"] += 1
        except wobble.ParamError as e:
            assert "\n" not in str(e) and str(e), (kw, str(e))
            outcomes["ParamError"] += 1
    # both branches are exercised
    assert outcomes["ok"] > 100 and outcomes["ParamError"] > 100, outcomes
