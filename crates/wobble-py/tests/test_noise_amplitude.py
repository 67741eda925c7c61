"""wobble.ensemble, wobble.fall_map and wobble.amplitude against the CLI's output for the
same input (`wobble ensemble --json`, `wobble ensemble --x --y --json`, `wobble amplitude`'s
amplitude.csv): the same Rust code, so the same numbers to the last digit the text keeps."""

import csv
import math

import numpy as np
import pytest

import wobble


def test_ensemble_equals_the_cli(cli_json):
    p = wobble.Params(sigma=0.0)
    e = wobble.ensemble(p, noise=0.1, runs=60, t_end=8.0, seed=5)
    j = cli_json("ensemble", "--noise", "0.1", "--set", "sigma=0", "--runs", "60", "--t-end", "8",
                 "--seed", "5")
    assert (e.runs, e.falls, e.failures) == (j["runs"], j["falls"], j["failures"])
    assert 0 < e.falls < 60
    assert e.fall_probability == j["fall_probability"]
    assert e.stationary == j["stationary"]
    assert e.survival_t.tolist() == j["survival"]["t"]
    assert e.survival.tolist() == j["survival"]["S"]
    assert e.fall_times.tolist() == j["fall_times"]
    assert e.h == j["dt"] and e.steps == j["steps"]
    # progress counts runs and ends at the total
    seen = []
    e2 = wobble.ensemble(p, noise=0.1, runs=60, t_end=8.0, seed=5, progress=lambda d, n: seen.append((d, n)))
    assert seen[-1] == (60, 60) and e2.to_dict() == e.to_dict()
    with pytest.raises(wobble.ParamError, match="runs = 0"):
        wobble.ensemble(p, noise=0.1, runs=0)
    with pytest.raises(wobble.ParamError, match="scheme"):
        wobble.ensemble(p, noise=0.1, scheme="rk4")


def test_fall_map_equals_the_cli(cli_json):
    p = wobble.Params(sigma=0.0)
    f = wobble.fall_map(p, noise=0.3, x="V:1.5:3:3", y=("tau", 0.25, 0.35, 2), runs=8, t_end=5.0)
    j = cli_json("ensemble", "--noise", "0.3", "--set", "sigma=0", "--runs", "8", "--t-end", "5",
                 "--x", "V:1.5:3:3", "--y", "tau:0.25:0.35:2")
    assert f.fall_probability.shape == (2, 3)
    for c in j["cells"]:
        i, k = c["i"], c["j"]
        assert f.fall_probability[k, i] == c["fall_probability"]["estimate"]
        assert f.ci_low[k, i] == c["fall_probability"]["ci_low"]
        assert f.falls[k, i] == c["falls"] and f.steps[k, i] == c["steps"]
        for name in ("median_fall_time", "var_phi"):
            v = getattr(f, name)[k, i]
            assert (math.isnan(v) and c[name] is None) or v == c[name], name
        assert f.abscissa[k, i] == c["abscissa"]
    np.testing.assert_array_equal(f.x, [1.5, 2.25, 3.0])


@pytest.mark.parametrize("law", [{"tau_P": 0.1, "tau_D": 0.25}, {"kernel": "window", "window": 0.2}])
def test_ensemble_and_fall_map_with_separate_delays_or_the_window_equal_the_cli(cli_json, law):
    # issue 27: the noisy runs with the neutral lag tau_D (the window's far edge) on the grid
    # and the other lag interpolated; the same Rust code from both faces
    p = wobble.Params(sigma=0.0, **law)
    sets = [a for k, v in law.items() for a in ("--set", f"{k}={v}")]
    e = wobble.ensemble(p, noise=0.1, runs=40, t_end=8.0, seed=5)
    j = cli_json("ensemble", "--noise", "0.1", "--set", "sigma=0", *sets, "--runs", "40",
                 "--t-end", "8", "--seed", "5")
    assert (e.runs, e.falls) == (j["runs"], j["falls"])
    assert e.stationary == j["stationary"] and e.h == j["dt"] and e.steps == j["steps"]
    assert e.fall_times.tolist() == j["fall_times"]
    f = wobble.fall_map(p, noise=0.3, x="V:1.5:3:2", y=("D", 18, 22, 2), runs=6, t_end=4.0)
    jm = cli_json("ensemble", "--noise", "0.3", "--set", "sigma=0", *sets, "--runs", "6",
                  "--t-end", "4", "--x", "V:1.5:3:2", "--y", "D:18:22:2")
    for c in jm["cells"]:
        i, k = c["i"], c["j"]
        assert f.fall_probability[k, i] == c["fall_probability"]["estimate"]
        assert f.steps[k, i] == c["steps"] and f.abscissa[k, i] == c["abscissa"]


