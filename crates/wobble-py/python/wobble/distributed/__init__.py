"""wobble on a Dask cluster: sweeps, safe-push maps, amplitude sweeps, noise ensembles and
fall-probability maps cut into tiles, each tile one Dask task calling the Rust core with
the GIL released.

>>> from dask.distributed import Client, LocalCluster
>>> import wobble, wobble.distributed as wd
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))      # doctest: +SKIP
>>> b = wd.basin(client, wobble.Params(case="E.1"), x="V:0.5:8:100",
...              y="tau:0.02:0.34:80", checkpoint="basin-ckpt")           # doctest: +SKIP

Every function takes a ``dask.distributed.Client`` (None: the current one) and the local
call's arguments, and returns the local call's result object, **bit for bit the same** as
the local call whatever the number of workers, the tile size or the order the tiles finish
in: a tile computes exactly those points of the whole grid (the library's tile entry
points), and the tiles are put together by index.

Options of every function (keywords):

``tile``
    Units per tile — rows (sweep, basin, fall map) or runs (ensemble); default: chosen
    from the measured cost per unit (the first tiles are one unit each, later ones sized to
    take about ``tile_seconds`` and shrink towards the end, so that no worker waits for a
    long last tile).
``tile_seconds``
    Target duration of an automatic tile (default 1 s).
``checkpoint``
    A folder: each finished tile is written there atomically (a columnar ``.npz`` file)
    next to a manifest with the spec and its hash; a run restarted with the same spec and
    folder reads the finished tiles and computes only the rest; a different spec in the
    same folder is refused (:class:`CheckpointError`).
``retries``
    Times a tile is resubmitted after an unexpected exception on a worker (default 3).
    A worker that dies mid-run (killed, out of memory, node lost) loses only its tiles:
    the scheduler reruns them elsewhere (up to ``distributed.scheduler.allowed-failures``
    deaths per tile). Errors of wobble itself (``ParamError``, ``WobbleError``) are not
    retried: they are raised as in the local call.
``progress``
    True: a progress bar counting tiles (tqdm in a terminal or Jupyter, else a text bar);
    a callable is called with (tiles done, tiles planned). Dask's dashboard shows the
    tasks too (``client.dashboard_link``; keys ``wobble-ANALYSIS-…``).
``threads``
    Threads of one tile (default 1: Dask runs one task per worker thread, so a worker
    with ``threads_per_worker=k`` computes k tiles at once).

The amplitude sweep is two continuations (forward and backward), each sequential along
the axis: it is two tasks, at most twice as fast as one core.

A command line: ``python -m wobble.distributed basin --scheduler tcp://HOST:8786 ...
--out DIR`` (see ``python -m wobble.distributed --help``).
"""

from __future__ import annotations

import logging
import time
import uuid
from typing import Any, Dict, List, Optional, Tuple

from .. import ParamError, WobbleError, _wobble
from .. import _progress as _local_progress
from .._declared import declared, defaults as _declared_defaults
from ._checkpoint import Checkpoint, CheckpointError

__all__ = [
    "sweep",
    "basin",
    "amplitude",
    "ensemble",
    "fall_map",
    "run_plan",
    "CheckpointError",
]

log = logging.getLogger("wobble.distributed")

#: Default target duration of an automatically sized tile [s].
TILE_SECONDS = 1.0

def _run_tile(plan, start: int, end: int, threads: Optional[int]):
    """One task: the tile's columns and the seconds it took, or wobble's own exception
    (deterministic: raised by the driver as the local call raises it, never retried)."""
    t0 = time.perf_counter()
    try:
        cols = plan.tile(start, end, threads)
    except (ParamError, WobbleError) as e:
        return ("error", e, time.perf_counter() - t0)
    return ("ok", cols, time.perf_counter() - t0)


def _progress(progress: Any, desc: str):
    """(callback, close) for a progress argument: True → a bar of tiles (its total grows
    as tiles are planned); a callable → called with (tiles done, tiles planned);
    False/None → nothing. wobble's own helper, counting tiles."""
    return _local_progress(progress, desc, unit="tile")


