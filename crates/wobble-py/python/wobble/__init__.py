"""wobble: skateboard dynamics and stability under human control, from Python.

After B. Várszegi, *The effect of time delay in skateboard balancing* (MSc thesis, BME,
2013). The numbers are those of the ``wobble`` command-line tool (the same Rust code).

>>> import wobble
>>> p = wobble.Params(case="E.1", V=3.0)
>>> wobble.stability(p).verdict
'...'

Calls (each as a ``wobble`` command, ``help(wobble.NAME)`` for the arguments):
:func:`stability`, :func:`simulate`, :func:`sweep` (stability charts; ``abscissa=True`` as
``--abscissa``), :func:`basin`, :func:`amplitude`, :func:`ensemble`, :func:`fall_map`,
:func:`equilibria`, :func:`orbits`, :func:`design` (best gains over speed),
:func:`design_chart` (the highest-speed chart of ``wobble design --x --y``), :func:`hopf`.

Units are SI throughout: lengths [m], speed V [m/s], angles [rad] (kappa_deg in degrees),
gains P [N m/rad] and D [N m s/rad], the delay tau [s], roots and abscissae [1/s].

Errors: :class:`ParamError` (a ``ValueError``) for invalid input, with the CLI's one-line
message; :class:`SimulationError`, :class:`AnalysisError` for computations that failed;
:class:`InternalError` for a bug (a Rust panic, caught). Long calls release the GIL, run in
parallel inside, and stop on Ctrl-C (``KeyboardInterrupt``).

On a Dask cluster: :mod:`wobble.distributed` (sweep, basin, amplitude, ensemble and fall
map in tiles, the same results bit for bit).
"""

from __future__ import annotations

import sys
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _wobble
from ._declared import declared, defaults as _declared_defaults
from ._wobble import (
    Amplitude,
    AnalysisError,
    Basin,
    Controller,
    DesignChart,
    Ensemble,
    FallMap,
    Grid,
    InternalError,
    Orbits,
    Params,
    ParamError,
    SimulationError,
    Simulation,
    Stability,
    WobbleError,
    CASES,
    STATUS_NAMES,
    VERDICT_NAMES,
)

#: The history and samples a simulation's faces choose, declared once in the library
#: (``wobble::simulate::TrajectoryOptions``): the defaults of ``simulate(history=…)`` and
#: ``Simulation.sample(n)`` / ``to_pandas(n)``.
_TRAJECTORY = _declared_defaults("simulate.trajectory", None)
#: The number of values of an amplitude sweep (``wobble::amplitude::SweepPoints``).
_AMPLITUDE_POINTS = _declared_defaults("amplitude.points")["points"]

__version__: str = _wobble.__version__

__all__ = [
    "Params",
    "Stability",
    "Simulation",
    "Controller",
    "Grid",
    "Basin",
    "Orbits",
    "Amplitude",
    "Ensemble",
    "FallMap",
    "DesignChart",
    "stability",
    "simulate",
    "sweep",
    "basin",
    "equilibria",
    "design",
    "design_chart",
    "hopf",
    "orbits",
    "amplitude",
    "ensemble",
    "fall_map",
    "capabilities",
    "WobbleError",
    "ParamError",
    "SimulationError",
    "AnalysisError",
    "InternalError",
    "CASES",
    "VERDICT_NAMES",
    "STATUS_NAMES",
    "__version__",
]

Axis = Union[Tuple[str, float, float, int], str]
History = Union[str, "Simulation", Callable[[float], Tuple[Sequence[float], Sequence[float]]]]
ProgressArg = Union[bool, None, Callable[[int, int], Any]]


class _TextBar:
    """A minimal progress bar on stderr, for when tqdm is not installed."""

    def __init__(self, total: int, desc: str) -> None:
        self.total = max(int(total), 1)
        self.desc = desc
        self.start = time.monotonic()
        self.last = -1

    def __call__(self, done: int, total: int) -> None:
        pct = int(100 * done / self.total)
        if pct == self.last:
            return
        self.last = pct
        width = 30
        fill = width * done // self.total
        elapsed = time.monotonic() - self.start
        sys.stderr.write(
            f"\r{self.desc} [{'=' * fill}{' ' * (width - fill)}] {done}/{self.total} ({elapsed:.1f} s)"
        )
        if done >= self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()

    def close(self) -> None:
        if self.last < 100:
            sys.stderr.write("\n")
            sys.stderr.flush()


