"""One declaration, every face: the defaults ``wobble CMD --help`` prints equal the defaults
of the Python signatures (``inspect.signature``) of ``wobble.CMD`` and
``wobble.distributed.CMD``; options are refused with the CLI's words; the damped board's
safe-push map and the damped simulation give the CLI's numbers.

Expected values: what the other face prints (the CLI's --help, basin.csv, --json), read
from that face, not from the declarations.
"""

import csv
import inspect
import json
import math
import re

import pytest

import wobble
import wobble.distributed as wd


def help_defaults(cli, cmd):
    """The options of ``wobble CMD --help``: {key: default text or None}."""
    code, out, err = cli(cmd, "--help")
    assert code == 0, err
    opts = {}
    key = None
    for line in out.splitlines():
        m = re.match(r"\s+(?:-\w, )?--([a-z0-9-]+)", line)
        if m:
            key = m.group(1)
            opts[key] = None
        d = re.search(r"\[default: ([^\]]*)\]", line)
        if d and key is not None:
            opts[key] = d.group(1)
    return opts


def same(py_default, cli_text):
    if isinstance(py_default, bool):
        return False
    if isinstance(py_default, (int, float)):
        return float(cli_text) == float(py_default)
    return str(py_default) == cli_text


CAPABILITIES = wobble.capabilities()


def function_of(cmd, face):
    """The function of ``face`` offering analysis ``cmd``, by the entry the capability
    table names (``wobble.sweep``, ``wobble.distributed.sweep``), or None."""
    entry = CAPABILITIES[cmd]["faces"][face].get("entry")
    if entry is None:
        return None
    module = {"python": wobble, "distributed": wd}[face]
    prefix = module.__name__ + "."
    assert entry.startswith(prefix), entry
    return getattr(module, entry[len(prefix):])


def faces_of(cmd):
    """(face, function) of every Python face offering analysis ``cmd``."""
    out = [(f, fn) for f in ("python", "distributed") if (fn := function_of(cmd, f))]
    if cmd == "ensemble":
        # the fall map is `wobble ensemble --x --y`: the same declared options
        out += [("python", wobble.fall_map), ("distributed", wd.fall_map)]
    if cmd == "design":
        # the highest-speed chart is `wobble design --x --y`: the same declared options
        out.append(("python", wobble.design_chart))
    return out


@pytest.mark.parametrize("cmd", sorted(wobble._declared.DECLARATIONS))
def test_help_defaults_equal_python_signature_defaults(cli, cmd):
    # a set is an analysis's (`simulate`) or a second set of it (`simulate.trajectory`)
    analysis = cmd.split(".")[0]
    shown = help_defaults(cli, analysis)
    for face, f in faces_of(analysis):
        sig = inspect.signature(f)
        checked = 0
        decls = {d["key"]: d for d in wobble._declared.offered(cmd, face)}
        own = 0
        for name in wobble._declared.defaults(cmd, face):
            p = sig.parameters[name]
            if "cli" in decls[name]["omitted"]:
                # the CLI has its own form of it (max_memory: --max-memory reads a size,
                # default from the available memory): in the signature, not in --help's
                # defaults
                own += 1
                continue
            flag = name.replace("_", "-")
            if isinstance(p.default, bool):
                # a flag: off by default is `--key`, on by default is `--no-key`
                assert (flag if not p.default else "no-" + flag) in shown, (cmd, name)
                checked += 1
                continue
            assert flag in shown, (cmd, name)
            if p.default is None:
                assert shown[flag] is None, (cmd, name, shown[flag])
            else:
                assert same(p.default, shown[flag]), (cmd, name, p.default, shown[flag])
            checked += 1
        # every declared option the face offers was found in --help
        assert checked + own == len(wobble._declared.offered(cmd, face)) > 0, (cmd, face, checked)
        assert "{options}" not in f.__doc__
        first = wobble._declared.offered(cmd, face)[0]["key"]
        assert first in f.__doc__, (cmd, face)


