"""The capability matrix on the Python faces: every analysis × model variant of the
library's one declaration (``wobble.capabilities()``, not a list written here) × the
Python faces that offer it (``wobble``, ``wobble.distributed``, the explorer's API) runs a
small instance and either works or raises ``ParamError`` (HTTP 400) with exactly the
library's one line — the line ``wobble CMD`` prints after ``error:``. Where it works,
stability and simulate give the CLI's numbers for every variant (the same Rust values
serialised: exact equality).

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
# the variants as the declaration labels them: "pd", "pd, c_t > 0"
VARIANTS = list(next(iter(CAPS.values()))["variants"])


def split(label):
    model, _, damped = label.partition(", ")
    return model, bool(damped)


def params_of(label):
    model, damped = split(label)
    return wobble.Params(case="E.4", model=model, c_t=1.0 if damped else 0.0)


def refusal(analysis, label):
    model, damped = split(label)
    why = CAPS[analysis]["variants"][label]
    return f"{analysis}: model {model}{' with c_t > 0' if damped else ''}: {why}"


def controlled(label):
    return split(label)[0] in ("pd", "delayed-pd")


def chart_axes(label):
    return (("P", 0, 100, 3), ("D", 0, 50, 3)) if controlled(label) else (("V", 1, 5, 3), ("a", 0.1, 0.3, 3))


# A small instance of each analysis on each face: f(params, label) -> result. An analysis
# of the declaration without one here fails test_every_offered_cell_has_an_instance.
PYTHON = {
    "stability": lambda p, v: wobble.stability(p),
    "simulate": lambda p, v: wobble.simulate(p, t_end=0.5),
    "chart": lambda p, v: wobble.sweep(p, *chart_axes(v)),
    "equilibria": lambda p, v: wobble.equilibria(p, model=split(v)[0]),
    "orbits": lambda p, v: wobble.orbits(p, vary="P", start=45, stop=65),
    "hopf": lambda p, v: wobble.hopf(p, "P", 45, 65),
    "basin": lambda p, v: wobble.basin(p, x=("V", 1, 2, 2), y=("tau", 0.1, 0.2, 2), horizon=2.0),
    "amplitude": lambda p, v: wobble.amplitude(p, "D", 19.0, 21.0, 2, window=1.0, min_time=1.0,
                                               max_time=2.0),
    "design": lambda p, v: wobble.design(p, speeds="1:2:2", grid=5, area_grid=10),
    "ensemble": lambda p, v: wobble.ensemble(p, 0.1, runs=4, t_end=1.0),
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
    model, damped = split(label)
    q = {"case": "E.4", "model": model, **extra}
    if damped:
        q["c_t"] = 1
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
    assert len(VARIANTS) == 8


@pytest.mark.parametrize("analysis", sorted(PYTHON))
def test_python_face(analysis):
    for v in VARIANTS:
        p = params_of(v)
        if CAPS[analysis]["variants"][v] is True:
            PYTHON[analysis](p, v)
        else:
            with pytest.raises(wobble.ParamError) as e:
                PYTHON[analysis](p, v)
            assert str(e.value) == refusal(analysis, v), (analysis, v)


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as c, Client(c) as k:
        yield k


@pytest.mark.parametrize("analysis", sorted(DISTRIBUTED))
def test_distributed_face(client, analysis):
    for v in VARIANTS:
        p = params_of(v)
        if CAPS[analysis]["variants"][v] is True:
            DISTRIBUTED[analysis](client, p, v)
        else:
            with pytest.raises(wobble.ParamError) as e:
                DISTRIBUTED[analysis](client, p, v)
            assert str(e.value) == refusal(analysis, v), (analysis, v)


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
    for v in VARIANTS:
        status, body = get(explorer, EXPLORER[analysis](v))
        if CAPS[analysis]["variants"][v] is True:
            assert status == 200, (analysis, v, body)
        else:
            assert status == 400 and body["error"] == refusal(analysis, v), (analysis, v, body)


def cli_args(label):
    model, damped = split(label)
    return ["--case", "E.4", "--model", model] + (["--set", "c_t=1"] if damped else [])


@pytest.mark.parametrize("label", VARIANTS)
def test_stability_and_simulate_give_the_clis_numbers_on_every_face(cli_json, explorer, label):
    p = params_of(label)
    ref = cli_json("stability", *cli_args(label))
    assert wobble.stability(p).to_dict() == ref
    status, body = get(explorer, EXPLORER["stability"](label))
    assert status == 200 and body == ref
    ref = cli_json("simulate", "--t-end", "0.5", *cli_args(label))
    sim = wobble.simulate(p, t_end=0.5)
    assert sim.stats["accepted_steps"] == ref["accepted_steps"]
    assert dict(zip(sim.state_names, sim.y[-1].tolist())) == ref["final_state"]
    status, body = get(explorer, EXPLORER["simulate"](label))
    assert status == 200
    # the explorer's summary is `simulate --json`'s (one function builds both)
    assert body["summary"]["final_state"] == ref["final_state"], label
    assert body["summary"]["accepted_steps"] == ref["accepted_steps"], label