def _client(client):
    if client is not None:
        return client
    from dask.distributed import get_client

    return get_client()


class _Threads:
    """Worker threads of the cluster (at least 1, for a cluster still starting), asked of
    the scheduler at most once a second (each ask is a round trip: not once per tile)."""

    def __init__(self, client) -> None:
        self.client = client
        self.when = -1e9
        self.n = 1

    def __call__(self) -> int:
        now = time.monotonic()
        if now - self.when > 1.0:
            try:
                self.n = max(1, sum(self.client.nthreads().values()))
            except Exception:  # noqa: BLE001 - a cluster without workers yet
                self.n = 1
            self.when = now
        return self.n


class _Sizer:
    """Tile sizes: fixed, or guided by the measured cost per unit — the first tiles are
    one unit each; then units that take about ``seconds``, but never more than a quarter
    of the remaining units per worker thread, so tiles shrink towards the end."""

    def __init__(self, fixed: Optional[int], seconds: float) -> None:
        self.fixed = fixed
        self.seconds = seconds
        self.busy = 0.0
        self.units = 0

    def measured(self, units: int, seconds: float) -> None:
        self.busy += seconds
        self.units += units

    def cost(self) -> Optional[float]:
        """Seconds per unit so far (None before the first tile)."""
        return self.busy / self.units if self.units else None

    def next(self, remaining: int, threads: int) -> int:
        if self.fixed is not None:
            return self.fixed
        c = self.cost()
        if c is None:
            return 1
        want = int(self.seconds / c) if c > 0 else remaining
        cap = -(-remaining // (4 * threads))
        return max(1, min(want, cap))


def _gaps(units: int, done: List[Tuple[int, int]]) -> List[Tuple[int, int]]:
    """The ranges of 0..units not covered by the sorted, disjoint ranges ``done``."""
    out, a = [], 0
    for s, e in done:
        if s > a:
            out.append((a, s))
        a = max(a, e)
    if a < units:
        out.append((a, units))
    return out


def run_plan(
    client,
    plan,
    *,
    tile: Optional[int] = None,
    tile_seconds: float = TILE_SECONDS,
    checkpoint: Optional[str] = None,
    retries: int = 3,
    progress: Any = False,
    threads: Optional[int] = 1,
):
    """Run a plan (a ``wobble._wobble.Plan``, made by ``SweepPlan``, ``BasinPlan``, …) on the cluster and
    return its result. The functions of this module build the plan from the local call's
    arguments and call this; see the module documentation for the options."""
    from dask.distributed import as_completed

    client = _client(client)
    if tile is not None and (not isinstance(tile, int) or isinstance(tile, bool) or tile < 1):
        raise ParamError(f"tile = {tile!r}: a tile is a whole number ≥ 1 of {plan.unit}")
    if not (isinstance(tile_seconds, (int, float)) and tile_seconds > 0):
        raise ParamError(f"tile_seconds = {tile_seconds!r}: must be a number > 0")
    if not isinstance(retries, int) or retries < 0:
        raise ParamError(f"retries = {retries!r}: must be a whole number ≥ 0")
    if threads is not None and (not isinstance(threads, int) or threads < 1):
        raise ParamError(f"threads = {threads!r}: need at least 1 thread per tile (or None: all cores)")
    units = plan.units
    analysis = plan.analysis
    if analysis == "amplitude":
        tile = 1
    unit = plan.unit

    ck = None
    results: Dict[int, Tuple[int, Dict[str, Any]]] = {}  # start -> (end, columns)
    if checkpoint is not None:
        ck = Checkpoint(str(checkpoint), plan.spec(), units, unit)
        for s, e, cols in ck.finished():
            results[s] = (e, cols)
    skipped = len(results)
    queue = _gaps(units, sorted((s, e) for s, (e, _) in results.items()))
    remaining = sum(e - s for s, e in queue)
    if skipped:
        log.info("%s: %d tiles (%d of %d %s) from checkpoint %s", analysis, skipped,
                 units - remaining, units, unit, checkpoint)

    sizer = _Sizer(tile, tile_seconds)
    planned = skipped + (0 if tile is None else sum(-(-(e - s) // tile) for s, e in queue))
    cb, close = _progress(progress, f"{analysis} tiles")
    done = skipped
    token = uuid.uuid4().hex[:12]
    nthreads = _Threads(client)
    futures: Dict[Any, Tuple[int, int]] = {}
    # results are fetched on the client's event loop as tasks finish (not one blocking
    # round trip per tile); an unexpected exception of a task is raised here
    ac = as_completed(loop=client.loop, with_results=True)
    first_error: Optional[Tuple[int, BaseException]] = None

    def submit_more() -> None:
        nonlocal remaining, planned
        # enough tiles in flight that no worker thread waits for the driver's next
        # submission, few enough that guided sizes still adapt
        limit = max(8 * nthreads(), 16)
        while queue and len(futures) < limit:
            s, e = queue[0]
            n = min(sizer.next(remaining, nthreads()), e - s)
            if first_error is not None and s > first_error[0]:
                return  # nothing after the first error is needed
            queue[0] = (s + n, e)
            if s + n == e:
                queue.pop(0)
            remaining -= n
            if tile is None:
                planned += 1
            f = client.submit(
                _run_tile, plan, s, s + n, threads,
                key=f"wobble-{analysis}-{s}-{s + n}-{token}", retries=retries, pure=False,
            )
            futures[f] = (s, s + n)
            ac.add(f)

    def report() -> None:
        if cb is not None:
            cb(done, max(planned, done))

    try:
        report()
        submit_more()
        for f, (status, value, seconds) in ac:
            s, e = futures.pop(f)
            f.release()
            if status == "error":
                if first_error is None or s < first_error[0]:
                    first_error = (s, value)
            else:
                sizer.measured(e - s, seconds)
                results[s] = (e, value)
                if ck is not None:
                    ck.write(s, e, value)
                done += 1
                report()
            if first_error is not None:
                # the local call reports the first bad point in index order: wait for the
                # tiles before it, drop the rest
                pending_before = any(a < first_error[0] for a, _ in futures.values())
                if not pending_before:
                    break
            submit_more()
        if first_error is not None:
            for f in list(futures):
                f.cancel()
            raise first_error[1]
    finally:
        close()
        for f in list(futures):
            f.cancel()

    starts = sorted(results)
    tiles = [results[s][1] for s in starts]
    cost = sizer.cost()
    log.info("%s: %d tiles computed, %d from checkpoint%s", analysis, done - skipped, skipped,
             f", {cost * 1e3:.3g} ms per {unit[:-1]}" if cost else "")
    return plan.assemble(tiles)


def _opts(kw: Dict[str, Any]) -> Dict[str, Any]:
    return {k: kw[k] for k in ("tile", "tile_seconds", "checkpoint", "retries", "progress", "threads")}


@declared("chart", face="distributed")
def sweep(
    client,
    params,
    x,
    y,
    model: Optional[str] = None,
    progress: Any = False,
    *,
    tile: Optional[int] = None,
    tile_seconds: float = TILE_SECONDS,
    checkpoint: Optional[str] = None,
    retries: int = 3,
    threads: Optional[int] = 1,
    **options: Any,
):
    """:func:`wobble.sweep` on the cluster, in tiles of rows; the same ``Grid``, bit for
    bit. An invalid grid point raises the local call's ``ParamError`` (the first bad point
    in row-major order). Cluster options: see :mod:`wobble.distributed`. The chart's
    options (declared once in the library):

    {options}
    """
    plan = _wobble.SweepPlan(params, x, y, model, options)
    return run_plan(client, plan, **_opts(locals()))


@declared("basin", face="distributed")
def basin(
    client,
    params,
    x,
    y,
    model: Optional[str] = None,
    *,
    threads: Optional[int] = 1,
    max_points: int = _wobble.DEFAULT_MAX_POINTS,
    progress: Any = False,
    tile: Optional[int] = None,
    tile_seconds: float = TILE_SECONDS,
    checkpoint: Optional[str] = None,
    retries: int = 3,
    controller: Any = None,
    **options: Any,
):
    """:func:`wobble.basin` on the cluster, in tiles of rows; the same ``Basin``, bit for
    bit (warnings included). ``threads`` is per tile here (default 1). Cluster options: see
    :mod:`wobble.distributed`. The search's options (declared once in the library):

    {options}
    """
    _no_user_law(controller)
    plan = _wobble.BasinPlan(params, x, y, model, options, max_points)
    return run_plan(client, plan, **_opts(locals()))


def _no_user_law(controller) -> None:
    """Refuse a user control law in one line: the plans carry the parameters' PD law only."""
    if controller is not None:
        raise ParamError(
            "controller: the distributed plans take the parameters' PD law only (a tile is "
            "rebuilt from the plan's parameters on each worker, and a Python callable would "
            "be pickled there and run on one thread under the GIL); run wobble.basin or "
            "wobble.ensemble with controller= locally"
        )


@declared("amplitude", face="distributed")
def amplitude(
    client,
    params,
    vary: str,
    start: float,
    stop: float,
    points: int = _declared_defaults("amplitude.points", "distributed")["points"],
    model: Optional[str] = None,
    progress: Any = False,
    *,
    checkpoint: Optional[str] = None,
    retries: int = 3,
    **options: Any,
):
    """:func:`wobble.amplitude` on the cluster: the forward and the backward sweep as two
    tasks (each is a continuation, sequential along the axis), put together with the
    linear crossings; the same ``Amplitude``, bit for bit. ``vary`` goes from ``start``
    to ``stop`` over ``points`` values (default: the declared ``amplitude.points``, as
    :func:`wobble.amplitude`). The sweep's options (declared once in the library):

    {options}
    """
    plan = _wobble.AmplitudePlan(params, vary, start, stop, points, model, options)
    return run_plan(client, plan, tile=1, checkpoint=checkpoint, retries=retries,
                    progress=progress)


@declared("ensemble", face="distributed")
def ensemble(
    client,
    params,
    noise: float,
    model: Optional[str] = None,
    *,
    threads: Optional[int] = 1,
    progress: Any = False,
    tile: Optional[int] = None,
    tile_seconds: float = TILE_SECONDS,
    checkpoint: Optional[str] = None,
    retries: int = 3,
    controller: Any = None,
    **options: Any,
):
    """:func:`wobble.ensemble` on the cluster, in tiles of runs (run r depends on (seed,
    r) only); the same ``Ensemble``, bit for bit. ``threads`` is per tile here (default 1).
    Cluster options: see :mod:`wobble.distributed`. The runs' options (declared once in the
    library):

    {options}
    """
    _no_user_law(controller)
    plan = _wobble.EnsemblePlan(params, noise, model, options)
    return run_plan(client, plan, **_opts(locals()))


@declared("ensemble", face="distributed")
def fall_map(
    client,
    params,
    noise: float,
    x,
    y,
    model: Optional[str] = None,
    *,
    threads: Optional[int] = 1,
    progress: Any = False,
    tile: Optional[int] = None,
    tile_seconds: float = TILE_SECONDS,
    checkpoint: Optional[str] = None,
    retries: int = 3,
    **options: Any,
):
    """:func:`wobble.fall_map` on the cluster, in tiles of rows; the same ``FallMap``, bit
    for bit. Cluster options: see :mod:`wobble.distributed`. The runs' options (declared
    once in the library):

    {options}
    """
    plan = _wobble.FallMapPlan(params, noise, x, y, model, options)
    return run_plan(client, plan, **_opts(locals()))