@pytest.fixture(scope="module")
def explorer_meta():
    """``/api/meta`` of a ``wobble explore`` started on a free loopback port."""
    import subprocess
    import urllib.request
    from conftest import CLI

    if CLI is None:
        pytest.skip("no `wobble` binary")
    proc = subprocess.Popen([CLI, "explore", "--port", "0"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        m = re.search(r"http://([0-9.:]+)/", line)
        assert m, line
        with urllib.request.urlopen(f"http://{m.group(1)}/api/meta", timeout=30) as r:
            yield json.load(r)
    finally:
        proc.kill()
        proc.wait()


@pytest.mark.parametrize("cmd", sorted(wobble._declared.DECLARATIONS))
def test_api_meta_defaults_equal_help_and_signature(cli, explorer_meta, cmd):
    """The explorer's published defaults (/api/meta) are the CLI's and Python's, read from
    each face."""
    analysis = cmd.split(".")[0]
    shown = help_defaults(cli, analysis)
    fn = function_of(analysis, "python")
    sig = inspect.signature(fn).parameters if fn else {}
    meta = {d["key"]: d for d in explorer_meta["options"][cmd]}
    assert meta, cmd
    for key, d in meta.items():
        if key in sig:
            assert d["default"] == sig[key].default, (cmd, key)
        if isinstance(d["default"], bool) or "cli" in d["omitted"]:
            continue
        flag = key.replace("_", "-")
        if d["default"] is None:
            assert shown[flag] is None
        else:
            assert same(d["default"], shown[flag]), (cmd, key, d["default"], shown[flag])


def test_options_are_refused_with_the_clis_words(cli):
    p = wobble.Params(case="E.1")
    with pytest.raises(wobble.ParamError, match=r"0 < horizon ≤ 100000 s"):
        wobble.basin(p, x=("V", 1, 2, 2), y=("P", 40, 60, 2), horizon=1e6)
    code, _, err = cli("basin", "--case", "E.1", "--x", "V:1:2:2", "--y", "P:40:60:2",
                       "--horizon", "1e6", "--out", "/nonexistent/x")
    assert code == 2 and "0 < horizon ≤ 100000 s" in err
    with pytest.raises(wobble.ParamError, match="not an option of basin"):
        wobble.basin(p, x=("V", 1, 2, 2), y=("P", 40, 60, 2), horizn=5.0)
    with pytest.raises(wobble.ParamError, match="not offered by python"):
        wobble.basin(p, x=("V", 1, 2, 2), y=("P", 40, 60, 2), history="constant")
    with pytest.raises(wobble.ParamError, match="coarse"):
        wobble.basin(p, x=("V", 1, 2, 2), y=("P", 40, 60, 2), coarse=-1)
    with pytest.raises(wobble.ParamError, match="coarse"):
        wobble.basin(p, x=("V", 1, 2, 2), y=("P", 40, 60, 2), coarse=2.5)
    with pytest.raises(wobble.ParamError, match="only with until_settled"):
        wobble.simulate(p, settle_window=3.0)
    with pytest.raises(wobble.ParamError, match="method"):
        wobble.simulate(p, method="euler")


def test_damped_basin_equals_cli(cli, tmp_path):
    code, _, err = cli(
        "basin", "--case", "E.1", "--set", "c_t=1", "--x", "V:0.5:8:3", "--y",
        "tau:0.02:0.34:3", "--out", str(tmp_path), "--quiet",
    )
    assert code == 0, err
    with open(tmp_path / "basin.csv") as fh:
        rows = list(csv.DictReader(fh))
    b = wobble.basin(wobble.Params(case="E.1", c_t=1.0), x=("V", 0.5, 8, 3),
                     y=("tau", 0.02, 0.34, 3))
    for r in rows:
        i, j = int(r["i"]), int(r["j"])
        e = float(r["safe_push"])
        assert b.safe_push[j, i] == pytest.approx(e, rel=1e-9, abs=1e-12)
        assert b.status_names[b.status[j, i]] == r["status"]


def test_damped_simulation_uses_the_clis_method(cli_json):
    """The CLI's default method is the library's (auto: radau5 on the stiff damped board)."""
    ref = cli_json("simulate", "--case", "E.1", "--set", "c_t=0.01", "--t-end", "5")
    sim = wobble.simulate(wobble.Params(case="E.1", c_t=0.01), t_end=5)
    assert sim.stats["accepted_steps"] == ref["accepted_steps"]
    for k, v in zip(sim.state_names, sim.y[-1].tolist()):
        assert math.isclose(v, ref["final_state"][k], rel_tol=1e-12, abs_tol=1e-12), k
    radau = wobble.simulate(wobble.Params(case="E.1", c_t=0.01), t_end=5, method="radau5")
    assert radau.stats["accepted_steps"] == sim.stats["accepted_steps"]


def test_samples_default_is_the_clis(cli):
    """``Simulation.sample()`` and ``to_pandas()`` take the number of samples ``wobble
    simulate --help`` prints (one declaration, ``wobble::simulate::TrajectoryOptions``),
    and refuse what the CLI refuses, in the declaration's range."""
    shown = help_defaults(cli, "simulate")
    n = int(shown["samples"])
    sim = wobble.simulate(wobble.Params(case="E.1"), t_end=1.0)
    assert len(sim.sample()["t"]) == n
    assert len(sim.sample(None)["t"]) == n
    assert len(sim.sample(5)["t"]) == 5
    with pytest.raises(wobble.ParamError, match=r"sample: n = 1: a whole number with 2 ≤ n ≤ 10000000"):
        sim.sample(1)
    with pytest.raises(wobble.ParamError, match=r"n = -3"):
        sim.sample(-3)
    code, _, err = cli("simulate", "--case", "E.1", "--samples", "1")
    assert code == 2 and "samples = 1: a whole number with 2 ≤ samples ≤ 10000000" in err, err


def test_history_is_refused_in_the_clis_words(cli):
    """An unknown history name: the declaration's words on both faces."""
    with pytest.raises(wobble.ParamError, match=r"simulate: history = sideways: one of straight-line, constant"):
        wobble.simulate(wobble.Params(case="E.1"), history="sideways", t_end=1.0)
    code, _, err = cli("simulate", "--case", "E.1", "--history", "sideways")
    assert code == 2 and "straight-line" in err and "constant" in err, err
