"""python -m wobble.distributed {basin,sweep} ... --out DIR

Safe-push maps and stability charts on a Dask cluster, for people who do not write
Python. With ``--scheduler tcp://HOST:8786`` the work goes to that cluster's workers;
without it a LocalCluster of ``--workers`` processes (default: one per core) is started
for the run. Parameters as the ``wobble`` CLI: ``--case``, ``--params FILE``, ``--set
KEY=VALUE``, ``--model``; axes as ``KEY:MIN:MAX:POINTS``.

Writes DIR/basin.csv (the columns of ``wobble basin``'s basin.csv) or DIR/sweep.csv, and
DIR/run.json (the spec, warnings, tiles and seconds), each atomically. ``--checkpoint
CKPT`` keeps finished tiles, so the same command started again after a crash computes
only the rest. Invalid input: a one-line error and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from typing import List, Optional

import wobble

from . import basin, sweep
from .._declared import offered
from ._checkpoint import write_atomic


def _num(v: float) -> str:
    """A CSV number: Python's shortest round-trip form, empty for NaN."""
    return "" if math.isnan(v) else repr(float(v))


def _params(a) -> wobble.Params:
    sets = {}
    for kv in a.set:
        if "=" not in kv:
            raise wobble.ParamError(f"--set {kv!r}: expected KEY=VALUE, e.g. --set V=3")
        k, v = kv.split("=", 1)
        sets[k.strip()] = v.strip()
    if a.params:
        return wobble.Params.from_toml(a.params, case=a.case, model=a.model, **sets)
    return wobble.Params(case=a.case, model=a.model, **sets)


def _common(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("cluster")
    g.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler, e.g. tcp://HOST:8786 (default: a LocalCluster for this run)")
    g.add_argument("--workers", type=int, default=None, metavar="N",
                   help="LocalCluster worker processes, one thread each (default: the number of cores)")
    g.add_argument("--tile", type=int, default=None, metavar="ROWS",
                   help="rows per tile (default: from the measured cost per row)")
    g.add_argument("--checkpoint", metavar="DIR",
                   help="keep finished tiles here; a restart with the same spec skips them")
    g.add_argument("--retries", type=int, default=3, help="resubmissions of a tile after an unexpected error")
    g.add_argument("--quiet", action="store_true", help="no progress bar")
    g = p.add_argument_group("parameters (as the wobble CLI)")
    g.add_argument("--case", metavar="NAME", help="start from a parameter table (A.1 … E.4, table-3.2)")
    g.add_argument("--params", metavar="FILE", help="a TOML file of parameters")
    g.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a parameter (repeatable)")
    g.add_argument("--model", metavar="MODEL", help="pd or delayed-pd (default: the case's, else delayed-pd)")
    p.add_argument("--x", required=True, metavar="KEY:MIN:MAX:POINTS", help="horizontal axis, e.g. V:0.5:8:100")
    p.add_argument("--y", required=True, metavar="KEY:MIN:MAX:POINTS", help="vertical axis, e.g. tau:0.02:0.34:80")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")


def _declared_arguments(p: argparse.ArgumentParser, analysis: str) -> None:
    """The analysis's options as arguments, from the library's declarations (the keys,
    defaults, choices and docs of ``wobble basin --help``)."""
    for d in offered(analysis, "distributed"):
        flag = "--" + d["key"].replace("_", "-")
        doc = d["doc"] + (f" [{d['unit']}]" if d["unit"] else "")
        if d["type"] == "bool":
            if d["default"]:
                p.add_argument("--no-" + d["key"].replace("_", "-"), dest=d["key"],
                               action="store_false", help=doc)
            else:
                p.add_argument(flag, dest=d["key"], action="store_true", help=doc)
            continue
        kind = {"float": float, "int": int, "str": str}[d["type"]]
        default = d["default"]
        shown = d.get("unset") if default is None else default
        p.add_argument(flag, dest=d["key"], type=kind, default=default,
                       choices=d.get("choices"), help=f"{doc} (default: {shown})")


def _declared_values(a: argparse.Namespace, analysis: str) -> dict:
    return {d["key"]: getattr(a, d["key"]) for d in offered(analysis, "distributed")}


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m wobble.distributed",
        description="wobble's safe-push maps and stability charts on a Dask cluster "
        "(the same numbers as the local call, bit for bit).",
    )
    sub = ap.add_subparsers(dest="command", required=True, metavar="{basin,sweep}")
    b = sub.add_parser("basin", help="safe-push map (as `wobble basin`)")
    _common(b)
    _declared_arguments(b, "basin")
    b.add_argument("--max-points", type=int, default=wobble._wobble.DEFAULT_MAX_POINTS)
    s = sub.add_parser("sweep", help="stability chart over two parameters (as `wobble chart --x --y`)")
    _common(s)
    _declared_arguments(s, "chart")
    return ap