class _Bar:
    """A progress bar whose total is taken from each call (it may grow, as a distributed
    run plans tiles, or be known only to the Rust side): tqdm in a terminal or Jupyter if
    installed, else :class:`_TextBar`; created at the first call."""

    def __init__(self, desc: str, unit: str = "pt") -> None:
        self.desc = desc
        self.unit = unit
        self.bar = None
        self.text: Optional[_TextBar] = None

    def __call__(self, done: int, total: int) -> None:
        if self.bar is None and self.text is None:
            try:
                from tqdm.auto import tqdm  # terminal or Jupyter widget

                self.bar = tqdm(total=total, desc=self.desc, unit=self.unit)
            except ImportError:
                self.text = _TextBar(total, self.desc)
        if self.bar is not None:
            if self.bar.total != total:
                self.bar.total = total
            if done > self.bar.n:
                self.bar.update(done - self.bar.n)
        else:
            self.text.total = max(int(total), 1)
            self.text(done, total)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.text is not None:
            self.text.close()


def _progress(progress: ProgressArg, desc: str, unit: str = "pt"):
    """A (callback, close) pair for a progress argument: True → a :class:`_Bar`; a
    callable → called with (done, total); False/None → nothing. Shared with
    :mod:`wobble.distributed` (a bar of tiles there)."""
    if progress is None or progress is False:
        return None, lambda: None
    if progress is True:
        bar = _Bar(desc, unit)
        return bar, bar.close
    if callable(progress):
        return progress, lambda: None
    raise ParamError(f"progress = {progress!r}: expected True, False or a callable (done, total)")


def capabilities() -> Dict[str, Any]:
    """Which analysis takes which model variant, and which face offers it (the library's one
    declaration, ``wobble capabilities --json``): ``{analysis: {"variants": {label: True or
    the reason it is refused}, "faces": {face: {"entry": name, "omitted_variants": {label:
    why the face cannot give it}} or {"omitted": reason}}}}``. A label is the model and what
    it has beyond the thesis's undamped board and law (``"pd with c_t > 0"``, ``"delayed-pd
    with a gamma kernel"``); a refused variant raises :class:`ParamError` with
    ``"ANALYSIS: model LABEL: reason"``."""
    import json

    return json.loads(_wobble.capabilities_json())


def stability(
    params: Params, model: Optional[str] = None, controller: Optional[Controller] = None
) -> Stability:
    """The linear stability of straight-line motion.

    Parameters
    ----------
    params : Params
        The parameters (SI units).
    model : str, optional
        "self-balancing", "constant-speed", "rigid", "pd" or "delayed-pd"; default
        ``params.model``.
    controller : Controller, optional
        A terms law ``Controller(terms=[(gain, signal, delay), ...])`` in place of the
        parameters' PD law (P, D, tau): the delayed, undamped skater with
        D(λ) = λ² − α_g² + (α_st² + α_V² θ_h + α_V θ_a λ)·C(λ), C = Σ g λ^j e^(−λ delay)
        (docs/controllers.md, "User laws"). No critical values or delay margins then (they
        are the PD law's closed forms). A callable law ``Controller(law=f, lags=[...])``
        is analysed through its linearisation about straight running at t = 0 (central
        differences of step 2^-20, exact for a law linear in φ, σ); one whose torque at
        straight running is not 0 has none and is refused.

    Returns
    -------
    Stability
        ``.verdict`` (str, as the CLI prints it), ``.rightmost_roots`` (complex128 array,
        λ in 1/s, by decreasing real part), ``.unstable_root_count`` (int or None),
        ``.hurwitz_determinants``, ``.critical`` (dict of critical values, e.g. V_c [m/s],
        tau_c [s]; None where absent), ``.delay_margins`` (the delayed skater's smallest
        increase of tau_P with tau_D held and of tau_D with tau_P held at which a root
        crosses [s]; None where absent) and ``.to_dict()``, equal to
        ``wobble stability --json``.

    Raises
    ------
    ParamError
        Invalid input (e.g. an unknown model).
    AnalysisError
        The characteristic roots could not be computed.
    """
    return _wobble.stability(params, model, controller)


