"""The capability matrix on the Python faces: every analysis × model variant (model, trucks,
controller form) of the library's one declaration (``wobble.capabilities()``, not a list
written here) × the Python faces that can give it (``wobble``, ``wobble.distributed``, the
explorer's API; a user law only from ``wobble``, as the ``controller=`` of the analyses that
take one) runs a small instance and either works or raises ``ParamError`` (HTTP 400) with
exactly the library's one line — the line ``wobble CMD`` prints after ``error:``. Where it
works, stability and simulate give the CLI's numbers for every variant the CLI can give
(the same Rust values serialised: exact equality), a terms law given as ``--term`` there
and as ``controller=`` here.

Expected values: the declaration's verdict and reason per cell; the CLI's JSON.
"""

import json
import re
import subprocess
import urllib.error
import urllib.request

import pytest

import wobble
import wobble.distributed as wd

CAPS = wobble.capabilities()
# the variants as the declaration labels them: "pd", "pd with c_t > 0", "delayed-pd with a
# gamma kernel" (the model, then what it has beyond the thesis's undamped board and law)
VARIANTS = list(next(iter(CAPS.values()))["variants"])

# How each part of a label beyond the model is given on the Python faces: parameters (a
# small example of each: E.4 has tau = 0.294 s, the basin and fall-map instances' tau axis
# starts at 0.1 s, so the window w = 0.1 s <= 2 tau), or a user law as `controller=` (the
# thesis's PD law written as terms, and as a callable). A part the declaration adds without
# an entry here fails test_every_offered_cell_has_an_instance.
EXTRAS = {
    "c_t > 0": {"params": {"c_t": 1.0}},
    "separate delays τ_P, τ_D": {"params": {"tau_P": 0.1}},
    "a gamma kernel": {"params": {"kernel": "gamma", "kernel_order": 2}},
    "a window kernel": {"params": {"kernel": "window", "window": 0.1}},
    "torque limits": {"params": {"M_max": 30.0}},
    "a terms law": {"controller": lambda p: wobble.Controller(
        terms=[(p.P, "phi", p.tau), (p.D, "sigma", p.tau)])},
    "a callable law": {"controller": lambda p: wobble.Controller(
        law=lambda t, phi, sigma: p.P * phi[0] + p.D * sigma[0], lags=[p.tau])},
}


def split(label):
    model, _, rest = label.partition(" with ")
    return model, (rest.split(" and ") if rest else [])


def variant_params(label):
    """The parameter keys of the label's parts (model excluded)."""
    out = {}
    for part in split(label)[1]:
        out.update(EXTRAS[part].get("params", {}))
    return out


def params_of(label):
    return wobble.Params(case="E.4", model=split(label)[0], **variant_params(label))


def law_of(label, p):
    """The `controller=` keyword of a user-law variant ({} for the parameters' law)."""
    for part in split(label)[1]:
        if "controller" in EXTRAS[part]:
            return {"controller": EXTRAS[part]["controller"](p)}
    return {}


def refusal(analysis, label):
    return f"{analysis}: model {label}: {CAPS[analysis]['variants'][label]}"


def controlled(label):
    return split(label)[0] in ("pd", "delayed-pd")


def on_face(analysis, face):
    """The variants face `face` can give `analysis` (the declaration's `offered`)."""
    omitted = CAPS[analysis]["faces"][face]["omitted_variants"]
    return [v for v in VARIANTS if v not in omitted]


def chart_axes(label):
    return (("P", 0, 100, 3), ("D", 0, 50, 3)) if controlled(label) else (("V", 1, 5, 3), ("a", 0.1, 0.3, 3))


