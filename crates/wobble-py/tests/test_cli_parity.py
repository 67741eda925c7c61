"""Every call against the CLI for the same input: equal numbers.

The CLI's JSON is parsed with `json.loads`; the Python side builds the same document from
the same Rust values, so the comparison is exact (==), not within a tolerance. CSV files
print numbers with a fixed number of digits, so those comparisons use the CSV's precision.
"""

import csv
import json
import math

import numpy as np
import pytest

import wobble

STABILITY_INPUTS = [
    ({"case": "E.1"}, ["--case", "E.1"]),
    ({"case": "E.4"}, ["--case", "E.4"]),
    ({"case": "E.1", "V": 3.0}, ["--case", "E.1", "--set", "V=3.0"]),
    ({"case": "A.1"}, ["--case", "A.1"]),
    ({"case": "C.2"}, ["--case", "C.2"]),
    ({"case": "D.3"}, ["--case", "D.3"]),
    ({"model": "pd", "P": 80.0, "D": 10.0}, ["--model", "pd", "--set", "P=80", "--set", "D=10"]),
    ({"model": "delayed-pd", "tau": 0.0}, ["--model", "delayed-pd", "--set", "tau=0"]),
    ({"model": "constant-speed", "a": 0.0}, ["--model", "constant-speed", "--set", "a=0"]),
    ({"model": "self-balancing", "psi": "pi/3"}, ["--model", "self-balancing", "--set", "psi=pi/3"]),
]


@pytest.mark.parametrize("kw,args", STABILITY_INPUTS)
def test_stability_to_dict_equals_cli_json(kw, args, cli_json):
    s = wobble.stability(wobble.Params(**kw))
    assert s.to_dict() == cli_json("stability", *args)


@pytest.mark.parametrize("kw,args", STABILITY_INPUTS[:4])
def test_stability_attributes_equal_cli_json(kw, args, cli_json):
    ref = cli_json("stability", *args)
    s = wobble.stability(wobble.Params(**kw))
    assert s.verdict == ref["verdict"]
    assert s.unstable_root_count == ref["unstable_root_count"]
    roots = [complex(z["re"], z["im"]) for z in ref["rightmost_roots"]]
    assert s.rightmost_roots.dtype == np.complex128
    assert s.rightmost_roots.tolist() == roots
    assert s.critical == ref["critical"]


def test_params_to_dict_and_groups_equal_cli_json(cli_json):
    ref = cli_json("params", "--case", "E.1", "--set", "V=3.0", "--set", "sigma=0.2")
    p = wobble.Params(case="E.1", V=3.0, sigma=0.2)
    assert p.to_dict() == ref
    groups = p.groups()
    assert groups == {k: ref[k] for k in groups}
    assert set(groups) == {
        "theta_h", "theta_a", "alpha_g", "alpha_st", "alpha_V", "zeta_g", "zeta_V",
        "p", "d", "p_tilde", "d_tilde", "r", "tau_tilde",
    }


def test_from_toml_equals_cli_params_file(tmp_path, cli_json):
    f = tmp_path / "board.toml"
    f.write_text('V = 2.5\nP = 60\nspring = "linear"\n[initial]\nsigma = 0.05\npsi = "pi/6"\n')
    ref = cli_json("params", "--case", "E.4", "--params", str(f), "--set", "D=15")
    p = wobble.Params.from_toml(f, case="E.4", D=15)
    assert p.to_dict() == ref
    assert wobble.stability(p).to_dict() == cli_json(
        "stability", "--case", "E.4", "--params", str(f), "--set", "D=15"
    )


