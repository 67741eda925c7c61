"""wobble.design and wobble.hopf against `wobble design --json` / `wobble hopf --json` for
the same input: the same Rust values, so the numbers are equal (==), NaN where the JSON
has null."""

import math

import pytest

import wobble


def _same(a, b):
    if b is None:
        return isinstance(a, float) and math.isnan(a)
    return a == b


@pytest.mark.parametrize(
    "kw,args",
    [
        ({"case": "E.1", "tau": 0.3}, ["--case", "E.1", "--set", "tau=0.3"]),
        ({"case": "E.1", "tau": 0.3, "c_t": 0.5}, ["--case", "E.1", "--set", "tau=0.3", "--set", "c_t=0.5"]),
    ],
)
def test_design_equals_cli_json(kw, args, cli_json):
    d = wobble.design(wobble.Params(**kw), speeds="1:4:4", grid=21, area_grid=40)
    ref = cli_json("design", *args, "--speeds", "1:4:4", "--grid", "21", "--area-grid", "40")
    rows = ref["speeds"]
    assert len(d["V"]) == len(rows) == 4
    for i, row in enumerate(rows):
        for k, v in row.items():
            assert k in d, k
            got = d[k][i].item()
            assert _same(got, v), (k, i, got, v)
    # the per-speed contract of issue 16: a margin above τ at some speed
    assert max(d["delay_margin"]) > 0.3


@pytest.mark.parametrize(
    "kw,args",
    [
        ({"case": "E.4"}, ["--case", "E.4"]),
        ({"case": "E.4", "c_t": 0.5}, ["--case", "E.4", "--set", "c_t=0.5"]),
    ],
)
def test_hopf_equals_cli_json(kw, args, cli_json):
    # the range of docs/hopf.md's example (the undamped and the damped, retarded skater)
    got = wobble.hopf(wobble.Params(**kw), param="P", lo=45.0, hi=65.0, scan=21)
    ref = cli_json("hopf", *args, "--param", "P", "--from", "45", "--to", "65", "--scan", "21")
    assert got == ref["hopf_points"]
    assert len(got) >= 1
    assert all(h["criticality"] in ("supercritical", "subcritical") for h in got)


def test_bad_input_is_a_param_error():
    p = wobble.Params(case="E.1")
    with pytest.raises(wobble.ParamError, match="speeds"):
        wobble.design(p, speeds="4:1")
    with pytest.raises(wobble.ParamError, match="static_margin"):
        wobble.design(p, static_margin=-1.0)
    with pytest.raises(wobble.ParamError, match="lo/hi"):
        wobble.hopf(p, param="P", lo=1.0)
    with pytest.raises(wobble.ParamError):
        wobble.hopf(p, param="tau", lo=0.1, hi=0.2)