# A small instance of each analysis on each face: f(params, label) -> result. An analysis
# of the declaration without one here fails test_every_offered_cell_has_an_instance.
PYTHON = {
    "stability": lambda p, v: wobble.stability(p, **law_of(v, p)),
    "simulate": lambda p, v: wobble.simulate(p, t_end=0.5, **law_of(v, p)),
    "chart": lambda p, v: wobble.sweep(p, *chart_axes(v)),
    "equilibria": lambda p, v: wobble.equilibria(p, model=split(v)[0]),
    "orbits": lambda p, v: wobble.orbits(p, vary="P", start=45, stop=65),
    # 45–70 N m holds one Hopf point of E.4 for each law (gamma n = 2: 65.4 N m)
    "hopf": lambda p, v: wobble.hopf(p, "P", 45, 70),
    # a user law replaces P, D and tau: a map with one varies the board (h) instead of tau
    "basin": lambda p, v: wobble.basin(p, x=("V", 1, 2, 2),
                                       y=("h", 0.8, 0.9, 2) if law_of(v, p) else ("tau", 0.1, 0.2, 2),
                                       horizon=2.0, **law_of(v, p)),
    "amplitude": lambda p, v: wobble.amplitude(p, "D", 19.0, 21.0, 2, window=1.0, min_time=1.0,
                                               max_time=2.0),
    "design": lambda p, v: wobble.design(p, speeds="1:2:2", grid=5, area_grid=10),
    "ensemble": lambda p, v: wobble.ensemble(p, 0.1, runs=4, t_end=1.0, **law_of(v, p)),
    "fall_map": lambda p, v: wobble.fall_map(p, 0.1, ("V", 1, 2, 2), ("tau", 0.1, 0.2, 2), runs=2,
                                             t_end=1.0),
}

DISTRIBUTED = {
    "chart": lambda c, p, v: wd.sweep(c, p, *chart_axes(v)),
    "basin": lambda c, p, v: wd.basin(c, p, ("V", 1, 2, 2), ("tau", 0.1, 0.2, 2), horizon=2.0),
    "amplitude": lambda c, p, v: wd.amplitude(c, p, "D", 19.0, 21.0, 2, window=1.0, min_time=1.0,
                                              max_time=2.0),
    "ensemble": lambda c, p, v: wd.ensemble(c, p, 0.1, runs=4, t_end=1.0),
    "fall_map": lambda c, p, v: wd.fall_map(c, p, 0.1, ("V", 1, 2, 2), ("tau", 0.1, 0.2, 2), runs=2,
                                            t_end=1.0),
}


def query(label, **extra):
    q = {"case": "E.4", "model": split(label)[0], **variant_params(label), **extra}
    return "&".join(f"{k}={v}" for k, v in q.items())


EXPLORER = {
    "stability": lambda v: "/api/stability?" + query(v),
    "simulate": lambda v: "/api/simulate?" + query(v, t_end=0.5),
    "chart": lambda v: "/api/chart?" + query(v, **dict(zip(
        ("x", "y"), [f"{k}:{lo}:{hi}:{n}" for k, lo, hi, n in chart_axes(v)]))),
}


def offered(face):
    return [a for a, c in CAPS.items() if "entry" in c["faces"][face]]


def test_every_offered_cell_has_an_instance():
    assert set(offered("python")) == set(PYTHON)
    assert set(offered("distributed")) == set(DISTRIBUTED)
    assert set(offered("explorer")) == set(EXPLORER)
    for v in VARIANTS:
        for part in split(v)[1]:
            assert part in EXTRAS, f"no example of {part!r} (variant {v!r}): add one to EXTRAS"
    # a face takes a user law as the `controller=` argument of exactly the analyses it gives
    # one to (the declaration's `offered`), and of no other
    import inspect
    for a, f in PYTHON.items():
        laws = [v for v in on_face(a, "python") if law_of(v, params_of(v))]
        fn = getattr(wobble, CAPS[a]["faces"]["python"]["entry"].split(".")[1])
        assert bool(laws) == ("controller" in inspect.signature(fn).parameters), a


CELLS = {"python": 0, "distributed": 0, "explorer": 0}


