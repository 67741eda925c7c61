"""wobble.design and wobble.hopf against `wobble design --json` / `wobble hopf --json` for
the same input: the same Rust values, so the numbers are equal (==), NaN where the JSON
has null."""

import math

import numpy as np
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
        # a distributed delay (issue 27): the mean-delay margin, the kernel's shape kept
        (
            {"case": "E.1", "tau": 0.3, "kernel": "gamma", "kernel_order": 4},
            ["--case", "E.1", "--set", "tau=0.3", "--set", "kernel=gamma", "--set", "kernel_order=4"],
        ),
        (
            {"case": "E.1", "tau": 0.3, "kernel": "window", "window": 0.1},
            ["--case", "E.1", "--set", "tau=0.3", "--set", "kernel=window", "--set", "window=0.1"],
        ),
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


def _csv_num(s):
    return math.nan if s == "" else float(s)


@pytest.mark.parametrize(
    "kw,args,axes",
    [
        # undamped: the r-scaling path (docs/design.md's (a, s_t) chart, coarser)
        ({"case": "E.1", "tau": 0.35}, ["--case", "E.1", "--set", "tau=0.35"],
         ("a:-0.2:0.2:5", "s_t:40:400:4")),
        # a c_t axis: the scan over speed (docs/design.md's damped table, coarser)
        ({"case": "E.1", "tau": 0.4}, ["--case", "E.1", "--set", "tau=0.4"],
         ("c_t:0:2:3", "a:0.1:0.2:2")),
    ],
)
def test_design_chart_equals_cli_csv_and_json(kw, args, axes, cli, tmp_path):
    """wobble.design_chart against `wobble design --x --y`: design_chart.csv's
    highest_speed cell for cell and the JSON's "chart", equal numbers (the same Rust
    values; the CSV prints the shortest round-trip form)."""
    import csv
    import json

    x, y = axes
    speeds = "0.5:4:8"
    code, out, err = cli("design", *args, "--speeds", speeds, "--grid", "21", "--area-grid", "20",
                         "--x", x, "--y", y, "--json", "--out", str(tmp_path / "o"))
    assert code == 0, err
    ref = json.loads(out)["chart"]
    with open(tmp_path / "o" / "design_chart.csv") as fh:
        rows = list(csv.DictReader(fh))
    c = wobble.design_chart(wobble.Params(**kw), x=x, y=y, speeds=speeds, grid=21)
    nx, ny = int(x.rsplit(":", 1)[1]), int(y.rsplit(":", 1)[1])
    assert c.highest_speed.shape == (ny, nx) and c.highest_speed.dtype.name == "float64"
    assert len(rows) == nx * ny
    xk, yk = x.split(":")[0], y.split(":")[0]
    assert (c.x_key, c.y_key) == (xk, yk)
    for k, r in enumerate(rows):
        j, i = divmod(k, nx)
        assert float(r[xk]) == c.x[i] and float(r[yk]) == c.y[j]
        assert _same(c.highest_speed[j, i].item(), None if r["highest_speed"] == "" else
                     _csv_num(r["highest_speed"])), (i, j)
    assert c.to_dict() == ref
    assert c.method == ref["method"] == ("speed-scan" if xk == "c_t" else "r-scaling")
    assert c.target_margin == ref["target_margin"]
    cur = ref["current"]
    assert c.current[:2] == (cur["x"], cur["y"])
    assert _same(c.current[2], cur["highest_speed"])
    # not trivial: the speed depends on the board (NaN: none keeps the margin), within
    # [speed_min, speed_max]
    hs = c.highest_speed
    finite = hs[np.isfinite(hs)]
    assert finite.size > 0 and len(set(np.where(np.isnan(hs), -1.0, hs).ravel().tolist())) > 1
    assert (finite >= c.speed_min).all() and (finite <= c.speed_max).all()


def test_design_chart_bad_input_names_the_field():
    p = wobble.Params(case="E.1", tau=0.35)
    ok = dict(x="a:-0.2:0.2:3", y="s_t:40:400:3")
    for kw, field in [
        ({"margin": -5.0}, "margin"),
        ({"margin": float("nan")}, "margin"),
        ({"static_margin": 0.0}, "static_margin"),
        ({"speeds": "4:1:5"}, "speeds"),
        ({"x": "P:0:1:3"}, "chart axis"),
        ({"x": "a:0:1"}, "x"),
        ({"y": "a:-0.2:0.2:3"}, "chart axes"),
        ({"threads": 0}, "threads"),
        ({"grid": 1}, "grid"),
    ]:
        with pytest.raises(wobble.ParamError, match=field):
            wobble.design_chart(p, **{**ok, **kw})
    with pytest.raises(wobble.ParamError, match="tau"):
        wobble.design_chart(wobble.Params(case="E.1", tau=0.0), **ok)
    with pytest.raises(wobble.ParamError, match="delayed-pd"):
        wobble.design_chart(wobble.Params(case="E.1", model="pd"), **ok)


def test_design_chart_stops_on_ctrl_c():
    """A damped chart (the speed scan: 400 boards × up to 20 gain searches) interrupted
    from its first progress report of unfinished work: KeyboardInterrupt, no report
    after (the callback ran during the computation: the GIL was free). Deterministic: the
    interrupt comes from inside the call, not after a delay (this failed once under load
    with a 0.3 s timer: "DID NOT RAISE KeyboardInterrupt")."""
    from test_threads import assert_stopped_while_running, ctrl_c_from_progress

    p = wobble.Params(case="E.1", tau=0.3)
    cb, state = ctrl_c_from_progress()
    with pytest.raises(KeyboardInterrupt):
        wobble.design_chart(p, x="c_t:0:2:20", y="a:0:0.2:20", speeds="0.5:4:20", progress=cb)
    assert_stopped_while_running(state)
    assert all(n == 401 for _, n in state["reports"])