@declared("simulate")
def simulate(
    params: Params,
    model: Optional[str] = None,
    history: History = _TRAJECTORY["history"],
    *,
    controller: Optional[Controller] = None,
    **options: Any,
) -> Simulation:
    """Simulate the nonlinear equations of motion from the initial conditions.

    Parameters
    ----------
    params : Params
        Parameters and initial conditions (sigma [rad/s], phi [rad], X, Y [m], psi [rad]).
    model : str, optional
        The model; default ``params.model``.
    history : str, Simulation or callable
        The state on [t0 − τ, t0] of the delayed skater ("delayed-pd" with tau > 0):
        "straight-line" (default: σ = φ = 0, X = X(0) + V t, (E.0.1)), "constant" (the
        initial state held), a previous :class:`Simulation` (continue it: start from its
        final time and state, its trajectory is the history; ``t_end`` is then the end of
        the continued run), or a callable ``f(t) -> (x, dx)`` returning the state and its
        time derivative, each a sequence in ``state_names`` order, for t in [−τ, 0]; the run
        starts from the initial conditions of ``params``.
    controller : Controller, optional
        A user law in place of the parameters' PD law (the delayed, undamped skater):
        ``Controller(terms=[(gain, "phi" or "sigma", delay), ...])``, M_c = Σ gain ·
        signal(t − delay), or ``Controller(law=f, lags=[τ1, τ2, ...])`` with
        ``f(t, phi, sigma) -> M_c`` [N m], ``phi``/``sigma`` tuples of φ, σ at t − τk. The
        callable's exceptions (and a value that is not a finite number, as ParamError)
        are raised; it is called about three times per right-hand-side evaluation (its
        rate by a central difference), docs/controllers.md gives the cost.
    {options}

    The run's options are declared once in the library (``wobble::simulate::SimOptions``):
    the same keys, defaults and checks as ``wobble simulate --help`` (``stop_at_fall``
    there is ``--no-stop-at-fall``).

    Returns
    -------
    Simulation
        ``.state_names``, ``.t`` (n,), ``.y`` (n, dim), ``.at(t)``, ``.sample(n)``,
        ``.outcome``, ``.ending``, ``.to_pandas()`` (see :class:`Simulation`).

    Raises
    ------
    ParamError
        Invalid options or history (the history callable's own exceptions propagate).
    SimulationError
        The integration failed.
    KeyboardInterrupt
        On Ctrl-C: raised within 0.1 s. A run with a user history stops at its next step;
        one with a built-in history finishes in the background, as the library offers no
        way to stop it yet.
    """
    return _wobble.simulate(params, model, history, options, controller)