@pytest.mark.parametrize(
    "kw,args",
    [
        ({"case": "E.4"}, ["--case", "E.4"]),
        ({"case": "E.1", "V": 3.0}, ["--case", "E.1", "--set", "V=3.0"]),
        ({"case": "C.2"}, ["--case", "C.2"]),
        ({"case": "A.1"}, ["--case", "A.1", "--t-end", "5"]),
    ],
)
def test_simulation_equals_cli(kw, args, cli_json, tmp_path):
    t_end = 5.0 if "--t-end" in args else 20.0
    ref = cli_json("simulate", *args, "--out", str(tmp_path))
    sim = wobble.simulate(wobble.Params(**kw), t_end=t_end)
    assert sim.model == ref["model"]
    assert sim.t_final == ref["t_final"]
    assert sim.ending == ref["ending"]
    assert sim.fall_time == ref["fall_time"]
    assert dict(zip(sim.state_names, sim.y[-1].tolist())) == ref["final_state"]
    st = sim.stats
    assert st["accepted_steps"] == ref["accepted_steps"]
    assert st["rejected_steps"] == ref["rejected_steps"]
    assert st["rhs_evaluations"] == ref["rhs_evaluations"]
    assert sim.warnings == ref["warnings"]
    # trajectory.csv: 2001 samples printed with 13 significant digits
    with open(tmp_path / "trajectory.csv") as fh:
        rows = list(csv.DictReader(fh))
    smp = sim.sample(2001)
    assert list(rows[0].keys()) == list(smp.keys())
    for k, col in smp.items():
        ref_col = np.array([float(r[k]) for r in rows])
        np.testing.assert_allclose(col, ref_col, rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize("abscissa", [False, True])
def test_sweep_equals_cli_chart_csv(cli, tmp_path, abscissa):
    """The chart with and without the abscissa (default off in both faces): the CLI's CSV
    cell for cell, and its JSON's "computed" is the Grid's ``computed``. The box (table 3.2)
    holds every verdict kind and reaches |d̃| ≥ 1 (essentially unstable, where the abscissa
    is free either way)."""
    code, _, err = cli(
        "chart", "--model", "delayed-pd", "--x", "P:0:120:25", "--y", "D:-20:300:33",
        "--case", "table-3.2", *(["--abscissa"] if abscissa else []), "--out", str(tmp_path), "--quiet",
    )
    assert code == 0, err
    files = list(tmp_path.glob("*.csv"))
    assert len(files) == 1
    with open(files[0]) as fh:
        rows = list(csv.DictReader(fh))
    with open(files[0].with_suffix(".json")) as fh:
        meta = json.load(fh)
    kw = {"abscissa": True} if abscissa else {}
    g = wobble.sweep(wobble.Params(case="table-3.2"), x=("P", 0, 120, 25), y="D:-20:300:33",
                     model="delayed-pd", **kw)
    assert g.verdict.shape == (33, 25) and len(rows) == 33 * 25
    assert g.computed == meta["computed"]
    assert g.abscissa_computed is abscissa and ("abscissa" in g.computed) is abscissa
    names = g.verdict_names
    kinds = set()
    for k, r in enumerate(rows):
        j, i = divmod(k, 25)
        # the chart CSV prints the shortest round-trip repr: exact
        assert float(r["P"]) == g.x[i] and float(r["D"]) == g.y[j]
        assert r["verdict"] == names[g.verdict[j, i]]
        kinds.add(r["verdict"])
        if r["abscissa"] == "":
            assert math.isnan(g.abscissa[j, i])
            assert not abscissa or r["verdict"] == "undecided"
        else:
            assert float(r["abscissa"]) == g.abscissa[j, i]
            assert abscissa or r["verdict"] == "essentially-unstable"
        assert (int(r["unstable"]) if r["unstable"] else -1) == g.unstable[j, i]
    assert {"asymptotically-stable", "essentially-unstable"} <= kinds, kinds


def test_basin_equals_cli_basin_csv(cli, tmp_path):
    code, _, err = cli(
        "basin", "--case", "E.1", "--x", "V:0.5:8:4", "--y", "tau:0.02:0.34:3",
        "--out", str(tmp_path), "--quiet",
    )
    assert code == 0, err
    with open(tmp_path / "basin.csv") as fh:
        rows = list(csv.DictReader(fh))
    b = wobble.basin(
        wobble.Params(case="E.1"), x=("V", 0.5, 8, 4), y=("tau", 0.02, 0.34, 3), perturb="sigma",
        horizon=20.0,
    )
    assert b.safe_push.shape == (3, 4)

    def num(s):
        return float(s) if s != "" else math.nan

    for r in rows:
        i, j = int(r["i"]), int(r["j"])
        # basin.csv prints 10 significant digits
        for col in ("safe_push", "fall_push", "fall_time", "abscissa", "d_tilde", "survivor_above"):
            a, e = getattr(b, col)[j, i], num(r[col])
            assert (math.isnan(a) and math.isnan(e)) or a == pytest.approx(e, rel=1e-9, abs=1e-12), col
        assert b.status_names[b.status[j, i]] == r["status"]
        assert b.verdict_names[b.verdict[j, i]] == r["verdict"]
        assert int(b.neutral_unstable[j, i]) == int(r["neutral_unstable"])
        assert b.simulations[j, i] == int(r["simulations"])
        assert b.failures[j, i] == int(r["failures"])


@pytest.mark.parametrize("args,kw", [
    (["--set", "V=1"], {"V": 1.0}),
    (["--case", "C.2"], {"case": "C.2"}),
    (["--model", "self-balancing", "--set", "V=1.5"], {"model": "self-balancing", "V": 1.5}),
])
def test_equilibria_equal_cli_json(args, kw, cli_json):
    ref = cli_json("equilibria", *args)
    model = kw.pop("model", None)
    eqs = wobble.equilibria(wobble.Params(**kw), model=model)
    assert len(eqs) == ref["count"]
    for e, r in zip(eqs, ref["equilibria"]):
        assert e["model"] == ref["model"]
        assert e["phi"] == r["phi"] and e["phi_deg"] == r["phi_deg"]
        assert e["type"] == r["type"] and e["stability"] == r["stability"]
        assert e["multiplicity"] == r["multiplicity"]
        assert [complex(*z) for z in e["eigenvalues"]] == [
            complex(z["re"], z["im"]) for z in r["eigenvalues"]
        ]


def test_orbits_equal_cli_json(cli_json):
    ref = cli_json("orbits", "--case", "E.4", "--continue", "P", "--from", "40", "--to", "70")
    o = wobble.orbits(wobble.Params(case="E.4"), vary="P", start=40, stop=70)
    assert o.parameter == "P"
    assert o.hopf_points == ref["hopf_points"]
    assert o.neutral_unstable_ranges == ref["neutral_unstable_ranges"]
    assert len(o.branches) == len(ref["branches"])
    for b, r in zip(o.branches, ref["branches"]):
        assert b["hopf"] == r["hopf"]
        assert b["verdict"] == r["verdict"]
        assert len(b["value"]) == r["points"]
        assert int((b["stable"] == 1).sum()) == r["stable_points"]
        assert float(b["amplitude"].max()) == r["max_amplitude"]
        assert [float(b["value"].min()), float(b["value"].max())] == r["range_of_parameter"]
        assert b["stop"] == r["stop"] and b["stop_message"] == r["stop_message"]
        assert [e["value"] for e in b["events"]] == [e["value"] for e in r["events"]]


def test_param_error_message_equals_cli_stderr(cli):
    for kw, args in [
        ({"Vv": 3.0}, ["--set", "Vv=3"]),
        ({"a": 1.0}, ["--set", "a=1"]),
        ({"case": "Z.9"}, ["--case", "Z.9"]),
        ({"m": -1.0}, ["--set", "m=-1"]),
    ]:
        code, _, err = cli("params", *args)
        assert code == 2
        with pytest.raises(wobble.ParamError) as e:
            wobble.Params(**kw)
        assert "error: " + str(e.value) == err.strip()