def _basin_csv(m) -> List[str]:
    x, y = m.x, m.y
    cols = {k: getattr(m, k) for k in ("safe_push", "fall_push", "fall_time", "status", "verdict",
                                          "abscissa", "d_tilde", "neutral_unstable",
                                          "survivor_above", "simulations", "failures")}
    st, vn = m.status_names, m.verdict_names
    lines = [",".join(["i", "j", m.x_key, m.y_key, "safe_push", "fall_push", "fall_time", "status",
                       "verdict", "abscissa", "d_tilde", "neutral_unstable", "survivor_above",
                       "simulations", "failures"])]
    for j in range(len(y)):
        for i in range(len(x)):
            c = {k: v[j, i] for k, v in cols.items()}
            lines.append(",".join([
                str(i), str(j), _num(x[i]), _num(y[j]), _num(c["safe_push"]), _num(c["fall_push"]),
                _num(c["fall_time"]), st[c["status"]], vn[c["verdict"]], _num(c["abscissa"]),
                _num(c["d_tilde"]), str(int(c["neutral_unstable"])), _num(c["survivor_above"]),
                str(int(c["simulations"])), str(int(c["failures"])),
            ]))
    return lines


def _sweep_csv(g) -> List[str]:
    x, y = g.x, g.y
    v, a, u = g.verdict, g.abscissa, g.unstable
    names = g.verdict_names
    lines = [",".join(["i", "j", g.x_key, g.y_key, "verdict", "abscissa", "unstable"])]
    for j in range(len(y)):
        for i in range(len(x)):
            lines.append(",".join([str(i), str(j), _num(x[i]), _num(y[j]), names[v[j, i]],
                                   _num(a[j, i]), "" if u[j, i] < 0 else str(int(u[j, i]))]))
    return lines


def _client(a):
    from dask.distributed import Client, LocalCluster

    if a.scheduler:
        return Client(a.scheduler), None
    n = a.workers or os.cpu_count() or 1
    if n < 1:
        raise wobble.ParamError(f"--workers {n}: need at least 1 worker")
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True)
    return Client(cluster), cluster


def main(argv: Optional[List[str]] = None) -> int:
    a = _parser().parse_args(argv)
    try:
        p = _params(a)
        if a.tile is not None and a.tile < 1:
            raise wobble.ParamError(f"--tile {a.tile}: a tile is at least 1 row")
        # check the whole spec before any cluster starts
        if a.command == "basin":
            plan = wobble._wobble.BasinPlan(p, a.x, a.y, a.model, _declared_values(a, "basin"),
                                            a.max_points)
        else:
            plan = wobble._wobble.SweepPlan(p, a.x, a.y, a.model, _declared_values(a, "chart"))
        client, cluster = _client(a)
    except (wobble.ParamError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    t0 = time.monotonic()
    try:
        opts = dict(tile=a.tile, checkpoint=a.checkpoint, retries=a.retries, progress=not a.quiet)
        if a.command == "basin":
            r = basin(client, p, a.x, a.y, a.model, max_points=a.max_points, **opts,
                      **_declared_values(a, "basin"))
            lines, name = _basin_csv(r), "basin.csv"
            warnings = list(r.warnings)
        else:
            r = sweep(client, p, a.x, a.y, a.model, **opts, **_declared_values(a, "chart"))
            lines, name = _sweep_csv(r), "sweep.csv"
            warnings = []
        secs = time.monotonic() - t0
        os.makedirs(a.out, exist_ok=True)
        text = "\n".join(lines) + "\n"
        write_atomic(os.path.join(a.out, name), lambda f: f.write(text.encode()))
        run = {
            "command": ["python", "-m", "wobble.distributed", *(argv if argv is not None else sys.argv[1:])],
            "wobble": wobble.__version__,
            "spec": plan.spec(),
            "scheduler": client.scheduler.address,
            "workers": len(client.nthreads()),
            "warnings": warnings,
            "seconds": secs,
        }
        doc = json.dumps(run, indent=1, allow_nan=False) + "\n"
        write_atomic(os.path.join(a.out, "run.json"), lambda f: f.write(doc.encode()))
    except (wobble.ParamError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    for w in warnings:
        print(f"warning: {w}", file=sys.stderr)
    print(f"{a.command} {a.x} × {a.y} in {secs:.1f} s; wrote {os.path.join(a.out, name)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