@declared("chart")
def sweep(
    params: Params,
    x: Axis,
    y: Axis,
    model: Optional[str] = None,
    progress: ProgressArg = False,
    **options: Any,
) -> Grid:
    """A two-parameter stability chart (as ``wobble chart --model M --x ... --y ...``).

    Parameters
    ----------
    params : Params
        The fixed parameters.
    x, y : tuple or str
        Axes as ``(KEY, MIN, MAX, POINTS)``, e.g. ``("P", 0, 100, 400)``, or the CLI's
        ``"P:0:100:400"``; KEY is any numeric symbol (SI units).
    model : str, optional
        Default ``params.model``.
    progress : bool or callable
        True: a progress bar (tqdm in a terminal or Jupyter if installed, else a text bar
        on stderr); a callable is called with (points done, points in total).
    {options}

    The chart's options are declared once in the library (``wobble::sweep::ChartSettings``):
    the same keys, defaults and checks as ``wobble chart --help``. Without ``abscissa`` the
    verdicts and root counts are the same and the sweep costs about half: the root count
    decides the verdict, the certified rightmost root is skipped, and ``.abscissa`` is NaN
    except at essentially unstable points (ln|d̃|/τ). The polynomial models always get it
    (it is free there).

    Returns
    -------
    Grid
        ``.x``, ``.y`` (1-D axes); ``.verdict`` (int8 codes, see ``.verdict_names``),
        ``.abscissa`` (float64, spectral abscissa [1/s]), ``.unstable`` (int32, −1 where
        undefined), ``.stable`` (bool), each of shape (len(y), len(x)); ``.to_xarray()``;
        ``.computed`` (the columns computed, as the CLI's grid JSON "computed") and
        ``.abscissa_computed`` (bool).

    The GIL is released while the chart is computed in parallel; Ctrl-C raises
    ``KeyboardInterrupt`` within a second.
    """
    cb, close = _progress(progress, "sweep")
    try:
        return _wobble.sweep(params, x, y, model, cb, options)
    finally:
        close()


@declared("basin")
def basin(
    params: Params,
    x: Axis,
    y: Axis,
    model: Optional[str] = None,
    *,
    threads: Optional[int] = None,
    max_points: int = _wobble.DEFAULT_MAX_POINTS,
    progress: ProgressArg = False,
    controller: Optional[Controller] = None,
    **options: Any,
) -> Basin:
    """A safe-perturbation map (as ``wobble basin``): over a grid of two parameters, the
    largest push the skater survives for ``horizon`` seconds.

    Parameters
    ----------
    params : Params
        The fixed parameters (a controlled model: "pd" or "delayed-pd"; damped trucks
        c_t > 0 too).
    x, y : tuple or str
        Axes, as in :func:`sweep`.
    {options}
    threads : int, optional
        Worker threads (default all cores); the map does not depend on it.
    max_points : int
        Refuse larger grids.
    progress : bool or callable
        As in :func:`sweep`.
    controller : Controller, optional
        A user law in place of the parameters' PD law (the delayed, undamped skater; the
        axes then cannot be P, D, tau or s_t), as in :func:`simulate`. Every push runs to
        the horizon (no early capture); the linear verdict is the law's own C(λ), a
        callable's its linearisation about straight running. A terms law runs in Rust on
        any number of threads; a callable on one (every call holds the GIL; ``threads``
        > 1 is refused), about three calls per right-hand-side evaluation —
        docs/python.md, "A Python law in a survey", gives the cost.

    The search's options are declared once in the library (``wobble::basin::PushOptions``):
    the same keys, defaults and checks as ``wobble basin --help``.

    Returns
    -------
    Basin
        ``.safe_push``, ``.fall_push``, ``.fall_time`` [s], ``.status`` (codes, see
        ``.status_names``), ``.verdict``, ``.abscissa``, ``.d_tilde``, … each of shape
        (len(y), len(x)): the columns of the CLI's basin.csv.
    """
    cb, close = _progress(progress, "basin")
    try:
        return _wobble.basin(params, x, y, model, options, threads, max_points, cb, controller)
    finally:
        close()


@declared("amplitude")
def amplitude(
    params: Params,
    vary: str,
    start: float,
    stop: float,
    points: int = _AMPLITUDE_POINTS,
    model: Optional[str] = None,
    progress: ProgressArg = False,
    **options: Any,
) -> Amplitude:
    """The steady amplitude max |φ| against one parameter, by simulation, in a forward and
    a backward sweep (as ``wobble amplitude --vary VARY --from START --to STOP``): each run
    continues from the previous value's state, so hysteresis shows.

    Parameters
    ----------
    vary : str
        The parameter (V, P, D, tau, …); ``points`` values from ``start`` to ``stop``.
    progress : bool or callable
        As in :func:`sweep`, counting the 2 × points runs.
    {options}

    The sweep's options are declared once in the library
    (``wobble::amplitude::SteadyOptions``): the same keys, defaults and checks as
    ``wobble amplitude --help``.

    Returns
    -------
    Amplitude
        ``.x``, ``.forward`` and ``.backward`` (dicts of arrays in axis order: amplitude,
        state, period, …), ``.crossings`` (the linear saddle-node/Hopf values),
        ``.hysteresis()``, ``.warnings``, ``.to_dict()``.
    """
    cb, close = _progress(progress, "amplitude")
    try:
        return _wobble.amplitude(params, vary, start, stop, points, model, options, cb)
    finally:
        close()