def test_amplitude_equals_the_cli(cli, tmp_path):
    a = wobble.amplitude(wobble.Params(case="E.4"), vary="D", start=19.0, stop=21.0, points=3,
                         window=5.0, min_time=10.0, max_time=20.0)
    code, _, err = cli("amplitude", "--case", "E.4", "--vary", "D", "--from", "19", "--to", "21",
                       "--points", "3", "--window", "5", "--min-time", "10", "--max-time", "20",
                       "--out", str(tmp_path), "--quiet")
    assert code == 0, err
    rows = list(csv.DictReader(open(tmp_path / "amplitude.csv")))
    for r in rows:
        d = a.forward if r["direction"] == "forward" else a.backward
        i = int(r["index"])
        assert d["state"][i] == r["state"]
        # an empty CSV field is a quantity not determined (NaN in the arrays), e.g. the period
        # of the first window at D = 19 under Hale's solution
        for key in ("amplitude", "period", "time"):
            if r[key] == "":
                assert math.isnan(d[key][i]), (key, i)
            else:
                assert d[key][i] == float(r[key]), (key, i)
    # E.4's limit cycle: max |φ| ≈ 0.165 rad at D = 20 (crates/wobble/tests/all/basin_amplitude.rs)
    assert abs(a.forward["amplitude"][1] - 0.165) < 0.002
    assert a.hysteresis() == []
    with pytest.raises(wobble.ParamError, match="amplitude: model rigid: a push or a steady wobble needs the skater's controller"):
        wobble.amplitude(wobble.Params(model="rigid"), vary="V", start=1, stop=2, points=2)


@pytest.mark.parametrize("sets", [{"tau_P": 0.2, "tau_D": 0.294}, {"kernel": "window", "window": 0.1}])
def test_amplitude_with_two_lags_equals_the_cli(cli, tmp_path, sets):
    """Separate delays and the window kernel (issue 27): the sweep's runs are continued
    through both lags (crates/wobble/tests/all/amplitude_controllers.rs checks them against one
    long run); Python and the CLI give the same numbers, and E.4 still has its limit cycle."""
    a = wobble.amplitude(wobble.Params(case="E.4", **sets), vary="D", start=19.0, stop=21.0,
                         points=2, max_time=60.0)
    args = [x for k, v in sets.items() for x in ("--set", f"{k}={v}")]
    code, _, err = cli("amplitude", "--case", "E.4", "--vary", "D", "--from", "19", "--to", "21",
                       "--points", "2", "--max-time", "60", *args, "--out", str(tmp_path), "--quiet")
    assert code == 0, err
    rows = list(csv.DictReader(open(tmp_path / "amplitude.csv")))
    assert len(rows) == 4
    for r in rows:
        d = a.forward if r["direction"] == "forward" else a.backward
        i = int(r["index"])
        assert d["state"][i] == r["state"]
        for key in ("amplitude", "period", "time"):
            if r[key] == "":
                assert math.isnan(d[key][i]), (key, i)
            else:
                assert d[key][i] == float(r[key]), (key, i)
    assert "oscillating" in list(a.forward["state"]) and float(np.nanmax(a.forward["amplitude"])) > 0.05