@pytest.mark.parametrize("analysis", sorted(PYTHON))
def test_python_face(analysis):
    for v in on_face(analysis, "python"):
        p = params_of(v)
        if CAPS[analysis]["variants"][v] is True:
            PYTHON[analysis](p, v)
        else:
            with pytest.raises(wobble.ParamError) as e:
                PYTHON[analysis](p, v)
            assert str(e.value) == refusal(analysis, v), (analysis, v)
        CELLS["python"] += 1


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as c, Client(c) as k:
        yield k


@pytest.mark.parametrize("analysis", sorted(DISTRIBUTED))
def test_distributed_face(client, analysis):
    for v in on_face(analysis, "distributed"):
        p = params_of(v)
        if CAPS[analysis]["variants"][v] is True:
            DISTRIBUTED[analysis](client, p, v)
        else:
            with pytest.raises(wobble.ParamError) as e:
                DISTRIBUTED[analysis](client, p, v)
            assert str(e.value) == refusal(analysis, v), (analysis, v)
        CELLS["distributed"] += 1


@pytest.fixture(scope="module")
def explorer():
    from conftest import CLI

    if CLI is None:
        pytest.skip("no `wobble` binary")
    proc = subprocess.Popen([CLI, "explore", "--port", "0"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        m = re.search(r"http://([0-9.:]+)/", proc.stdout.readline())
        assert m
        yield m.group(1)
    finally:
        proc.kill()
        proc.wait()


def get(addr, path):
    try:
        with urllib.request.urlopen(f"http://{addr}{path}", timeout=60) as r:
            return r.status, json.load(r)
    except urllib.error.HTTPError as e:
        return e.code, json.load(e)


@pytest.mark.parametrize("analysis", sorted(EXPLORER))
def test_explorer_face(explorer, analysis):
    for v in on_face(analysis, "explorer"):
        status, body = get(explorer, EXPLORER[analysis](v))
        if CAPS[analysis]["variants"][v] is True:
            assert status == 200, (analysis, v, body)
        else:
            assert status == 400 and body["error"] == refusal(analysis, v), (analysis, v, body)
        CELLS["explorer"] += 1


def test_cells_counted():
    # runs after the face tests (file order): the counts the closing note reports
    print(f"capability matrix cells run: {CELLS}")


def cli_args(label):
    """The command line's arguments of a variant: its parameters as --set, a terms law as
    --term (the thesis's PD law written as terms, as EXTRAS gives it to Python)."""
    sets = [x for k, v in variant_params(label).items() for x in ("--set", f"{k}={v}")]
    terms = []
    if "a terms law" in split(label)[1]:
        p = params_of(label)
        terms = ["--term", f"{p.P},phi,{p.tau}", "--term", f"{p.D},sigma,{p.tau}"]
    return ["--case", "E.4", "--model", split(label)[0]] + sets + terms


@pytest.mark.parametrize("label", on_face("stability", "cli"))
def test_stability_and_simulate_give_the_clis_numbers_on_every_face(cli_json, explorer, label):
    p = params_of(label)
    law = law_of(label, p)
    ref = cli_json("stability", *cli_args(label))
    assert wobble.stability(p, **law).to_dict() == ref
    on_page = label in on_face("stability", "explorer")
    if on_page:
        status, body = get(explorer, EXPLORER["stability"](label))
        assert status == 200 and body == ref
    ref = cli_json("simulate", "--t-end", "0.5", *cli_args(label))
    sim = wobble.simulate(p, t_end=0.5, **law)
    assert sim.stats["accepted_steps"] == ref["accepted_steps"]
    assert dict(zip(sim.state_names, sim.y[-1].tolist())) == ref["final_state"]
    if on_page:
        status, body = get(explorer, EXPLORER["simulate"](label))
        assert status == 200
        # the explorer's summary is `simulate --json`'s (one function builds both)
        assert body["summary"]["final_state"] == ref["final_state"], label
        assert body["summary"]["accepted_steps"] == ref["accepted_steps"], label