@declared("ensemble")
def ensemble(
    params: Params,
    noise: float,
    model: Optional[str] = None,
    *,
    threads: Optional[int] = None,
    progress: ProgressArg = False,
    controller: Optional[Controller] = None,
    **options: Any,
) -> Ensemble:
    """Runs under a random disturbance torque on σ′ (as ``wobble ensemble``): the fall
    probability within ``t_end`` with its Wilson 95 % interval, the survival curve and the
    stationary variances of φ and σ.

    Parameters
    ----------
    noise : float
        Intensity q [rad s^-3/2] of σ′ = f(…) + q ξ(t).
    {options}
    threads : int, optional
        Worker threads (default all cores); the result does not depend on it.
    progress : bool or callable
        As in :func:`sweep`, counting runs.
    controller : Controller, optional
        A user law of one lag in place of the parameters' PD law (the delayed, undamped
        skater), as in :func:`simulate`: terms at one delay, or a callable with
        ``lags=[tau]`` (one thread, as in :func:`basin`).

    Run r draws from stream r of ChaCha8 seeded with ``seed``, so the result depends on
    (seed, runs) only — not on threads or tiling. The options are declared once in the
    library (``wobble::noise::EnsembleOptions``): the same keys, defaults and checks as
    ``wobble ensemble --help``.

    Returns
    -------
    Ensemble
        ``.fall_probability`` (dict estimate, ci_low, ci_high), ``.falls``, ``.failures``,
        ``.survival_t``, ``.survival``, ``.stationary``, ``.fall_times``, ``.to_dict()``.
    """
    cb, close = _progress(progress, "ensemble")
    try:
        return _wobble.ensemble(params, noise, model, threads, options, cb, controller)
    finally:
        close()


@declared("ensemble")
def fall_map(
    params: Params,
    noise: float,
    x: Axis,
    y: Axis,
    model: Optional[str] = None,
    *,
    threads: Optional[int] = None,
    progress: ProgressArg = False,
    **options: Any,
) -> FallMap:
    """The fall probability within ``t_end`` over two parameters (as ``wobble ensemble
    --x ... --y ...``): an ensemble of ``runs`` at every grid point, all points on the same
    random streams (common random numbers).

    Parameters
    ----------
    noise : float
        Intensity q [rad s^-3/2], as in :func:`ensemble`.
    x, y : tuple or str
        Axes, as in :func:`sweep`.
    {options}
    threads, progress
        As in :func:`ensemble` (progress counts points).

    Returns
    -------
    FallMap
        ``.fall_probability``, ``.ci_low``, ``.ci_high``, ``.falls``, ``.failures``,
        ``.median_fall_time``, ``.var_phi``, ``.abscissa``, ``.steps``, each of shape
        (len(y), len(x)); ``.x``, ``.y``; ``.to_dict()``.
    """
    cb, close = _progress(progress, "fall map")
    try:
        return _wobble.fall_map(params, noise, x, y, model, threads, options, cb)
    finally:
        close()


def equilibria(params: Params, model: Optional[str] = None) -> List[Dict[str, Any]]:
    """Every equilibrium σ = 0, φ = φ* in [−π/2, π/2] of the constant-speed board (2.2.9)
    or the totally self-balancing board (2.1.38), ascending in φ.

    ``model``: "constant-speed" or "self-balancing"; default self-balancing when
    ``params.model`` is, else constant-speed (the CLI's rule). Each equilibrium is a dict as
    in ``wobble equilibria --json``: phi [rad], phi_deg, multiplicity, type, stability,
    jacobian, eigenvalues ([re, im] pairs, 1/s).
    """
    return _wobble.equilibria(params, model)


