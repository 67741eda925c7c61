"""The CLI's Parquet files open in pandas (pyarrow engine) with the CSV's columns, dtypes
that say what a column is, and the same values as the CSV of the same run (the CSV is the
independent text path: pandas' own float parser). Skipped when pyarrow is absent."""

import math

import pytest

pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")


def _both(cli, tmp_path, *args):
    """Run `wobble ARGS` once per format; return the two output folders."""
    dirs = {}
    for fmt in ("csv", "parquet"):
        out = tmp_path / fmt
        code, _, err = cli(*args, "--format", fmt, "--out", str(out))
        assert code == 0, err
        dirs[fmt] = out
    return dirs["csv"], dirs["parquet"]


def _assert_equal_frames(c, p):
    assert list(p.columns) == list(c.columns)
    assert len(p) == len(c) > 0
    for name in c.columns:
        a, b = c[name], p[name]
        if a.dtype.kind == "f" or b.dtype.kind == "f":
            for x, y in zip(a.astype(float), b.astype(float)):
                assert (math.isnan(x) and math.isnan(y)) or x == y, name
        else:
            assert a.astype(str).tolist() == b.astype(str).tolist(), name


def test_chart_grid_reads_in_pandas(cli, tmp_path):
    c_dir, p_dir = _both(
        cli, tmp_path, "chart", "--case", "E.1", "--x", "P:0:120:13", "--y", "D:-10:40:9",
        "--quiet",
    )
    grids = [f.stem for f in p_dir.glob("*.parquet")]
    assert grids
    for stem in grids:
        c = pd.read_csv(c_dir / f"{stem}.csv")
        p = pd.read_parquet(p_dir / f"{stem}.parquet")
        assert p["P"].dtype == "float64" and p["abscissa"].dtype == "float64"
        assert pd.api.types.is_string_dtype(p["verdict"])
        # int32 (float64 when nulls are present: pandas' default for a nullable int column)
        assert str(p["unstable"].dtype) in ("int32", "float64", "Int32")
        _assert_equal_frames(c, p)
        # x fastest, as in the CSV: the first row of y holds every x
        assert p["D"].iloc[:13].nunique() == 1 and p["P"].iloc[:13].is_monotonic_increasing


def test_trajectory_reads_in_pandas(cli, tmp_path):
    c_dir, p_dir = _both(
        cli, tmp_path, "simulate", "--case", "E.1", "--t-end", "2", "--samples", "201"
    )
    c = pd.read_csv(c_dir / "trajectory.csv")
    p = pd.read_parquet(p_dir / "trajectory.parquet")
    assert all(p[k].dtype == "float64" for k in p.columns)
    _assert_equal_frames(c, p)