@declared("orbits")
def orbits(
    params: Params,
    vary: str,
    start: float,
    stop: float,
    **options: Any,
) -> Orbits:
    """Periodic orbits of the delayed skater (as ``wobble orbits --continue VARY --from
    START --to STOP``): the Hopf points in [start, stop] and the branch of orbits born at
    each, continued by Fourier collocation with Floquet multipliers.

    Parameters
    ----------
    vary : str
        "P" [N m/rad], "D" [N m s/rad] or "V" [m/s].
    start, stop : float
        The range searched for Hopf points; the branches stay inside it.
    {options}

    The continuation's options are declared once in the library
    (``wobble::orbits::ContinuationOptions``): the same keys, defaults and checks as
    ``wobble orbits --help``.
    """
    return _wobble.orbits(params, vary, start, stop, options)


def _simulation_to_pandas(self: Simulation, n: Optional[int] = _TRAJECTORY["samples"]):
    """The samples of :meth:`Simulation.sample` (n uniform points, the columns of the CLI's
    trajectory.csv) as a pandas DataFrame indexed by t [s]; with ``n=None`` the accepted
    steps and states instead. Needs pandas."""
    import pandas as pd

    if n is None:
        df = pd.DataFrame(self.y, columns=self.state_names)
        df.insert(0, "t", self.t)
    else:
        df = pd.DataFrame(self.sample(n))
    return df.set_index("t")


def _grid_to_xarray(self: Grid):
    """The chart as an ``xarray.Dataset`` with coordinates ``x_key``, ``y_key`` and the
    variables verdict (with attribute ``verdict_names``), abscissa, unstable. Needs xarray."""
    import xarray as xr

    dims = (self.y_key, self.x_key)
    return xr.Dataset(
        {
            "verdict": (dims, self.verdict, {"verdict_names": list(self.verdict_names)}),
            "abscissa": (dims, self.abscissa, {"units": "1/s"}),
            "unstable": (dims, self.unstable),
        },
        coords={self.x_key: self.x, self.y_key: self.y},
        attrs={"model": self.model, "computed": list(self.computed)},
    )


def _basin_to_xarray(self: Basin):
    """The map as an ``xarray.Dataset`` (the columns of basin.csv). Needs xarray."""
    import xarray as xr

    dims = (self.y_key, self.x_key)
    names = ["safe_push", "fall_push", "fall_time", "status", "verdict", "abscissa", "d_tilde"]
    return xr.Dataset(
        {k: (dims, getattr(self, k)) for k in names},
        coords={self.x_key: self.x, self.y_key: self.y},
        attrs={"perturb": self.perturb},
    )


def _params_from_state(state):
    """Unpickle a :class:`Params` (its ``__reduce__`` names this function)."""
    return Params._from_state(state)


def _attach(cls: type, name: str, fn: Callable) -> None:
    setattr(cls, name, fn)


_attach(Simulation, "to_pandas", _simulation_to_pandas)
_attach(Grid, "to_xarray", _grid_to_xarray)
_attach(Basin, "to_xarray", _basin_to_xarray)


@declared("design")
def design(
    params: Params,
    threads: Optional[int] = None,
    **options: Any,
) -> Dict[str, Any]:
    """Where to stand and which board, over speed (as ``wobble design --speeds SPEEDS``): at
    each speed the gains (P, D) that maximise the delay margin, that margin and the area of
    the P–D region stable up to the rider's τ.

    Parameters
    ----------
    params : Params
        The rider and the board (delayed-pd; V, P and D are replaced).
    threads : int, optional
        Worker threads (default all cores); the numbers do not depend on it.
    {options}

    The design's options are declared once in the library
    (``wobble::design::DesignSettings``): the same keys, defaults and checks as
    ``wobble design --help``; ``margin`` is the highest-speed chart's
    (:func:`design_chart`), ``speeds`` may also be a ``(min, max, points)`` tuple.

    Returns
    -------
    dict
        Arrays V [m/s], P [N m/rad], D [N m s/rad], p_tilde, d_tilde, delay_margin [s],
        margin_ratio, region_area [N m · N m s], region_open, r, P_c [N m], tau_max [s]
        (NaN where not defined), evaluations: the rows of ``wobble design --json``'s
        "speeds".
    """
    return _wobble.design(params, threads, options)


@declared("design")
def design_chart(
    params: Params,
    x: Axis,
    y: Axis,
    threads: Optional[int] = None,
    progress: ProgressArg = False,
    **options: Any,
) -> DesignChart:
    """Which board: over two board or stance parameters, the highest speed up to which the
    rider keeps a delay margin of ``margin`` % above their τ at every speed from the
    lowest, with the best gains at each speed (as ``wobble design --speeds SPEEDS --x X
    --y Y --margin MARGIN``, its design_chart.csv and the "chart" of its ``--json``).

    Parameters
    ----------
    params : Params
        The rider (h, m, τ > 0) and the board (delayed-pd; V, P and D are replaced); the
        board's own point is marked as ``.current``.
    x, y : tuple or str
        Axes as in :func:`sweep`, each a board or stance key: kappa_deg [°], s_t
        [N m/rad], a [m], l [m] or c_t [N m s/rad], e.g. ``("a", -0.2, 0.2, 41)`` or
        ``"s_t:40:400:41"``.
    threads : int, optional
        Worker threads (default all cores); the chart does not depend on it.
    progress : bool or callable
        As in :func:`sweep`, counting the values of 1/r scanned (undamped boards) or the
        boards (damped trucks).
    {options}

    The design's options are declared once in the library
    (``wobble::design::DesignSettings``), as for :func:`design`: ``speeds`` from MIN (at
    least 0) to MAX, with damped trucks (c_t > 0 in ``params`` or a c_t axis) the POINTS
    speeds scanned; ``area_grid`` is the over-speed rows' (:func:`design`).

    Returns
    -------
    DesignChart
        ``.x``, ``.y`` (1-D axes); ``.highest_speed`` [m/s] (float64, shape (len(y),
        len(x)); NaN where the margin fails at the lowest speed already, ``speed_max``
        where it never fails); ``.method`` ("r-scaling": undamped, exact up to the
        bisection; "speed-scan": damped trucks, the last scanned speed that kept the
        margin, within one speed step below); ``.target_margin`` [s]; ``.current`` (x, y,
        speed) of the board of ``params``; ``.to_dict()``.

    Raises
    ------
    ParamError
        Invalid input, naming the field (e.g. ``margin``, ``x``, ``tau``).
    KeyboardInterrupt
        On Ctrl-C, within a second; the GIL is released while the chart is computed in
        parallel.
    """
    cb, close = _progress(progress, "design chart")
    try:
        return _wobble.design_chart(params, x, y, threads, cb, options)
    finally:
        close()


@declared("hopf")
def hopf(
    params: Params,
    param: str,
    lo: Optional[float] = None,
    hi: Optional[float] = None,
    **options: Any,
) -> List[Dict[str, Any]]:
    """The Hopf normal form of the delayed skater (as ``wobble hopf --param PARAM --from LO
    --to HI``): the first Lyapunov coefficient ℓ₁ at every Hopf point in [lo, hi] from the
    centre-manifold reduction (< 0 supercritical, > 0 subcritical), or at ``params`` itself
    when lo and hi are None.

    Parameters
    ----------
    param : str
        "P" [N m/rad], "D" [N m s/rad] or "V" [m/s].
    lo, hi : float, optional
        The range searched for Hopf points (both or neither).
    {options}

    Returns
    -------
    list of dict
        As ``wobble hopf --json``'s "hopf_points": parameter, value, omega [rad/s],
        period [s], crossing_speed, d_tilde, c1 {re, im}, lyapunov_coefficient [1/rad²],
        criticality, kappa (Δparam ≈ κ A², A = max |φ| [rad]), amplitude_law,
        null_residual.
    """
    return _wobble.hopf(params, param, lo, hi, options)
